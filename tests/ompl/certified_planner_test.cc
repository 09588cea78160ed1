#include "adcc/ompl/certified_planner.h"

#include <gtest/gtest.h>

#include <ompl/base/PlannerData.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "adcc/base/errors.h"
#include "adcc/ompl/motion_validator.h"
#include "adcc/ompl/state_validity_checker.h"
#include "ompl_test_util.h"

namespace adcc {
namespace {

namespace ob = ::ompl::base;
namespace og = ::ompl::geometric;

// Start / goal pairs that adcc certifies free and whose straight segment collides (so that the
// planner has to go around something).
std::vector<std::pair<Config, Config>> Queries(const CompiledScene& scene, size_t n, uint32_t seed) {
  DynamicChecker core(std::make_shared<const CompiledScene>(scene));
  CheckerWorkspace ws;
  CheckOptions o;
  std::mt19937 rng(seed);
  std::vector<std::pair<Config, Config>> out;
  for (int tries = 0; out.size() < n && tries < 5000; ++tries) {
    const Config a = test::RandomConfig(scene, rng), b = test::RandomConfig(scene, rng);
    if (core.CheckSegment(a, a, o, ws).verdict != Verdict::kFree) continue;
    if (core.CheckSegment(b, b, o, ws).verdict != Verdict::kFree) continue;
    if (core.CheckSegment(a, b, o, ws).verdict != Verdict::kColliding) continue;
    out.emplace_back(a, b);
  }
  return out;
}

// A problem whose sampler sees no obstacle (every state valid) planned by a CertifiedPlanner
// around `make`: its candidates are the colliding straight line, so every query is repaired.
struct BlindPlanning {
  BlindPlanning(const std::shared_ptr<const CompiledScene>& scene, const ompl::PlannerFactory& make,
                const ompl::CertifiedPlannerOptions& o)
      : ss(ompl::MakeStateSpace(PlanningSpace::FromScene(*scene))) {
    ss.setStateValidityChecker([](const ob::State*) { return true; });
    planner = std::make_shared<ompl::CertifiedPlanner>(ss.getSpaceInformation(), make, ompl::LocalCheckers(scene), o);
    ss.setPlanner(planner);
  }
  og::SimpleSetup ss;
  std::shared_ptr<ompl::CertifiedPlanner> planner;
};

ob::PlannerPtr MakeRrtConnect(const ob::SpaceInformationPtr& si) { return std::make_shared<og::RRTConnect>(si); }

// Plans each query with a CertifiedPlanner around `make` and checks every returned path
// independently: certified by a fresh core checker at epsilon 0 and free by dense static checks.
void PlanAndVerify(const ompl::PlannerFactory& make, const std::string& what) {
  ::ompl::msg::setLogLevel(::ompl::msg::LOG_NONE);
  ::ompl::RNG::setSeed(3);
  const auto scene = test::OmplScene();
  og::SimpleSetup ss(ompl::MakeStateSpace(PlanningSpace::FromScene(*scene)));
  // The cheap sampled state check: adcc's static certificate is cheap enough here.
  ss.setStateValidityChecker(
      std::make_shared<ompl::StateValidityChecker>(ss.getSpaceInformation(), ompl::LocalCheckers(scene)));
  auto planner = std::make_shared<ompl::CertifiedPlanner>(ss.getSpaceInformation(), make, ompl::LocalCheckers(scene));
  ss.setPlanner(planner);
  size_t solved = 0;
  const auto queries = Queries(*scene, 6, 17);
  ASSERT_EQ(queries.size(), 6u);
  for (const auto& [a, b] : queries) {
    if (test::Solve(ss, a, b, 5.0) != ob::PlannerStatus::EXACT_SOLUTION) {
      EXPECT_FALSE(ss.haveExactSolutionPath()) << what;
      continue;
    }
    ++solved;
    const std::vector<Config> path = test::SolutionConfigs(ss, scene->dof());
    ASSERT_GE(path.size(), 2u);
    EXPECT_EQ(path.front(), a);
    EXPECT_EQ(path.back(), b);
    test::ExpectCertifiedAndFree(scene, path, what);
    EXPECT_TRUE(planner->statistics().certified.load());
    ob::PlannerData data(ss.getSpaceInformation());
    ss.getPlannerData(data);
    EXPECT_EQ(data.properties["certified BOOLEAN"], "1");
    EXPECT_EQ(data.numVertices(), path.size());
  }
  EXPECT_GE(solved, 4u) << what;
  EXPECT_GT(planner->statistics().certifications.load(), 0u);
  EXPECT_EQ(planner->getPlannerProgressProperties().count("repairs INTEGER"), 1u);
}

TEST(OmplCertifiedPlanner, RrtConnectPathsAreCertifiedByAnIndependentDenseCheck) {
  PlanAndVerify(MakeRrtConnect, "RRTConnect");
}

TEST(OmplCertifiedPlanner, LazyPrmPathsAreCertifiedToo) {
  PlanAndVerify([](const ob::SpaceInformationPtr& si) { return std::make_shared<og::LazyPRM>(si); }, "LazyPRM");
}

// PRM has no range to shorten: a certified repair plans with it as it is, once, not first for
// a repair's time (here 1 ms, too short for PRM's roadmap) and then again. The blind sampler's
// candidates are always rejected, so every query is repaired.
TEST(OmplCertifiedPlanner, APlannerWithoutARangeIsRepairedOnce) {
  ::ompl::msg::setLogLevel(::ompl::msg::LOG_NONE);
  const auto scene = test::OmplScene();
  const auto queries = Queries(*scene, 2, 31);
  ASSERT_EQ(queries.size(), 2u);
  ompl::CertifiedPlannerOptions o;
  o.min_repair_seconds = 0.001;
  o.repair_time_factor = 0;
  BlindPlanning blind(scene, [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::PRM>(si); }, o);
  auto& [ss, planner] = blind;
  size_t solved = 0;
  uint64_t candidates = 0, repairs = 0;  // the statistics are cumulative: per query, the deltas
  for (const auto& [a, b] : queries) {
    const bool ok = test::Solve(ss, a, b, 5.0) == ob::PlannerStatus::EXACT_SOLUTION;
    const auto& st = planner->statistics();
    if (ok) {
      ++solved;
      EXPECT_GE(st.repairs.load() - repairs, 1u);
      EXPECT_EQ(st.candidates.load() - candidates, st.repairs.load() - repairs + 1) << "one candidate per repair";
      test::ExpectCertifiedAndFree(scene, test::SolutionConfigs(ss, scene->dof()), "PRM, no range");
    }
    candidates = st.candidates.load(), repairs = st.repairs.load();
  }
  EXPECT_GE(solved, 1u);
}

// The wrapped planner samples with the problem's state space's sampler: a caller's allocator
// (a seeded sampler, a biased one) is the one its trees grow from.
TEST(OmplCertifiedPlanner, TheWrappedPlannerSamplesWithTheProblemSpacesSampler) {
  ::ompl::msg::setLogLevel(::ompl::msg::LOG_NONE);
  const auto scene = test::OmplScene();
  og::SimpleSetup ss(ompl::MakeStateSpace(PlanningSpace::FromScene(*scene)));
  struct CountingSampler : ob::RealVectorStateSampler {
    CountingSampler(const ob::StateSpace* space, std::shared_ptr<int> n) : RealVectorStateSampler(space), n_(std::move(n)) {}
    void sampleUniform(ob::State* state) override {
      ++*n_;
      RealVectorStateSampler::sampleUniform(state);
    }
    std::shared_ptr<int> n_;
  };
  auto samples = std::make_shared<int>(0);
  ss.getStateSpace()->setStateSamplerAllocator(
      [samples](const ob::StateSpace* space) { return std::make_shared<CountingSampler>(space, samples); });
  ss.setStateValidityChecker(
      std::make_shared<ompl::StateValidityChecker>(ss.getSpaceInformation(), ompl::LocalCheckers(scene)));
  ss.setPlanner(std::make_shared<ompl::CertifiedPlanner>(
      ss.getSpaceInformation(), MakeRrtConnect,
      ompl::LocalCheckers(scene)));
  ss.setup();    // (OMPL's sanity checks sample the space)
  *samples = 0;  // from here on, the wrapped planner's
  const auto queries = Queries(*scene, 1, 17);
  ASSERT_EQ(queries.size(), 1u);
  ASSERT_EQ(test::Solve(ss, queries[0].first, queries[0].second, 5.0), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_GT(*samples, 0);  // RRTConnect's samples, drawn from the problem space's sampler
  test::ExpectCertifiedAndFree(scene, test::SolutionConfigs(ss, scene->dof()), "own sampler");
}

TEST(OmplCertifiedPlanner, RejectsACollidingStartAndBadOptions) {
  const auto scene = test::OmplScene();
  og::SimpleSetup ss(ompl::MakeStateSpace(PlanningSpace::FromScene(*scene)));
  ss.setStateValidityChecker([](const ob::State*) { return true; });  // a sampler that sees nothing
  const auto make = MakeRrtConnect;
  auto zero_fraction = [&] {
    ompl::CertifiedPlannerOptions o;
    o.fraction = 0;
    ompl::CertifiedPlanner p(ss.getSpaceInformation(), make, ompl::LocalCheckers(scene), o);
  };
  EXPECT_THROW(zero_fraction(), InputError);
  auto zero_range = [&] {
    ompl::CertifiedPlannerOptions o;
    o.certified_repair_range = 0;
    ompl::CertifiedPlanner p(ss.getSpaceInformation(), make, ompl::LocalCheckers(scene), o);
  };
  EXPECT_THROW(zero_range(), InputError);
  auto planner = std::make_shared<ompl::CertifiedPlanner>(ss.getSpaceInformation(), make, ompl::LocalCheckers(scene));
  ss.setPlanner(planner);
  std::mt19937 rng(2);
  Config a;
  for (int i = 0; i < 1000; ++i) {
    a = test::RandomConfig(*scene, rng);
    if (StaticCheck(*scene, a, false).collides) break;
  }
  ASSERT_TRUE(StaticCheck(*scene, a, false).collides);
  ob::ScopedState<> s(ss.getStateSpace()), g(ss.getStateSpace());
  ompl::CopyToState(a, s.get());
  ompl::CopyToState(test::RandomConfig(*scene, rng), g.get());
  ss.setStartAndGoalStates(s, g);
  EXPECT_EQ(ss.solve(1.0), ob::PlannerStatus::INVALID_START);
  EXPECT_FALSE(ss.haveExactSolutionPath());
}

// A sampler that sees no obstacle at all proposes the straight, colliding line every time: the
// certificate rejects it. With sampled repairs only, no path ever gets through; with certified
// repairs (the default from depth 1), the path returned is certified and collision-free.
TEST(OmplCertifiedPlanner, ABlindSamplerNeverGetsACollidingPathThrough) {
  ::ompl::msg::setLogLevel(::ompl::msg::LOG_NONE);
  const auto scene = test::OmplScene();
  const auto queries = Queries(*scene, 2, 31);
  ASSERT_EQ(queries.size(), 2u);
  for (const int certified_depth : {99, 1}) {
    ompl::CertifiedPlannerOptions o;
    o.certified_repair_depth = certified_depth;
    BlindPlanning blind(scene, MakeRrtConnect, o);
    auto& [ss, planner] = blind;
    for (const auto& [a, b] : queries) {
      const ob::PlannerStatus status = test::Solve(ss, a, b, certified_depth == 99 ? 0.5 : 5.0);
      EXPECT_FALSE(ss.getProblemDefinition()->hasApproximateSolution());
      if (certified_depth == 99) {
        EXPECT_EQ(status, ob::PlannerStatus::TIMEOUT);
        EXPECT_FALSE(ss.haveExactSolutionPath());
        continue;
      }
      if (status != ob::PlannerStatus::EXACT_SOLUTION) continue;
      test::ExpectCertifiedAndFree(scene, test::SolutionConfigs(ss, scene->dof()), "blind sampler");
    }
    EXPECT_GE(planner->statistics().repairs.load(), 2u) << certified_depth;
    EXPECT_GT(planner->statistics().certifications.load(), 2u);
  }
}

// Sampled repairs given no time give up at once: the stretch widens to the goal, then a new
// candidate is planned from the start at the stretch's depth, so that repeated rejections still
// reach certified repairs. The blind sampler's candidates are always rejected, so every step of
// that fallback runs; what comes back is still certified and free.
TEST(OmplCertifiedPlanner, RepairsThatGiveUpWidenToTheGoalThenRestartAndStayCertified) {
  ::ompl::msg::setLogLevel(::ompl::msg::LOG_NONE);
  const auto scene = test::OmplScene();
  const auto queries = Queries(*scene, 2, 31);
  ASSERT_EQ(queries.size(), 2u);
  ompl::CertifiedPlannerOptions o;
  o.certified_repair_depth = 2;  // a sampled first repair: certified ones are not capped
  o.min_repair_seconds = 0;
  o.repair_time_factor = 0;
  BlindPlanning blind(scene, MakeRrtConnect, o);
  auto& [ss, planner] = blind;
  size_t solved = 0;
  for (const auto& [a, b] : queries) {
    if (test::Solve(ss, a, b, 5.0) != ob::PlannerStatus::EXACT_SOLUTION) continue;
    ++solved;
    test::ExpectCertifiedAndFree(scene, test::SolutionConfigs(ss, scene->dof()), "repairs without time");
  }
  EXPECT_GE(solved, 1u);
  EXPECT_GT(planner->statistics().widened.load(), 0u);
  EXPECT_GT(planner->statistics().restarts.load(), 0u);
  EXPECT_EQ(planner->getPlannerProgressProperties().count("restarts INTEGER"), 1u);
  EXPECT_THROW(
      [&] {
        ompl::CertifiedPlannerOptions bad;
        bad.min_repair_seconds = -1;
        ompl::CertifiedPlanner p(ss.getSpaceInformation(), MakeRrtConnect, ompl::LocalCheckers(scene), bad);
      }(),
      InputError);
}

}  // namespace
}  // namespace adcc
