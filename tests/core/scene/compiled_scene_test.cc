#include "adcc/scene/compiled_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <cstring>
#include <filesystem>
#include <random>

#include "adcc/base/errors.h"
#include "adcc/proximity/static_check.h"
#include "adcc/scene/scene_compiler.h"
#include "test_util.h"

namespace adcc {
namespace {

CompiledScene ArmScene() { return CompileScene(test::MakeArmAndBox(4, Vec3(1.5, 1.0, 0), Vec3(0.4, 0.4, 0.4))); }

Config RandomConfig(const CompiledScene& s, std::mt19937& rng) {
  Config q(s.dof());
  for (size_t i = 0; i < s.dof(); ++i)
    q[i] = std::uniform_real_distribution<double>(s.dofs()[i].lower, s.dofs()[i].upper)(rng);
  return q;
}

TEST(CompiledScene, RoundTripThroughCopiedBytesGivesIdenticalAnswers) {
  const CompiledScene a = ArmScene();
  std::vector<std::byte> copy(a.bytes().begin(), a.bytes().end());
  const CompiledScene b = CompiledScene::FromBytes(copy);
  copy.assign(copy.size(), std::byte{0});  // b owns its own bytes
  ASSERT_EQ(a.bytes().size(), b.bytes().size());
  EXPECT_EQ(std::memcmp(a.bytes().data(), b.bytes().data(), a.bytes().size()), 0);
  std::mt19937 rng(7);
  int collisions = 0;
  for (int k = 0; k < 300; ++k) {
    const Config q = RandomConfig(a, rng);
    const auto ra = StaticCheck(a, q), rb = StaticCheck(b, q);
    EXPECT_EQ(ra.collides, rb.collides);
    EXPECT_EQ(ra.pairs, rb.pairs);
    EXPECT_EQ(ra.stats.bv_tests, rb.stats.bv_tests);
    collisions += ra.collides;
  }
  EXPECT_GT(collisions, 10);  // the scene really exercises both answers
  EXPECT_LT(collisions, 290);
}

TEST(CompiledScene, ViewUsesMemoryInPlace) {
  const CompiledScene a = ArmScene();
  auto buffer = std::make_shared<std::vector<uint64_t>>((a.bytes().size() + 7) / 8);
  std::memcpy(buffer->data(), a.bytes().data(), a.bytes().size());
  const CompiledScene v =
      CompiledScene::View({reinterpret_cast<const std::byte*>(buffer->data()), a.bytes().size()}, buffer);
  EXPECT_EQ(static_cast<const void*>(v.bytes().data()), static_cast<const void*>(buffer->data()));
  EXPECT_EQ(v.dof(), a.dof());
  EXPECT_EQ(v.object_name(0), a.object_name(0));
}

TEST(CompiledScene, CorruptBlobsAreRejectedWithBlobError) {
  const CompiledScene a = ArmScene();
  std::vector<std::byte> bytes(a.bytes().begin(), a.bytes().end());
  // Truncated.
  EXPECT_THROW(CompiledScene::FromBytes(std::span(bytes).first(bytes.size() - 8)), BlobError);
  EXPECT_THROW(CompiledScene::FromBytes(std::span(bytes).first(16)), BlobError);
  // One flipped byte in the body: checksum.
  auto flipped = bytes;
  flipped[flipped.size() / 2] ^= std::byte{0x5a};
  try {
    CompiledScene::FromBytes(flipped);
    FAIL() << "corrupt blob accepted";
  } catch (const BlobError& e) {
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
  }
  // Another version.
  auto versioned = bytes;
  flat::Header h;
  std::memcpy(&h, versioned.data(), sizeof h);
  h.version = flat::kVersion + 1;
  std::memcpy(versioned.data(), &h, sizeof h);
  EXPECT_THROW(CompiledScene::FromBytes(versioned), BlobError);
  // Not a blob at all.
  std::vector<std::byte> junk(4096, std::byte{'x'});
  EXPECT_THROW(CompiledScene::FromBytes(junk), BlobError);
}

TEST(CompiledScene, SavedFilesLoadAndCorruptFilesNameTheFile) {
  const CompiledScene a = ArmScene();
  const std::string path = ::testing::TempDir() + "/arm.adccs";
  SaveCompiledScene(a, path);
  const CompiledScene b = LoadCompiledScene(path);
  ASSERT_EQ(a.bytes().size(), b.bytes().size());
  EXPECT_EQ(std::memcmp(a.bytes().data(), b.bytes().data(), a.bytes().size()), 0);
  std::filesystem::resize_file(path, a.bytes().size() / 2);
  try {
    LoadCompiledScene(path);
    FAIL() << "truncated file accepted";
  } catch (const BlobError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadCompiledScene(path + ".missing"), InputError);
}

TEST(CompiledScene, ConfigurationsAreValidatedWithIndexAndJoint) {
  const CompiledScene s = ArmScene();
  Config expected(4);
  expected << 0.1, 0.2, 0.3, 0.4;
  EXPECT_EQ(s.ParseConfig("0.1, 0.2,0.3 0.4"), expected);
  try {
    s.ParseConfig("0.1,0.2,0.3");
    FAIL();
  } catch (const ConfigurationError& e) {
    EXPECT_NE(std::string(e.what()).find("expected 4 values, got 3"), std::string::npos) << e.what();
  }
  try {
    s.ParseConfig("0.1,nan,0.3,0");
    FAIL();
  } catch (const ConfigurationError& e) {
    EXPECT_NE(std::string(e.what()).find("entry 1 (joint 'joint2')"), std::string::npos) << e.what();
  }
  EXPECT_THROW(s.ParseConfig("0.1,abc,0.3,0"), ConfigurationError);
  EXPECT_THROW(s.ParseConfig("0.1,0,4.0,0"), ConfigurationError);  // outside [-pi, pi]
  EXPECT_THROW(StaticCheck(s, Config::Zero(5)), ConfigurationError);
}

TEST(CompiledScene, PairFilteringCountsAddUp) {
  const CompiledScene s = ArmScene();
  const auto& c = s.pair_counts();
  // 5 robot objects (base + 4 links) + 1 box = 6 objects, 15 pairs.
  EXPECT_EQ(c.all, 15u);
  EXPECT_EQ(c.rigid, 1u);     // base - box
  EXPECT_EQ(c.adjacent, 4u);  // base-link1, link1-link2, ...
  EXPECT_EQ(c.rigid + c.adjacent + c.disabled + c.culled + c.candidates, c.all);
  // Culled pairs stay in the blob after the pruned ones, for requests asking for more
  // clearance than they were culled for (CompiledScene::pairs_for).
  EXPECT_EQ(c.candidates + c.culled, s.pairs().size());
  EXPECT_EQ(s.pairs_for(0.0).size(), c.candidates - c.pruned);
  EXPECT_EQ(s.pairs_for(std::numeric_limits<double>::infinity()).size(), s.pairs().size());
}

// Swept-sphere culling is certified for one gap: a request asking for more clearance than
// that must still test the culled pair (it used to be dropped from the blob).
TEST(CompiledScene, CulledPairsAreTestedWhenTheClearanceAsksForMore) {
  const CompiledScene s = ArmScene();
  ASSERT_GT(s.pair_counts().culled, 0u);
  const size_t active = s.pairs_for(0.0).size();
  EXPECT_LT(active, s.pairs().size());
  EXPECT_GT(s.prune_threshold(), 0.0);
  EXPECT_EQ(s.pairs_for(s.prune_threshold()).size(), active);
  EXPECT_EQ(s.pairs_for(std::nextafter(s.prune_threshold(), 1e300)).size(), s.pairs().size());
  for (size_t p = active; p < s.pairs().size(); ++p) EXPECT_EQ(s.pairs()[p].pruned, 1u);
}

}  // namespace
}  // namespace adcc
