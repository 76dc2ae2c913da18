// The figures of a run with their Monte Carlo uncertainty, one function per
// kind of figure, so that every report (and the run-to-precision targets)
// reads them the same way.
//
// Pooled panel figures (every hole of every sample) take their uncertainty
// from the run's batch record (batch means over blocks of whole samples:
// the holes of one sample are correlated). Figures with one value per
// sample (one hole's residual, a calibrated frame's error) are i.i.d.
// across samples and use the i.i.d. formulas.
#pragma once

#include "simulation/run_statistics.h"
#include "statistics/uncertainty.h"

namespace posebudget {

// Panel figures (batch means); `quantile` indexes kPanelQuantiles.
Estimate PanelMean(const RunStatistics& s, Stage stage, Metric metric, double confidence);
Estimate PanelStd(const RunStatistics& s, Stage stage, Metric metric, double confidence);
Estimate PanelQuantile(const RunStatistics& s, Stage stage, Metric metric, std::size_t quantile,
                       double confidence);
// Empty u (flag "no_spec_limit") for a metric without a limit.
Estimate PanelConformancePct(const RunStatistics& s, Stage stage, Metric metric, double confidence);
// Hole-samples within every spec limit, in % of the attempts.
Estimate HolesConformancePct(const RunStatistics& s, double confidence);
// Corrections per drilled hole.
Estimate MeanIterations(const RunStatistics& s, double confidence);

// One hole (i.i.d. over samples): compensated residual's mean and
// p-quantile, the hole's conformance (% of attempts).
Estimate HoleMean(const RunStatistics& s, int hole, Metric metric, double confidence);
Estimate HoleQuantile(const RunStatistics& s, int hole, Metric metric, double p, double confidence);
// Corrections per drilled sample of the hole.
Estimate HoleMeanIterations(const RunStatistics& s, int hole, double confidence);
Estimate HoleConformancePct(const RunStatistics& s, int hole, double confidence);

// Capability of the compensated residual along `axis` (capability.csv), of
// the panel (hole = kPanelScope) or of one hole.
// - mean: panel batch means; one hole i.i.d. (Student t);
// - std, ppk: batch means (panel and hole: a batch's sd and Ppk from its
//   whole samples); Ppk's interval is [min(Cpu_lo, Cpl_lo), min(Cpu_hi,
//   Cpl_hi)] from the batch intervals of the smooth Cpu and Cpl (Ppk's
//   estimate is biased low when the mean is centred, where min() has its
//   kink); a Ppk without spread is NaN, flag "zero_spread";
// - ppm out of spec: one hole, the Wilson interval over its samples (one
//   trial each), u = width / (2 z), so never 0 at 0 events. The panel:
//   batch means when the events average at least kMinTailValuesPerBatch
//   per batch; else no u (flag "fewer_than_5_events_per_batch") and the
//   Korn-Graubard interval with the sample as the unit: Clopper-Pearson
//   at the effective sample size n / deff, deff from the spread of the
//   per-sample counts, within [1, m] (m hole-samples per sample). Zero
//   events take the worst case deff = m (one trial per sample):
//   [0, 1e6 (1 - (a/2)^(1/S))] for S samples, never a zero-width interval.
constexpr int kPanelScope = -1;
enum class CapabilityFigure { kMean, kStd, kPpk, kPpmOutOfSpec };
Estimate Capability(const RunStatistics& s, CapabilityFigure figure, int hole, int axis,
                    double confidence);

}  // namespace posebudget
