#include "metrology/tracker_fit.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "io/csv_columns.h"
#include "io/input_error.h"
#include "io/input_limits.h"
#include "io/number_format.h"

namespace posebudget {
namespace {

using Vec5 = Eigen::Matrix<double, 5, 1>;
using Mat5 = Eigen::Matrix<double, 5, 5>;

constexpr int kMaxIterations = 200;
// A step that lowers the NLL by less has converged: 1e-9 of the smallest
// difference that matters (the interval threshold z^2 / 2 is about 2).
constexpr double kConvergedNll = 1e-9;
// An interval bound is where the profile NLL is within kRootNll of its
// threshold (z^2 / 2 = 1.92 at 95 %: 1e-6 of it moves the bound by less
// than 1e-6 of its standard error); at most kRootSteps regula-falsi steps.
constexpr double kRootNll = 2e-6;
constexpr int kRootSteps = 60;

// Parameters: ar, br, at, bt, si (um, um/m, um, um/m, um).
struct Observation {
  double d_m;
  double sum_um2;
  double dof;
  bool range;
};

// Variance of an observation and its gradient in the parameters.
double Variance(const Vec5& t, const Observation& o, Vec5* gradient) {
  const int a = o.range ? 0 : 2;
  const double s = t[a] + t[a + 1] * o.d_m;
  gradient->setZero();
  (*gradient)[a] = 2.0 * s;
  (*gradient)[a + 1] = 2.0 * s * o.d_m;
  (*gradient)[4] = 2.0 * t[4];
  return s * s + t[4] * t[4];
}

double NegativeLogLikelihood(const Vec5& t, const std::vector<Observation>& obs) {
  double nll = 0.0;
  Vec5 g;
  for (const Observation& o : obs) {
    const double v = Variance(t, o, &g);
    if (!(v > 0.0)) return INFINITY;
    nll += 0.5 * (o.dof * std::log(v) + o.sum_um2 / v);
  }
  return nll;
}

// Gradient of the NLL and the expected (Fisher) information.
void Score(const Vec5& t, const std::vector<Observation>& obs, Vec5* gradient, Mat5* information) {
  gradient->setZero();
  information->setZero();
  Vec5 g;
  for (const Observation& o : obs) {
    const double v = Variance(t, o, &g);
    *gradient += (0.5 * o.dof / v - 0.5 * o.sum_um2 / (v * v)) * g;
    *information += (0.5 * o.dof / (v * v)) * g * g.transpose();
  }
}

// Sigma = a + b d fitted (weighted least squares) to per-point sigmas.
void LineFit(const std::vector<Observation>& obs, bool range, double floor_um2, double* a,
             double* b) {
  Eigen::Matrix2d n = Eigen::Matrix2d::Zero();
  Eigen::Vector2d r = Eigen::Vector2d::Zero();
  for (const Observation& o : obs) {
    if (o.range != range) continue;
    const double sigma = std::sqrt(std::max(o.sum_um2 / o.dof - floor_um2, 0.1 * o.sum_um2 / o.dof));
    const Eigen::Vector2d x(1.0, o.d_m);
    n += o.dof * x * x.transpose();
    r += o.dof * sigma * x;
  }
  const Eigen::Vector2d c = n.ldlt().solve(r);
  *a = c[0];
  *b = c[1];
}

// A start: the in-situ variance a quarter of the smallest one seen.
Vec5 StartingPoint(const std::vector<Observation>& obs) {
  double smallest = INFINITY;
  for (const Observation& o : obs) smallest = std::min(smallest, o.sum_um2 / o.dof);
  const double floor_um2 = 0.25 * smallest;
  Vec5 t;
  LineFit(obs, true, floor_um2, &t[0], &t[1]);
  LineFit(obs, false, floor_um2, &t[2], &t[3]);
  t[4] = std::sqrt(floor_um2);
  return t;
}

std::vector<Observation> Observations(const std::vector<PointScatter>& points) {
  std::vector<Observation> obs;
  for (const PointScatter& p : points) {
    const double dof = p.repeats - 1.0;
    obs.push_back({p.distance_m, p.beam_sum_um2, dof, true});
    obs.push_back({p.distance_m, p.transverse_sum_um2, 2.0 * dof, false});
  }
  return obs;
}

void CheckSpread(const std::vector<PointScatter>& points) {
  std::vector<double> d;
  for (const PointScatter& p : points) {
    if (p.repeats < 2) throw InputError("tracker-fit: a point needs at least 2 measurements");
    if (!(p.beam_sum_um2 > 0.0) || !(p.transverse_sum_um2 > 0.0)) {
      throw InputError("tracker-fit: a point's measurements do not scatter (identical repeats): "
                       "there is no noise to fit");
    }
    d.push_back(p.distance_m);
  }
  std::sort(d.begin(), d.end());
  int distinct = d.empty() ? 0 : 1;
  for (std::size_t i = 1, last = 0; i < d.size(); ++i) {
    if (d[i] > 1.1 * d[last]) {
      ++distinct;
      last = i;
    }
  }
  if (distinct < 3) {
    throw InputError("tracker-fit: the points lie at " + std::to_string(distinct) +
                     " distinct distances (10 % apart); telling a + b d from the in-situ term "
                     "needs at least 3, well spread");
  }
}

// Fisher scoring with Levenberg-Marquardt damping from `t`, parameter
// `fixed` (or none: -1) held. Returns the smallest NLL found.
double Minimise(const std::vector<Observation>& obs, int fixed, Vec5* t, int* iterations) {
  double nll = NegativeLogLikelihood(*t, obs);
  double damping = 1e-3;
  Vec5 gradient;
  Mat5 information;
  int i = 0;
  for (; i < kMaxIterations; ++i) {
    Score(*t, obs, &gradient, &information);
    if (fixed >= 0) {
      gradient[fixed] = 0.0;
      information.row(fixed).setZero();
      information.col(fixed).setZero();
      information(fixed, fixed) = 1.0;
    }
    Mat5 damped = information;
    damped.diagonal() *= 1.0 + damping;
    damped.diagonal().array() += 1e-12 * information.diagonal().maxCoeff();
    const Vec5 next = *t - damped.ldlt().solve(gradient);
    const double next_nll = NegativeLogLikelihood(next, obs);
    if (next_nll <= nll) {
      const bool done = nll - next_nll < kConvergedNll;
      *t = next;
      nll = next_nll;
      damping = std::max(1e-6, damping / 10.0);
      if (done) break;
    } else {
      damping *= 10.0;
      if (damping > 1e12) break;
    }
  }
  if (iterations) *iterations = i;
  return nll;
}

// Where the profile NLL of parameter `i` rises `rise` above its minimum
// `nll` at `best`, on the side `direction` (+1 or -1): bracketed by
// doubling steps of `step`, then bisected. The in-situ term stops at 0
// (the likelihood is even in it); a side that never rises is unbounded.
double ProfileBound(const std::vector<Observation>& obs, const Vec5& best, double nll, int i,
                    double step, double direction, double rise) {
  Vec5 t = best;
  const auto excess = [&](double value) {
    // From the best fit and from each term's constant reversed (a + b d
    // crossing zero is another branch of the likelihood).
    double lowest = INFINITY;
    // From the last point's solution (warm) and from the best fit, each
    // also with either term's constant reversed.
    const Vec5 from = t;
    for (int start = 0; start < 6; ++start) {
      Vec5 s = start < 3 ? from : best;
      if (start % 3 > 0) s[2 * (start % 3 - 1)] = -s[2 * (start % 3 - 1)];
      s[i] = value;
      const double got = Minimise(obs, i, &s, nullptr);
      if (got < lowest) {
        lowest = got;
        t = s;
      }
    }
    return lowest - nll - rise;
  };
  double inside = best[i], outside = best[i];
  double f_inside = -rise, f_outside = 0.0;
  bool bracketed = false;
  for (int k = 0; k < 40 && !bracketed; ++k) {
    outside = best[i] + direction * step * std::ldexp(1.0, k);
    if (i == 4 && outside < 0.0) outside = 0.0;  // the in-situ term is even
    f_outside = excess(outside);
    bracketed = f_outside > 0.0;
    if (!bracketed) {
      if (outside == 0.0 && i == 4) return 0.0;
      inside = outside;
      f_inside = f_outside;
    }
  }
  if (!bracketed) return direction * INFINITY;
  // Regula falsi, Illinois variant: superlinear, and the bracket holds.
  int side = 0;
  for (int k = 0; k < kRootSteps; ++k) {
    const double x = outside - f_outside * (outside - inside) / (f_outside - f_inside);
    const double f = excess(x);
    if (std::abs(f) < kRootNll) return x;
    if (f > 0.0) {
      outside = x;
      f_outside = f;
      if (side == 1) f_inside *= 0.5;
      side = 1;
    } else {
      inside = x;
      f_inside = f;
      if (side == -1) f_outside *= 0.5;
      side = -1;
    }
  }
  return 0.5 * (inside + outside);
}

}  // namespace

std::vector<FixedPointMeasurements> ReadTrackerMeasurements(const std::string& path,
                                                            char separator) {
  const CsvColumnTable t(path, separator, {"station", "point", "x", "y", "z"},
                         {"station_x", "station_y", "station_z"}, "tracker measurements");
  const bool has_station = t.Has("station_x") || t.Has("station_y") || t.Has("station_z");
  if (has_station && !(t.Has("station_x") && t.Has("station_y") && t.Has("station_z")))
    t.Fail(0, "", "a station position needs all three columns station_x, station_y, station_z");
  std::vector<FixedPointMeasurements> points;
  std::map<std::pair<std::string, std::string>, std::size_t> index;
  std::map<std::string, std::pair<Vec3, int>> stations;
  auto vec = [&](std::size_t row, const char* x, const char* y, const char* z) {
    Vec3 v(t.Number(row, x), t.Number(row, y), t.Number(row, z));
    if (v.cwiseAbs().maxCoeff() > kMaxLengthMm)
      t.Fail(row, x, "a coordinate beyond +-" + FormatNumber(kMaxLengthMm) + " mm (1 km)");
    return v;
  };
  for (std::size_t row = 0; row < t.rows(); ++row) {
    const std::string station = t.Text(row, "station"), point = t.Text(row, "point");
    if (station.empty()) t.Fail(row, "station", "the station id is empty");
    if (point.empty()) t.Fail(row, "point", "the point id is empty");
    const Vec3 at = has_station ? vec(row, "station_x", "station_y", "station_z") : Vec3::Zero();
    const auto [s, new_station] = stations.emplace(station, std::make_pair(at, t.Line(row)));
    if (!new_station && (s->second.first - at).norm() > 0.0) {
      t.Fail(row, "station_x", "this station's position differs from its first row's (line " +
                                   std::to_string(s->second.second) + ")");
    }
    const auto [it, inserted] = index.emplace(std::make_pair(station, point), points.size());
    if (inserted) points.push_back({station, point, at, {}, t.Where(row, "point")});
    FixedPointMeasurements& p = points[it->second];
    p.measured_mm.push_back(vec(row, "x", "y", "z"));
    if ((p.measured_mm.back() - at).norm() < 1.0)
      t.Fail(row, "x", "the point lies within 1 mm of its station: the beam is undefined");
  }
  for (const FixedPointMeasurements& p : points) {
    if (p.measured_mm.size() < 2) {
      throw InputError(p.where + ": this point is measured once; its scatter needs at least 2 "
                                 "measurements from the same station");
    }
  }
  return points;
}

PointScatter ScatterOf(const FixedPointMeasurements& point) {
  Vec3 mean = Vec3::Zero();
  for (const Vec3& m : point.measured_mm) mean += m;
  mean /= static_cast<double>(point.measured_mm.size());
  const Vec3 beam = (mean - point.station_mm).normalized();
  PointScatter s;
  s.repeats = static_cast<int>(point.measured_mm.size());
  s.distance_m = 1e-3 * (mean - point.station_mm).norm();
  for (const Vec3& m : point.measured_mm) {
    const Vec3 e_um = 1e3 * (m - mean);
    const double along = e_um.dot(beam);
    s.beam_sum_um2 += along * along;
    s.transverse_sum_um2 += e_um.squaredNorm() - along * along;
  }
  return s;
}

TrackerNoiseFit FitTrackerNoise(const std::vector<PointScatter>& points, double z) {
  CheckSpread(points);
  const std::vector<Observation> obs = Observations(points);
  // From the start and from each term's constant reversed: a + b d crossing
  // zero within the distances is another branch of the likelihood.
  TrackerNoiseFit fit;
  Vec5 t = StartingPoint(obs);
  double nll = INFINITY;
  for (int start = 0; start < 3; ++start) {
    Vec5 s = StartingPoint(obs);
    if (start > 0) s[2 * (start - 1)] = -s[2 * (start - 1)];
    int iterations = 0;
    const double got = Minimise(obs, -1, &s, &iterations);
    fit.iterations += iterations;
    if (got < nll) {
      nll = got;
      t = s;
    }
  }
  Vec5 gradient;
  Mat5 information;
  Score(t, obs, &gradient, &information);
  // The likelihood is even in (a, b) of each term and in si: the signs that
  // give positive sigmas over the measured distances.
  double d_mid = 0.0;
  for (const PointScatter& p : points) d_mid += p.distance_m / static_cast<double>(points.size());
  Vec5 sign = Vec5::Ones();
  if (t[0] + t[1] * d_mid < 0.0) sign[0] = sign[1] = -1.0;
  if (t[2] + t[3] * d_mid < 0.0) sign[2] = sign[3] = -1.0;
  if (t[4] < 0.0) sign[4] = -1.0;
  t = t.cwiseProduct(sign);
  // Judged on the information scaled to a unit diagonal (the parameters'
  // units differ).
  const Vec5 scale = information.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const Mat5 scaled = scale.asDiagonal() * information * scale.asDiagonal();
  const Eigen::FullPivLU<Mat5> lu(scaled);
  if (!lu.isInvertible() || lu.rcond() < 1e-12) {
    throw InputError("tracker-fit: the measurements cannot separate the five terms (the "
                     "information matrix is singular): measure points at more distances");
  }
  const Vec5 unscale = sign.cwiseProduct(scale);
  fit.covariance = unscale.asDiagonal() * lu.inverse() * unscale.asDiagonal();
  fit.z = z;
  // Profile-likelihood intervals: the Wald ones (value +- z se) undercover
  // where the constant and the in-situ term trade off along a curved ridge
  // (their variances add).
  auto value = [&](int i) {
    const double se = std::sqrt(fit.covariance(i, i));
    const double step = se > 0.0 ? se : 1e-6;
    return FittedValue{t[i], se, ProfileBound(obs, t, nll, i, step, -1.0, 0.5 * z * z),
                       ProfileBound(obs, t, nll, i, step, 1.0, 0.5 * z * z)};
  };
  fit.range_constant_um = value(0);
  fit.range_per_m_um = value(1);
  fit.transverse_constant_um = value(2);
  fit.transverse_per_m_um = value(3);
  fit.in_situ_um = value(4);
  fit.points = static_cast<int>(points.size());
  fit.min_distance_m = INFINITY;
  for (const PointScatter& p : points) {
    fit.measurements += p.repeats;
    fit.min_distance_m = std::min(fit.min_distance_m, p.distance_m);
    fit.max_distance_m = std::max(fit.max_distance_m, p.distance_m);
  }
  return fit;
}

}  // namespace posebudget
