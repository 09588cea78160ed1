// What the three binding files share: the Python-facing result types (CheckResult, BatchResult
// as Python sees them: object names resolved, verdicts also as numpy arrays), the conversion of
// numpy input to configurations (shape, dtype and finiteness checked, naming the index), and
// check options from keyword arguments. Bad input throws adcc::InputError subclasses, which the
// module's translator turns into the ValueError subclasses of adcc/_errors.py.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "adcc/checker/check_types.h"
#include "adcc/base/check_stats.h"
#include "adcc/base/types.h"

namespace adcc {
class Client;
struct RemoteScene;
}  // namespace adcc

namespace adcc::python {

namespace py = pybind11;

/// A colliding configuration with the names of the pair (Witness, resolved).
struct PyWitness {
  double t = 0;
  int32_t segment = 0;
  VecX q;
  uint32_t a = 0, b = 0;
  std::string a_name, b_name;
};

/// One path's answer, as CheckResult says (check_types.h).
struct PyCheckResult {
  Verdict verdict = Verdict::kUndecided;  // as CheckResult: never free unless a checker said so
  ErrorCode error = ErrorCode::kInternal;
  std::string message;
  std::optional<PyWitness> witness;
  double free_prefix = 0.0;
  CheckStats stats;
};

/// A batch's answers in request order, with the summed stats and when the check ran (seconds on
/// time.monotonic()'s clock: CLOCK_MONOTONIC, as std::chrono::steady_clock in libstdc++).
struct PyBatchResult {
  std::vector<PyCheckResult> results;
  CheckStats stats;
  std::string server_id;  ///< remote only
  uint64_t request_id = 0;
  int threads = 0;  ///< local only: pool threads
  double started = 0, finished = 0;
};

PyCheckResult ToPy(const CheckResult& r, const std::vector<std::string>& object_names);
PyBatchResult ToPy(std::vector<CheckResult> results, const std::vector<std::string>& object_names);

/// Seconds on the monotonic clock (comparable with Python's time.monotonic()).
double MonotonicSeconds(std::chrono::steady_clock::time_point t = std::chrono::steady_clock::now());

/// A (dof,) configuration from anything numpy.asarray takes; `what` names it in errors.
/// Checks the dtype (real numbers), the shape and finiteness; not the joint limits (those the
/// checker reports as an invalid result naming the waypoint and joint, as the CLI does).
Config ToConfig(py::handle obj, size_t dof, const std::string& what);
/// (k, dof) waypoints of one path, k >= 2.
std::vector<Config> ToPath(py::handle obj, size_t dof, const std::string& what);
/// A batch: an (n, 2, dof) or (n, k, dof) array, an (n, dof) array read as one path (only when
/// `allow_single_path`), or a sequence of (k_i, dof) arrays (paths of different lengths).
std::vector<std::vector<Config>> ToPaths(py::handle obj, size_t dof, const std::string& what);

/// Keyword arguments common to every check: method, epsilon, clearance, delta, free_prefix,
/// max_bv_tests, max_seconds, use_cache (anything else is a TypeError, as in Python). Values
/// are validated (InputError naming the option).
CheckOptions OptionsFromKwargs(const py::kwargs& kwargs, const std::vector<std::string>& also_allowed = {});
/// A float keyword argument that OptionsFromKwargs let through (`also_allowed`).
double KwargDouble(const py::kwargs& kwargs, const char* name, double fallback);
int KwargInt(const py::kwargs& kwargs, const char* name, int fallback);

/// SBL / A-SBL against adccd (plan.cc); Client.plan.
py::object PlanRemote(Client& client, const RemoteScene& scene, py::handle start, py::handle goal,
                      const py::kwargs& kwargs);

void BindCommon(py::module_& m);
void BindPlan(py::module_& m);
void BindLocal(py::module_& m);
void BindRemote(py::module_& m);
void BindWorld(py::module_& m);

}  // namespace adcc::python
