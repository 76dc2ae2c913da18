// posebudget: the command-line front end. The work is in posebudget_core;
// this file only dispatches and maps failures to exit statuses:
// 0 success, 2 bad input (before any work), 1 internal error.
#include <CLI/CLI.hpp>
#include <iostream>
#include <vector>

#include "cli/commands.h"
#include "io/input_error.h"

int main(int argc, char** argv) {
  using namespace posebudget;
  CLI::App app{"posebudget: Monte Carlo error budget for laser-tracker-guided robotic drilling"};
  app.require_subcommand(1);
  std::vector<cli::CommandAction> actions;
  actions.push_back(cli::AddRunCommand(app));
  actions.push_back(cli::AddValidateCommand(app));
  actions.push_back(cli::AddMatchCommand(app));
  actions.push_back(cli::AddReportCommand(app));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  try {
    for (const cli::CommandAction& action : actions) {
      const int status = action();
      if (status >= 0) return status;
    }
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return 1;
  }
  return 1;
}
