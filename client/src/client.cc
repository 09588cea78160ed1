// adcc::Client's public API (client.h); the rooms behind it are listed in client_impl.h.
#include "detail/client_impl.h"

namespace adcc {

Client::Client(ClientOptions options) : impl_(std::make_unique<Impl>(std::move(options))) { impl_->WaitConnected(); }
Client::~Client() = default;

const std::string& Client::id() const { return impl_->id; }

std::optional<RemoteScene> Client::FindScene(const SceneId& id) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  for (const auto& [sid, held] : impl_->scenes) {
    auto it = held.find(id.hex());
    if (it != held.end()) return it->second;
  }
  return std::nullopt;
}

Client::Pending Client::CheckAsync(const CheckRequest& request, CallOptions options) {
  return impl_->Submit(request, std::move(options));
}

BatchResult Client::Check(const CheckRequest& request, CallOptions options) {
  // Its streamed paths and final would queue behind the callback that is waiting for them.
  if (options.on_path && impl_->dispatcher.OnThisThread())
    throw ClientError(ErrorCode::kInvalidArgument,
                      "Client::Check with on_path called from an on_path callback would wait for the callback "
                      "thread it blocks; call CheckAsync there (or Check without on_path)");
  return CheckAsync(request, std::move(options)).result.get();
}

void Client::Cancel(uint64_t request_id) {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  auto b = impl_->batches.find(request_id);
  if (b == impl_->batches.end()) return;
  const std::vector<uint64_t> shares = b->second->shares;  // a share may finish the batch below
  for (uint64_t rid : shares) {
    auto c = impl_->calls.find(rid);
    if (c == impl_->calls.end()) continue;
    if (c->second->sent) {
      impl_->CancelLocked(rid, c->second->server);  // the server answers what is decided
    } else {
      // Never sent (no live server yet): nothing to stop but here.
      auto call = c->second;
      impl_->calls.erase(c);
      impl_->FailShareLocked(*call, ErrorCode::kCancelled, "cancelled before any server took it");
    }
  }
  impl_->Flush(lock);
}

std::vector<ServerInfo> Client::Servers() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  std::vector<ServerInfo> v;
  for (const auto& [sid, s] : impl_->servers)
    if (s.alive) v.push_back(s);
  return v;
}

bool Client::WaitForServer(std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  return impl_->changed.wait_for(lock, timeout, [&] { return impl_->AnyAliveLocked(); });
}

}  // namespace adcc
