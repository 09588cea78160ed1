// adcc_dds_probe: a raw DDS participant for the security tests (tests/service/security_test.cc).
// It joins a domain (plain, or with an identity of the test PKI), reads the result and reply
// topics unfiltered in the partitions it is given, optionally writes check requests, and prints
// what it managed as one JSON line. It runs in a process of its own because a process
// configures each DDS domain once: a plain or second identity cannot share the test's process.
//
//   adcc_dds_probe --domain D --seconds S [--security-dir DIR --identity ID]
//                  [--read-partition P]... [--request-partition P --client-id C --scene HEX]
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <map>
#include <thread>

#include "adcc/scene/scene_id.h"
#include "adcc/wire/convert.h"
#include "adcc/wire/dds.h"
#include "adcc_service.h"

namespace {

using adcc::wire::Entity;

// Counts valid samples of `reader` (a raw reader sees every client's results).
template <typename T>
size_t TakeCount(const Entity& reader) {
  size_t n = 0;
  adcc::wire::TakeAll<T>(
      reader.get(), [&](const T&) { ++n; }, [](const T&) {});
  return n;
}

}  // namespace

int main(int argc, char** argv) {
  uint32_t domain = 0;
  double seconds = 3;
  std::string security_dir, identity, request_partition, client_id = "probe", scene_hex(64, '0');
  std::vector<std::string> read_partitions;
  bool request = false;
  CLI::App app{"adcc_dds_probe: a raw DDS participant for the security tests"};
  app.add_option("--domain", domain)->required();
  app.add_option("--seconds", seconds);
  app.add_option("--security-dir", security_dir);
  app.add_option("--identity", identity);
  app.add_option("--read-partition", read_partitions, "read results and replies here ('default' = no partition)");
  app.add_option("--request-partition", request_partition, "write requests here ('default' = no partition)")
      ->each([&](const std::string&) { request = true; });
  app.add_option("--client-id", client_id);
  app.add_option("--scene", scene_hex);
  CLI11_PARSE(app, argc, argv);

  nlohmann::ordered_json out;
  try {
    adcc::wire::DomainSettings dds;
    dds.domain = domain;
    dds.lease_s = 2;
    if (!security_dir.empty()) dds.security = adcc::wire::SecurityFromDir(security_dir, identity);
    const Entity participant = adcc::wire::CreateParticipant(dds);
    const adcc::wire::Topics topics = adcc::wire::CreateTopics(participant);
    using adcc::wire::QosKind;
    const Entity r_status = adcc::wire::CreateReader(participant, topics.server_status, QosKind::kDurable);

    // Readers that could be created, by partition; refusals (e.g. by access control) reported.
    std::vector<Entity> groups;
    std::map<std::string, std::pair<Entity, Entity>> readers;
    out["reader_errors"] = nlohmann::ordered_json::object();
    for (const std::string& p : read_partitions) {
      groups.push_back(p == "default" ? Entity() : adcc::wire::CreateSubscriber(participant, p));
      const dds_entity_t parent = p == "default" ? participant.get() : groups.back().get();
      const adcc::wire::Qos q = adcc::wire::MakeQos(QosKind::kCommand);
      const dds_entity_t rr = dds_create_reader(parent, topics.result.get(), q.get(), nullptr);
      const dds_entity_t rp = dds_create_reader(parent, topics.reply.get(), q.get(), nullptr);
      if (rr < 0 || rp < 0) {
        out["reader_errors"][p] = dds_strretcode(-(rr < 0 ? rr : rp));
        continue;
      }
      readers[p] = {Entity(rr), Entity(rp)};
    }

    Entity publisher, w_request;
    if (request) {
      if (request_partition != "default") publisher = adcc::wire::CreatePublisher(participant, request_partition);
      const adcc::wire::Qos q = adcc::wire::MakeQos(QosKind::kCommand);
      const dds_entity_t w = dds_create_writer(request_partition != "default" ? publisher.get() : participant.get(),
                                               topics.request.get(), q.get(), nullptr);
      if (w < 0)
        out["request_writer_error"] = dds_strretcode(-w);
      else
        w_request = Entity(w);
    }

    const auto scene = adcc::SceneId::FromHex(scene_hex);
    adcc::CheckRequest req;
    req.scene = scene.value_or(adcc::SceneId{});
    req.paths = {{adcc::Config::Constant(1, 0.0), adcc::Config::Constant(1, 0.1)}};
    size_t servers = 0, written = 0;
    uint32_t request_matched = 0;
    std::map<std::string, size_t> results, replies;
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    uint64_t rid = 1;
    while (std::chrono::steady_clock::now() < until) {
      servers += TakeCount<adcc_wire_ServerStatus>(r_status);
      for (auto& [p, rw] : readers) {
        results[p] += TakeCount<adcc_wire_CheckResult>(rw.first);
        replies[p] += TakeCount<adcc_wire_SceneReply>(rw.second);
      }
      if (w_request) {
        dds_publication_matched_status_t st;
        if (dds_get_publication_matched_status(w_request.get(), &st) == DDS_RETCODE_OK)
          request_matched = std::max(request_matched, st.current_count);
        // A request every 200 ms: VOLATILE samples written before a match are lost.
        adcc::wire::RequestMessage m(client_id, rid++, "", req, 5.0, false);
        if (dds_write(w_request.get(), m.get()) == DDS_RETCODE_OK) ++written;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    out["server_status_samples"] = servers;
    out["results"] = results;
    out["replies"] = replies;
    out["requests_written"] = written;
    out["request_writer_matched"] = request_matched;
  } catch (const std::exception& e) {
    out["error"] = e.what();
  }
  // Stops Cyclone's threads now (also registered at exit: see DeleteAllDds) and flushes, so
  // that the JSON line is out before exit() runs any handler.
  adcc::wire::DeleteAllDds();
  std::printf("%s\n", out.dump().c_str());
  std::fflush(stdout);
  return 0;
}
