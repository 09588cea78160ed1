// The caller-owned logger: level filtering of the stderr logger, and the null-safe helper.
#include "adcc/base/logger.h"

#include <gtest/gtest.h>

namespace adcc {
namespace {

TEST(Logger, StderrLoggerFiltersByLevel) {
  const StderrLogger logger(LogLevel::kWarn);
  testing::internal::CaptureStderr();
  logger.Log(LogLevel::kInfo, "not shown");
  logger.Log(LogLevel::kWarn, "shown");
  logger.Log(LogLevel::kError, "also shown");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "adcc: warning: shown\nadcc: error: also shown\n");
}

TEST(Logger, NullLoggersAreSilent) {
  testing::internal::CaptureStderr();
  Log(nullptr, LogLevel::kError, "dropped");
  NullLogger().Log(LogLevel::kError, "dropped");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

}  // namespace
}  // namespace adcc
