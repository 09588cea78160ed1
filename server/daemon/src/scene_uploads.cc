// The scene registry (scenes held, announced on the durable scene status) and the two compile
// threads: uploads are copied out of their samples by intake, hashed and compiled one at a
// time, each in a worker process (compile_sandbox.h); world updates are put into a robot the
// registry holds (world_compiler.h) on a thread of their own, so that a world never waits
// behind a robot's compile, and dropped again least recently used first. Both are answered
// with a scene reply through the result writer (never blocking here).
#include <cstring>
#include <limits>

#include "adcc/base/errors.h"
#include "adcc/scene/load_options.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/world_compiler.h"
#include "adcc/wire/fault_hook.h"
#include "adcc/wire/scene_info.h"
#include "adcc/wire/world_message.h"
#include "adcc/server/compile_sandbox.h"
#include "detail/server_impl.h"

namespace adcc::server {

using json = nlohmann::ordered_json;

namespace {

/// A scene reply with the storage it points into (written later, by the result writer).
struct ReplyMessage {
  adcc_wire_SceneReply r{};
  std::string message;
  std::optional<wire::SceneInfoMessage> info;
};

}  // namespace

std::shared_ptr<const SceneEntry> Server::Impl::AddScene(const StoredScene& s, bool world) {
  auto e = std::make_shared<SceneEntry>();
  e->stored = s;
  auto names = std::make_shared<std::vector<std::string>>();
  for (size_t i = 0; i < s.scene->objects().size(); ++i) names->emplace_back(s.scene->object_name(i));
  e->object_names = std::move(names);
  {
    std::lock_guard<std::mutex> lock(scenes_mutex);
    scenes[s.scene->id()] = e;
    if (world && world_at.count(s.scene->id()) == 0) {
      worlds.push_front(s.scene->id());
      world_at[s.scene->id()] = worlds.begin();
    }
  }
  PublishSceneStatus(*e);
  return e;
}

std::shared_ptr<const SceneEntry> Server::Impl::FindScene(const SceneId& sid) {
  std::lock_guard<std::mutex> lock(scenes_mutex);
  auto it = scenes.find(sid);
  if (it == scenes.end()) return nullptr;
  if (auto w = world_at.find(sid); w != world_at.end()) worlds.splice(worlds.begin(), worlds, w->second);
  return it->second;
}

void Server::Impl::DropScene(const SceneId& sid) {
  {
    std::lock_guard<std::mutex> lock(scenes_mutex);
    if (auto w = world_at.find(sid); w != world_at.end()) {
      worlds.erase(w->second);
      world_at.erase(w);
    }
    if (scenes.erase(sid) == 0) return;
  }
  // Checks running on it hold their entry, and with it the mapping: they finish as they began.
  store.Remove(sid);
  const size_t cached = cache->EraseScene(sid);
  adcc_wire_SceneStatus st{};
  wire::CopyBounded(st.server_id, id);
  wire::CopyBounded(st.scene_id, sid.hex());
  // Disposed, so clients forget it; unregistered, so the durable writer forgets it too.
  dds_dispose(w_scene_status.get(), &st);
  dds_unregister_instance(w_scene_status.get(), &st);
  log.Info("world_dropped", {{"scene", sid.hex()}, {"cached_states", cached}});
}

void Server::Impl::DropWorlds(size_t keep, size_t bytes) {
  for (;;) {
    SceneId oldest;
    {
      std::lock_guard<std::mutex> lock(scenes_mutex);
      const bool over_count = worlds.size() > keep;
      const bool over_bytes = !worlds.empty() && store.total_bytes() + bytes > cfg.store.max_total_bytes;
      if (!over_count && !over_bytes) return;
      oldest = worlds.back();
    }
    DropScene(oldest);
  }
}

void Server::Impl::PublishSceneStatus(const SceneEntry& e) {
  wire::SceneInfoMessage info(*e.stored.scene, e.stored.attached ? 1 : 0);
  adcc_wire_SceneStatus st{};
  wire::CopyBounded(st.server_id, id);
  wire::CopyBounded(st.scene_id, e.stored.scene->id().hex());
  st.info = *info.get();
  const dds_return_t rc = dds_write(w_scene_status.get(), &st);
  if (rc < 0) log.Error("dds_write_failed", {{"topic", wire::topics::kSceneStatus}, {"rc", dds_strretcode(-rc)}});
}

void Server::Impl::Preload(const std::string& arg) {
  const auto t0 = Clock::now();
  LoadOptions o;
  o.logger = &log;
  o.models_dir = cfg.models_dir;
  const CompiledScene compiled = CompileScene(LoadSceneArgument(arg, "", o));
  const StoredScene s = store.Publish(compiled);
  AddScene(s);
  log.Info("scene_preloaded", {{"scene", s.scene->id().hex()},
                               {"argument", arg},
                               {"name", s.scene->name()},
                               {"bytes", s.scene->bytes().size()},
                               {"ms", std::chrono::duration<double, std::milli>(Clock::now() - t0).count()}});
}

void Server::Impl::Reply(const Upload& u, ErrorCode error, const std::string& message, const SceneEntry* e) {
  auto m = std::make_shared<ReplyMessage>();
  m->message = message;
  adcc_wire_SceneReply& r = m->r;
  wire::CopyBounded(r.client_id, u.client_id);
  r.upload_id = u.upload_id;
  r.protocol_version = wire::kProtocolVersion;
  wire::CopyBounded(r.server_id, id);
  r.error = static_cast<int32_t>(error);
  r.message = const_cast<char*>(m->message.c_str());
  if (e != nullptr) {
    m->info.emplace(*e->stored.scene, e->stored.attached ? 1 : 0);
    r.info = *m->info->get();
  } else {
    r.info.state = 2;  // failed
  }
  ResultWriter::Answer a;
  a.reply = true;
  a.client = u.client_id;
  a.id = u.upload_id;
  a.sample = [m] { return static_cast<const void*>(&m->r); };
  results->Post(error == ErrorCode::kProtocolMismatch ? "" : PartitionFor(u.client_id), std::move(a));
}

void Server::Impl::CompileLoop(UploadQueue& queue) {
  for (;;) {
    Upload u;
    {
      std::unique_lock<std::mutex> lock(upload_mutex);
      upload_cv.wait(lock, [&] { return stopping_uploads || !queue.empty(); });
      if (stopping_uploads) {
        // Shutting down: every upload still waiting gets its answer.
        for (const Upload& left : queue) {
          try {
            Reply(left, ErrorCode::kUnavailable, "server " + id + " shut down", nullptr);
          } catch (const std::exception& e) {
            log.Error("compile_thread_error", {{"client", left.client_id}, {"upload", left.upload_id}, {"error", e.what()}});
          }
        }
        queue.clear();
        return;
      }
      u = std::move(queue.front());
      queue.pop_front();
    }
    // No exception ends this thread: what Compile does not answer is answered here.
    try {
      if (u.world) {
        CompileWorldUpdate(u);
        continue;
      }
      wire::FaultPoint("upload_hash");
      const std::string encoded = EncodeBundle(u.bundle);
      u.bundle_hash = SceneId::Of({reinterpret_cast<const std::byte*>(encoded.data()), encoded.size()});
      Compile(u, encoded);
    } catch (const std::exception& e) {
      log.Error("compile_thread_error", {{"client", u.client_id}, {"upload", u.upload_id}, {"error", e.what()}});
      try {
        Reply(u, ErrorCode::kInternal, std::string("the upload could not be handled: ") + e.what(), nullptr);
      } catch (const std::exception& e2) {
        log.Error("compile_thread_error", {{"client", u.client_id}, {"upload", u.upload_id}, {"error", e2.what()}});
      }
    }
  }
}

void Server::Impl::Compile(const Upload& u, const std::string& encoded) {
  const auto t0 = Clock::now();
  json fields = {
      {"client", u.client_id}, {"upload", u.upload_id}, {"entry", u.bundle.entry}, {"files", u.bundle.files.size()}};
  {
    std::unique_lock<std::mutex> lock(scenes_mutex);
    auto it = bundle_to_scene.find(u.bundle_hash);
    if (it != bundle_to_scene.end()) {
      auto s = scenes.find(it->second);
      if (s != scenes.end()) {
        auto e = s->second;
        lock.unlock();
        fields["scene"] = e->stored.scene->id().hex();
        log.Info("upload_known", fields);
        Reply(u, ErrorCode::kOk, "", e.get());
        return;
      }
    }
  }
  // Untrusted: LoadSceneBundle reads only the bundle's bytes (never the disk) and rejects
  // absolute, '..' and duplicate paths; in a worker, what assimp or urdfdom do to it ends
  // there.
  using Status = CompileOutcome::Status;
  CompileOutcome out;
  if (cfg.compile_worker.empty()) {
    out = CompileHere(u.bundle);
  } else {
    CompileLimits limits;
    limits.seconds = cfg.compile_seconds;
    limits.memory_bytes = cfg.compile_memory_bytes;
    limits.max_output_bytes = cfg.store.max_scene_bytes + (size_t{64} << 20);  // room for the log lines
    log.Info("upload_compiling", fields);
    out = CompileInWorker(cfg.compile_worker, encoded, limits, [this] {
      std::lock_guard<std::mutex> lock(upload_mutex);
      return stopping_uploads;
    });
    fields["worker"] = out.worker_pid;
  }
  for (const auto& [level, text] : out.log) log.Log(level, std::string_view(text));  // the loader's warnings
  fields["ms"] = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  auto refuse = [&](ErrorCode code, const std::string& message) {
    fields["status"] = CompileStatusName(out.status);
    fields["error"] = message;
    if (code == ErrorCode::kInternal)
      log.Error("upload_failed", fields);
    else
      log.Warn("upload_rejected", fields);
    Reply(u, code, message, nullptr);
  };
  switch (out.status) {
    case Status::kOk: break;
    case Status::kInvalid: return refuse(ErrorCode::kSceneInvalid, out.message);
    case Status::kCrashed:
      return refuse(ErrorCode::kSceneInvalid, "the upload could not be compiled: " + out.message +
                                                   " (a library fault on this input; the server is unaffected)");
    case Status::kOutOfMemory:
      return refuse(ErrorCode::kTooLarge, "compiling the upload ran out of its memory limit of " +
                                              std::to_string(cfg.compile_memory_bytes >> 20) + " MiB");
    case Status::kTimedOut:
    case Status::kTooLarge: return refuse(ErrorCode::kTooLarge, out.message);
    case Status::kStopped: return refuse(ErrorCode::kUnavailable, "server " + id + " shut down");
    case Status::kFailed: return refuse(ErrorCode::kInternal, "compiling the scene failed: " + out.message);
  }
  try {
    const CompiledScene& compiled = out.scene;
    if (auto known = FindScene(compiled.id())) {
      RememberBundle(u, compiled.id());
      fields["scene"] = compiled.id().hex();
      log.Info("upload_known", fields);
      Reply(u, ErrorCode::kOk, "", known.get());
      return;
    }
    const StoredScene s = store.Publish(compiled);
    auto e = AddScene(s);
    RememberBundle(u, compiled.id());
    fields["scene"] = compiled.id().hex();
    fields["bytes"] = compiled.bytes().size();
    log.Info("scene_compiled", fields);
    Reply(u, ErrorCode::kOk, "", e.get());
  } catch (const SceneTooLarge& ex) {
    fields["error"] = ex.what();
    log.Warn("upload_rejected", fields);
    Reply(u, ErrorCode::kTooLarge, ex.what(), nullptr);
  } catch (const std::exception& ex) {
    fields["error"] = ex.what();
    log.Error("upload_failed", fields);
    Reply(u, ErrorCode::kInternal, std::string("storing the scene failed: ") + ex.what(), nullptr);
  }
}

// A world update is compiled here, not in a worker process: the worker is there for what
// third-party parsers (assimp, urdfdom, yaml-cpp) might do with hostile bytes, and a world
// update reaches no parser. Its numbers were validated on intake (WorldFromWire: finite, rigid
// poses, indices in range) and its size bounded (max_upload_bytes); CompileWorld builds BVHs
// over triangles and refuses what does not fit the robot (InputError, answered scene_invalid).
void Server::Impl::CompileWorldUpdate(const Upload& u) {
  const auto t0 = Clock::now();
  json fields = {{"client", u.client_id},
                 {"upload", u.upload_id},
                 {"robot", u.robot.hex()},
                 {"obstacles", u.world->obstacles.size()}};
  auto refuse = [&](ErrorCode code, const std::string& message) {
    fields["error"] = message;
    log.Warn("world_rejected", fields);
    Reply(u, code, message, nullptr);
  };
  const auto robot = FindScene(u.robot);
  if (robot == nullptr)
    return refuse(ErrorCode::kUnknownScene, "server " + id + " holds no scene " + u.robot.hex() +
                                                " to put the world into: upload the robot (a scene without fixed "
                                                "obstacles) first");
  std::optional<CompiledScene> compiled;
  try {
    compiled.emplace(CompileWorld(*robot->stored.scene, *u.world));
  } catch (const InputError& e) {
    return refuse(ErrorCode::kSceneInvalid, e.what());
  }
  fields["scene"] = compiled->id().hex();
  fields["compile_ms"] = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  if (auto known = FindScene(compiled->id())) {
    log.Info("world_known", fields);
    return Reply(u, ErrorCode::kOk, "", known.get());
  }
  try {
    DropWorlds(std::numeric_limits<size_t>::max(), compiled->bytes().size());  // room, if the bytes need it
    const StoredScene s = store.Publish(*compiled);
    auto e = AddScene(s, /*world=*/true);
    fields["bytes"] = compiled->bytes().size();
    fields["ms"] = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    log.Info("world_compiled", fields);
    Reply(u, ErrorCode::kOk, "", e.get());
  } catch (const SceneTooLarge& ex) {
    refuse(ErrorCode::kTooLarge, ex.what());
  }
  // After the reply, off the client's wait: the least recently used worlds past the limit (the
  // one just made is the most recently used, so never among them).
  DropWorlds(std::max<size_t>(1, cfg.max_world_scenes), 0);
}

void Server::Impl::RememberBundle(const Upload& u, const SceneId& sid) {
  std::lock_guard<std::mutex> lock(scenes_mutex);
  if (bundle_to_scene.size() > 4096) bundle_to_scene.clear();  // bounded memo
  bundle_to_scene[u.bundle_hash] = sid;
}

void Server::Impl::HandleWorldUpdate(Upload u, const adcc_wire_SceneUpload& m) {
  uint64_t bytes = 0;
  for (uint32_t i = 0; i < m.world._length; ++i)
    bytes += sizeof(adcc_wire_WorldObstacle) + 8 * uint64_t{m.world._buffer[i].vertices._length} +
             4 * uint64_t{m.world._buffer[i].triangles._length} +
             sizeof(adcc_wire_WorldShape) * uint64_t{m.world._buffer[i].shapes._length};
  bytes += 257 * uint64_t{m.world_disabled_pairs._length};
  if (bytes > cfg.max_upload_bytes)
    return Reply(u, ErrorCode::kTooLarge,
                 "the world update carries " + std::to_string(bytes) + " bytes, the limit is " +
                     std::to_string(cfg.max_upload_bytes),
                 nullptr);
  const auto robot = SceneId::FromHex(wire::FromBounded(m.robot_scene_id));
  if (!robot)
    return Reply(u, ErrorCode::kInvalidArgument,
                 "robot_scene_id '" + wire::PeerText(m.robot_scene_id) + "' is not 64 hex digits", nullptr);
  u.robot = *robot;
  try {
    u.world = wire::WorldFromWire(m);
  } catch (const InputError& e) {
    log.Warn("world_rejected", {{"client", u.client_id}, {"upload", u.upload_id}, {"error", e.what()}});
    return Reply(u, ErrorCode::kSceneInvalid, e.what(), nullptr);
  }
  if (!secure) PartitionFor(u.client_id);
  std::lock_guard<std::mutex> lock(upload_mutex);
  world_updates.push_back(std::move(u));
  upload_cv.notify_all();
}

void Server::Impl::HandleUpload(const adcc_wire_SceneUpload& m, const dds_sample_info_t& info) {
  Upload u;
  u.client_id = wire::FromBounded(m.client_id);
  u.upload_id = m.upload_id;
  const std::string target = wire::FromBounded(m.server_id);
  if (u.client_id.empty() || (!target.empty() && target != id)) return;
  if (!FromOwnPartition(r_upload.get(), info, u.client_id)) return;
  if (m.protocol_version != wire::kProtocolVersion)
    return Reply(u, ErrorCode::kProtocolMismatch,
                 "the client speaks protocol version " + std::to_string(m.protocol_version) + ", server " + id +
                     " speaks version " + std::to_string(wire::kProtocolVersion),
                 nullptr);
  const bool world = wire::IsWorldUpdate(m);
  {
    // Before copying anything: a full queue costs no copy and no hash.
    std::lock_guard<std::mutex> lock(upload_mutex);
    const UploadQueue& queue = world ? world_updates : uploads;
    if (queue.size() >= cfg.max_pending_uploads)
      return Reply(u, ErrorCode::kBusy,
                   std::to_string(queue.size()) + (world ? " world updates" : " uploads") + " are waiting to compile",
                   nullptr);
  }
  if (world) return HandleWorldUpdate(std::move(u), m);
  uint64_t bytes = (m.source ? std::strlen(m.source) : 0) + (m.models_dir ? std::strlen(m.models_dir) : 0);
  for (uint32_t i = 0; i < m.package_paths._length; ++i) bytes += std::strlen(m.package_paths._buffer[i]);
  for (uint32_t i = 0; i < m.fallback_package_paths._length; ++i)
    bytes += std::strlen(m.fallback_package_paths._buffer[i]);
  for (uint32_t i = 0; i < m.files._length; ++i) bytes += m.files._buffer[i].bytes._length + sizeof(adcc_wire_File);
  if (bytes > cfg.max_upload_bytes)
    return Reply(u, ErrorCode::kTooLarge,
                 "the upload carries " + std::to_string(bytes) + " bytes, the limit is " +
                     std::to_string(cfg.max_upload_bytes),
                 nullptr);
  SceneBundle& b = u.bundle;
  b.entry = wire::FromBounded(m.entry);
  b.srdf = wire::FromBounded(m.srdf);
  b.source = m.source != nullptr ? m.source : "";
  b.models_dir = m.models_dir != nullptr ? m.models_dir : "";
  for (uint32_t i = 0; i < m.package_paths._length; ++i) b.package_paths.emplace_back(m.package_paths._buffer[i]);
  for (uint32_t i = 0; i < m.fallback_package_paths._length; ++i)
    b.fallback_package_paths.emplace_back(m.fallback_package_paths._buffer[i]);
  for (uint32_t i = 0; i < m.files._length; ++i) {
    const auto& f = m.files._buffer[i];
    b.files.push_back(
        {wire::FromBounded(f.path), std::string(reinterpret_cast<const char*>(f.bytes._buffer), f.bytes._length)});
  }
  // Opened here, on intake, so the compile thread never makes DDS entities.
  if (!secure) PartitionFor(u.client_id);
  std::lock_guard<std::mutex> lock(upload_mutex);
  uploads.push_back(std::move(u));  // hashed and compiled on the compile thread
  upload_cv.notify_all();  // two threads wait on it, each for its own queue
}

}  // namespace adcc::server
