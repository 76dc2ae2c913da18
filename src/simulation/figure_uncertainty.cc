#include "simulation/figure_uncertainty.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace posebudget {
namespace {

const PanelBatches::Figures& Figures(const RunStatistics& s, Stage stage, Metric metric) {
  return s.batches().panel[static_cast<std::size_t>(stage)][static_cast<std::size_t>(metric)];
}

double Percent(std::int64_t part, std::int64_t whole) {
  return whole > 0 ? 100.0 * static_cast<double>(part) / static_cast<double>(whole) : 0.0;
}

}  // namespace

Estimate PanelMean(const RunStatistics& s, Stage stage, Metric metric, double confidence) {
  const MetricStatistics& stat = s.Panel(stage, metric);
  return Figures(s, stage, metric)
      .mean.Around(stat.count() > 0 ? stat.moments().Mean() : 0.0, confidence);
}

Estimate PanelQuantile(const RunStatistics& s, Stage stage, Metric metric, std::size_t quantile,
                       double confidence) {
  const MetricStatistics& stat = s.Panel(stage, metric);
  return Figures(s, stage, metric)
      .quantiles[quantile]
      .Around(stat.Quantile(kPanelQuantiles[quantile]), confidence);
}

Estimate PanelConformancePct(const RunStatistics& s, Stage stage, Metric metric,
                             double confidence) {
  const MetricStatistics& stat = s.Panel(stage, metric);
  const std::optional<double> pct = stat.ConformancePct();
  if (!pct) {
    Estimate e;
    e.flag = "no_spec_limit";
    return e;
  }
  Estimate e = Figures(s, stage, metric).conformance_pct.Around(*pct, confidence);
  // A percentage's interval stays within [0, 100].
  if (e.ci_lo) e.ci_lo = std::max(0.0, *e.ci_lo);
  if (e.ci_hi) e.ci_hi = std::min(100.0, *e.ci_hi);
  return e;
}

Estimate HolesConformancePct(const RunStatistics& s, double confidence) {
  const HoleCounts counts = s.PanelCounts();
  Estimate e = s.batches().holes_conformance_pct.Around(Percent(counts.conforming, counts.attempts),
                                                        confidence);
  if (e.ci_lo) e.ci_lo = std::max(0.0, *e.ci_lo);
  if (e.ci_hi) e.ci_hi = std::min(100.0, *e.ci_hi);
  return e;
}

Estimate MeanIterations(const RunStatistics& s, double confidence) {
  const HoleCounts counts = s.PanelCounts();
  const double value = counts.drilled > 0 ? static_cast<double>(counts.corrections) /
                                                static_cast<double>(counts.drilled)
                                          : 0.0;
  return s.batches().mean_iterations.Around(value, confidence);
}

Estimate HoleMean(const RunStatistics& s, int hole, Metric metric, double confidence) {
  return MeanOfIid(s.Hole(hole, metric).moments(), confidence);
}

Estimate HoleQuantile(const RunStatistics& s, int hole, Metric metric, double p,
                      double confidence) {
  return QuantileOfIid(s.Hole(hole, metric), p, confidence);
}

Estimate HoleMeanIterations(const RunStatistics& s, int hole, double confidence) {
  const HoleCounts& c = s.Counts(hole);
  Estimate e;
  const double n = static_cast<double>(c.drilled);
  e.value = c.drilled > 0 ? static_cast<double>(c.corrections) / n : 0.0;
  if (c.drilled < kMinSamplesForUncertainty) {
    e.flag = "fewer_than_" + std::to_string(kMinSamplesForUncertainty) + "_samples";
    return e;
  }
  // Integer sums: the variance is exact up to the final division.
  const double variance =
      std::max(0.0, (static_cast<double>(c.corrections_squares) - n * e.value * e.value) / (n - 1));
  e.u = std::sqrt(variance / n);
  const double t = StudentTQuantile(
      0.5 * (1.0 + confidence), static_cast<int>(std::min<std::int64_t>(c.drilled - 1, 1 << 30)));
  e.ci_lo = e.value - t * *e.u;
  e.ci_hi = e.value + t * *e.u;
  return e;
}

Estimate HoleConformancePct(const RunStatistics& s, int hole, double confidence) {
  const HoleCounts& counts = s.Counts(hole);
  return PercentOfIid(counts.conforming, counts.attempts, confidence);
}

}  // namespace posebudget
