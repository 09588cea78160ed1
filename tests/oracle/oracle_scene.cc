// The independent oracle (oracle_scene.h). Written from the formats' definitions (URDF joint
// semantics, binary STL, SRDF), not from the library's code: only urdfdom, tinyxml2 and FCL.
#include "oracle/oracle_scene.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <stdexcept>

namespace adcc::oracle {
namespace {

namespace fs = std::filesystem;

std::shared_ptr<fcl::CollisionGeometryd> BvhOf(const std::vector<Eigen::Vector3d>& v,
                                                const std::vector<std::array<uint32_t, 3>>& t) {
  auto m = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Vector3d> fv(v.begin(), v.end());
  std::vector<fcl::Triangle> ft;
  ft.reserve(t.size());
  for (const auto& tr : t) ft.emplace_back(tr[0], tr[1], tr[2]);
  m->beginModel();
  m->addSubModel(fv, ft);
  m->endModel();
  return m;
}

Eigen::Isometry3d FromUrdf(const urdf::Pose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  X.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return X;
}

// URDF mesh filenames: relative to the URDF's folder, or package://NAME/rest with the package
// at the URDF's folder or one of its ancestors (the shared models use relative paths).
std::string ResolveMesh(const std::string& filename, const fs::path& urdf_dir) {
  std::string f = filename;
  if (f.rfind("file://", 0) == 0) return f.substr(7);
  if (f.rfind("package://", 0) == 0) {
    const std::string rest = f.substr(10);
    const size_t slash = rest.find('/');
    const std::string pkg = rest.substr(0, slash), inner = rest.substr(slash + 1);
    for (fs::path d = urdf_dir; !d.empty(); d = d.parent_path()) {
      if (fs::exists(d / inner)) return (d / inner).string();
      if (d.filename() == pkg && fs::exists(d / inner)) return (d / inner).string();
      if (d == d.parent_path()) break;
    }
    throw std::runtime_error("oracle: cannot resolve " + filename);
  }
  const fs::path p = fs::path(f).is_absolute() ? fs::path(f) : urdf_dir / f;
  if (!fs::exists(p)) throw std::runtime_error("oracle: missing mesh " + p.string());
  return p.string();
}

void BoundingSphereOf(OracleLink& l, const std::vector<Eigen::Vector3d>& points_in_link) {
  if (points_in_link.empty()) return;
  Eigen::Vector3d lo = points_in_link[0], hi = points_in_link[0];
  for (const auto& p : points_in_link) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  l.sphere_center = 0.5 * (lo + hi);
  double r = 0;
  for (const auto& p : points_in_link) r = std::max(r, (p - l.sphere_center).norm());
  l.sphere_radius = r * (1 + 1e-9) + 1e-9;
}

// Corner points that bound a primitive, for the link's bounding sphere.
std::vector<Eigen::Vector3d> BoxCorners(const Eigen::Vector3d& half, const Eigen::Isometry3d& X) {
  std::vector<Eigen::Vector3d> c;
  for (int i = 0; i < 8; ++i)
    c.push_back(X * Eigen::Vector3d((i & 1 ? 1 : -1) * half.x(), (i & 2 ? 1 : -1) * half.y(), (i & 4 ? 1 : -1) * half.z()));
  return c;
}

}  // namespace

TriangleMesh ReadBinaryStl(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("oracle: cannot open " + path);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < 84) throw std::runtime_error("oracle: not a binary STL: " + path);
  uint32_t n;
  std::memcpy(&n, bytes.data() + 80, 4);
  if (bytes.size() != 84 + size_t{n} * 50) throw std::runtime_error("oracle: not a binary STL (size): " + path);
  TriangleMesh m;
  for (uint32_t i = 0; i < n; ++i) {
    const char* rec = bytes.data() + 84 + size_t{i} * 50 + 12;  // skip the normal
    std::array<uint32_t, 3> tri;
    for (int k = 0; k < 3; ++k) {
      float xyz[3];
      std::memcpy(xyz, rec + 12 * k, 12);
      tri[k] = static_cast<uint32_t>(m.vertices.size());
      m.vertices.emplace_back(xyz[0], xyz[1], xyz[2]);
    }
    m.triangles.push_back(tri);
  }
  return m;
}

int OracleScene::AddLink(OracleLink link) {
  links_.push_back(std::move(link));
  return static_cast<int>(links_.size()) - 1;
}

int OracleScene::find_link(const std::string& name) const {
  for (size_t i = 0; i < links_.size(); ++i)
    if (links_[i].name == name) return static_cast<int>(i);
  return -1;
}

std::vector<std::string> OracleScene::ActiveJointNames() const {
  std::vector<std::string> names;
  for (const OracleJoint& j : joints_)
    if (j.kind != OracleJoint::kFixed && j.mimic.empty()) names.push_back(j.name);
  return names;
}

void OracleScene::AddUrdfRobot(const std::string& urdf, const std::string& srdf, const std::string& prefix,
                               const Eigen::Isometry3d& X_WB) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(urdf);
  if (!model) throw std::runtime_error("oracle: urdfdom cannot parse " + urdf);
  const fs::path dir = fs::path(urdf).parent_path();
  const int body = robots_++;
  std::map<std::string, int> index;
  for (const auto& [name, l] : model->links_) {
    OracleLink ol;
    ol.name = prefix + name;
    ol.body = body;
    std::vector<Eigen::Vector3d> pts;
    for (const auto& c : l->collision_array) {
      if (!c || !c->geometry) continue;
      const Eigen::Isometry3d X_LS = FromUrdf(c->origin);
      OracleShape s;
      s.X_LS = X_LS;
      switch (c->geometry->type) {
        case urdf::Geometry::MESH: {
          const auto& g = static_cast<const urdf::Mesh&>(*c->geometry);
          TriangleMesh m = ReadBinaryStl(ResolveMesh(g.filename, dir));
          for (auto& v : m.vertices) {
            v = Eigen::Vector3d(v.x() * g.scale.x, v.y() * g.scale.y, v.z() * g.scale.z);
            pts.push_back(X_LS * v);
          }
          s.geometry = BvhOf(m.vertices, m.triangles);
          break;
        }
        case urdf::Geometry::BOX: {
          const auto& g = static_cast<const urdf::Box&>(*c->geometry);
          s.geometry = std::make_shared<fcl::Boxd>(g.dim.x, g.dim.y, g.dim.z);
          for (const auto& p : BoxCorners(0.5 * Eigen::Vector3d(g.dim.x, g.dim.y, g.dim.z), X_LS)) pts.push_back(p);
          break;
        }
        case urdf::Geometry::SPHERE: {
          const auto& g = static_cast<const urdf::Sphere&>(*c->geometry);
          s.geometry = std::make_shared<fcl::Sphered>(g.radius);
          for (const auto& p : BoxCorners(Eigen::Vector3d::Constant(g.radius), X_LS)) pts.push_back(p);
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& g = static_cast<const urdf::Cylinder&>(*c->geometry);
          s.geometry = std::make_shared<fcl::Cylinderd>(g.radius, g.length);
          for (const auto& p : BoxCorners(Eigen::Vector3d(g.radius, g.radius, 0.5 * g.length), X_LS)) pts.push_back(p);
          break;
        }
      }
      ol.shapes.push_back(s);
    }
    BoundingSphereOf(ol, pts);
    index[name] = AddLink(std::move(ol));
  }
  for (const auto& [name, j] : model->joints_) {
    OracleJoint oj;
    oj.name = prefix + name;
    oj.parent_link = index.at(j->parent_link_name);
    oj.child_link = index.at(j->child_link_name);
    oj.X_PJ = FromUrdf(j->parent_to_joint_origin_transform);
    oj.axis = Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z).normalized();
    switch (j->type) {
      case urdf::Joint::REVOLUTE:
        oj.kind = OracleJoint::kRevolute;
        oj.lower = j->limits->lower;
        oj.upper = j->limits->upper;
        break;
      case urdf::Joint::CONTINUOUS:
        oj.kind = OracleJoint::kRevolute;
        oj.lower = -M_PI;
        oj.upper = M_PI;
        break;
      case urdf::Joint::PRISMATIC:
        oj.kind = OracleJoint::kPrismatic;
        oj.lower = j->limits->lower;
        oj.upper = j->limits->upper;
        break;
      case urdf::Joint::FIXED:
        break;
      default:
        throw std::runtime_error("oracle: unsupported joint type in " + urdf);
    }
    if (j->mimic) {
      oj.mimic = prefix + j->mimic->joint_name;
      oj.multiplier = j->mimic->multiplier;
      oj.offset = j->mimic->offset;
    }
    links_[oj.child_link].parent_joint = static_cast<int>(joints_.size());
    joints_.push_back(oj);
  }
  links_[index.at(model->getRoot()->name)].X_W_root = X_WB;
  if (srdf.empty()) return;
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(srdf.c_str()) != tinyxml2::XML_SUCCESS) throw std::runtime_error("oracle: cannot parse " + srdf);
  for (auto* e = doc.RootElement()->FirstChildElement("disable_collisions"); e != nullptr;
       e = e->NextSiblingElement("disable_collisions")) {
    const char *a = e->Attribute("link1"), *b = e->Attribute("link2");
    if (a != nullptr && b != nullptr) DisablePair(prefix + a, prefix + b);
  }
}

void OracleScene::AddDescriptionRobot(const RobotInstance& inst, const std::string& prefix) {
  const RobotDescription& r = inst.robot;
  const int body = robots_++;
  std::map<std::string, int> index;
  for (const LinkDescription& l : r.links) {
    OracleLink ol;
    ol.name = prefix + l.name;
    ol.body = body;
    if (!l.collision.empty()) {
      ol.shapes.push_back({BvhOf(l.collision.vertices, l.collision.triangles), Eigen::Isometry3d::Identity()});
      BoundingSphereOf(ol, l.collision.vertices);
    }
    index[l.name] = AddLink(std::move(ol));
  }
  for (const JointDescription& j : r.joints) {
    OracleJoint oj;
    oj.name = prefix + j.name;
    oj.parent_link = index.at(j.parent_link);
    oj.child_link = index.at(j.child_link);
    oj.X_PJ.matrix() = j.X_PJ.matrix();
    oj.axis = j.axis.normalized();
    oj.lower = j.lower;
    oj.upper = j.upper;
    switch (j.type) {
      case JointType::kRevolute: oj.kind = OracleJoint::kRevolute; break;
      case JointType::kContinuous:
        oj.kind = OracleJoint::kRevolute;
        oj.lower = -M_PI;
        oj.upper = M_PI;
        break;
      case JointType::kPrismatic: oj.kind = OracleJoint::kPrismatic; break;
      default: oj.kind = OracleJoint::kFixed; break;
    }
    if (j.mimic) {
      oj.mimic = prefix + j.mimic->joint;
      oj.multiplier = j.mimic->multiplier;
      oj.offset = j.mimic->offset;
    }
    links_[oj.child_link].parent_joint = static_cast<int>(joints_.size());
    joints_.push_back(oj);
  }
  // The root: the one link no joint points to.
  for (const auto& [name, i] : index)
    if (links_[i].parent_joint < 0) links_[i].X_W_root.matrix() = inst.X_WB.matrix();
  for (const auto& [a, b] : r.disabled_pairs) DisablePair(prefix + a, prefix + b);
}

void OracleScene::AddMeshObstacle(const std::string& name, const TriangleMesh& mesh, const Eigen::Isometry3d& X_WO) {
  OracleLink ol;
  ol.name = name;
  ol.X_W_root = X_WO;
  ol.shapes.push_back({BvhOf(mesh.vertices, mesh.triangles), Eigen::Isometry3d::Identity()});
  BoundingSphereOf(ol, mesh.vertices);
  AddLink(std::move(ol));
}

void OracleScene::AddBoxObstacle(const std::string& name, const Eigen::Vector3d& size, const Eigen::Isometry3d& X_WO) {
  OracleLink ol;
  ol.name = name;
  ol.X_W_root = X_WO;
  ol.shapes.push_back({std::make_shared<fcl::Boxd>(size.x(), size.y(), size.z()), Eigen::Isometry3d::Identity()});
  BoundingSphereOf(ol, BoxCorners(0.5 * size, Eigen::Isometry3d::Identity()));
  AddLink(std::move(ol));
}

void OracleScene::AddShapeObstacle(const std::string& name, const std::vector<PrimitiveShape>& shapes,
                                   const Eigen::Isometry3d& X_WO) {
  OracleLink ol;
  ol.name = name;
  ol.X_W_root = X_WO;
  std::vector<Eigen::Vector3d> corners;
  for (const PrimitiveShape& sh : shapes) {
    // FCL's own solids from the description's numbers: a capsule's length is between the
    // centres of its caps in both (fcl::Capsule's lz), a cylinder's between its faces.
    std::shared_ptr<fcl::CollisionGeometryd> g;
    Eigen::Vector3d half;
    switch (sh.kind) {
      case ShapeKind::kBox:
        g = std::make_shared<fcl::Boxd>(sh.box_size.x(), sh.box_size.y(), sh.box_size.z());
        half = 0.5 * sh.box_size;
        break;
      case ShapeKind::kSphere:
        g = std::make_shared<fcl::Sphered>(sh.radius);
        half = Eigen::Vector3d::Constant(sh.radius);
        break;
      case ShapeKind::kCylinder:
        g = std::make_shared<fcl::Cylinderd>(sh.radius, sh.length);
        half = Eigen::Vector3d(sh.radius, sh.radius, 0.5 * sh.length);
        break;
      case ShapeKind::kCapsule:
        g = std::make_shared<fcl::Capsuled>(sh.radius, sh.length);
        half = Eigen::Vector3d(sh.radius, sh.radius, 0.5 * sh.length + sh.radius);
        break;
    }
    ol.shapes.push_back({g, sh.X_OS});
    for (const auto& p : BoxCorners(half, sh.X_OS)) corners.push_back(p);
  }
  BoundingSphereOf(ol, corners);
  AddLink(std::move(ol));
}

void OracleScene::AddDescriptionObstacle(const ObstacleDescription& o) {
  if (!o.mesh.empty()) {
    // The compiler tessellates the shapes of an obstacle that also has a mesh: so does the oracle.
    TriangleMesh m = o.mesh;
    for (const PrimitiveShape& sh : o.shapes) m.Append(TessellateShape(sh));
    AddMeshObstacle(o.name, m, o.X_WO);
  } else {
    AddShapeObstacle(o.name, o.shapes, o.X_WO);
  }
}

void OracleScene::DisablePair(const std::string& a, const std::string& b) {
  disabled_.insert({std::min(a, b), std::max(a, b)});
}

std::vector<int> OracleScene::MovingJointsToRoot(int link) const {
  std::vector<int> moving;
  for (int j = links_[link].parent_joint; j >= 0; j = links_[joints_[j].parent_link].parent_joint)
    if (joints_[j].kind != OracleJoint::kFixed) moving.push_back(j);
  return moving;
}

int OracleScene::GeometricParent(int link) const {
  for (int j = links_[link].parent_joint; j >= 0; j = links_[joints_[j].parent_link].parent_joint)
    if (links_[joints_[j].parent_link].sphere_radius >= 0) return joints_[j].parent_link;
  return -1;
}

void OracleScene::Finish(const std::vector<std::string>& dof_names) {
  // Configuration binding, by name.
  config_joint_.clear();
  for (OracleJoint& j : joints_) j.config_index = -1;
  for (const std::string& n : dof_names) {
    auto it = std::find_if(joints_.begin(), joints_.end(), [&](const OracleJoint& j) { return j.name == n; });
    if (it == joints_.end()) throw std::runtime_error("oracle: no joint named " + n);
    it->config_index = static_cast<int>(config_joint_.size());
    config_joint_.push_back(static_cast<size_t>(it - joints_.begin()));
  }
  for (OracleJoint& j : joints_) {
    if (j.mimic.empty()) {
      if (j.kind != OracleJoint::kFixed && j.config_index < 0)
        throw std::runtime_error("oracle: active joint " + j.name + " is not in the configuration");
      continue;
    }
    auto it = std::find_if(joints_.begin(), joints_.end(), [&](const OracleJoint& o) { return o.name == j.mimic; });
    if (it == joints_.end() || it->config_index < 0) throw std::runtime_error("oracle: bad mimic " + j.name);
    j.mimic_of = static_cast<int>(it - joints_.begin());
  }
  // Parents before children.
  link_order_.clear();
  std::vector<bool> placed(links_.size(), false);
  while (link_order_.size() < links_.size()) {
    const size_t before = link_order_.size();
    for (size_t i = 0; i < links_.size(); ++i) {
      if (placed[i]) continue;
      const int j = links_[i].parent_joint;
      if (j < 0 || placed[joints_[j].parent_link]) {
        placed[i] = true;
        link_order_.push_back(static_cast<int>(i));
      }
    }
    if (link_order_.size() == before) throw std::runtime_error("oracle: kinematic loop");
  }
  // Pairs: links with geometry on different rigid bodies, minus adjacent and disabled ones.
  pairs_.clear();
  for (size_t a = 0; a < links_.size(); ++a) {
    for (size_t b = a + 1; b < links_.size(); ++b) {
      const OracleLink &la = links_[a], &lb = links_[b];
      if (la.sphere_radius < 0 || lb.sphere_radius < 0) continue;
      // The moving joints between them: those on one root path and not on the other (on one
      // tree), or all of both (different trees, each rooted in the world).
      std::vector<int> ma = MovingJointsToRoot(static_cast<int>(a)), mb = MovingJointsToRoot(static_cast<int>(b));
      if (la.body >= 0 && la.body == lb.body) {
        std::vector<int> sa = ma, sb = mb, diff;
        std::sort(sa.begin(), sa.end());
        std::sort(sb.begin(), sb.end());
        std::set_symmetric_difference(sa.begin(), sa.end(), sb.begin(), sb.end(), std::back_inserter(diff));
        if (diff.empty()) continue;  // one rigid body
        if (exclude_adjacent_ && (GeometricParent(static_cast<int>(a)) == static_cast<int>(b) ||
                                  GeometricParent(static_cast<int>(b)) == static_cast<int>(a)))
          continue;
      } else if (ma.empty() && mb.empty()) {
        continue;  // both fixed in the world
      }
      if (disabled_.count({std::min(la.name, lb.name), std::max(la.name, lb.name)})) continue;
      pairs_.emplace_back(static_cast<int>(a), static_cast<int>(b));
    }
  }
}

void OracleScene::LinkPoses(const Eigen::VectorXd& q, std::vector<Eigen::Isometry3d>& X) const {
  X.resize(links_.size());
  for (int i : link_order_) {
    const OracleLink& l = links_[i];
    if (l.parent_joint < 0) {
      X[i] = l.X_W_root;
      continue;
    }
    const OracleJoint& j = joints_[l.parent_joint];
    double v = 0;
    if (j.mimic_of >= 0)
      v = j.multiplier * q[joints_[j.mimic_of].config_index] + j.offset;
    else if (j.config_index >= 0)
      v = q[j.config_index];
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    if (j.kind == OracleJoint::kRevolute) motion.linear() = Eigen::AngleAxisd(v, j.axis).toRotationMatrix();
    if (j.kind == OracleJoint::kPrismatic) motion.translation() = v * j.axis;
    // URDF: the child link frame is the joint frame after the joint's motion.
    X[i] = X[j.parent_link] * j.X_PJ * motion;
  }
}

void OracleScene::PoseObjects(const std::vector<Eigen::Isometry3d>& X) const {
  if (objects_.size() != links_.size()) {
    objects_.assign(links_.size(), {});
    for (size_t l = 0; l < links_.size(); ++l)
      for (const OracleShape& s : links_[l].shapes)
        objects_[l].push_back(std::make_shared<fcl::CollisionObjectd>(s.geometry, fcl::Transform3d::Identity()));
  }
  for (size_t l = 0; l < links_.size(); ++l)
    for (size_t k = 0; k < links_[l].shapes.size(); ++k) {
      objects_[l][k]->setTransform(fcl::Transform3d((X[l] * links_[l].shapes[k].X_LS).matrix()));
      objects_[l][k]->computeAABB();
    }
}

bool OracleScene::PairCollides(const std::vector<Eigen::Isometry3d>& X, int a, int b) const {
  const OracleLink &la = links_[a], &lb = links_[b];
  // Bounding spheres first, then world AABBs: disjoint ones cannot hold touching shapes.
  if ((X[a] * la.sphere_center - X[b] * lb.sphere_center).norm() > la.sphere_radius + lb.sphere_radius) return false;
  for (const auto& oa : objects_[a]) {
    for (const auto& ob : objects_[b]) {
      if (!oa->getAABB().overlap(ob->getAABB())) continue;
      fcl::CollisionRequestd req;
      fcl::CollisionResultd res;
      if (fcl::collide(oa.get(), ob.get(), req, res) > 0) return true;
    }
  }
  return false;
}

std::optional<std::pair<int, int>> OracleScene::Collision(const Eigen::VectorXd& q) const {
  thread_local std::vector<Eigen::Isometry3d> X;
  LinkPoses(q, X);
  PoseObjects(X);
  for (const auto& [a, b] : pairs_)
    if (PairCollides(X, a, b)) return std::make_pair(a, b);
  return std::nullopt;
}

bool OracleScene::LinkCollides(const Eigen::VectorXd& q, int link) const {
  thread_local std::vector<Eigen::Isometry3d> X;
  LinkPoses(q, X);
  PoseObjects(X);
  for (const auto& [a, b] : pairs_)
    if ((a == link || b == link) && PairCollides(X, a, b)) return true;
  return false;
}

}  // namespace adcc::oracle
