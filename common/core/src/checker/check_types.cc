#include "adcc/checker/check_types.h"

namespace adcc {

const char* CheckMethodName(CheckMethod m) {
  switch (m) {
    case CheckMethod::kAdaptive: return "adaptive";
    case CheckMethod::kRefined: return "refined";
    case CheckMethod::kFixed: return "fixed";
  }
  return "unknown";
}

std::optional<CheckMethod> ParseCheckMethod(std::string_view name) {
  for (const CheckMethod m : {CheckMethod::kRefined, CheckMethod::kAdaptive, CheckMethod::kFixed})
    if (name == CheckMethodName(m)) return m;
  return std::nullopt;
}

std::vector<std::string> CheckMethodNames() { return {"refined", "adaptive", "fixed"}; }

const char* VerdictName(Verdict v) {
  switch (v) {
    case Verdict::kFree: return "free";
    case Verdict::kColliding: return "colliding";
    case Verdict::kUndecided: return "undecided";
    case Verdict::kInvalid: return "invalid";
  }
  return "unknown";
}

const char* ErrorCodeName(ErrorCode c) {
  switch (c) {
    case ErrorCode::kOk: return "ok";
    case ErrorCode::kInvalidArgument: return "invalid_argument";
    case ErrorCode::kUnknownScene: return "unknown_scene";
    case ErrorCode::kProtocolMismatch: return "protocol_mismatch";
    case ErrorCode::kTooLarge: return "too_large";
    case ErrorCode::kBusy: return "busy";
    case ErrorCode::kCancelled: return "cancelled";
    case ErrorCode::kDeadlineExceeded: return "deadline_exceeded";
    case ErrorCode::kBudgetExhausted: return "budget_exhausted";
    case ErrorCode::kResolutionLimit: return "resolution_limit";
    case ErrorCode::kSceneInvalid: return "scene_invalid";
    case ErrorCode::kInternal: return "internal";
    case ErrorCode::kUnavailable: return "unavailable";
  }
  return "unknown";
}

}  // namespace adcc
