// Shared pieces of the service tests (tests/service/*_test.cc): in-process references, the
// fixture that stops its daemon, a batch heavy enough to outlast deadlines and cancels.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>

#include <spawn.h>
#include <sys/wait.h>

#include <atomic>
#include <future>
#include <limits>
#include <map>
#include <random>
#include <thread>

#include "adcc/checker/checker_pool.h"
#include "adcc/checker/segment_sampler.h"
#include "adcc/base/errors.h"
#include "adcc/base/utf8.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/scene_file.h"
#include "test_util.h"
#include "adcc/wire/convert.h"
#include "adcc/wire/dds.h"
#include "adcc/wire/scene_info.h"
#include "service/daemon_fixture.h"

namespace adcc::service_test {


inline std::shared_ptr<const CompiledScene> Builtin(const std::string& name) {
  return std::make_shared<const CompiledScene>(CompileScene(MakeBuiltinScene(name)));
}

inline std::vector<std::pair<Config, Config>> Segments(const std::shared_ptr<const CompiledScene>& scene, size_t n,
                                                uint64_t seed, SegmentKind kind = SegmentKind::kAny) {
  SegmentSamplerOptions so;
  so.seed = seed;
  so.kind = kind;
  return SampleSegments(DynamicChecker(scene), n, so);
}

inline void ExpectSameResults(const std::vector<CheckResult>& remote, const std::vector<CheckResult>& local) {
  ASSERT_EQ(remote.size(), local.size());
  for (size_t i = 0; i < local.size(); ++i) {
    EXPECT_EQ(remote[i].verdict, local[i].verdict) << "path " << i;
    EXPECT_EQ(remote[i].error, local[i].error) << "path " << i;
    EXPECT_EQ(remote[i].free_prefix, local[i].free_prefix) << "path " << i;
    EXPECT_EQ(remote[i].witness.has_value(), local[i].witness.has_value()) << "path " << i;
    if (remote[i].witness && local[i].witness) {
      EXPECT_EQ(remote[i].witness->t, local[i].witness->t);
      EXPECT_EQ(remote[i].witness->segment, local[i].witness->segment);
      EXPECT_EQ(remote[i].witness->a, local[i].witness->a);
      EXPECT_EQ(remote[i].witness->b, local[i].witness->b);
      EXPECT_EQ(remote[i].witness->q, local[i].witness->q);
    }
    EXPECT_EQ(remote[i].stats.bv_tests, local[i].stats.bv_tests) << "path " << i;
  }
}

/// Paths whose remote answer differs from the in-process one (thread-safe: no gtest asserts),
/// or 1 when the request failed as a whole.
inline int Mismatches(const BatchResult& remote, const std::vector<CheckResult>& local) {
  if (remote.error != ErrorCode::kOk || remote.paths.size() != local.size()) return 1;
  int n = 0;
  for (size_t i = 0; i < local.size(); ++i)
    n += remote.paths[i].verdict != local[i].verdict || remote.paths[i].stats.bv_tests != local[i].stats.bv_tests;
  return n;
}

struct ServiceTest : ::testing::Test {
  void TearDown() override {
    if (daemon) {
      daemon->Stop();
      daemon->RemoveSegments();
    }
  }
  std::unique_ptr<test::Daemon> daemon;
};

// A batch heavy enough to outlast the deadline and the cancel below (2 workers).
inline CheckRequest HeavyRequest(const std::shared_ptr<const CompiledScene>& scene, size_t n) {
  CheckOptions o;
  o.epsilon = 0;
  o.use_cache = false;
  return SegmentRequest(Segments(scene, n, 14), o, scene->id());
}

}  // namespace adcc::service_test
