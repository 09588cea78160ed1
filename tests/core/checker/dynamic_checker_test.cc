// The dynamic checker never calls a colliding motion free (issue 4). A dense oracle samples
// every segment the checker calls free, at a resolution derived from the motion bounds, and
// checks each sample statically; witnesses of colliding segments are checked by FCL.
#include "adcc/checker/dynamic_checker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "adcc/checker/checker_pool.h"
#include "adcc/checker/segment_sampler.h"
#include "adcc/geometry/shapes.h"
#include "adcc/motion/motion_bounds.h"
#include "adcc/proximity/static_check.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/scene_file.h"
#include "fcl_reference.h"
#include "random_configs.h"
#include "test_util.h"

namespace adcc {
namespace {

std::shared_ptr<const CompiledScene> Compile(const SceneDescription& d) {
  return std::make_shared<const CompiledScene>(CompileScene(d));
}

// The thinnest object: twice the smallest half-extent of any object's root OBB.
double Thinnest(const CompiledScene& s) {
  double t = std::numeric_limits<double>::infinity();
  for (const auto& o : s.objects()) {
    const auto& root = s.obb_nodes(o)[0];
    t = std::min({t, 2 * root.extent[0], 2 * root.extent[1], 2 * root.extent[2]});
  }
  return t;
}

// Samples the segment so that no point moves more than a quarter of the thinnest object's
// thickness between samples (at most `cap` samples), and checks each statically.
// Returns the first colliding t, or -1.
double DenseOracle(const CompiledScene& s, const Config& q_a, const Config& q_b, int cap, int* samples_out) {
  std::vector<double> travel(s.dof());
  StraightTravel(q_a, q_b, travel.data());
  double motion = 0;
  for (uint32_t i = 0; i < s.objects().size(); ++i) motion = std::max(motion, Lambda(s, i, 0, travel.data()));
  const double step = std::max(1e-9, 0.25 * Thinnest(s));
  const int n = std::clamp(static_cast<int>(std::ceil(motion / step)), 16, cap);
  if (samples_out != nullptr) *samples_out = n;
  for (int k = 0; k <= n; ++k) {
    const double t = double(k) / n;
    const Config q = q_a + t * (q_b - q_a);
    if (StaticCheck(s, q, false).collides) return t;
  }
  return -1;
}

struct OracleTally {
  int free = 0, colliding = 0, undecided = 0;
};

void RunOracle(const std::shared_ptr<const CompiledScene>& scene, int segments, uint64_t seed, double epsilon,
               OracleTally& tally, CheckMethod method = CheckMethod::kAdaptive, int cap = 3000) {
  DynamicChecker checker(scene);
  CheckerWorkspace ws;
  test::FclReference ref(*scene);
  SegmentSamplerOptions so;
  so.seed = seed;
  so.reach = 0.35;
  const auto segs = SampleSegments(checker, segments, so);
  CheckOptions o;
  o.method = method;
  o.epsilon = epsilon;
  o.max_seconds = 20;
  o.free_prefix = true;  // the oracle checks the certified prefix too
  for (size_t i = 0; i < segs.size(); ++i) {
    const auto& [q_a, q_b] = segs[i];
    const CheckResult r = checker.CheckSegment(q_a, q_b, o, ws);
    ASSERT_NE(r.verdict, Verdict::kInvalid) << r.message;
    if (r.verdict == Verdict::kFree) {
      ++tally.free;
      int samples = 0;
      const double hit = DenseOracle(*scene, q_a, q_b, cap, &samples);
      ASSERT_LT(hit, 0) << "MISSED COLLISION: segment " << i << " called free collides at t=" << hit << " (" << samples
                        << " oracle samples)";
    } else if (r.verdict == Verdict::kColliding) {
      ++tally.colliding;
      // The witness really collides, or is closer than epsilon (independent FCL check).
      ref.SetConfig(r.witness->q);
      const bool contact = ref.Collide(r.witness->a, r.witness->b);
      const double d = contact ? 0.0 : ref.Distance(r.witness->a, r.witness->b);
      ASSERT_LE(d, epsilon + 1e-9) << "segment " << i << ": witness pair " << scene->object_name(r.witness->a) << " / "
                                   << scene->object_name(r.witness->b) << " is " << d << " apart";
      ASSERT_GE(r.free_prefix, 0.0);
      ASSERT_LE(r.free_prefix, r.witness->t);
      // The certified prefix is free by the oracle too.
      if (r.free_prefix > 0) {
        const Config q_p = q_a + r.free_prefix * (q_b - q_a);
        ASSERT_LT(DenseOracle(*scene, q_a, q_p, cap, nullptr), 0) << "segment " << i << ": prefix not free";
      }
    } else {
      ++tally.undecided;
    }
  }
}

TEST(DynamicChecker, OracleNeverMissesOnBuiltinScenes) {
  for (const auto& info : ListBuiltinScenes()) {
    SCOPED_TRACE(info.name);
    if (info.name == "fig11c_9") continue;  // 99% colliding: no free segments to speak of
    const auto scene = Compile(MakeBuiltinScene(info.name));
    OracleTally t;
    RunOracle(scene, 10 * test::SampleScale(), 41, 0.0, t);
    RunOracle(scene, 10 * test::SampleScale(), 43, 1e-3, t);
    RunOracle(scene, 8 * test::SampleScale(), 45, 0.0, t, CheckMethod::kRefined);
    RecordProperty(info.name + "_free", t.free);
    EXPECT_GT(t.free + t.colliding, 0);
  }
}

TEST(DynamicChecker, OracleNeverMissesOnSharedModelsSelfCollision) {
  ADCC_REQUIRE_SHARED_MODEL(root, "");
  // (abb_irb2400_12_155's parallel levers touch at every configuration and it has no SRDF.)
  for (const char* m : {"abb_irb2400", "ur5", "franka_fer", "fetch"}) {
    SCOPED_TRACE(m);
    OracleTally t;
    // With the model's SRDF where it has one: without it some links overlap at every configuration.
    const std::string dir = root + "/" + m;
    const std::string srdf = std::filesystem::exists(dir + "/robot.srdf") ? dir + "/robot.srdf" : "";
    const auto scene = Compile(LoadSceneArgument(dir + "/robot.urdf", srdf));
    RunOracle(scene, 12 * test::SampleScale(), 47, 0.0, t);
    RunOracle(scene, 8 * test::SampleScale(), 49, 0.0, t, CheckMethod::kRefined);
    EXPECT_GT(t.free, 0);
  }
}

// Thin objects: a skinny arm sweeping through a thin plate. Fixed-resolution sampling at a
// coarse delta misses it; the adaptive checker must not.
TEST(DynamicChecker, ThinPlateIsNeverMissed) {
  SceneDescription d;
  d.robots.push_back({test::MakePlanarArm(1, 1.0, 0.02), Pose::Identity(), false});
  d.obstacles.push_back({"plate", MakeBox(Vec3(0.4, 0.001, 0.4)), Pose(Eigen::Translation3d(0.7, 0.0, 0.0))});
  const auto scene = Compile(d);
  DynamicChecker checker(scene);
  CheckerWorkspace ws;
  Config q_a(1), q_b(1);
  q_a << -0.2;
  q_b << 1.0;  // the link sweeps across the plate at angle 0 (t = 1/6: no early midpoint)
  CheckOptions adaptive;
  adaptive.epsilon = 0.0;
  const CheckResult r = checker.CheckSegment(q_a, q_b, adaptive, ws);
  EXPECT_EQ(r.verdict, Verdict::kColliding);
  EXPECT_EQ(scene->object_name(r.witness->b), "plate");
  CheckOptions fixed;
  fixed.method = CheckMethod::kFixed;
  fixed.delta = 0.5;  // coarser than the plate's angular width: the baseline misses it
  EXPECT_EQ(checker.CheckSegment(q_a, q_b, fixed, ws).verdict, Verdict::kFree);
  fixed.delta = 1e-4;
  EXPECT_EQ(checker.CheckSegment(q_a, q_b, fixed, ws).verdict, Verdict::kColliding);
}

// Where they must agree: a collision found by fixed-res is real, so adaptive cannot call the
// segment free; adaptive free implies fixed-res free at any delta.
TEST(DynamicChecker, AdaptiveAndFixedAgreeWhereTheyMust) {
  for (const char* name : {"demo", "fig11a", "fig11c", "fig12d"}) {
    SCOPED_TRACE(name);
    const auto scene = Compile(MakeBuiltinScene(name));
    DynamicChecker checker(scene);
    CheckerWorkspace ws;
    SegmentSamplerOptions so;
    so.seed = 53;
    const auto segs = SampleSegments(checker, 15 * test::SampleScale(), so);
    CheckOptions a;
    a.epsilon = 0.0;
    CheckOptions f;
    f.method = CheckMethod::kFixed;
    f.delta = 1e-3;
    for (const auto& [q_a, q_b] : segs) {
      const Verdict va = checker.CheckSegment(q_a, q_b, a, ws).verdict;
      const Verdict vf = checker.CheckSegment(q_a, q_b, f, ws).verdict;
      if (vf == Verdict::kColliding) {
        EXPECT_NE(va, Verdict::kFree);
      }
      if (va == Verdict::kFree) {
        EXPECT_EQ(vf, Verdict::kFree);
      }
    }
  }
}

TEST(DynamicChecker, RefinedAgreesWithAdaptive) {
  for (const char* name : {"demo", "fig11a", "fig11c", "fig12a", "fig1a"}) {
    SCOPED_TRACE(name);
    const auto scene = Compile(MakeBuiltinScene(name));
    DynamicChecker checker(scene);
    CheckerWorkspace ws;
    SegmentSamplerOptions so;
    so.seed = 57;
    CheckOptions a, r;
    r.method = CheckMethod::kRefined;
    r.free_prefix = true;
    int free = 0;
    for (const auto& [q_a, q_b] : SampleSegments(checker, 15 * test::SampleScale(), so)) {
      const CheckResult ra = checker.CheckSegment(q_a, q_b, a, ws);
      const CheckResult rr = checker.CheckSegment(q_a, q_b, r, ws);
      ASSERT_EQ(ra.verdict, rr.verdict);
      free += ra.verdict == Verdict::kFree;
      if (rr.verdict == Verdict::kColliding) {
        ASSERT_LE(rr.free_prefix, rr.witness->t);
      }
    }
    RecordProperty(std::string(name) + "_free", free);
  }
}

// A 2-link arm whose zero configuration is inside a box and whose quarter turn is clear of it:
// the motion from `away` to `hit` is free most of the way, then collides.
struct ArmIntoBox {
  std::shared_ptr<const CompiledScene> scene =
      Compile(test::MakeArmAndBox(2, Vec3(1.5, 0, 0), Vec3(0.2, 0.2, 0.2)));
  Config hit = Config::Zero(2);
  Config away = (Config(2) << M_PI / 2, 0).finished();
};

TEST(DynamicChecker, OmplStyleCheckMotionWithLastValid) {
  const auto [scene, hit, away] = ArmIntoBox();
  DynamicChecker checker(scene);
  CheckerWorkspace ws;
  Config last;
  double fraction = -1;
  CheckOptions o;
  EXPECT_FALSE(checker.CheckMotion(away, hit, o, ws, last, fraction));
  EXPECT_GT(fraction, 0.0);
  EXPECT_LT(fraction, 1.0);
  EXPECT_FALSE(StaticCheck(*scene, last).collides);  // the last valid state is valid
  EXPECT_LT(DenseOracle(*scene, away, last, 3000, nullptr), 0);
  Config slightly(2);
  slightly << M_PI / 2 - 0.1, 0;
  EXPECT_TRUE(checker.CheckMotion(away, slightly, o, ws, last, fraction));
  EXPECT_EQ(fraction, 1.0);
  EXPECT_EQ(last, slightly);
}

TEST(DynamicChecker, EndpointsAreCheckedFirst) {
  const auto [scene, hit, away] = ArmIntoBox();
  DynamicChecker checker(scene);
  CheckerWorkspace ws;
  CheckOptions o;
  o.free_prefix = true;
  CheckResult r = checker.CheckSegment(hit, away, o, ws);
  ASSERT_EQ(r.verdict, Verdict::kColliding);
  EXPECT_EQ(r.witness->t, 0.0);
  EXPECT_EQ(r.free_prefix, 0.0);
  r = checker.CheckSegment(away, hit, o, ws);
  ASSERT_EQ(r.verdict, Verdict::kColliding);
  EXPECT_GT(r.free_prefix, 0.0);  // certified part of the way towards the colliding end
  EXPECT_LE(r.free_prefix, 1.0);
}

// The prefix is opt-in: without it a collision reports 0, and a cached collision whose prefix
// was not computed is worked afresh when a later query asks for it (never answered with 0).
TEST(DynamicChecker, FreePrefixIsOptInAndComputedWhenAskedLater) {
  const auto [scene, hit, away] = ArmIntoBox();
  DynamicChecker checker(scene, std::make_shared<QueueCache>());
  CheckerWorkspace ws;
  for (CheckMethod m : {CheckMethod::kRefined, CheckMethod::kAdaptive}) {
    SCOPED_TRACE(CheckMethodName(m));
    checker.cache()->Clear();
    CheckOptions o;
    o.method = m;
    EXPECT_FALSE(o.free_prefix);
    const CheckResult bare = checker.CheckSegment(away, hit, o, ws);
    ASSERT_EQ(bare.verdict, Verdict::kColliding);
    EXPECT_EQ(bare.free_prefix, 0.0);
    o.free_prefix = true;
    const CheckResult asked = checker.CheckSegment(away, hit, o, ws);
    ASSERT_EQ(asked.verdict, Verdict::kColliding);
    EXPECT_GT(asked.free_prefix, 0.0);
    EXPECT_LT(DenseOracle(*scene, away, away + asked.free_prefix * (hit - away), 3000, nullptr), 0);
    // Now known: answered from the cache, same prefix, no work.
    const CheckResult again = checker.CheckSegment(away, hit, o, ws);
    EXPECT_EQ(again.free_prefix, asked.free_prefix);
    EXPECT_EQ(again.stats.bv_tests, 0u);
    EXPECT_EQ(again.stats.cache_hits, 1u);
  }
}

// The free prefix's work counts against the query's work budget (issue 19: the request fuzz
// target found it ignored): a budget that the search stays within but the prefix would exceed
// cuts the prefix short, says so, and leaves what it reports certified.
TEST(DynamicChecker, FreePrefixKeepsToTheQuerysWorkBudget) {
  const auto [scene, hit, away] = ArmIntoBox();
  DynamicChecker checker(scene);
  CheckerWorkspace ws;
  for (CheckMethod m : {CheckMethod::kRefined, CheckMethod::kAdaptive}) {
    SCOPED_TRACE(CheckMethodName(m));
    CheckOptions o;
    o.method = m;
    o.use_cache = false;
    o.epsilon = 1e-6;  // a long climb to the contact
    o.max_bv_tests = 0;
    const CheckResult bare = checker.CheckSegment(away, hit, o, ws);
    ASSERT_EQ(bare.verdict, Verdict::kColliding);
    o.free_prefix = true;
    const CheckResult full = checker.CheckSegment(away, hit, o, ws);
    ASSERT_EQ(full.verdict, Verdict::kColliding);
    ASSERT_GT(full.stats.bv_tests, 4 * bare.stats.bv_tests) << "the prefix must cost more than the search here";
    EXPECT_TRUE(full.message.empty()) << full.message;
    o.max_bv_tests = bare.stats.bv_tests + (full.stats.bv_tests - bare.stats.bv_tests) / 4;
    const CheckResult cut = checker.CheckSegment(away, hit, o, ws);
    ASSERT_EQ(cut.verdict, Verdict::kColliding);
    EXPECT_LT(cut.stats.bv_tests, bare.stats.bv_tests + (full.stats.bv_tests - bare.stats.bv_tests) / 2);
    EXPECT_FALSE(cut.message.empty());
    EXPECT_GE(cut.free_prefix, 0.0);
    EXPECT_LE(cut.free_prefix, full.free_prefix);
    EXPECT_LT(DenseOracle(*scene, away, away + cut.free_prefix * (hit - away), 3000, nullptr), 0);

    // Through the cache: the cut prefix is not remembered as the answer, so a later query with
    // the budget for it gets the whole prefix.
    DynamicChecker cached(scene, std::make_shared<QueueCache>());
    o.use_cache = true;
    const CheckResult first = cached.CheckSegment(away, hit, o, ws);
    ASSERT_EQ(first.verdict, Verdict::kColliding);
    EXPECT_FALSE(first.message.empty());
    o.max_bv_tests = 0;
    const CheckResult later = cached.CheckSegment(away, hit, o, ws);
    ASSERT_EQ(later.verdict, Verdict::kColliding);
    EXPECT_TRUE(later.message.empty()) << later.message;
    EXPECT_EQ(later.free_prefix, full.free_prefix);
  }
}

// A tangential graze: the tip corner of a turning link touches a plane at one isolated,
// non-dyadic instant. With epsilon = 0 that never resolves: the budget ends it as undecided
// (or the rounding slack reports contact), never free. With epsilon > 0 it is a collision.
TEST(DynamicChecker, GrazingContactEndsUndecidedNeverFree) {
  const double phi0 = 1.0 / 3.0;
  for (double gap : {0.0, 1e-9}) {
    // A slab whose near face is the plane tangent to the corner circle at angle phi0 (+gap).
    const auto scene = Compile(test::MakeGrazingSlabs({phi0}, gap));
    DynamicChecker checker(scene);
    CheckerWorkspace ws;
    Config q_a(1), q_b(1);
    q_a << 0.0;
    q_b << 1.0;  // the corner passes phi0 + atan2(...) at t = 1/3
    CheckOptions o;
    o.epsilon = 0.0;
    o.max_bv_tests = 200'000;
    const CheckResult r = checker.CheckSegment(q_a, q_b, o, ws);
    EXPECT_NE(r.verdict, Verdict::kFree) << "gap " << gap;
    EXPECT_LE(r.stats.bv_tests, o.max_bv_tests + 100'000u);  // bounded (checked every 256 pops)
    o.epsilon = 1e-3;
    EXPECT_EQ(checker.CheckSegment(q_a, q_b, o, ws).verdict, Verdict::kColliding) << "gap " << gap;
  }
}

TEST(DynamicChecker, ClearanceGuarantee) {
  // A box 0.3 beyond the arm's reach: free, and certified for clearance 0.2 but not 0.4.
  const auto scene = Compile(test::MakeArmAndBox(1, Vec3(1.4, 0, 0), Vec3(0.2, 2.0, 0.2)));
  DynamicChecker checker(scene);
  CheckerWorkspace ws;
  Config q_a(1), q_b(1);
  q_a << -0.3;
  q_b << 0.3;
  CheckOptions o;
  o.epsilon = 0.0;
  EXPECT_EQ(checker.CheckSegment(q_a, q_b, o, ws).verdict, Verdict::kFree);
  o.clearance = 0.2;
  EXPECT_EQ(checker.CheckSegment(q_a, q_b, o, ws).verdict, Verdict::kFree);
  o.clearance = 0.4;
  EXPECT_EQ(checker.CheckSegment(q_a, q_b, o, ws).verdict, Verdict::kColliding);
}

TEST(DynamicChecker, InvalidInputIsReportedNotThrown) {
  const auto scene = Compile(test::MakeArmAndBox(2, Vec3(1.5, 0, 0), Vec3(0.2, 0.2, 0.2)));
  DynamicChecker checker(scene);
  CheckerWorkspace ws;
  CheckOptions o;
  Config ok = Config::Zero(2), nan = Config::Zero(2), far = Config::Zero(2);
  nan[1] = std::nan("");
  far[0] = 7.0;
  EXPECT_EQ(checker.CheckSegment(ok, Config::Zero(3), o, ws).verdict, Verdict::kInvalid);
  const CheckResult r = checker.CheckSegment(ok, nan, o, ws);
  EXPECT_EQ(r.verdict, Verdict::kInvalid);
  EXPECT_NE(r.message.find("entry 1"), std::string::npos) << r.message;
  EXPECT_EQ(checker.CheckSegment(ok, far, o, ws).verdict, Verdict::kInvalid);
  EXPECT_EQ(checker.CheckPath({ok}, o, ws).verdict, Verdict::kInvalid);
  o.epsilon = -1;
  EXPECT_EQ(checker.CheckSegment(ok, ok, o, ws).verdict, Verdict::kInvalid);
}

// The cache returns what an uncached query would, with less work.
class CacheByMethod : public ::testing::TestWithParam<CheckMethod> {};

TEST_P(CacheByMethod, GivesIdenticalAnswersWithLessWork) {
  const auto scene = Compile(MakeBuiltinScene("fig11a"));
  auto cache = std::make_shared<QueueCache>();
  DynamicChecker cached(scene, cache), plain(scene);
  CheckerWorkspace ws;
  SegmentSamplerOptions so;
  so.seed = 61;
  so.reach = 0.4;
  const auto segs = SampleSegments(plain, 12, so);
  // Paths over overlapping windows of waypoints, as a lazy planner re-tests them.
  std::vector<Config> way;
  for (const auto& s : segs) way.push_back(s.first);
  CheckOptions o;
  o.method = GetParam();
  o.epsilon = 0.0;
  uint64_t work_cached = 0, work_plain = 0;
  for (size_t start = 0; start + 4 <= way.size(); ++start) {
    const std::vector<Config> path(way.begin() + start, way.begin() + start + 4);
    const CheckResult a = cached.CheckPath(path, o, ws);
    const CheckResult b = plain.CheckPath(path, o, ws);
    ASSERT_EQ(a.verdict, b.verdict) << "path " << start;
    work_cached += a.stats.bv_tests;
    work_plain += b.stats.bv_tests;
    // Every segment alone: exactly the uncached answer.
    for (size_t k = 0; k + 1 < path.size(); ++k) {
      const CheckResult sa = cached.CheckSegment(path[k], path[k + 1], o, ws);
      const CheckResult sb = plain.CheckSegment(path[k], path[k + 1], o, ws);
      ASSERT_EQ(sa.verdict, sb.verdict);
      if (sa.verdict == Verdict::kColliding) {
        ASSERT_EQ(sa.witness->t, sb.witness->t);
        ASSERT_EQ(sa.witness->a, sb.witness->a);
        ASSERT_EQ(sa.witness->b, sb.witness->b);
      }
    }
  }
  EXPECT_LT(work_cached, work_plain);
  EXPECT_GT(cache->stats().hits, 0u);
}

// q_b -> q_a resumes what q_a -> q_b left (SegmentState::Reverse): open queues left by a
// tight budget, and finished answers. Every answer equals the uncached one's verdict, and
// free prefixes and witnesses hold by the oracle.
TEST_P(CacheByMethod, ReversedSegmentsShareTheirEntry) {
  const auto scene = Compile(MakeBuiltinScene("fig12c"));
  auto cache = std::make_shared<QueueCache>();
  DynamicChecker cached(scene, cache), plain(scene);
  CheckerWorkspace ws;
  SegmentSamplerOptions so;
  so.seed = 71;
  so.reach = 0.4;
  const auto segs = SampleSegments(plain, 30, so);
  CheckOptions o;
  o.method = GetParam();
  o.epsilon = 0.0;
  o.free_prefix = true;
  CheckOptions tight = o;
  tight.max_bv_tests = 3000;  // leaves most queues open
  int undecided_first = 0, free_again = 0;
  for (size_t i = 0; i < segs.size(); ++i) {
    SCOPED_TRACE(i);
    const auto& [q_a, q_b] = segs[i];
    undecided_first += cached.CheckSegment(q_a, q_b, tight, ws).verdict == Verdict::kUndecided;
    const CheckResult back = cached.CheckSegment(q_b, q_a, o, ws);
    const CheckResult ref = plain.CheckSegment(q_b, q_a, o, ws);
    ASSERT_EQ(back.verdict, ref.verdict);
    EXPECT_EQ(back.stats.cache_hits, 1u);
    if (back.verdict == Verdict::kColliding) {
      ASSERT_LE(back.free_prefix, back.witness->t);
      const Config q_w = q_b + back.witness->t * (q_a - q_b);
      EXPECT_LE((q_w - back.witness->q).norm(), 1e-12);
      if (back.free_prefix > 0) {
        const Config q_p = q_b + back.free_prefix * (q_a - q_b);
        ASSERT_LT(DenseOracle(*scene, q_b, q_p, 3000, nullptr), 0) << "prefix not free";
      }
      // Both directions are answered from the cache now, each with its own free prefix.
      for (const bool again_back : {true, false}) {
        const CheckResult r = again_back ? cached.CheckSegment(q_b, q_a, o, ws) : cached.CheckSegment(q_a, q_b, o, ws);
        EXPECT_EQ(r.verdict, Verdict::kColliding);
        if (again_back) {
          EXPECT_EQ(r.stats.bv_tests, 0u);  // forward may have had only the other end's prefix
        }
        EXPECT_GE(r.free_prefix, 0.0);
        EXPECT_LE(r.free_prefix, r.witness->t);
        if (again_back) {
          EXPECT_EQ(r.free_prefix, back.free_prefix);
        }
      }
    }
    if (back.verdict == Verdict::kFree) {
      // Finished now: the forward direction is answered from the cache without any work.
      const CheckResult fwd = cached.CheckSegment(q_a, q_b, o, ws);
      EXPECT_EQ(fwd.verdict, Verdict::kFree);
      EXPECT_EQ(fwd.stats.bv_tests, 0u);
      ++free_again;
    }
  }
  EXPECT_GT(undecided_first, 0);
  EXPECT_GT(free_again, 0);
}

INSTANTIATE_TEST_SUITE_P(DynamicChecker, CacheByMethod,
                         ::testing::Values(CheckMethod::kAdaptive, CheckMethod::kRefined),
                         [](const auto& info) { return std::string(CheckMethodName(info.param)); });

TEST(DynamicChecker, CacheRespectsItsByteBudget) {
  const auto scene = Compile(MakeBuiltinScene("fig11c"));
  auto cache = std::make_shared<QueueCache>(64 << 10);
  DynamicChecker checker(scene, cache);
  CheckerWorkspace ws;
  SegmentSamplerOptions so;
  so.seed = 67;
  CheckOptions o;
  for (const auto& [q_a, q_b] : SampleSegments(checker, 40, so)) checker.CheckSegment(q_a, q_b, o, ws);
  EXPECT_LE(cache->stats().bytes, size_t{64} << 10);
  EXPECT_GT(cache->stats().evictions, 0u);
}

TEST(DynamicChecker, SameAnswersForAnyThreadCount) {
  const auto scene = Compile(MakeBuiltinScene("fig11c"));
  DynamicChecker checker(scene);
  SegmentSamplerOptions so;
  so.seed = 71;
  const auto segs = SampleSegments(checker, 40, so);
  CheckOptions o;
  o.use_cache = false;
  CheckerPool one({.threads = 1}), two({.threads = 2}), four({.threads = 4});
  const CheckRequest request = SegmentRequest(segs, o);
  const auto r1 = one.Check(scene, request);
  const auto r2 = two.Check(scene, request);
  const auto r4 = four.Check(scene, request);
  for (size_t i = 0; i < segs.size(); ++i) {
    ASSERT_EQ(r1[i].verdict, r2[i].verdict);
    ASSERT_EQ(r1[i].verdict, r4[i].verdict);
    ASSERT_EQ(r1[i].witness.has_value(), r2[i].witness.has_value());
    if (r1[i].witness) {
      ASSERT_EQ(r1[i].witness->t, r2[i].witness->t);
    }
    ASSERT_EQ(r1[i].stats.bv_tests, r4[i].stats.bv_tests);
  }
  // The pool can be reused for many batches.
  for (int k = 0; k < 20; ++k) ASSERT_EQ(two.Check(scene, request).size(), segs.size());
}

}  // namespace
}  // namespace adcc

namespace adcc {
namespace {

// A path that does not move is a state check (CheckState in dynamic_checker.cc: one GREEDY-DIST
// per pair, no bisection). Against FCL's exact distances on the same triangles: free means every
// candidate pair (pruned ones included: their certificate is a proof, checked here) is farther
// apart than epsilon + mu; colliding names a pair that is not. The same for a two- and a
// three-waypoint stationary path, and for either method.
TEST(DynamicChecker, AStationaryPathIsAStateCheckThatFclConfirms) {
  // One of each kind: a 6R arm, two 20-DOF arms (self pairs), six arms (arm-arm pairs), a thin
  // torus, an end-effector in a narrow box.
  for (const std::string name : {"demo", "fig1a", "fig12d", "fig12a", "fig14_narrow_box"}) {
    SCOPED_TRACE(name);
    const auto scene = Compile(MakeBuiltinScene(name));
    const DynamicChecker checker(scene);
    test::FclReference fcl(*scene);
    CheckerWorkspace ws;
    std::mt19937 rng(71);
    size_t free = 0, colliding = 0;
    for (int k = 0; k < 20 * test::SampleScale(); ++k) {
      const Config q = test::RandomConfig(*scene, rng);
      fcl.SetConfig(q);
      for (const auto& [epsilon, mu] : {std::pair{0.0, 0.0}, std::pair{1e-3, 0.0}, std::pair{0.02, 0.01}}) {
        CheckOptions o;
        o.epsilon = epsilon;
        o.clearance = mu;
        o.method = k % 2 == 0 ? CheckMethod::kRefined : CheckMethod::kAdaptive;
        const CheckResult r = checker.CheckSegment(q, q, o, ws);
        const CheckResult r3 = checker.CheckPath({q, q, q}, o, ws);
        ASSERT_EQ(r.error, ErrorCode::kOk) << r.message;
        EXPECT_EQ(r3.verdict, r.verdict);
        const double threshold = epsilon + mu;
        if (r.verdict == Verdict::kFree) {
          ++free;
          EXPECT_EQ(r.free_prefix, 1.0);
          EXPECT_EQ(r3.free_prefix, 2.0);
          for (const auto& p : scene->pairs())
            ASSERT_GT(fcl.Distance(p.a, p.b), threshold - 1e-9)
                << scene->object_name(p.a) << " - " << scene->object_name(p.b) << " called free";
        } else {
          ASSERT_EQ(r.verdict, Verdict::kColliding);
          ++colliding;
          ASSERT_TRUE(r.witness.has_value());
          EXPECT_EQ(r.witness->t, 0.0);
          EXPECT_EQ(r.witness->q, q);
          EXPECT_LE(fcl.Distance(r.witness->a, r.witness->b), threshold + 1e-9)
              << scene->object_name(r.witness->a) << " - " << scene->object_name(r.witness->b);
        }
      }
    }
    EXPECT_GT(free, 0u);
    RecordProperty(name + "_colliding", int(colliding));
  }
}

// Where a state check's sphere tests are tight: a 2 mm cube slid along x towards an exact
// sphere, so that the enclosing spheres (of the root BVs, in the world frame, and of the BV
// pairs below) are within about 2 mm of the true distance. Stepped through contact at 0.1 mm,
// every verdict against the exact distance: free only beyond epsilon + mu, and colliding from
// there on down but for the spheres' looseness. A sphere test that claimed a few mm more than it
// has calls some of these states free (tried: 3 mm too much in either sphere test fails here,
// where 5 cm too much passed the random states of the test above).
TEST(DynamicChecker, AStateCheckBesideAnExactSphereIsDecidedAtItsDistance) {
  SceneDescription d;
  d.name = "probe";
  d.source = "test:probe";
  d.robots.push_back({test::MakeOneJointRobot("slider", MakeBox(Vec3(0.002, 0.002, 0.002)), JointType::kPrismatic,
                                              Vec3::UnitX(), 0.0, 1.0),
                      Pose::Identity(), false});
  constexpr double kRadius = 0.1, kCentre = 0.6;
  ObstacleDescription ball;
  ball.name = "ball";
  ball.shapes.push_back(PrimitiveShape::Sphere(kRadius));
  ball.X_WO = test::Translation(kCentre, 0, 0);
  d.obstacles.push_back(ball);
  const auto scene = Compile(d);
  const DynamicChecker checker(scene);
  CheckerWorkspace ws;
  size_t free = 0, colliding = 0;
  for (const auto& [epsilon, mu] : {std::pair{0.0, 0.0}, std::pair{1e-3, 0.0}, std::pair{0.01, 0.005}}) {
    CheckOptions o;
    o.epsilon = epsilon;
    o.clearance = mu;
    const double threshold = epsilon + mu;
    for (int k = -50; k <= 250; ++k) {
      const double distance = 1e-4 * k;  // from the cube's near face to the sphere
      Config q(1);
      q[0] = kCentre - kRadius - 0.001 - distance;
      const CheckResult res = checker.CheckSegment(q, q, o, ws);
      ASSERT_EQ(res.error, ErrorCode::kOk) << res.message;
      if (res.verdict == Verdict::kFree) {
        ++free;
        EXPECT_GT(distance, threshold) << "called free at distance " << distance << ", threshold " << threshold;
      } else {
        ++colliding;
        EXPECT_LT(distance, threshold + 0.004) << "not free at distance " << distance << ", threshold " << threshold;
      }
    }
  }
  EXPECT_GT(free, 0u);
  EXPECT_GT(colliding, 0u);
}

}  // namespace
}  // namespace adcc
