// The Monte Carlo uncertainty of a reported figure: how far it may be from
// the value infinitely many samples would give.
//
// The unit of independence is the sample (one panel): the holes of one
// sample share the sample's calibration and are correlated, so a figure
// pooled over the holes of many samples (a panel quantile, the panel
// conformance) is given its uncertainty by batch means over whole samples;
// a figure with one value per sample (a hole's residual, a calibrated frame's
// error) by the i.i.d. formulas. See README "Statistics".
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "statistics/exact_moments.h"
#include "statistics/metric_statistics.h"

namespace posebudget {

// How uncertainties are reported (the study's `statistics` section).
struct UncertaintySettings {
  double confidence = 0.95;     // level of every confidence interval
  bool full_precision = false;  // true: print estimates with every digit
};

// The p-quantile of the standard normal distribution, 0 < p < 1.
double NormalQuantile(double p);
// The distribution function of Student's t with `df` >= 1 degrees of freedom,
// exact for integer df (finite sums, Abramowitz & Stegun 26.7.3-4).
double StudentTCdf(double t, int df);
// Its p-quantile, 0 < p < 1, by bisection on the exact distribution function
// (to ~1e-12).
double StudentTQuantile(double p, int df);

// A figure with its standard uncertainty and confidence interval. `u` is
// empty when the data cannot support one; `flag` then says why.
struct Estimate {
  double value = 0.0;
  std::optional<double> u;
  std::optional<double> ci_lo;
  std::optional<double> ci_hi;
  std::string flag;
  // Half the interval's width (its largest half for an asymmetric one).
  std::optional<double> HalfWidth() const;
};

// Samples fewer than this give no uncertainty (the interval's own
// uncertainty would be too large for it to mean anything).
constexpr std::int64_t kMinSamplesForUncertainty = 20;

// Mean of i.i.d. values: u = s / sqrt(n), Student t interval with n - 1 df.
Estimate MeanOfIid(const ExactMoments& moments, double confidence);
// Percentage k/n of i.i.d. trials: u = sqrt(p (1 - p) / n) (binomial), the
// Wilson score interval (which stays inside [0, 100] and is not empty at
// k = 0 or k = n).
Estimate PercentOfIid(std::int64_t k, std::int64_t n, double confidence);
// The p-quantile of i.i.d. values, distribution-free: the interval runs
// between the order statistics of ranks n p -/+ z sqrt(n p (1 - p)) (normal
// approximation of the binomial rank distribution), read from the
// histogram; u = interval width / (2 z).
Estimate QuantileOfIid(const MetricStatistics& s, double p, double confidence);

// Batch means: one estimate per batch of consecutive samples. The spread of
// the batch estimates gives the uncertainty of the estimate over all
// batches: u = sd(batch estimates) / sqrt(B), with a Student t interval on
// B - 1 degrees of freedom. At most `max_batches` are kept: when they are
// all used, adjacent pairs are averaged into one (the mean of two
// equal-sized batches' means is the mean of the merged batch; for a
// quantile the average of two batch quantiles keeps its expectation and
// halves its variance, as merging would), so memory stays bounded however
// many samples a run takes.
class BatchMeans {
 public:
  static constexpr int kMinBatches = 20;
  static constexpr int kMaxBatches = 64;

  // `estimate` NaN: this batch cannot give the figure (e.g. too few values
  // beyond a quantile); the figure then has no uncertainty.
  void Add(double estimate);

  // Batches in the record (complete ones; a pair being formed is left out).
  int batches() const { return static_cast<int>(values_.size()); }
  bool estimable() const { return !missing_; }
  // sd / sqrt(B); empty with fewer than kMinBatches batches or a NaN batch.
  std::optional<double> StandardUncertainty() const;
  // `value` (the figure over all samples) with u and the t interval.
  Estimate Around(double value, double confidence) const;
  bool operator==(const BatchMeans& other) const;

 private:
  std::vector<double> values_;
  int weight_ = 1;  // raw batches averaged into each value
  double pending_sum_ = 0.0;
  int pending_count_ = 0;
  bool missing_ = false;
};

}  // namespace posebudget
