// Procedural versions of the paper's environments (Fig. 1a, 11, 12, 14; METHOD.md section 6).
//
// Units: the linkage scenes (1a, 11c) use the paper's units (link length 0.5 = L_ref). The
// 6R scenes are built in units of an IRB-2400-like arm whose forearm (joint 3 to the wrist)
// is kIrbForearm = 0.767 m at scale 1; a scene scales arm and surroundings by
// s = L_ref / kIrbForearm so the procedural forearm is exactly Table II's L_ref. With the
// shared ABB IRB 2400 URDF (metres) s = 1 and reference_length is that model's forearm.
#include "adcc/scene/builtin_scenes.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>

#include "adcc/base/errors.h"
#include "adcc/base/format.h"
#include "adcc/geometry/shapes.h"
#include "scene/detail/builtin_meshes.h"
#include "scene/detail/builtin_robots.h"

namespace adcc {
namespace {

using namespace internal::builtin;  // NOLINT: the builtin meshes and robots, by their short names

RobotInstance Instance(RobotDescription r, const Pose& X_WB = Pose::Identity()) {
  RobotInstance inst;
  inst.robot = std::move(r);
  inst.X_WB = X_WB;
  return inst;
}

void AddObstacle(SceneDescription& s, const std::string& name, TriangleMesh mesh, const Pose& X_WO = Pose::Identity()) {
  s.obstacles.push_back({name, std::move(mesh), X_WO});
}

// ---------------------------------------------------------------------------------------------
// Scenes.

// Fig. 1a: two skinny 20-DOF arms (320 triangles each + a 12-triangle mount) hanging through
// three thin horizontal tori (6,000 triangles each). Home configuration q = 0: both arms
// straight down at x = -/+0.25 inside the rings' holes (clear radius 0.57), collision-free.
SceneDescription MakeFig1a() {
  SceneDescription s;
  s.reference_length = 0.5;
  const double top = 10.25;
  for (int a = 0; a < 2; ++a) {
    s.robots.push_back(Instance(MakeLinkage("arm" + std::to_string(a + 1), 20, 0.5, 0.02, 2 * kPi / 3),
                                T(a == 0 ? -0.25 : 0.25, 0, top)));
  }
  const TriangleMesh torus = MakeTorus(0.6, 0.03, 150, 20);
  for (int k = 0; k < 3; ++k) AddObstacle(s, "torus" + std::to_string(k + 1), torus, T(0, 0, 2.5 * (k + 1)));
  return s;
}

// Fig. 11a: an IRB 2400 (shared URDF, else the procedural proxy at forearm 1.77 = Table II) in
// a cage of 36 thin bars (432 triangles). The cage's half-width 1.1 (in IRB metres) is inside
// the arm's reach (~1.6), so random configurations often poke through the walls between bars.
SceneDescription MakeFig11a(const LoadOptions& options) {
  SceneDescription s;
  ArmChoice arm = IrbArm("irb2400", 1.77 / kIrbForearm, 2991, options);
  const double k = arm.scale, w = 1.1 * k, h = 2.4 * k, t = 0.04 * k;
  s.reference_length = arm.forearm;
  s.robots.push_back(Instance(std::move(arm.robot)));
  AddObstacle(s, "cage", MakeCage(w, h, t));
  return s;
}

// Fig. 11b: the F 200 stand-in (forearm 1.65 = Table II) with an arc-welding gun (a torch
// body, a swan neck bent 45 degrees and a nozzle; 2,524 triangles) in the bar cage of Fig. 11a
// (432 triangles, half-width 1.45 and height 2.3 in IRB metres, scaled). At q = 0 the nozzle
// stops short of the front wall; with the gun the arm reaches ~0.5 past the walls, so a small
// turn of the base swings the gun between bars (the Fig. 1b difficulty).
SceneDescription MakeFig11b() {
  SceneDescription s;
  const double L = 1.65, k = L / kIrbForearm;
  s.reference_length = L;
  s.robots.push_back(Instance(F200Arm("f200", L, Tool::kWeldingGun)));
  AddObstacle(s, "cage", MakeCage(1.45 * k, 2.3 * k, 0.04 * k));
  return s;
}

// Fig. 11c: 20-DOF linkages (320 triangles each) threaded through an obstacle lattice of 32
// bars (384 triangles): four horizontal grids at z = 2, 4, 6, 8, each 4 bars along x over 4
// along y at pitch 1.0, leaving 3 x 3 clear holes of 0.9. `linkages` = 1 hangs one linkage
// through the centre hole; 9 (Table VII) one per hole. Home configuration q = 0: straight.
SceneDescription MakeFig11c(int linkages) {
  SceneDescription s;
  s.reference_length = 0.5;
  int count = 0;
  for (int iy = -1; iy <= 1 && count < linkages; ++iy)
    for (int ix = -1; ix <= 1 && count < linkages; ++ix) {
      const int cx = linkages == 1 ? 0 : ix, cy = linkages == 1 ? 0 : iy;
      s.robots.push_back(Instance(MakeLinkage("arm" + std::to_string(++count), 20, 0.5, 0.03, 2 * kPi / 3),
                                  T(cx * 1.0, cy * 1.0, 10.1)));
    }
  TriangleMesh lattice;
  const double t = 0.1, half = 2.0;
  for (int level = 1; level <= 4; ++level) {
    const double z = 2.0 * level;
    for (int b = 0; b < 4; ++b) {
      const double c = -1.5 + b;
      lattice.Append(MakeBar(Vec3(-half, c, z + 0.5 * t), Vec3(half, c, z + 0.5 * t), t));
      lattice.Append(MakeBar(Vec3(c, -half, z - 0.5 * t), Vec3(c, half, z - 0.5 * t), t));
    }
  }
  AddObstacle(s, "lattice", std::move(lattice));
  return s;
}

// Fig. 12a: the F 200 stand-in with a thin torch (2,502 triangles) in front of a procedural
// machining centre of ~34,171 triangles: bed, table with T-slots, workpiece, column, spindle
// head with a finely tessellated spindle and tool, a tool-changer ring and perforated guards.
// The machine's front is 1.35 (IRB metres, scaled) ahead of the arm: at q = 0 the torch tip is
// short of it; most reaching configurations enter the work area.
SceneDescription MakeFig12a() {
  SceneDescription s;
  const double L = 1.16, k = L / kIrbForearm;
  s.reference_length = L;
  s.robots.push_back(Instance(F200Arm("f200", L, Tool::kThinTool)));
  auto box = [&](double x, double y, double z, double cx, double cy, double cz) {
    return Placed(MakeBox(Vec3(x, y, z) * k), T(cx * k, cy * k, cz * k));
  };
  TriangleMesh m;
  m.Append(box(2.4, 1.6, 0.8, 1.2, 0, 0.4));    // bed
  m.Append(box(1.4, 0.8, 0.08, 0.9, 0, 0.84));  // table
  for (int i = 0; i < 6; ++i) m.Append(box(1.4, 0.04, 0.03, 0.9, -0.3 + 0.12 * i, 0.895));
  m.Append(Placed(MakeCylinder(0.15 * k, 0.2 * k, 128), T(0.9 * k, 0, 1.01 * k)));     // workpiece
  m.Append(box(0.6, 1.0, 2.6, 2.1, 0, 1.3));                                           // column
  m.Append(box(0.9, 0.4, 0.4, 1.35, 0, 1.9));                                          // head
  m.Append(Placed(MakeCylinder(0.09 * k, 0.35 * k, 192), T(0.95 * k, 0, 1.525 * k)));  // spindle
  m.Append(Placed(MakeCylinder(0.05 * k, 0.12 * k, 128), T(0.95 * k, 0, 1.29 * k)));   // holder
  m.Append(Placed(MakeCylinder(0.012 * k, 0.15 * k, 64), T(0.95 * k, 0, 1.155 * k)));  // cutter
  m.Append(Placed(MakeTorus(0.35 * k, 0.04 * k, 160, 24), T(2.1 * k, 0.75 * k, 1.9 * k) * ZToY()));
  // Guards: perforated side sheets and roof over the work area.
  const TriangleMesh side = MakePerforatedPanel(2.2 * k, 1.6 * k, 42, 29);
  m.Append(side, T(1.3 * k, 0.85 * k, 1.6 * k) * ZToY());
  m.Append(side, T(1.3 * k, -0.85 * k, 1.6 * k) * ZToY());
  m.Append(MakePerforatedPanel(2.2 * k, 1.7 * k, 44, 34), T(1.3 * k, 0, 2.4 * k));
  AddObstacle(s, "machine_tool", std::move(m), T(1.35 * k, 0, 0));
  return s;
}

// Fig. 12b: an IRB 2400 (shared URDF, else the procedural proxy of 5,450 triangles at forearm
// 0.64 = Table II) in a workshop of 75,408 triangles (IRB metres, scaled by the arm's scale):
// a finely tessellated floor just below the base, a workbench ahead (+x) with a vise and a tray
// of small parts (bolts, washers, bearing balls: the dense clutter), shelves on the left (+y)
// with boxes and cans, a lathe with a perforated chip guard on the right (-y), a drill press
// behind on the right, a pegboard wall of hanging tools behind (-x) and two pillars. Everything
// stands 0.85-1.6 from the base (the pillars ~2.3), inside the arm's reach (~1.6) but clear of
// it at q = 0, so the arm moves in the open middle and reaches into the furniture.
SceneDescription MakeFig12b(const LoadOptions& options) {
  SceneDescription s;
  ArmChoice arm = IrbArm("irb2400", 0.64 / kIrbForearm, 5450, options);
  const double k = arm.scale;
  s.reference_length = arm.forearm;
  s.robots.push_back(Instance(std::move(arm.robot)));
  auto box = [&](double x, double y, double z, double cx, double cy, double cz) {
    return Placed(MakeBox(Vec3(x, y, z) * k), T(cx * k, cy * k, cz * k));
  };
  auto cyl = [&](double r, double len, int n, const Pose& X) {
    return Placed(MakeCylinder(r * k, len * k, n), X);
  };
  auto at = [&](double x, double y, double z) { return T(x * k, y * k, z * k); };

  AddObstacle(s, "floor", MakeGridPlane(5.0 * k, 5.0 * k, 110, 110), at(0, 0, -0.005));

  // Workbench ahead: top at z = 0.74, legs, a vise and a tray of small parts.
  TriangleMesh bench = box(0.7, 1.6, 0.05, 1.2, 0.0, 0.715);
  for (int sx = -1; sx <= 1; sx += 2)
    for (int sy = -1; sy <= 1; sy += 2) bench.Append(box(0.05, 0.05, 0.69, 1.2 + sx * 0.3, sy * 0.75, 0.345));
  bench.Append(box(0.6, 1.5, 0.03, 1.2, 0.0, 0.2));                    // lower shelf
  bench.Append(box(0.16, 0.2, 0.08, 1.05, 0.55, 0.78));                // vise: body,
  bench.Append(box(0.04, 0.22, 0.1, 1.12, 0.55, 0.87));                // fixed jaw,
  bench.Append(box(0.04, 0.22, 0.1, 1.0, 0.55, 0.87));                 // moving jaw,
  bench.Append(cyl(0.012, 0.3, 24, at(0.85, 0.55, 0.8) * ZToX()));      // screw handle
  AddObstacle(s, "workbench", std::move(bench));
  TriangleMesh parts = box(0.42, 0.5, 0.02, 1.25, -0.4, 0.75);  // tray on the bench
  const TriangleMesh bolt = MakeCylinder(0.01 * k, 0.06 * k, 32);
  const TriangleMesh washer = MakeTorus(0.022 * k, 0.007 * k, 24, 10);
  const TriangleMesh ball = MakeSphere(0.02 * k, 24, 12);
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 10; ++j) {
      const double x = 1.075 + 0.05 * i, y = -0.61 + 0.045 * j;
      const int kind = (i + 2 * j) % 3;
      if (kind == 0) parts.Append(bolt, at(x, y, 0.79));
      if (kind == 1) parts.Append(washer, at(x, y, 0.767));
      if (kind == 2) parts.Append(ball, at(x, y, 0.78));
    }
  AddObstacle(s, "parts_tray", std::move(parts));

  // Shelves on the left: four boards on four uprights, boxes and cans on them.
  TriangleMesh shelves;
  for (int sx = -1; sx <= 1; sx += 2)
    for (int sy = 0; sy <= 1; ++sy)
      shelves.Append(box(0.04, 0.04, 1.9, sx * 0.8, 1.15 + 0.4 * sy, 0.95));
  for (int level = 0; level < 4; ++level) shelves.Append(box(1.64, 0.44, 0.03, 0, 1.35, 0.3 + 0.45 * level));
  for (int level = 0; level < 4; ++level) {
    const double z = 0.315 + 0.45 * level;
    shelves.Append(box(0.3, 0.3, 0.22, -0.5 + 0.15 * (level % 2), 1.33, z + 0.11));  // cartons
    shelves.Append(box(0.2, 0.25, 0.15, 0.45, 1.38, z + 0.075));
    for (int c = 0; c < 3; ++c)  // cans
      shelves.Append(cyl(0.06, 0.16, 64, at(-0.05 + 0.14 * c, 1.3, z + 0.08)));
  }
  AddObstacle(s, "shelves", std::move(shelves));

  // Lathe on the right: bed, headstock with a chuck, tailstock, and a perforated chip guard
  // facing the robot.
  TriangleMesh lathe = box(1.6, 0.5, 0.85, 0.2, -1.45, 0.425);
  lathe.Append(box(0.4, 0.45, 0.4, -0.4, -1.45, 1.05));
  lathe.Append(cyl(0.12, 0.12, 192, at(-0.14, -1.45, 1.05) * ZToX()));  // chuck
  lathe.Append(cyl(0.025, 0.6, 96, at(0.22, -1.45, 1.05) * ZToX()));    // workpiece
  lathe.Append(box(0.25, 0.3, 0.3, 0.75, -1.45, 1.0));                  // tailstock
  lathe.Append(Placed(MakePerforatedPanel(1.3 * k, 0.5 * k, 32, 12), at(0.25, -1.15, 1.15) * ZToY()));
  AddObstacle(s, "lathe", std::move(lathe));

  // Drill press behind on the right.
  TriangleMesh drill = box(0.4, 0.5, 0.08, -1.1, -0.95, 0.04);
  drill.Append(cyl(0.05, 1.7, 64, at(-1.2, -0.95, 0.93)));
  drill.Append(cyl(0.18, 0.03, 96, at(-1.05, -0.95, 0.8)));   // table
  drill.Append(box(0.45, 0.2, 0.25, -1.05, -0.95, 1.55));       // head
  drill.Append(cyl(0.03, 0.15, 48, at(-0.92, -0.95, 1.36)));  // chuck
  drill.Append(Placed(MakeTorus(0.1 * k, 0.012 * k, 48, 12), at(-1.05, -0.82, 1.5) * ZToY()));  // feed wheel
  AddObstacle(s, "drill_press", std::move(drill));

  // Pegboard wall behind (2.4 wide along y, 1.2 high), with tools hanging on it: wrenches, a
  // hammer, a hose coil, a saw.
  TriangleMesh wall = Placed(MakePerforatedPanel(1.2 * k, 2.4 * k, 24, 48), at(-1.6, 0.2, 1.2) * ZToX());
  for (int w = 0; w < 5; ++w) {
    const double y = -0.6 + 0.12 * w;
    wall.Append(MakeBar(Vec3(-1.56, y, 1.45) * k, Vec3(-1.56, y, 1.2 - 0.03 * w) * k, 0.025 * k));
    wall.Append(Placed(MakeTorus(0.03 * k, 0.01 * k, 16, 8), at(-1.56, y, 1.45) * ZToX()));
  }
  wall.Append(box(0.04, 0.05, 0.32, -1.56, 0.1, 1.2));                    // hammer handle
  wall.Append(box(0.05, 0.14, 0.05, -1.55, 0.1, 1.38));                   // hammer head
  wall.Append(Placed(MakeTorus(0.2 * k, 0.02 * k, 96, 12), at(-1.55, 0.55, 1.25) * ZToX()));  // hose coil
  wall.Append(box(0.01, 0.5, 0.12, -1.57, 1.05, 1.1));                    // saw blade
  AddObstacle(s, "pegboard", std::move(wall));

  AddObstacle(s, "pillar_1", cyl(0.18, 3.0, 128, at(-1.5, 1.55, 1.5)));
  AddObstacle(s, "pillar_2", cyl(0.18, 3.0, 128, at(1.7, -1.6, 1.5)));
  return s;
}

// Fig. 12c / 12d: six arms around a car body, three per side at x = -1.5, 0, 1.5 and
// |y| = 2.05 (12c) or 2.5 (12d, whose arms carry the 0.5 torch; IRB metres, scaled), each
// facing the body: at q = 0 the forearms point at the body and stop short of it; neighbours
// can reach each other.
SceneDescription MakeSixArmsAroundCar(bool irb, const LoadOptions& options) {
  SceneDescription s;
  double k = 1.0;
  for (int i = 0; i < 6; ++i) {
    const std::string name = (irb ? "irb2400_" : "f200_") + std::to_string(i + 1);
    RobotDescription r;
    if (irb) {
      ArmChoice arm = IrbArm(name, 1.59 / kIrbForearm, 3594, options);
      k = arm.scale;
      s.reference_length = arm.forearm;
      r = std::move(arm.robot);
    } else {
      k = 1.32 / kIrbForearm;
      s.reference_length = 1.32;
      r = F200Arm(name, 1.32, Tool::kThinTool);
    }
    const int side = i < 3 ? 1 : -1;
    const double x = (i % 3 - 1) * 1.5 * k;
    const double y = (irb ? 2.05 : 2.5) * k;
    s.robots.push_back(Instance(std::move(r), T(x, side * y, 0) * R(Vec3::UnitZ(), -side * kPi / 2)));
  }
  AddObstacle(s, "car_body", MakeCarBody(k, irb));
  return s;
}

// The quick-start scene: a coarse procedural 6R arm with a gripper (~650 triangles) by a table
// with a few objects, over a floor slab 1 cm below its base.
SceneDescription MakeDemo() {
  SceneDescription s;
  Arm6Options o;
  o.segments = 16;
  o.tool = Tool::kGripper;
  s.robots.push_back(Instance(MakeArm6("arm", o)));
  s.reference_length = kIrbForearm;
  AddObstacle(s, "floor", MakeBox(Vec3(4, 4, 0.05)), T(0, 0, -0.035));
  TriangleMesh table = Placed(MakeBox(Vec3(0.8, 1.2, 0.04)), T(0, 0, 0.70));
  for (int sx = -1; sx <= 1; sx += 2)
    for (int sy = -1; sy <= 1; sy += 2) table.Append(MakeBox(Vec3(0.04, 0.04, 0.68)), T(sx * 0.36, sy * 0.56, 0.34));
  AddObstacle(s, "table", std::move(table), T(1.05, 0, 0));
  AddObstacle(s, "box_a", MakeBox(Vec3(0.2, 0.3, 0.25)), T(0.95, 0.3, 0.845));
  AddObstacle(s, "box_b", MakeBox(Vec3(0.15, 0.15, 0.4)), T(1.2, -0.35, 0.92));
  AddObstacle(s, "can", MakeCylinder(0.05, 0.15), T(0.85, -0.1, 0.795));
  AddObstacle(s, "ball", MakeSphere(0.08), T(1.25, 0.05, 0.80));
  AddObstacle(s, "shelf", MakeBox(Vec3(0.3, 1.0, 0.03)), T(0.2, -1.0, 1.2));
  return s;
}

// Fig. 14 geometry, in F 200 units (forearm 1.16, as in Fig. 12a).
constexpr double kFig14Forearm = 1.16;
// Robot-frame height of the tool tip at q_a (just below the base's underside, so the floor
// or box top, at tip - clearance, never touches the static base).
constexpr double kFig14TipHeight = -0.01;  // IRB metres, scaled

const char* kFig14Variants[] = {"floor", "box", "narrow_box"};

}  // namespace

Config Fig14StartConfiguration() {
  // Shoulder and elbow lean forward; joint 5 makes the wrist's pitch total pi/2, so the tool
  // (link 6's x axis) points straight down.
  Config q_a(6);
  q_a << 0.0, 0.8, 0.6, 0.0, kPi / 2 - 1.4, 0.0;
  return q_a;
}

SceneDescription MakeFig14Scene(const std::string& variant, double clearance) {
  const std::string source = "builtin:fig14_" + variant;
  if (std::find(std::begin(kFig14Variants), std::end(kFig14Variants), variant) == std::end(kFig14Variants))
    throw InputError(source, "variant", "unknown Fig. 14 variant; known: floor, box, narrow_box");
  if (!(clearance > 0.0) || !std::isfinite(clearance))
    throw InputError(source, "clearance", "expected a positive finite clearance, got " + FormatNumber(clearance));
  const double k = kFig14Forearm / kIrbForearm;
  const Config q_a = Fig14StartConfiguration();

  // Tool length: from the flange face (x = 0.02 in link 6) down to kFig14TipHeight at q_a.
  RobotDescription probe = F200Arm("f200", kFig14Forearm, Tool::kNone);
  const Pose X_B6 = LinkPose(probe, q_a, "link_6");
  const double tool_length = (X_B6.translation().z() / k - 0.02) - kFig14TipHeight;
  RobotDescription robot = F200Arm("f200", kFig14Forearm, Tool::kGrazingTool, tool_length);

  // The obstacle top sits exactly `clearance` below the end-effector's lowest vertex at q_a;
  // joint 1's axis is vertical, so turning it keeps that height (Fig. 14).
  const Pose X_WE = LinkPose(robot, q_a, "link_6");
  double lowest = std::numeric_limits<double>::infinity();
  double radius = 0.0;  // end-effector's distance from joint 1's axis
  for (const Vec3& p : robot.links.back().collision.vertices) {
    const Vec3 p_W = X_WE * p;
    lowest = std::min(lowest, p_W.z());
    radius = std::max(radius, p_W.head<2>().norm());
  }
  const double top = lowest - clearance;
  const double r_tip = X_WE.translation().head<2>().norm();

  SceneDescription s;
  s.name = "fig14_" + variant;
  s.source = source;
  s.reference_length = kFig14Forearm;
  robot.source = source;
  s.robots.push_back(Instance(std::move(robot)));
  if (variant == "floor") {
    // Fig. 14a / Table VIII: 8,000 triangles (80 x 50 cells) under the whole circle.
    const double side = 2.0 * (radius + 0.3 * k);
    AddObstacle(s, "floor", MakeGridPlane(side, side, 80, 50), T(0, 0, top));
  } else {
    // Fig. 14b/c, Tables IX/X: the robot on a pedestal box; the grazed box ahead of it (at
    // joint 1 = 0) has 8,000 triangles per face; "narrow_box" is narrower across the circle.
    const double height = 1.0 * k;
    const double across = (variant == "box" ? 1.0 : 0.3) * k;
    AddObstacle(s, "pedestal", MakeBox(Vec3(0.7, 0.7, 1.0) * k), T(0, 0, kFig14TipHeight * k * 0.5 - 0.5 * k));
    AddObstacle(s, "box", MakeGridBox(Vec3(0.6 * k, across, height), 80, 50), T(r_tip, 0, top - 0.5 * height));
  }
  return s;
}

std::vector<BuiltinSceneInfo> ListBuiltinScenes() {
  return {
      {"demo", "quick start: a coarse 6R arm by a table with a few objects (~1.4k triangles)"},
      {"fig1a", "Fig. 1a: two skinny 20-DOF arms threaded through three thin tori"},
      {"fig11a", "Fig. 11a: IRB 2400 (shared URDF or procedural 6R) in a cage of thin bars"},
      {"fig11b", "Fig. 11b: 6R arm with a bent arc-welding gun in a cage of thin bars"},
      {"fig11c", "Fig. 11c: a 20-DOF arm threaded through an obstacle lattice"},
      {"fig11c_9", "Fig. 11c / Table VII: nine 20-DOF arms, one per lattice hole"},
      {"fig12a", "Fig. 12a: 6R arm with a thin torch by a machine tool (~34k triangles)"},
      {"fig12b", "Fig. 12b: IRB 2400 (shared URDF or procedural 6R) in a workshop (~75k triangles)"},
      {"fig12c", "Fig. 12c: six IRB 2400 arms around a car body (~19.7k triangles)"},
      {"fig12d", "Fig. 12d: six 6R arms around a coarse car body (~4k triangles)"},
      {"fig14_floor", "Fig. 14a / Table VIII: end-effector grazing a floor through a full turn"},
      {"fig14_box", "Fig. 14b / Table IX: end-effector grazing the top of a box"},
      {"fig14_narrow_box", "Fig. 14c / Table X: end-effector grazing the top of a narrow box"},
  };
}

SceneDescription MakeBuiltinScene(const std::string& name, const LoadOptions& options) {
  using Options = const LoadOptions&;
  static const std::map<std::string, std::function<SceneDescription(Options)>> kBuilders = {
      {"demo", [](Options) { return MakeDemo(); }},
      {"fig1a", [](Options) { return MakeFig1a(); }},
      {"fig11a", MakeFig11a},
      {"fig11b", [](Options) { return MakeFig11b(); }},
      {"fig11c", [](Options) { return MakeFig11c(1); }},
      {"fig11c_9", [](Options) { return MakeFig11c(9); }},
      {"fig12a", [](Options) { return MakeFig12a(); }},
      {"fig12b", MakeFig12b},
      {"fig12c", [](Options o) { return MakeSixArmsAroundCar(true, o); }},
      {"fig12d", [](Options o) { return MakeSixArmsAroundCar(false, o); }},
      {"fig14_floor", [](Options) { return MakeFig14Scene("floor", kFig14DefaultClearance); }},
      {"fig14_box", [](Options) { return MakeFig14Scene("box", kFig14DefaultClearance); }},
      {"fig14_narrow_box", [](Options) { return MakeFig14Scene("narrow_box", kFig14DefaultClearance); }},
  };
  const auto it = kBuilders.find(name);
  if (it == kBuilders.end()) {
    std::string known;
    for (const BuiltinSceneInfo& info : ListBuiltinScenes()) known += (known.empty() ? "" : ", ") + info.name;
    throw InputError("builtin:" + name, "", "unknown builtin scene; known: " + known);
  }
  SceneDescription s = it->second(options);
  s.name = name;
  s.source = "builtin:" + name;
  for (RobotInstance& inst : s.robots)  // URDF robots keep their file as source
    if (inst.robot.source.rfind("builtin:", 0) == 0) inst.robot.source = s.source;
  return s;
}

}  // namespace adcc
