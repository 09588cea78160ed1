#include "adcc/kinematics/forward_kinematics.h"

#include <gtest/gtest.h>

#include "adcc/scene/scene_compiler.h"
#include "test_util.h"

namespace adcc {
namespace {

// Planar 3R arm, unit links: the hand-computed pose of link i is a rotation by
// theta_1 + ... + theta_i at the end of link i-1.
TEST(ForwardKinematics, Planar3RKnownAnswers) {
  SceneDescription d;
  d.robots.push_back({test::MakePlanarArm(3, 1.0, 0.1), Pose::Identity(), false});
  const CompiledScene scene = CompileScene(d);
  ASSERT_EQ(scene.dof(), 3u);
  const double t1 = 0.3, t2 = -1.1, t3 = 2.0;
  Config q(3);
  q << t1, t2, t3;
  std::vector<Pose> X_WF;
  ForwardKinematics(scene, q.data(), X_WF);
  const int link3 = scene.find_object("link3");
  ASSERT_GE(link3, 0);
  const Pose& X_W3 = ObjectPose(scene, X_WF, link3);
  const Vec3 expected_origin(std::cos(t1) + std::cos(t1 + t2), std::sin(t1) + std::sin(t1 + t2), 0);
  EXPECT_LT((X_W3.translation() - expected_origin).norm(), 1e-12);
  const Mat3 expected_R = Eigen::AngleAxisd(t1 + t2 + t3, Vec3::UnitZ()).toRotationMatrix();
  EXPECT_LT((X_W3.linear() - expected_R).norm(), 1e-12);
  // The tip of link 3 (x = 1 in its frame).
  const Vec3 tip = X_W3 * Vec3(1, 0, 0);
  EXPECT_NEAR(tip.x(), std::cos(t1) + std::cos(t1 + t2) + std::cos(t1 + t2 + t3), 1e-12);
  EXPECT_NEAR(tip.y(), std::sin(t1) + std::sin(t1 + t2) + std::sin(t1 + t2 + t3), 1e-12);
}

TEST(ForwardKinematics, PrismaticAndMimicAndBasePose) {
  RobotDescription r = test::MakePlanarArm(2, 1.0, 0.1);
  r.joints[1].type = JointType::kPrismatic;  // link2 slides along x of link1's end
  r.joints[1].axis = Vec3::UnitX();
  r.joints[1].lower = 0.0;
  r.joints[1].upper = 0.5;
  // A third link that mimics joint1 with factor -2 and offset 0.1.
  LinkDescription l3{"link3", r.links[1].collision};
  r.links.push_back(l3);
  JointDescription j3 = r.joints[0];
  j3.name = "joint3";
  j3.parent_link = "link2";
  j3.child_link = "link3";
  j3.X_PJ = Pose(Eigen::Translation3d(1.0, 0, 0));
  j3.mimic = MimicDescription{"joint1", -2.0, 0.1};
  r.joints.push_back(j3);
  SceneDescription d;
  const Pose X_WB = PoseFromXyzRpy(Vec3(1, 2, 3), Vec3(0, 0, M_PI / 2));
  d.robots.push_back({r, X_WB, false});
  const CompiledScene scene = CompileScene(d);
  ASSERT_EQ(scene.dof(), 2u);  // the mimic joint adds no dof
  Config q(2);
  q << 0.4, 0.25;
  std::vector<Pose> X_WF;
  ForwardKinematics(scene, q.data(), X_WF);
  const Pose& X_W3 = ObjectPose(scene, X_WF, scene.find_object("link3"));
  // In the base frame: link2 origin at R(0.4) * (1 + 0.25, 0); link3 at link2 + R(0.4) * (1, 0).
  const Mat3 R1 = Eigen::AngleAxisd(0.4, Vec3::UnitZ()).toRotationMatrix();
  const Vec3 p_B3 = R1 * Vec3(2.25, 0, 0);
  EXPECT_LT((X_W3.translation() - X_WB * p_B3).norm(), 1e-12);
  const Mat3 R_B3 = Eigen::AngleAxisd(0.4 + (-2.0 * 0.4 + 0.1), Vec3::UnitZ()).toRotationMatrix();
  EXPECT_LT((X_W3.linear() - X_WB.linear() * R_B3).norm(), 1e-12);
}

}  // namespace
}  // namespace adcc
