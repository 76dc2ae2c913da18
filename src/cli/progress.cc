#include "cli/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace posebudget::cli {

std::string Count(std::int64_t n, const std::string& singular, const std::string& plural) {
  return std::to_string(n) + " " + (n == 1 ? singular : plural);
}

ProgressLine::ProgressLine(std::int64_t samples, bool quiet, bool forced)
    : samples_(samples),
      mode_(quiet                     ? Mode::kOff
            : ::isatty(STDERR_FILENO) ? Mode::kTerminal
                                      : Mode::kLog),
      interval_s_(forced ? kForcedInterval_s : kLogInterval_s),
      start_(std::chrono::steady_clock::now()),
      forced_(forced && !quiet) {}

void ProgressLine::Start(const std::string& what) {
  if (!forced_) return;
  std::fprintf(stderr, "%s\n", what.c_str());
  std::fflush(stderr);
}

std::string ProgressLine::Text(std::int64_t done, std::int64_t total, double elapsed_s) const {
  total = std::max<std::int64_t>(total, 1);
  done = std::clamp<std::int64_t>(done, 0, total);
  const double fraction = static_cast<double>(done) / static_cast<double>(total);
  const double rate = elapsed_s > 0 ? static_cast<double>(done) / elapsed_s : 0.0;
  const double eta_s = rate > 0 ? static_cast<double>(total - done) / rate : 0.0;
  char buffer[200];
  const std::int64_t runs = samples_ > 0 ? (total + samples_ - 1) / samples_ : 1;
  if (runs <= 1) {
    std::snprintf(
        buffer, sizeof buffer, "%lld / %lld samples (%3.0f %%), %.0f samples/s, ETA %.0f s",
        static_cast<long long>(done), static_cast<long long>(total), 100.0 * fraction, rate, eta_s);
  } else {
    std::snprintf(buffer, sizeof buffer,
                  "%3.0f %% of %lld runs x %lld samples, %.0f samples/s, ETA %.0f s",
                  100.0 * fraction, static_cast<long long>(runs), static_cast<long long>(samples_),
                  rate, eta_s);
  }
  return buffer;
}

void ProgressLine::Update(std::int64_t done, std::int64_t total) {
  if (mode_ == Mode::kOff) return;
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  Print(Text(done, total, elapsed_s), /*throttle_terminal=*/false);
}

void ProgressLine::Phase(const std::string& what) {
  if (mode_ == Mode::kOff) return;
  // A new phase (its words before the first ':') shows at once on a
  // terminal and with --progress, whatever the pace: a phase may call only
  // once before a long stretch of work.
  const std::string phase = what.substr(0, what.find(':'));
  if (phase != phase_ && (mode_ == Mode::kTerminal || forced_)) last_print_s_ = -1e9;
  phase_ = phase;
  Print(what, /*throttle_terminal=*/true);
}

void ProgressLine::Print(const std::string& text, bool throttle_terminal) {
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double interval_s =
      mode_ == Mode::kTerminal ? (throttle_terminal ? kTerminalInterval_s : 0.0) : interval_s_;
  if (interval_s > 0.0 && elapsed_s - last_print_s_ < interval_s) return;
  last_print_s_ = elapsed_s;
  if (mode_ == Mode::kTerminal) {
    std::fprintf(stderr, "\r%-76s", text.c_str());
    drawn_ = true;
  } else {
    std::fprintf(stderr, "%s\n", text.c_str());
  }
  std::fflush(stderr);
}

void ProgressLine::Finish() {
  if (mode_ == Mode::kTerminal && drawn_) {
    std::fprintf(stderr, "\r%*s\r", 78, "");
    std::fflush(stderr);
  }
  drawn_ = false;
}

}  // namespace posebudget::cli
