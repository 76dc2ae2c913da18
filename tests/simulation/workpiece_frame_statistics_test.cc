// With only the reference-hole manufacturing error on, the Monte Carlo
// standard deviation of the workpiece frame's error at each drill hole must
// match the first-order (linearised best-fit) prediction.
#include <gtest/gtest.h>

#include <cmath>

#include "geometry/rigid_fit_covariance.h"
#include "simulation/monte_carlo.h"
#include "study/config/study.h"

namespace posebudget {
namespace {

TEST(WorkpieceFrameStatistics, StandardDeviationMatchesTheLinearisedBestFit) {
  const Study study = LoadStudy(std::string(POSEBUDGET_SOURCE_DIR) + "/studies/baseline.yaml");
  const InverseKinematics ik = MakeInverseKinematics(study);
  SourceMask sources = AllSourcesOff();
  sources[static_cast<int>(ErrorSource::kReferenceHoles)] = true;
  SampleSimulator simulator(study.cell, study.errors, sources, study.compensation, ik);

  // Prediction: each hole's error is in its tangent plane with the exact
  // per-component variance of the truncated ("max") distribution.
  const auto& refs = study.cell.workpiece.reference_holes;
  const Mat3 r = study.cell.w_T_o.linear();
  const double sd = study.errors.reference_hole_mm.ComponentStandardDeviation(2);
  PointSet design(3, static_cast<Eigen::Index>(refs.size()));
  std::vector<Mat3> covariances;
  for (std::size_t i = 0; i < refs.size(); ++i) {
    design.col(static_cast<Eigen::Index>(i)) = refs[i].position_mm;
    const Vec3 n = r * refs[i].normal;
    covariances.push_back(sd * sd * (Mat3::Identity() - n * n.transpose()));
  }

  constexpr int kSamples = 20000;
  const auto& holes = study.cell.workpiece.drill_holes;
  std::vector<double> sum(holes.size()), sum2(holes.size()), sum4(holes.size());
  SampleResult result;
  for (int i = 0; i < kSamples; ++i) {
    simulator.Run(SampleAddress::ForSample(study.seed, i), &result);
    ASSERT_TRUE(result.calibrated);
    for (std::size_t h = 0; h < holes.size(); ++h) {
      // Signed, along the hole normal: linear in the reference-hole errors.
      const double x = result.holes[h].workpiece_frame_error.position_normal_mm;
      sum[h] += x;
      sum2[h] += x * x;
      sum4[h] += x * x * x * x;
    }
  }
  for (std::size_t h = 0; h < holes.size(); ++h) {
    const Vec3 n = r * holes[h].o_T_h.linear().col(2);
    const double predicted = std::sqrt(
        n.dot(RigidFitPointCovariance(design, r, covariances, holes[h].o_T_h.translation()) * n));
    const double mean = sum[h] / kSamples;
    const double variance = sum2[h] / kSamples - mean * mean;
    // SE of the sample variance: sqrt((mu4 - sigma^4) / n), mu4 estimated
    // (the mean is 0 by symmetry, so raw moments serve); for the sd, half of
    // that relative. 5 SE: a false alarm below 1e-6 per hole.
    const double mu4 = sum4[h] / kSamples;
    const double se_sd =
        0.5 * std::sqrt((mu4 - variance * variance) / kSamples) / std::sqrt(variance);
    EXPECT_NEAR(std::sqrt(variance), predicted, 5.0 * se_sd) << holes[h].id;
    EXPECT_NEAR(mean, 0.0, 5.0 * std::sqrt(variance / kSamples)) << holes[h].id;
  }
}

}  // namespace
}  // namespace posebudget
