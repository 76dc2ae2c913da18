// Small building blocks on rigid transforms and rotations.
#pragma once

#include "geometry/types.h"

namespace posebudget {

Pose MakePose(const Mat3& rotation, const Vec3& translation);
Pose TranslationPose(const Vec3& translation);
// Rotation by `angle_rad` about the unit `axis` through the origin.
Pose RotationPose(const Vec3& axis, double angle_rad);

// Two unit vectors completing `axis` (any non-zero vector) to a right-handed
// orthonormal basis (u, v, axis/|axis|).
void OrthonormalBasis(const Vec3& axis, Vec3* u, Vec3* v);

// The rotation nearest to `m` in the Frobenius norm (polar decomposition);
// used to orthogonalise three independently fitted axis directions.
Mat3 NearestRotation(const Mat3& m);

// The frame construction of the paper's eq. (1): Z is `z_axis`, X1 an
// approximate X direction; Y = Z x X1, X = Y x Z. Both inputs need not be unit
// length. Precondition: the two are not parallel.
Mat3 FrameFromZAndApproximateX(const Vec3& z_axis, const Vec3& approximate_x);

// The cross-product matrix: Skew(v) w = v x w.
Mat3 Skew(const Vec3& v);

double DegToRad(double deg);
double RadToDeg(double rad);

}  // namespace posebudget
