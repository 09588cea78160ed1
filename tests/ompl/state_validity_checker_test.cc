#include "adcc/ompl/state_validity_checker.h"

#include <gtest/gtest.h>

#include <limits>
#include <ompl/base/ScopedState.h>

#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/proximity/distance_queries.h"
#include "ompl_test_util.h"

namespace adcc {
namespace {

namespace ob = ::ompl::base;

// The exact smallest distance over every candidate pair (0 on overlap).
double ExactClearance(const CompiledScene& scene, const Config& q) {
  std::vector<Pose> X_WF;
  ForwardKinematics(scene, q.data(), X_WF);
  DistanceWorkspace ws;
  CheckStats stats;
  double d = std::numeric_limits<double>::infinity();
  for (const flat::PairRecord& p : scene.pairs()) {
    const Pose X_AB = ObjectPose(scene, X_WF, p.a).inverse() * ObjectPose(scene, X_WF, p.b);
    d = std::min(d, ExactDistance(scene, p.a, p.b, X_AB, stats, ws));
  }
  return d;
}

TEST(OmplStateValidityChecker, ValidStatesAreStaticallyFreeAndClearanceIsALowerBound) {
  const auto scene = test::OmplScene();
  const auto si = test::OmplSpaceInformation(*scene);
  ompl::StateValidityOptions o;
  o.scene = scene;
  ompl::StateValidityChecker svc(si, ompl::LocalCheckers(scene), o);
  std::mt19937 rng(5);
  size_t valid = 0, invalid = 0;
  for (int i = 0; i < 80; ++i) {
    const Config q = test::RandomConfig(*scene, rng);
    ob::ScopedState<> s(si->getStateSpace());
    ompl::CopyToState(q, s.get());
    const bool ok = svc.isValid(s.get());
    const bool collides = StaticCheck(*scene, q, false).collides;
    if (ok) {
      EXPECT_FALSE(collides) << "a valid state collides";
    }
    if (collides) {
      EXPECT_FALSE(ok);
    }
    const double exact = ExactClearance(*scene, q);
    const double c = svc.clearance(s.get());
    EXPECT_LE(c, exact + 1e-12) << "clearance must be a lower bound";
    EXPECT_GE(c, 0.0);
    if (ok) {
      EXPECT_GT(exact, o.check.epsilon);
    }
    if (exact > 0.05) {
      EXPECT_GT(c, exact / 1.06 - 1e-9) << "within the relative error asked for";
    }
    (ok ? valid : invalid)++;
  }
  EXPECT_GT(valid, 5u);
  EXPECT_GT(invalid, 5u);
}

TEST(OmplStateValidityChecker, HostileStatesAreInvalidWithZeroClearance) {
  const auto scene = test::OmplScene();
  const auto si = test::OmplSpaceInformation(*scene);
  ompl::StateValidityChecker svc(si, ompl::LocalCheckers(scene), {.scene = scene});
  ompl::StateValidityChecker remote_like(si, ompl::LocalCheckers(scene));  // no scene: the fallback bound
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 1e9}) {
    ob::ScopedState<> s(si->getStateSpace());
    ompl::CopyToState(Config::Zero(static_cast<Eigen::Index>(scene->dof())), s.get());
    s[1] = bad;
    EXPECT_FALSE(svc.isValid(s.get()));
    EXPECT_EQ(svc.clearance(s.get()), 0.0);
    EXPECT_FALSE(remote_like.isValid(s.get()));
    EXPECT_EQ(remote_like.clearance(s.get()), 0.0);
  }
  EXPECT_FALSE(svc.isValid(nullptr));
}

}  // namespace
}  // namespace adcc
