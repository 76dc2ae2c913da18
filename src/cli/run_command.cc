// posebudget run / validate: the main job.
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "cli/interrupt.h"
#include "cli/progress.h"
#include "io/input_error.h"
#include "study/study_runner.h"

namespace posebudget::cli {
namespace {

struct RunArguments {
  std::string study_file;
  std::int64_t samples = 0;
  std::int64_t seed = -1;
  int threads = 0;
  std::string out;
  bool quiet = false;
  bool no_html = false;
};

void PrintWarnings(const Study& study) {
  for (const std::string& warning : study.warnings) std::cerr << "warning: " << warning << "\n";
}

}  // namespace

CommandAction AddRunCommand(CLI::App& app) {
  auto args = std::make_shared<RunArguments>();
  CLI::App* command = app.add_subcommand(
      "run",
      "Run a study: sample every error source, re-run the full calibration chain and the "
      "closed-loop compensation of every drill hole per sample, and write CSV reports "
      "(default folder reports/<study name>/).");
  command->add_option("study", args->study_file, "Study file (YAML)")->required();
  command->add_option("--samples", args->samples, "Override study.samples")
      ->check(CLI::PositiveNumber);
  command->add_option("--seed", args->seed, "Override study.seed")->check(CLI::NonNegativeNumber);
  command->add_option("--threads", args->threads, "Threads (default: all cores)")
      ->check(CLI::PositiveNumber);
  command->add_option("--out", args->out, "Report folder (default reports/<study name>/)");
  command->add_flag("--quiet", args->quiet, "No progress line and no summary");
  command->add_flag("--no-html", args->no_html,
                    "Do not write report.html (the HTML report) beside the CSVs");
  return [command, args]() -> int {
    if (!command->parsed()) return -1;
    Study study = LoadStudy(args->study_file);
    if (args->samples > 0) OverrideSamples(&study, args->samples);
    if (args->seed >= 0) OverrideSeed(&study, static_cast<std::uint64_t>(args->seed));
    PrintWarnings(study);

    InstallInterruptHandlers();
    ProgressLine progress(TotalSamples(study), args->quiet);
    StudyRunOptions options;
    options.output_directory = args->out;
    options.threads = args->threads;
    options.write_html = !args->no_html;
    options.interrupt = &InterruptRequested();
    if (progress.active()) {
      options.progress = [&progress](std::int64_t done, std::int64_t) { progress.Update(done); };
    }
    const StudyOutcome outcome = RunStudy(study, options);
    progress.Finish();
    if (outcome.interrupted) {
      std::cerr << "interrupted after " << outcome.samples_done << " of " << outcome.samples_total
                << " samples: no reports were written\n";
      return 128 + (InterruptSignal() ? InterruptSignal() : 2);
    }
    if (!args->quiet) std::cout << outcome.summary;
    std::cout << "reports in " << outcome.directory << "/:";
    for (const std::string& report : outcome.reports) std::cout << " " << report;
    std::cout << "\n";
    return 0;
  };
}

CommandAction AddValidateCommand(CLI::App& app) {
  auto file = std::make_shared<std::string>();
  CLI::App* command = app.add_subcommand(
      "validate", "Check a study and every piece it names, without running anything.");
  command->add_option("study", *file, "Study file (YAML)")->required();
  return [command, file]() -> int {
    if (!command->parsed()) return -1;
    const Study study = LoadStudy(*file);
    PrintWarnings(study);
    int sources_on = 0;
    std::string names;
    for (int i = 0; i < kErrorSourceCount; ++i) {
      if (!study.sources[i]) continue;
      ++sources_on;
      names += std::string(names.empty() ? "" : ", ") + ErrorSourceName(ErrorSourceAt(i));
    }
    std::cout << *file << ": valid " << StudyTypeName(study.type) << " study '" << study.name
              << "': " << study.samples << " samples, " << study.cell.workpiece.drill_holes.size()
              << " drill holes, " << study.cell.workpiece.reference_holes.size()
              << " reference holes, " << study.cell.stations.size() << " tracker station(s); "
              << sources_on << " error sources on" << (names.empty() ? "" : ": " + names) << "\n";
    return 0;
  };
}

}  // namespace posebudget::cli
