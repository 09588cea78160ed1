// adcc.Scene (load, info, static check, distance, seeded segments) and adcc.Checker (one
// segment, one path, a batch on the core's CheckerPool), in process. The GIL is released
// while loading and checking.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <mutex>

#include "adcc/motion/cell_certificate.h"
#include "adcc/checker/checker_pool.h"
#include "adcc/checker/dynamic_checker.h"
#include "adcc/checker/queue_cache.h"
#include "adcc/checker/segment_sampler.h"
#include "adcc/base/errors.h"
#include "adcc/base/format.h"
#include "adcc/base/logger.h"
#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/proximity/distance_queries.h"
#include "adcc/proximity/static_check.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/joint_type.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/scene_file.h"
#include "bindings.h"
#include "scene_handle.h"

namespace adcc::python {
namespace {

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

std::shared_ptr<SceneHandle> LoadScene(const std::string& source, const std::string& srdf,
                                       const std::optional<std::string>& models_dir,
                                       const std::vector<std::string>& package_paths) {
  auto h = std::make_shared<SceneHandle>();
  h->arg = source;
  h->srdf = srdf;
  h->load = DefaultLoadOptions(models_dir, package_paths);
  {
    py::gil_scoped_release unlocked;  // compiling a robot cell takes a while
    if (EndsWith(source, ".adccs")) {
      if (!srdf.empty()) throw InputError(source, "srdf", "a compiled scene already holds its collision pairs");
      h->scene = std::make_shared<const CompiledScene>(LoadCompiledScene(source));
      h->arg.clear();  // not uploadable as it is: the service takes sources, not blobs
    } else {
      h->scene = std::make_shared<const CompiledScene>(CompileScene(LoadSceneArgument(source, srdf, h->load)));
    }
  }
  h->Index();
  return h;
}

py::dict Info(const SceneHandle& h) {
  const CompiledScene& scene = *h.scene;
  py::list joints;
  for (const auto& d : scene.dofs()) {
    py::dict j;
    j["name"] = std::string(scene.str(d.name));
    j["type"] = JointTypeName(static_cast<JointType>(d.joint_type));
    j["lower"] = d.lower;
    j["upper"] = d.upper;
    if (d.continuous) j["continuous"] = true;
    joints.append(j);
  }
  py::list objects;
  uint64_t triangles = 0;
  for (size_t i = 0; i < scene.objects().size(); ++i) {
    const auto& o = scene.objects()[i];
    triangles += o.triangle_count;
    py::dict d;
    d["name"] = std::string(scene.object_name(i));
    d["triangles"] = o.triangle_count;
    d["shapes"] = o.shape_count;  // exact primitives (boxes, spheres, cylinders, capsules)
    d["bvh_nodes"] = o.rss_count;
    d["obb_nodes"] = o.obb_count;
    d["kind"] = flat::ObjectKindName(o.kind);
    d["moving"] = o.motion_count > 0;
    objects.append(d);
  }
  const auto& pc = scene.pair_counts();
  py::dict pairs;
  pairs["all"] = pc.all;
  pairs["candidates"] = pc.candidates;
  pairs["rigid"] = pc.rigid;
  pairs["adjacent"] = pc.adjacent;
  pairs["disabled"] = pc.disabled;
  pairs["culled"] = pc.culled;
  pairs["pruned"] = pc.pruned;
  pairs["prune_threshold"] = scene.prune_threshold();
  pairs["before_culling"] = pc.candidates + pc.culled;
  // Cell certificates, as `adcc scene info --json` gives them (cli/scene_commands.cc).
  const flat::Header& hd = scene.header();
  py::list cell_pairs;
  for (const PairCellReport& r : ReportCells(scene)) {
    const auto& pr = scene.pairs()[r.pair];
    py::dict c;
    c["a"] = std::string(scene.object_name(pr.a));
    c["b"] = std::string(scene.object_name(pr.b));
    c["joints"] = r.dims;
    c["nodes"] = r.nodes;
    c["boxes"] = r.boxes;
    c["certified_fine"] = r.certified_volume[0];
    c["certified_coarse"] = r.certified_volume[1];
    cell_pairs.append(c);
  }
  py::dict cells;
  cells["fine_threshold"] = hd.cell_thresholds[0];
  cells["coarse_threshold"] = hd.cell_thresholds[1];
  cells["margin"] = hd.cell_margin;
  cells["max_boxes_per_pair"] = hd.cell_max_boxes_per_pair;
  cells["max_joints"] = hd.cell_max_dims;
  cells["max_boxes"] = hd.cell_max_boxes;
  cells["boxes"] = hd.cell_boxes;
  cells["pairs"] = cell_pairs;
  py::dict info;
  info["name"] = std::string(scene.name());
  info["id"] = scene.id().hex();
  info["source"] = std::string(scene.source());
  info["dof"] = scene.dof();
  info["joints"] = joints;
  info["objects"] = objects;
  info["pairs"] = pairs;
  info["cells"] = cells;
  info["triangles"] = triangles;
  info["blob_bytes"] = scene.bytes().size();
  info["reference_length"] = scene.reference_length();
  return info;
}

struct StaticResult {
  bool collides = false;
  std::vector<std::pair<std::string, std::string>> pairs;
  CheckStats stats;
};

struct PairDistance {
  std::string a, b;
  double distance = 0;  ///< NaN for method "collide"
  bool collides = false;
  CheckStats stats;
};

void CheckThreads(int threads) {
  if (threads < 0 || threads > 1024) throw InputError("options", "threads", "must be in 0..1024 (0 = every core)");
}

/// A scene's checker: workspaces for calls on the calling thread (one per concurrent caller)
/// and a CheckerPool for batches, made on the first batch and re-made when `threads` changes.
class PyChecker {
 public:
  PyChecker(std::shared_ptr<SceneHandle> scene, int threads, bool cache)
      : scene_(std::move(scene)),
        cache_(cache ? std::make_shared<QueueCache>() : nullptr),
        checker_(scene_->scene, cache_),
        threads_(threads) {}

  const std::shared_ptr<SceneHandle>& scene() const { return scene_; }
  int threads() const { return threads_; }

  PyCheckResult Segment(py::handle q_a, py::handle q_b, const py::kwargs& kwargs) {
    const CheckOptions o = OptionsFromKwargs(kwargs, {"deadline"});
    const Config a = ToConfig(q_a, scene_->scene->dof(), "q_a"), b = ToConfig(q_b, scene_->scene->dof(), "q_b");
    const CheckControl control{.deadline = Deadline(kwargs)};
    CheckResult r;
    {
      py::gil_scoped_release unlocked;
      Lease ws(*this);
      r = checker_.CheckSegment(a, b, o, *ws, control);
    }
    return ToPy(r, scene_->object_names);
  }

  PyCheckResult Path(py::handle waypoints, const py::kwargs& kwargs) {
    const CheckOptions o = OptionsFromKwargs(kwargs, {"deadline"});
    const std::vector<Config> path = ToPath(waypoints, scene_->scene->dof(), "waypoints");
    const CheckControl control{.deadline = Deadline(kwargs)};
    CheckResult r;
    {
      py::gil_scoped_release unlocked;
      Lease ws(*this);
      r = checker_.CheckPath(path, o, *ws, control);
    }
    return ToPy(r, scene_->object_names);
  }

  PyBatchResult Batch(py::handle paths_obj, const py::kwargs& kwargs) {
    const CheckOptions o = OptionsFromKwargs(kwargs, {"deadline", "threads"});
    const int threads = KwargInt(kwargs, "threads", threads_);
    CheckRequest request{scene_->scene->id(), ToPaths(paths_obj, scene_->scene->dof(), "paths"), o};
    const JobControl control{.deadline = Deadline(kwargs)};
    PyBatchResult b;
    {
      py::gil_scoped_release unlocked;  // the results are converted without it too (plain C++)
      const std::shared_ptr<CheckerPool> pool = Pool(threads);
      const double started = MonotonicSeconds();
      std::vector<CheckResult> results = pool->Check(scene_->scene, std::move(request), control);
      const double finished = MonotonicSeconds();
      b = ToPy(std::move(results), scene_->object_names);
      b.threads = pool->threads();
      b.started = started;
      b.finished = finished;
    }
    return b;
  }

  size_t cache_bytes() const { return cache_ ? cache_->stats().bytes : 0; }
  void ClearCache() {
    if (cache_) cache_->Clear();
  }

 private:
  static std::chrono::steady_clock::time_point Deadline(const py::kwargs& kwargs) {
    const double s = KwargDouble(kwargs, "deadline", 0);
    if (s <= 0) return std::chrono::steady_clock::time_point::max();
    return std::chrono::steady_clock::now() +
           std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(s));
  }

  /// A workspace taken for one call (workspaces are per thread: the Checker may be called
  /// from several Python threads at once).
  class Lease {
   public:
    explicit Lease(PyChecker& c) : c_(c) {
      std::lock_guard lock(c_.mutex_);
      if (c_.free_.empty()) {
        ws_ = std::make_unique<CheckerWorkspace>();
      } else {
        ws_ = std::move(c_.free_.back());
        c_.free_.pop_back();
      }
    }
    ~Lease() {
      std::lock_guard lock(c_.mutex_);
      c_.free_.push_back(std::move(ws_));
    }
    CheckerWorkspace& operator*() { return *ws_; }

   private:
    PyChecker& c_;
    std::unique_ptr<CheckerWorkspace> ws_;
  };

  std::shared_ptr<CheckerPool> Pool(int threads) {
    CheckThreads(threads);
    std::lock_guard lock(mutex_);
    const int want = threads == 0 ? static_cast<int>(std::max(1u, std::thread::hardware_concurrency())) : threads;
    if (!pool_ || pool_->threads() != want) pool_ = std::make_shared<CheckerPool>(CheckerPoolOptions{want, cache_});
    return pool_;
  }

  std::shared_ptr<SceneHandle> scene_;
  std::shared_ptr<QueueCache> cache_;
  DynamicChecker checker_;
  int threads_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<CheckerWorkspace>> free_;
  std::shared_ptr<CheckerPool> pool_;
};

}  // namespace

void BindLocal(py::module_& m) {
  py::class_<StaticResult>(m, "StaticResult", "A static collision check at one configuration.")
      .def_readonly("collides", &StaticResult::collides)
      .def_readonly("pairs", &StaticResult::pairs, "the colliding object pairs, by name")
      .def_readonly("stats", &StaticResult::stats)
      .def("__bool__", [](const StaticResult& r) { return r.collides; })
      .def("__repr__", [](const StaticResult& r) {
        return std::string("StaticResult(") + (r.collides ? "collides, " + std::to_string(r.pairs.size()) + " pairs" : "free") + ")";
      });
  py::class_<PairDistance>(m, "PairDistance", "A distance bound of one candidate pair at a configuration.")
      .def_readonly("a", &PairDistance::a)
      .def_readonly("b", &PairDistance::b)
      .def_readonly("distance", &PairDistance::distance, "the bound (NaN for method 'collide')")
      .def_readonly("collides", &PairDistance::collides, "method 'collide': the OBB trees overlap")
      .def_readonly("stats", &PairDistance::stats)
      .def("__repr__", [](const PairDistance& p) {
        return "PairDistance('" + p.a + "', '" + p.b + "', " + FormatNumber(p.distance) + ")";
      });

  py::class_<SceneHandle, std::shared_ptr<SceneHandle>>(m, "Scene", R"(A compiled scene, in process.

    Scene(source, srdf="", models_dir=None, package_paths=[])

source is a scene file (.yaml/.yml/.json), a URDF (with srdf: its disabled pairs),
"builtin:NAME", or a compiled blob (*.adccs, written by save() or `adcc scene compile`).
models_dir: the shared robot models the builtin scenes use (None: $ADCC_SHARED_MODELS, else the
build's shared folder; "" = procedural robots). Bad input raises an adcc.InputError subclass
naming the file and element.)")
      .def(py::init(&LoadScene), py::arg("source"), py::arg("srdf") = "", py::arg("models_dir") = py::none(),
           py::arg("package_paths") = std::vector<std::string>{})
      .def_static(
          "from_blob",
          [](py::bytes blob) {
            const std::string bytes = blob;
            auto h = std::make_shared<SceneHandle>();
            {
              py::gil_scoped_release unlocked;
              h->scene = std::make_shared<const CompiledScene>(CompiledScene::FromBytes(
                  std::span<const std::byte>(reinterpret_cast<const std::byte*>(bytes.data()), bytes.size())));
            }
            h->Index();
            return h;
          },
          py::arg("blob"), "A scene from a compiled blob's bytes (Scene.blob); BlobError when it is corrupt.")
      .def_property_readonly("blob",
                             [](const SceneHandle& h) {
                               const auto b = h.scene->bytes();
                               return py::bytes(reinterpret_cast<const char*>(b.data()), b.size());
                             },
                             "the compiled blob (bytes): Scene.from_blob loads it without recompiling")
      .def("save", [](const SceneHandle& h, const std::string& path) { SaveCompiledScene(*h.scene, path); },
           py::arg("path"), "Writes the compiled blob (conventionally *.adccs).")
      .def_property_readonly("name", [](const SceneHandle& h) { return std::string(h.scene->name()); })
      .def_property_readonly("id", [](const SceneHandle& h) { return h.scene->id().hex(); },
                             "the blob's id (64 hex digits, a SHA-256 over its chunks): the scene's name on the wire")
      .def_property_readonly("source", [](const SceneHandle& h) { return std::string(h.scene->source()); })
      .def_property_readonly("argument", [](const SceneHandle& h) { return h.arg; },
                             "what it was loaded from ('' for a blob)")
      .def_property_readonly("dof", [](const SceneHandle& h) { return h.scene->dof(); })
      .def_property_readonly("joint_names", [](const SceneHandle& h) { return h.joint_names; },
                             "joint names in configuration order")
      .def_property_readonly("object_names", [](const SceneHandle& h) { return h.object_names; })
      .def_property_readonly("lower", [](const SceneHandle& h) { return h.lower; }, "(dof,) lower joint limits")
      .def_property_readonly("upper", [](const SceneHandle& h) { return h.upper; }, "(dof,) upper joint limits")
      .def_property_readonly("continuous", [](const SceneHandle& h) { return h.continuous; },
                             "per joint: no limits (lower/upper are -pi..pi then)")
      .def("info", &Info,
           "joints (configuration order), objects and pairs: the same document as `adcc scene info --json`")
      .def(
          "static_check",
          [](const SceneHandle& h, py::handle q, bool all_pairs) {
            const Config c = ToConfig(q, h.scene->dof(), "q");
            StaticCheckResult r;
            {
              py::gil_scoped_release unlocked;
              r = StaticCheck(*h.scene, c, all_pairs);
            }
            StaticResult out{r.collides, {}, r.stats};
            for (const auto& [i, j] : r.pairs) out.pairs.emplace_back(h.object_names[i], h.object_names[j]);
            return out;
          },
          py::arg("q"), py::arg("all_pairs") = true,
          "Static collision check at q (as `adcc scene check`): ConfigurationError outside the limits.")
      .def(
          "distance",
          [](const SceneHandle& h, py::handle q, const std::string& method, double epsilon) {
            if (method != "greedy" && method != "exact" && method != "approx" && method != "collide")
              throw InputError("distance", "method", "expected greedy, exact, approx or collide, got '" + method + "'");
            if (!(epsilon >= 0.0) || !std::isfinite(epsilon))
              throw InputError("distance", "epsilon", "must be a finite number >= 0, got " + FormatNumber(epsilon));
            const Config c = ToConfig(q, h.scene->dof(), "q");
            h.scene->ValidateConfig(c, "q");
            std::vector<PairDistance> out;
            py::gil_scoped_release unlocked;
            const CompiledScene& scene = *h.scene;
            std::vector<Pose> X_WF;
            ForwardKinematics(scene, c.data(), X_WF);
            DistanceWorkspace ws;
            std::vector<std::pair<int32_t, int32_t>> stack;
            for (const auto& p : scene.pairs()) {
              const Pose X_AB = ObjectPose(scene, X_WF, p.a).inverse() * ObjectPose(scene, X_WF, p.b);
              PairDistance d{h.object_names[p.a], h.object_names[p.b]};
              if (method == "collide") {
                d.collides = ObbCollide(scene, p.a, p.b, X_AB, d.stats, stack);
                d.distance = std::numeric_limits<double>::quiet_NaN();
              } else {
                d.distance = method == "greedy"  ? GreedyDistance(scene, p.a, p.b, X_AB, epsilon, d.stats, ws)
                             : method == "exact" ? ExactDistance(scene, p.a, p.b, X_AB, d.stats, ws)
                                                 : ApproxDistance(scene, p.a, p.b, X_AB, 0.2, d.stats, ws);
                d.collides = d.distance <= 0;
              }
              out.push_back(std::move(d));
            }
            return out;
          },
          py::arg("q"), py::arg("method") = "greedy", py::arg("epsilon") = 0.0,
          "Distance bound of every candidate pair at q (as `adcc distance`): greedy (GREEDY-DIST, "
          "exact below epsilon), exact, approx (relative error 0.2) or collide (OBB overlap).")
      .def(
          "sample_segments",
          [](std::shared_ptr<SceneHandle> h, size_t n, uint64_t seed, const std::string& kind, double reach) {
            SegmentSamplerOptions so;
            so.seed = seed;
            so.reach = reach;
            if (kind == "any") so.kind = SegmentKind::kAny;
            else if (kind == "colliding") so.kind = SegmentKind::kColliding;
            else if (kind == "free") so.kind = SegmentKind::kFree;
            else throw InputError("sample_segments", "kind", "expected any, colliding or free, got '" + kind + "'");
            if (!(reach > 0 && reach <= 1)) throw InputError("sample_segments", "reach", "must be in (0, 1]");
            std::vector<std::pair<Config, Config>> segs;
            {
              py::gil_scoped_release unlocked;
              segs = SampleSegments(DynamicChecker(h->scene), n, so);
            }
            const size_t dof = h->scene->dof();
            py::array_t<double> a({static_cast<py::ssize_t>(n), py::ssize_t{2}, static_cast<py::ssize_t>(dof)});
            auto v = a.mutable_unchecked<3>();
            for (size_t i = 0; i < segs.size(); ++i)
              for (size_t j = 0; j < dof; ++j) v(i, 0, j) = segs[i].first[j], v(i, 1, j) = segs[i].second[j];
            return a;
          },
          py::arg("n"), py::arg("seed") = 1, py::arg("kind") = "any", py::arg("reach") = 0.3,
          "n seeded random segments, shape (n, 2, dof): the ones `adcc check --random n --seed S` checks "
          "(kind: any, colliding, free).")
      .def("__repr__", [](const SceneHandle& h) {
        return "Scene('" + std::string(h.scene->name()) + "', dof=" + std::to_string(h.scene->dof()) + ", " +
               std::to_string(h.object_names.size()) + " objects, id=" + h.scene->id().hex().substr(0, 12) + ")";
      });

  m.def("builtin_scenes",
        [] {
          std::vector<std::pair<std::string, std::string>> out;
          for (const auto& s : ListBuiltinScenes()) out.emplace_back(s.name, s.description);
          return out;
        },
        "The builtin scenes: (name, description) pairs, for Scene('builtin:NAME').");

  py::class_<PyChecker>(m, "Checker", R"(The dynamic checker of one scene, in process.

    Checker(scene, threads=1, cache=True)

check_segment and check_path run on the calling thread, check_batch on a pool of `threads` worker
threads (0 = every core). The GIL is released while checking, so several Python threads may check
at once. With cache=True, partial queues of undecided and colliding segments are kept and resumed.
Options are keyword arguments: method ('refined', 'adaptive', 'fixed' or adcc.Method),
epsilon (1e-3), clearance (0), delta (0.01, fixed only), free_prefix (False), max_bv_tests
(2e8, 0 = none), max_seconds (30, 0 = none), use_cache (True), deadline (seconds from now, 0 = none).)")
      .def(py::init([](std::shared_ptr<SceneHandle> scene, int threads, bool cache) {
             CheckThreads(threads);
             return std::make_unique<PyChecker>(std::move(scene), threads, cache);
           }),
           py::arg("scene").none(false), py::arg("threads") = 1, py::arg("cache") = true)
      .def_property_readonly("scene", &PyChecker::scene)
      .def_property_readonly("threads", &PyChecker::threads)
      .def("check_segment", &PyChecker::Segment, py::arg("q_a"), py::arg("q_b"),
           "One straight segment q_a -> q_b, each of shape (dof,).")
      .def("check_path", &PyChecker::Path, py::arg("waypoints"),
           "One path through waypoints of shape (k, dof), k >= 2; stops at the first colliding segment "
           "(witness.segment).")
      .def("check_batch", &PyChecker::Batch, py::arg("paths"),
           "A batch: segments (n, 2, dof), paths (n, k, dof), or a list of (k_i, dof) paths; threads= overrides "
           "the checker's.")
      .def_property_readonly("cache_bytes", &PyChecker::cache_bytes, "bytes held by the partial-queue cache")
      .def("clear_cache", &PyChecker::ClearCache);
}

}  // namespace adcc::python
