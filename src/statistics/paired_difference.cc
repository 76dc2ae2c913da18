#include "statistics/paired_difference.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "random/random_stream.h"
#include "statistics/bootstrap.h"
#include "statistics/uncertainty.h"

namespace posebudget {
namespace {

DifferenceInterval Interval(double estimate, double standard_error, double z) {
  return {estimate, standard_error, estimate - z * standard_error, estimate + z * standard_error};
}

// The ceil(p n)-th smallest of `values` (reordered; NaN entries dropped), as
// Histogram::Quantile.
double EmpiricalQuantile(std::vector<double>& values, double p) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return std::isnan(v); }),
               values.end());
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double target = std::ceil(p * static_cast<double>(values.size()));
  const std::size_t k = static_cast<std::size_t>(std::max(1.0, target)) - 1;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

void Check(bool ok, const std::string& what) {
  if (!ok) {
    throw std::invalid_argument("PairedQuantileDifference: violated precondition: " + what);
  }
}

// Sample standard deviation of bootstrap replicates (in sorted order, so the
// sum does not depend on how the replicates were computed); 0 for one.
double ReplicateSd(const std::vector<double>& sorted) {
  const std::size_t n = sorted.size();
  if (n < 2) return 0.0;
  double mean = 0.0;
  for (const double v : sorted) mean += v;
  mean /= static_cast<double>(n);
  double squares = 0.0;
  for (const double v : sorted) squares += (v - mean) * (v - mean);
  return std::sqrt(squares / static_cast<double>(n - 1));
}

}  // namespace

double TwoSidedNormalZ(double confidence) {
  if (!(confidence > 0.0 && confidence < 1.0)) {
    throw std::invalid_argument("TwoSidedNormalZ: confidence " + std::to_string(confidence) +
                                " is not in (0, 1)");
  }
  return NormalQuantile(0.5 + 0.5 * confidence);
}

void PairedDifference::Add(double x, double y) {
  const double d = y - x;
  // Check all three before adding any, so a rejected pair leaves no trace.
  for (double v : {x, y, d}) {
    if (!std::isfinite(v) || std::abs(v) >= ExactMoments::kMaxAbsValue) {
      throw std::out_of_range("PairedDifference: pair (" + std::to_string(x) + ", " +
                              std::to_string(y) + ") outside the accumulator's range (|v| < " +
                              std::to_string(ExactMoments::kMaxAbsValue) + ")");
    }
  }
  x_.Add(x);
  y_.Add(y);
  difference_.Add(d);
}

void PairedDifference::Merge(const PairedDifference& other) {
  x_.Merge(other.x_);
  y_.Merge(other.y_);
  difference_.Merge(other.difference_);
}

bool PairedDifference::operator==(const PairedDifference& other) const {
  return x_ == other.x_ && y_ == other.y_ && difference_ == other.difference_;
}

PairedComparison PairedDifference::Compare(double confidence) const {
  const double z = TwoSidedNormalZ(confidence);
  PairedComparison out;
  out.count = count();
  out.confidence = confidence;
  out.mean_x = x_.Mean();
  out.mean_y = y_.Mean();
  const double n = static_cast<double>(std::max<std::int64_t>(count(), 1));
  const double var_x = x_.Variance(), var_y = y_.Variance(), var_d = difference_.Variance();
  out.paired = Interval(difference_.Mean(), std::sqrt(var_d / n), z);
  out.unpaired = Interval(out.mean_y - out.mean_x, std::sqrt((var_x + var_y) / n), z);
  if (var_x > 0.0 && var_y > 0.0) {
    const double covariance = 0.5 * (var_x + var_y - var_d);
    out.correlation = std::clamp(covariance / std::sqrt(var_x * var_y), -1.0, 1.0);
  }
  return out;
}

QuantileDifference PairedQuantileDifference(const std::vector<double>& x,
                                            const std::vector<double>& y, double p, int resamples,
                                            double confidence, std::uint64_t seed,
                                            int cluster_size) {
  return PairedQuantileDifferences(x, y, {p}, resamples, confidence, seed, cluster_size,
                                   /*with_unpaired=*/true)[0];
}

std::vector<QuantileDifference> PairedQuantileDifferences(
    const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& ps,
    int resamples, double confidence, std::uint64_t seed, int cluster_size, bool with_unpaired,
    const std::atomic<bool>* interrupt) {
  Check(x.size() == y.size(), "x.size() == y.size()");
  Check(!x.empty(), "at least one pair");
  Check(cluster_size >= 1 && x.size() % static_cast<std::size_t>(cluster_size) == 0,
        "size a multiple of cluster_size >= 1");
  for (const double p : ps) Check(p >= 0.0 && p <= 1.0, "0 <= p <= 1");
  Check(resamples >= 1, "resamples >= 1");
  Check(confidence > 0.0 && confidence < 1.0, "0 < confidence < 1");
  const auto infinite = [](double v) { return std::isinf(v); };
  Check(std::none_of(x.begin(), x.end(), infinite) && std::none_of(y.begin(), y.end(), infinite),
        "no infinite value");
  const auto finite = [](double v) { return std::isfinite(v); };
  Check(std::any_of(x.begin(), x.end(), finite) && std::any_of(y.begin(), y.end(), finite),
        "each variant has a finite value");

  const std::size_t n = x.size();
  const std::size_t size = static_cast<std::size_t>(cluster_size);
  const std::size_t clusters = n / size;
  const std::size_t count = ps.size();
  std::vector<QuantileDifference> out(count);
  {
    std::vector<double> xs(x), ys(y);
    for (std::size_t q = 0; q < count; ++q) {
      out[q].resamples = resamples;
      out[q].confidence = confidence;
      out[q].quantile_x = EmpiricalQuantile(xs, ps[q]);
      out[q].quantile_y = EmpiricalQuantile(ys, ps[q]);
      out[q].estimate = out[q].quantile_y - out[q].quantile_x;
    }
  }
  // replicates[q * resamples + r], paired and (with_unpaired) unpaired.
  const std::size_t stride = static_cast<std::size_t>(resamples);
  std::vector<double> paired(count * stride), unpaired(with_unpaired ? count * stride : 0);
  std::vector<double> xs, ys;
#pragma omp parallel for schedule(dynamic, 4) firstprivate(xs, ys)
  for (int r = 0; r < resamples; ++r) {
    if (interrupt != nullptr && interrupt->load(std::memory_order_relaxed)) continue;
    const std::size_t at = static_cast<std::size_t>(r);
    RandomStream stream(seed, kPairedBootstrapStreamId, static_cast<std::uint64_t>(r));
    // Paired: one cluster index per draw for both variants.
    xs.resize(n);
    ys.resize(n);
    for (std::size_t draw = 0; draw < clusters; ++draw) {
      const std::size_t j = DrawIndex(stream, clusters);
      for (std::size_t k = 0; k < size; ++k) {
        xs[draw * size + k] = x[j * size + k];
        ys[draw * size + k] = y[j * size + k];
      }
    }
    // Each quantile of the same replicate: nth_element leaves the array
    // partitioned, which only speeds up the next one.
    for (std::size_t q = 0; q < count; ++q) {
      paired[q * stride + at] = EmpiricalQuantile(ys, ps[q]) - EmpiricalQuantile(xs, ps[q]);
    }
    if (!with_unpaired) continue;
    // Unpaired: independent indices, as if the variants were separate runs
    // (drawn after the paired ones, from the same stream).
    for (std::size_t draw = 0; draw < clusters; ++draw) {
      const std::size_t j = DrawIndex(stream, clusters);
      for (std::size_t k = 0; k < size; ++k) xs[draw * size + k] = x[j * size + k];
    }
    for (std::size_t draw = 0; draw < clusters; ++draw) {
      const std::size_t j = DrawIndex(stream, clusters);
      for (std::size_t k = 0; k < size; ++k) ys[draw * size + k] = y[j * size + k];
    }
    for (std::size_t q = 0; q < count; ++q) {
      unpaired[q * stride + at] = EmpiricalQuantile(ys, ps[q]) - EmpiricalQuantile(xs, ps[q]);
    }
  }
  const double lo = 0.5 * (1.0 - confidence), hi = 0.5 * (1.0 + confidence);
  // The replicates of quantile q, sorted; one that drew only missing values
  // has no quantile and is left out.
  const auto sorted = [&](const std::vector<double>& all, std::size_t q) {
    std::vector<double> v(all.begin() + static_cast<std::ptrdiff_t>(q * stride),
                          all.begin() + static_cast<std::ptrdiff_t>((q + 1) * stride));
    v.erase(std::remove_if(v.begin(), v.end(), [](double e) { return std::isnan(e); }), v.end());
    if (v.empty()) v.push_back(out[q].estimate);
    std::sort(v.begin(), v.end());
    return v;
  };
  for (std::size_t q = 0; q < count; ++q) {
    const std::vector<double> p = sorted(paired, q);
    out[q].ci_lo = PercentileOfSorted(p, lo);
    out[q].ci_hi = PercentileOfSorted(p, hi);
    out[q].standard_error = ReplicateSd(p);
    if (!with_unpaired) continue;
    const std::vector<double> u = sorted(unpaired, q);
    out[q].unpaired_ci_lo = PercentileOfSorted(u, lo);
    out[q].unpaired_ci_hi = PercentileOfSorted(u, hi);
  }
  return out;
}

}  // namespace posebudget
