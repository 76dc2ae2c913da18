#include "geometry/pose_math.h"

#include <Eigen/SVD>
#include <cmath>

namespace posebudget {

Pose MakePose(const Mat3& rotation, const Vec3& translation) {
  Pose pose = Pose::Identity();
  pose.linear() = rotation;
  pose.translation() = translation;
  return pose;
}

Pose TranslationPose(const Vec3& translation) { return MakePose(Mat3::Identity(), translation); }

Pose RotationPose(const Vec3& axis, double angle_rad) {
  return MakePose(Eigen::AngleAxisd(angle_rad, axis.normalized()).toRotationMatrix(), Vec3::Zero());
}

void OrthonormalBasis(const Vec3& axis, Vec3* u, Vec3* v) {
  const Vec3 a = axis.normalized();
  // Cross with the coordinate axis least aligned with `a`: well conditioned.
  const Vec3 helper = std::abs(a.x()) < 0.6   ? Vec3::UnitX()
                      : std::abs(a.y()) < 0.6 ? Vec3::UnitY()
                                              : Vec3::UnitZ();
  *u = helper.cross(a).normalized();
  *v = a.cross(*u);
}

Mat3 NearestRotation(const Mat3& m) {
  const Eigen::JacobiSVD<Mat3> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 d = Mat3::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

Mat3 FrameFromZAndApproximateX(const Vec3& z_axis, const Vec3& approximate_x) {
  const Vec3 z = z_axis.normalized();
  const Vec3 y = z.cross(approximate_x).normalized();
  const Vec3 x = y.cross(z);
  Mat3 r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = z;
  return r;
}

Mat3 Skew(const Vec3& v) {
  Mat3 m;
  m << 0.0, -v.z(), v.y(),  //
      v.z(), 0.0, -v.x(),   //
      -v.y(), v.x(), 0.0;
  return m;
}

double DegToRad(double deg) { return deg * (M_PI / 180.0); }
double RadToDeg(double rad) { return rad * (180.0 / M_PI); }

}  // namespace posebudget
