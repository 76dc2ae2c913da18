// The progress line on stderr: how far the study is, rate and ETA.
// - On a terminal it is redrawn in place about four times a second.
// - Otherwise (logs, CI) a long run prints a line every kLogInterval_s,
//   so that short runs stay silent; --progress prints a start line at once
//   and a line every second, terminal or not.
// - --quiet silences it.
// It counts the samples the user asked for: a study made of several runs
// (a budget, layouts, a sweep) shows the runs and the share of all work.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace posebudget::cli {

class ProgressLine {
 public:
  enum class Mode { kOff, kTerminal, kLog };
  static constexpr double kLogInterval_s = 5.0;
  static constexpr double kForcedInterval_s = 1.0;
  static constexpr double kTerminalInterval_s = 0.25;

  // `samples`: the study's samples (per run).
  ProgressLine(std::int64_t samples, bool quiet, bool forced);
  // Prints the start line (forced mode only).
  void Start(const std::string& what);
  // `done` and `total`: sample-runs so far and in all (the total of a sweep
  // shrinks when its bisection needs fewer runs than budgeted).
  void Update(std::int64_t done, std::int64_t total);
  // A phase that is not sampling (a search, a bootstrap): `what` in place
  // of the sample count, at the same pace as Update (a terminal: at most
  // kTerminalInterval_s apart); the first line of a new phase (the words
  // before its first ':') at once on a terminal and with --progress.
  void Phase(const std::string& what);
  // Clears a terminal line (call before printing anything else).
  void Finish();
  bool active() const { return mode_ != Mode::kOff; }

 private:
  std::string Text(std::int64_t done, std::int64_t total, double elapsed_s) const;
  // Prints `text` as the line now, if the mode's interval has passed (the
  // terminal's is shorter).
  void Print(const std::string& text, bool throttle_terminal);

  std::int64_t samples_;
  Mode mode_;
  double interval_s_;
  std::chrono::steady_clock::time_point start_;
  bool forced_ = false;
  double last_print_s_ = 0.0;
  bool drawn_ = false;
  std::string phase_;  // of the last Phase call
};

// "1 thread", "2 threads".
std::string Count(std::int64_t n, const std::string& singular, const std::string& plural);

}  // namespace posebudget::cli
