// study.precision: the targets a study runs to (see study/run/precision.h
// for how a run follows them), read with the rest of the study.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/config_tree.h"
#include "simulation/run_statistics.h"
#include "study/config/study_types.h"

namespace posebudget {

// A figure to make precise:
// - in every study type, `statistic` (mean, p50, p95, p99, p9973,
//   conformance_pct) of a panel metric at a stage, or the all-limits
//   conformance (`metric` empty: "holes"); a study of several runs applies
//   it to each of its reported runs (budget: all sources on; layouts: every
//   layout; sweep: every point) and follows the widest interval;
// - budget: total_index or first_order_index of every group for `metric`
//   (every budget metric when empty), whole panel;
// - layouts: p95_difference or mean_difference of every layout to the
//   first, for `metric`;
// - sweep: allocated_value, the allocation's interval (every row).
struct PrecisionTarget {
  std::optional<Metric> metric;
  Stage stage = Stage::kCompensated;
  std::string statistic = "conformance_pct";
  double tolerance = 0.0;      // bound on the CI half-width, in the statistic's unit; 0: none
  SourceMark mark;             // where the target is, for errors found later
  std::string path;            // its key path, "study.precision.targets[0]"
  bool IsPanelFigure() const;  // one of the monte_carlo statistics
  std::string Label() const;   // "holes conformance_pct", "position_inplane compensated p95"
  std::string Unit() const;    // "pct", "mm", "deg", "1" (an index), "parameter"
};

struct PrecisionSettings {
  std::vector<PrecisionTarget> targets;
  std::int64_t max_samples = 0;
  bool enabled() const { return !targets.empty(); }
};

// Reads study.precision: {max_samples, targets: [{metric, stage, statistic,
// tolerance | tolerance_mm | tolerance_deg}]} of a study of type
// `study_type`; `rotation_limit`: whether spec.rotation_deg is set (else
// rotation_angle has no conformance). Throws ConfigError.
PrecisionSettings ReadPrecision(const ConfigReader& precision, const StudyTypeEntry& study_type,
                                std::int64_t samples, bool rotation_limit);

// The figures convergence.csv follows when no target is set: all-limits
// conformance and the compensated p95 of in-plane position, normal
// position and normality.
std::vector<PrecisionTarget> HeadlineFigures();

}  // namespace posebudget
