// Running a study to a stated precision (JCGM 101 §7.9, adaptive Monte
// Carlo): samples are simulated in blocks, and after each block the merged,
// exact statistics decide whether every target's expanded uncertainty (the
// half-width of its confidence interval) is within its tolerance. Blocks
// are fixed by sample index and the decision uses only merged statistics,
// so the stopping point and every report are the same for any thread count.
//
// The same record gives convergence.csv: the running estimate and u of
// every target (of the headline figures when no target is set) at each
// block boundary.
//
// A study made of several runs (budget, layouts, sweep) goes to a precision
// in rounds instead (PrecisionRounds): the whole study is run at a sample
// count, its targets evaluated, and, when one is not met, run again at a
// larger count predicted from the targets' half-widths (they shrink as
// 1 / sqrt(n)). Every round uses the same first samples (common random
// numbers by sample index), so the final reports are exactly those of a
// fixed run of the final count, for any thread count.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "io/json_writer.h"
#include "simulation/figure_uncertainty.h"
#include "simulation/monte_carlo.h"
#include "study/config/precision_settings.h"

namespace posebudget {

// The target's figure from a run's statistics, with its uncertainty.
Estimate EvaluateTarget(const RunStatistics& statistics, const PrecisionTarget& target,
                        double confidence);

// A target's figure in a study of several runs: the estimate with the
// widest interval among those the target covers, and what it is of
// ("layout edges_only", "group tracker").
struct TargetFigure {
  Estimate estimate;
  std::string item;
};
// The widest of `figures` (by half-width; one without an interval is the
// widest of all, since it cannot meet any tolerance).
TargetFigure WidestInterval(const std::vector<TargetFigure>& figures);

// The record behind convergence.csv and the manifest's "precision" entry:
// each figure's estimate at each block or round boundary, and whether its
// target is met.
class PrecisionRecord {
 public:
  PrecisionRecord(const PrecisionSettings& settings, std::vector<PrecisionTarget> figures);
  // Records every figure at `samples`; returns whether all met their tolerance.
  bool Record(std::int64_t samples, const std::vector<TargetFigure>& figures);

  bool adaptive() const { return settings_.enabled(); }
  const std::vector<PrecisionTarget>& figures() const { return figures_; }
  const PrecisionSettings& settings() const { return settings_; }
  std::int64_t samples_done() const { return samples_done_; }
  bool all_met() const;
  std::vector<std::string> UnmetTargets() const;
  // The last recorded half-width of each figure (empty: none).
  std::vector<std::optional<double>> LastHalfWidths() const;

  // `full_precision`: every digit (statistics.full_precision); else each
  // estimate to the digits its u justifies.
  void WriteConvergenceCsv(std::ostream& out, bool full_precision) const;
  // The manifest's "precision" object (JSON text); `schedule` writes the
  // fields that say how the samples were taken (blocks or rounds).
  std::string ManifestJson(const std::function<void(JsonWriter&)>& schedule) const;
  // A line for the terminal (empty for a fixed run).
  std::string Summary() const;

 private:
  struct Row {
    std::int64_t samples;
    std::size_t figure;
    TargetFigure value;
  };
  PrecisionSettings settings_;
  std::vector<PrecisionTarget> figures_;  // the targets, or the headline figures
  std::int64_t samples_done_ = 0;
  std::vector<bool> met_;
  std::vector<Row> rows_;
};

// Drives one run: its block schedule and the record of each block boundary.
class PrecisionRun {
 public:
  // `samples`: the study's samples (the fixed run, or the first chunk of a
  // run to precision: blocks of ceil(samples / 32)).
  PrecisionRun(const PrecisionSettings& settings, std::int64_t samples, double confidence);

  // The schedule: 32 equal blocks of a fixed run, or blocks of
  // ceil(samples / 32) until the targets are met (checked from the 32nd
  // block on) or max_samples is reached.
  BlockSchedule Schedule();
  // Call after each block with the run's total (see RunStatisticsInBlocks).
  void AfterBlock(const RunStatistics& total, std::int64_t end);

  bool adaptive() const { return record_.adaptive(); }
  std::int64_t block_size() const { return block_size_; }
  std::int64_t samples_limit() const;
  const PrecisionRecord& record() const { return record_; }
  // The manifest's "precision" object (JSON text).
  std::string ManifestJson() const;

 private:
  PrecisionRecord record_;
  std::int64_t samples_;
  std::int64_t block_size_;
  double confidence_;
  int blocks_ = 0;
  bool stop_ = false;
};

// Drives a study of several runs to a precision, round by round (see the
// head of this file). Without targets it is a single round whose figures
// (`headline`) convergence.csv records.
class PrecisionRounds {
 public:
  PrecisionRounds(const PrecisionSettings& settings, std::vector<PrecisionTarget> headline,
                  std::int64_t samples);
  // The sample count of the first round: study.samples.
  std::int64_t first() const { return samples_; }
  // Records the round run at `samples`; returns the next round's sample
  // count, or 0 when the study is done (targets met, max_samples reached,
  // or a fixed run).
  std::int64_t AfterRound(std::int64_t samples, const std::vector<TargetFigure>& figures);
  const PrecisionRecord& record() const { return record_; }
  std::string ManifestJson() const;

 private:
  PrecisionRecord record_;
  std::int64_t samples_;
  std::vector<std::int64_t> rounds_;  // the sample count of each round run
};

}  // namespace posebudget
