// Coverage and calibration of the i.i.d. intervals (one value per sample:
// holes.csv, calibration.csv, a hole's capability), on synthetic draws of a
// known distribution, so that the truth is exact and no long run is needed.
//
// Values are |N(0, 1)| (half-normal, as a residual magnitude): the
// p-quantile is Phi^-1((1 + p) / 2). Out-of-spec events are Bernoulli(q).
// Fixed seeds make every test deterministic. With kSeeds = 400 the
// observed coverage of a 95 % interval has a binomial sd of 1.09 %; the
// tolerance 3 % is 2.75 of those sd, leaving room for the intervals' own
// discreteness (exact binomial ranks cover >= 95 %, by at most ~1.5 % more
// at these n). u/sd (the mean u over the seeds against the observed sd of
// the estimate) must lie in [0.8, 1.25]: the sd itself is known to
// 1 / sqrt(2 * 399) = 3.5 % (relative), so a calibrated u gives 0.93-1.07.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "random/random_stream.h"
#include "statistics/uncertainty.h"

namespace posebudget {
namespace {

constexpr int kSeeds = 400;
constexpr double kCoverageTolerance = 0.03;
constexpr double kMinUOverSd = 0.8;
constexpr double kMaxUOverSd = 1.25;

struct Calibration {
  int covered = 0;
  int with_u = 0;
  double sum = 0.0;
  double squares = 0.0;
  double sum_u = 0.0;
  void Add(const Estimate& e, double truth) {
    covered += e.ci_lo && e.ci_hi && *e.ci_lo <= truth && truth <= *e.ci_hi;
    with_u += e.u.has_value();
    sum += e.value;
    squares += e.value * e.value;
    if (e.u) sum_u += *e.u;
  }
  double Coverage() const { return static_cast<double>(covered) / kSeeds; }
  double Mean() const { return sum / kSeeds; }
  double Sd() const { return std::sqrt((squares - sum * sum / kSeeds) / (kSeeds - 1)); }
  double UOverSd() const { return sum_u / with_u / Sd(); }
};

MetricStatistics HalfNormalDraws(std::uint64_t seed, int n) {
  // 1e-3 bins up to 8 sd: the quantiles' sd here is 30 times coarser.
  MetricStatistics s(HistogramLayout{1e-3, 8.0, 64}, std::nullopt);
  RandomStream stream(seed, 0, 0);
  for (int i = 0; i < n; ++i) s.Add(std::abs(stream.Normal()));
  return s;
}

Calibration QuantileCalibration(double p, int n) {
  const double truth = NormalQuantile(0.5 * (1.0 + p));
  Calibration c;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    c.Add(QuantileOfIid(HalfNormalDraws(static_cast<std::uint64_t>(seed), n), p, 0.95), truth);
  }
  std::printf("p%g of %d: coverage %.4f, u/sd %.3f, bias %.3f sd\n", 100 * p, n, c.Coverage(),
              c.UOverSd(), (c.Mean() - truth) / c.Sd());
  return c;
}

void ExpectCalibrated(const Calibration& c) {
  EXPECT_EQ(c.with_u, kSeeds);
  EXPECT_NEAR(c.Coverage(), 0.95, kCoverageTolerance);
  EXPECT_GE(c.UOverSd(), kMinUOverSd);
  EXPECT_LE(c.UOverSd(), kMaxUOverSd);
}

TEST(QuantileCoverage, P99OfAThousandSamples) {
  const Calibration c = QuantileCalibration(0.99, 1000);
  ExpectCalibrated(c);
}

TEST(QuantileCoverage, P99OfAThousandSamplesIsMedianUnbiased) {
  // Uniform(0, 1) values, whose quantile function is linear, so the bias of
  // the rank is the bias of the value: the ceil(n p)-th of 1000 values has
  // E = 990 / 1001, 0.31 sd below 0.99, and falls below it in 58 % of
  // samples (P(Binomial(1000, 0.99) >= 990)). The type 8 rank is
  // median-unbiased (50 %), its mean bias 0.1 sd. 2000 seeds (cheap
  // draws): the fraction below has a binomial sd of 1.1 %, the mean bias a
  // standard error of 0.022 sd; tolerances 4 % and 0.17 sd are >= 3 of them.
  constexpr int kDraws = 2000;
  int below = 0;
  double sum = 0.0;
  double squares = 0.0;
  for (int seed = 1; seed <= kDraws; ++seed) {
    MetricStatistics s(HistogramLayout{1e-4, 1.0, 8}, std::nullopt);
    RandomStream stream(static_cast<std::uint64_t>(seed), 2, 0);
    for (int i = 0; i < 1000; ++i) s.Add(stream.Uniform01());
    const double q = QuantileOfIid(s, 0.99, 0.95).value;
    below += q < 0.99;
    sum += q;
    squares += q * q;
  }
  const double mean = sum / kDraws;
  const double sd = std::sqrt((squares - sum * sum / kDraws) / (kDraws - 1));
  const double fraction_below = static_cast<double>(below) / kDraws;
  std::printf("p99 of 1000 uniform values: %.4f below the truth, mean bias %.3f sd\n",
              fraction_below, (mean - 0.99) / sd);
  EXPECT_NEAR(fraction_below, 0.5, 0.04);
  EXPECT_LT(std::abs(mean - 0.99), 0.17 * sd);
}

TEST(QuantileCoverage, P9973OfFiveThousandSamples) {
  ExpectCalibrated(QuantileCalibration(0.9973, 5000));
}

TEST(QuantileCoverage, P9973OfAThousandSamplesIsFlaggedWithoutU) {
  // 2.7 values expected beyond it: no order statistic bounds it from above
  // at 95 %, so no u (the earlier u covered 85-92 %); the lower bound holds.
  const double truth = NormalQuantile(0.5 * (1.0 + 0.9973));
  int below = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const Estimate e = QuantileOfIid(HalfNormalDraws(static_cast<std::uint64_t>(seed), 1000),
                                     0.9973, 0.95);
    ASSERT_FALSE(e.u);
    ASSERT_EQ(e.flag, "ci_hi_beyond_max");
    ASSERT_TRUE(e.ci_lo);
    below += *e.ci_lo <= truth;
  }
  // One-sided 97.5 % bound (exact ranks: at least that).
  EXPECT_GE(static_cast<double>(below) / kSeeds, 0.975 - kCoverageTolerance);
}

TEST(QuantileCoverage, RareEventPpmOfOneHole) {
  // q = 1 % out of spec, 1000 samples: 10 events expected. The Wilson
  // interval covers ~95 %; its u = width / (2 z) matches the binomial sd.
  constexpr double kQ = 0.01;
  constexpr int kN = 1000;
  Calibration c;
  int zero_width = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    RandomStream stream(static_cast<std::uint64_t>(seed), 1, 0);
    std::int64_t events = 0;
    for (int i = 0; i < kN; ++i) events += stream.Uniform01() < kQ;
    const Estimate e = PercentOfIid(events, kN, 0.95);
    zero_width += !(*e.ci_hi > *e.ci_lo);
    c.Add(e, 100.0 * kQ);
  }
  std::printf("ppm at q = %g, n = %d: coverage %.4f, u/sd %.3f\n", kQ, kN, c.Coverage(),
              c.UOverSd());
  ExpectCalibrated(c);
  EXPECT_EQ(zero_width, 0);
}

}  // namespace
}  // namespace posebudget
