#include "adcc/scene/scene_id.h"

#include <gtest/gtest.h>

#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"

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
  EXPECT_EQ(a.id(), SceneId::Of(a.bytes()));
  const CompiledScene c = CompileScene(MakeBuiltinScene("fig11c"));
  EXPECT_FALSE(a.id() == c.id());
}

}  // namespace
}  // namespace adcc
