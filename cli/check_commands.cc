// adcc check (in process) and adcc submit (the same batch through an adccd daemon): both read
// the same segment/path files and print the same JSON lines through one writer.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>

#include "adcc/checker/checker_pool.h"
#include "adcc/checker/segment_sampler.h"
#include "adcc/client/client.h"
#include "adcc/base/errors.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/scene_file.h"
#include "cli_common.h"

namespace adcc::cli {
namespace {

struct CheckArgs {
  SceneArgs scene;
  std::string segments_file, paths_file, method = "refined";
  size_t random = 0;
  uint64_t seed = 1;
  bool colliding = false, free = false;
  bool free_prefix = false;  // --free-prefix
  double epsilon = 1e-3, delta = 0.01, clearance = 0.0, max_seconds = 30.0;
  uint64_t max_bv_tests = 200'000'000;
  int threads = 1;
  // submit only
  ServiceArgs service;
  std::string server;
  double deadline = 0;
};

struct Item {
  std::vector<Config> waypoints;
  std::string error;
};

std::vector<double> ParseNumbers(const std::string& line, std::string& error) {
  std::vector<double> v;
  std::istringstream in(line);
  std::string tok;
  while (in >> tok) {
    char* end = nullptr;
    const double x = std::strtod(tok.c_str(), &end);
    if (end != tok.c_str() + tok.size()) {
      error = "'" + tok + "' is not a number";
      return {};
    }
    v.push_back(x);
  }
  return v;
}

std::string StripComment(std::string line) {
  const auto hash = line.find('#');
  if (hash != std::string::npos) line.resize(hash);
  return line;
}

std::vector<Item> ReadSegments(const std::string& file, size_t dof) {
  std::ifstream in(file);
  if (!in) throw InputError(file, "", "cannot open the segment file");
  std::vector<Item> items;
  std::string line;
  for (size_t lineno = 1; std::getline(in, line); ++lineno) {
    line = StripComment(line);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    Item it;
    const auto v = ParseNumbers(line, it.error);
    if (it.error.empty() && v.size() != 2 * dof)
      it.error = "expected " + std::to_string(2 * dof) + " numbers (q_a then q_b), got " + std::to_string(v.size());
    if (it.error.empty()) {
      it.waypoints.push_back(Eigen::Map<const VecX>(v.data(), dof));
      it.waypoints.push_back(Eigen::Map<const VecX>(v.data() + dof, dof));
    } else {
      it.error = file + ": line " + std::to_string(lineno) + ": " + it.error;
    }
    items.push_back(std::move(it));
  }
  return items;
}

std::vector<Item> ReadPaths(const std::string& file, size_t dof) {
  std::ifstream in(file);
  if (!in) throw InputError(file, "", "cannot open the path file");
  std::vector<Item> items;
  Item cur;
  bool open = false;
  std::string line;
  auto close = [&] {
    if (open) items.push_back(std::move(cur));
    cur = Item{};
    open = false;
  };
  for (size_t lineno = 1; std::getline(in, line); ++lineno) {
    const bool blank = line.find_first_not_of(" \t\r") == std::string::npos;
    line = StripComment(line);
    if (blank) {
      close();
      continue;
    }
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // a comment line
    open = true;
    if (!cur.error.empty()) continue;
    const auto v = ParseNumbers(line, cur.error);
    if (cur.error.empty() && v.size() != dof)
      cur.error = "expected " + std::to_string(dof) + " numbers per waypoint, got " + std::to_string(v.size());
    if (cur.error.empty())
      cur.waypoints.push_back(Eigen::Map<const VecX>(v.data(), dof));
    else
      cur.error = file + ": line " + std::to_string(lineno) + ": " + cur.error;
  }
  close();
  return items;
}

json ConfigJson(const Config& q) { return std::vector<double>(q.data(), q.data() + q.size()); }

/// One result as a JSON line (docs/cli.md); `objects` names the witness pair.
json ResultJson(const std::vector<std::string>& objects, size_t index, const CheckResult& r, bool path,
                bool with_prefix) {
  json j = {{"index", index}, {"verdict", VerdictName(r.verdict)}};
  if (!r.message.empty()) j["message"] = r.message;
  if (r.error != ErrorCode::kOk) j["error"] = ErrorCodeName(r.error);
  if (r.witness) {
    auto name = [&](uint32_t i) { return i < objects.size() ? objects[i] : "object " + std::to_string(i); };
    json w = {
        {"t", r.witness->t}, {"q", ConfigJson(r.witness->q)}, {"a", name(r.witness->a)}, {"b", name(r.witness->b)}};
    if (path) w["segment"] = r.witness->segment;
    j["witness"] = w;
  }
  // A colliding result's prefix is computed only when asked (--free-prefix).
  if (r.verdict == Verdict::kFree || (r.verdict == Verdict::kColliding && with_prefix))
    j["free_prefix"] = r.free_prefix;
  j["stats"] = {{"bv_tests", r.stats.bv_tests},
                {"tri_tests", r.stats.tri_tests},
                {"fk_configs", r.stats.fk_configs},
                {"distance_queries", r.stats.distance_queries},
                {"queue_pops", r.stats.queue_pops},
                {"cache_hits", r.stats.cache_hits},
                {"resumed_entries", r.stats.resumed_entries},
                {"time_ns", r.stats.time_ns}};
  return j;
}

std::vector<std::string> ObjectNames(const CompiledScene& scene) {
  std::vector<std::string> v;
  for (size_t i = 0; i < scene.objects().size(); ++i) v.emplace_back(scene.object_name(i));
  return v;
}

CheckOptions OptionsOf(const CheckArgs& a) {
  CheckOptions o;
  o.method = ParseCheckMethod(a.method).value_or(CheckMethod::kRefined);  // CLI::IsMember checked the name
  o.epsilon = a.epsilon;
  o.free_prefix = a.free_prefix;
  o.delta = a.delta;
  o.clearance = a.clearance;
  o.max_bv_tests = a.max_bv_tests;
  o.max_seconds = a.max_seconds;
  return o;
}

/// The batch: items read from the file (or sampled from `sample_scene` for --random).
std::vector<Item> ReadItems(const CheckArgs& a, size_t dof, const std::shared_ptr<const CompiledScene>& sample_scene) {
  if ((a.segments_file.empty() ? 0 : 1) + (a.paths_file.empty() ? 0 : 1) + (a.random ? 1 : 0) != 1)
    throw InputError("adcc check", "", "give exactly one of --segments FILE, --paths FILE, --random N");
  std::vector<Item> items;
  if (!a.segments_file.empty()) items = ReadSegments(a.segments_file, dof);
  if (!a.paths_file.empty()) items = ReadPaths(a.paths_file, dof);
  if (a.random) {
    SegmentSamplerOptions so;
    so.seed = a.seed;
    so.kind = a.colliding ? SegmentKind::kColliding : a.free ? SegmentKind::kFree : SegmentKind::kAny;
    for (auto& [qa, qb] : SampleSegments(DynamicChecker(sample_scene), a.random, so)) items.push_back({{qa, qb}, ""});
  }
  return items;
}

/// Merges the checked results back among the invalid lines, in file order.
std::vector<CheckResult> Merge(const std::vector<Item>& items, const std::vector<size_t>& where,
                               std::vector<CheckResult> results) {
  std::vector<CheckResult> all(items.size());
  for (size_t i = 0; i < items.size(); ++i)
    if (!items[i].error.empty()) {
      all[i].verdict = Verdict::kInvalid;
      all[i].error = ErrorCode::kInvalidArgument;
      all[i].free_prefix = 0.0;
      all[i].message = items[i].error;
    }
  for (size_t k = 0; k < results.size() && k < where.size(); ++k) all[where[k]] = std::move(results[k]);
  return all;
}

std::vector<std::vector<Config>> ValidPaths(const std::vector<Item>& items, std::vector<size_t>& where) {
  std::vector<std::vector<Config>> work;
  for (size_t i = 0; i < items.size(); ++i)
    if (items[i].error.empty()) {
      work.push_back(items[i].waypoints);
      where.push_back(i);
    }
  return work;
}

/// Prints every result (JSON lines or text) and, in text, a summary ending in `how`.
void Report(const std::vector<CheckResult>& all, const std::vector<std::string>& objects, bool as_json, bool paths,
            bool with_prefix, const std::string& method, double epsilon, const std::string& how) {
  size_t counts[4] = {0, 0, 0, 0};
  for (size_t i = 0; i < all.size(); ++i) {
    const auto& r = all[i];
    ++counts[static_cast<int>(r.verdict)];
    if (as_json) {
      std::cout << ResultJson(objects, i, r, paths, with_prefix).dump(-1, ' ', false, json::error_handler_t::replace) << "\n";
      continue;
    }
    std::printf("%4zu  %-9s", i, VerdictName(r.verdict));
    if (r.witness) {
      auto name = [&](uint32_t k) { return k < objects.size() ? objects[k] : "object " + std::to_string(k); };
      std::printf("  %s <-> %s at %st=%.6f", name(r.witness->a).c_str(), name(r.witness->b).c_str(),
                  paths ? ("segment " + std::to_string(r.witness->segment) + " ").c_str() : "", r.witness->t);
      if (with_prefix) std::printf(", free prefix %.4f", r.free_prefix);
    }
    if (!r.message.empty()) std::printf("  %s", r.message.c_str());
    std::printf("  [%llu BV, %llu tri, %llu FK, %.0f us]\n", static_cast<unsigned long long>(r.stats.bv_tests),
                static_cast<unsigned long long>(r.stats.tri_tests), static_cast<unsigned long long>(r.stats.fk_configs),
                r.stats.time_ns * 1e-3);
  }
  if (!as_json)
    std::printf("%zu %s: %zu free, %zu colliding, %zu undecided, %zu invalid (%s, epsilon %g, %s)\n", all.size(),
                paths ? "paths" : "segments", counts[0], counts[1], counts[2], counts[3], method.c_str(), epsilon,
                how.c_str());
}

int Check(const CheckArgs& a) {
  auto scene = std::make_shared<const CompiledScene>(Load(a.scene));
  const std::vector<Item> items = ReadItems(a, scene->dof(), scene);
  CheckerPool pool({.threads = a.threads, .cache = std::make_shared<QueueCache>()});
  std::vector<size_t> where;
  auto results = pool.Check(scene, CheckRequest{scene->id(), ValidPaths(items, where), OptionsOf(a)});
  Report(Merge(items, where, std::move(results)), ObjectNames(*scene), a.scene.json, !a.paths_file.empty(), a.free_prefix, a.method,
         a.epsilon, std::to_string(pool.threads()) + (pool.threads() == 1 ? " thread" : " threads"));
  return kExitOk;
}

int Submit(const CheckArgs& a) {
  const auto asked = std::chrono::steady_clock::now();
  Client client(ClientOptionsOf(a.service));
  WaitForServers(client, a.service, asked);
  // The scene goes up once (the server compiles a bundle once and remembers it).
  UploadOptions up;
  up.srdf = a.scene.srdf;
  up.load = Options(a.scene);
  up.server_id = a.server;
  const RemoteScene scene = client.UploadScene(a.scene.scene, up);
  std::shared_ptr<const CompiledScene> local;
  if (a.random) local = std::make_shared<const CompiledScene>(Load(a.scene));  // to sample from
  const std::vector<Item> items = ReadItems(a, scene.dof(), local);
  std::vector<size_t> where;
  CallOptions call;
  call.deadline = std::chrono::duration<double>(a.deadline);
  call.server_id = a.server;  // "" = spread over the live servers holding the scene (and fail over)
  const BatchResult r = client.Check(CheckRequest{scene.id, ValidPaths(items, where), OptionsOf(a)}, call);
  if (r.error != ErrorCode::kOk) {
    const std::string msg = std::string("server ") + (r.server_id.empty() ? "?" : r.server_id) + ": " +
                            ErrorCodeName(r.error) + ": " + r.message;
    if (r.error == ErrorCode::kInvalidArgument || r.error == ErrorCode::kTooLarge)
      throw InputError("adcc submit", "", msg);
    throw std::runtime_error(msg);
  }
  Report(Merge(items, where, r.paths), scene.object_names, a.scene.json, !a.paths_file.empty(), a.free_prefix, a.method, a.epsilon,
         "server " + r.server_id);
  return kExitOk;
}

void AddBatchOptions(CLI::App* cmd, CheckArgs& a) {
  AddSceneOptions(cmd, a.scene);
  cmd->add_option("--segments", a.segments_file, "file: one segment per line, q_a then q_b ('#' comments)");
  cmd->add_option("--paths", a.paths_file, "file: one waypoint per line, paths separated by blank lines");
  cmd->add_option("--random", a.random, "check N random segments");
  cmd->add_option("--seed", a.seed, "seed for --random");
  cmd->add_flag("--colliding", a.colliding, "with --random: only colliding segments");
  cmd->add_flag("--free", a.free, "with --random: only collision-free segments");
  cmd->add_flag("--free-prefix", a.free_prefix,
                "also certify the collision-free stretch before each collision (free_prefix; costs more)");
  cmd->add_option("--method", a.method, "refined (default), adaptive, fixed")
      ->check(CLI::IsMember(CheckMethodNames()));
  cmd->add_option("--epsilon", a.epsilon, "clearance threshold epsilon (workspace units, default 1e-3)");
  cmd->add_option("--delta", a.delta, "fixed-resolution step in c-space (default 0.01)");
  cmd->add_option("--clearance", a.clearance, "certify this minimum clearance mu (default 0)");
  cmd->add_option("--max-bv-tests", a.max_bv_tests, "work budget per segment/path (0 = none)");
  cmd->add_option("--max-seconds", a.max_seconds, "time budget per segment/path (0 = none)");
}

}  // namespace

void AddServiceOptions(CLI::App* cmd, ServiceArgs& a) {
  cmd->add_option("--domain", a.dds.domain, "DDS domain id of the daemons")->capture_default_str();
  cmd->add_option("--interface", a.dds.interface, "network interface (address or name) DDS uses")
      ->capture_default_str();
  cmd->add_option("--peer", a.dds.peers, "unicast discovery peer (repeatable; default: the interface)");
  cmd->add_flag("--multicast", a.dds.multicast, "allow multicast discovery (LAN)");
  cmd->add_option("--lease", a.dds.lease_s, "DDS lease in seconds: how soon a dead peer is noticed")
      ->capture_default_str();
  cmd->add_option("--connect-timeout", a.connect_timeout, "seconds to wait for a server")->capture_default_str();
  cmd->add_option("--servers", a.servers, "wait (within --connect-timeout) until this many servers are live")
      ->capture_default_str()
      ->check(CLI::Range(size_t{1}, size_t{1000}));
  cmd->add_option("--security-dir", a.security_dir,
                  "DDS Security on, with the files scripts/make-test-pki.sh writes in this directory");
  cmd->add_option("--identity", a.identity, "with --security-dir: this client's identity (e.g. client_a)");
}

ClientOptions ClientOptionsOf(const ServiceArgs& a) {
  ClientOptions o;
  o.dds = a.dds;
  if (!a.security_dir.empty() || !a.identity.empty())
    o.dds.security = wire::SecurityFromDir(a.security_dir, a.identity);
  o.connect_timeout = std::chrono::milliseconds(static_cast<int64_t>(a.connect_timeout * 1000));
  return o;
}

void WaitForServers(const Client& client, const ServiceArgs& a, std::chrono::steady_clock::time_point since) {
  const auto until = since + std::chrono::milliseconds(static_cast<int64_t>(a.connect_timeout * 1000));
  for (;;) {
    const auto all = client.Servers();
    const size_t live = std::count_if(all.begin(), all.end(), [](const ServerInfo& s) { return s.alive; });
    if (live >= a.servers) return;
    if (std::chrono::steady_clock::now() >= until)
      throw ClientError(ErrorCode::kUnavailable, std::to_string(live) + " of the " + std::to_string(a.servers) +
                                                     " servers asked for (--servers) answered on DDS domain " +
                                                     std::to_string(a.dds.domain) + " within " +
                                                     std::to_string(a.connect_timeout) + " s");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

void RegisterCheckCommands(CLI::App& app, Command& selected) {
  static CheckArgs check, submit;
  CLI::App* chk = app.add_subcommand("check", "dynamic check of segments or paths: free along their whole length?");
  AddBatchOptions(chk, check);
  chk->add_option("--threads", check.threads, "worker threads (default 1; 0 = all cores)");
  chk->callback([&selected] { selected = [] { return Check(check); }; });

  CLI::App* sub = app.add_subcommand("submit", "the same batch as `adcc check`, checked by an adccd daemon");
  AddBatchOptions(sub, submit);
  AddServiceOptions(sub, submit.service);
  sub->add_option("--server", submit.server, "a specific server id (default: the least loaded)");
  sub->add_option("--deadline", submit.deadline, "seconds; past it the rest is undecided (default: none)");
  sub->callback([&selected] { selected = [] { return Submit(submit); }; });
}

}  // namespace adcc::cli
