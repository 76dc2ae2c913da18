#include "support/test_geometry.h"

#include <cmath>

namespace posebudget::testing {

double UniformReal(Rng& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

Vec3 RandomUnitVector(Rng& rng) {
  std::normal_distribution<double> normal;
  for (;;) {
    const Vec3 v(normal(rng), normal(rng), normal(rng));
    const double n = v.norm();
    if (n > 1e-6) return v / n;
  }
}

Mat3 RandomRotation(Rng& rng) {
  std::normal_distribution<double> normal;
  Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  q.normalize();
  return q.toRotationMatrix();
}

Pose RandomPose(Rng& rng, double translation_range_mm) {
  Pose pose = Pose::Identity();
  pose.linear() = RandomRotation(rng);
  pose.translation() = Vec3(UniformReal(rng, -translation_range_mm, translation_range_mm),
                            UniformReal(rng, -translation_range_mm, translation_range_mm),
                            UniformReal(rng, -translation_range_mm, translation_range_mm));
  return pose;
}

}  // namespace posebudget::testing
