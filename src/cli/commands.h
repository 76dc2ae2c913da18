// Each subcommand registers itself on the app and runs when selected.
// Bad input throws InputError (exit 2); anything else is internal (exit 1).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace posebudget::cli {

// Returns the action to run if the subcommand was selected.
using CommandAction = std::function<int()>;

CommandAction AddMatchCommand(CLI::App& app);
CommandAction AddReportCommand(CLI::App& app);
CommandAction AddRunCommand(CLI::App& app);
CommandAction AddValidateCommand(CLI::App& app);
CommandAction AddTrackerFitCommand(CLI::App& app);

}  // namespace posebudget::cli
