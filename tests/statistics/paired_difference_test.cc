#include "statistics/paired_difference.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "random/random_stream.h"

namespace posebudget {
namespace {

// Pairs with unit-variance x, y of correlation rho and y shifted by `shift`:
// x = z1, y = shift + rho z1 + sqrt(1 - rho^2) z2.
struct Pair {
  double x, y;
};
Pair CorrelatedPair(RandomStream& stream, double rho, double shift, double y_sigma = 1.0) {
  const double z1 = stream.Normal(), z2 = stream.Normal();
  return {z1, shift + y_sigma * (rho * z1 + std::sqrt(1.0 - rho * rho) * z2)};
}

TEST(TwoSidedNormalZ, MatchesTabulatedQuantiles) {
  // Reference values to 16 digits (R: qnorm); the refined approximation
  // reaches a few ulps.
  constexpr double kQuantileTolerance = 1e-14;
  EXPECT_NEAR(TwoSidedNormalZ(0.95), 1.959963984540054, kQuantileTolerance);
  EXPECT_NEAR(TwoSidedNormalZ(0.99), 2.575829303548901, kQuantileTolerance);
  EXPECT_NEAR(TwoSidedNormalZ(0.5), 0.6744897501960817, kQuantileTolerance);
  EXPECT_NEAR(TwoSidedNormalZ(std::erf(1.0 / std::sqrt(2.0))), 1.0, kQuantileTolerance);
  EXPECT_NEAR(TwoSidedNormalZ(std::erf(4.0 / std::sqrt(2.0))), 4.0, 1e-12);
  EXPECT_THROW(TwoSidedNormalZ(1.0), std::invalid_argument);
  EXPECT_THROW(TwoSidedNormalZ(0.0), std::invalid_argument);
}

TEST(PairedDifference, PairingShrinksTheStandardErrorBySqrtOneMinusRho) {
  // var(y - x) = 2 (1 - rho) against var(x) + var(y) = 2: the paired SE is
  // sqrt(1 - rho) = 0.1 of the unpaired one for rho = 0.99.
  // Tolerance: the ratio is sqrt(s_d^2 / (s_x^2 + s_y^2)); d and x + y are
  // uncorrelated (equal variances), and s_x^2 + s_y^2 is (s_{x+y}^2 + s_d^2)/2
  // with s_d^2 a 0.5 % part, so log ratio = (log s_d^2 - log s_{x+y}^2) / 2
  // with each log variance of sd sqrt(2 / n): sd(log ratio) = 1 / sqrt(n).
  constexpr double kRho = 0.99;
  constexpr int kN = 10000;
  constexpr double kShift = 0.01;
  PairedDifference accumulator;
  RandomStream stream(1, 2, 3);
  for (int j = 0; j < kN; ++j) {
    const Pair p = CorrelatedPair(stream, kRho, kShift);
    accumulator.Add(p.x, p.y);
  }
  const PairedComparison c = accumulator.Compare(0.95);
  EXPECT_EQ(c.count, kN);
  const double ratio = c.paired.standard_error / c.unpaired.standard_error;
  EXPECT_NEAR(std::log(ratio / std::sqrt(1.0 - kRho)), 0.0, 4.0 / std::sqrt(kN));
  // Sample correlation: sd (1 - rho^2) / sqrt(n).
  EXPECT_NEAR(c.correlation, kRho, 4.0 * (1.0 - kRho * kRho) / std::sqrt(kN));
  // The intervals are the estimate -/+ z SE.
  const double z = TwoSidedNormalZ(0.95);
  EXPECT_DOUBLE_EQ(c.paired.ci_hi - c.paired.ci_lo, 2.0 * z * c.paired.standard_error);
  EXPECT_DOUBLE_EQ(c.unpaired.ci_hi - c.unpaired.ci_lo, 2.0 * z * c.unpaired.standard_error);
  // Both estimate the same difference; they differ only by the 2^-32
  // rounding of the separately accumulated values.
  constexpr double kRoundingOfAccumulators = 1e-9;
  EXPECT_NEAR(c.paired.estimate, c.unpaired.estimate, kRoundingOfAccumulators);
  EXPECT_NEAR(c.paired.estimate, c.mean_y - c.mean_x, kRoundingOfAccumulators);
  // The paired interval resolves the 0.01 shift (SE 0.0014); the unpaired
  // one (SE 0.014) cannot.
  EXPECT_GT(c.paired.ci_lo, 0.0);
  EXPECT_LT(c.unpaired.ci_lo, 0.0);
}

TEST(PairedDifference, MeanDifferenceIntervalCoversTheTruth) {
  // 400 experiments of n = 200 pairs. Hits ~ binomial(400, 0.95); the band
  // is 3.3 sd. A normal instead of a t_199 quantile costs 0.1 % of coverage.
  constexpr int kReplications = 400;
  constexpr int kN = 200;
  constexpr double kRho = 0.9;
  constexpr double kShift = 0.3;
  const double band = 3.3 * std::sqrt(0.95 * 0.05 / kReplications);
  int paired_hits = 0, unpaired_hits = 0;
  for (int r = 0; r < kReplications; ++r) {
    PairedDifference accumulator;
    RandomStream stream(7, 0, r);
    for (int j = 0; j < kN; ++j) {
      const Pair p = CorrelatedPair(stream, kRho, kShift);
      accumulator.Add(p.x, p.y);
    }
    const PairedComparison c = accumulator.Compare(0.95);
    paired_hits += c.paired.ci_lo <= kShift && kShift <= c.paired.ci_hi;
    unpaired_hits += c.unpaired.ci_lo <= kShift && kShift <= c.unpaired.ci_hi;
  }
  EXPECT_NEAR(paired_hits / double(kReplications), 0.95, band);
  // Ignoring the correlation overstates the SE by 1 / sqrt(1 - rho) = 3.2:
  // the unpaired interval is 6.2 true SEs wide each side and always covers.
  EXPECT_GE(unpaired_hits / double(kReplications), 0.99);
}

TEST(PairedDifference, MergeOfPartsEqualsOneAccumulatorExactly) {
  PairedDifference whole, parts[3];
  RandomStream stream(11, 0, 0);
  for (int j = 0; j < 3000; ++j) {
    const Pair p = CorrelatedPair(stream, 0.7, 0.2);
    whole.Add(p.x, p.y);
    parts[(j * 7) % 3].Add(p.x, p.y);
  }
  PairedDifference forward, backward;
  for (int i = 0; i < 3; ++i) forward.Merge(parts[i]);
  for (int i = 2; i >= 0; --i) backward.Merge(parts[i]);
  EXPECT_TRUE(forward == whole);
  EXPECT_TRUE(backward == whole);
  const PairedComparison a = whole.Compare(), b = backward.Compare();
  EXPECT_EQ(a.paired.estimate, b.paired.estimate);
  EXPECT_EQ(a.paired.standard_error, b.paired.standard_error);
  EXPECT_EQ(a.unpaired.standard_error, b.unpaired.standard_error);
  EXPECT_EQ(a.correlation, b.correlation);
}

TEST(PairedDifference, RejectedPairLeavesNoTrace) {
  PairedDifference accumulator;
  accumulator.Add(1.0, 2.0);
  EXPECT_THROW(accumulator.Add(1.0, 20000.0), std::out_of_range);
  EXPECT_THROW(accumulator.Add(std::nan(""), 0.0), std::out_of_range);
  EXPECT_EQ(accumulator.count(), 1);
  EXPECT_EQ(accumulator.x().count(), 1);
  EXPECT_EQ(accumulator.y().count(), 1);
}

TEST(PairedQuantileDifference, PureShiftHasADegeneratePairedInterval) {
  // y = x + 0.5: every paired replicate's p95 difference is 0.5 (up to one
  // rounding of x + 0.5), while resampling x and y independently spreads it
  // by the p95's own sampling error (~0.06 for n = 1000).
  constexpr double kRoundingOfShift = 1e-15;
  constexpr int kN = 1000;
  std::vector<double> x(kN), y(kN);
  RandomStream stream(5, 0, 0);
  for (int j = 0; j < kN; ++j) {
    x[j] = stream.Normal();
    y[j] = x[j] + 0.5;
  }
  const QuantileDifference q = PairedQuantileDifference(x, y, 0.95, 200, 0.95, 3);
  EXPECT_NEAR(q.estimate, 0.5, kRoundingOfShift);
  EXPECT_NEAR(q.ci_lo, 0.5, kRoundingOfShift);
  EXPECT_NEAR(q.ci_hi, 0.5, kRoundingOfShift);
  EXPECT_GT(q.unpaired_ci_hi - q.unpaired_ci_lo, 0.1);
  // The 950th smallest of 1000 values.
  std::vector<double> sorted = x;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(q.quantile_x, sorted[949]);
}

TEST(PairedQuantileDifference, IntervalCoversTheTrueP95Difference) {
  // x ~ N(0, 1), y ~ N(mu, s^2) correlated rho = 0.95: the true p95
  // difference is mu + (s - 1) z_0.95. Hits over 200 experiments ~
  // binomial(200, 0.95); band 3.3 sd.
  constexpr int kReplications = 200;
  constexpr int kN = 500;
  constexpr int kResamples = 200;
  constexpr double kRho = 0.95, kShift = 0.05, kSigmaY = 1.1;
  const double truth = kShift + (kSigmaY - 1.0) * 1.6448536269514722;
  const double band = 3.3 * std::sqrt(0.95 * 0.05 / kReplications);
  int hits = 0;
  double paired_width = 0.0, unpaired_width = 0.0;
  std::vector<double> x(kN), y(kN);
  for (int r = 0; r < kReplications; ++r) {
    RandomStream stream(9, 1, r);
    for (int j = 0; j < kN; ++j) {
      const Pair p = CorrelatedPair(stream, kRho, kShift, kSigmaY);
      x[j] = p.x;
      y[j] = p.y;
    }
    const QuantileDifference q = PairedQuantileDifference(x, y, 0.95, kResamples, 0.95, 100 + r);
    hits += q.ci_lo <= truth && truth <= q.ci_hi;
    paired_width += q.ci_hi - q.ci_lo;
    unpaired_width += q.unpaired_ci_hi - q.unpaired_ci_lo;
  }
  EXPECT_NEAR(hits / double(kReplications), 0.95, band);
  // Asymptotically var(Q_y - Q_x) = p(1-p) (1/f_x^2 + 1/f_y^2 - 2 kappa /
  // (f_x f_y)) / n, with f the densities at the quantiles (f_y = f_x / s) and
  // kappa = (P(X <= q_x, Y <= q_y) - p^2) / (p (1 - p)) = 0.7281 the
  // correlation of the two indicators (bivariate normal CDF, rho = 0.95).
  // The width ratio is then sqrt((1 + s^2 - 2 kappa s) / (1 + s^2)) = 0.5246.
  // The bootstrap variance of a sample quantile has a relative error of
  // order n^-1/4 (Hall and Martin 1988), 0.21 for n = 500: the tolerance.
  constexpr double kAsymptoticWidthRatio = 0.5246;
  EXPECT_NEAR(paired_width / unpaired_width / kAsymptoticWidthRatio, 1.0, std::pow(kN, -0.25));
}

TEST(PairedQuantileDifference, SameSeedSameResult) {
  std::vector<double> x(500), y(500);
  RandomStream stream(6, 0, 0);
  for (int j = 0; j < 500; ++j) {
    const Pair p = CorrelatedPair(stream, 0.8, 0.1);
    x[j] = p.x;
    y[j] = p.y;
  }
  const QuantileDifference a = PairedQuantileDifference(x, y, 0.95, 100, 0.95, 42);
  const QuantileDifference b = PairedQuantileDifference(x, y, 0.95, 100, 0.95, 42);
  const QuantileDifference c = PairedQuantileDifference(x, y, 0.95, 100, 0.95, 43);
  EXPECT_EQ(a.estimate, b.estimate);
  EXPECT_EQ(a.ci_lo, b.ci_lo);
  EXPECT_EQ(a.ci_hi, b.ci_hi);
  EXPECT_EQ(a.unpaired_ci_lo, b.unpaired_ci_lo);
  EXPECT_EQ(a.unpaired_ci_hi, b.unpaired_ci_hi);
  EXPECT_EQ(a.estimate, c.estimate);
  EXPECT_NE(a.ci_lo, c.ci_lo);
}

TEST(PairedQuantileDifference, RejectsBadInput) {
  const std::vector<double> x{1.0, 2.0}, y{1.0};
  EXPECT_THROW(PairedQuantileDifference(x, y, 0.95, 10, 0.95, 1), std::invalid_argument);
  EXPECT_THROW(PairedQuantileDifference(x, x, 1.5, 10, 0.95, 1), std::invalid_argument);
  EXPECT_THROW(PairedQuantileDifference(x, x, 0.95, 0, 0.95, 1), std::invalid_argument);
  EXPECT_THROW(PairedQuantileDifference({}, {}, 0.95, 10, 0.95, 1), std::invalid_argument);
}

// Several quantiles from one set of replicates give exactly the paired
// intervals of one call per quantile (the same draws), with clusters and
// missing values.
TEST(PairedQuantileDifferences, EqualOneCallPerQuantile) {
  const int cluster = 5;
  std::vector<double> x(600), y(600);
  RandomStream stream(8, 0, 0);
  for (std::size_t j = 0; j < x.size(); ++j) {
    const Pair p = CorrelatedPair(stream, 0.7, 0.2);
    x[j] = p.x;
    y[j] = j % 37 == 0 ? std::nan("") : p.y;
  }
  const std::vector<double> ps = {0.5, 0.95, 0.99};
  const std::vector<QuantileDifference> all =
      PairedQuantileDifferences(x, y, ps, 120, 0.9, 17, cluster);
  ASSERT_EQ(all.size(), ps.size());
  for (std::size_t q = 0; q < ps.size(); ++q) {
    const QuantileDifference one = PairedQuantileDifference(x, y, ps[q], 120, 0.9, 17, cluster);
    EXPECT_EQ(all[q].estimate, one.estimate) << ps[q];
    EXPECT_EQ(all[q].quantile_x, one.quantile_x) << ps[q];
    EXPECT_EQ(all[q].ci_lo, one.ci_lo) << ps[q];
    EXPECT_EQ(all[q].ci_hi, one.ci_hi) << ps[q];
  }
  EXPECT_THROW(PairedQuantileDifferences(x, y, {0.5, 1.5}, 10, 0.9, 1), std::invalid_argument);
}

}  // namespace
}  // namespace posebudget
