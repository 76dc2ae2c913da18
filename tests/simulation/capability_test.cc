// Capability statistics and the spec zones, against values set by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "simulation/run_statistics.h"

namespace posebudget {
namespace {

SampleResult OneHole(double x_mm, double y_mm, double normal_mm) {
  SampleResult sample;
  sample.calibrated = true;
  sample.holes.resize(1);
  HoleResidual& r = sample.holes[0].compensated;
  r.position_x_mm = x_mm;
  r.position_y_mm = y_mm;
  r.position_normal_mm = normal_mm;
  r.position_inplane_mm = std::hypot(x_mm, y_mm);
  r.position_3d_mm = std::hypot(r.position_inplane_mm, normal_mm);
  return sample;
}

TEST(Capability, BiasSpreadPpkAndOutOfSpecCounts) {
  SpecLimits spec;
  spec.position_mm = 0.2;
  spec.countersink_min_mm = -0.05;
  spec.countersink_max_mm = 0.1;
  RunStatistics s(1, spec, HistogramResolution{}, 5);
  // Tag X: 0.05 +/- 0.1 alternately (mean 0.05, sd 0.1 * sqrt(n / (n-1)));
  // normal: 0.12 once (above the window) and -0.06 once (below), else 0.
  const int n = 100;
  for (int i = 0; i < n; ++i) {
    const double x = 0.05 + (i % 2 == 0 ? 0.1 : -0.1);
    const double normal = i == 3 ? 0.12 : i == 4 ? -0.06 : 0.0;
    s.Add(i, OneHole(x, 0.0, normal));
  }
  const AxisCapability& x = s.PanelCapability()[0];
  EXPECT_NEAR(x.moments.Mean(), 0.05, 1e-9);
  const double sd = 0.1 * std::sqrt(n / (n - 1.0));
  EXPECT_NEAR(x.moments.StandardDeviation(), sd, 1e-9);
  EXPECT_EQ(x.below + x.above, 0);
  // Ppk = min(USL - mean, mean - LSL) / (3 sd) = 0.15 / (3 sd).
  EXPECT_DOUBLE_EQ(spec.UpperLimit(0), 0.2);
  EXPECT_DOUBLE_EQ(spec.LowerLimit(0), -0.2);
  const AxisCapability& normal = s.HoleCapability(0)[2];
  EXPECT_EQ(normal.above, 1);
  EXPECT_EQ(normal.below, 1);
  EXPECT_DOUBLE_EQ(spec.LowerLimit(2), -0.05);
  EXPECT_DOUBLE_EQ(spec.UpperLimit(2), 0.1);
  // The two holes outside the countersink window do not conform; all the
  // others are within 0.15 mm radially.
  EXPECT_EQ(s.Counts(0).conforming, n - 2);
}

TEST(Capability, PerAxisZoneReplacesTheRadialOne) {
  SpecLimits radial;
  radial.position_mm = 0.2;
  SpecLimits per_axis = radial;
  per_axis.position_x_mm = 0.15;
  per_axis.position_y_mm = 0.15;
  // (0.14, 0.14): 0.198 radially, inside both zones; (0.16, 0): inside the
  // radial zone, outside the square one; (0.15, 0.15): 0.212 radially,
  // on the square's corner.
  const HoleResidual a = OneHole(0.14, 0.14, 0).holes[0].compensated;
  const HoleResidual b = OneHole(0.16, 0.0, 0).holes[0].compensated;
  const HoleResidual c = OneHole(0.15, 0.15, 0).holes[0].compensated;
  EXPECT_TRUE(radial.Conforms(a));
  EXPECT_TRUE(per_axis.Conforms(a));
  EXPECT_TRUE(radial.Conforms(b));
  EXPECT_FALSE(per_axis.Conforms(b));
  EXPECT_FALSE(radial.Conforms(c));
  EXPECT_TRUE(per_axis.Conforms(c));
  // Without a window the normal position conforms symmetrically to its limit.
  EXPECT_TRUE(radial.Conforms(OneHole(0, 0, -0.2).holes[0].compensated));
  EXPECT_FALSE(radial.Conforms(OneHole(0, 0, -0.21).holes[0].compensated));
}

}  // namespace
}  // namespace posebudget
