// adcc.plan (in process) and Client.plan (against adccd): SBL / A-SBL (sbl_planner.h) over the
// planner seam, LocalPathChecker or RemotePathChecker, with optional shortcut smoothing
// (path_smoothing.h). The GIL is released while planning; the progress callback takes it, and
// Ctrl-C (seen there, about every progress period) cancels the run.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <atomic>
#include <memory>

#include "adcc/client/client.h"
#include "adcc/client/remote_path_checker.h"
#include "adcc/base/errors.h"
#include "adcc/planner/local_path_checker.h"
#include "adcc/planner/path_smoothing.h"
#include "adcc/planner/plan_types.h"
#include "adcc/planner/sbl_planner.h"
#include "bindings.h"
#include "scene_handle.h"

namespace adcc::python {
namespace {

py::dict ProgressDict(const PlanProgress& p) {
  py::dict d;
  d["iterations"] = p.iterations;
  d["milestones"] = p.milestones;
  d["configs_checked"] = p.configs_checked;
  d["candidates"] = p.candidates;
  d["segments_checked"] = p.segments_checked;
  d["segments_rejected"] = p.segments_rejected;
  d["seconds"] = p.seconds;
  return d;
}

py::array_t<double> PathArray(const std::vector<Config>& path, size_t dof) {
  py::array_t<double> a({static_cast<py::ssize_t>(path.size()), static_cast<py::ssize_t>(dof)});
  auto v = a.mutable_unchecked<2>();
  for (size_t i = 0; i < path.size(); ++i)
    for (size_t j = 0; j < dof; ++j) v(i, j) = path[i][static_cast<Eigen::Index>(j)];
  return a;
}

}  // namespace

py::object Plan(PathChecker& checker, py::handle start_obj, py::handle goal_obj, const py::kwargs& kwargs) {
  const size_t dof = checker.space().dof();
  SblOptions so;
  so.check = OptionsFromKwargs(kwargs, {"seed", "max_milestones", "rho", "connect_fraction",
                                        "smooth", "on_progress", "progress_period", "time_limit"});
  // The planner's own budget is `time_limit` (max_seconds is the check budget per candidate path).
  const double time_limit = KwargDouble(kwargs, "time_limit", 60.0);
  so.seed = static_cast<uint64_t>(KwargDouble(kwargs, "seed", 1));
  so.max_milestones = static_cast<uint64_t>(KwargDouble(kwargs, "max_milestones", 0));
  so.rho = KwargDouble(kwargs, "rho", so.rho);
  so.connect_fraction = KwargDouble(kwargs, "connect_fraction", so.connect_fraction);
  if (!(so.rho > 0 && so.rho <= 1)) throw InputError("plan", "rho", "must be in (0, 1]");
  if (!(so.connect_fraction > 0 && so.connect_fraction <= 1)) throw InputError("plan", "connect_fraction", "must be in (0, 1]");
  const int smooth = KwargInt(kwargs, "smooth", 0);
  if (smooth < 0) throw InputError("plan", "smooth", "must be >= 0 (shortcut iterations)");
  const Config start = ToConfig(start_obj, dof, "start"), goal = ToConfig(goal_obj, dof, "goal");

  std::atomic<bool> cancel{false};
  PlanControl control;
  control.max_seconds = time_limit;
  control.cancel = &cancel;
  control.progress_period_s = KwargDouble(kwargs, "progress_period", 0.5);
  py::object on_progress = kwargs.contains("on_progress") ? py::reinterpret_borrow<py::object>(kwargs["on_progress"])
                                                          : py::none();
  if (!on_progress.is_none() && !PyCallable_Check(on_progress.ptr()))
    throw py::type_error("on_progress must be callable: on_progress(dict)");
  bool interrupted = false;
  // On the planning (= calling) thread, which has released the GIL: take it back to call
  // Python and to see Ctrl-C.
  control.on_progress = [&](const PlanProgress& p) {
    py::gil_scoped_acquire locked;
    if (PyErr_CheckSignals() != 0) {
      interrupted = true;
      cancel = true;
      PyErr_Clear();
      return;
    }
    if (on_progress.is_none()) return;
    try {
      on_progress(ProgressDict(p));
    } catch (py::error_already_set& e) {
      e.discard_as_unraisable("adcc: on_progress callback");
    }
  };
  PlanResult r;
  SmoothingResult s;
  {
    py::gil_scoped_release unlocked;
    r = SblPlanner(checker, so).Solve(start, goal, control);
    if (r.status == PlanStatus::kSolved && smooth > 0 && !cancel) {
      SmoothingOptions sm;
      sm.check = so.check;
      sm.seed = so.seed;
      sm.iterations = smooth;
      PlanControl sc = control;
      sc.max_seconds = time_limit;
      s = ShortcutSmoothing(checker, r.path, sm, sc);
    }
  }
  if (interrupted) {
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }

  py::module_ types = py::module_::import("types");
  py::dict out;
  out["status"] = std::string(PlanStatusName(r.status));
  out["solved"] = r.status == PlanStatus::kSolved;
  out["message"] = r.message;
  out["certified"] = r.certified;
  out["path"] = r.status == PlanStatus::kSolved ? py::object(PathArray(r.path, dof)) : py::none();
  out["length"] = r.status == PlanStatus::kSolved ? PathLength(r.path) : 0.0;
  out["progress"] = ProgressDict(r.progress);
  out["check_stats"] = r.check_stats;
  if (r.status == PlanStatus::kSolved && smooth > 0) {
    py::dict sd;
    sd["status"] = std::string(PlanStatusName(s.status));
    sd["message"] = s.message;
    sd["path"] = PathArray(s.path, dof);
    sd["initial_length"] = s.initial_length;
    sd["final_length"] = s.final_length;
    sd["shortcuts"] = s.shortcuts;
    out["smoothed"] = types.attr("SimpleNamespace")(**sd);
  } else {
    out["smoothed"] = py::none();
  }
  return types.attr("SimpleNamespace")(**out);
}

py::object PlanLocal(const std::shared_ptr<SceneHandle>& scene, py::handle start, py::handle goal,
                     const py::kwargs& kwargs) {
  if (!scene) throw py::type_error("plan: scene must be an adcc.Scene");
  LocalPathChecker checker(scene->scene);
  return Plan(checker, start, goal, kwargs);
}

py::object PlanRemote(Client& client, const RemoteScene& scene, py::handle start, py::handle goal,
                      const py::kwargs& kwargs) {
  RemotePathChecker checker(client, scene);
  return Plan(checker, start, goal, kwargs);
}

void BindPlan(py::module_& m) {
  m.def("plan", &PlanLocal, py::arg("scene").none(false), py::arg("start"), py::arg("goal"),
        R"(Plans from start to goal with SBL / A-SBL (Sanchez and Latombe's lazy bi-directional planner).

With method "refined" (default) or "adaptive" it is A-SBL: every path returned is certified free
at clearance epsilon (result.certified); with method "fixed" it is SBL over FIXED-RES-BISECTION at
resolution delta (a sampler: not certified). Keyword arguments: the check options (method,
epsilon, clearance, delta, max_bv_tests, max_seconds per candidate path), seed (1),
time_limit (60 s), max_milestones (0 = none), rho (0.25), connect_fraction (0.25),
smooth (shortcut iterations afterwards, 0 = none), on_progress(dict) (about every
progress_period = 0.5 s). Returns a namespace: status ('solved', 'time_limit', 'invalid_query',
...), solved, message, certified, path ((k, dof) or None), length, progress (dict),
check_stats, smoothed (status, path, initial_length, final_length, shortcuts; or None).)");
}

}  // namespace adcc::python
