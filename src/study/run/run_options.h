// What a study run is given (report folder, threads, interrupt, progress)
// and what it gives back (the outcome the CLI prints): shared by the runner
// and every study type below it.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace posebudget {

struct StudyRunOptions {
  std::string output_directory;  // empty: reports/<study name>/
  int threads = 0;               // 0: all
  bool write_html = true;        // report.html beside the CSVs (run --no-html: false)
  const std::atomic<bool>* interrupt = nullptr;
  // Progress of the whole study in samples simulated (studies made of
  // several runs count all of them): (done, total).
  std::function<void(std::int64_t, std::int64_t)> progress;
  // A long phase that is not sampling (a layout search, a paired bootstrap)
  // says what it is doing, e.g. "layout search k = 4: start 2 of 6, 12000
  // evaluations"; called often (the receiver rate-limits its output).
  std::function<void(const std::string&)> phase;
};

struct StudyOutcome {
  bool interrupted = false;
  std::int64_t samples_done = 0;  // simulated samples, all runs together
  std::int64_t samples_total = 0;
  std::string directory;
  std::vector<std::string> reports;   // file names written
  std::vector<std::string> warnings;  // for stderr: e.g. values beyond the statistics' range
  std::string summary;                // a few lines for the terminal
};

}  // namespace posebudget
