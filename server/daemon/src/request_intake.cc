#include "adcc/server/request_intake.h"

#include <cmath>

#include "adcc/base/utf8.h"

#include "adcc/wire/convert.h"
#include "adcc/wire/dds.h"

namespace adcc::server {

std::variant<RequestHeader, RequestError> ParseHeader(const adcc_wire_CheckRequest& m, const std::string& server_id) {
  RequestHeader h;
  h.client_id = wire::FromBounded(m.client_id);
  h.request_id = m.request_id;
  if (m.protocol_version != wire::kProtocolVersion)
    return RequestError{ErrorCode::kProtocolMismatch, "the client speaks protocol version " +
                                                          std::to_string(m.protocol_version) + ", server " + server_id +
                                                          " speaks version " + std::to_string(wire::kProtocolVersion)};
  const std::string hex = wire::FromBounded(m.scene_id);
  const auto id = SceneId::FromHex(hex);
  // The id is quoted from a stranger's bytes: made valid UTF-8 before it reaches a message.
  if (!id) return RequestError{ErrorCode::kInvalidArgument, "scene_id '" + ValidUtf8(hex) + "' is not 64 hex digits"};
  h.scene = *id;
  return h;
}

std::variant<DecodedRequest, RequestError> DecodeRequest(const adcc_wire_CheckRequest& m, const RequestHeader& header,
                                                         const CompiledScene& scene, const IntakeLimits& limits) {
  const uint32_t n = m.paths._length;
  const auto options = wire::FromWire(m.options);
  if (!options)
    return RequestError{ErrorCode::kInvalidArgument, "unknown method code " + std::to_string(m.options.method)};
  if (n > limits.max_paths_per_request)
    return RequestError{ErrorCode::kTooLarge, "the request has " + std::to_string(n) + " paths, the limit is " +
                                                  std::to_string(limits.max_paths_per_request)};
  // An empty batch names no dof (the client takes it from the paths): answered, as in
  // process, with no results.
  if (m.dof != scene.dof() && n > 0)
    return RequestError{ErrorCode::kInvalidArgument, "the request has dof " + std::to_string(m.dof) + ", scene '" +
                                                         std::string(scene.name()) + "' has " +
                                                         std::to_string(scene.dof())};
  uint64_t values = 0;
  for (uint32_t i = 0; i < n; ++i) values += m.paths._buffer[i].q._length;
  if (values > limits.max_values_per_request)
    return RequestError{ErrorCode::kTooLarge, "the request carries " + std::to_string(values) +
                                                  " configuration values, the limit is " +
                                                  std::to_string(limits.max_values_per_request)};
  if (!(m.deadline_s >= 0) || !std::isfinite(m.deadline_s))
    return RequestError{ErrorCode::kInvalidArgument, "deadline_s must be a finite number >= 0"};

  DecodedRequest d;
  d.stream = m.stream;
  d.deadline_s = m.deadline_s > 0 ? std::min(m.deadline_s, limits.max_deadline_s) : limits.max_deadline_s;
  d.request.scene = header.scene;
  d.request.options = *options;
  d.results.resize(n);
  const size_t dof = scene.dof();
  for (uint32_t i = 0; i < n; ++i) {
    const auto& q = m.paths._buffer[i].q;
    std::string problem;
    ErrorCode code = ErrorCode::kInvalidArgument;
    const std::string which = "path " + std::to_string(i) + ": ";
    if (dof == 0 || q._length % dof != 0) {
      problem = which + std::to_string(q._length) + " values is not a multiple of dof " + std::to_string(dof);
    } else if (q._length / dof < 2) {
      problem = which + std::to_string(q._length / dof) + " waypoint(s), at least 2 needed";
    } else if (q._length / dof > limits.max_waypoints_per_path) {
      code = ErrorCode::kTooLarge;
      problem = which + std::to_string(q._length / dof) + " waypoints, the limit is " +
                std::to_string(limits.max_waypoints_per_path);
    }
    if (!problem.empty()) {
      CheckResult& r = d.results[i];
      r.verdict = Verdict::kInvalid;
      r.error = code;
      r.message = problem;
      r.free_prefix = 0.0;
      continue;
    }
    std::vector<Config> waypoints;
    waypoints.reserve(q._length / dof);
    for (size_t w = 0; w < q._length / dof; ++w)
      waypoints.push_back(Eigen::Map<const VecX>(q._buffer + w * dof, static_cast<Eigen::Index>(dof)));
    d.request.paths.push_back(std::move(waypoints));
    d.index.push_back(i);
  }
  return d;
}

}  // namespace adcc::server
