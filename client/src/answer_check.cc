#include "adcc/client/detail/answer_check.h"

namespace adcc::client_detail {

CheckResult CheckedAnswer(CheckResult r, const std::vector<Config>& path, const std::string& server) {
  const double segments = path.size() < 2 ? 0.0 : static_cast<double>(path.size() - 1);
  const Eigen::Index dof = path.empty() ? 0 : path.front().size();
  std::string problem;
  const bool decided = r.verdict == Verdict::kFree || r.verdict == Verdict::kColliding;
  if (decided && path.size() < 2) {
    problem = "a verdict for a path of fewer than 2 waypoints";
  } else if (decided != (r.error == ErrorCode::kOk)) {
    problem = "verdict and error code disagree";
  } else if (r.witness.has_value() != (r.verdict == Verdict::kColliding)) {
    problem = "a witness goes with a colliding verdict, and only with one";
  } else if (r.witness) {
    const Witness& w = *r.witness;
    if (w.segment < 0 || w.segment >= static_cast<int32_t>(segments) || !(w.t >= 0.0 && w.t <= 1.0))
      problem = "the witness is not on the path";
    else if (w.q.size() != dof || !w.q.allFinite())
      problem = "the witness configuration is not " + std::to_string(dof) + " finite values";
  }
  if (!problem.empty()) {
    CheckResult u;
    u.verdict = Verdict::kUndecided;
    u.error = ErrorCode::kInternal;
    u.message = "server " + server + " sent an inconsistent result (" + problem + "): not trusted";
    u.stats = r.stats;
    return u;
  }
  // The certified prefix: all of a free path, nothing of an undecided or invalid one, and for a
  // collision at most up to its witness.
  if (r.verdict == Verdict::kFree) {
    r.free_prefix = segments;
  } else if (r.verdict == Verdict::kColliding) {
    const double at = r.witness->segment + r.witness->t;
    if (!(r.free_prefix >= 0.0 && r.free_prefix <= at)) r.free_prefix = 0.0;
  } else {
    r.free_prefix = 0.0;
  }
  return r;
}
}  // namespace adcc::client_detail
