#include "adcc/wire/dds.h"

#include "adcc_service.h"
#include "adcc/base/errors.h"
#include "adcc/scene/scene_id.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <thread>

namespace adcc::wire {

DdsError::DdsError(const std::string& what, dds_return_t rc)
    : std::runtime_error(what + ": " + dds_strretcode(rc < 0 ? -rc : rc)), rc_(rc) {}

dds_return_t Check(dds_return_t rc, const char* what) {
  if (rc < 0) throw DdsError(what, rc);
  return rc;
}

namespace {

std::string Escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '&':
        o += "&amp;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

bool LooksLikeAddress(const std::string& s) {
  return !s.empty() && s.find_first_not_of("0123456789.:abcdefABCDEF[]") == std::string::npos &&
         s.find_first_of(".:") != std::string::npos;
}

std::string FileUri(const std::string& path) { return "file:" + Escape(path); }

// Cyclone 0.10's <Security> element: the three plugins by absolute path (Debian keeps them off
// the loader's path), the identity and the signed documents as file: URIs.
std::string SecurityXml(const SecuritySettings& s) {
  auto library = [&](const char* name, const char* init, const char* fini) {
    return "<Library path=\"" + Escape(s.plugin_dir + "/libdds_security_" + name + ".so") + "\" initFunction=\"" +
           init + "\" finalizeFunction=\"" + fini + "\"/>";
  };
  std::string x = "<Security><Authentication>";
  x += library("auth", "init_authentication", "finalize_authentication");
  x += "<IdentityCA>" + FileUri(s.identity_ca) + "</IdentityCA>";
  x += "<IdentityCertificate>" + FileUri(s.identity_certificate) + "</IdentityCertificate>";
  x += "<PrivateKey>" + FileUri(s.private_key) + "</PrivateKey>";
  x += "</Authentication><AccessControl>";
  x += library("ac", "init_access_control", "finalize_access_control");
  x += "<PermissionsCA>" + FileUri(s.permissions_ca) + "</PermissionsCA>";
  x += "<Governance>" + FileUri(s.governance) + "</Governance>";
  x += "<Permissions>" + FileUri(s.permissions) + "</Permissions>";
  x += "</AccessControl><Cryptographic>";
  x += library("crypto", "init_crypto", "finalize_crypto");
  x += "</Cryptographic></Security>";
  return x;
}

// Cyclone reports a bad security file only as a failed participant: name it here instead.
void ValidateSecurity(const SecuritySettings& s) {
  const std::pair<const char*, const std::string*> files[] = {
      {"identity CA", &s.identity_ca}, {"identity certificate", &s.identity_certificate},
      {"private key", &s.private_key}, {"permissions CA", &s.permissions_ca},
      {"governance", &s.governance},   {"permissions", &s.permissions}};
  for (const auto& [what, path] : files) {
    if (path->empty()) throw InputError("DDS Security", what, "no file given");
    if (!std::filesystem::is_regular_file(*path)) throw InputError(*path, what, "no such file");
  }
  for (const char* plugin : {"auth", "ac", "crypto"}) {
    const std::string lib = s.plugin_dir + "/libdds_security_" + plugin + ".so";
    if (!std::filesystem::is_regular_file(lib))
      throw InputError(lib, "security plugin", "not found (Debian package libddsc0debian)");
  }
}

}  // namespace

SecuritySettings SecurityFromDir(const std::string& dir, const std::string& identity) {
  if (identity.empty() || identity.size() > 48 ||
      identity.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") !=
          std::string::npos)
    throw InputError("--identity", identity, "1-48 letters, digits, '_' or '-' (it names a DDS partition)");
  std::error_code ec;
  const std::filesystem::path d = std::filesystem::absolute(dir, ec);
  if (ec || !std::filesystem::is_directory(d)) throw InputError(dir, "--security-dir", "no such directory");
  SecuritySettings s;
  s.identity = identity;
  s.identity_ca = s.permissions_ca = (d / "ca.pem").string();
  s.identity_certificate = (d / (identity + "_cert.pem")).string();
  s.private_key = (d / (identity + "_key.pem")).string();
  s.governance = (d / "governance.p7s").string();
  s.permissions = (d / (identity + "_permissions.p7s")).string();
  ValidateSecurity(s);
  return s;
}

std::string ClientPartition(const std::string& identity) { return "adcc.c." + identity; }

std::string IdentityOfClient(const std::string& client_id) {
  const size_t slash = client_id.find('/');
  return slash == std::string::npos ? std::string() : client_id.substr(0, slash);
}

std::string AnswerPartition(const std::string& client_id, bool secure) {
  if (secure) return ClientPartition(IdentityOfClient(client_id));
  const SceneId h = SceneId::Of({reinterpret_cast<const std::byte*>(client_id.data()), client_id.size()});
  return "adcc.r." + h.hex().substr(0, 16);
}

std::string CycloneConfigXml(const DomainSettings& s) {
  std::string xml = "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface ";
  xml += (LooksLikeAddress(s.interface) ? "address=\"" : "name=\"") + Escape(s.interface) + "\"/>";
  xml += "</Interfaces><AllowMulticast>" + std::string(s.multicast ? "true" : "false") + "</AllowMulticast></General>";
  xml += "<Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>" +
         std::to_string(s.max_participants) + "</MaxAutoParticipantIndex>";
  if (!s.multicast || !s.peers.empty()) {
    xml += "<Peers>";
    if (s.peers.empty()) {
      xml += "<Peer address=\"" + Escape(LooksLikeAddress(s.interface) ? s.interface : "127.0.0.1") + "\"/>";
    } else {
      for (const auto& p : s.peers) xml += "<Peer address=\"" + Escape(p) + "\"/>";
    }
    xml += "</Peers>";
  }
  char lease[32];
  std::snprintf(lease, sizeof lease, "%gs", s.lease_s);
  xml += "<LeaseDuration>" + std::string(lease) + "</LeaseDuration></Discovery>";
  if (s.max_sample_bytes > 0)
    xml += "<Internal><MaxSampleSize>" + std::to_string(s.max_sample_bytes) + "B</MaxSampleSize></Internal>";
  if (s.security.enabled()) xml += SecurityXml(s.security);
  xml += s.extra_xml;
  xml += "</Domain></CycloneDDS>";
  return xml;
}

namespace {
// The domains this process created, with their configuration: a process creates each domain
// once; its configuration cannot change afterwards (until DeleteAllDds).
struct Domains {
  std::mutex mutex;
  std::map<uint32_t, std::string> created;
};
Domains& CreatedDomains() {
  static Domains d;  // constructed before DeleteAllDds is registered: destroyed after it ran
  return d;
}
}  // namespace

Entity CreateParticipant(const DomainSettings& s) {
  if (s.security.enabled()) ValidateSecurity(s.security);
  const std::string xml = CycloneConfigXml(s);
  auto& [mutex, created] = CreatedDomains();
  {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = created.find(s.domain);
    if (it == created.end()) {
      const dds_entity_t d = dds_create_domain(s.domain, xml.c_str());
      if (d < 0 && d != DDS_RETCODE_PRECONDITION_NOT_MET) Check(d, "dds_create_domain");
      created.emplace(s.domain, xml);
    } else if (it->second != xml) {
      throw DdsError(
          "DDS domain " + std::to_string(s.domain) + " already exists in this process with another configuration",
          DDS_RETCODE_PRECONDITION_NOT_MET);
    }
  }
  Entity participant(Check(dds_create_participant(s.domain, nullptr, nullptr), "dds_create_participant"));
  if (s.security.enabled()) {
    // Registered now, after OpenSSL registered its own handler (its first use, loading this
    // participant's identity, does that): handlers run in reverse order, so ours runs first.
    static std::once_flag registered;
    std::call_once(registered, [] { std::atexit(DeleteAllDds); });
  }
  return participant;
}

void DeleteAllDds() {
  // After this the library is uninitialised: a later dds_delete of a stale handle (an Entity
  // destroyed afterwards) returns PRECONDITION_NOT_MET and does nothing, and the next
  // CreateParticipant creates its domain afresh.
  auto& [mutex, created] = CreatedDomains();
  std::lock_guard<std::mutex> lock(mutex);
  dds_delete(DDS_CYCLONEDDS_HANDLE);
  created.clear();
}

Qos MakeQos(QosKind kind) {
  Qos q(dds_create_qos());
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  // Liveliness stays AUTOMATIC with an infinite lease: a dead peer is noticed through its
  // participant's lease (the domain's LeaseDuration), and readers and writers whose processes
  // use different leases still match (a reader requesting a shorter lease than a writer
  // offers would not).
  switch (kind) {
    case QosKind::kCommand:
      dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
      dds_qset_history(q.get(), DDS_HISTORY_KEEP_ALL, 0);
      // Bounded, so that a flood cannot make a reader allocate without limit: 4096 samples
      // in all (requests are batches; one holds up to max_paths_per_request paths).
      dds_qset_resource_limits(q.get(), 4096, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
      break;
    case QosKind::kUpload:
      dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
      dds_qset_history(q.get(), DDS_HISTORY_KEEP_ALL, 0);
      dds_qset_resource_limits(q.get(), 16, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);  // each up to 256 MiB
      break;
    case QosKind::kDurable:
      dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
      break;
  }
  return q;
}

Entity CreateTopic(const Entity& participant, const dds_topic_descriptor_t* desc, const char* name,
                   const dds_topic_filter* filter) {
  Entity t(Check(dds_create_topic(participant.get(), desc, name, nullptr, nullptr), "dds_create_topic"));
  if (filter != nullptr) Check(dds_set_topic_filter_extended(t.get(), filter), "dds_set_topic_filter_extended");
  return t;
}

Topics CreateTopics(const Entity& participant, const dds_topic_filter* result_filter,
                    const dds_topic_filter* reply_filter) {
  Topics t;
  t.request = CreateTopic(participant, &adcc_wire_CheckRequest_desc, topics::kCheckRequest);
  t.result = CreateTopic(participant, &adcc_wire_CheckResult_desc, topics::kCheckResult, result_filter);
  t.cancel = CreateTopic(participant, &adcc_wire_Cancel_desc, topics::kCancel);
  t.upload = CreateTopic(participant, &adcc_wire_SceneUpload_desc, topics::kSceneUpload);
  t.reply = CreateTopic(participant, &adcc_wire_SceneReply_desc, topics::kSceneReply, reply_filter);
  t.scene_status = CreateTopic(participant, &adcc_wire_SceneStatus_desc, topics::kSceneStatus);
  t.server_status = CreateTopic(participant, &adcc_wire_ServerStatus_desc, topics::kServerStatus);
  return t;
}

Entity CreateReader(const Entity& parent, const Entity& topic, QosKind kind) {
  const Qos q = MakeQos(kind);
  return Entity(Check(dds_create_reader(parent.get(), topic.get(), q.get(), nullptr), "dds_create_reader"));
}

Entity CreateWriter(const Entity& parent, const Entity& topic, QosKind kind) {
  const Qos q = MakeQos(kind);
  return Entity(Check(dds_create_writer(parent.get(), topic.get(), q.get(), nullptr), "dds_create_writer"));
}

namespace {
Qos PartitionQos(const std::string& partition) {
  Qos q(dds_create_qos());
  dds_qset_partition1(q.get(), partition.c_str());
  return q;
}
}  // namespace

Entity CreateSubscriber(const Entity& participant, const std::string& partition) {
  const Qos q = PartitionQos(partition);
  return Entity(Check(dds_create_subscriber(participant.get(), q.get(), nullptr), "dds_create_subscriber"));
}

Entity CreateSubscriber(const Entity& participant, const std::vector<std::string>& partitions) {
  std::vector<const char*> ps;
  for (const std::string& p : partitions) ps.push_back(p.c_str());
  Qos q(dds_create_qos());
  dds_qset_partition(q.get(), static_cast<uint32_t>(ps.size()), ps.data());
  return Entity(Check(dds_create_subscriber(participant.get(), q.get(), nullptr), "dds_create_subscriber"));
}

Entity CreatePublisher(const Entity& participant, const std::string& partition) {
  const Qos q = PartitionQos(partition);
  return Entity(Check(dds_create_publisher(participant.get(), q.get(), nullptr), "dds_create_publisher"));
}

std::optional<std::string> PartitionOfPublication(dds_entity_t reader, dds_instance_handle_t publication) {
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, publication);
  if (ep == nullptr) return std::nullopt;
  std::string partition;
  uint32_t n = 0;
  char** ps = nullptr;
  if (ep->qos != nullptr && dds_qget_partition(ep->qos, &n, &ps)) {
    if (n > 0 && ps[0] != nullptr) partition = ps[0];
    for (uint32_t i = 0; i < n; ++i) dds_free(ps[i]);
    dds_free(ps);
  }
  dds_builtintopic_free_endpoint(ep);
  return partition;
}

std::optional<std::string> UserDataOfPublication(dds_entity_t reader, dds_instance_handle_t publication) {
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, publication);
  if (ep == nullptr) return std::nullopt;
  std::optional<std::string> out;
  void* value = nullptr;
  size_t size = 0;
  if (ep->qos != nullptr && dds_qget_userdata(ep->qos, &value, &size) && value != nullptr && size > 0)
    out = std::string(static_cast<const char*>(value), std::min<size_t>(size, 64));
  dds_free(value);
  dds_builtintopic_free_endpoint(ep);
  return out;
}

Entity CreateWriterWithUserData(const Entity& parent, const Entity& topic, QosKind kind, const std::string& user_data) {
  const Qos q = MakeQos(kind);
  dds_qset_userdata(q.get(), user_data.data(), user_data.size());
  return Entity(Check(dds_create_writer(parent.get(), topic.get(), q.get(), nullptr), "dds_create_writer"));
}

Waitset::Waitset(const Entity& participant, std::initializer_list<const Entity*> readers) {
  waitset_ = Entity(Check(dds_create_waitset(participant.get()), "dds_create_waitset"));
  guard_ = Entity(Check(dds_create_guardcondition(participant.get()), "dds_create_guardcondition"));
  Check(dds_waitset_attach(waitset_.get(), guard_.get(), 0), "dds_waitset_attach");
  for (const Entity* r : readers) {
    // Read conditions belong to their reader and go with it.
    const dds_entity_t rc = Check(dds_create_readcondition(r->get(), DDS_ANY_STATE), "dds_create_readcondition");
    Check(dds_waitset_attach(waitset_.get(), rc, r->get()), "dds_waitset_attach");
  }
}

void Waitset::Wait(dds_duration_t timeout) {
  dds_attach_t triggered[8];
  Check(dds_waitset_wait(waitset_.get(), triggered, 8, timeout), "dds_waitset_wait");
  dds_set_guardcondition(guard_.get(), false);
}

void Waitset::AttachStatus(const Entity& entity, uint32_t mask) {
  Check(dds_set_status_mask(entity.get(), mask), "dds_set_status_mask");
  Check(dds_waitset_attach(waitset_.get(), entity.get(), entity.get()), "dds_waitset_attach");
}

void Waitset::Wake() { dds_set_guardcondition(guard_.get(), true); }

void CopyBounded(char* dst, size_t n, const std::string& s) {
  const std::string_view kept = Utf8Prefix(s, n - 1);
  std::memcpy(dst, kept.data(), kept.size());
  dst[kept.size()] = '\0';
}

std::string PeerString(const char* src) { return src != nullptr ? ValidUtf8(src) : std::string(); }

bool WaitMatched(dds_entity_t entity, bool writer, uint32_t count, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    uint32_t current = 0;
    if (writer) {
      dds_publication_matched_status_t st;
      if (dds_get_publication_matched_status(entity, &st) == DDS_RETCODE_OK) current = st.current_count;
    } else {
      dds_subscription_matched_status_t st;
      if (dds_get_subscription_matched_status(entity, &st) == DDS_RETCODE_OK) current = st.current_count;
    }
    if (current >= count) return true;
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

}  // namespace adcc::wire
