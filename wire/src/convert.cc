#include "adcc/wire/convert.h"

#include "adcc/wire/dds.h"

namespace adcc::wire {

void ToWire(const CheckOptions& o, adcc_wire_Options& w) {
  w.method = static_cast<int32_t>(o.method);
  w.epsilon = o.epsilon;
  w.clearance = o.clearance;
  w.delta = o.delta;
  w.max_bv_tests = o.max_bv_tests;
  w.max_seconds = o.max_seconds;
  w.free_prefix = o.free_prefix;
  w.use_cache = o.use_cache;
}

std::optional<CheckOptions> FromWire(const adcc_wire_Options& w) {
  if (w.method < 0 || w.method > static_cast<int32_t>(CheckMethod::kFixed)) return std::nullopt;
  CheckOptions o;
  o.method = static_cast<CheckMethod>(w.method);
  o.epsilon = w.epsilon;
  o.clearance = w.clearance;
  o.delta = w.delta;
  o.max_bv_tests = w.max_bv_tests;
  o.max_seconds = w.max_seconds;
  o.free_prefix = w.free_prefix;
  o.use_cache = w.use_cache;
  return o;
}

void ToWire(const CheckStats& s, adcc_wire_Stats& w) {
  w.bv_tests = s.bv_tests;
  w.tri_tests = s.tri_tests;
  w.distance_queries = s.distance_queries;
  w.fk_configs = s.fk_configs;
  w.queue_pops = s.queue_pops;
  w.cache_hits = s.cache_hits;
  w.resumed_entries = s.resumed_entries;
  w.time_ns = s.time_ns;
}

CheckStats FromWire(const adcc_wire_Stats& w) {
  CheckStats s;
  s.bv_tests = w.bv_tests;
  s.tri_tests = w.tri_tests;
  s.distance_queries = w.distance_queries;
  s.fk_configs = w.fk_configs;
  s.queue_pops = w.queue_pops;
  s.cache_hits = w.cache_hits;
  s.resumed_entries = w.resumed_entries;
  s.time_ns = w.time_ns;
  return s;
}

ErrorCode ErrorFromWire(int32_t code) {
  if (code < 0 || code > static_cast<int32_t>(ErrorCode::kUnavailable)) return ErrorCode::kInternal;
  return static_cast<ErrorCode>(code);
}

Verdict VerdictFromWire(int32_t code) {
  if (code < 0 || code > static_cast<int32_t>(Verdict::kInvalid)) return Verdict::kUndecided;
  return static_cast<Verdict>(code);
}

RequestMessage::RequestMessage(const std::string& client_id, uint64_t request_id, const std::string& server_id,
                               const CheckRequest& request, double deadline_s, bool stream) {
  CopyBounded(msg_.client_id, client_id);
  msg_.request_id = request_id;
  msg_.protocol_version = kProtocolVersion;
  CopyBounded(msg_.server_id, server_id);
  CopyBounded(msg_.scene_id, request.scene.hex());
  ToWire(request.options, msg_.options);
  msg_.deadline_s = deadline_s;
  msg_.stream = stream;
  msg_.dof = request.paths.empty() || request.paths[0].empty() ? 0 : static_cast<uint32_t>(request.paths[0][0].size());
  q_.resize(request.paths.size());
  paths_.resize(request.paths.size());
  for (size_t i = 0; i < request.paths.size(); ++i) {
    for (const Config& q : request.paths[i]) q_[i].insert(q_[i].end(), q.data(), q.data() + q.size());
    paths_[i].q._buffer = q_[i].data();
    paths_[i].q._length = paths_[i].q._maximum = static_cast<uint32_t>(q_[i].size());
    paths_[i].q._release = false;
  }
  msg_.paths._buffer = paths_.data();
  msg_.paths._length = msg_.paths._maximum = static_cast<uint32_t>(paths_.size());
  msg_.paths._release = false;
}

ResultMessage::ResultMessage(const std::string& client_id, uint64_t request_id, const std::string& server_id,
                             bool final) {
  CopyBounded(msg_.client_id, client_id);
  msg_.request_id = request_id;
  msg_.protocol_version = kProtocolVersion;
  CopyBounded(msg_.server_id, server_id);
  msg_.final = final;
  msg_.error = 0;
  msg_.message = const_cast<char*>("");
}

void ResultMessage::SetError(ErrorCode code, const std::string& message, double retry_after_s) {
  msg_.error = static_cast<int32_t>(code);
  message_ = message;
  msg_.retry_after_s = retry_after_s;
}

void ResultMessage::AddPath(uint32_t index, const CheckResult& r, const std::vector<std::string>* names) {
  adcc_wire_PathResult p{};
  p.index = index;
  p.verdict = static_cast<int32_t>(r.verdict);
  p.error = static_cast<int32_t>(r.error);
  p.free_prefix = r.free_prefix;
  ToWire(r.stats, p.stats);
  messages_.push_back(r.message);
  int w = -1;
  if (r.witness) {
    adcc_wire_Witness x{};
    x.segment = static_cast<uint32_t>(r.witness->segment);
    x.t = r.witness->t;
    x.a = r.witness->a;
    x.b = r.witness->b;
    if (names != nullptr && r.witness->a < names->size() && r.witness->b < names->size()) {
      CopyBounded(x.object_a, (*names)[r.witness->a]);
      CopyBounded(x.object_b, (*names)[r.witness->b]);
    }
    q_.emplace_back(r.witness->q.data(), r.witness->q.data() + r.witness->q.size());
    x.q._buffer = q_.back().data();
    x.q._length = x.q._maximum = static_cast<uint32_t>(q_.back().size());
    x.q._release = false;
    witnesses_.push_back(x);
    w = static_cast<int>(witnesses_.size()) - 1;
  }
  witness_of_.push_back(w);
  paths_.push_back(p);
}

void ResultMessage::SetTotals(uint32_t paths_total, const CheckStats& stats) {
  msg_.paths_total = paths_total;
  ToWire(stats, msg_.stats);
}

const adcc_wire_CheckResult* ResultMessage::Finish() {
  msg_.message = const_cast<char*>(message_.c_str());
  for (size_t i = 0; i < paths_.size(); ++i) {
    paths_[i].message = const_cast<char*>(messages_[i].c_str());
    if (witness_of_[i] >= 0) {
      paths_[i].witness._buffer = &witnesses_[static_cast<size_t>(witness_of_[i])];
      paths_[i].witness._length = paths_[i].witness._maximum = 1;
    } else {
      paths_[i].witness._buffer = nullptr;
      paths_[i].witness._length = paths_[i].witness._maximum = 0;
    }
    paths_[i].witness._release = false;
  }
  msg_.paths._buffer = paths_.data();
  msg_.paths._length = msg_.paths._maximum = static_cast<uint32_t>(paths_.size());
  msg_.paths._release = false;
  return &msg_;
}

CheckResult FromWire(const adcc_wire_PathResult& w, std::string* name_a, std::string* name_b) {
  CheckResult r;
  r.verdict = VerdictFromWire(w.verdict);
  r.error = ErrorFromWire(w.error);
  r.message = PeerString(w.message);
  if (r.verdict != static_cast<Verdict>(w.verdict) || r.error != static_cast<ErrorCode>(w.error))
    r.message += " (unknown verdict/error code " + std::to_string(w.verdict) + "/" + std::to_string(w.error) + ")";
  r.free_prefix = w.free_prefix;
  r.stats = FromWire(w.stats);
  if (w.witness._length > 0 && w.witness._buffer != nullptr) {
    const adcc_wire_Witness& x = w.witness._buffer[0];
    Witness& out = r.witness.emplace();
    out.segment = static_cast<int32_t>(x.segment);
    out.t = x.t;
    out.a = x.a;
    out.b = x.b;
    out.q = Eigen::Map<const VecX>(x.q._buffer, x.q._length);
    if (name_a) *name_a = PeerText(x.object_a);
    if (name_b) *name_b = PeerText(x.object_b);
  }
  return r;
}

}  // namespace adcc::wire
