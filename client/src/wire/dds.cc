#include "adcc/wire/dds.h"

#include "adcc_service.h"

#include <cstdio>
#include <cstring>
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

}  // namespace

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
  xml += s.extra_xml;
  xml += "</Domain></CycloneDDS>";
  return xml;
}

Entity CreateParticipant(const DomainSettings& s) {
  // A process creates each domain once; its configuration cannot change afterwards.
  static std::mutex mutex;
  static std::map<uint32_t, std::string> created;
  const std::string xml = CycloneConfigXml(s);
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
  return Entity(Check(dds_create_participant(s.domain, nullptr, nullptr), "dds_create_participant"));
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

Entity CreateReader(const Entity& participant, const Entity& topic, QosKind kind) {
  const Qos q = MakeQos(kind);
  return Entity(Check(dds_create_reader(participant.get(), topic.get(), q.get(), nullptr), "dds_create_reader"));
}

Entity CreateWriter(const Entity& participant, const Entity& topic, QosKind kind) {
  const Qos q = MakeQos(kind);
  return Entity(Check(dds_create_writer(participant.get(), topic.get(), q.get(), nullptr), "dds_create_writer"));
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

void Waitset::Wake() { dds_set_guardcondition(guard_.get(), true); }

void CopyBounded(char* dst, size_t n, const std::string& s) {
  size_t len = std::min(s.size(), n - 1);
  // Do not cut a UTF-8 sequence in half: back up over continuation bytes.
  if (len < s.size())
    while (len > 0 && (static_cast<unsigned char>(s[len]) & 0xC0) == 0x80) --len;
  std::memcpy(dst, s.data(), len);
  dst[len] = '\0';
}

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
