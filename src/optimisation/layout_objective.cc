#include "optimisation/layout_objective.h"

#include "geometry/pose_math.h"

#include <Eigen/Eigenvalues>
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

namespace {

// The mean squares at one point, from the covariance `c` of [dt; dtheta]
// with dt the translation error at a point p0 and r = x - p0 (the header's
// closed form; not clamped at 0).
void PointMeanSquares(const Mat6& c, const Vec3& r, const Vec3& n, double* ms3, double* inplane) {
  const Mat3 ctt = c.topLeftCorner<3, 3>();
  const Mat3 ctq = c.topRightCorner<3, 3>();
  const Mat3 cqq = c.bottomRightCorner<3, 3>();
  const Mat3 cqt = ctq.transpose();
  const Vec3 w(cqt(1, 2) - cqt(2, 1), cqt(2, 0) - cqt(0, 2), cqt(0, 1) - cqt(1, 0));
  *ms3 = ctt.trace() - 2.0 * r.dot(w) + r.squaredNorm() * cqq.trace() - r.dot(cqq * r);
  const Vec3 m = n.cross(r);
  *inplane = *ms3 - (n.dot(ctt * n) - 2.0 * n.dot(ctq * m) + m.dot(cqq * m));
}

// The 21 distinct entries of the symmetric 6x6 covariance the closed form
// reads: the upper triangles of the tt and qq blocks and all of tq.
constexpr int kEntryRow[21] = {0, 0, 0, 1, 1, 2, 0, 0, 0, 1, 1, 1, 2, 2, 2, 3, 3, 3, 4, 4, 5};
constexpr int kEntryCol[21] = {0, 1, 2, 1, 2, 2, 3, 4, 5, 3, 4, 5, 3, 4, 5, 3, 4, 5, 4, 5, 5};

}  // namespace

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
  const Eigen::Index holes = static_cast<Eigen::Index>(drill_holes.size());
  for (Eigen::Index h = 0; h < holes; ++h) {
    holes_.col(h) = drill_holes[static_cast<std::size_t>(h)].o_T_h.translation();
    normals_.col(h) = drill_holes[static_cast<std::size_t>(h)].o_T_h.linear().col(2);
  }
  // The closed form is linear in the covariance: its coefficients at each
  // hole are its values for the covariance with one distinct entry 1.
  anchor_ = holes_.rowwise().mean();
  features_3d_.resize(holes, 21);
  features_inplane_.resize(holes, 21);
  for (int j = 0; j < 21; ++j) {
    Mat6 basis = Mat6::Zero();
    const int row = kEntryRow[j], col = kEntryCol[j];
    basis(row, col) = 1.0;
    if ((col < 3 || row >= 3) && row != col) basis(col, row) = 1.0;  // symmetric tt, qq
    for (Eigen::Index h = 0; h < holes; ++h) {
      PointMeanSquares(basis, holes_.col(h) - anchor_, normals_.col(h), &features_3d_(h, j),
                       &features_inplane_(h, j));
    }
  }
  tracker_on_ = !model_.tracker.noise().IsOff();
  l_T_o_ = model_.tracker.w_T_l().inverse(Eigen::Isometry) * model_.w_T_o;
  o_R_l_ = model_.w_T_o.linear().transpose() * model_.tracker.w_T_l().linear();
}

// ReferencePointErrorModel::DesignCovariance with the frames composed once:
// R^T (m2 (I - R n n^T R^T)) R = m2 (I - n n^T), and the tracker's part
// R^T w_R_l S w_R_l^T R.
void LayoutObjective::FillCovariances(const std::vector<Vec3>& positions,
                                      const std::vector<Vec3>& normals) const {
  covariances_.resize(positions.size());
  const double m2 = model_.manufacturing_sd_mm * model_.manufacturing_sd_mm;
  const double a2 = model_.adapter_sd_mm * model_.adapter_sd_mm;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const Vec3& n = normals[i];
    Mat3 c = -m2 * (n * n.transpose());
    c.diagonal().array() += m2 + a2;
    if (tracker_on_) {
      c.noalias() +=
          o_R_l_ * model_.tracker.StationCovariance(l_T_o_ * positions[i]) * o_R_l_.transpose();
    }
    covariances_[i] = c;
  }
}

// RigidFitCovariance (geometry/rigid_fit_covariance.h) with the rotation I,
// in fixed-size blocks: with q_i = p_i - c and the inertia A,
//   Ctt = sum S_i / k^2,  Ctq = (sum S_i [q_i]x^T) A^-1 / k,
//   Cqq = A^-1 (sum [q_i]x S_i [q_i]x^T) A^-1,
// then moved from the layout's centroid c to the anchor (dt_a = dt - [a - c]x
// dtheta).
bool LayoutObjective::MeanSquares(const std::vector<Vec3>& positions,
                                  const std::vector<Mat3>& covariances, double* ms_3d,
                                  double* ms_inplane) const {
  const std::size_t k = positions.size();
  if (k < 3 || covariances.size() != k) return false;
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& p : positions) centroid += p;
  centroid /= static_cast<double>(k);
  Mat3 inertia = Mat3::Zero();
  for (const Vec3& p : positions) {
    const Vec3 q = p - centroid;
    inertia.noalias() -= q * q.transpose();
    inertia.diagonal().array() += q.squaredNorm();
  }
  // Degenerate as RigidFitCovariance has it: smallest eigenvalue of A at or
  // below 1e-12 times the largest. Cheaply sure when det / (sum of the
  // principal 2x2 minors) (<= the smallest) exceeds 1e-12 trace (>= the
  // largest); otherwise the eigenvalues decide.
  const Mat3& a = inertia;
  const double c00 = a(1, 1) * a(2, 2) - a(1, 2) * a(1, 2);
  const double c11 = a(0, 0) * a(2, 2) - a(0, 2) * a(0, 2);
  const double c22 = a(0, 0) * a(1, 1) - a(0, 1) * a(0, 1);
  const double c01 = a(0, 2) * a(1, 2) - a(0, 1) * a(2, 2);
  const double c02 = a(0, 1) * a(1, 2) - a(0, 2) * a(1, 1);
  const double c12 = a(0, 1) * a(0, 2) - a(0, 0) * a(1, 2);
  const double det = a(0, 0) * c00 + a(0, 1) * c01 + a(0, 2) * c02;
  Mat3 inverse;
  if (det > 1.01e-12 * a.trace() * (c00 + c11 + c22)) {
    inverse << c00, c01, c02, c01, c11, c12, c02, c12, c22;
    inverse /= det;
  } else {
    const Eigen::SelfAdjointEigenSolver<Mat3> eigen(inertia);
    const Vec3 lambda = eigen.eigenvalues();             // ascending
    if (!(lambda[0] > 1e-12 * lambda[2])) return false;  // (nearly) collinear: no frame
    inverse = eigen.eigenvectors() * lambda.cwiseInverse().asDiagonal() *
              eigen.eigenvectors().transpose();
  }
  Mat3 sum = Mat3::Zero(), cross = Mat3::Zero(), rotational = Mat3::Zero();
  for (std::size_t i = 0; i < k; ++i) {
    const Mat3 skew = Skew(positions[i] - centroid);
    const Mat3 s_skew_t = covariances[i] * skew.transpose();
    sum += covariances[i];
    cross += s_skew_t;
    rotational.noalias() += skew * s_skew_t;
  }
  const double inv_k = 1.0 / static_cast<double>(k);
  const Mat3 cqq = inverse * rotational * inverse;
  const Mat3 ctq = inv_k * cross * inverse;
  const Mat3 d = Skew(anchor_ - centroid);
  const Mat3 ctq_a = ctq - d * cqq;
  const Mat3 ctt_a = (inv_k * inv_k) * sum - ctq * d.transpose() - d * ctq_a.transpose();
  Eigen::Matrix<double, 21, 1> entries;
  entries << ctt_a(0, 0), ctt_a(0, 1), ctt_a(0, 2), ctt_a(1, 1), ctt_a(1, 2), ctt_a(2, 2),
      ctq_a(0, 0), ctq_a(0, 1), ctq_a(0, 2), ctq_a(1, 0), ctq_a(1, 1), ctq_a(1, 2), ctq_a(2, 0),
      ctq_a(2, 1), ctq_a(2, 2), cqq(0, 0), cqq(0, 1), cqq(0, 2), cqq(1, 1), cqq(1, 2), cqq(2, 2);
  const Eigen::Index holes = holes_.cols();
  if (ms_3d != nullptr) {
    Eigen::Map<Eigen::VectorXd> out(ms_3d, holes);
    out.noalias() = features_3d_ * entries;
    out = out.cwiseMax(0.0);
  }
  if (ms_inplane != nullptr) {
    Eigen::Map<Eigen::VectorXd> out(ms_inplane, holes);
    out.noalias() = features_inplane_ * entries;
    out = out.cwiseMax(0.0);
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
  double* ms = mean_squares_.data();
  const bool is_3d = component_ == FrameErrorComponent::k3d;
  if (!MeanSquares(positions, covariances, is_3d ? ms : nullptr,
                   is_3d ? nullptr : ms + hole_count())) {
    return kDegenerateLayoutObjective;
  }
  return Aggregate(ms);
}

double LayoutObjective::Evaluate(const std::vector<Vec3>& positions,
                                 const std::vector<Vec3>& normals) const {
  FillCovariances(positions, normals);
  return EvaluateWithCovariances(positions, covariances_);
}

bool LayoutObjective::HoleRms(const std::vector<Vec3>& positions, const std::vector<Vec3>& normals,
                              double* rms) const {
  FillCovariances(positions, normals);
  const bool is_3d = component_ == FrameErrorComponent::k3d;
  if (!MeanSquares(positions, covariances_, is_3d ? rms : nullptr, is_3d ? nullptr : rms)) {
    return false;
  }
  for (int h = 0; h < hole_count(); ++h) rms[h] = std::sqrt(rms[h]);
  return true;
}

bool LayoutObjective::HoleMeanSquares(const std::vector<Vec3>& positions,
                                      const std::vector<Vec3>& normals,
                                      std::vector<double>* mean_square_3d,
                                      std::vector<double>* mean_square_inplane) const {
  FillCovariances(positions, normals);
  double* ms = mean_squares_.data();
  if (!MeanSquares(positions, covariances_, ms, ms + hole_count())) return false;
  mean_square_3d->assign(ms, ms + hole_count());
  mean_square_inplane->assign(ms + hole_count(), ms + 2 * hole_count());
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
