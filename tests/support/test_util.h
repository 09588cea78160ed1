// Helpers shared by the tests: test data paths, shared-model lookup with clean skipping.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "adcc/base/logger.h"
#include "adcc/base/types.h"
#include "adcc/scene/compiled_scene.h"
#include "adcc/scene/load_options.h"

namespace adcc::test {

/// A Logger that keeps every message, as "LEVEL: message".
class RecordingLogger final : public Logger {
 public:
  void Log(LogLevel level, std::string_view message) const override {
    std::lock_guard<std::mutex> lock(mutex_);
    lines_.push_back(std::string(LogLevelName(level)) + ": " + std::string(message));
  }
  std::vector<std::string> lines() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return lines_;
  }

 private:
  mutable std::mutex mutex_;
  mutable std::vector<std::string> lines_;
};

/// A pure translation, for placing test geometry.
inline Pose Translation(double x, double y, double z) {
  Pose X = Pose::Identity();
  X.translation() = Vec3(x, y, z);
  return X;
}

inline std::string DataPath(const std::string& name) { return std::string(ADCC_TEST_DATA_DIR) + "/" + name; }

/// `../shared/models/<name>`, or "" when the shared folder is absent.
std::string SharedModel(const std::string& name);

/// LoadOptions with models_dir = the shared models folder ($ADCC_SHARED_MODELS, else
/// ADCC_SHARED_DIR/models; "" when absent, so the builtin scenes fall back to procedural robots).
LoadOptions SharedModelsOptions();

/// Runs the adcc CLI with `args`; returns exit status, fills stdout (stderr is kept apart).
int RunCli(const std::string& args, std::string* out, std::string* err = nullptr);

/// Scale factor for randomized tests: 1 in CI, larger when ADCC_LONG_SAMPLES is set.
int SampleScale();

/// Where a vertex of the last moving robot link of `scene` is at configuration q (world frame):
/// a point the robot certainly reaches there, e.g. to put an obstacle in a segment's way.
/// nullopt when the scene has no moving robot link.
std::optional<Vec3> MovingLinkVertexAt(const CompiledScene& scene, const Config& q);

}  // namespace adcc::test

namespace adcc::test {

/// Expects `fn` to throw exactly exception type E with a message containing every part.
template <typename E, typename Fn>
void ExpectThrowWith(Fn fn, const std::vector<std::string>& parts) {
  try {
    fn();
    ADD_FAILURE() << "expected an exception";
  } catch (const E& e) {
    for (const std::string& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
  }
}

}  // namespace adcc::test

/// Skips the test cleanly when a shared model is missing.
#define ADCC_REQUIRE_SHARED_MODEL(var, name)                                  \
  const std::string var = ::adcc::test::SharedModel(name);                   \
  if (var.empty()) GTEST_SKIP() << "../shared/models/" << name << " is absent"

#include "adcc/scene/scene_description.h"

namespace adcc::test {

/// A planar arm built in code: `n` revolute joints about z, links of `length` along x, each a
/// box of `length` x `width` x `width` centred on its link. Joint i sits at the end of link
/// i-1; the base link (a small cube) is fixed at the origin.
RobotDescription MakePlanarArm(int n, double length, double width, const std::string& name = "arm");

/// A robot of one joint "j": an empty base link and the link "tip" (`tip`, in its link frame)
/// that the joint of `type` turns about or slides along `axis` (joint frame = base frame), within
/// [lower, upper]. Named `name`, source "test:<name>".
RobotDescription MakeOneJointRobot(const std::string& name, TriangleMesh tip, JointType type, const Vec3& axis,
                                   double lower, double upper);

/// A scene: the arm of MakePlanarArm plus a box obstacle of `size` at `center`.
SceneDescription MakeArmAndBox(int n, const Vec3& center, const Vec3& size);

/// A grazing contact: the one-link arm (length 1, width 0.1) and, per angle phi of `angles`, a
/// slab whose near face is the plane tangent to the circle of the link's far corners at joint
/// angle phi, `gap` beyond it (0: touching there). At epsilon 0 with no budget, a segment
/// through phi never ends on its own. One angle names the slab "slab", several "slab i".
SceneDescription MakeGrazingSlabs(const std::vector<double>& angles, double gap);

}  // namespace adcc::test
