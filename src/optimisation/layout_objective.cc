#include "optimisation/layout_objective.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace posebudget {
namespace {

constexpr double kSqrt2OverPi = 0.79788456080286535588;  // sqrt(2 / pi)

// The magnitude's CDF and density of an isotropic Gaussian with mean square
// `ms` in 2 (Rayleigh) or 3 (Maxwell) dimensions.
void MagnitudeCdf(double x, double ms, int dimensions, double* cdf, double* pdf) {
  if (dimensions == 2) {
    const double e = std::exp(-x * x / ms);
    *cdf = 1.0 - e;
    *pdf = 2.0 * x / ms * e;
    return;
  }
  const double sigma = std::sqrt(ms / 3.0);
  const double t = x / sigma;
  const double e = std::exp(-0.5 * t * t);
  *cdf = std::erf(t / std::sqrt(2.0)) - kSqrt2OverPi * t * e;
  *pdf = kSqrt2OverPi * t * t / sigma * e;
}

}  // namespace

Mat3 ReferencePointErrorModel::WorldCovariance(const Vec3& position_o_mm,
                                               const Vec3& normal_o) const {
  const Vec3 n = w_T_o.linear() * normal_o;
  const double m2 = manufacturing_sd_mm * manufacturing_sd_mm;
  const double a2 = adapter_sd_mm * adapter_sd_mm;
  return m2 * (Mat3::Identity() - n * n.transpose()) + a2 * Mat3::Identity() +
         tracker.WorldCovariance(w_T_o * position_o_mm);
}

Mat3 ReferencePointErrorModel::DesignCovariance(const Vec3& position_o_mm,
                                                const Vec3& normal_o) const {
  const Mat3& r = w_T_o.linear();
  return r.transpose() * WorldCovariance(position_o_mm, normal_o) * r;
}

const char* LayoutObjectiveName(LayoutObjectiveKind kind) {
  switch (kind) {
    case LayoutObjectiveKind::kWorstHole:
      return "worst_hole";
    case LayoutObjectiveKind::kMeanHole:
      return "mean";
    case LayoutObjectiveKind::kPanelP95:
      return "p95";
  }
  return "?";
}

const char* FrameErrorComponentName(FrameErrorComponent component) {
  return component == FrameErrorComponent::kInPlane ? "inplane" : "3d";
}

LayoutObjective::LayoutObjective(const std::vector<DrillHole>& drill_holes,
                                 ReferencePointErrorModel model, LayoutObjectiveKind kind,
                                 FrameErrorComponent component)
    : holes_(3, static_cast<Eigen::Index>(drill_holes.size())),
      normals_(3, static_cast<Eigen::Index>(drill_holes.size())),
      model_(std::move(model)),
      kind_(kind),
      component_(component),
      mean_squares_(2 * drill_holes.size()) {
  if (drill_holes.empty()) throw std::invalid_argument("LayoutObjective: no drill holes");
  for (std::size_t h = 0; h < drill_holes.size(); ++h) {
    holes_.col(static_cast<Eigen::Index>(h)) = drill_holes[h].o_T_h.translation();
    normals_.col(static_cast<Eigen::Index>(h)) = drill_holes[h].o_T_h.linear().col(2);
  }
}

bool LayoutObjective::MeanSquares(const std::vector<Vec3>& positions,
                                  const std::vector<Mat3>& covariances, double* per_hole) const {
  const Eigen::Index k = static_cast<Eigen::Index>(positions.size());
  if (k < 3) return false;
  points_.resize(3, k);
  for (Eigen::Index i = 0; i < k; ++i) points_.col(i) = positions[static_cast<std::size_t>(i)];
  Mat6 c;
  try {
    c = RigidFitCovariance(points_, Mat3::Identity(), covariances);
  } catch (const std::invalid_argument&) {
    return false;  // (nearly) collinear: no frame
  }
  const Vec3 centroid = points_.rowwise().mean();
  const Mat3 ctt = c.topLeftCorner<3, 3>();
  const Mat3 ctq = c.topRightCorner<3, 3>();
  const Mat3 cqq = c.bottomRightCorner<3, 3>();
  const Mat3 cqt = ctq.transpose();
  const Vec3 w(cqt(1, 2) - cqt(2, 1), cqt(2, 0) - cqt(0, 2), cqt(0, 1) - cqt(1, 0));
  const double tr_tt = ctt.trace(), tr_qq = cqq.trace();
  const Eigen::Index holes = holes_.cols();
  for (Eigen::Index h = 0; h < holes; ++h) {
    const Vec3 r = holes_.col(h) - centroid;
    const double ms3 = tr_tt - 2.0 * r.dot(w) + r.squaredNorm() * tr_qq - r.dot(cqq * r);
    const Vec3 n = normals_.col(h);
    const Vec3 m = n.cross(r);
    const double normal_part = n.dot(ctt * n) - 2.0 * n.dot(ctq * m) + m.dot(cqq * m);
    per_hole[h] = std::max(0.0, ms3);
    per_hole[holes + h] = std::max(0.0, ms3 - normal_part);
  }
  return true;
}

double LayoutObjective::Aggregate(const double* mean_squares) const {
  const int holes = hole_count();
  const double* ms = component_ == FrameErrorComponent::k3d ? mean_squares : mean_squares + holes;
  switch (kind_) {
    case LayoutObjectiveKind::kWorstHole:
      return std::sqrt(*std::max_element(ms, ms + holes));
    case LayoutObjectiveKind::kMeanHole: {
      double sum = 0.0;
      for (int h = 0; h < holes; ++h) sum += std::sqrt(ms[h]);
      return sum / holes;
    }
    case LayoutObjectiveKind::kPanelP95:
      return IsotropicMixtureQuantile(ms, holes, component_ == FrameErrorComponent::k3d ? 3 : 2,
                                      0.95);
  }
  return kDegenerateLayoutObjective;
}

double LayoutObjective::EvaluateWithCovariances(const std::vector<Vec3>& positions,
                                                const std::vector<Mat3>& covariances) const {
  if (!MeanSquares(positions, covariances, mean_squares_.data())) {
    return kDegenerateLayoutObjective;
  }
  return Aggregate(mean_squares_.data());
}

double LayoutObjective::Evaluate(const std::vector<Vec3>& positions,
                                 const std::vector<Vec3>& normals) const {
  covariances_.resize(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) {
    covariances_[i] = model_.DesignCovariance(positions[i], normals[i]);
  }
  return EvaluateWithCovariances(positions, covariances_);
}

bool LayoutObjective::HoleRms(const std::vector<Vec3>& positions, const std::vector<Vec3>& normals,
                              double* rms) const {
  covariances_.resize(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) {
    covariances_[i] = model_.DesignCovariance(positions[i], normals[i]);
  }
  if (!MeanSquares(positions, covariances_, mean_squares_.data())) return false;
  const int holes = hole_count();
  const double* ms =
      component_ == FrameErrorComponent::k3d ? mean_squares_.data() : mean_squares_.data() + holes;
  for (int h = 0; h < holes; ++h) rms[h] = std::sqrt(ms[h]);
  return true;
}

bool LayoutObjective::HoleMeanSquares(const std::vector<Vec3>& positions,
                                      const std::vector<Vec3>& normals,
                                      std::vector<double>* mean_square_3d,
                                      std::vector<double>* mean_square_inplane) const {
  std::vector<Mat3> covariances;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    covariances.push_back(model_.DesignCovariance(positions[i], normals[i]));
  }
  std::vector<double> both(2 * static_cast<std::size_t>(hole_count()));
  if (!MeanSquares(positions, covariances, both.data())) return false;
  mean_square_3d->assign(both.begin(), both.begin() + hole_count());
  mean_square_inplane->assign(both.begin() + hole_count(), both.end());
  return true;
}

double IsotropicMixtureQuantile(const double* mean_squares, int count, int dimensions, double p) {
  if (count <= 0 || !(p > 0.0 && p < 1.0) || (dimensions != 2 && dimensions != 3)) {
    throw std::invalid_argument("IsotropicMixtureQuantile: bad arguments");
  }
  // Bracket: the mixture's quantile lies between those of its narrowest and
  // widest members (its CDF lies between theirs). For the isotropic case
  // |e|^2 = ms/d * chi2_d, so x = sqrt(ms * chi2_d(p) / d); chi2_d(p) is
  // found by bisection on the member CDF itself (d = 2, 3 only).
  double lo_ms = mean_squares[0], hi_ms = mean_squares[0];
  for (int h = 1; h < count; ++h) {
    lo_ms = std::min(lo_ms, mean_squares[h]);
    hi_ms = std::max(hi_ms, mean_squares[h]);
  }
  if (hi_ms <= 0.0) return 0.0;
  // Zero-variance holes contribute 1 to the CDF at any x > 0.
  auto mixture = [&](double x, double* density) {
    double cdf = 0.0, pdf = 0.0;
    for (int h = 0; h < count; ++h) {
      if (mean_squares[h] <= 0.0) {
        cdf += 1.0;
        continue;
      }
      double c, d;
      MagnitudeCdf(x, mean_squares[h], dimensions, &c, &d);
      cdf += c;
      pdf += d;
    }
    *density = pdf / count;
    return cdf / count - p;
  };
  // Quantile of one member with mean square 1, by bisection; cached, since
  // a search asks for the same p every time.
  thread_local double cached_p = -1.0, cached_quantile = 0.0;
  thread_local int cached_dimensions = 0;
  if (cached_p != p || cached_dimensions != dimensions) {
    double a = 0.0, b = 10.0;
    for (int i = 0; i < 80; ++i) {
      const double mid = 0.5 * (a + b);
      double c, d;
      MagnitudeCdf(mid, 1.0, dimensions, &c, &d);
      (c < p ? a : b) = mid;
    }
    cached_p = p;
    cached_dimensions = dimensions;
    cached_quantile = 0.5 * (a + b);
  }
  const double unit_quantile = cached_quantile;
  double lo = lo_ms > 0.0 ? unit_quantile * std::sqrt(lo_ms) : 0.0;
  double hi = unit_quantile * std::sqrt(hi_ms);
  double x = 0.5 * (lo + hi);
  for (int iteration = 0; iteration < 50; ++iteration) {
    double density = 0.0;
    const double f = mixture(x, &density);
    if (f > 0.0) {
      hi = x;
    } else {
      lo = x;
    }
    double next = density > 0.0 ? x - f / density : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - x) <= 1e-12 * hi) return next;
    x = next;
  }
  return x;
}

}  // namespace posebudget
