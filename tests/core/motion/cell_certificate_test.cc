// Cell certificates (motion/cell_certificate.h): certified boxes never hold a configuration
// where the pair is within the box's level (dense sampling inside every certified box, distance
// by FCL on the compiled triangles), a sub-segment the walk certifies is far at dense samples
// along it, the checkers give the same verdicts with and without the certificates (and do less
// work with them), and tampered trees are rejected.
#include "adcc/motion/cell_certificate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <random>

#include "adcc/checker/dynamic_checker.h"
#include "adcc/base/errors.h"
#include "adcc/geometry/shapes.h"
#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/scene_file.h"
#include "fcl_reference.h"
#include "adcc/scene/detail/checksum.h"
#include "random_configs.h"
#include "test_util.h"

namespace adcc {
namespace {

// Two joints: a cube at the end of a 1 m arm (joint j1 about z, then j2 about z 0.9 out), and a fixed post the tip passes `gap` away from at j1 = 0, plus a wall it goes through
// near j1 = 0.8. The pair tip-post is a candidate with 2 joints; tip-wall collides in part.
SceneDescription TwoJointScene(double gap) {
  SceneDescription s;
  s.name = "two";
  s.source = "test:two";
  RobotDescription r;
  r.name = "arm";
  r.source = "test:two";
  r.root_link = "base";
  r.links.push_back({"base", TriangleMesh{}});
  r.links.push_back({"mid", TriangleMesh{}});
  TriangleMesh cube = MakeBox(Vec3(0.1, 0.1, 0.1));
  cube.Transform(test::Translation(0.1, 0, 0));
  r.links.push_back({"tip", cube});
  JointDescription j1;
  j1.name = "j1";
  j1.type = JointType::kRevolute;
  j1.parent_link = "base";
  j1.child_link = "mid";
  j1.lower = -1.0;
  j1.upper = 1.0;
  r.joints.push_back(j1);
  JointDescription j2 = j1;
  j2.name = "j2";
  j2.parent_link = "mid";
  j2.child_link = "tip";
  j2.X_PJ = test::Translation(0.9, 0, 0);
  j2.lower = -0.05;  // the tip's corners reach x = 1.0523 at most: never within 0.0027 of the post
  j2.upper = 0.05;
  r.joints.push_back(j2);
  s.robots.push_back({r, Pose::Identity(), false});
  // At q = 0 the tip cube spans x in [0.95, 1.05]; the post's near face is at 1.05 + gap.
  s.obstacles.push_back({"post", MakeBox(Vec3(0.1, 0.1, 0.1)), test::Translation(1.05 + gap + 0.05, 0, 0)});
  Pose wall = test::Translation(0.7, 0.72, 0);
  s.obstacles.push_back({"wall", MakeBox(Vec3(0.6, 0.02, 0.3)), wall});
  return s;
}

// Walks pair p's tree; calls leaf(lo, hi, level) for every leaf with its box.
template <typename F>
void ForEachLeaf(const CompiledScene& s, uint32_t p, F leaf) {
  const auto& t = s.cell_tree(p);
  const auto dims = s.cell_dims(t);
  const auto nodes = s.cell_nodes(t);
  struct Item {
    int32_t n;
    std::vector<double> lo, hi;
  };
  std::vector<Item> stack(1);
  stack[0].n = 0;
  for (const auto& d : dims) {
    stack[0].lo.push_back(d.lower);
    stack[0].hi.push_back(d.upper);
  }
  while (!stack.empty()) {
    Item it = stack.back();
    stack.pop_back();
    const auto& nd = nodes[it.n];
    if (nd.dim < 0) {
      leaf(it.lo, it.hi, nd.level);
      continue;
    }
    Item l = it, r = it;
    l.n = nd.child;
    l.hi[nd.dim] = nd.split;
    r.n = nd.child + 1;
    r.lo[nd.dim] = nd.split;
    stack.push_back(l);
    stack.push_back(r);
  }
}

// Every certified leaf of every tree: `per_box` configurations inside the box (its corners
// first, then random; the other joints anywhere in their limits), FCL distance above the
// leaf's level.
// Returns the number of certified leaves checked.
size_t ExpectCertifiedBoxesFar(const CompiledScene& s, int per_box, uint32_t seed) {
  std::mt19937 rng(seed);
  test::FclReference fcl(s);
  size_t checked = 0;
  for (uint32_t p = 0; p < s.pairs().size(); ++p) {
    const auto& t = s.cell_tree(p);
    if (t.node_count == 0) continue;
    const auto dims = s.cell_dims(t);
    ForEachLeaf(s, p, [&](const std::vector<double>& lo, const std::vector<double>& hi, double level) {
      if (level <= 0.0) return;
      ++checked;
      for (int k = 0; k < per_box; ++k) {
        Config q = test::RandomConfig(s, rng);
        for (size_t i = 0; i < dims.size(); ++i)  // corners and faces too: k < 2^dims picks corners
          q[dims[i].dof] = k < (1 << dims.size()) ? ((k >> i) & 1 ? hi[i] : lo[i])
                                                  : std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
        fcl.SetConfig(q);
        const double d = fcl.Distance(s.pairs()[p].a, s.pairs()[p].b);
        ASSERT_GT(d, level) << s.object_name(s.pairs()[p].a) << " - " << s.object_name(s.pairs()[p].b);
      }
    });
  }
  return checked;
}

TEST(CellCertificate, TwoJointSceneHasATreeWithCertifiedAndUncertifiedLeaves) {
  CompileOptions o;
  o.cell_fine_threshold = 0.001;
  o.cell_coarse_threshold = 0.01;
  const CompiledScene s = CompileScene(TwoJointScene(0.005), o);
  EXPECT_EQ(s.header().cell_thresholds[0], 0.001);
  EXPECT_EQ(s.header().cell_thresholds[1], 0.01);
  const int post = s.find_object("post"), wall = s.find_object("wall");
  int trees = 0;
  for (uint32_t p = 0; p < s.pairs_for(0.001).size(); ++p) {
    const auto& t = s.cell_tree(p);
    const auto& pr = s.pairs()[p];
    ASSERT_GT(t.node_count, 0u) << p;
    ++trees;
    EXPECT_EQ(t.dim_count, 2u);
    if (static_cast<int>(pr.b) == post || static_cast<int>(pr.a) == post) {
      // Never within 0.005: certified almost everywhere at 0.001, but not at 0.01 near j1 = 0.
      EXPECT_GT(t.certified_volume[0], 0.9);
      EXPECT_LT(t.certified_volume[1], t.certified_volume[0]);
    }
    if (static_cast<int>(pr.b) == wall || static_cast<int>(pr.a) == wall) {
      EXPECT_LT(t.certified_volume[0], 1.0);  // the wall is hit in part of the box
      EXPECT_GT(t.certified_volume[0], 0.2);
    }
  }
  EXPECT_EQ(trees, 2);
  EXPECT_GT(ExpectCertifiedBoxesFar(s, 40, 1), 10u);
}

TEST(CellCertificate, WalkCertifiesOnlyFarSubSegments) {
  CompileOptions o;
  o.cell_fine_threshold = 0.001;
  o.cell_coarse_threshold = 0.01;
  const CompiledScene s = CompileScene(TwoJointScene(0.005), o);
  test::FclReference fcl(s);
  std::mt19937 rng(3);
  int certified = 0, not_certified = 0;
  for (int k = 0; k < 400; ++k) {
    const Config a = test::RandomConfig(s, rng), b = test::RandomConfig(s, rng);
    for (uint32_t p = 0; p < s.pairs_for(0.001).size(); ++p)
      for (double T : {0.001, 0.01}) {
        const double t1 = 0.25 * (k % 4), t2 = t1 + 0.25;
        const bool cert = CellsCertifySegment(s, p, a.data(), b.data(), t1, t2, T);
        (cert ? certified : not_certified)++;
        if (!cert) continue;
        for (int i = 0; i <= 200; ++i) {
          const double t = t1 + (t2 - t1) * i / 200.0;
          const Config q = a + t * (b - a);
          fcl.SetConfig(q);
          ASSERT_GT(fcl.Distance(s.pairs()[p].a, s.pairs()[p].b), T) << "segment " << k << " pair " << p << " t " << t;
          EXPECT_GE(CellLevelAt(s, p, q.data()), T);
        }
      }
  }
  EXPECT_GT(certified, 100);
  EXPECT_GT(not_certified, 20);
  // Above the largest level nothing is certified; outside the root box neither.
  Config a = Config::Zero(2), b = Config::Zero(2);
  b[0] = 0.1;
  EXPECT_FALSE(CellsCertifySegment(s, 0, a.data(), b.data(), 0.0, 1.0, 0.011));
  const Config far = Config::Constant(2, 5.0);
  EXPECT_EQ(CellLevelAt(s, 0, far.data()), -1.0);
}

// The checkers with and without the certificates: the same verdict on every segment (they only
// remove work), and less work with them where trees exist.
void ExpectSameVerdicts(std::shared_ptr<const CompiledScene> s, int segments, uint32_t seed, bool expect_saving) {
  const DynamicChecker checker(s);
  CheckerWorkspace ws;
  std::mt19937 rng(seed);
  uint64_t pops[2] = {0, 0};
  int colliding = 0, n = 0;
  while (n < segments) {
    const Config a = test::RandomConfig(*s, rng);
    Config b = test::RandomConfig(*s, rng);
    b = a + 0.3 * (b - a);
    for (CheckMethod m : {CheckMethod::kRefined, CheckMethod::kAdaptive, CheckMethod::kFixed}) {
      Verdict v[2];
      for (int k = 0; k < 2; ++k) {
        CheckOptions o;
        o.method = m;
        o.use_cache = false;
        o.use_cells = k == 1;
        const CheckResult r = checker.CheckSegment(a, b, o, ws);
        v[k] = r.verdict;
        if (m == CheckMethod::kRefined) pops[k] += r.stats.queue_pops;
      }
      ASSERT_EQ(v[0], v[1]) << "method " << static_cast<int>(m) << " segment " << n;
      if (m == CheckMethod::kRefined && v[0] == Verdict::kColliding) ++colliding;
    }
    ++n;
  }
  std::printf("[cells] %s: %d segments, %d colliding, refined pops %llu without cells, %llu with\n",
              std::string(s->name()).c_str(), segments, colliding, static_cast<unsigned long long>(pops[0]),
              static_cast<unsigned long long>(pops[1]));
  if (expect_saving) {
    EXPECT_LT(pops[1], pops[0]);
  }
  EXPECT_LE(pops[1], pops[0]);
}

TEST(CellCertificate, CheckersAgreeWithAndWithoutCertificates) {
  CompileOptions o;
  o.cell_fine_threshold = 0.001;
  o.cell_coarse_threshold = 0.01;
  ExpectSameVerdicts(std::make_shared<const CompiledScene>(CompileScene(TwoJointScene(0.005), o)), 300, 5, true);
  ExpectSameVerdicts(std::make_shared<const CompiledScene>(CompileScene(MakeBuiltinScene("demo"))), 60, 6, false);
}

TEST(CellCertificate, SharedModelsCertifiedBoxesNeverComeClose) {
  for (const char* name : {"franka_fer", "kuka_iiwa14"}) {
    const std::string dir = test::SharedModel(name);
    if (dir.empty()) GTEST_SKIP() << "shared models absent";
    CompileOptions o;
    o.cell_max_boxes = 6000;  // bounded for CI; the default budget only adds finer boxes
    auto s = std::make_shared<const CompiledScene>(
        CompileScene(LoadSceneArgument(dir + "/robot.urdf", "", test::SharedModelsOptions()), o));
    SCOPED_TRACE(name);
    EXPECT_GT(ExpectCertifiedBoxesFar(*s, 6, 7), 50u);
    ExpectSameVerdicts(s, 40, 8, true);
  }
}

TEST(CellCertificate, OffMeansNoTrees) {
  CompileOptions o;
  o.cell_certificates = false;
  const CompiledScene s = CompileScene(TwoJointScene(0.005), o);
  for (uint32_t p = 0; p < s.pairs().size(); ++p) EXPECT_EQ(s.cell_tree(p).node_count, 0u);
  EXPECT_EQ(s.cell_threshold(), 0.0);
  const SceneDescription d = TwoJointScene(0.005);
  EXPECT_EQ(CompileScene(d).id(), CompileScene(d).id());  // deterministic with trees too
}

// Trees live inside the checksummed body; a blob edited consistently (checksum fixed) must
// still be rejected when its trees are malformed.
TEST(CellCertificate, MalformedTreesAreRejected) {
  const CompiledScene s = CompileScene(TwoJointScene(0.005));
  const std::vector<std::byte> bytes(s.bytes().begin(), s.bytes().end());
  flat::Header h0;
  std::memcpy(&h0, bytes.data(), sizeof h0);
  const auto& nodes_ref = h0.sections[flat::kCellNodes];
  const auto& trees_ref = h0.sections[flat::kCellTrees];
  ASSERT_GT(nodes_ref.count, 2u);
  auto edited = [&](auto edit) {
    std::vector<std::byte> b = bytes;
    auto* nodes = reinterpret_cast<flat::CellNode*>(b.data() + nodes_ref.offset);
    auto* trees = reinterpret_cast<flat::CellTreeRecord*>(b.data() + trees_ref.offset);
    edit(nodes, trees);
    flat::Header h;
    std::memcpy(&h, b.data(), sizeof h);
    h.checksum = internal::BlobChecksum(std::span<const std::byte>(b).subspan(sizeof(flat::Header)));
    std::memcpy(b.data(), &h, sizeof h);
    return b;
  };
  EXPECT_NO_THROW(CompiledScene::FromBytes(edited([](flat::CellNode*, flat::CellTreeRecord*) {})));
  auto rejected = [&](auto edit, const char* what) {
    try {
      CompiledScene::FromBytes(edited(edit));
      ADD_FAILURE() << what << ": accepted";
    } catch (const BlobError& e) {
      EXPECT_NE(std::string(e.what()).find("cell"), std::string::npos) << e.what();
    }
  };
  rejected([](flat::CellNode* n, flat::CellTreeRecord*) { n[0].child = 0; }, "child loop");
  rejected([](flat::CellNode* n, flat::CellTreeRecord*) { n[0].child = 1 << 30; }, "child out of range");
  rejected([](flat::CellNode* n, flat::CellTreeRecord*) { n[0].dim = 7; }, "dimension out of range");
  rejected([](flat::CellNode* n, flat::CellTreeRecord*) { n[2].dim = -1, n[2].level = 0.5; }, "unknown level");
  rejected([](flat::CellNode*, flat::CellTreeRecord* t) { t[0].node_count = 1u << 30; }, "tree out of range");
}

// A joint fixed by its limits (lower == upper, as some URDFs fix a joint) is a zero-width box
// dimension: the scene compiles, its trees validate when the bytes are loaded again, and the
// certificates change no verdict. (It used to fail the compile: "bad dimension".)
TEST(CellCertificate, JointFixedByItsLimitsIsAZeroWidthDimension) {
  SceneDescription d = TwoJointScene(0.005);
  JointDescription& j2 = d.robots[0].robot.joints[1];
  j2.lower = j2.upper = 0.03;
  CompileOptions o;
  o.cell_fine_threshold = 0.001;
  o.cell_coarse_threshold = 0.01;
  const CompiledScene compiled = CompileScene(d, o);
  bool zero_width = false;
  for (uint32_t p = 0; p < compiled.pairs().size(); ++p)
    for (const flat::CellDim& dim : compiled.cell_dims(compiled.cell_tree(p))) zero_width |= dim.lower == dim.upper;
  EXPECT_TRUE(zero_width) << "no tree has the fixed joint as a dimension: the test no longer tests it";
  std::vector<std::byte> copy(compiled.bytes().begin(), compiled.bytes().end());
  const auto loaded = std::make_shared<const CompiledScene>(CompiledScene::FromBytes(copy));
  ExpectSameVerdicts(loaded, 200, 8, false);
}

// Bounds over a continuous joint cover one turn: a mimic follower whose pose does not repeat
// every turn of its leader is refused with the joints named; an integer multiplier compiles.
TEST(CellCertificate, MimicOfAContinuousJointMustRepeatEveryTurn) {
  auto scene = [](double multiplier, JointType follower) {
    SceneDescription d = TwoJointScene(0.005);
    d.robots[0].robot.joints[0].type = JointType::kContinuous;
    JointDescription& j2 = d.robots[0].robot.joints[1];
    j2.type = follower;
    j2.mimic = MimicDescription{"j1", multiplier, 0.0};
    return d;
  };
  test::ExpectThrowWith<RobotModelError>([&] { CompileScene(scene(0.5, JointType::kRevolute)); },
                                         {"joint 'j2' mimic", "follows continuous joint 'j1'", "multiplier 0.5"});
  test::ExpectThrowWith<RobotModelError>([&] { CompileScene(scene(1.0, JointType::kPrismatic)); },
                                         {"joint 'j2' mimic", "as a prismatic joint"});
  // The follower adds no dof: one joint value drives both.
  EXPECT_EQ(CompileScene(scene(-2.0, JointType::kRevolute)).dof(), 1u);
  EXPECT_EQ(CompileScene(scene(3.0, JointType::kContinuous)).dof(), 1u);
}

}  // namespace
}  // namespace adcc
