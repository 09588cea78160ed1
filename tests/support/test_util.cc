#include "test_util.h"

#include <cmath>

#include "adcc/kinematics/forward_kinematics.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace adcc::test {

std::string SharedModel(const std::string& name) {
  const char* env = std::getenv("ADCC_SHARED_MODELS");
  const std::string root = env != nullptr ? std::string(env) : std::string(ADCC_SHARED_DIR) + "/models";
  const std::string p = root + "/" + name;
  return std::filesystem::exists(p) ? p : "";
}

LoadOptions SharedModelsOptions() {
  LoadOptions o;
  o.models_dir = ModelsDirFromEnvironment(std::string(ADCC_SHARED_DIR) + "/models");
  return o;
}

int RunCli(const std::string& args, std::string* out, std::string* err) {
  const std::string err_file = std::filesystem::temp_directory_path() /
                               ("adcc_cli_err_" + std::to_string(::getpid()) + ".txt");
  const std::string cmd = std::string(ADCC_CLI_PATH) + " " + args + " 2>" + err_file;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return -1;
  std::string text;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) text.append(buf.data(), n);
  const int status = ::pclose(pipe);
  if (out != nullptr) *out = text;
  if (err != nullptr) {
    std::ifstream f(err_file);
    std::stringstream ss;
    ss << f.rdbuf();
    *err = ss.str();
  }
  std::filesystem::remove(err_file);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int SampleScale() {
  const char* env = std::getenv("ADCC_LONG_SAMPLES");
  return env != nullptr ? std::max(1, std::atoi(env)) : 1;
}

}  // namespace adcc::test

#include "adcc/geometry/shapes.h"

namespace adcc::test {

RobotDescription MakeOneJointRobot(const std::string& name, TriangleMesh tip, JointType type, const Vec3& axis,
                                   double lower, double upper) {
  RobotDescription r;
  r.name = name;
  r.source = "test:" + name;
  r.root_link = "base";
  r.links.push_back({"base", TriangleMesh{}});
  r.links.push_back({"tip", std::move(tip)});
  JointDescription j;
  j.name = "j";
  j.type = type;
  j.parent_link = "base";
  j.child_link = "tip";
  j.axis = axis;
  j.lower = lower;
  j.upper = upper;
  r.joints.push_back(j);
  return r;
}

RobotDescription MakePlanarArm(int n, double length, double width, const std::string& name) {
  RobotDescription r;
  r.name = name;
  r.source = "test:" + name;
  r.root_link = "base";
  LinkDescription base{"base", MakeBox(Vec3::Constant(width))};
  r.links.push_back(base);
  for (int i = 0; i < n; ++i) {
    LinkDescription l;
    l.name = "link" + std::to_string(i + 1);
    l.collision = MakeBox(Vec3(length, width, width));
    l.collision.Transform(Pose(Eigen::Translation3d(0.5 * length, 0, 0)));
    r.links.push_back(l);
    JointDescription j;
    j.name = "joint" + std::to_string(i + 1);
    j.type = JointType::kRevolute;
    j.parent_link = i == 0 ? "base" : "link" + std::to_string(i);
    j.child_link = l.name;
    j.X_PJ = Pose(Eigen::Translation3d(i == 0 ? 0.0 : length, 0, 0));
    j.axis = Vec3::UnitZ();
    j.lower = -M_PI;
    j.upper = M_PI;
    r.joints.push_back(j);
  }
  return r;
}

SceneDescription MakeArmAndBox(int n, const Vec3& center, const Vec3& size) {
  SceneDescription s;
  s.name = "arm_and_box";
  s.source = "test:arm_and_box";
  s.robots.push_back({MakePlanarArm(n, 1.0, 0.1), Pose::Identity(), false});
  ObstacleDescription box{"box", MakeBox(size), Pose(Eigen::Translation3d(center))};
  s.obstacles.push_back(box);
  return s;
}

SceneDescription MakeGrazingSlabs(const std::vector<double>& angles, double gap) {
  SceneDescription d;
  d.robots.push_back({MakePlanarArm(1, 1.0, 0.1), Pose::Identity(), false});
  const double R = std::hypot(1.0, 0.05);  // distance of the link's far corners from the axis
  for (size_t i = 0; i < angles.size(); ++i) {
    Pose X = Pose::Identity();
    X.linear() = Eigen::AngleAxisd(angles[i] + std::atan2(0.05, 1.0), Vec3::UnitZ()).toRotationMatrix();
    X.translation() = X.linear() * Vec3(R + gap + 0.5, 0, 0);
    d.obstacles.push_back(
        {angles.size() == 1 ? "slab" : "slab " + std::to_string(i), MakeBox(Vec3(1.0, 2.0, 0.5)), X});
  }
  return d;
}

std::optional<Vec3> MovingLinkVertexAt(const CompiledScene& scene, const Config& q) {
  std::vector<Pose> X;
  ForwardKinematics(scene, q.data(), X);
  const flat::ObjectRecord* link = nullptr;
  for (const auto& ob : scene.objects())
    if (ob.kind == int32_t(flat::ObjectKind::kRobotLink) && ob.motion_count > 0 && ob.vertex_count > 0) link = &ob;
  if (link == nullptr) return std::nullopt;
  return X[link->frame] * AsVec3(scene.vertices(*link)[0].p);
}

}  // namespace adcc::test
