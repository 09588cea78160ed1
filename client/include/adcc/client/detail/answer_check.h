// What a client believes of a server's answer for one path. Peers are not trusted (a faulty
// server, or without DDS Security any participant): a result is taken only as far as it is
// consistent with what a checker can answer (check_types.h).
#pragma once

#include <string>
#include <vector>

#include "adcc/checker/check_types.h"

namespace adcc::client_detail {

/// `r` as received from `server` for `path` (the waypoints sent). Verdict and error code must
/// agree, a witness must come with a colliding verdict only, lie on the path (segment, t) and
/// have the path's dof; otherwise the result is undecided (kInternal, message naming the
/// server and the problem). The certified prefix is normalised: all of a free path, nothing
/// of an undecided or invalid one, for a collision at most up to its witness.
CheckResult CheckedAnswer(CheckResult r, const std::vector<Config>& path, const std::string& server);

}  // namespace adcc::client_detail
