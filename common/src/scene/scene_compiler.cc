#include "adcc/scene/scene_compiler.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <unordered_map>

#include "adcc/core/errors.h"
#include "adcc/core/format.h"
#include "adcc/geometry/enclosing_sphere.h"
#include "internal/bvh_build.h"
#include "internal/checksum.h"

namespace adcc {
namespace {

using flat::FrameRecord;

class StringTable {
 public:
  flat::Name Add(std::string_view s) {
    flat::Name n{static_cast<uint32_t>(data_.size()), static_cast<uint32_t>(s.size())};
    data_.append(s);
    return n;
  }
  const std::string& data() const { return data_; }

 private:
  std::string data_;
};

// Everything the compiler accumulates before laying out the blob.
struct Build {
  StringTable strings;
  std::vector<FrameRecord> frames;
  std::vector<const LinkDescription*> frame_link;  // nullptr: world or link without geometry
  std::vector<std::string> frame_object_name;      // object name the link would get
  std::vector<flat::DofRecord> dofs;
  std::vector<flat::ObjectRecord> objects;
  std::vector<flat::Vertex> vertices;
  std::vector<flat::Triangle> triangles;
  std::vector<flat::RssNode> rss;
  std::vector<flat::ObbNode> obb;
  std::vector<flat::MotionTerm> motion;
  std::vector<flat::PairRecord> pairs;
  std::vector<double> node_alpha;  // per RSS node of moving objects, per motion term
  std::vector<Sphere> swept;  // per object, world frame
};

FrameRecord MakeFrame(int32_t parent, int32_t depth, JointType type, const Pose& X_PJ, const Vec3& axis) {
  FrameRecord f{};
  f.parent = parent;
  f.depth = depth;
  f.joint_type = static_cast<int32_t>(type);
  f.dof = -1;
  f.robot = -1;
  f.multiplier = 1.0;
  f.offset = 0.0;
  f.X_PJ = ToRigid(X_PJ);
  Eigen::Map<Vec3>(f.axis) = axis;
  return f;
}

bool IsMoving(JointType t) { return t != JointType::kFixed; }

// Adds robot `r`'s links as frames (depth-first from the root, children in file order) and
// its active joints as dofs. Returns link name -> frame index.
std::unordered_map<std::string, int32_t> AddRobot(Build& b, const RobotInstance& inst, int32_t robot_index,
                                                  const std::string& prefix) {
  const RobotDescription& rd = inst.robot;
  const std::string& src = rd.source.empty() ? std::string("robot '") + rd.name + "'" : rd.source;
  auto fail = [&](const std::string& element, const std::string& msg) { throw RobotModelError(src, element, msg); };

  std::unordered_map<std::string, const LinkDescription*> links;
  for (const auto& l : rd.links)
    if (!links.emplace(l.name, &l).second) fail("link '" + l.name + "'", "duplicate link name");
  std::unordered_map<std::string, std::vector<const JointDescription*>> children;
  std::unordered_map<std::string, const JointDescription*> parent_joint, joints;
  for (const auto& j : rd.joints) {
    const std::string el = "joint '" + j.name + "'";
    if (!joints.emplace(j.name, &j).second) fail(el, "duplicate joint name");
    if (!links.count(j.parent_link)) fail(el, "parent link '" + j.parent_link + "' does not exist");
    if (!links.count(j.child_link)) fail(el, "child link '" + j.child_link + "' does not exist");
    if (!parent_joint.emplace(j.child_link, &j).second)
      fail(el, "link '" + j.child_link + "' has two parent joints ('" + parent_joint[j.child_link]->name + "' and '" +
                   j.name + "')");
    children[j.parent_link].push_back(&j);
    if (IsMoving(j.type)) {
      if (!j.axis.allFinite() || j.axis.norm() < 1e-12) fail(el, "axis must be a non-zero finite vector");
      if (j.type != JointType::kContinuous && !(j.lower <= j.upper && std::isfinite(j.lower) && std::isfinite(j.upper)))
        fail(el, "limits must be finite with lower <= upper, got [" + FormatNumber(j.lower) + ", " +
                     FormatNumber(j.upper) + "]");
    }
    if (!j.X_PJ.matrix().allFinite()) fail(el, "origin is not finite");
  }
  std::string root = rd.root_link;
  if (root.empty()) {
    for (const auto& l : rd.links)
      if (!parent_joint.count(l.name)) {
        if (!root.empty()) fail("", "two root links ('" + root + "' and '" + l.name + "')");
        root = l.name;
      }
  }
  if (root.empty() || !links.count(root)) fail("", "no root link");
  if (parent_joint.count(root)) fail("link '" + root + "'", "root link has a parent joint");

  std::unordered_map<std::string, int32_t> frame_of;
  std::unordered_map<std::string, int32_t> dof_of_joint;
  std::vector<std::pair<int32_t, const JointDescription*>> mimics;
  auto object_name = [&](const std::string& link) { return prefix + link; };

  FrameRecord base = MakeFrame(0, 1, JointType::kFixed, inst.X_WB, Vec3::UnitZ());
  base.robot = robot_index;
  base.joint_name = b.strings.Add(prefix + "<base>");
  base.link_name = b.strings.Add(object_name(root));
  b.frames.push_back(base);
  b.frame_link.push_back(links[root]);
  b.frame_object_name.push_back(object_name(root));
  frame_of[root] = static_cast<int32_t>(b.frames.size() - 1);

  std::function<void(const std::string&)> visit = [&](const std::string& link) {
    const int32_t parent = frame_of[link];
    for (const JointDescription* j : children[link]) {
      if (frame_of.count(j->child_link)) fail("joint '" + j->name + "'", "kinematic loop");
      FrameRecord f = MakeFrame(parent, b.frames[parent].depth + 1, j->type, j->X_PJ,
                                IsMoving(j->type) ? Vec3(j->axis.normalized()) : Vec3::UnitZ());
      f.robot = robot_index;
      f.joint_name = b.strings.Add(prefix + j->name);
      f.link_name = b.strings.Add(object_name(j->child_link));
      const auto index = static_cast<int32_t>(b.frames.size());
      if (IsMoving(j->type)) {
        if (j->mimic) {
          mimics.emplace_back(index, j);
        } else {
          flat::DofRecord d{};
          d.name = f.joint_name;
          d.joint_type = f.joint_type;
          d.frame = index;
          d.continuous = j->type == JointType::kContinuous;
          d.lower = d.continuous ? -M_PI : j->lower;
          d.upper = d.continuous ? M_PI : j->upper;
          f.dof = static_cast<int32_t>(b.dofs.size());
          dof_of_joint[j->name] = f.dof;
          b.dofs.push_back(d);
        }
      }
      b.frames.push_back(f);
      b.frame_link.push_back(links[j->child_link]);
      b.frame_object_name.push_back(object_name(j->child_link));
      frame_of[j->child_link] = index;
      visit(j->child_link);
    }
  };
  visit(root);
  for (const auto& l : rd.links)
    if (!frame_of.count(l.name)) fail("link '" + l.name + "'", "not connected to the root link '" + root + "'");
  for (const auto& [frame, j] : mimics) {
    const std::string el = "joint '" + j->name + "' mimic";
    auto it = dof_of_joint.find(j->mimic->joint);
    if (it == dof_of_joint.end())
      fail(el, joints.count(j->mimic->joint) ? "mimics '" + j->mimic->joint + "', which is not an active joint"
                                            : "mimics unknown joint '" + j->mimic->joint + "'");
    if (!std::isfinite(j->mimic->multiplier) || !std::isfinite(j->mimic->offset))
      fail(el, "multiplier and offset must be finite");
    b.frames[frame].dof = it->second;
    b.frames[frame].multiplier = j->mimic->multiplier;
    b.frames[frame].offset = j->mimic->offset;
  }
  return frame_of;
}

// COMPUTE-SPHERE (Fig. 7, 8) for a shape on frame `frame`: the points `pts` grown by a ball
// of radius `pad` (an object's vertices with pad 0, or an RSS node's rectangle corners with
// its radius). Walks from the frame to the world, sweeping the enclosing sphere about (along)
// each moving joint; each moving joint k gives the Lemma 2 factor alpha_k: an upper bound on
// the distance of any point of the shape to axis k over all configurations (revolute), or 1
// (prismatic), both scaled by |mimic multiplier|.
// Until the first moving joint the points are carried exactly, so the first alpha is the
// largest distance of the shape to its own axis (the paper's alpha_ii; distance to an axis is
// convex, so over a rectangle plus a ball it is a corner's plus the pad), and the first swept
// sphere is the exact enclosure of the rotated shape about a centre on the axis.
struct Sweep {
  std::vector<double> alpha;  ///< one per moving joint, from the frame up
  Sphere world;               ///< encloses everything the shape can sweep, world frame
};

Sweep ComputeSphereSweep(const Build& b, std::vector<Vec3> pts, double pad, int32_t frame) {
  Sweep out;
  Sphere s = MinimumEnclosingSphere(pts);
  s.radius += pad;
  bool exact = true;
  for (int32_t f = frame; f > 0; f = b.frames[f].parent) {
    const FrameRecord& fr = b.frames[f];
    const Pose X_PJ = ToPose(fr.X_PJ);
    const auto type = static_cast<JointType>(fr.joint_type);
    if (type == JointType::kRevolute || type == JointType::kContinuous) {
      const Vec3 a = AsVec3(fr.axis);
      const Vec3 c_on_axis = a * a.dot(s.center);
      double alpha, radius;
      if (exact) {
        alpha = radius = 0.0;
        for (const Vec3& p : pts) {
          alpha = std::max(alpha, (p - a * a.dot(p)).norm());
          radius = std::max(radius, (p - c_on_axis).norm());
        }
        alpha += pad;
        radius += pad;
      } else {
        alpha = radius = s.radius + (s.center - c_on_axis).norm();
      }
      out.alpha.push_back(alpha * std::abs(fr.multiplier));
      s = {c_on_axis, radius};
      exact = false;
    } else if (type == JointType::kPrismatic) {
      const flat::DofRecord& d = b.dofs[fr.dof];
      const double v0 = fr.multiplier * d.lower + fr.offset, v1 = fr.multiplier * d.upper + fr.offset;
      const Vec3 a = AsVec3(fr.axis);
      s.center += a * 0.5 * (v0 + v1);
      s.radius += 0.5 * std::abs(v1 - v0);
      out.alpha.push_back(std::abs(fr.multiplier));
      exact = false;
    }
    if (exact) {
      for (Vec3& p : pts) p = X_PJ * p;
    }
    s.center = X_PJ * s.center;
  }
  if (exact) {  // never moved: the tight sphere in the world
    s = MinimumEnclosingSphere(pts);
    s.radius += pad;
  }
  // Soundness: radii and factors only grow by rounding-level margins, never shrink.
  s.radius = s.radius * (1.0 + 1e-12) + 1e-12;
  for (double& al : out.alpha) al = al * (1.0 + 1e-12) + 1e-15;
  out.world = s;
  return out;
}

// The object's motion terms (Lemma 2) and spheres.
void ComputeMotion(Build& b, const TriangleMesh& mesh_F, int32_t frame, flat::ObjectRecord& obj) {
  const Sphere tight = MinimumEnclosingSphere(mesh_F.vertices);
  Eigen::Map<Vec3>(obj.sphere_center) = tight.center;
  obj.sphere_radius = tight.radius;
  const Sweep sweep = ComputeSphereSweep(b, mesh_F.vertices, 0.0, frame);
  obj.motion_begin = static_cast<uint32_t>(b.motion.size());
  size_t k = 0;
  for (int32_t f = frame; f > 0; f = b.frames[f].parent) {
    const FrameRecord& fr = b.frames[f];
    if (fr.dof < 0) continue;
    b.motion.push_back({f, fr.dof, fr.depth, fr.joint_type, sweep.alpha[k++]});
  }
  obj.motion_count = static_cast<uint32_t>(b.motion.size()) - obj.motion_begin;
  Eigen::Map<Vec3>(obj.swept_center) = sweep.world.center;
  obj.swept_radius = sweep.world.radius;
  b.swept.push_back(sweep.world);
}

// Per-BV motion factors for the refined checker (Section VI's lambda_c): the sweep of every
// RSS node's own volume, capped by the object's factor (both are upper bounds).
void ComputeNodeMotion(Build& b, const std::vector<flat::RssNode>& rss, int32_t frame, flat::ObjectRecord& obj) {
  obj.node_alpha_begin = static_cast<uint32_t>(b.node_alpha.size());
  if (obj.motion_count == 0) return;
  for (const flat::RssNode& n : rss) {
    const auto R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(n.axis);
    const Vec3 o = AsVec3(n.origin);
    const std::vector<Vec3> corners = {o, o + n.l[0] * R.col(0), o + n.l[1] * R.col(1),
                                       o + n.l[0] * R.col(0) + n.l[1] * R.col(1)};
    const Sweep sweep = ComputeSphereSweep(b, corners, n.r, frame);
    for (uint32_t m = 0; m < obj.motion_count; ++m)
      b.node_alpha.push_back(std::min(sweep.alpha[m], b.motion[obj.motion_begin + m].alpha));
  }
}

void AddObject(Build& b, const std::string& name, int32_t frame, flat::ObjectKind kind, int32_t robot,
               const TriangleMesh& mesh, const std::string& source) {
  for (const auto& t : mesh.triangles)
    for (uint32_t v : t)
      if (v >= mesh.vertices.size()) throw InputError(source, "object '" + name + "'", "triangle index out of range");
  for (const Vec3& p : mesh.vertices)
    if (!p.allFinite()) throw InputError(source, "object '" + name + "'", "non-finite vertex");
  flat::ObjectRecord o{};
  o.name = b.strings.Add(name);
  o.frame = frame;
  o.kind = static_cast<int32_t>(kind);
  o.robot = robot;
  o.vertex_begin = static_cast<uint32_t>(b.vertices.size());
  o.vertex_count = static_cast<uint32_t>(mesh.vertices.size());
  for (const Vec3& p : mesh.vertices) b.vertices.push_back({{p.x(), p.y(), p.z()}});
  o.triangle_begin = static_cast<uint32_t>(b.triangles.size());
  o.triangle_count = static_cast<uint32_t>(mesh.triangles.size());
  for (const auto& t : mesh.triangles) b.triangles.push_back({{t[0], t[1], t[2]}});
  std::vector<flat::RssNode> rss;
  std::vector<flat::ObbNode> obb;
  internal::BuildRssHierarchy(mesh, rss);
  internal::BuildObbHierarchy(mesh, obb);
  o.rss_begin = static_cast<uint32_t>(b.rss.size());
  o.rss_count = static_cast<uint32_t>(rss.size());
  b.rss.insert(b.rss.end(), rss.begin(), rss.end());
  o.obb_begin = static_cast<uint32_t>(b.obb.size());
  o.obb_count = static_cast<uint32_t>(obb.size());
  b.obb.insert(b.obb.end(), obb.begin(), obb.end());
  ComputeMotion(b, mesh, frame, o);
  ComputeNodeMotion(b, rss, frame, o);
  b.objects.push_back(o);
}

int32_t CommonAncestor(const std::vector<FrameRecord>& frames, int32_t a, int32_t b) {
  while (frames[a].depth > frames[b].depth) a = frames[a].parent;
  while (frames[b].depth > frames[a].depth) b = frames[b].parent;
  while (a != b) {
    a = frames[a].parent;
    b = frames[b].parent;
  }
  return a;
}

bool MovesBelow(const std::vector<FrameRecord>& frames, int32_t f, int32_t ancestor) {
  for (; f != ancestor; f = frames[f].parent)
    if (frames[f].dof >= 0) return true;
  return false;
}

// Nearest ancestor frame carrying an object (skipping geometry-less links), or -1.
int32_t GeometricParent(const Build& b, const std::vector<int32_t>& object_of_frame, int32_t f) {
  for (f = b.frames[f].parent; f > 0; f = b.frames[f].parent)
    if (object_of_frame[f] >= 0) return f;
  return -1;
}

template <typename T>
void Place(std::vector<std::byte>& blob, flat::Header& h, flat::Section s, const std::vector<T>& v) {
  size_t offset = (blob.size() + flat::kSectionAlign - 1) / flat::kSectionAlign * flat::kSectionAlign;
  blob.resize(offset + v.size() * sizeof(T));
  if (!v.empty()) std::memcpy(blob.data() + offset, v.data(), v.size() * sizeof(T));
  h.sections[s] = {offset, v.size()};
}

}  // namespace

CompiledScene CompileScene(const SceneDescription& scene, const CompileOptions& options) {
  Build b;
  FrameRecord world = MakeFrame(-1, 0, JointType::kFixed, Pose::Identity(), Vec3::UnitZ());
  world.joint_name = b.strings.Add("");
  world.link_name = b.strings.Add("world");
  b.frames.push_back(world);
  b.frame_link.push_back(nullptr);
  b.frame_object_name.push_back("world");

  const bool prefixed = scene.robots.size() > 1;
  std::set<std::string> robot_names;
  std::vector<std::unordered_map<std::string, int32_t>> frame_of(scene.robots.size());
  for (size_t r = 0; r < scene.robots.size(); ++r) {
    const auto& inst = scene.robots[r];
    std::string name = inst.robot.name.empty() ? "robot" + std::to_string(r) : inst.robot.name;
    if (prefixed && !robot_names.insert(name).second)
      throw InputError(scene.source, "robot '" + name + "'", "duplicate robot name");
    frame_of[r] = AddRobot(b, inst, static_cast<int32_t>(r), prefixed ? name + "/" : "");
  }

  std::vector<int32_t> object_of_frame(b.frames.size(), -1);
  std::set<std::string> object_names;
  for (size_t f = 1; f < b.frames.size(); ++f) {
    const LinkDescription* link = b.frame_link[f];
    if (link == nullptr || link->collision.empty()) continue;
    const int32_t robot = b.frames[f].robot;
    const auto kind = scene.robots[robot].moving_obstacle ? flat::ObjectKind::kMovingObstacle : flat::ObjectKind::kRobotLink;
    object_of_frame[f] = static_cast<int32_t>(b.objects.size());
    object_names.insert(b.frame_object_name[f]);
    AddObject(b, b.frame_object_name[f], static_cast<int32_t>(f), kind, robot, link->collision,
              scene.robots[robot].robot.source);
  }
  for (const auto& ob : scene.obstacles) {
    const std::string el = "obstacle '" + ob.name + "'";
    if (ob.mesh.empty()) throw InputError(scene.source, el, "obstacle has no triangles");
    if (!object_names.insert(ob.name).second) throw InputError(scene.source, el, "duplicate object name");
    TriangleMesh world_mesh = ob.mesh;
    world_mesh.Transform(ob.X_WO);
    AddObject(b, ob.name, 0, flat::ObjectKind::kFixedObstacle, -1, world_mesh, scene.source);
  }
  if (b.objects.empty()) throw InputError(scene.source, "", "the scene has no collision geometry");

  // Exclusions by object index pair.
  std::set<std::pair<uint32_t, uint32_t>> disabled;
  auto disable = [&](int a, int c) {
    if (a >= 0 && c >= 0 && a != c) disabled.insert({std::min<uint32_t>(a, c), std::max<uint32_t>(a, c)});
  };
  for (size_t r = 0; r < scene.robots.size(); ++r)
    for (const auto& [l1, l2] : scene.robots[r].robot.disabled_pairs) {
      auto i1 = frame_of[r].find(l1), i2 = frame_of[r].find(l2);
      if (i1 != frame_of[r].end() && i2 != frame_of[r].end())
        disable(object_of_frame[i1->second], object_of_frame[i2->second]);
    }
  auto find_object = [&](const std::string& n) {
    for (size_t i = 0; i < b.objects.size(); ++i)
      if (std::string_view(b.strings.data()).substr(b.objects[i].name.offset, b.objects[i].name.length) == n)
        return static_cast<int>(i);
    return -1;
  };
  for (const auto& [n1, n2] : scene.disabled_pairs) {
    const int i1 = find_object(n1), i2 = find_object(n2);
    if (i1 < 0 || i2 < 0)
      throw InputError(scene.source, "disabled_pairs", "unknown object '" + (i1 < 0 ? n1 : n2) + "'");
    disable(i1, i2);
  }

  flat::PairCounts counts{};
  const auto n = static_cast<uint32_t>(b.objects.size());
  for (uint32_t i = 0; i < n; ++i) {
    for (uint32_t j = i + 1; j < n; ++j) {
      ++counts.all;
      const int32_t fi = b.objects[i].frame, fj = b.objects[j].frame;
      const int32_t c = CommonAncestor(b.frames, fi, fj);
      if (!MovesBelow(b.frames, fi, c) && !MovesBelow(b.frames, fj, c)) {
        ++counts.rigid;  // their relative pose never changes (fixed-fixed, bolted links)
        continue;
      }
      const bool same_robot = b.frames[fi].robot >= 0 && b.frames[fi].robot == b.frames[fj].robot;
      if (scene.exclude_adjacent && same_robot &&
          (GeometricParent(b, object_of_frame, fi) == fj || GeometricParent(b, object_of_frame, fj) == fi)) {
        ++counts.adjacent;
        continue;
      }
      if (disabled.count({i, j})) {
        ++counts.disabled;
        continue;
      }
      if (options.cull_by_swept_spheres &&
          (b.swept[i].center - b.swept[j].center).norm() > b.swept[i].radius + b.swept[j].radius) {
        ++counts.culled;
        continue;
      }
      b.pairs.push_back({i, j, c, 0});
    }
  }
  counts.candidates = b.pairs.size();

  flat::Header h{};
  std::memcpy(h.magic, flat::kMagic, sizeof h.magic);
  h.version = flat::kVersion;
  h.header_size = sizeof(flat::Header);
  h.pair_counts = counts;
  h.reference_length = scene.reference_length;
  h.scene_name = b.strings.Add(scene.name);
  h.scene_source = b.strings.Add(scene.source);
  h.num_robots = static_cast<uint32_t>(scene.robots.size());
  std::vector<std::byte> blob(sizeof(flat::Header));
  Place(blob, h, flat::kFrames, b.frames);
  Place(blob, h, flat::kDofs, b.dofs);
  Place(blob, h, flat::kObjects, b.objects);
  Place(blob, h, flat::kVertices, b.vertices);
  Place(blob, h, flat::kTriangles, b.triangles);
  Place(blob, h, flat::kRssNodes, b.rss);
  Place(blob, h, flat::kObbNodes, b.obb);
  Place(blob, h, flat::kMotionTerms, b.motion);
  Place(blob, h, flat::kPairs, b.pairs);
  Place(blob, h, flat::kNodeAlphas, b.node_alpha);
  Place(blob, h, flat::kStrings, std::vector<char>(b.strings.data().begin(), b.strings.data().end()));
  h.total_size = blob.size();
  h.checksum = internal::Fnv1a(std::span<const std::byte>(blob).subspan(sizeof(flat::Header)));
  std::memcpy(blob.data(), &h, sizeof h);
  return CompiledScene::FromBytes(blob);
}

}  // namespace adcc
