// What the subcommand groups of the adcc CLI share: scene arguments, loading, JSON, and the
// registration pattern (each group adds its subcommands and sets the one to run).
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <functional>
#include <string>

#include "adcc/client/client.h"
#include "adcc/scene/compiled_scene.h"
#include "adcc/scene/load_options.h"

namespace adcc::cli {

using nlohmann::json;

/// The subcommand chosen on the command line; returns the exit status.
using Command = std::function<int()>;

struct SceneArgs {
  std::string scene;
  std::string srdf;
  // The library knows no shared folder: the CLI's default is $ADCC_SHARED_MODELS, else the one
  // baked into this executable.
  std::string models_dir;
  bool json = false;
  // A MoveIt problem instead of --scene (docs/moveit.md): --robot URDF --srdf SRDF
  // [--planning-scene YAML] [--request YAML] [--group NAME]. After parsing, `scene` names an adcc
  // scene file that says the same (scene-format.md's `moveit:`), so every command, in process or
  // through adccd, loads it the one way; `srdf` is then empty and `moveit_srdf` keeps it.
  std::string robot, planning_scene, request, group, moveit_srdf;
  bool scene_optional = false;  ///< a command that can do without --scene (adcc plan --query)
};

/// --scene, --srdf, --models-dir, --json and the MoveIt options; checks them once parsed.
void AddSceneOptions(CLI::App* cmd, SceneArgs& a);

/// Loader warnings go to stderr; ROS_PACKAGE_PATH is searched after a URDF's own folders.
LoadOptions Options(const SceneArgs& a);
/// A compiled scene file (*.adccs) loads as it is; anything else is compiled.
CompiledScene Load(const SceneArgs& a);

/// Exit statuses (docs/cli.md).
inline constexpr int kExitOk = 0;
inline constexpr int kExitError = 1;       ///< the service or the system failed
inline constexpr int kExitInputError = 2;  ///< bad input: file, field, argument

/// Where the daemons are, for commands that talk to them.
struct ServiceArgs {
  wire::DomainSettings dds;
  double connect_timeout = 10;  ///< seconds
  std::string security_dir;     ///< DDS Security on, with the files of scripts/make-test-pki.sh
  std::string identity;         ///< with security_dir: this client's identity
  size_t servers = 1;           ///< live servers to wait for (within connect_timeout)
};
/// --domain, --interface, --peer, --multicast, --lease, --connect-timeout, --servers,
/// --security-dir, --identity.
void AddServiceOptions(CLI::App* cmd, ServiceArgs& a);
ClientOptions ClientOptionsOf(const ServiceArgs& a);
/// Waits, within a.connect_timeout of `since`, until a.servers servers are live (the client's
/// constructor waits for one); throws ClientError(kUnavailable) naming how many answered.
/// With replicas that start together, a batch is then spread over all of them, not only
/// over the first one discovered.
void WaitForServers(const Client& client, const ServiceArgs& a, std::chrono::steady_clock::time_point since);

void RegisterSceneCommands(CLI::App& app, Command& selected);    // scene_commands.cc
void RegisterCheckCommands(CLI::App& app, Command& selected);    // check_commands.cc
void RegisterServiceCommands(CLI::App& app, Command& selected);  // service_commands.cc
void RegisterPlanCommands(CLI::App& app, Command& selected);     // plan_commands.cc

}  // namespace adcc::cli
