// adcc.Client: adcc::Client (client/include/adcc/client/client.h) for Python. Uploads, blocking
// and asynchronous checks with a per-path callback, cancel, servers(). Waits happen without the
// GIL; callbacks from the client's C++ threads take it. Request-level errors raise the service
// exception classes of adcc/_errors.py, with the partial BatchResult attached.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <future>
#include <memory>

#include "adcc/client/client.h"
#include "adcc/base/errors.h"
#include "bindings.h"
#include "editable_scene_handle.h"
#include "scene_handle.h"

namespace adcc::python {

const char* ServiceErrorClass(ErrorCode code);
[[noreturn]] void RaiseService(ErrorCode code, const std::string& message, double retry_after, py::object result);

namespace {

/// The C++ client, closed without the GIL: its destructor joins the callback thread, which may
/// be waiting for the GIL to call into Python.
struct PyClient {
  std::unique_ptr<Client> client;
  ~PyClient() { Close(); }
  void Close() {
    if (!client) return;
    if (Py_IsInitialized() && PyGILState_Check()) {
      py::gil_scoped_release unlocked;
      client.reset();
    } else {
      client.reset();
    }
  }
  Client& get() {
    if (!client) throw py::value_error("the client is closed");
    return *client;
  }
};

/// A Python callable held by C++ threads: called and dropped with the GIL held.
struct PyCallback {
  py::object fn;
  explicit PyCallback(py::object f) : fn(std::move(f)) {}
  ~PyCallback() {
    if (!Py_IsInitialized()) {
      fn.release();  // the interpreter is gone: leak rather than touch it
      return;
    }
    py::gil_scoped_acquire locked;
    fn = py::object();
  }
};

PyBatchResult FromBatch(const BatchResult& r, const std::vector<std::string>& names) {
  PyBatchResult b = ToPy(r.paths, names);
  b.stats = r.stats;
  b.server_id = r.server_id;
  b.request_id = r.request_id;
  return b;
}

/// The final answer, or the service exception for a request-level error (a cancel is not an
/// error: the cancelled paths are undecided with ErrorCode.CANCELLED).
PyBatchResult Finish(const BatchResult& r, const std::vector<std::string>& names) {
  PyBatchResult b = FromBatch(r, names);
  if (r.error != ErrorCode::kOk && r.error != ErrorCode::kCancelled)
    RaiseService(r.error, (r.server_id.empty() ? "" : "server " + r.server_id + ": ") + r.message, r.retry_after_s,
                 py::cast(b));
  return b;
}

/// Waits for `f` without the GIL, in slices, so that Ctrl-C (a pending signal) stops the wait;
/// false on timeout (timeout < 0: none).
bool Wait(std::shared_future<BatchResult>& f, double timeout, const std::function<void()>& on_interrupt) {
  const auto until = std::chrono::steady_clock::now() +
                     std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                         std::chrono::duration<double>(timeout < 0 ? 1e9 : timeout));
  for (;;) {
    std::future_status s;
    {
      py::gil_scoped_release unlocked;
      const auto slice = std::min(until, std::chrono::steady_clock::now() + std::chrono::milliseconds(100));
      s = f.wait_until(slice);
    }
    if (s == std::future_status::ready) return true;
    if (PyErr_CheckSignals() != 0) {
      if (on_interrupt) on_interrupt();
      throw py::error_already_set();
    }
    if (std::chrono::steady_clock::now() >= until) return false;
  }
}

/// What check_async returns: the request id, the answer to come, cancel.
struct PendingCheck {
  std::shared_ptr<PyClient> client;
  uint64_t request_id = 0;
  std::shared_future<BatchResult> future;
  std::vector<std::string> names;
  std::shared_ptr<PyCallback> on_path;

  bool done() const { return future.wait_for(std::chrono::seconds(0)) == std::future_status::ready; }
  PyBatchResult result(std::optional<double> timeout) {
    const uint64_t id = request_id;
    auto c = client;
    if (!Wait(future, timeout ? *timeout : -1.0, [c, id] {
          if (c->client) c->client->Cancel(id);
        }))
    {
      PyErr_SetString(PyExc_TimeoutError, "no answer within the timeout (the request goes on; cancel() drops it)");
      throw py::error_already_set();
    }
    BatchResult r;
    try {
      r = future.get();
    } catch (const ClientError& e) {
      RaiseService(e.code(), e.what(), 0, py::none());
    }
    return Finish(r, names);
  }
  void cancel() { client->get().Cancel(request_id); }
};

std::shared_ptr<PyClient> MakeClient(uint32_t domain, const std::string& interface, const std::vector<std::string>& peers,
                                     bool multicast, double lease, const std::string& security_dir,
                                     const std::string& identity, const std::string& client_id, double connect_timeout,
                                     double grace) {
  // DDS domain ids map to ports: Cyclone accepts 0..232.
  if (domain > 232) throw InputError("Client", "domain", "must be in 0..232, got " + std::to_string(domain));
  if (!(lease > 0)) throw InputError("Client", "lease", "must be > 0 seconds");
  if (!(connect_timeout >= 0)) throw InputError("Client", "connect_timeout", "must be >= 0 seconds");
  if (!(grace >= 0)) throw InputError("Client", "grace", "must be >= 0 seconds");
  ClientOptions o;
  o.dds.domain = domain;
  o.dds.interface = interface;
  o.dds.peers = peers;
  o.dds.multicast = multicast;
  o.dds.lease_s = lease;
  if (!security_dir.empty() || !identity.empty()) o.dds.security = wire::SecurityFromDir(security_dir, identity);
  o.client_id = client_id;
  o.connect_timeout = std::chrono::milliseconds(static_cast<int64_t>(connect_timeout * 1000));
  o.grace = std::chrono::milliseconds(static_cast<int64_t>(grace * 1000));
  auto c = std::make_shared<PyClient>();
  py::gil_scoped_release unlocked;  // waits for a server
  c->client = std::make_unique<Client>(o);
  return c;
}

CheckRequest Request(const RemoteScene& scene, py::handle paths, const py::kwargs& kwargs, CallOptions& call) {
  const CheckOptions o = OptionsFromKwargs(kwargs, {"deadline", "server_id"});
  call.deadline = std::chrono::duration<double>(KwargDouble(kwargs, "deadline", 0));
  if (kwargs.contains("server_id")) call.server_id = py::str(kwargs["server_id"]);
  return CheckRequest{scene.id, ToPaths(paths, scene.dof(), "paths"), o};
}

PendingCheck Submit(const std::shared_ptr<PyClient>& c, const RemoteScene& scene, py::handle paths,
                    py::object on_path, const py::kwargs& kwargs) {
  CallOptions call;
  CheckRequest request = Request(scene, paths, kwargs, call);
  PendingCheck p;
  p.client = c;
  p.names = scene.object_names;
  if (!on_path.is_none()) {
    if (!PyCallable_Check(on_path.ptr())) throw py::type_error("on_path must be callable: on_path(index, result)");
    p.on_path = std::make_shared<PyCallback>(on_path);
    call.on_path = [cb = p.on_path, names = p.names](size_t i, const CheckResult& r) {
      if (!Py_IsInitialized()) return;
      py::gil_scoped_acquire locked;
      try {
        cb->fn(i, ToPy(r, names));
      } catch (py::error_already_set& e) {
        // An exception in a callback has nowhere to go on the client's thread: report it as
        // Python reports exceptions in __del__, and go on.
        e.discard_as_unraisable("adcc: on_path callback");
      } catch (const std::exception& e) {
        PyErr_SetString(PyExc_RuntimeError, e.what());
        PyErr_WriteUnraisable(cb->fn.ptr());
      }
    };
  }
  Client::Pending pending;
  {
    py::gil_scoped_release unlocked;
    pending = c->get().CheckAsync(request, std::move(call));
  }
  p.request_id = pending.request_id;
  p.future = pending.result.share();
  return p;
}

}  // namespace

void BindRemote(py::module_& m) {
  py::class_<RemoteScene>(m, "RemoteScene", "A scene as a server holds it (what upload_scene returns).")
      .def_property_readonly("id", [](const RemoteScene& s) { return s.id.hex(); }, "the compiled blob's id (64 hex digits: a SHA-256 over its chunks)")
      .def_readonly("server_id", &RemoteScene::server_id)
      .def_readonly("name", &RemoteScene::name)
      .def_readonly("joint_names", &RemoteScene::joint_names)
      .def_readonly("object_names", &RemoteScene::object_names)
      .def_property_readonly("lower", [](const RemoteScene& s) { return VecX(s.lower); })
      .def_property_readonly("upper", [](const RemoteScene& s) { return VecX(s.upper); })
      .def_property_readonly("dof", &RemoteScene::dof)
      .def_readonly("pairs", &RemoteScene::pairs)
      .def_readonly("triangles", &RemoteScene::triangles)
      .def_readonly("bytes", &RemoteScene::bytes)
      .def("__repr__", [](const RemoteScene& s) {
        return "RemoteScene('" + s.name + "', dof=" + std::to_string(s.dof()) + ", id=" + s.id.hex().substr(0, 12) +
               ", server='" + s.server_id + "')";
      });

  py::class_<ServerInfo>(m, "ServerInfo", "What a server says about itself.")
      .def_readonly("id", &ServerInfo::id)
      .def_readonly("host", &ServerInfo::host)
      .def_readonly("pid", &ServerInfo::pid)
      .def_readonly("protocol_version", &ServerInfo::protocol_version)
      .def_readonly("workers", &ServerInfo::workers)
      .def_readonly("queued_paths", &ServerInfo::queued_paths)
      .def_readonly("running_paths", &ServerInfo::running_paths)
      .def_readonly("requests_in_flight", &ServerInfo::requests_in_flight)
      .def_readonly("max_queued_paths", &ServerInfo::max_queued_paths)
      .def_readonly("max_paths_per_request", &ServerInfo::max_paths_per_request)
      .def_readonly("requests_done", &ServerInfo::requests_done)
      .def_readonly("paths_done", &ServerInfo::paths_done)
      .def_readonly("cache_bytes", &ServerInfo::cache_bytes)
      .def_readonly("cache_budget", &ServerInfo::cache_budget)
      .def_readonly("cache_hit_rate", &ServerInfo::cache_hit_rate)
      .def_readonly("uptime_s", &ServerInfo::uptime_s)
      .def_property_readonly("scenes",
                             [](const ServerInfo& s) {
                               std::vector<std::string> v;
                               for (const auto& id : s.scenes) v.push_back(id.hex());
                               return v;
                             })
      .def_readonly("alive", &ServerInfo::alive)
      .def("__repr__", [](const ServerInfo& s) {
        return "ServerInfo('" + s.id + "', host='" + s.host + "', workers=" + std::to_string(s.workers) + ")";
      });

  py::class_<PendingCheck>(m, "PendingCheck", "A request on its way (check_async): a future of its BatchResult.")
      .def_readonly("request_id", &PendingCheck::request_id)
      .def("done", &PendingCheck::done, "whether the final answer is here")
      .def("result", &PendingCheck::result, py::arg("timeout") = py::none(),
           "Waits (without the GIL) for the BatchResult; TimeoutError after `timeout` seconds; the service "
           "exceptions for a request-level error.")
      .def("cancel", &PendingCheck::cancel, "Asks the server to drop the undecided rest (they come back CANCELLED).");

  py::class_<PyClient, std::shared_ptr<PyClient>>(m, "Client", R"(A handle on one or more adccd daemons over DDS.

    Client(domain=0, interface="127.0.0.1", peers=[], multicast=False, lease=5.0,
           security_dir="", identity="", client_id="", connect_timeout=10.0, grace=5.0)

Waits up to connect_timeout seconds for a server (UnavailableError when none appears). With
security_dir and identity, DDS Security is on with the files scripts/make-test-pki.sh writes.
Thread-safe; use it as a context manager or call close() to leave the domain.)")
      .def(py::init(&MakeClient), py::kw_only(), py::arg("domain") = 0, py::arg("interface") = "127.0.0.1",
           py::arg("peers") = std::vector<std::string>{}, py::arg("multicast") = false, py::arg("lease") = 5.0,
           py::arg("security_dir") = "", py::arg("identity") = "", py::arg("client_id") = "",
           py::arg("connect_timeout") = 10.0, py::arg("grace") = 5.0)
      .def_property_readonly("id", [](PyClient& c) { return c.get().id(); })
      .def(
          "upload_scene",
          [](PyClient& c, py::object scene, const std::string& srdf, std::optional<std::string> models_dir,
             const std::string& server_id) {
            UploadOptions up;
            std::string arg;
            if (py::isinstance<SceneHandle>(scene)) {
              const auto& h = py::cast<const SceneHandle&>(scene);
              if (h.arg.empty())
                throw InputError("upload_scene", "scene",
                                 "a scene loaded from a blob has no sources to upload; pass its scene file");
              arg = h.arg;
              up.srdf = h.srdf;
              up.load = h.load;
            } else {
              arg = py::str(scene);
              up.srdf = srdf;
              up.load = DefaultLoadOptions(models_dir, {});
            }
            up.server_id = server_id;
            py::gil_scoped_release unlocked;
            return c.get().UploadScene(arg, up);
          },
          py::arg("scene"), py::arg("srdf") = "", py::arg("models_dir") = py::none(), py::arg("server_id") = "",
          "Uploads a scene (an adcc.Scene, or its argument: a scene file, URDF or builtin:NAME) with every file "
          "it reads, and waits until the server(s) compiled it.")
      .def(
          "upload_world",
          [](PyClient& c, const RemoteScene& robot, const PyEditableScene& world, const std::string& server_id) {
            WorldDescription w = world.editable->world();
            py::gil_scoped_release unlocked;
            return c.get().UploadWorld(robot.id, w, server_id);
          },
          py::arg("robot"), py::arg("world"), py::arg("server_id") = "",
          "Sends the current world of an adcc.EditableScene to the server(s) as a world update: robot is a "
          "RemoteScene without fixed obstacles (a URDF uploaded with its SRDF, or a scene file whose moveit entry "
          "says world: false). Returns the new RemoteScene, made in milliseconds (docs/service.md, world updates).")
      .def(
          "check",
          [](const std::shared_ptr<PyClient>& c, const RemoteScene& scene, py::handle paths, const py::kwargs& kwargs) {
            PendingCheck p = Submit(c, scene, paths, py::none(), kwargs);
            return p.result(std::nullopt);
          },
          py::arg("scene"), py::arg("paths"),
          "Checks a batch on the server(s) and waits: segments (n, 2, dof), paths (n, k, dof) or a list of "
          "(k_i, dof) paths; the Checker's options, plus deadline (seconds) and server_id.")
      .def("check_async", &Submit, py::arg("scene"), py::arg("paths"), py::arg("on_path") = py::none(),
           "Sends a batch and returns a PendingCheck at once. on_path(index, CheckResult) is called for each path "
           "as soon as it is decided, on the client's callback thread (with the GIL).")
      .def(
          "cancel",
          [](PyClient& c, py::object what) {
            const uint64_t id = py::isinstance<PendingCheck>(what) ? py::cast<const PendingCheck&>(what).request_id
                                                                    : py::cast<uint64_t>(what);
            c.get().Cancel(id);
          },
          py::arg("request"), "Cancels a request (a PendingCheck or its request_id).")
      .def(
          "servers",
          [](PyClient& c) {
            py::gil_scoped_release unlocked;
            return c.get().Servers();
          },
          "The servers alive in the domain.")
      .def(
          "wait_for_server",
          [](PyClient& c, double timeout) {
            py::gil_scoped_release unlocked;
            return c.get().WaitForServer(std::chrono::milliseconds(static_cast<int64_t>(timeout * 1000)));
          },
          py::arg("timeout") = 10.0)
      .def(
          "plan",
          [](PyClient& c, const RemoteScene& scene, py::handle start, py::handle goal, const py::kwargs& kwargs) {
            return PlanRemote(c.get(), scene, start, goal, kwargs);
          },
          py::arg("scene"), py::arg("start"), py::arg("goal"),
          "adcc.plan against the server(s): each candidate path is one request (streamed, cancelled at its first "
          "collision); the same keyword arguments and result.")
      .def("close", &PyClient::Close, "Leaves the domain; pending calls end with UnavailableError.")
      .def("__enter__", [](const std::shared_ptr<PyClient>& c) { return c; })
      .def("__exit__", [](PyClient& c, py::args) { c.Close(); });
}

}  // namespace adcc::python
