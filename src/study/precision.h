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
#pragma once

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "io/config_tree.h"
#include "simulation/figure_uncertainty.h"
#include "simulation/monte_carlo.h"

namespace posebudget {

// A figure to make precise: `statistic` (mean, p50, p95, p99, p9973,
// conformance_pct) of a panel metric at a stage, or the all-limits
// conformance (`metric` empty: "holes").
struct PrecisionTarget {
  std::optional<Metric> metric;
  Stage stage = Stage::kCompensated;
  std::string statistic = "conformance_pct";
  double tolerance = 0.0;     // bound on the CI half-width, in the statistic's unit; 0: none
  std::string Label() const;  // "holes conformance_pct", "position_inplane compensated p95"
  std::string Unit() const;   // "pct", "mm", "deg"
};

struct PrecisionSettings {
  std::vector<PrecisionTarget> targets;
  std::int64_t max_samples = 0;
  bool enabled() const { return !targets.empty(); }
};

// Reads study.precision: {max_samples, targets: [{metric, stage, statistic,
// tolerance | tolerance_mm | tolerance_deg}]}; `rotation_limit`: whether
// spec.rotation_deg is set (else rotation_angle has no conformance).
// Throws ConfigError.
PrecisionSettings ReadPrecision(const ConfigReader& precision, std::int64_t samples,
                                bool rotation_limit);

// The target's figure from a run's statistics, with its uncertainty.
Estimate EvaluateTarget(const RunStatistics& statistics, const PrecisionTarget& target,
                        double confidence);

// The figures convergence.csv follows when no target is set: all-limits
// conformance and the compensated p95 of in-plane position, normal
// position and normality.
std::vector<PrecisionTarget> HeadlineFigures();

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

  bool adaptive() const { return settings_.enabled(); }
  std::int64_t block_size() const { return block_size_; }
  // After the run: was every target met, and which were not.
  bool all_met() const;
  std::vector<std::string> UnmetTargets() const;
  std::int64_t samples_limit() const;

  void WriteConvergenceCsv(std::ostream& out) const;
  // The manifest's "precision" object (JSON text).
  std::string ManifestJson() const;
  // A line for the terminal (empty for a fixed run).
  std::string Summary() const;

 private:
  struct Row {
    std::int64_t samples;
    std::size_t figure;
    Estimate estimate;
  };
  PrecisionSettings settings_;
  std::vector<PrecisionTarget> figures_;  // the targets, or the headline figures
  std::int64_t samples_;
  std::int64_t block_size_;
  double confidence_;
  int blocks_ = 0;
  std::int64_t samples_done_ = 0;
  std::vector<bool> met_;
  bool stop_ = false;
  std::vector<Row> rows_;
};

}  // namespace posebudget
