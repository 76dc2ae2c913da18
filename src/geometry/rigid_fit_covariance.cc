#include "geometry/rigid_fit_covariance.h"

#include "geometry/pose_math.h"

#include <Eigen/Eigenvalues>
#include <stdexcept>
#include <string>

namespace posebudget {
namespace {

void Check(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("RigidFitCovariance: violated precondition: " + what);
}

template <typename WeightFn>
Vec3 Centroid(const PointsRef& source, WeightFn weight) {
  Vec3 sum = Vec3::Zero();
  double total = 0.0;
  for (Eigen::Index i = 0; i < source.cols(); ++i) {
    sum += weight(i) * source.col(i);
    total += weight(i);
  }
  return sum / total;
}

// Cov of [dt; dtheta] = sum_i G_i Sigma_i G_i^T with
// G_i = w_i [I / W; A^-1 [q_i]x] (see the header for the derivation).
template <typename WeightFn>
Mat6 Covariance(const PointsRef& source, const Mat3& rotation, const std::vector<Mat3>& sigmas,
                WeightFn weight) {
  const Eigen::Index n = source.cols();
  Check(static_cast<Eigen::Index>(sigmas.size()) == n, "one covariance per point");
  Check(n >= 3, "at least 3 points");
  const Vec3 c = Centroid(source, weight);
  double total = 0.0;
  Mat3 inertia = Mat3::Zero();
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec3 q = rotation * (source.col(i) - c);
    inertia += weight(i) * (q.squaredNorm() * Mat3::Identity() - q * q.transpose());
    total += weight(i);
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> eigen(inertia);
  const Vec3 lambda = eigen.eigenvalues();  // ascending
  Check(lambda[0] > 1e-12 * lambda[2], "points not (nearly) collinear; inertia eigenvalues " +
                                           std::to_string(lambda[0]) + " and " +
                                           std::to_string(lambda[2]));
  const Mat3 inertia_inverse =
      eigen.eigenvectors() * lambda.cwiseInverse().asDiagonal() * eigen.eigenvectors().transpose();

  Mat6 covariance = Mat6::Zero();
  Eigen::Matrix<double, 6, 3> g;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double w = weight(i);
    if (w == 0.0) continue;
    const Vec3 q = rotation * (source.col(i) - c);
    g.topRows<3>() = (w / total) * Mat3::Identity();
    g.bottomRows<3>() = w * inertia_inverse * Skew(q);
    covariance.noalias() += g * sigmas[i] * g.transpose();
  }
  // Symmetric by construction up to rounding; make it exactly so.
  return 0.5 * (covariance + covariance.transpose());
}

Mat3 AtPoint(const Mat6& covariance, const Mat3& rotation, const Vec3& centroid,
             const Vec3& query) {
  // dx = dt + dtheta x r = dt - [r]x dtheta, r = R0 (x - c).
  Eigen::Matrix<double, 3, 6> h;
  h.leftCols<3>() = Mat3::Identity();
  h.rightCols<3>() = -Skew(rotation * (query - centroid));
  const Mat3 out = h * covariance * h.transpose();
  return 0.5 * (out + out.transpose());
}

void CheckWeights(const PointsRef& source, const Eigen::Ref<const Eigen::VectorXd>& weights) {
  Check(weights.size() == source.cols(), "one weight per point");
  Check(weights.allFinite() && (weights.array() >= 0.0).all(), "weights finite and >= 0");
  Check((weights.array() > 0.0).count() >= 3, "at least 3 positive weights");
}

constexpr auto kUnitWeight = [](Eigen::Index) { return 1.0; };

}  // namespace

Mat6 RigidFitCovariance(const PointsRef& source_points, const Mat3& rotation,
                        const std::vector<Mat3>& point_covariances) {
  return Covariance(source_points, rotation, point_covariances, kUnitWeight);
}

Mat3 RigidFitPointCovariance(const PointsRef& source_points, const Mat3& rotation,
                             const std::vector<Mat3>& point_covariances,
                             const Vec3& query_point_in_source_frame) {
  return AtPoint(RigidFitCovariance(source_points, rotation, point_covariances), rotation,
                 RigidFitCentroid(source_points), query_point_in_source_frame);
}

Mat6 RigidFitCovarianceWeighted(const PointsRef& source_points, const Mat3& rotation,
                                const std::vector<Mat3>& point_covariances,
                                const Eigen::Ref<const Eigen::VectorXd>& weights) {
  CheckWeights(source_points, weights);
  return Covariance(source_points, rotation, point_covariances,
                    [&weights](Eigen::Index i) { return weights[i]; });
}

Mat3 RigidFitPointCovarianceWeighted(const PointsRef& source_points, const Mat3& rotation,
                                     const std::vector<Mat3>& point_covariances,
                                     const Eigen::Ref<const Eigen::VectorXd>& weights,
                                     const Vec3& query_point_in_source_frame) {
  return AtPoint(RigidFitCovarianceWeighted(source_points, rotation, point_covariances, weights),
                 rotation, RigidFitCentroidWeighted(source_points, weights),
                 query_point_in_source_frame);
}

Vec3 RigidFitCentroid(const PointsRef& source_points) {
  Check(source_points.cols() >= 1, "at least 1 point");
  return Centroid(source_points, kUnitWeight);
}

Vec3 RigidFitCentroidWeighted(const PointsRef& source_points,
                              const Eigen::Ref<const Eigen::VectorXd>& weights) {
  CheckWeights(source_points, weights);
  return Centroid(source_points, [&weights](Eigen::Index i) { return weights[i]; });
}

}  // namespace posebudget
