// The one place that touches Cyclone DDS entities: RAII handles, return-code checks, the
// domain configuration (loopback by default), topic names and the QoS of every topic. The
// server and the client both build on it; the core library (common/) never includes DDS.
#pragma once

#include <dds/dds.h>

#include <initializer_list>
#include <chrono>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "adcc/base/utf8.h"
#include "adcc/wire/domain.h"

namespace adcc::wire {

/// A DDS call failed; what() names the call and Cyclone's return code.
class DdsError : public std::runtime_error {
 public:
  DdsError(const std::string& what, dds_return_t rc);
  dds_return_t code() const { return rc_; }

 private:
  dds_return_t rc_;
};

/// Throws DdsError when `rc` < 0; returns it otherwise (entities are positive handles).
dds_return_t Check(dds_return_t rc, const char* what);

/// Owns one DDS entity (participant, topic, reader, writer, condition, waitset).
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t e) : e_(e) {}
  ~Entity() { reset(); }
  Entity(Entity&& o) noexcept : e_(o.e_) { o.e_ = 0; }
  Entity& operator=(Entity&& o) noexcept {
    if (this != &o) {
      reset();
      e_ = o.e_;
      o.e_ = 0;
    }
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  dds_entity_t get() const { return e_; }
  explicit operator bool() const { return e_ > 0; }
  void reset() {
    if (e_ > 0) dds_delete(e_);
    e_ = 0;
  }

 private:
  dds_entity_t e_ = 0;
};

/// The Cyclone DDS configuration XML for `s`.
std::string CycloneConfigXml(const DomainSettings& s);

/// Creates this process's domain `s.domain` with `s` (once; a later call with other
/// settings for the same domain throws DdsError) and a participant in it.
Entity CreateParticipant(const DomainSettings& s);

/// Deletes every DDS entity and domain of this process, which stops Cyclone's threads (a
/// domain made by dds_create_domain outlives its last participant). With DDS Security on,
/// CreateParticipant registers it with std::atexit: otherwise exit() runs OpenSSL's atexit
/// cleanup while a Cyclone receive thread may still be decrypting a peer's packet with it
/// (seen as an intermittent SIGSEGV in HMAC at exit). Call it only when no other thread uses
/// DDS any more; idempotent.
void DeleteAllDds();

/// Topic names (one per message type of idl/adcc.idl).
namespace topics {
inline constexpr const char* kCheckRequest = "adcc/check_request";
inline constexpr const char* kCheckResult = "adcc/check_result";
inline constexpr const char* kCancel = "adcc/cancel";
inline constexpr const char* kSceneUpload = "adcc/scene_upload";
inline constexpr const char* kSceneReply = "adcc/scene_reply";
inline constexpr const char* kSceneStatus = "adcc/scene_status";
inline constexpr const char* kServerStatus = "adcc/server_status";
}  // namespace topics

/// Per-client partitions (with DDS Security on; docs/service.md): a client with identity I writes
/// its requests, cancels and uploads and reads its results and replies in partition
/// "adcc.c.I"; the server reads all of them (kClientPartitions, a wildcard) and writes each
/// client's answers in its partition, so that access control can confine each identity to its
/// own partition. Status topics stay in the default partition.
inline constexpr const char* kClientPartitions = "adcc.c.*";
std::string ClientPartition(const std::string& identity);
/// With security on, client ids are "<identity>/<rest>": the identity part, or "" without '/'.
std::string IdentityOfClient(const std::string& client_id);
/// Where the server writes a client's results and scene replies: with security its identity's
/// partition (ClientPartition); without, a partition of the client's own,
/// "adcc.r.<16 hex of SHA-256(client id)>". Each client's answers then have writers of their
/// own, so a client whose reader stalls or vanishes holds back no other client's answers (a
/// reliable writer waits for its slowest matched reader). The client also reads the default
/// partition, where the server answers peers it has no writers for (e.g. a protocol mismatch).
std::string AnswerPartition(const std::string& client_id, bool secure);

/// The QoS of each topic, chosen in one place (reasons in docs/service.md):
///  - kCommand: requests, cancels, uploads, results, scene replies. RELIABLE, KEEP_ALL,
///    VOLATILE: every message matters exactly once and none is useful to a late joiner;
///    KEEP_ALL because instances are keyed by client id, so KEEP_LAST would overwrite a
///    client's earlier, untaken requests. Writers block at most `max_blocking`.
///  - kDurable: scene and server status. RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1: a late
///    joiner sees the current state of every instance at once. A dead server's instances go
///    NOT_ALIVE when its participant's lease (DomainSettings::lease_s) runs out.
///  - kUpload: as kCommand, but at most 16 samples held (each may be large).
enum class QosKind { kCommand, kUpload, kDurable };
struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using Qos = std::unique_ptr<dds_qos_t, QosDeleter>;
Qos MakeQos(QosKind kind);

/// A topic of `desc` named `name` in `participant`. `filter` (may be null) is a reader-side
/// content filter, evaluated before samples reach a reader of this topic (results and
/// replies are filtered on client id).
Entity CreateTopic(const Entity& participant, const dds_topic_descriptor_t* desc, const char* name,
                   const dds_topic_filter* filter = nullptr);

/// Every topic of the service in one participant. Results and replies may carry a reader-side
/// filter (a client's own client id).
struct Topics {
  Entity request, result, cancel, upload, reply, scene_status, server_status;
};
Topics CreateTopics(const Entity& participant, const dds_topic_filter* result_filter = nullptr,
                    const dds_topic_filter* reply_filter = nullptr);
/// `parent` is a participant, or a subscriber / publisher (CreateSubscriber / CreatePublisher).
Entity CreateReader(const Entity& parent, const Entity& topic, QosKind kind);
Entity CreateWriter(const Entity& parent, const Entity& topic, QosKind kind);
/// A subscriber / publisher in one partition (which may be a wildcard, e.g. kClientPartitions).
Entity CreateSubscriber(const Entity& participant, const std::string& partition);
/// A subscriber in several partitions ("" is the default partition).
Entity CreateSubscriber(const Entity& participant, const std::vector<std::string>& partitions);
Entity CreatePublisher(const Entity& participant, const std::string& partition);
/// The (first) partition of the remote writer `publication` matched with `reader`, or "" for
/// the default partition; nullopt when `publication` is not (or no longer) matched.
std::optional<std::string> PartitionOfPublication(dds_entity_t reader, dds_instance_handle_t publication);

/// The USER_DATA of the remote writer `publication` matched with `reader` (a client puts its
/// client id on its request writer, so the server opens its answer partition on discovery,
/// before its first request), or nullopt; at most 64 bytes are taken.
std::optional<std::string> UserDataOfPublication(dds_entity_t reader, dds_instance_handle_t publication);
/// A writer of `kind` whose USER_DATA is `user_data`.
Entity CreateWriterWithUserData(const Entity& parent, const Entity& topic, QosKind kind, const std::string& user_data);

/// A waitset that wakes on samples (in any state) of its readers, or on Wake() from any thread.
class Waitset {
 public:
  Waitset(const Entity& participant, std::initializer_list<const Entity*> readers);
  /// Returns after `timeout` or as soon as something is ready; throws DdsError on failure.
  void Wait(dds_duration_t timeout);
  /// Also wakes when one of the communication statuses in `mask` of `entity` changes.
  void AttachStatus(const Entity& entity, uint32_t mask);
  void Wake();

 private:
  Entity waitset_, guard_;
};

/// Takes every sample of `reader` (loaned, always returned), calling on_data(sample) (or
/// on_data(sample, info), when it takes the sample info too) for valid
/// samples, then on_gone(sample) for every sample whose instance is no longer alive (a
/// departed client, a dead or stopped server). The two can come together: Cyclone adds an
/// invalid sample for an unregister or dispose only when the instance's latest sample was
/// already read; otherwise the state rides on the unread valid sample.
template <typename T, typename OnData, typename OnGone>
void TakeAll(dds_entity_t reader, OnData on_data, OnGone on_gone) {
  constexpr int kMax = 16;
  for (;;) {
    void* buf[kMax] = {nullptr};
    dds_sample_info_t info[kMax];
    const int n = dds_take(reader, buf, info, kMax, kMax);
    if (n <= 0) return;
    struct Loan {
      dds_entity_t reader;
      void** buf;
      int n;
      ~Loan() { dds_return_loan(reader, buf, n); }
    } loan{reader, buf, n};
    for (int i = 0; i < n; ++i) {
      const T& sample = *static_cast<const T*>(buf[i]);
      if (info[i].valid_data) {
        if constexpr (std::is_invocable_v<OnData, const T&, const dds_sample_info_t&>)
          on_data(sample, info[i]);
        else
          on_data(sample);
      }
      if (info[i].instance_state != DDS_IST_ALIVE) on_gone(sample);
    }
  }
}

/// Copies `s` into a bounded char array of N bytes, truncated at a UTF-8 character boundary.
void CopyBounded(char* dst, size_t n, const std::string& s);
template <size_t N>
void CopyBounded(char (&dst)[N], const std::string& s) {
  CopyBounded(dst, N, s);
}
/// A bounded char array as a string (stops at the first NUL or at N).
template <size_t N>
std::string FromBounded(const char (&src)[N]) {
  size_t n = 0;
  while (n < N && src[n] != '\0') ++n;
  return std::string(src, n);
}
/// Text a peer sent for people (messages, names, hosts), made valid UTF-8 (adcc/base/utf8.h):
/// a faulty or hostile server's bytes reach Python's str, which raises UnicodeDecodeError on
/// invalid ones, and JSON writers, which throw. A peer's valid text comes back unchanged.
template <size_t N>
std::string PeerText(const char (&src)[N]) {
  return ValidUtf8(FromBounded(src));
}
/// The same for an unbounded string, which may be null (read as empty).
std::string PeerString(const char* src);
/// An id a peer sent (a server id): a key, sent back on the wire and compared byte for byte, so
/// it is never rewritten; nullopt when it is not valid UTF-8 (the sample is then dropped:
/// adccd refuses such ids for itself).
template <size_t N>
std::optional<std::string> PeerId(const char (&src)[N]) {
  std::string id = FromBounded(src);
  if (!IsValidUtf8(id)) return std::nullopt;
  return id;
}

/// Waits until `entity`'s matched count (publication_matched for a writer,
/// subscription_matched for a reader) is at least `count`, or the timeout passes.
bool WaitMatched(dds_entity_t entity, bool writer, uint32_t count, std::chrono::milliseconds timeout);

}  // namespace adcc::wire
