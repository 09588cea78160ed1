// Intake: what the daemon makes of one CheckRequest message. Pure functions over the decoded
// DDS sample (no DDS calls, no shared state), so that every rule is unit-tested and fuzzed
// (tests/service/intake_fuzz_test.cc): a message can only ever become a request-level error or
// a set of paths to check plus the paths already answered `invalid`.
#pragma once

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "adcc/checker/check_types.h"
#include "adcc/scene/compiled_scene.h"
#include "adcc_service.h"

namespace adcc::server {

struct IntakeLimits {
  size_t max_paths_per_request = 100'000;
  size_t max_waypoints_per_path = 10'000;
  size_t max_values_per_request = 20'000'000;  ///< doubles over all paths of one request
  double max_deadline_s = 3600;                ///< cap on (and default of) a request's deadline
};

/// A request answered as a whole (final message with this error and no paths).
struct RequestError {
  ErrorCode code;
  std::string message;
};

/// The header of a message: whom it is for and what it asks about.
struct RequestHeader {
  std::string client_id;
  uint64_t request_id = 0;
  SceneId scene;
};

/// Checks the protocol version and the scene id's form. `server_id` names this server in
/// messages.
std::variant<RequestHeader, RequestError> ParseHeader(const adcc_wire_CheckRequest& m, const std::string& server_id);

struct DecodedRequest {
  CheckRequest request;              ///< the paths that can be checked
  std::vector<uint32_t> index;       ///< request.paths[k] is path index[k] of the message
  std::vector<CheckResult> results;  ///< one per message path; the invalid ones filled in
  double deadline_s = 0;             ///< effective (capped, defaulted) deadline
  bool stream = false;
};

/// Checks method, sizes, dof and deadline against `scene` and `limits`, and splits the
/// paths: a path of a wrong length or with fewer than 2 waypoints is answered `invalid` here;
/// non-finite or out-of-limit values are left to the checker, which answers them `invalid`
/// naming the waypoint and joint.
std::variant<DecodedRequest, RequestError> DecodeRequest(const adcc_wire_CheckRequest& m, const RequestHeader& header,
                                                         const CompiledScene& scene, const IntakeLimits& limits);

}  // namespace adcc::server
