#include "adcc/scene/scene_id.h"

#include <gtest/gtest.h>

#include <vector>

#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/detail/blob_id.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/world_compiler.h"

namespace adcc {
namespace {

TEST(SceneId, IsSha256) {
  const std::string abc = "abc";  // FIPS 180-2 test vector
  const SceneId id = SceneId::Of({reinterpret_cast<const std::byte*>(abc.data()), abc.size()});
  EXPECT_EQ(id.hex(), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(SceneId::FromHex(id.hex()), id);
  EXPECT_EQ(SceneId::FromHex("BA7816BF8F01CFEA414140DE5DAE2223B00361A396177A9CB410FF61F20015AD"), id);
  EXPECT_FALSE(SceneId::FromHex("xyz"));
  EXPECT_FALSE(SceneId::FromHex(std::string(64, 'g')));
  EXPECT_TRUE(SceneId{}.empty());
  EXPECT_FALSE(id.empty());
}

TEST(SceneId, NamesTheBlob) {
  const CompiledScene a = CompileScene(MakeBuiltinScene("demo"));
  const CompiledScene b = CompiledScene::FromBytes(a.bytes());
  EXPECT_EQ(a.id(), b.id());
  EXPECT_EQ(a.id(), internal::BlobId(a.bytes(), nullptr));
  const CompiledScene c = CompileScene(MakeBuiltinScene("fig11c"));
  EXPECT_FALSE(a.id() == c.id());
}

// The blob's offsets where one flipped byte must change the id: the header, the first and last
// byte of every region (a section, the padding after it), a byte inside every 64 KiB chunk.
std::vector<size_t> Probes(const CompiledScene& s) {
  std::vector<size_t> at = {0, sizeof(flat::Header) - 1, s.bytes().size() - 1};
  for (const flat::SectionRef& r : s.header().sections) {
    if (r.offset >= s.bytes().size()) continue;
    at.push_back(r.offset);
    if (r.offset > 0) at.push_back(r.offset - 1);  // the padding before it, or the last byte of the one before
  }
  for (size_t k = 1000; k < s.bytes().size(); k += internal::kBlobIdChunk) at.push_back(k);
  return at;
}

std::vector<std::byte> Flipped(std::span<const std::byte> bytes, size_t at) {
  std::vector<std::byte> copy(bytes.begin(), bytes.end());
  copy[at] ^= std::byte{1};
  return copy;
}

// The id covers every byte: one flipped anywhere (header, section, padding) gives another id.
TEST(SceneId, ChangesWithEveryByte) {
  const CompiledScene a = CompileScene(MakeBuiltinScene("fig11c"));
  ASSERT_GT(a.bytes().size(), 2 * internal::kBlobIdChunk);  // sections of several chunks
  for (const size_t at : Probes(a))
    EXPECT_FALSE(internal::BlobId(Flipped(a.bytes(), at), nullptr) == a.id()) << "byte " << at;
}

// A world's id reuses the robot's chunk digests, and only where the bytes are equal. Reusing a
// blob's own digests for a copy of it with one byte flipped must give the copy's own id: the
// reuse compares, it does not assume.
TEST(SceneId, ReusesADigestOnlyForEqualBytes) {
  auto [robot_part, world] = SplitWorld(MakeBuiltinScene("fig11c"));
  const CompiledScene robot = CompileScene(robot_part);
  const CompiledScene in_world = CompileWorld(robot, world);
  internal::BlobDigests robot_digests, world_digests;
  ASSERT_EQ(internal::BlobId(robot.bytes(), &robot_digests), robot.id());
  ASSERT_EQ(internal::BlobId(in_world.bytes(), &world_digests), in_world.id());
  EXPECT_EQ(internal::BlobId(in_world.bytes(), nullptr, {robot.bytes(), &robot_digests}), in_world.id());
  EXPECT_EQ(internal::BlobId(in_world.bytes(), nullptr, {in_world.bytes(), &world_digests}), in_world.id());
  for (const size_t at : Probes(in_world)) {
    const std::vector<std::byte> tampered = Flipped(in_world.bytes(), at);
    const SceneId fresh = internal::BlobId(tampered, nullptr);
    EXPECT_FALSE(fresh == in_world.id()) << "byte " << at;
    EXPECT_EQ(internal::BlobId(tampered, nullptr, {in_world.bytes(), &world_digests}), fresh) << "byte " << at;
    EXPECT_EQ(internal::BlobId(tampered, nullptr, {robot.bytes(), &robot_digests}), fresh) << "byte " << at;
  }
}

}  // namespace
}  // namespace adcc
