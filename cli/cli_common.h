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
};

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
};
/// --domain, --interface, --peer, --multicast, --lease, --connect-timeout, --security-dir, --identity.
void AddServiceOptions(CLI::App* cmd, ServiceArgs& a);
ClientOptions ClientOptionsOf(const ServiceArgs& a);

void RegisterSceneCommands(CLI::App& app, Command& selected);    // scene_commands.cc
void RegisterCheckCommands(CLI::App& app, Command& selected);    // check_commands.cc
void RegisterServiceCommands(CLI::App& app, Command& selected);  // service_commands.cc
void RegisterPlanCommands(CLI::App& app, Command& selected);     // plan_commands.cc

}  // namespace adcc::cli
