#include "statistics/uncertainty.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace posebudget {

double NormalQuantile(double p) {
  if (!(p > 0.0 && p < 1.0)) throw std::invalid_argument("NormalQuantile: p outside (0, 1)");
  // Acklam's rational approximation (relative error 1.15e-9), then one
  // Halley step on the exact distribution function (erfc) to full precision.
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double low = 0.02425;
  double x = 0.0;
  if (p < low) {
    const double q = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (p <= 1.0 - low) {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    const double q = std::sqrt(-2.0 * std::log(1.0 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = e * std::sqrt(2.0 * M_PI) * std::exp(x * x / 2.0);
  return x - u / (1.0 + x * u / 2.0);
}

double StudentTCdf(double t, int df) {
  if (df < 1) throw std::invalid_argument("StudentTCdf: df < 1");
  const double theta = std::atan(std::abs(t) / std::sqrt(static_cast<double>(df)));
  const double s = std::sin(theta);
  const double c2 = std::cos(theta) * std::cos(theta);
  // A = P(|T| <= |t|).
  double a = 0.0;
  if (df % 2 == 1) {
    double sum = 0.0;
    if (df > 1) {
      double term = std::cos(theta);
      sum = term;
      for (int k = 3; k <= df - 2; k += 2) {
        term *= c2 * (k - 1) / k;
        sum += term;
      }
    }
    a = 2.0 / M_PI * (theta + s * sum);
  } else {
    double term = 1.0;
    double sum = 1.0;
    for (int k = 2; k <= df - 2; k += 2) {
      term *= c2 * (k - 1) / k;
      sum += term;
    }
    a = s * sum;
  }
  return t >= 0.0 ? 0.5 + 0.5 * a : 0.5 - 0.5 * a;
}

double StudentTQuantile(double p, int df) {
  if (!(p > 0.0 && p < 1.0)) throw std::invalid_argument("StudentTQuantile: p outside (0, 1)");
  if (df < 1) throw std::invalid_argument("StudentTQuantile: df < 1");
  if (p < 0.5) return -StudentTQuantile(1.0 - p, df);
  const double z = NormalQuantile(p);
  if (df > 200) {
    // Cornish-Fisher expansion in 1/df (A&S 26.7.5): below 1e-10 here, and
    // it spares the exact sums their df/2 terms.
    const double v = static_cast<double>(df);
    const double z2 = z * z;
    const double g1 = (z2 + 1.0) * z / 4.0;
    const double g2 = ((5.0 * z2 + 16.0) * z2 + 3.0) * z / 96.0;
    const double g3 = (((3.0 * z2 + 19.0) * z2 + 17.0) * z2 - 15.0) * z / 384.0;
    const double g4 =
        ((((79.0 * z2 + 776.0) * z2 + 1482.0) * z2 - 1920.0) * z2 - 945.0) * z / 92160.0;
    return z + g1 / v + g2 / (v * v) + g3 / (v * v * v) + g4 / (v * v * v * v);
  }
  // t >= z for every df; bracket, then bisect the exact distribution function.
  double lo = z;
  double hi = std::max(2.0 * z, 1.0);
  while (StudentTCdf(hi, df) < p) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-13 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (StudentTCdf(mid, df) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::optional<double> Estimate::HalfWidth() const {
  if (!ci_lo || !ci_hi) return std::nullopt;
  return std::max(value - *ci_lo, *ci_hi - value);
}

namespace {

Estimate TooFew(double value) {
  Estimate e;
  e.value = value;
  e.flag = "fewer_than_" + std::to_string(kMinSamplesForUncertainty) + "_samples";
  return e;
}

}  // namespace

Estimate MeanOfIid(const ExactMoments& moments, double confidence) {
  const std::int64_t n = moments.count();
  if (n < kMinSamplesForUncertainty) return TooFew(n > 0 ? moments.Mean() : 0.0);
  Estimate e;
  e.value = moments.Mean();
  e.u = moments.StandardDeviation() / std::sqrt(static_cast<double>(n));
  const double t = StudentTQuantile(0.5 * (1.0 + confidence),
                                    static_cast<int>(std::min<std::int64_t>(n - 1, 1 << 30)));
  e.ci_lo = e.value - t * *e.u;
  e.ci_hi = e.value + t * *e.u;
  return e;
}

Estimate PercentOfIid(std::int64_t k, std::int64_t n, double confidence) {
  if (n < kMinSamplesForUncertainty) {
    return TooFew(n > 0 ? 100.0 * static_cast<double>(k) / static_cast<double>(n) : 0.0);
  }
  const double nn = static_cast<double>(n);
  const double p = static_cast<double>(k) / nn;
  const double z = NormalQuantile(0.5 * (1.0 + confidence));
  Estimate e;
  e.value = 100.0 * p;
  e.u = 100.0 * std::sqrt(p * (1.0 - p) / nn);
  // Wilson score interval.
  const double z2 = z * z;
  const double centre = (p + z2 / (2.0 * nn)) / (1.0 + z2 / nn);
  const double half = z / (1.0 + z2 / nn) * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn));
  // At k = 0 (k = n) the bound is 0 (1) exactly; rounding would leave 1e-13.
  e.ci_lo = k == 0 ? 0.0 : 100.0 * std::max(0.0, centre - half);
  e.ci_hi = k == n ? 100.0 : 100.0 * std::min(1.0, centre + half);
  return e;
}

Estimate QuantileOfIid(const MetricStatistics& s, double p, double confidence) {
  const std::int64_t n = s.count();
  if (n < kMinSamplesForUncertainty) return TooFew(n > 0 ? s.Quantile(p) : 0.0);
  const double nn = static_cast<double>(n);
  const double z = NormalQuantile(0.5 * (1.0 + confidence));
  const double spread = z * std::sqrt(p * (1.0 - p) / nn);
  Estimate e;
  e.value = s.Quantile(p);
  // Ranks n p -/+ z sqrt(n p (1-p)), the upper one a rank further (the
  // quantile is the ceil(n p)-th value, so the interval between the r-th and
  // s-th values covers with probability P(r <= ceil(np) < s)).
  const double p_lo = std::max(0.0, p - spread);
  const double p_hi = std::min(1.0, p + spread + 1.0 / nn);
  e.ci_lo = s.Quantile(p_lo);
  e.ci_hi = s.Quantile(p_hi);
  e.u = (*e.ci_hi - *e.ci_lo) / (2.0 * z);
  if (p + spread + 1.0 / nn > 1.0) e.flag = "ci_hi_at_max";
  return e;
}

void BatchMeans::Add(double estimate) {
  if (std::isnan(estimate)) {
    missing_ = true;
    estimate = 0.0;
  }
  pending_sum_ += estimate;
  if (++pending_count_ < weight_) return;
  values_.push_back(pending_sum_ / weight_);
  pending_sum_ = 0.0;
  pending_count_ = 0;
  if (static_cast<int>(values_.size()) == kMaxBatches) {
    for (int i = 0; i < kMaxBatches / 2; ++i) {
      values_[static_cast<std::size_t>(i)] = 0.5 * (values_[2 * static_cast<std::size_t>(i)] +
                                                    values_[2 * static_cast<std::size_t>(i) + 1]);
    }
    values_.resize(kMaxBatches / 2);
    weight_ *= 2;
  }
}

std::optional<double> BatchMeans::StandardUncertainty() const {
  const int b = batches();
  if (missing_ || b < kMinBatches) return std::nullopt;
  double mean = 0.0;
  for (double v : values_) mean += v;
  mean /= b;
  double squares = 0.0;
  for (double v : values_) squares += (v - mean) * (v - mean);
  return std::sqrt(squares / (b - 1) / b);
}

Estimate BatchMeans::Around(double value, double confidence) const {
  Estimate e;
  e.value = value;
  const std::optional<double> u = StandardUncertainty();
  if (!u) {
    e.flag = missing_ ? "not_estimable_per_batch"
                      : "fewer_than_" + std::to_string(kMinBatches) + "_batches";
    return e;
  }
  e.u = *u;
  const double t = StudentTQuantile(0.5 * (1.0 + confidence), batches() - 1);
  e.ci_lo = value - t * *u;
  e.ci_hi = value + t * *u;
  return e;
}

bool BatchMeans::operator==(const BatchMeans& o) const {
  return values_ == o.values_ && weight_ == o.weight_ && pending_sum_ == o.pending_sum_ &&
         pending_count_ == o.pending_count_ && missing_ == o.missing_;
}

}  // namespace posebudget
