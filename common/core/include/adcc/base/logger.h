// Diagnostics through a logger the caller owns. The library never writes to stdout or stderr:
// warnings (an SRDF naming unknown links, urdfdom's warnings) go to the Logger passed in
// LoadOptions, or nowhere.
#pragma once

#include <mutex>
#include <string_view>

namespace adcc {

enum class LogLevel { kDebug, kInfo, kWarn, kError };

/// "debug", "info", "warn", "error".
const char* LogLevelName(LogLevel level) noexcept;

/// Receives the library's diagnostics. Loads may run on several threads at once, so Log must be
/// thread safe; it is called without any library lock held.
class Logger {
 public:
  virtual ~Logger() = default;
  virtual void Log(LogLevel level, std::string_view message) const = 0;
};

/// Drops everything (what a nullptr logger means).
class NullLogger final : public Logger {
 public:
  void Log(LogLevel, std::string_view) const override {}
};

/// One line per message on stderr, "adcc: LEVEL: message", for messages at `min_level` and
/// above. For command-line tools; a server passes its own logger.
class StderrLogger final : public Logger {
 public:
  explicit StderrLogger(LogLevel min_level = LogLevel::kInfo) : min_level_(min_level) {}
  void Log(LogLevel level, std::string_view message) const override;

 private:
  LogLevel min_level_;
  mutable std::mutex mutex_;  // whole lines, even from several threads
};

/// `logger->Log(level, message)`, or nothing when `logger` is null.
inline void Log(const Logger* logger, LogLevel level, std::string_view message) {
  if (logger != nullptr) logger->Log(level, message);
}

}  // namespace adcc
