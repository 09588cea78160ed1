// Table VII (Section V-E): a random walk of collision-free steps that pulls the linkages out of
// the rings (1a) or the lattice (11c, 1 and 9 linkages), each attempted step checked by the
// certified checker, then N iterations of shortcut smoothing of the walk.
//
// The builtin linkages hang from a mount above their obstacles, threaded through them at q = 0
// (examples/queries/fig1a.yaml, fig11c.yaml, fig11c_9.yaml): the walk ends when every robot vertex
// is above every obstacle vertex (the "exit" plane). A step that raises the potential by dU is
// tried with probability exp(-dU/T). Potentials (--potential, one per environment):
//   mean: minus the mean height of all links' enclosing spheres (the first runs' choice: it also
//         rewards links already out for climbing further, and it stalled in 1a);
//   robot-mean: the same per robot, summed over the robots (one robot's step is weighed on its
//         own scale: with nine linkages the plain mean dilutes it ninefold);
//   exit: per robot, the mean depth of its links' spheres below the exit plane, summed over the
//         robots: 0 exactly when every sphere is out, so only the links still in the rings pull
//         (links already out may coil anywhere above);
//   exit-lowest: exit plus the depth of the lowest sphere below the plane (per robot, summed):
//         with one or two of 40 links left in the rings, exit's pull is their depth / 40, a
//         fraction of the temperature, and 1a's walk hovered just under the top ring;
//   exit-log: log(exit' + C) (C: --log-offset, default 1), exit' being exit with each link's
//         lowest vertex in place of its sphere's bottom (0 exactly when the walk is out: a
//         sphere sticks out below a link lying flat just above the plane). Metropolis on it is
//         Metropolis on exit' at a temperature that falls with the potential (T (exit' + C)
//         for small steps): warm while the linkages are deep in the rings, colder for the last
//         links.
// --groups robot makes a step move one robot's joints (drawn at random) and --joints-per-step K
// only K of them: with nine linkages, a step moving all 180 joints is almost never free.
//
//   build/bench/adcc_bench_table7 [--envs fig1a,fig11c,fig11c_9] [--smooth 1000,500,6000]
//       [--step 0.003,0.02,0.02] [--potential exit,mean,robot-mean] [--groups all|robot,...]
//       [--joints-per-step 0,0,3] [--temperature 0.02,...] [--max-steps 200000] [--time 1800] [--seed 1]
//       [--out table7]
// writes bench/results/<out>.{md,csv}. List options take one value per environment (the last
// one repeats).
#include <cmath>
#include <map>
#include <sstream>

#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/planner/path_smoothing.h"
#include "support/planner_bench.h"

namespace {

using namespace adcc;

struct Heights {
  const CompiledScene& scene;
  double obstacle_top = -std::numeric_limits<double>::infinity();
  mutable std::vector<Pose> X_WF;

  explicit Heights(const CompiledScene& s) : scene(s) {
    const Config zero = Config::Zero(static_cast<Eigen::Index>(scene.dof()));
    ForwardKinematics(scene, zero.data(), X_WF);
    for (size_t i = 0; i < scene.objects().size(); ++i) {
      const auto& o = scene.objects()[i];
      if (o.kind == static_cast<int32_t>(flat::ObjectKind::kRobotLink)) continue;
      for (const auto& v : scene.vertices(o))
        obstacle_top = std::max(obstacle_top, (ObjectPose(scene, X_WF, i) * Vec3(v.p[0], v.p[1], v.p[2])).z());
    }
  }
  /// Minus the mean height of the robot links' enclosing spheres; `per_robot`: of each robot's
  /// links, summed over the robots (so that a step moving one robot of nine is weighed on that
  /// robot's scale, not diluted ninefold against the temperature).
  double Potential(const Config& q, bool per_robot = false) const {
    ForwardKinematics(scene, q.data(), X_WF);
    std::map<int32_t, std::pair<double, int>> sums;  // robot (or -1: all) -> sum, count
    for (size_t i = 0; i < scene.objects().size(); ++i) {
      const auto& o = scene.objects()[i];
      if (o.kind != static_cast<int32_t>(flat::ObjectKind::kRobotLink)) continue;
      auto& [sum, n] = sums[per_robot ? o.robot : -1];
      sum += (ObjectPose(scene, X_WF, i) * Vec3(o.sphere_center[0], o.sphere_center[1], o.sphere_center[2])).z();
      ++n;
    }
    double u = 0;
    for (const auto& [robot, sn] : sums) u -= sn.first / sn.second;
    return u;
  }
  /// Per robot, the mean depth of its links' spheres (their bottoms) below the exit plane,
  /// summed over the robots: 0 exactly when every sphere is out. (A plain sum over the links
  /// was tried too: at temperature 0.02 it is a greedy descent that jams the linkage.)
  double ExitPotential(const Config& q, bool add_lowest = false, bool by_vertices = false) const {
    ForwardKinematics(scene, q.data(), X_WF);
    std::map<int32_t, std::pair<double, int>> sums;
    std::map<int32_t, double> deepest;
    for (size_t i = 0; i < scene.objects().size(); ++i) {
      const auto& o = scene.objects()[i];
      if (o.kind != static_cast<int32_t>(flat::ObjectKind::kRobotLink)) continue;
      const Pose& X = ObjectPose(scene, X_WF, i);
      double bottom = (X * Vec3(o.sphere_center[0], o.sphere_center[1], o.sphere_center[2])).z() - o.sphere_radius;
      if (by_vertices && bottom <= obstacle_top) {  // the lowest vertex: 0 exactly when Out() sees the link out
        bottom = std::numeric_limits<double>::infinity();
        for (const auto& v : scene.vertices(o)) bottom = std::min(bottom, (X * Vec3(v.p[0], v.p[1], v.p[2])).z());
      }
      auto& [sum, n] = sums[o.robot];
      const double depth = std::max(0.0, obstacle_top - bottom);
      sum += depth;
      ++n;
      deepest[o.robot] = std::max(deepest[o.robot], depth);
    }
    double u = 0;
    for (const auto& [robot, sn] : sums) u += sn.first / sn.second + (add_lowest ? deepest[robot] : 0.0);
    return u;
  }
  /// The lowest point of any link's sphere (how far the walk still has to go).
  double Lowest(const Config& q) const {
    ForwardKinematics(scene, q.data(), X_WF);
    double low = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < scene.objects().size(); ++i) {
      const auto& o = scene.objects()[i];
      if (o.kind != static_cast<int32_t>(flat::ObjectKind::kRobotLink)) continue;
      low = std::min(low, (ObjectPose(scene, X_WF, i) * Vec3(o.sphere_center[0], o.sphere_center[1], o.sphere_center[2])).z() -
                              o.sphere_radius);
    }
    return low;
  }
  /// Every robot vertex above every obstacle vertex: out of the rings / lattice.
  bool Out(const Config& q) const {
    ForwardKinematics(scene, q.data(), X_WF);
    for (size_t i = 0; i < scene.objects().size(); ++i) {
      const auto& o = scene.objects()[i];
      if (o.kind != static_cast<int32_t>(flat::ObjectKind::kRobotLink)) continue;
      // The sphere first: most links are far above or far below.
      const Pose& X = ObjectPose(scene, X_WF, i);
      if ((X * Vec3(o.sphere_center[0], o.sphere_center[1], o.sphere_center[2])).z() - o.sphere_radius > obstacle_top)
        continue;
      for (const auto& v : scene.vertices(o))
        if ((X * Vec3(v.p[0], v.p[1], v.p[2])).z() <= obstacle_top) return false;
    }
    return true;
  }
};

/// Configuration entries per robot, in robot order: the walk's one-robot-a-step groups.
std::vector<std::vector<size_t>> JointGroupsByRobot(const CompiledScene& scene) {
  std::map<int32_t, std::vector<size_t>> by_robot;
  for (size_t i = 0; i < scene.dofs().size(); ++i) by_robot[scene.frames()[scene.dofs()[i].frame].robot].push_back(i);
  std::vector<std::vector<size_t>> groups;
  for (auto& [robot, dofs] : by_robot) groups.push_back(std::move(dofs));
  return groups;
}

// The paper's Table VII: random-walk segments, time (s), N, smoothing time (s), final / initial.
const std::map<std::string, std::vector<double>> kPaper = {{"fig1a", {40439, 82, 1000, 152, 0.06}},
                                                           {"fig11c", {4208, 5.9, 500, 16, 0.11}},
                                                           {"fig11c_9", {47744, 823, 6000, 5952, 0.25}}};

}  // namespace

int main(int argc, char** argv) {
  auto args = bench::Args(argc, argv,
                          {{"envs", "fig1a,fig11c,fig11c_9"}, {"smooth", "1000,500,6000"}, {"step", "0.003,0.02,0.02"},
                           {"potential", "exit,mean,robot-mean"}, {"groups", "all,all,robot"},
                           {"joints-per-step", "0,0,3"}, {"temperature", "0.02"}, {"log-offset", "1"}, {"max-steps", "200000"}, {"time", "1800"}, {"seed", "1"},
                           {"out", "table7"}},
                          "[--envs a,b] [--smooth N1,N2] [--step S1,S2] [--potential mean|robot-mean|exit|exit-lowest|exit-log,..] [--groups all|robot,..] "
                          "[--joints-per-step K,..] [--temperature T,..] [--log-offset C] [--max-steps M] [--time T] [--out NAME]");
  const auto envs = bench::Split(args["envs"]);
  // One value per environment, the last one repeating.
  auto per_env = [&](const std::string& key, size_t e) {
    const auto v = bench::Split(args[key]);
    return v.empty() ? std::string() : v[std::min(e, v.size() - 1)];
  };
  std::ostringstream md, csv, notes;
  md << "# Table VII: random walk and path smoothing\n\nMachine: " << bench::CpuName()
     << " (2 shared cores; CPU time of the planner thread). Command: `build/bench/adcc_bench_table7 --envs "
     << args["envs"] << " --smooth " << args["smooth"] << " --step " << args["step"] << " --potential "
     << args["potential"] << " --groups " << args["groups"] << " --joints-per-step " << args["joints-per-step"]
     << " --temperature " << args["temperature"] << " --log-offset " << args["log-offset"] << " --max-steps " << args["max-steps"] << " --time " << args["time"]
     << "`. Refined checker at epsilon 1e-3; the paper used ADAPTIVE-BISECTION on a 1 GHz "
        "Pentium III. Each cell: ours / the paper's.\n\n"
        "| env | walk: segments tested | walk time (s) | segments / s | out? | N | smoothing time (s) | shortcuts | "
        "final / initial length |\n|---|---|---|---|---|---|---|---|---|\n";
  notes << "\n| env | step | potential | temperature | groups | joints per step | accepted steps | lowest point at the end / exit "
           "plane | start | end | wall (s) |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  csv << "env,segments,walk_s,segments_per_s,reached,steps_accepted,n,smooth_s,shortcuts,final_over_initial\n";
  for (size_t e = 0; e < envs.size(); ++e) {
    const std::string load_start = bench::MachineLoad();
    const double wall0 = bench::Seconds();
    const bench::PlanningEnv env = bench::LoadPlanningEnv(envs[e]);
    const Heights heights(*env.scene);
    LocalPathChecker checker(env.scene);
    RandomWalkOptions w;
    w.seed = std::stoull(args["seed"]);
    w.step = std::stod(per_env("step", e));
    w.temperature = std::stod(per_env("temperature", e));
    w.max_steps = std::stoull(args["max-steps"]);
    const std::string potential = per_env("potential", e), groups = per_env("groups", e);
    if (potential == "mean")
      w.potential = [&](const Config& q) { return heights.Potential(q); };
    else if (potential == "robot-mean")
      w.potential = [&](const Config& q) { return heights.Potential(q, true); };
    else if (potential == "exit")
      w.potential = [&](const Config& q) { return heights.ExitPotential(q); };
    else if (potential == "exit-lowest")
      w.potential = [&](const Config& q) { return heights.ExitPotential(q, true); };
    else if (potential == "exit-log")
      w.potential = [&, c = std::stod(args["log-offset"])](const Config& q) {
        return std::log(heights.ExitPotential(q, false, true) + c);
      };
    else
      throw InputError("<command line>", "--potential",
                       "'" + potential + "' is not mean, robot-mean, exit, exit-lowest or exit-log");
    if (groups == "robot")
      w.joint_groups = JointGroupsByRobot(*env.scene);
    else if (groups != "all")
      throw InputError("<command line>", "--groups", "'" + groups + "' is neither all nor robot");
    w.joints_per_step = std::stoul(per_env("joints-per-step", e));
    // `done` sees every accepted configuration: it also keeps the walk's progress for the log.
    double lowest = heights.Lowest(env.queries.queries.front().start), u_now = w.potential(env.queries.queries.front().start);
    w.done = [&](const Config& q) {
      lowest = heights.Lowest(q);
      u_now = w.potential(q);
      return heights.Out(q);
    };
    PlanControl control;
    control.max_seconds = std::stod(args["time"]);
    control.progress_period_s = 10;
    control.on_progress = [&](const PlanProgress& p) {
      std::fprintf(stderr, "  %s walk: %.0f s, %llu steps tried, %llu accepted, potential %.4f, lowest %.3f (exit %.3f)\n",
                   envs[e].c_str(), p.seconds, static_cast<unsigned long long>(p.iterations),
                   static_cast<unsigned long long>(p.milestones), u_now, lowest, heights.obstacle_top);
    };
    double c0 = bench::CpuSeconds();
    const RandomWalkResult walk = RandomWalk(checker, env.queries.queries.front().start, w, control);
    const double walk_s = bench::CpuSeconds() - c0;
    if (walk.status == PlanStatus::kInvalidQuery) throw InputError(env.file, "start", walk.message);
    const auto smooth = bench::Split(args["smooth"]);
    const int n = e < smooth.size() ? std::stoi(smooth[e]) : 1000;
    SmoothingOptions so;
    so.iterations = n;
    so.seed = w.seed;
    PlanControl smooth_control;
    smooth_control.max_seconds = std::stod(args["time"]);
    smooth_control.progress_period_s = 10;
    smooth_control.on_progress = [&](const PlanProgress& p) {
      std::fprintf(stderr, "  %s smoothing: %.0f s, %llu of %d iterations\n", envs[e].c_str(), p.seconds,
                   static_cast<unsigned long long>(p.iterations), n);
    };
    c0 = bench::CpuSeconds();
    const SmoothingResult s = ShortcutSmoothing(checker, walk.path, so, smooth_control);
    const double smooth_s = bench::CpuSeconds() - c0;
    const bool reached = walk.status == PlanStatus::kSolved;
    const double ratio = s.initial_length > 0 ? s.final_length / s.initial_length : 1.0;
    const auto& p = kPaper.count(envs[e]) ? kPaper.at(envs[e]) : std::vector<double>{0, 0, 0, 0, 0};
    char line[512];
    std::snprintf(line, sizeof line,
                  "| %s | %llu / %.0f | %.3g / %.3g | %.0f / %.0f | %s | %d / %.0f | %.3g / %.3g | %llu | %.3f / %.2f%s |\n",
                  envs[e].c_str(), static_cast<unsigned long long>(walk.segments_tested), p[0], walk_s, p[1],
                  walk.segments_tested / std::max(walk_s, 1e-9), p[1] > 0 ? p[0] / p[1] : 0.0,
                  reached ? "yes" : ("no: " + walk.message).c_str(), n, p[2], smooth_s, p[3],
                  static_cast<unsigned long long>(s.shortcuts), ratio, p[4],
                  s.status == PlanStatus::kSolved ? "" : (" (" + s.message + ")").c_str());
    md << line;
    std::fprintf(stderr, "%s", line);
    std::snprintf(line, sizeof line, "| %s | %g | %s | %g | %s | %zu | %zu | %.3f / %.3f | %s | %s | %.0f |\n", envs[e].c_str(),
                  w.step, potential.c_str(), w.temperature, groups.c_str(), w.joints_per_step, walk.path.size() - 1, lowest,
                  heights.obstacle_top, load_start.c_str(), bench::MachineLoad().c_str(), bench::Seconds() - wall0);
    notes << line;
    csv << envs[e] << "," << walk.segments_tested << "," << walk_s << "," << walk.segments_tested / std::max(walk_s, 1e-9)
        << "," << reached << "," << walk.path.size() - 1 << "," << n << "," << smooth_s << "," << s.shortcuts << ","
        << ratio << "\n";
    // After each environment: a long run leaves what it has measured.
    bench::Write(args["out"] + ".md", md.str() + "\n## The walks and the machine (shared; times above are CPU time)\n" +
                                          notes.str());
    bench::Write(args["out"] + ".csv", csv.str());
  }
  std::printf("%s%s", md.str().c_str(), notes.str().c_str());
  return 0;
}
