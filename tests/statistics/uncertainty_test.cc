// The pieces of the Monte Carlo uncertainty: quantile functions against
// tabulated values, the i.i.d. intervals against closed forms, batch means.
#include "statistics/uncertainty.h"

#include <gtest/gtest.h>

#include <cmath>

namespace posebudget {
namespace {

// Tables give 4-5 digits; the functions are far more precise than that.
constexpr double kTableTolerance = 5e-5;

TEST(Uncertainty, NormalQuantileMatchesTables) {
  EXPECT_NEAR(NormalQuantile(0.975), 1.959963984540054, 1e-12);
  EXPECT_NEAR(NormalQuantile(0.5), 0.0, 1e-15);
  EXPECT_NEAR(NormalQuantile(0.99865), 2.999976992, 1e-8);
  EXPECT_NEAR(NormalQuantile(0.001), -3.090232306167813, 1e-11);
  EXPECT_NEAR(NormalQuantile(1e-10), -6.361340902404056, 1e-9);
  EXPECT_THROW(NormalQuantile(0.0), std::invalid_argument);
  EXPECT_THROW(NormalQuantile(1.0), std::invalid_argument);
}

TEST(Uncertainty, StudentTQuantileMatchesTables) {
  // Student t table, two-sided 95 % and 99 %.
  EXPECT_NEAR(StudentTQuantile(0.975, 1), 12.7062, 1e-4);
  EXPECT_NEAR(StudentTQuantile(0.975, 2), 4.3027, kTableTolerance);
  EXPECT_NEAR(StudentTQuantile(0.975, 10), 2.2281, kTableTolerance);
  EXPECT_NEAR(StudentTQuantile(0.975, 19), 2.0930, kTableTolerance);
  EXPECT_NEAR(StudentTQuantile(0.975, 31), 2.0395, kTableTolerance);
  EXPECT_NEAR(StudentTQuantile(0.995, 31), 2.7440, kTableTolerance);
  EXPECT_NEAR(StudentTQuantile(0.975, 120), 1.9799, kTableTolerance);
  // Above 200 df the Cornish-Fisher series; continuous with the exact branch.
  EXPECT_NEAR(StudentTQuantile(0.975, 200), 1.9719, kTableTolerance);
  EXPECT_NEAR(StudentTQuantile(0.975, 250), 1.9695, kTableTolerance);
  EXPECT_NEAR(StudentTQuantile(0.975, 1000), 1.9623, kTableTolerance);
  EXPECT_NEAR(StudentTQuantile(0.025, 31), -StudentTQuantile(0.975, 31), 1e-12);
  // Closed forms: df = 1 is Cauchy, df = 2 has t = (2p-1) sqrt(2 / (1 - (2p-1)^2)).
  EXPECT_NEAR(StudentTCdf(1.0, 1), 0.75, 1e-15);
  const double a = 2 * 0.9 - 1;
  EXPECT_NEAR(StudentTQuantile(0.9, 2), a * std::sqrt(2 / (1 - a * a)), 1e-10);
}

TEST(Uncertainty, MeanOfIidIsSdOverRootN) {
  ExactMoments m;
  for (int i = 0; i < 100; ++i) m.Add(i % 2 == 0 ? 1.0 : 3.0);
  const Estimate e = MeanOfIid(m, 0.95);
  ASSERT_TRUE(e.u);
  EXPECT_DOUBLE_EQ(e.value, 2.0);
  EXPECT_NEAR(*e.u, m.StandardDeviation() / 10.0, 1e-15);
  EXPECT_NEAR(*e.ci_hi - e.value, StudentTQuantile(0.975, 99) * *e.u, 1e-14);
  ExactMoments few;
  for (int i = 0; i < 19; ++i) few.Add(i);
  EXPECT_FALSE(MeanOfIid(few, 0.95).u);
  EXPECT_FALSE(MeanOfIid(few, 0.95).flag.empty());
}

TEST(Uncertainty, PercentOfIidIsBinomialWithWilsonInterval) {
  const Estimate e = PercentOfIid(90, 100, 0.95);
  EXPECT_DOUBLE_EQ(e.value, 90.0);
  EXPECT_NEAR(*e.u, 100 * std::sqrt(0.9 * 0.1 / 100), 1e-12);
  // Wilson 95 % interval of 90/100, by hand: centre (0.9 + z^2 / 200) /
  // (1 + z^2 / 100) = 0.885199, half-width 0.059567: [82.563, 94.477].
  EXPECT_NEAR(*e.ci_lo, 82.563, 1e-3);
  EXPECT_NEAR(*e.ci_hi, 94.477, 1e-3);
  // All conform: u = 0, but the interval still says how sure we are.
  const Estimate all = PercentOfIid(50, 50, 0.95);
  EXPECT_DOUBLE_EQ(*all.u, 0.0);
  EXPECT_DOUBLE_EQ(*all.ci_hi, 100.0);
  EXPECT_NEAR(*all.ci_lo, 100.0 * 50 / (50 + 1.959963984540054 * 1.959963984540054), 1e-9);
}

TEST(Uncertainty, QuantileOfIidBracketsByOrderStatistics) {
  // Values 0.5, 1.5, ..., 999.5 mm: the p-quantile is ~1000 p and the
  // interval spans ranks n p -/+ z sqrt(n p (1 - p)).
  MetricStatistics s(HistogramLayout{1.0, 1000.0, 16}, std::nullopt);
  for (int i = 0; i < 1000; ++i) s.Add(i + 0.5);
  const Estimate e = QuantileOfIid(s, 0.9, 0.95);
  const double spread = 1.959963984540054 * std::sqrt(1000 * 0.9 * 0.1);  // 18.6 ranks
  EXPECT_NEAR(e.value, 900.0, 1.0);
  EXPECT_NEAR(*e.ci_lo, 900.0 - spread, 1.0);
  EXPECT_NEAR(*e.ci_hi, 900.0 + spread + 1.0, 1.0);
  EXPECT_NEAR(*e.u, (*e.ci_hi - *e.ci_lo) / (2 * 1.959963984540054), 1e-12);
}

TEST(Uncertainty, BatchMeansIsSdOfBatchesOverRootB) {
  BatchMeans b;
  for (int i = 0; i < 19; ++i) b.Add(i % 2);
  EXPECT_FALSE(b.StandardUncertainty());  // fewer than 20 batches
  b.Add(1.0);
  // 10 zeros and 10 ones: sd = sqrt(20 / 4 / 19), u = sd / sqrt(20).
  ASSERT_TRUE(b.StandardUncertainty());
  EXPECT_NEAR(*b.StandardUncertainty(), std::sqrt(5.0 / 19.0) / std::sqrt(20.0), 1e-15);
  const Estimate e = b.Around(0.5, 0.95);
  EXPECT_NEAR(*e.ci_hi - 0.5, StudentTQuantile(0.975, 19) * *e.u, 1e-15);
  BatchMeans with_gap;
  for (int i = 0; i < 30; ++i) with_gap.Add(i == 7 ? std::nan("") : 1.0);
  EXPECT_FALSE(with_gap.StandardUncertainty());
  EXPECT_EQ(with_gap.Around(1.0, 0.95).flag, "not_estimable_per_batch");
}

TEST(Uncertainty, BatchMeansFoldsPairsAndKeepsTheMeanOfMeans) {
  // 200 batches of the values 0..199: folded in pairs whenever 64 are held,
  // the record keeps the means of runs of equal length.
  BatchMeans b;
  for (int i = 0; i < 256; ++i) b.Add(i);
  // 256 batches folded twice into 32 values, each the mean of 8 raw ones.
  EXPECT_EQ(b.batches(), 32);
  ASSERT_TRUE(b.StandardUncertainty());
  // Means of 8 consecutive integers: 3.5, 11.5, ... (step 8); their sd is
  // 8 sd(0..31) = 8 sqrt(32 * 33 / 12), u = sd / sqrt(32).
  EXPECT_NEAR(*b.StandardUncertainty(), 8.0 * std::sqrt(32.0 * 33.0 / 12.0) / std::sqrt(32.0),
              1e-10);
}

}  // namespace
}  // namespace posebudget
