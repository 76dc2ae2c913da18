// posebudget run / validate: the main job.
#include <omp.h>

#include <algorithm>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include "cli/commands.h"
#include "cli/interrupt.h"
#include "cli/progress.h"
#include "io/input_error.h"
#include "study/run/memory_estimate.h"
#include "study/study_runner.h"

namespace posebudget::cli {
namespace {

struct RunArguments {
  std::string study_file;
  std::optional<std::string> samples;
  std::optional<std::string> seed;
  int threads = 0;
  std::string out;
  bool quiet = false;
  bool progress = false;
  bool no_html = false;
  bool strict = false;
  std::string memory_limit;
};

// The study's validation warnings on stderr; under --strict they are
// errors: the same text, exit 2 before any work. Returns the exit status,
// or -1 to go on.
int ReportWarnings(const Study& study, bool strict) {
  for (const StudyWarning& warning : study.warnings) {
    std::cerr << warning.Text(strict ? "error" : "warning") << "\n";
  }
  if (!strict || study.warnings.empty()) return -1;
  std::cerr << "error: " << study.warnings.size()
            << (study.warnings.size() == 1 ? " warning" : " warnings")
            << " with --strict: nothing was run\n";
  return 2;
}

// Loads the study; a long check of its variants (thousands of scenarios)
// shows how far it is on the progress line, which is cleared after.
Study LoadStudyShowingChecks(const std::string& file, const StudyOverrides& overrides, bool quiet,
                             bool forced) {
  ProgressLine line(0, quiet, forced);
  Study study = LoadStudy(file, overrides, [&line](const std::string& what) { line.Phase(what); });
  line.Finish();
  return study;
}

const char* const kStrictHelp =
    "Treat validation warnings (values outside the typical range of real cells, drill holes "
    "the nominal cell cannot reach) as errors: exit 2 before any work";

int MaxThreads() {
  // Each thread holds a simulator workspace and its own histograms (a few
  // MB): more threads than 4x the hardware's only cost memory.
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(8, 4 * hardware);
}

void AddMemoryLimitOption(CLI::App* command, std::string* limit) {
  command->add_option("--memory-limit", *limit,
                      "Refuse (exit 2) a study whose estimated memory exceeds this size: bytes "
                      "or with a unit k, M, G, T (powers of 1024), e.g. 8G (default: the "
                      "machine's available memory, MemAvailable of /proc/meminfo)");
}

// The study's memory estimate against the limit, before any work: exit 2
// (InputError) when it does not fit. Returns the estimate and the limit's
// words for `validate`.
std::string CheckStudyMemory(const Study& study, int threads, const std::string& limit_text) {
  const MemoryEstimate estimate = EstimateStudyMemory(study, threads);
  const std::uint64_t limit =
      limit_text.empty() ? AvailableMemoryBytes() : ParseByteSize(limit_text, "--memory-limit");
  const std::string source = limit_text.empty()
                                 ? (limit == 0 ? "no limit: MemAvailable unreadable"
                                               : "the machine's available memory, MemAvailable")
                                 : "--memory-limit";
  CheckMemoryLimit(estimate, limit, source);
  return "memory: estimated " + FormatBytes(estimate.bytes) + " with " +
         Count(threads, "thread", "threads") + ", most from " + estimate.key + " (" +
         FormatBytes(estimate.key_bytes) + "); limit " +
         (limit == 0 ? std::string("none") : FormatBytes(limit)) + " (" + source + ")";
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
  command->add_option("--samples", args->samples,
                      "Override study.samples (validated like the file's value)");
  command->add_option("--seed", args->seed, "Override study.seed (0 to 2^64 - 1)");
  const int max_threads = MaxThreads();
  command
      ->add_option("--threads", args->threads,
                   "Threads (default: all cores; at most " + std::to_string(max_threads) +
                       ", 4x the hardware threads)")
      ->check(CLI::Range(1, max_threads));
  command->add_option("--out", args->out, "Report folder (default reports/<study name>/)");
  CLI::Option* quiet = command->add_flag("--quiet", args->quiet,
                                         "Print nothing on success (errors still go to stderr)");
  command
      ->add_flag("--progress", args->progress,
                 "A start line, then a progress line every second, even without a terminal")
      ->excludes(quiet);
  command->add_flag("--no-html", args->no_html,
                    "Do not write report.html (the HTML report) beside the CSVs");
  command->add_flag("--strict", args->strict, kStrictHelp);
  AddMemoryLimitOption(command, &args->memory_limit);
  return [command, args]() -> int {
    if (!command->parsed()) return -1;
    const Study study = LoadStudyShowingChecks(
        args->study_file, StudyOverrides{args->samples, args->seed}, args->quiet, args->progress);
    if (const int status = ReportWarnings(study, args->strict); status >= 0) return status;
    const int threads = args->threads > 0 ? args->threads : omp_get_max_threads();
    CheckStudyMemory(study, threads, args->memory_limit);

    InstallInterruptHandlers();
    ProgressLine progress(study.samples, args->quiet, args->progress);
    StudyRunOptions options;
    options.output_directory = args->out;
    options.threads = args->threads;
    options.write_html = !args->no_html;
    options.interrupt = &InterruptRequested();
    if (progress.active()) {
      options.progress = [&progress](std::int64_t done, std::int64_t total) {
        progress.Update(done, total);
      };
      options.phase = [&progress](const std::string& what) { progress.Phase(what); };
    }
    if (!args->quiet)
      for (const std::string& note : study.input_notes) std::cerr << note << "\n";
    progress.Start("running " + std::string(StudyTypeName(study.type)) + " study '" + study.name +
                   "': " + Count(study.samples, "sample", "samples") + ", " +
                   Count(threads, "thread", "threads"));
    const StudyOutcome outcome = RunStudy(study, options);
    progress.Finish();
    if (outcome.interrupted) {
      std::cerr << "interrupted after " << outcome.samples_done << " of " << outcome.samples_total
                << " samples: no reports were written\n";
      return 128 + (InterruptSignal() ? InterruptSignal() : 2);
    }
    for (const std::string& warning : outcome.warnings) std::cerr << "warning: " << warning << "\n";
    if (args->quiet) return 0;
    std::cout << outcome.summary;
    std::cout << "reports in " << outcome.directory << "/:";
    for (const std::string& report : outcome.reports) std::cout << " " << report;
    std::cout << "\n";
    return 0;
  };
}

CommandAction AddValidateCommand(CLI::App& app) {
  auto file = std::make_shared<std::string>();
  auto strict = std::make_shared<bool>(false);
  auto memory_limit = std::make_shared<std::string>();
  CLI::App* command = app.add_subcommand(
      "validate", "Check a study and every piece it names, without running anything.");
  command->add_option("study", *file, "Study file (YAML)")->required();
  command->add_flag("--strict", *strict, kStrictHelp);
  AddMemoryLimitOption(command, memory_limit.get());
  return [command, file, strict, memory_limit]() -> int {
    if (!command->parsed()) return -1;
    const Study study = LoadStudyShowingChecks(*file, {}, false, false);
    if (const int status = ReportWarnings(study, *strict); status >= 0) return status;
    const std::string memory = CheckStudyMemory(study, omp_get_max_threads(), *memory_limit);
    int sources_on = 0;
    std::string names;
    for (int i = 0; i < kErrorSourceCount; ++i) {
      if (!study.sources[i]) continue;
      ++sources_on;
      names += std::string(names.empty() ? "" : ", ") + ErrorSourceName(ErrorSourceAt(i));
    }
    std::cout << *file << ": valid " << StudyTypeName(study.type) << " study '" << study.name
              << "': " << Count(study.samples, "sample", "samples") << ", "
              << Count(static_cast<std::int64_t>(study.cell.workpiece.drill_holes.size()),
                       "drill hole", "drill holes")
              << ", "
              << Count(static_cast<std::int64_t>(study.cell.workpiece.reference_holes.size()),
                       "reference hole", "reference holes")
              << ", "
              << Count(static_cast<std::int64_t>(study.cell.stations.size()), "tracker station",
                       "tracker stations")
              << "; " << Count(sources_on, "error source", "error sources") << " on"
              << (names.empty() ? "" : ": " + names) << "\n"
              << memory << "\n";
    for (const std::string& note : study.input_notes) std::cout << note << "\n";
    return 0;
  };
}

}  // namespace posebudget::cli
