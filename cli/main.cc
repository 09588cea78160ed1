// adcc: the command-line front end of adcc.
//
//   adcc scene list|info|check|compile|export   scenes (scene_commands.cc)
//   adcc distance                               distance bounds at one configuration
//   adcc check                                  dynamic checks, in process (check_commands.cc)
//   adcc submit                                 the same batch through an adccd daemon
//   adcc status | adcc scenes list|remove       the service (service_commands.cc)
//   adcc plan                                   SBL / A-SBL, local or through adccd (plan_commands.cc)
//
// Every subcommand takes --json and then prints JSON (schemas: docs/cli.md). Errors go to
// stderr (or as {"error": ...} with --json) with a non-zero exit status.
#include <cstdio>
#include <iostream>

#include "adcc/base/errors.h"
#include "cli_common.h"

int main(int argc, char** argv) {
  using namespace adcc::cli;
  CLI::App app{"adcc: adaptive dynamic collision checking (Schwarzer, Saha, Latombe 2005)"};
  app.require_subcommand(1);
  bool any_json = false;
  for (int i = 1; i < argc; ++i) any_json |= std::string(argv[i]) == "--json";
  Command selected;
  RegisterSceneCommands(app, selected);
  RegisterCheckCommands(app, selected);
  RegisterServiceCommands(app, selected);
  RegisterPlanCommands(app, selected);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    return selected ? selected() : kExitOk;
  } catch (const adcc::InputError& e) {
    if (any_json)
      std::cout << json{{"error", e.what()}, {"source", e.source()}, {"element", e.element()}}.dump(
                       -1, ' ', false, json::error_handler_t::replace)
                << "\n";
    std::fprintf(stderr, "adcc: error: %s\n", e.what());
    return kExitInputError;
  } catch (const std::exception& e) {
    if (any_json) std::cout << json{{"error", e.what()}}.dump(-1, ' ', false, json::error_handler_t::replace) << "\n";
    std::fprintf(stderr, "adcc: error: %s\n", e.what());
    return kExitError;
  }
}
