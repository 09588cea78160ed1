// Conversions between the core's request/result types (common/, no DDS) and the wire types
// generated from idl/adcc_service.idl. Outgoing messages own the storage their sequences
// point into; incoming codes are validated (a peer may speak a newer protocol).
#pragma once

#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "adcc/checker/check_types.h"
#include "adcc_service.h"

namespace adcc::wire {

inline constexpr int32_t kProtocolVersion = adcc_wire_PROTOCOL_VERSION;

void ToWire(const CheckOptions& o, adcc_wire_Options& w);
/// nullopt when the method code is unknown.
std::optional<CheckOptions> FromWire(const adcc_wire_Options& w);
void ToWire(const CheckStats& s, adcc_wire_Stats& w);
CheckStats FromWire(const adcc_wire_Stats& w);
/// Unknown codes (from a newer peer) map to kInternal / kUndecided with the code in `message`.
ErrorCode ErrorFromWire(int32_t code);
Verdict VerdictFromWire(int32_t code);

/// A CheckRequest on its way out (client side).
class RequestMessage {
 public:
  RequestMessage(const std::string& client_id, uint64_t request_id, const std::string& server_id,
                 const CheckRequest& request, double deadline_s, bool stream);
  RequestMessage(const RequestMessage&) = delete;
  RequestMessage& operator=(const RequestMessage&) = delete;
  const adcc_wire_CheckRequest* get() const { return &msg_; }
  adcc_wire_CheckRequest* get() { return &msg_; }

 private:
  adcc_wire_CheckRequest msg_{};
  std::vector<adcc_wire_Path> paths_;
  std::vector<std::vector<double>> q_;
};

/// A CheckResult message on its way out (server side): one streamed path, or the final
/// message with every path.
class ResultMessage {
 public:
  ResultMessage(const std::string& client_id, uint64_t request_id, const std::string& server_id, bool final);
  ResultMessage(const ResultMessage&) = delete;
  ResultMessage& operator=(const ResultMessage&) = delete;
  /// A request-level error (final messages).
  void SetError(ErrorCode code, const std::string& message, double retry_after_s = 0);
  /// `object_names` turns witness indices into names (may be null).
  void AddPath(uint32_t index, const CheckResult& r, const std::vector<std::string>* object_names);
  void SetTotals(uint32_t paths_total, const CheckStats& stats);
  /// Points the sequences at the storage; call after the last AddPath.
  const adcc_wire_CheckResult* Finish();

 private:
  adcc_wire_CheckResult msg_{};
  std::string message_;
  std::vector<adcc_wire_PathResult> paths_;
  std::deque<std::string> messages_;  // deque: stable addresses
  std::deque<adcc_wire_Witness> witnesses_;
  std::deque<std::vector<double>> q_;
  std::vector<int> witness_of_;  // per path: index into witnesses_, or -1
};

/// A wire PathResult as a core result. Witness object names are returned in `a`/`b` names.
CheckResult FromWire(const adcc_wire_PathResult& w, std::string* name_a = nullptr, std::string* name_b = nullptr);

}  // namespace adcc::wire
