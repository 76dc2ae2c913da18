// posebudget report: (re)builds report.html from a report folder's CSVs and
// manifest, e.g. for a run made with --no-html or by an older posebudget.
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "report/report_page.h"

namespace posebudget::cli {

CommandAction AddReportCommand(CLI::App& app) {
  auto directory = std::make_shared<std::string>();
  CLI::App* command = app.add_subcommand(
      "report",
      "Write REPORT_DIR/report.html, the self-contained HTML report (charts, offline), from the "
      "folder's CSVs and manifest.json.");
  command->add_option("REPORT_DIR", *directory, "A report folder written by posebudget run")
      ->required();
  return [command, directory]() -> int {
    if (!command->parsed()) return -1;
    std::cout << WriteReportHtml(*directory) << "\n";
    return 0;
  };
}

}  // namespace posebudget::cli
