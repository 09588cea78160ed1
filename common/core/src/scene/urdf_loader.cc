#include "adcc/scene/urdf_loader.h"

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "adcc/base/errors.h"
#include "adcc/base/format.h"
#include "adcc/base/logger.h"
#include "adcc/base/utf8.h"
#include "adcc/geometry/mesh_io.h"
#include "adcc/geometry/shapes.h"
#include "adcc/scene/file_source.h"
#include "scene/detail/load_context.h"
#include "scene/detail/robot_xml.h"

namespace adcc {
namespace {

using internal::ParseRobotXml;
using internal::ReadTextFile;

namespace fs = std::filesystem;

std::string Quote(const std::string& s) { return "'" + s + "'"; }

// urdfdom reports why it rejected a file, and its warnings, only through console_bridge's one
// process-wide output handler. So each parse swaps in a capturing handler and restores the
// previous one afterwards: the reason goes into the exception, warnings to the caller's Logger,
// nothing to stderr. The handler is global state, so a process-wide mutex serialises parse +
// capture + restore: concurrent loads on several threads must not restore each other's handler
// or capture each other's messages. (Only this short XML parse is serialised; meshes load in
// parallel.) Code outside adcc that logs through console_bridge during the parse lands here too.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      if (!errors.empty()) errors += "; ";
      errors += text;
    } else {
      warnings.push_back(text);
    }
  }
  std::string errors;
  std::vector<std::string> warnings;
};

urdf::ModelInterfaceSharedPtr ParseWithUrdfdom(const std::string& xml, const std::string& source, const Logger* logger,
                                               std::string* errors) {
  static std::mutex mutex;
  CapturingHandler handler;
  urdf::ModelInterfaceSharedPtr model;
  {
    std::lock_guard<std::mutex> lock(mutex);
    console_bridge::useOutputHandler(&handler);
    try {
      model = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      handler.errors += (handler.errors.empty() ? "" : "; ") + std::string(e.what());
      model.reset();
    } catch (...) {
      console_bridge::restorePreviousOutputHandler();
      throw;
    }
    console_bridge::restorePreviousOutputHandler();
  }
  // The logger runs outside the lock: it is the caller's code.
  for (const std::string& w : handler.warnings) Log(logger, LogLevel::kWarn, ValidUtf8(source + ": urdfdom: " + w));
  *errors = handler.errors;
  return model;
}

void ParseXml(tinyxml2::XMLDocument& doc, const std::string& text, const std::string& source) {
  if (doc.Parse(text.data(), text.size()) == tinyxml2::XML_SUCCESS) return;
  // "XML_ERROR_MISMATCHED_ELEMENT" -> "mismatched element"; ErrorStr() repeats the name and
  // line before its detail ("... Line number=3: XMLElement name=link"), keep only the detail.
  std::string what = doc.ErrorName();
  if (what.rfind("XML_ERROR_", 0) == 0) what = what.substr(10);
  for (char& c : what)
    c = c == '_' ? ' ' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const std::string detail = doc.ErrorStr();
  const size_t colon = detail.find(": ", detail.find("Line number="));
  if (colon != std::string::npos) what += " (" + detail.substr(colon + 2) + ")";
  throw RobotModelError(
      source, "", "XML syntax error at line " + std::to_string(doc.ErrorLineNum()) + ": " + what);
}

// ---- mesh path resolution (see LoadOptions) ----

// Candidate files for a URDF mesh filename, most specific first. Only lexical path operations
// and files.Absolute: the same candidates come out for a bundle as for the disk it was made from.
std::vector<fs::path> MeshCandidates(const std::string& filename, const std::string& base_dir,
                                     const LoadOptions& search, const FileSource& files) {
  std::vector<fs::path> out;
  const fs::path base = base_dir.empty() ? fs::path(".") : fs::path(base_dir);
  static const std::string kPackage = "package://";
  static const std::string kFile = "file://";
  if (filename.rfind(kPackage, 0) == 0) {
    const std::string rest_all = filename.substr(kPackage.size());
    const size_t slash = rest_all.find('/');
    const std::string package = rest_all.substr(0, slash);
    const std::string rest = slash == std::string::npos ? "" : rest_all.substr(slash + 1);
    // Explicit search paths: a workspace holding the package (P/NAME/rest) or the package
    // folder itself (P/rest).
    for (const std::string& root : search.package_paths) {
      out.push_back(fs::path(root) / package / rest);
      out.push_back(fs::path(root) / rest);
    }
    // The URDF usually lives inside its own package (NAME/urdf/robot.urdf), or beside it in a
    // workspace: walk up from the URDF's folder, to "/" on the disk or to the root ("") of a
    // relative (in-memory) tree.
    std::string dir = files.Absolute(base.string());
    if (dir == ".") dir.clear();
    for (;;) {
      const fs::path d(dir);
      if (!dir.empty() && d.filename() == package) out.push_back(d / rest);
      out.push_back(d / package / rest);
      if (dir.empty() || dir == "/") break;
      dir = d.parent_path().string();
    }
    for (const std::string& root : search.fallback_package_paths) {
      out.push_back(fs::path(root) / package / rest);
      out.push_back(fs::path(root) / rest);
    }
    return out;
  }
  std::string plain = filename;
  if (plain.rfind(kFile, 0) == 0) plain = plain.substr(kFile.size());
  const fs::path p(plain);
  if (p.is_absolute()) return {p};
  out.push_back(base / p);
  for (const std::string& root : search.package_paths) out.push_back(fs::path(root) / p);
  return out;
}

std::string ResolveMesh(const std::string& filename, const std::string& base_dir, const LoadOptions& search,
                        const FileSource& files, const std::string& source, const std::string& element) {
  const std::vector<fs::path> candidates = MeshCandidates(filename, base_dir, search, files);
  std::string searched;
  for (const fs::path& c : candidates) {
    if (files.Exists(c.string())) return c.lexically_normal().string();
    if (!searched.empty()) searched += ", ";
    searched += c.lexically_normal().string();
  }
  throw MeshError(source, element,
                  "mesh " + Quote(filename) + " not found (searched: " + searched + ")");
}

// ---- conversions ----

Pose ToPose(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  Pose X = Pose::Identity();
  X.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  X.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  return X;
}

Vec3 ToVec3(const urdf::Vector3& v) { return Vec3(v.x, v.y, v.z); }

std::string Num(double v) { return FormatNumber(v); }

std::string VecText(const Vec3& v) { return "(" + Num(v.x()) + " " + Num(v.y()) + " " + Num(v.z()) + ")"; }

TriangleMesh CollisionMesh(const urdf::Collision& collision, const std::string& source, const std::string& element,
                           const std::string& base_dir, const LoadOptions& search, const FileSource& files) {
  if (!collision.geometry) throw RobotModelError(source, element, "collision has no <geometry>");
  const urdf::Geometry& g = *collision.geometry;
  // The shape constructors throw std::invalid_argument for non-positive sizes; report those
  // against the URDF element instead.
  try {
    switch (g.type) {
      case urdf::Geometry::BOX: {
        const Vec3 size = ToVec3(static_cast<const urdf::Box&>(g).dim);
        return MakeBox(size);
      }
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(g);
        return MakeCylinder(c.radius, c.length);
      }
      case urdf::Geometry::SPHERE:
        return MakeSphere(static_cast<const urdf::Sphere&>(g).radius);
      case urdf::Geometry::MESH: {
        const auto& m = static_cast<const urdf::Mesh&>(g);
        const std::string path = ResolveMesh(m.filename, base_dir, search, files, source, element);
        try {
          return LoadMesh(files, path, ToVec3(m.scale));
        } catch (const MeshError& e) {
          throw MeshError(source, element, "mesh " + Quote(m.filename) + ": " + e.what());
        }
      }
    }
  } catch (const std::invalid_argument& e) {
    throw RobotModelError(source, element, e.what());
  }
  throw RobotModelError(source, element, "unknown geometry type " + std::to_string(g.type));
}

// Joint types adcc handles, by URDF name. The pre-check on the raw XML gives a precise
// message for planar/floating joints instead of urdfdom's silence about them.
// Limits on the tree, checked on the XML before urdfdom sees it: urdfdom frees its tree by
// recursion (one stack frame chain per level), as the compiler walks it, so a chain of tens of
// thousands of links would overflow the stack of the thread loading it (in adccd, an upload).
// Real robots are far inside both: tens of links, chains of under 20.
constexpr size_t kMaxLinks = 4096;
constexpr size_t kMaxChainDepth = 1024;

void CheckTreeSize(const tinyxml2::XMLElement& root, size_t links, const std::string& source) {
  if (links > kMaxLinks)
    throw RobotModelError(source, "",
                          std::to_string(links) + " links; at most " + std::to_string(kMaxLinks) + " are loaded");
  std::map<std::string, std::string> parent_of;  // child link -> parent link (the first joint naming it)
  for (const auto* e = root.FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
    const auto* p = e->FirstChildElement("parent");
    const auto* c = e->FirstChildElement("child");
    if (p && c && p->Attribute("link") && c->Attribute("link"))
      parent_of.emplace(c->Attribute("link"), p->Attribute("link"));
  }
  std::map<std::string, size_t> depth;  // memo: links above each link
  for (const auto& [leaf, unused] : parent_of) {
    std::vector<std::string> up;  // from `leaf` up to a link of known depth or the root
    std::string at = leaf;
    while (!depth.count(at) && parent_of.count(at) && up.size() <= parent_of.size()) {  // a cycle stops too
      up.push_back(at);
      at = parent_of.at(at);
    }
    size_t d = depth.count(at) ? depth.at(at) : 0;
    for (auto it = up.rbegin(); it != up.rend(); ++it) depth[*it] = ++d;
    if (d > kMaxChainDepth)
      throw RobotModelError(source, "link " + Quote(leaf),
                            "kinematic chain of more than " + std::to_string(kMaxChainDepth) +
                                " joints above it; deeper chains are not loaded");
  }
}

void CheckJointType(const tinyxml2::XMLElement& joint, const std::string& source) {
  const char* name = joint.Attribute("name");
  const char* type = joint.Attribute("type");
  const std::string element = "joint " + Quote(name ? name : "?");
  if (type == nullptr) throw RobotModelError(source, element, "joint has no type attribute");
  const std::string t = type;
  if (t == "revolute" || t == "continuous" || t == "prismatic" || t == "fixed") return;
  if (t == "planar" || t == "floating")
    throw RobotModelError(
        source, element,
        "joint type " + t + " is not supported (only revolute, continuous, prismatic, fixed)");
  throw RobotModelError(
      source, element,
      "unknown joint type " + Quote(t) + " (expected revolute, continuous, prismatic or fixed)");
}

}  // namespace

namespace internal {

// URDF and SRDF both have a <robot> root element.
const tinyxml2::XMLElement* ParseRobotXml(tinyxml2::XMLDocument& doc, const std::string& text,
                                         const std::string& source) {
  ParseXml(doc, text, source);
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (root == nullptr || std::string(root->Name()) != "robot")
    throw RobotModelError(source, "",
                          std::string("expected root element <robot>, got <") +
                              (root ? root->Name() : "nothing") + ">");
  return root;
}

std::string ReadTextFile(const FileSource& files, const std::string& path, const char* what) {
  if (!files.Exists(path)) throw RobotModelError(path, "", std::string(what) + " file not found");
  std::optional<std::string> text = files.Read(path);
  if (!text) throw RobotModelError(path, "", std::string(what) + " file cannot be read");
  return std::move(*text);
}

}  // namespace internal

LoadOptions WithSearch(const MeshSearchPath& search) {
  LoadOptions o;
  o.package_paths = search.package_paths;
  return o;
}

RobotDescription LoadUrdfString(const std::string& xml, const std::string& source,
                                const std::string& base_dir, const MeshSearchPath& search) {
  return LoadUrdfString(xml, source, base_dir, WithSearch(search));
}

RobotDescription LoadUrdfString(const std::string& xml, const std::string& source, const std::string& base_dir,
                                const LoadOptions& options) {
  const FileSource& files = internal::FilesOf(options);
  // tinyxml2 first: it reports syntax errors with a line number, and it keeps the file's
  // element order, which urdfdom's maps lose (the configuration order follows the file).
  tinyxml2::XMLDocument doc;
  const tinyxml2::XMLElement* root = ParseRobotXml(doc, xml, source);
  std::vector<std::string> link_order, joint_order;
  for (const auto* e = root->FirstChildElement("link"); e; e = e->NextSiblingElement("link"))
    link_order.push_back(e->Attribute("name") ? e->Attribute("name") : "");
  for (const auto* e = root->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
    CheckJointType(*e, source);
    joint_order.push_back(e->Attribute("name") ? e->Attribute("name") : "");
  }
  CheckTreeSize(*root, link_order.size(), source);

  std::string urdfdom_errors;
  const urdf::ModelInterfaceSharedPtr model = ParseWithUrdfdom(xml, source, options.logger, &urdfdom_errors);
  if (!model)
    throw RobotModelError(source, "",
                          "urdfdom rejected the robot" +
                              (urdfdom_errors.empty() ? std::string() : ": " + urdfdom_errors));

  // Names come from the file: made valid UTF-8 here, the same way everywhere (SRDF pairs too),
  // so they still match one another.
  RobotDescription robot;
  robot.name = ValidUtf8(model->getName());
  robot.source = ValidUtf8(source);
  if (model->getRoot()) robot.root_link = ValidUtf8(model->getRoot()->name);

  for (const std::string& link_name : link_order) {
    const urdf::LinkConstSharedPtr link = model->getLink(link_name);
    if (!link)
      throw RobotModelError(source, "link " + Quote(link_name), "link missing after parsing");
    LinkDescription out;
    out.name = ValidUtf8(link_name);
    for (size_t i = 0; i < link->collision_array.size(); ++i) {
      const urdf::CollisionSharedPtr& c = link->collision_array[i];
      const std::string element = "link " + Quote(link_name) + " collision " + std::to_string(i);
      const TriangleMesh mesh = CollisionMesh(*c, source, element, base_dir, options, files);
      out.collision.Append(mesh, ToPose(c->origin));  // collision origin: X_LinkCollision
    }
    robot.links.push_back(std::move(out));
  }

  for (const std::string& joint_name : joint_order) {
    const urdf::JointConstSharedPtr j = model->getJoint(joint_name);
    const std::string element = "joint " + Quote(joint_name);
    if (!j) throw RobotModelError(source, element, "joint missing after parsing");
    JointDescription out;
    out.name = ValidUtf8(joint_name);
    out.parent_link = ValidUtf8(j->parent_link_name);
    out.child_link = ValidUtf8(j->child_link_name);
    out.X_PJ = ToPose(j->parent_to_joint_origin_transform);
    switch (j->type) {
      case urdf::Joint::REVOLUTE:
        out.type = JointType::kRevolute;
        break;
      case urdf::Joint::CONTINUOUS:
        out.type = JointType::kContinuous;
        break;
      case urdf::Joint::PRISMATIC:
        out.type = JointType::kPrismatic;
        break;
      case urdf::Joint::FIXED:
        out.type = JointType::kFixed;
        break;
      default:
        throw RobotModelError(
            source, element,
            "joint type " + std::to_string(j->type) +
                " is not supported (only revolute, continuous, prismatic, fixed)");
    }
    if (out.type != JointType::kFixed) {
      const Vec3 axis = ToVec3(j->axis);
      if (!axis.allFinite() || axis.norm() == 0.0)
        throw RobotModelError(source, element,
                              "joint axis must be a non-zero vector, got " + VecText(axis));
      out.axis = axis.normalized();
    }
    if (out.type == JointType::kContinuous) {
      out.lower = -M_PI;
      out.upper = M_PI;
    } else if (out.type == JointType::kRevolute || out.type == JointType::kPrismatic) {
      if (!j->limits) throw RobotModelError(source, element, "joint needs a <limit lower= upper=>");
      out.lower = j->limits->lower;
      out.upper = j->limits->upper;
      if (!std::isfinite(out.lower) || !std::isfinite(out.upper) || out.lower > out.upper)
        throw RobotModelError(source, element,
                              "joint limits must be finite with lower <= upper, got lower=" +
                                  Num(out.lower) + " upper=" + Num(out.upper));
    }
    if (j->mimic) {
      if (!model->getJoint(j->mimic->joint_name))
        throw RobotModelError(source, element,
                              "mimic names unknown joint " + Quote(j->mimic->joint_name));
      out.mimic = MimicDescription{ValidUtf8(j->mimic->joint_name), j->mimic->multiplier, j->mimic->offset};
    }
    robot.joints.push_back(std::move(out));
  }
  return robot;
}

RobotDescription LoadUrdfFile(const std::string& path, const MeshSearchPath& search) {
  return LoadUrdfFile(path, WithSearch(search));
}

RobotDescription LoadUrdfFile(const std::string& path, const LoadOptions& options) {
  const std::string xml = ReadTextFile(internal::FilesOf(options), path, "URDF");
  std::string base_dir = fs::path(path).parent_path().string();
  if (base_dir.empty()) base_dir = ".";
  return LoadUrdfString(xml, path, base_dir, options);
}

void ApplySrdfFile(const std::string& path, RobotDescription& robot, const LoadOptions& options) {
  const std::string text = ReadTextFile(internal::FilesOf(options), path, "SRDF");
  tinyxml2::XMLDocument doc;
  const tinyxml2::XMLElement* root = ParseRobotXml(doc, text, path);
  auto has_link = [&](const std::string& name) {
    for (const LinkDescription& l : robot.links)
      if (l.name == name) return true;
    return false;
  };
  auto has_pair = [&](const std::string& a, const std::string& b) {
    for (const auto& [x, y] : robot.disabled_pairs)
      if ((x == a && y == b) || (x == b && y == a)) return true;
    return false;
  };
  std::set<std::string> unknown_links;
  size_t skipped = 0;
  for (const auto* e = root->FirstChildElement("disable_collisions"); e;
       e = e->NextSiblingElement("disable_collisions")) {
    const char* a_raw = e->Attribute("link1");
    const char* b_raw = e->Attribute("link2");
    if (a_raw == nullptr || b_raw == nullptr)
      throw RobotModelError(path, "disable_collisions at line " + std::to_string(e->GetLineNum()),
                            "expected attributes link1 and link2");
    const std::string a = ValidUtf8(a_raw), b = ValidUtf8(b_raw);  // as the URDF's link names
    // Reduced models (fetch here) drop links their SRDF still names: skip, do not fail.
    const std::string* unknown = !has_link(a) ? &a : !has_link(b) ? &b : nullptr;
    if (unknown != nullptr) {
      unknown_links.insert(*unknown);
      ++skipped;
      continue;
    }
    if (!has_pair(a, b)) robot.disabled_pairs.emplace_back(a, b);
  }
  // One line per file, not one per pair: a reduced model can skip dozens.
  if (!unknown_links.empty()) {
    std::string names;
    for (const auto& n : unknown_links) names += (names.empty() ? "'" : ", '") + n + "'";
    Log(options.logger, LogLevel::kWarn,
        ValidUtf8(path + ": skipped " + std::to_string(skipped) + " disable_collisions naming unknown links " + names));
  }
}

}  // namespace adcc
