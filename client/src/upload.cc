// Scene uploads: one sample with the whole bundle, or with a world for a robot the server
// holds, answered by one scene reply (or the server's loss, or the upload timeout).
#include "adcc/base/errors.h"
#include "adcc/wire/convert.h"
#include "adcc/wire/scene_info.h"
#include "adcc/wire/world_message.h"
#include "detail/client_impl.h"

namespace adcc {

using client_detail::kFixedSampleBytes;

namespace {
uint64_t UploadSampleBytes(const SceneBundle& b) {
  uint64_t bytes = kFixedSampleBytes + 2 * 4104 + b.source.size() + b.models_dir.size() + 16;
  for (const auto& p : b.package_paths) bytes += p.size() + 8;
  for (const auto& p : b.fallback_package_paths) bytes += p.size() + 8;
  for (const auto& f : b.files) bytes += 4104 + f.bytes.size() + 8;
  return bytes;
}
/// `upload` on `server_id`, or on every live server ("", so that batches can spread over all of
/// them): the first success, or the first error when none succeeded.
RemoteScene ToEveryServer(const Client& client, const std::string& server_id,
                          const std::function<RemoteScene(const std::string&)>& upload) {
  if (!server_id.empty()) return upload(server_id);
  std::vector<std::string> live;
  for (const ServerInfo& s : client.Servers()) live.push_back(s.id);
  if (live.empty()) throw ClientError(ErrorCode::kUnavailable, "no live server to upload the scene to");
  std::optional<RemoteScene> first;
  std::exception_ptr error;
  for (const std::string& sid : live) {
    try {
      RemoteScene s = upload(sid);
      if (!first) first = std::move(s);
    } catch (const ClientError&) {
      if (!error) error = std::current_exception();
    }
  }
  if (!first) std::rethrow_exception(error);
  return *first;
}

}  // namespace

RemoteScene Client::Impl::Upload(const SceneBundle& bundle, const std::string& server_id) {
  std::vector<char*> packages, fallbacks;
  std::vector<adcc_wire_File> files(bundle.files.size());
  return SendUpload("the upload of '" + bundle.entry + "'", UploadSampleBytes(bundle), server_id,
                    [&](adcc_wire_SceneUpload& m) {
                      wire::CopyBounded(m.entry, bundle.entry);
                      wire::CopyBounded(m.srdf, bundle.srdf);
                      m.source = const_cast<char*>(bundle.source.c_str());
                      m.models_dir = const_cast<char*>(bundle.models_dir.c_str());
                      for (const auto& p : bundle.package_paths) packages.push_back(const_cast<char*>(p.c_str()));
                      for (const auto& p : bundle.fallback_package_paths)
                        fallbacks.push_back(const_cast<char*>(p.c_str()));
                      m.package_paths = {static_cast<uint32_t>(packages.size()),
                                         static_cast<uint32_t>(packages.size()), packages.data(), false};
                      m.fallback_package_paths = {static_cast<uint32_t>(fallbacks.size()),
                                                  static_cast<uint32_t>(fallbacks.size()), fallbacks.data(), false};
                      for (size_t i = 0; i < files.size(); ++i) {
                        wire::CopyBounded(files[i].path, bundle.files[i].path);
                        files[i].bytes._buffer =
                            reinterpret_cast<uint8_t*>(const_cast<char*>(bundle.files[i].bytes.data()));
                        files[i].bytes._length = files[i].bytes._maximum =
                            static_cast<uint32_t>(bundle.files[i].bytes.size());
                        files[i].bytes._release = false;
                      }
                      m.files._buffer = files.data();
                      m.files._length = m.files._maximum = static_cast<uint32_t>(files.size());
                      m.files._release = false;
                    });
}

RemoteScene Client::Impl::UploadWorld(const SceneId& robot, const WorldDescription& world,
                                      const std::string& server_id) {
  const wire::WorldMessage message(world);
  return SendUpload("the world update of scene " + robot.hex().substr(0, 12), kFixedSampleBytes + message.bytes(),
                    server_id, [&](adcc_wire_SceneUpload& m) { message.Fill(m, robot); });
}

RemoteScene Client::Impl::SendUpload(const std::string& what, uint64_t bytes, const std::string& server_id,
                                     const std::function<void(adcc_wire_SceneUpload&)>& fill) {
  const uint64_t uid = next_upload++;
  auto up = std::make_shared<UploadCall>();
  auto future = up->promise.get_future();
  std::string target;
  {
    std::lock_guard<std::mutex> lock(mutex);
    target = PickServerLocked(server_id, SceneId{});
    if (target.empty()) throw ClientError(ErrorCode::kUnavailable, "no live server for " + what);
    // A larger sample would be dropped on the way and the caller would wait for nothing.
    const uint64_t limit = SampleLimitLocked(target);
    if (limit > 0 && bytes > limit) throw ClientError(ErrorCode::kTooLarge, TooLargeMessage(what, bytes, target));
    upload_calls.emplace(uid, up);
  }
  adcc_wire_SceneUpload m{};
  wire::CopyBounded(m.client_id, id);
  m.upload_id = uid;
  m.protocol_version = wire::kProtocolVersion;
  wire::CopyBounded(m.server_id, target);
  fill(m);
  wire::Check(dds_write(w_upload.get(), &m), "dds_write (scene upload)");
  // Wait for the reply, but not for a server that went away meanwhile.
  const auto until = Clock::now() + opt.upload_timeout;
  while (future.wait_for(std::chrono::milliseconds(100)) != std::future_status::ready) {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = servers.find(target);
    const bool alive = it != servers.end() && it->second.alive;
    if (!alive || Clock::now() > until) {
      upload_calls.erase(uid);
      throw ClientError(alive ? ErrorCode::kDeadlineExceeded : ErrorCode::kUnavailable,
                        "server " + target + (alive ? " did not answer" : " went away before answering") +
                            " " + what);
    }
  }
  return future.get();
}

void Client::Impl::OnReply(const adcc_wire_SceneReply& m) {
  // Not a server's: adccd refuses such ids, and this one's scenes would be keyed by it.
  const auto server = wire::PeerId(m.server_id);
  if (!server) {
    ++receive_errors;
    return;
  }
  std::shared_ptr<UploadCall> up;
  {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = upload_calls.find(m.upload_id);
    if (it == upload_calls.end()) return;
    up = it->second;
    upload_calls.erase(it);
  }
  const ErrorCode code = wire::ErrorFromWire(m.error);
  if (code != ErrorCode::kOk) {
    up->promise.set_exception(std::make_exception_ptr(
        ClientError(code, "server " + *server + " rejected the scene: " + wire::PeerString(m.message))));
    return;
  }
  RemoteScene s;
  try {
    s = wire::FromWire(m.info, *server);
  } catch (const InputError& e) {
    up->promise.set_exception(std::make_exception_ptr(ClientError(ErrorCode::kInternal, e.what())));
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex);
    scenes[s.server_id][s.id.hex()] = s;
  }
  up->promise.set_value(std::move(s));
}

RemoteScene Client::UploadScene(const std::string& scene_arg, const UploadOptions& options) {
  return UploadBundle(BundleScene(scene_arg, options.srdf, options.load), options.server_id);
}

RemoteScene Client::UploadBundle(const SceneBundle& bundle, const std::string& server_id) {
  return ToEveryServer(*this, server_id, [&](const std::string& sid) { return impl_->Upload(bundle, sid); });
}

RemoteScene Client::UploadWorld(const SceneId& robot, const WorldDescription& world, const std::string& server_id) {
  return ToEveryServer(*this, server_id, [&](const std::string& sid) { return impl_->UploadWorld(robot, world, sid); });
}


}  // namespace adcc
