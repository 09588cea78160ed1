// adcc status (what the daemons in a DDS domain say about themselves) and
// adcc scenes list|remove (the compiled scenes in this host's shared memory).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <thread>

#include "adcc/client/client.h"
#include "adcc/base/errors.h"
#include "adcc/server/scene_store.h"
#include "cli_common.h"

namespace adcc::cli {
namespace {

struct StatusArgs {
  ServiceArgs service;
  bool json = false;
};

// Current when asked: a server's first status sample can be its durable last one, written
// any time before (it once showed a finished batch still queued), so each server's status is
// taken only from a later sample, written after this client joined. A server publishes within
// 20 ms of a change and at least every second; one that does not within kRenewal is printed
// with its age and marked stale.
int Status(const StatusArgs& a) {
  using std::chrono::steady_clock;
  constexpr auto kDiscovery = std::chrono::milliseconds(300);  // for servers beyond the first
  constexpr auto kRenewal = std::chrono::milliseconds(2500);
  const auto asked = steady_clock::now();
  Client client(ClientOptionsOf(a.service));
  WaitForServers(client, a.service, asked);
  const auto joined = steady_clock::now();
  std::vector<ServerInfo> all;
  for (;;) {
    all = client.Servers();
    const bool current =
        std::all_of(all.begin(), all.end(), [](const ServerInfo& s) { return !s.alive || s.updates >= 2; });
    const auto now = steady_clock::now();
    if ((current && now - joined >= kDiscovery) || now - joined >= kRenewal) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const auto now = std::chrono::system_clock::now();
  json servers = json::array();
  for (const ServerInfo& s : all) {
    const double age_s = std::max(0.0, std::chrono::duration<double>(now - s.published).count());
    json scenes = json::array();
    for (const SceneId& id : s.scenes) scenes.push_back(id.hex());
    servers.push_back({{"server_id", s.id},
                       {"host", s.host},
                       {"pid", s.pid},
                       {"protocol_version", s.protocol_version},
                       {"workers", s.workers},
                       {"queued_paths", s.queued_paths},
                       {"running_paths", s.running_paths},
                       {"requests_in_flight", s.requests_in_flight},
                       {"max_queued_paths", s.max_queued_paths},
                       {"max_paths_per_request", s.max_paths_per_request},
                       {"requests_done", s.requests_done},
                       {"paths_done", s.paths_done},
                       {"cache_bytes", s.cache_bytes},
                       {"cache_budget", s.cache_budget},
                       {"cache_hit_rate", s.cache_hit_rate},
                       {"scene_bytes", s.scene_bytes},
                       {"scenes", scenes},
                       {"uptime_s", s.uptime_s},
                       {"status_age_s", age_s},               // by the server's clock
                       {"status_current", s.updates >= 2}});  // written after this command began
  }
  if (a.json) {
    std::cout << json{{"domain", a.service.dds.domain}, {"servers", servers}}.dump() << "\n";
    return kExitOk;
  }
  for (const auto& s : servers)
    std::printf(
        "server %s (host %s, pid %d, protocol %d): %u workers, %u queued / %u running paths, %u requests in "
        "flight, %llu done; cache %.1f / %.0f MiB, hit rate %.2f; %zu scenes (%.1f MiB); up %.0f s; status %s%.1f s "
        "old\n",
        s["server_id"].get<std::string>().c_str(), s["host"].get<std::string>().c_str(), s["pid"].get<int>(),
        s["protocol_version"].get<int>(), s["workers"].get<unsigned>(), s["queued_paths"].get<unsigned>(),
        s["running_paths"].get<unsigned>(), s["requests_in_flight"].get<unsigned>(),
        static_cast<unsigned long long>(s["requests_done"].get<uint64_t>()), s["cache_bytes"].get<double>() / (1 << 20),
        s["cache_budget"].get<double>() / (1 << 20), s["cache_hit_rate"].get<double>(), s["scenes"].size(),
        s["scene_bytes"].get<double>() / (1 << 20), s["uptime_s"].get<double>(),
        s["status_current"].get<bool>() ? "" : "NOT RENEWED, ", s["status_age_s"].get<double>());
  return kExitOk;
}

struct ScenesArgs {
  std::string prefix = "adcc";
  std::string id;
  bool json = false;
};

int ScenesList(const ScenesArgs& a) {
  json out = json::array();
  for (const auto& s : server::SceneStore::ListSegments(a.prefix)) {
    json j = {{"segment", s.name}, {"bytes", s.bytes}, {"valid", s.valid}};
    if (s.valid) {
      j["scene_id"] = s.id.hex();
      j["name"] = s.scene_name;
    } else {
      j["problem"] = s.problem;
    }
    out.push_back(j);
  }
  if (a.json) {
    std::cout << json{{"prefix", a.prefix}, {"segments", out}}.dump(-1, ' ', false, json::error_handler_t::replace)
              << "\n";
    return kExitOk;
  }
  if (out.empty()) std::printf("no scene segments with prefix '%s' in /dev/shm\n", a.prefix.c_str());
  for (const auto& j : out)
    std::printf("%-80s %10llu bytes  %s\n", j["segment"].get<std::string>().c_str(),
                static_cast<unsigned long long>(j["bytes"].get<uint64_t>()),
                j["valid"].get<bool>() ? j["name"].get<std::string>().c_str()
                                       : ("INVALID: " + j["problem"].get<std::string>()).c_str());
  return kExitOk;
}

int ScenesRemove(const ScenesArgs& a) {
  const auto id = SceneId::FromHex(a.id);
  if (!id) throw InputError("adcc scenes remove", "scene id", "'" + a.id + "' is not 64 hex digits");
  const bool removed = server::SceneStore::RemoveSegment(a.prefix, *id);
  if (a.json) {
    std::cout << json{{"scene_id", a.id}, {"removed", removed}}.dump() << "\n";
  } else {
    std::printf("%s %s\n", removed ? "removed" : "no segment for",
                server::SceneStore::SegmentName(a.prefix, *id).c_str());
  }
  return removed ? kExitOk : kExitInputError;
}

}  // namespace

void RegisterServiceCommands(CLI::App& app, Command& selected) {
  static StatusArgs status;
  static ScenesArgs list, remove;
  CLI::App* st = app.add_subcommand("status", "what the adccd daemons in a DDS domain report");
  status.service.connect_timeout = 5;
  AddServiceOptions(st, status.service);
  st->add_flag("--json", status.json, "print one JSON document");
  st->callback([&selected] { selected = [] { return Status(status); }; });

  CLI::App* scenes = app.add_subcommand("scenes", "compiled scenes held in this host's shared memory");
  scenes->require_subcommand(1);
  CLI::App* ls = scenes->add_subcommand("list", "list the segments, validated");
  ls->add_option("--prefix", list.prefix, "segment prefix (adccd --shm-prefix)")->capture_default_str();
  ls->add_flag("--json", list.json, "print one JSON document");
  ls->callback([&selected] { selected = [] { return ScenesList(list); }; });
  CLI::App* rm = scenes->add_subcommand("remove", "unlink one segment (daemons keep their mapping until they exit)");
  rm->add_option("scene_id", remove.id, "the scene id (64 hex digits)")->required();
  rm->add_option("--prefix", remove.prefix, "segment prefix (adccd --shm-prefix)")->capture_default_str();
  rm->add_flag("--json", remove.json, "print one JSON document");
  rm->callback([&selected] { selected = [] { return ScenesRemove(remove); }; });
}

}  // namespace adcc::cli
