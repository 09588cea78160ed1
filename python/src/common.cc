// Enums, result types, numpy conversion, options and the exception translator.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "adcc/client/client.h"
#include "adcc/base/errors.h"
#include "adcc/base/format.h"
#include "bindings.h"

namespace adcc::python {
namespace {

/// numpy.asarray(obj) as float64, C order, after checking that it holds real numbers.
py::array_t<double, py::array::c_style> AsDoubleArray(py::handle obj, const std::string& what) {
  py::object arr;
  try {
    arr = py::module_::import("numpy").attr("asarray")(obj);
  } catch (py::error_already_set& e) {
    // A ragged list, or objects numpy cannot read.
    throw ConfigurationError(what, "", std::string("not an array of numbers: ") + e.what());
  }
  const std::string kind = py::str(arr.attr("dtype").attr("kind"));
  if (kind != "f" && kind != "i" && kind != "u")
    throw ConfigurationError(what, "",
                             "expected real numbers (a float or integer array), got dtype " +
                                 std::string(py::str(arr.attr("dtype"))));
  return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(arr);
}

std::string ShapeText(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

/// Checks `count` rows of `dof` values for finiteness; `where(i)` names row i.
template <typename Where>
void CheckFinite(const double* p, size_t rows, size_t dof, const std::string& what, Where where) {
  for (size_t i = 0; i < rows; ++i)
    for (size_t j = 0; j < dof; ++j)
      if (!std::isfinite(p[i * dof + j]))
        throw ConfigurationError(what, where(i) + "joint " + std::to_string(j),
                                 "not a finite number (" + FormatNumber(p[i * dof + j]) + ")");
}

std::vector<Config> Rows(const double* p, size_t rows, size_t dof) {
  std::vector<Config> out;
  out.reserve(rows);
  for (size_t i = 0; i < rows; ++i) out.push_back(Eigen::Map<const VecX>(p + i * dof, static_cast<Eigen::Index>(dof)));
  return out;
}

void CheckDof(const py::array& a, size_t dof, const std::string& what, const std::string& expected) {
  if (static_cast<size_t>(a.shape(a.ndim() - 1)) != dof)
    throw ConfigurationError(what, "", "expected shape " + expected + " with dof = " + std::to_string(dof) +
                                           " (the scene's joints), got " + ShapeText(a));
}

}  // namespace

double MonotonicSeconds(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}

PyCheckResult ToPy(const CheckResult& r, const std::vector<std::string>& names) {
  PyCheckResult p;
  p.verdict = r.verdict;
  p.error = r.error;
  p.message = r.message;
  p.free_prefix = r.free_prefix;
  p.stats = r.stats;
  if (r.witness) {
    auto name = [&](uint32_t i) { return i < names.size() ? names[i] : "object " + std::to_string(i); };
    p.witness = PyWitness{r.witness->t, r.witness->segment, r.witness->q, r.witness->a, r.witness->b,
                          name(r.witness->a), name(r.witness->b)};
  }
  return p;
}

PyBatchResult ToPy(std::vector<CheckResult> results, const std::vector<std::string>& names) {
  PyBatchResult b;
  b.results.reserve(results.size());
  for (const auto& r : results) {
    b.results.push_back(ToPy(r, names));
    b.stats += r.stats;
  }
  return b;
}

Config ToConfig(py::handle obj, size_t dof, const std::string& what) {
  const auto a = AsDoubleArray(obj, what);
  if (a.ndim() != 1) throw ConfigurationError(what, "", "expected shape (dof,) = (" + std::to_string(dof) + ",), got " + ShapeText(a));
  CheckDof(a, dof, what, "(dof,)");
  CheckFinite(a.data(), 1, dof, what, [](size_t) { return std::string(); });
  return Rows(a.data(), 1, dof)[0];
}

std::vector<Config> ToPath(py::handle obj, size_t dof, const std::string& what) {
  const auto a = AsDoubleArray(obj, what);
  if (a.ndim() != 2) throw ConfigurationError(what, "", "expected waypoints of shape (k, dof), got " + ShapeText(a));
  CheckDof(a, dof, what, "(k, dof)");
  const size_t k = static_cast<size_t>(a.shape(0));
  if (k < 2) throw ConfigurationError(what, "", "a path needs at least 2 waypoints, got " + std::to_string(k));
  CheckFinite(a.data(), k, dof, what, [](size_t i) { return "waypoint " + std::to_string(i) + ", "; });
  return Rows(a.data(), k, dof);
}

std::vector<std::vector<Config>> ToPaths(py::handle obj, size_t dof, const std::string& what) {
  std::vector<std::vector<Config>> paths;
  // A list/tuple of arrays may be ragged (paths of different lengths): each one on its own.
  if (!py::isinstance<py::array>(obj) && py::isinstance<py::sequence>(obj) && !py::isinstance<py::str>(obj)) {
    const auto seq = py::reinterpret_borrow<py::sequence>(obj);
    bool ragged = false;
    for (size_t i = 0; i < seq.size() && !ragged; ++i) {
      py::object item = seq[i];
      ragged = py::len(item) != py::len(seq[0]);
    }
    if (ragged) {
      for (size_t i = 0; i < seq.size(); ++i) paths.push_back(ToPath(seq[i], dof, what + "[" + std::to_string(i) + "]"));
      return paths;
    }
  }
  const auto a = AsDoubleArray(obj, what);
  if (a.ndim() != 3)
    throw ConfigurationError(what, "",
                             "expected segments of shape (n, 2, dof), paths of shape (n, k, dof) or a list of "
                             "(k, dof) arrays, got " + ShapeText(a));
  CheckDof(a, dof, what, "(n, k, dof)");
  const size_t n = static_cast<size_t>(a.shape(0)), k = static_cast<size_t>(a.shape(1));
  if (n > 0 && k < 2) throw ConfigurationError(what, "", "each path needs at least 2 waypoints, got shape " + ShapeText(a));
  CheckFinite(a.data(), n * k, dof, what, [k](size_t row) {
    return "index " + std::to_string(row / k) + ", waypoint " + std::to_string(row % k) + ", ";
  });
  paths.reserve(n);
  for (size_t i = 0; i < n; ++i) paths.push_back(Rows(a.data() + i * k * dof, k, dof));
  return paths;
}

namespace {

const std::vector<std::string> kOptionNames = {"method",       "epsilon",     "clearance", "delta",
                                               "free_prefix",  "max_bv_tests", "max_seconds", "use_cache"};

double NonNegative(py::handle v, const char* name) {
  double x;
  try {
    x = py::cast<double>(v);
  } catch (const py::cast_error&) {
    throw InputError("options", name, "expected a number, got " + std::string(py::str(py::type::of(v).attr("__name__"))));
  }
  if (!std::isfinite(x) || x < 0) throw InputError("options", name, "must be a finite number >= 0, got " + FormatNumber(x));
  return x;
}

/// True / False (or numpy's bool); strings and other objects are refused, not read as truthy.
bool Flag(py::handle v, const char* name) {
  if (!py::isinstance<py::bool_>(v) && std::string(py::str(py::type::of(v).attr("__name__"))) != "bool_")
    throw InputError("options", name, "expected True or False");
  return PyObject_IsTrue(v.ptr()) == 1;
}

}  // namespace

CheckOptions OptionsFromKwargs(const py::kwargs& kwargs, const std::vector<std::string>& also_allowed) {
  CheckOptions o;
  for (auto [key, value] : kwargs) {
    const std::string k = py::str(key);
    if (std::find(kOptionNames.begin(), kOptionNames.end(), k) == kOptionNames.end() &&
        std::find(also_allowed.begin(), also_allowed.end(), k) == also_allowed.end()) {
      std::string known;
      for (const auto& n : kOptionNames) known += (known.empty() ? "" : ", ") + n;
      for (const auto& n : also_allowed) known += ", " + n;
      throw py::type_error("unexpected keyword argument '" + k + "' (known: " + known + ")");
    }
    if (k == "method") {
      if (py::isinstance<CheckMethod>(value)) {
        o.method = py::cast<CheckMethod>(value);
      } else {
        const std::string m = py::str(value);
        const std::optional<CheckMethod> method = ParseCheckMethod(m);
        if (!method) throw InputError("options", "method", "expected 'refined', 'adaptive' or 'fixed', got '" + m + "'");
        o.method = *method;
      }
    } else if (k == "epsilon") {
      o.epsilon = NonNegative(value, "epsilon");
    } else if (k == "clearance") {
      o.clearance = NonNegative(value, "clearance");
    } else if (k == "delta") {
      o.delta = NonNegative(value, "delta");
      if (o.delta == 0) throw InputError("options", "delta", "must be > 0");
    } else if (k == "free_prefix") {
      o.free_prefix = Flag(value, "free_prefix");
    } else if (k == "use_cache") {
      o.use_cache = Flag(value, "use_cache");
    } else if (k == "max_seconds") {
      o.max_seconds = NonNegative(value, "max_seconds");
    } else if (k == "max_bv_tests") {
      const double x = NonNegative(value, "max_bv_tests");
      if (x != std::floor(x) || x > 1.8e19) throw InputError("options", "max_bv_tests", "expected a whole number >= 0");
      o.max_bv_tests = static_cast<uint64_t>(x);
    }
  }
  return o;
}

double KwargDouble(const py::kwargs& kwargs, const char* name, double fallback) {
  return kwargs.contains(name) && !kwargs[name].is_none() ? NonNegative(kwargs[name], name) : fallback;
}

int KwargInt(const py::kwargs& kwargs, const char* name, int fallback) {
  if (!kwargs.contains(name) || kwargs[name].is_none()) return fallback;
  try {
    return py::cast<int>(kwargs[name]);
  } catch (const py::cast_error&) {
    throw InputError("options", name, "expected an integer");
  }
}

namespace {

// The exception classes live in adcc/_errors.py (several bases: adcc.InputError is both an
// adcc.Error and a ValueError). Raised with their attributes set.
[[noreturn]] void Raise(const char* cls_name, const std::string& message, const py::dict& attrs) {
  py::object cls = py::module_::import("adcc._errors").attr(cls_name);
  py::object exc = cls(message);
  for (auto [k, v] : attrs) exc.attr(k) = v;
  PyErr_SetObject(cls.ptr(), exc.ptr());
  throw py::error_already_set();
}

void RaiseInput(const char* cls, const InputError& e) {
  py::dict attrs;
  attrs["source"] = e.source();
  attrs["element"] = e.element();
  Raise(cls, e.what(), attrs);
}

}  // namespace

/// The Python class of a service error code (adcc/_errors.py).
const char* ServiceErrorClass(ErrorCode code) {
  switch (code) {
    case ErrorCode::kBusy:
      return "BusyError";
    case ErrorCode::kUnavailable:
      return "UnavailableError";
    case ErrorCode::kDeadlineExceeded:
      return "DeadlineExceededError";
    case ErrorCode::kInvalidArgument:
    case ErrorCode::kTooLarge:
    case ErrorCode::kUnknownScene:
    case ErrorCode::kSceneInvalid:
    case ErrorCode::kProtocolMismatch:
      return "InvalidRequestError";
    case ErrorCode::kCancelled:
      return "CancelledError";
    default:
      return "ServiceError";
  }
}

[[noreturn]] void RaiseService(ErrorCode code, const std::string& message, double retry_after, py::object result) {
  py::dict attrs;
  attrs["code"] = code;
  attrs["retry_after"] = retry_after;
  attrs["result"] = result;
  Raise(ServiceErrorClass(code), std::string(ErrorCodeName(code)) + ": " + message, attrs);
}

void BindCommon(py::module_& m) {
  py::enum_<Verdict>(m, "Verdict", py::arithmetic(), "A path's answer (check_types.h).")
      .value("FREE", Verdict::kFree, "certified collision-free along the whole path (adaptive, refined)")
      .value("COLLIDING", Verdict::kColliding, "a configuration on it collides, or is closer than epsilon")
      .value("UNDECIDED", Verdict::kUndecided, "a budget, deadline or cancel stopped it first (never free)")
      .value("INVALID", Verdict::kInvalid, "bad input (message says which)");
  py::enum_<CheckMethod>(m, "Method", py::arithmetic(), "Which dynamic checker.")
      .value("ADAPTIVE", CheckMethod::kAdaptive, "ADAPTIVE-BISECTION (Fig. 2), per object pair")
      .value("REFINED", CheckMethod::kRefined, "REFINED-ADAPTIVE-BISECTION (Section VI), per BV pair; the default")
      .value("FIXED", CheckMethod::kFixed, "FIXED-RES-BISECTION, the sampling baseline (may miss collisions)");
  py::enum_<ErrorCode>(m, "ErrorCode", py::arithmetic(), "Why a result is not decided (wire contract).")
      .value("OK", ErrorCode::kOk)
      .value("INVALID_ARGUMENT", ErrorCode::kInvalidArgument)
      .value("UNKNOWN_SCENE", ErrorCode::kUnknownScene)
      .value("PROTOCOL_MISMATCH", ErrorCode::kProtocolMismatch)
      .value("TOO_LARGE", ErrorCode::kTooLarge)
      .value("BUSY", ErrorCode::kBusy)
      .value("CANCELLED", ErrorCode::kCancelled)
      .value("DEADLINE_EXCEEDED", ErrorCode::kDeadlineExceeded)
      .value("BUDGET_EXHAUSTED", ErrorCode::kBudgetExhausted)
      .value("RESOLUTION_LIMIT", ErrorCode::kResolutionLimit)
      .value("SCENE_INVALID", ErrorCode::kSceneInvalid)
      .value("INTERNAL", ErrorCode::kInternal)
      .value("UNAVAILABLE", ErrorCode::kUnavailable);

  py::class_<CheckStats>(m, "Stats", "Work counters of a query (check_stats.h).")
      .def_readonly("bv_tests", &CheckStats::bv_tests, "bounding-volume pair tests")
      .def_readonly("tri_tests", &CheckStats::tri_tests, "triangle pair tests")
      .def_readonly("distance_queries", &CheckStats::distance_queries, "eta evaluations")
      .def_readonly("fk_configs", &CheckStats::fk_configs, "configurations at which forward kinematics ran")
      .def_readonly("queue_pops", &CheckStats::queue_pops, "priority-queue entries worked")
      .def_readonly("cache_hits", &CheckStats::cache_hits, "segments answered or resumed from the cache")
      .def_readonly("resumed_entries", &CheckStats::resumed_entries, "queue entries restored from the cache")
      .def_readonly("time_ns", &CheckStats::time_ns, "wall time of the query in nanoseconds")
      .def("as_dict",
           [](const CheckStats& s) {
             py::dict d;
             d["bv_tests"] = s.bv_tests;
             d["tri_tests"] = s.tri_tests;
             d["distance_queries"] = s.distance_queries;
             d["fk_configs"] = s.fk_configs;
             d["queue_pops"] = s.queue_pops;
             d["cache_hits"] = s.cache_hits;
             d["resumed_entries"] = s.resumed_entries;
             d["time_ns"] = s.time_ns;
             return d;
           })
      .def("__repr__", [](const CheckStats& s) {
        return "Stats(bv_tests=" + std::to_string(s.bv_tests) + ", tri_tests=" + std::to_string(s.tri_tests) +
               ", queue_pops=" + std::to_string(s.queue_pops) + ", time_ns=" + std::to_string(s.time_ns) + ")";
      });

  py::class_<PyWitness>(m, "Witness", "Where a colliding path collides.")
      .def_readonly("t", &PyWitness::t, "fraction along the colliding segment, in [0, 1]")
      .def_readonly("segment", &PyWitness::segment, "which segment of the path")
      .def_property_readonly("q", [](const PyWitness& w) { return VecX(w.q); }, "the colliding configuration (dof,)")
      .def_readonly("a", &PyWitness::a, "object index of the pair's first object")
      .def_readonly("b", &PyWitness::b, "object index of the pair's second object")
      .def_readonly("a_name", &PyWitness::a_name)
      .def_readonly("b_name", &PyWitness::b_name)
      .def("__repr__", [](const PyWitness& w) {
        return "Witness(segment=" + std::to_string(w.segment) + ", t=" + FormatNumber(w.t) + ", pair=('" + w.a_name +
               "', '" + w.b_name + "'))";
      });

  py::class_<PyCheckResult>(m, "CheckResult", "The answer for one path (a segment is a path of two waypoints).")
      .def_readonly("verdict", &PyCheckResult::verdict)
      .def_readonly("error", &PyCheckResult::error, "set for undecided and invalid results")
      .def_readonly("message", &PyCheckResult::message, "why it is undecided or invalid")
      .def_readonly("witness", &PyCheckResult::witness, "set iff colliding")
      .def_readonly("free_prefix", &PyCheckResult::free_prefix,
                    "certified-free prefix in segment units (k + f); computed for colliding paths only with "
                    "free_prefix=True")
      .def_readonly("stats", &PyCheckResult::stats)
      .def_property_readonly("free", [](const PyCheckResult& r) { return r.verdict == Verdict::kFree; })
      .def("__bool__", [](const PyCheckResult& r) { return r.verdict == Verdict::kFree; },
           "True iff certified free")
      .def("__repr__", [](const PyCheckResult& r) {
        std::string s = "CheckResult(" + std::string(VerdictName(r.verdict));
        if (r.witness) s += ", segment " + std::to_string(r.witness->segment) + " t=" + FormatNumber(r.witness->t) +
                            " '" + r.witness->a_name + "' <-> '" + r.witness->b_name + "'";
        if (!r.message.empty()) s += ", " + r.message;
        return s + ")";
      });

  py::class_<PyBatchResult>(m, "BatchResult",
                            "The answers of a batch in request order; verdicts also as numpy arrays.")
      .def_readonly("results", &PyBatchResult::results, "one CheckResult per path (a list copy)")
      .def_readonly("stats", &PyBatchResult::stats, "summed over the paths")
      .def_readonly("server_id", &PyBatchResult::server_id, "remote: the server(s) that answered")
      .def_readonly("request_id", &PyBatchResult::request_id, "remote: the request's id")
      .def_readonly("threads", &PyBatchResult::threads, "local: worker threads of the pool")
      .def_readonly("started", &PyBatchResult::started, "when checking began, on time.monotonic()'s clock")
      .def_readonly("finished", &PyBatchResult::finished, "when checking ended, on time.monotonic()'s clock")
      .def_property_readonly(
          "verdicts",
          [](const PyBatchResult& b) {
            py::array_t<int8_t> a(static_cast<py::ssize_t>(b.results.size()));
            auto v = a.mutable_unchecked<1>();
            for (size_t i = 0; i < b.results.size(); ++i) v(i) = static_cast<int8_t>(b.results[i].verdict);
            return a;
          },
          "(n,) int8: the Verdict values (0 free, 1 colliding, 2 undecided, 3 invalid)")
      .def_property_readonly(
          "free",
          [](const PyBatchResult& b) {
            py::array_t<bool> a(static_cast<py::ssize_t>(b.results.size()));
            auto v = a.mutable_unchecked<1>();
            for (size_t i = 0; i < b.results.size(); ++i) v(i) = b.results[i].verdict == Verdict::kFree;
            return a;
          },
          "(n,) bool: certified free")
      .def_property_readonly(
          "free_prefix",
          [](const PyBatchResult& b) {
            py::array_t<double> a(static_cast<py::ssize_t>(b.results.size()));
            auto v = a.mutable_unchecked<1>();
            for (size_t i = 0; i < b.results.size(); ++i) v(i) = b.results[i].free_prefix;
            return a;
          },
          "(n,) float64: each path's certified-free prefix in segment units")
      .def_property_readonly(
          "witness_t",
          [](const PyBatchResult& b) {
            py::array_t<double> a(static_cast<py::ssize_t>(b.results.size()));
            auto v = a.mutable_unchecked<1>();
            for (size_t i = 0; i < b.results.size(); ++i)
              v(i) = b.results[i].witness ? b.results[i].witness->segment + b.results[i].witness->t
                                          : std::numeric_limits<double>::quiet_NaN();
            return a;
          },
          "(n,) float64: the witness as segment + t along each colliding path, NaN elsewhere")
      .def("counts",
           [](const PyBatchResult& b) {
             size_t c[4] = {0, 0, 0, 0};
             for (const auto& r : b.results) ++c[static_cast<int>(r.verdict)];
             py::dict d;
             d["free"] = c[0];
             d["colliding"] = c[1];
             d["undecided"] = c[2];
             d["invalid"] = c[3];
             return d;
           }, "how many paths got each verdict")
      .def("__len__", [](const PyBatchResult& b) { return b.results.size(); })
      .def("__getitem__",
           [](const PyBatchResult& b, py::ssize_t i) {
             const py::ssize_t n = static_cast<py::ssize_t>(b.results.size());
             if (i < 0) i += n;
             if (i < 0 || i >= n) throw py::index_error("batch index out of range");
             return b.results[static_cast<size_t>(i)];
           })
      .def("__iter__", [](const PyBatchResult& b) { return py::iter(py::cast(b.results)); })
      .def("__repr__", [](const PyBatchResult& b) {
        size_t c[4] = {0, 0, 0, 0};
        for (const auto& r : b.results) ++c[static_cast<int>(r.verdict)];
        std::ostringstream s;
        s << "BatchResult(" << b.results.size() << " paths: " << c[0] << " free, " << c[1] << " colliding, " << c[2]
          << " undecided, " << c[3] << " invalid)";
        return s.str();
      });

  // C++ exceptions from the core and the client, as the classes of adcc/_errors.py.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigurationError& e) {
      RaiseInput("ConfigurationError", e);
    } catch (const RobotModelError& e) {
      RaiseInput("RobotModelError", e);
    } catch (const MeshError& e) {
      RaiseInput("MeshError", e);
    } catch (const SceneFileError& e) {
      RaiseInput("SceneFileError", e);
    } catch (const BlobError& e) {
      RaiseInput("BlobError", e);
    } catch (const InputError& e) {
      RaiseInput("InputError", e);
    } catch (const ClientError& e) {
      RaiseService(e.code(), e.what(), 0, py::none());
    }
  });
}

}  // namespace adcc::python
