// A tracker's noise from repeated measurements of fixed points: the range
// and transverse sigma as a + b * d and the isotropic in-situ term of the
// tracker model (metrology/tracker.h), each with its standard error.
//
// Each fixed point, measured n times from one station, gives its scatter
// matrix S about the mean. In the model the covariance at distance d along
// the beam direction u is
//   sr(d)^2 u u^T + st(d)^2 (I - u u^T) + si^2 I,
//   sr = ar + br d, st = at + bt d (transverse, both directions alike),
// so u^T S u is sum of n - 1 squares of variance sr^2 + si^2, and
// tr S - u^T S u of 2 (n - 1) of st^2 + si^2 (chi-square, independent). The
// fit maximises that likelihood (REML: the means are free) by Fisher
// scoring; the standard errors are the inverse Fisher information's. The in-
// situ term is told from a and b by how the variances grow with d: it needs
// points at well-spread distances (at least 3).
#pragma once

#include <string>
#include <vector>

#include "geometry/types.h"

namespace posebudget {

// One fixed point as measured from one station: the station's position in
// the coordinates of the measurements (zero in the tracker frame).
struct FixedPointMeasurements {
  std::string station;
  std::string point;
  Vec3 station_mm = Vec3::Zero();
  std::vector<Vec3> measured_mm;
  std::string where;  // file:line:column of its first row
};

// CSV with a header: station, point, x, y, z (mm, tracker frame), optional
// station_x, station_y, station_z. Rows of one (station, point) are its
// repeated measurements. InputError (file:line:column) for a malformed
// file, a point measured once, a station whose position changes, a point
// at the station.
std::vector<FixedPointMeasurements> ReadTrackerMeasurements(const std::string& path,
                                                            char separator = ',');

struct PointScatter {
  double distance_m = 0.0;
  double beam_sum_um2 = 0.0;        // u^T S u
  double transverse_sum_um2 = 0.0;  // tr S - u^T S u
  int repeats = 0;                  // n
};
PointScatter ScatterOf(const FixedPointMeasurements& point);

struct FittedValue {
  double value = 0.0;
  double standard_error = 0.0;
  // The interval at the fit's confidence: where the profile likelihood
  // ratio crosses its chi-square(1) quantile z^2.
  double lower = 0.0, upper = 0.0;
};

struct TrackerNoiseFit {
  FittedValue range_constant_um, range_per_m_um;
  FittedValue transverse_constant_um, transverse_per_m_um;
  FittedValue in_situ_um;
  Eigen::Matrix<double, 5, 5> covariance = Eigen::Matrix<double, 5, 5>::Zero();
  int points = 0;
  int measurements = 0;
  double min_distance_m = 0.0, max_distance_m = 0.0;
  int iterations = 0;
  double z = 0.0;  // the intervals' two-sided normal quantile
};

// InputError when the data cannot determine the five terms (fewer than 3
// points at distances at least 10 % apart, a point without scatter).
// `z`: the two-sided normal quantile of the intervals' confidence (1.96 for
// 95 %).
TrackerNoiseFit FitTrackerNoise(const std::vector<PointScatter>& points, double z = 1.959964);

}  // namespace posebudget
