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

}  // namespace posebudget
