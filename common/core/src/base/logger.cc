#include "adcc/base/logger.h"

#include <cstdio>

namespace adcc {

const char* LogLevelName(LogLevel level) noexcept {
  switch (level) {
    case LogLevel::kDebug:
      return "debug";
    case LogLevel::kInfo:
      return "info";
    case LogLevel::kWarn:
      return "warn";
    case LogLevel::kError:
      return "error";
  }
  return "?";
}

void StderrLogger::Log(LogLevel level, std::string_view message) const {
  if (level < min_level_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  std::fprintf(stderr, "adcc: %s: %.*s\n", level == LogLevel::kWarn ? "warning" : LogLevelName(level),
               static_cast<int>(message.size()), message.data());
}

}  // namespace adcc
