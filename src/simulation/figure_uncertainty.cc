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

Estimate PanelStd(const RunStatistics& s, Stage stage, Metric metric, double confidence) {
  const MetricStatistics& stat = s.Panel(stage, metric);
  return Figures(s, stage, metric)
      .sd.Around(stat.count() > 1 ? stat.moments().StandardDeviation() : 0.0, confidence);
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

namespace {

Estimate PanelPpm(const AxisCapability& c, const BatchMeans& batches, double confidence) {
  const std::int64_t events = c.below + c.above;
  const double n = static_cast<double>(c.moments.count());
  const double value = 1e6 * static_cast<double>(events) / n;
  if (static_cast<double>(events) >= kMinTailValuesPerBatch * batches.batches() &&
      batches.StandardUncertainty()) {
    Estimate e = batches.Around(value, confidence);
    e.ci_lo = std::max(0.0, *e.ci_lo);
    return e;
  }
  Estimate e;
  e.value = value;
  e.flag = "fewer_than_" + std::to_string(static_cast<int>(kMinTailValuesPerBatch)) +
           "_events_per_batch";
  if (c.samples < kMinSamplesForUncertainty) return e;
  // Korn-Graubard: Clopper-Pearson at the effective sample size n / deff,
  // the design effect deff from the spread of the per-sample counts (the
  // sample is the unit), within [1, hole-samples per sample]; with no event
  // its worst case: one trial per sample.
  const double samples = static_cast<double>(c.samples);
  const double p = static_cast<double>(events) / n;
  double effective = samples;
  if (events > 0 && p < 1.0) {
    const double sum = static_cast<double>(events);
    const double count_variance =
        (static_cast<double>(c.beyond_squares) - sum * sum / samples) / (samples - 1.0);
    const double per_sample = n / samples;
    const double variance = count_variance / (samples * per_sample * per_sample);
    const double deff = variance * n / (p * (1.0 - p));
    effective = n / std::clamp(deff, 1.0, per_sample);
  }
  const ProportionInterval w = ClopperPearsonAtEffectiveSize(p * effective, effective, confidence);
  e.ci_lo = std::min(value, 1e6 * w.lo);
  e.ci_hi = std::max(value, 1e6 * w.hi);
  return e;
}

// Ppk = min(Cpu, Cpl) is not smooth where the mean is centred (a common
// case), and its estimate is biased low there: an interval around it misses
// from above. The interval is instead [min(Cpu_lo, Cpl_lo), min(Cpu_hi,
// Cpl_hi)] from the batch-means intervals of the smooth Cpu and Cpl (it
// covers when both of theirs do on the side that matters); u is the batch
// means u of Ppk itself.
Estimate PpkEstimate(const PanelBatches::Capability& batches, const AxisCapability& c,
                     double lower_limit, double upper_limit, double confidence) {
  const double mean = c.moments.Mean();
  const double sd3 = 3.0 * c.moments.StandardDeviation();
  const double cpu = (upper_limit - mean) / sd3;
  const double cpl = (mean - lower_limit) / sd3;
  Estimate e = batches.ppk.Around(std::min(cpu, cpl), confidence);
  const Estimate upper = batches.cpu.Around(cpu, confidence);
  const Estimate lower = batches.cpl.Around(cpl, confidence);
  if (!e.u || !upper.u || !lower.u) return e;
  e.ci_lo = std::min(*upper.ci_lo, *lower.ci_lo);
  e.ci_hi = std::min(*upper.ci_hi, *lower.ci_hi);
  return e;
}

}  // namespace

Estimate Capability(const RunStatistics& s, CapabilityFigure figure, int hole, int axis,
                    double confidence) {
  const std::size_t a = static_cast<std::size_t>(axis);
  const bool panel = hole == kPanelScope;
  const AxisCapability& c =
      panel ? s.PanelCapability()[a] : s.HoleCapability(hole)[a];
  const PanelBatches::Capability& batches =
      panel ? s.batches().capability[a]
            : s.batches().hole_capability[static_cast<std::size_t>(hole)][a];
  const std::int64_t n = c.moments.count();
  switch (figure) {
    case CapabilityFigure::kMean:
      return panel ? batches.mean.Around(n > 0 ? c.moments.Mean() : 0.0, confidence)
                   : MeanOfIid(c.moments, confidence);
    case CapabilityFigure::kStd:
      return batches.sd.Around(n > 1 ? c.moments.StandardDeviation() : 0.0, confidence);
    case CapabilityFigure::kPpk: {
      const double ppk = Ppk(c, s.spec().LowerLimit(axis), s.spec().UpperLimit(axis));
      if (std::isnan(ppk)) {
        Estimate e;
        e.value = ppk;
        e.flag = "zero_spread";
        return e;
      }
      return PpkEstimate(batches, c, s.spec().LowerLimit(axis), s.spec().UpperLimit(axis),
                         confidence);
    }
    case CapabilityFigure::kPpmOutOfSpec:
      if (panel) return PanelPpm(c, batches.ppm, confidence);
      Estimate e = PercentOfIid(c.below + c.above, n, confidence);
      for (std::optional<double>* x : {&e.u, &e.ci_lo, &e.ci_hi}) {
        if (*x) **x *= 1e4;
      }
      e.value *= 1e4;
      return e;
  }
  return {};
}

}  // namespace posebudget
