// adcc::Client's inside (client.h): one Impl, its parts defined in a file each:
//   connection.cc  DDS entities, discovery (server and scene status), the receive thread
//   requests.cc    request tracking: batches and their shares, the outbox, results, failover
//   upload.cc      scene uploads and their replies
//   client.cc      the public API
// with the pure rooms they use: placement.h (which server takes which paths) and
// dispatcher.h (the callers' callbacks, on a thread of their own).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <thread>

#include "adcc/client/client.h"
#include "adcc/wire/dds.h"
#include "adcc_service.h"
#include "detail/dispatcher.h"

namespace adcc {

using Clock = std::chrono::steady_clock;

namespace client_detail {
// Upper bounds of the serialised (CDR) size of request and upload samples, to refuse up front
// what a participant's MaxSampleSize would drop silently on the way (the caller would wait
// until its deadline). Each sequence element or string costs at most its payload + 8 bytes
// (length + alignment); the fixed fields, headers and bounded strings fit in kFixedSampleBytes.
constexpr uint64_t kFixedSampleBytes = 1024;
}  // namespace client_detail

struct Client::Impl {
  ClientOptions opt;
  std::string id;

  wire::Entity participant;
  wire::Topics topics;
  wire::Entity publisher;   ///< this identity's partition (with DDS Security only)
  wire::Entity subscriber;  ///< this client's answer partition (and the default one)
  wire::Entity w_request, w_cancel, w_upload;
  wire::Entity r_result, r_reply, r_scene_status, r_server_status;
  std::unique_ptr<wire::Waitset> waitset;

  /// What the caller waits for: one batch, answered by one or more shares (one per server).
  struct Batch {
    std::promise<BatchResult> promise;
    std::function<void(size_t, const CheckResult&)> on_path;
    BatchResult result;  ///< paths sized to the request; filled as shares finish
    /// Paths already given to on_path: a share re-sent after a lost server streams its paths
    /// again from the new one, and the caller must see each path once.
    std::vector<bool> streamed;
    size_t shares_left = 0;
    std::vector<uint64_t> shares;      ///< wire request ids
    std::vector<std::string> servers;  ///< that answered
  };
  /// One wire request: a share of a batch for one server.
  struct Call {
    CheckRequest request;       ///< the share's paths; kept to re-send after a lost server
    std::vector<size_t> index;  ///< share path k -> batch path
    std::shared_ptr<Batch> batch;
    CallOptions options;
    std::string server;                ///< "" while no live server has it
    std::vector<std::string> refused;  ///< servers that answered busy / unknown scene
    Clock::time_point give_up;
    uint64_t sample_bytes = client_detail::kFixedSampleBytes;  ///< bound of its serialised size
    bool sent = false;  ///< set when its write is queued (see Write), cleared when it fails or the server is lost
    int resends = 0;    ///< after a server took this client for gone (kUnavailable)
    std::vector<std::string> sent_to;  ///< servers it was written to: answers from others are dropped
  };
  /// A DDS write decided under `mutex` (queued on `outbox`) and made by the writer thread
  /// (WriteLoop), never by the caller: a reliable write blocks while a matched server does not
  /// acknowledge (cut off or paused, until its lease ends: ~1 s, several with this client's own
  /// link cut, bench/results/faults.md), and neither CheckAsync nor the receive thread may
  /// wait for that. One thread drains `outbox` in FIFO order, so writes leave in the order they
  /// were decided (a cancel never overtakes its request, a re-send keeps its request id).
  struct Write {
    bool cancel = false;
    uint64_t rid = 0;
    std::shared_ptr<Call> call;  ///< requests: Call::request and options are immutable once sent
    std::string server;
  };
  struct UploadCall {
    std::promise<RemoteScene> promise;
  };

  mutable std::mutex mutex;
  std::deque<Write> outbox;  // under mutex; see Write
  std::condition_variable outbox_cv;
  bool stop_writing = false;  // under mutex: the writer drains `outbox`, then ends
  mutable std::condition_variable changed;
  std::map<uint64_t, std::shared_ptr<Call>> calls;     // by wire request id
  std::map<uint64_t, std::shared_ptr<Batch>> batches;  // by the id Pending gives the caller
  std::map<uint64_t, std::shared_ptr<UploadCall>> upload_calls;
  std::map<std::string, ServerInfo> servers;
  std::map<std::string, std::map<std::string, RemoteScene>> scenes;  // server -> scene hex -> info
  /// Wire ids start at a random value in each process: the server remembers answered
  /// (client id, request id) pairs past a client's life, and a process restarted under the
  /// same client id must not be handed its predecessor's answers for ids it reuses.
  std::atomic<uint64_t> next_request{0}, next_upload{0};
  std::atomic<bool> stop{false};
  std::atomic<uint64_t> receive_errors{0};  ///< malformed samples dropped, and exceptions the receive and writer threads survived
  client_detail::Dispatcher dispatcher;
  std::thread receiver, writer;

  // connection.cc
  explicit Impl(ClientOptions o);
  ~Impl();
  void WaitConnected();
  bool AnyAliveLocked() const;
  void OnServerStatus(const adcc_wire_ServerStatus& m, bool alive, dds_time_t written = 0);
  void OnSceneGone(const adcc_wire_SceneStatus& m);
  void OnSceneStatus(const adcc_wire_SceneStatus& m);
  void ReceiveLoop();

  // requests.cc
  std::vector<std::pair<std::string, double>> CandidatesLocked(const SceneId& scene,
                                                               const std::vector<std::string>& refused) const;
  std::string PickServerLocked(const std::string& wanted, const SceneId& scene,
                               const std::vector<std::string>& refused = {}) const;
  uint64_t SampleLimitLocked(const std::string& server) const;
  std::string TooLargeMessage(const std::string& what, uint64_t bytes, const std::string& server) const;
  bool SendLocked(uint64_t rid, const std::shared_ptr<Call>& call);
  void CancelLocked(uint64_t rid, const std::string& server);
  /// Releases `state` and wakes the writer thread for what was queued meanwhile.
  void Flush(std::unique_lock<std::mutex>& state);
  void WriteLoop();
  Pending Submit(const CheckRequest& request, CallOptions options);
  void FailShareLocked(Call& c, ErrorCode code, const std::string& message, double retry_after_s = 0);
  void FinishShareLocked(Call& c);
  void OnResult(const adcc_wire_CheckResult& m);
  void Housekeeping();

  // upload.cc
  RemoteScene Upload(const SceneBundle& bundle, const std::string& server_id);
  RemoteScene UploadWorld(const SceneId& robot, const WorldDescription& world, const std::string& server_id);
  /// Sends one SceneUpload (`fill` writes what it carries) and waits for its reply; `what`
  /// names it in errors, `bytes` bounds its sample size.
  RemoteScene SendUpload(const std::string& what, uint64_t bytes, const std::string& server_id,
                         const std::function<void(adcc_wire_SceneUpload&)>& fill);
  void OnReply(const adcc_wire_SceneReply& m);
};

}  // namespace adcc
