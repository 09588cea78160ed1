#include "adcc/ompl/motion_validator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <ompl/base/ScopedState.h>
#include <thread>

#include "ompl_test_util.h"

namespace adcc {
namespace {

namespace ob = ::ompl::base;

struct Fixture {
  std::shared_ptr<const CompiledScene> scene = test::OmplScene();
  ob::SpaceInformationPtr si = test::OmplSpaceInformation(*scene);
  size_t n = scene->dof();
  ob::ScopedState<> State(const Config& q) const {
    ob::ScopedState<> s(si->getStateSpace());
    ompl::CopyToState(q, s.get());
    return s;
  }
};

TEST(OmplMotionValidator, VerdictsEqualTheCoreCheckersOnSeededSegments) {
  Fixture f;
  for (CheckMethod m : {CheckMethod::kRefined, CheckMethod::kAdaptive}) {
    CheckOptions o = ompl::MotionValidatorDefaults();
    o.method = m;
    o.max_seconds = 0;
    ompl::MotionValidator mv(f.si, ompl::LocalCheckers(f.scene), o);
    DynamicChecker core(f.scene);
    CheckerWorkspace ws;
    size_t free = 0, colliding = 0;
    for (const auto& [a, b] : test::OmplSegments(*f.scene, 60, 0.8, 7)) {
      const CheckResult r = core.CheckSegment(a, b, o, ws);
      ASSERT_NE(r.verdict, Verdict::kUndecided);
      const bool expect = r.verdict == Verdict::kFree;
      EXPECT_EQ(mv.checkMotion(f.State(a).get(), f.State(b).get()), expect) << CheckMethodName(m);
      std::pair<ob::State*, double> last{nullptr, -1};
      EXPECT_EQ(mv.checkMotion(f.State(a).get(), f.State(b).get(), last), expect) << CheckMethodName(m);
      (expect ? free : colliding)++;
    }
    EXPECT_GT(free, 5u) << "the seeded segments must exercise both verdicts";
    EXPECT_GT(colliding, 5u);
    EXPECT_EQ(mv.getValidMotionCount(), 2 * free);
    EXPECT_EQ(mv.getInvalidMotionCount(), 2 * colliding);
  }
}

TEST(OmplMotionValidator, LastValidIsCertifiedFreeAndNeverPastFirstContact) {
  Fixture f;
  CheckOptions o = ompl::MotionValidatorDefaults();
  o.max_seconds = 0;
  ompl::MotionValidator mv(f.si, ompl::LocalCheckers(f.scene), o);
  DynamicChecker core(f.scene);
  CheckerWorkspace ws;
  size_t checked = 0;
  for (const auto& [a, b] : test::OmplSegments(*f.scene, 80, 1.0, 11)) {
    ob::ScopedState<> last(f.si->getStateSpace());
    std::pair<ob::State*, double> lv{last.get(), -1};
    if (mv.checkMotion(f.State(a).get(), f.State(b).get(), lv)) continue;
    ++checked;
    ASSERT_GE(lv.second, 0.0);
    ASSERT_LE(lv.second, 1.0);
    const Config q_last = ompl::ToConfig(last.get(), f.n);
    // OMPL's interpolated state at the fraction.
    EXPECT_LT((q_last - (a + lv.second * (b - a))).cwiseAbs().maxCoeff(), 1e-12);
    // Never past the first contact a dense static check finds.
    const double contact = test::FirstContact(*f.scene, a, b, 2000);
    EXPECT_LE(lv.second, contact + 1e-9);
    // The prefix a -> lastValid is certified free by the core checker, alone.
    if (lv.second > 0) {
      CheckOptions check = o;
      check.epsilon = 0;  // certified at epsilon 1e-3 implies free at 0
      EXPECT_EQ(core.CheckSegment(a, q_last, check, ws).verdict, Verdict::kFree);
    }
  }
  EXPECT_GT(checked, 10u);
}

TEST(OmplMotionValidator, HostileStatesAreInvalidNotCrashes) {
  Fixture f;
  ompl::MotionValidator mv(f.si, ompl::LocalCheckers(f.scene));
  const Config ok = Config::Zero(static_cast<Eigen::Index>(f.n));
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (double bad : {nan, inf, -inf, 1e6, -1e300}) {
    for (Eigen::Index i : {Eigen::Index{0}, static_cast<Eigen::Index>(f.n - 1)}) {
      Config q = ok;
      q[i] = bad;
      EXPECT_FALSE(mv.checkMotion(f.State(ok).get(), f.State(q).get()));
      EXPECT_FALSE(mv.checkMotion(f.State(q).get(), f.State(ok).get()));
      ob::ScopedState<> last(f.si->getStateSpace());
      std::pair<ob::State*, double> lv{last.get(), -1};
      EXPECT_FALSE(mv.checkMotion(f.State(q).get(), f.State(ok).get(), lv));
      EXPECT_EQ(lv.second, 0.0);
    }
  }
  EXPECT_FALSE(mv.checkMotion(nullptr, f.State(ok).get()));
  EXPECT_GT(mv.undecided(), 0u);
}

TEST(OmplMotionValidator, ThreadsGetTheirOwnCheckersAndTheSameVerdicts) {
  Fixture f;
  ompl::MotionValidator mv(f.si, ompl::LocalCheckers(f.scene));
  const auto segs = test::OmplSegments(*f.scene, 40, 0.8, 3);
  std::vector<bool> expect;
  for (const auto& [a, b] : segs) expect.push_back(mv.checkMotion(f.State(a).get(), f.State(b).get()));
  std::vector<std::thread> threads;
  std::atomic<int> mismatches{0};
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&] {
      for (size_t i = 0; i < segs.size(); ++i)
        if (mv.checkMotion(f.State(segs[i].first).get(), f.State(segs[i].second).get()) != expect[i]) ++mismatches;
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(mismatches.load(), 0);
  EXPECT_EQ(mv.getValidMotionCount() + mv.getInvalidMotionCount(), 5 * segs.size());
}

}  // namespace
}  // namespace adcc
