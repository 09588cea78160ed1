// Structured logs: one JSON object per line on stderr, one line per event, so that logs can
// be grepped by people and parsed by machines:
//   {"ts":"2026-12-16T13:30:00.123Z","level":"info","event":"request_done","client":"...",...}
#pragma once

#include <nlohmann/json.hpp>

#include <cstdio>
#include <mutex>
#include <string>

#include "adcc/base/logger.h"

namespace adcc::server {

/// "debug", "info", "warn", "error"; throws std::invalid_argument for anything else.
LogLevel ParseLogLevel(const std::string& s);

class EventLog : public Logger {
 public:
  explicit EventLog(LogLevel min = LogLevel::kInfo, std::FILE* out = stderr) : min_(min), out_(out) {}
  bool enabled(LogLevel l) const { return l >= min_; }
  /// As the core's Logger (loader warnings): {"event": "loader", "message": ...}.
  void Log(LogLevel level, std::string_view message) const override;
  /// Writes {"ts", "level", "event", ...fields}. Text that is not valid UTF-8 is replaced,
  /// never thrown on.
  void Log(LogLevel level, const std::string& event,
           nlohmann::ordered_json fields = nlohmann::ordered_json::object()) const;
  void Info(const std::string& event, nlohmann::ordered_json fields = nlohmann::ordered_json::object()) const {
    Log(LogLevel::kInfo, event, std::move(fields));
  }
  void Warn(const std::string& event, nlohmann::ordered_json fields = nlohmann::ordered_json::object()) const {
    Log(LogLevel::kWarn, event, std::move(fields));
  }
  void Error(const std::string& event, nlohmann::ordered_json fields = nlohmann::ordered_json::object()) const {
    Log(LogLevel::kError, event, std::move(fields));
  }
  void Debug(const std::string& event, nlohmann::ordered_json fields = nlohmann::ordered_json::object()) const {
    Log(LogLevel::kDebug, event, std::move(fields));
  }

 private:
  LogLevel min_;
  std::FILE* out_;
  mutable std::mutex mutex_;
};

}  // namespace adcc::server
