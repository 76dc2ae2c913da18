// Coverage of the reported confidence intervals, on a panel whose holes are
// correlated the way a calibrated cell's are: every hole of a sample shares
// the sample's calibration error.
//
// Each sample draws a shared offset s ~ N(0, sigma_s^2) and each hole an own
// error e ~ N(0, sigma_e^2); the hole's residual is |s + e|. Marginally a
// residual is half-normal with sigma = sqrt(sigma_s^2 + sigma_e^2), so the
// long-run figures are closed forms (exact truths, no large run needed):
// mean sigma sqrt(2 / pi), p-quantile sigma Phi^-1((1 + p) / 2),
// conformance within L 2 Phi(L / sigma) - 1. The statistics are fed through
// the engine's own block schedule (FixedBlocks) and RunStatistics::AddBlock,
// so the batch record is built exactly as in a study.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "random/random_stream.h"
#include "simulation/figure_uncertainty.h"
#include "simulation/monte_carlo.h"

namespace posebudget {
namespace {

constexpr int kHoles = 10;
constexpr std::int64_t kSamples = 640;  // 32 batches of 20 samples, 200 values each
constexpr double kSigmaShared = 0.05;   // mm
constexpr double kSigmaHole = 0.05;     // mm
const double kSigma = std::hypot(kSigmaShared, kSigmaHole);
const double kLimit = 2.0 * kSigma;  // conformance 95.45 %

// Seeds: with 400 independent seeds the observed coverage of a 95 % interval
// has a binomial sd of sqrt(0.95 * 0.05 / 400) = 1.09 %; the tolerance
// 3 % is 2.75 sd of that, leaving room for the intervals' own small-sample
// deviation from 95 % (t on 31 df for batch means, the Wilson interval's
// discreteness). Fixed seeds: the test is deterministic and cannot flake.
constexpr int kSeeds = 400;
constexpr double kCoverageTolerance = 0.03;

double Phi(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

SpecLimits Spec() {
  SpecLimits spec;
  spec.position_mm = kLimit;
  spec.normality_deg = 0.5;
  return spec;
}

HistogramResolution Resolution() {
  // 0.2 um bins, 30x finer than the quantiles' u here; a coarse geometric
  // tail keeps the blocks' statistics small.
  HistogramResolution r;
  r.position = HistogramLayout{2e-4, 0.4, 8};
  r.angle = HistogramLayout{1e-2, 1.0, 8};
  r.hole_bin_factor = 5;
  return r;
}

struct Model {
  double sigma_shared = kSigmaShared;
  double sigma_hole = kSigmaHole;
};

SampleResult DrawSample(std::uint64_t seed, std::int64_t index, const Model& model) {
  RandomStream stream(seed, 0, static_cast<std::uint64_t>(index));
  SampleResult sample;
  sample.calibrated = true;
  sample.holes.resize(kHoles);
  const double shared = model.sigma_shared * stream.Normal();
  for (HoleOutcome& hole : sample.holes) {
    // Signed along Tag X; along Tag Y the same error at half the size, so
    // that its excursions beyond the limit (4 sd) are rare.
    const double x = shared + model.sigma_hole * stream.Normal();
    const double r = std::abs(x);
    for (HoleResidual* residual : {&hole.open_loop, &hole.apparent, &hole.compensated}) {
      residual->position_3d_mm = r;
      residual->position_inplane_mm = r;
      residual->position_x_mm = x;
      residual->position_y_mm = 0.5 * x;
    }
  }
  return sample;
}

RunStatistics RunSeed(std::uint64_t seed, std::int64_t samples, const Model& model = {}) {
  RunStatistics total(kHoles, Spec(), Resolution(), 5);
  RunStatistics block(kHoles, Spec(), Resolution(), 5);
  const BlockSchedule schedule = FixedBlocks(samples);
  for (std::int64_t begin = 0, end; (end = schedule(begin)) > begin; begin = end) {
    for (std::int64_t i = begin; i < end; ++i) block.Add(i, DrawSample(seed, i, model));
    total.AddBlock(block);
    block.Clear();
  }
  return total;
}

bool Covers(const Estimate& e, double truth) {
  return e.ci_lo && e.ci_hi && *e.ci_lo <= truth && truth <= *e.ci_hi;
}

TEST(UncertaintyCoverage, IntervalsCoverTheLongRunValue) {
  const double mean = kSigma * std::sqrt(2.0 / M_PI);
  const double p95 = kSigma * NormalQuantile(0.975);
  const double conformance_pct = 100.0 * (2.0 * Phi(kLimit / kSigma) - 1.0);
  constexpr Stage kStage = Stage::kCompensated;
  constexpr Metric kMetric = Metric::kPositionInplane;
  enum {
    kPanelMean,
    kPanelP95,
    kPanelConformance,
    kHoles,
    kHoleMean,
    kHoleP95,
    kHoleConformance,
    kFigures
  };
  const char* const names[kFigures] = {
      "panel mean", "panel p95", "panel conformance", "holes within every limit",
      "hole mean",  "hole p95",  "hole conformance"};
  int covered[kFigures] = {};
  int estimable[kFigures] = {};
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const RunStatistics s = RunSeed(static_cast<std::uint64_t>(seed), kSamples);
    const Estimate estimates[kFigures] = {
        PanelMean(s, kStage, kMetric, 0.95),
        PanelQuantile(s, kStage, kMetric, 1, 0.95),  // kPanelQuantiles[1] = 0.95
        PanelConformancePct(s, kStage, kMetric, 0.95),
        HolesConformancePct(s, 0.95),
        HoleMean(s, 0, kMetric, 0.95),
        HoleQuantile(s, 0, kMetric, 0.95, 0.95),
        HoleConformancePct(s, 0, 0.95)};
    const double truths[kFigures] = {mean, p95, conformance_pct, conformance_pct,
                                     mean, p95, conformance_pct};
    for (int f = 0; f < kFigures; ++f) {
      estimable[f] += estimates[f].u.has_value();
      covered[f] += Covers(estimates[f], truths[f]);
    }
  }
  for (int f = 0; f < kFigures; ++f) {
    EXPECT_EQ(estimable[f], kSeeds) << names[f];
    const double coverage = static_cast<double>(covered[f]) / kSeeds;
    EXPECT_NEAR(coverage, 0.95, kCoverageTolerance) << names[f];
    std::printf("coverage of %s: %.4f\n", names[f], coverage);
  }
}

// Coverage and u/sd of a set of figures over kSeeds runs (see
// tests/statistics/quantile_coverage_test.cc for the tolerances).
struct Tally {
  const char* name;
  double truth;
  int covered = 0;
  int with_u = 0;
  double sum = 0.0;
  double squares = 0.0;
  double sum_u = 0.0;
  void Add(const Estimate& e) {
    covered += Covers(e, truth);
    with_u += e.u.has_value();
    sum += e.value;
    squares += e.value * e.value;
    if (e.u) sum_u += *e.u;
  }
  void Check(int seeds) const {
    const double coverage = static_cast<double>(covered) / seeds;
    const double sd = std::sqrt((squares - sum * sum / seeds) / (seeds - 1));
    const double u_over_sd = sum_u / with_u / sd;
    std::printf("%s: coverage %.4f, u/sd %.3f\n", name, coverage, u_over_sd);
    EXPECT_EQ(with_u, seeds) << name;
    EXPECT_NEAR(coverage, 0.95, kCoverageTolerance) << name;
    EXPECT_GE(u_over_sd, 0.8) << name;
    EXPECT_LE(u_over_sd, 1.25) << name;
  }
};

TEST(UncertaintyCoverage, CapabilityIntervalsCoverTheLongRunValue) {
  // Tag X: mean 0, sd sigma, limits -/+ 2 sigma: Ppk 2/3 and
  // 2 (1 - Phi(2)) = 45 500 ppm out of spec (29 events per hole in 640
  // samples). Tag Y at sd sigma / 2: Ppk 4/3.
  constexpr double kPpmX = 1e6 * 2.0 * 0.022750131948179195;
  Tally tallies[] = {{"panel std x", kSigma},    {"panel ppk x", 2.0 / 3.0},
                     {"panel ppk y", 4.0 / 3.0}, {"panel ppm x", kPpmX},
                     {"hole std x", kSigma},     {"hole ppk x", 2.0 / 3.0},
                     {"hole ppk y", 4.0 / 3.0},  {"hole ppm x", kPpmX}};
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const RunStatistics s = RunSeed(static_cast<std::uint64_t>(seed), kSamples);
    int t = 0;
    for (const int hole : {kPanelScope, 0}) {
      tallies[t++].Add(Capability(s, CapabilityFigure::kStd, hole, 0, 0.95));
      tallies[t++].Add(Capability(s, CapabilityFigure::kPpk, hole, 0, 0.95));
      tallies[t++].Add(Capability(s, CapabilityFigure::kPpk, hole, 1, 0.95));
      tallies[t++].Add(Capability(s, CapabilityFigure::kPpmOutOfSpec, hole, 0, 0.95));
    }
  }
  for (const Tally& t : tallies) t.Check(kSeeds);
}

TEST(UncertaintyCoverage, RarePanelEventsGetSampleBoundsNeverZeroWidth) {
  // Tag Y beyond 4 sd: 63 ppm, 0.4 events expected in 6400 hole-samples, too
  // few for batch means: no u, and the sample-unit bounds, which hold
  // however the holes of a sample correlate, cover at least 95 %.
  const double truth = 1e6 * 2.0 * 0.5 * std::erfc(4.0 / std::sqrt(2.0));
  int covered = 0;
  int zero_events = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const RunStatistics s = RunSeed(static_cast<std::uint64_t>(seed), kSamples);
    const Estimate e = Capability(s, CapabilityFigure::kPpmOutOfSpec, kPanelScope, 1, 0.95);
    ASSERT_FALSE(e.u);
    ASSERT_EQ(e.flag, "fewer_than_5_events_per_batch");
    ASSERT_TRUE(e.ci_lo && e.ci_hi);
    ASSERT_GT(*e.ci_hi, *e.ci_lo);
    zero_events += e.value == 0.0;
    covered += Covers(e, truth);
    // A hole's own ppm: Wilson over its 640 samples, u never 0.
    const Estimate hole = Capability(s, CapabilityFigure::kPpmOutOfSpec, 0, 1, 0.95);
    ASSERT_TRUE(hole.u);
    ASSERT_GT(*hole.u, 0.0);
  }
  EXPECT_GT(zero_events, kSeeds / 2);
  EXPECT_GE(static_cast<double>(covered) / kSeeds, 0.95);
}

TEST(UncertaintyCoverage, LongPanelTailQuantiles) {
  // 200 samples a batch (2000 values: 20 beyond the p99, 5.4 beyond the
  // p9973, enough for batch means). 200 seeds: the binomial sd of the
  // coverage is 1.5 %, the tolerance 3 % two of them.
  constexpr int kLongSeeds = 200;
  Tally tallies[] = {{"panel p99", kSigma * NormalQuantile(0.995)},
                     {"panel p9973", kSigma * NormalQuantile(0.5 * (1.0 + 0.9973))}};
  for (int seed = 1; seed <= kLongSeeds; ++seed) {
    const RunStatistics s = RunSeed(static_cast<std::uint64_t>(seed), 6400);
    tallies[0].Add(PanelQuantile(s, Stage::kCompensated, Metric::kPositionInplane, 2, 0.95));
    tallies[1].Add(PanelQuantile(s, Stage::kCompensated, Metric::kPositionInplane, 3, 0.95));
  }
  for (const Tally& t : tallies) t.Check(kLongSeeds);
}

TEST(UncertaintyCoverage, PanelConformanceUncertaintyExceedsTheNaiveBinomial) {
  // The holes of a sample share its offset: the 6400 hole-samples are worth
  // fewer independent trials, and batch means over whole samples say so.
  // With the shared part dominant (sigma_s = 4 sigma_e; the total sigma and
  // so the conformance unchanged) a sample's holes mostly conform or fail
  // together: the indicator's intra-sample correlation is well above 0.3,
  // the design effect 1 + (10 - 1) rho above 3.7, the true u above 1.9x the
  // binomial one. 1.5x leaves room for the batch estimate's own spread
  // (relative sd 1 / sqrt(2 * 31) = 13 %).
  const Model correlated{kSigma * 4.0 / std::sqrt(17.0), kSigma / std::sqrt(17.0)};
  const RunStatistics s = RunSeed(12345, kSamples, correlated);
  const HoleCounts counts = s.PanelCounts();
  const Estimate naive = PercentOfIid(counts.conforming, counts.attempts, 0.95);
  const Estimate batched = HolesConformancePct(s, 0.95);
  ASSERT_TRUE(naive.u && batched.u);
  EXPECT_GT(*batched.u, 1.5 * *naive.u) << *batched.u << " vs " << *naive.u;
}

TEST(UncertaintyCoverage, TooFewSamplesGiveNoUncertaintyRatherThanNonsense) {
  const RunStatistics s = RunSeed(7, 12);  // 12 batches of one sample
  const Estimate e = PanelMean(s, Stage::kCompensated, Metric::kPositionInplane, 0.95);
  EXPECT_FALSE(e.u);
  EXPECT_EQ(e.flag, "fewer_than_20_batches");
  EXPECT_FALSE(HoleMean(s, 0, Metric::kPositionInplane, 0.95).u);
}

}  // namespace
}  // namespace posebudget
