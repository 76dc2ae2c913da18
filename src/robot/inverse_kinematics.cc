#include "robot/inverse_kinematics.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "geometry/pose_math.h"

namespace posebudget {
namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

constexpr double kTwoPi = 2.0 * M_PI;

// Below this |sin(theta5)| the wrist is singular (axes 4 and 6 aligned):
// theta4 keeps the seed's value and theta6 takes up theta4 +- theta6. Fixing
// theta4 there costs at most ~2 |theta5| of orientation, i.e. < 2e-12 rad and
// < 1e-9 mm at the flange for d6 < 0.5 m, while the rounding noise of a pose
// that is exactly singular stays ~1e-15 below it.
constexpr double kWristSingularSin = 1e-12;
// Wrist centre closer than this to joint 1's axis (without a shoulder offset):
// joint 1 is free and keeps the seed's value; the position error of doing so
// is at most twice this.
constexpr double kShoulderSingularMm = 1e-9;
// A pose computed by FK at full stretch (or on joint 1's offset cylinder) can
// lie beyond the reach by rounding; up to this much it counts as on the
// boundary.
constexpr double kReachToleranceMm = 1e-9;
// IK of a pose FK'd exactly at a joint limit can land outside by rounding
// (~1e-15 rad); up to this much a joint counts as inside.
constexpr double kLimitToleranceRad = 1e-12;

// Newton (Gauss-Newton on the 6x6 geometric Jacobian, damped when needed).
// Rotation errors are weighted by this lever arm when deciding whether a step
// improved the pose: 1 mrad at ~1 m is ~1 mm, the scale of an industrial arm.
constexpr double kRotationWeightMm = 1000.0;
// A Gauss-Newton step is tried whenever it is finite and below this (any
// joint): near a wrist singularity the perturbed robot's solution can need
// joint 4 to swing by up to pi/2 from the nominal one, and the error the step
// achieves, not its size, decides whether it is kept.
constexpr double kMaxNewtonStepRad = M_PI;
// Levenberg-Marquardt damping, relative to the largest diagonal entry of the
// weighted J^T J: where it starts, and below which plain Gauss-Newton resumes.
constexpr double kInitialDampingRelative = 1e-6;
constexpr double kMinDampingRelative = 1e-12;
// When Newton from the closed form does not converge (near a singularity of
// the perturbed robot), a second attempt starts from the fixed point of
// q <- IK_nominal(T E(q)^-1), E(q) = FK_nominal(q)^-1 FK_model(q): the closed
// form then places the wrist for the model's own error. These many
// corrections (one closed form and two FK each) bring an exactly singular
// pose's failure rate from ~5 % to ~1 % (uncalibrated KR 500 errors).
constexpr int kFixedPointCorrections = 4;

// Nearest integers by truncation: std::round/floor/ceil are library calls
// without SSE4.1, and these run for every joint of every branch. Arguments
// are a few turns; anything beyond kMaxTurns (or NaN, from a bad seed) takes
// the library path, where the integer conversion would be undefined.
constexpr double kMaxTurns = 1e9;
double RoundToInteger(double x) {
  if (!(std::abs(x) < kMaxTurns)) return std::round(x);
  return static_cast<double>(static_cast<long>(x + (x >= 0.0 ? 0.5 : -0.5)));
}
double FloorToInteger(double x) {
  if (!(std::abs(x) < kMaxTurns)) return std::floor(x);
  const double t = static_cast<double>(static_cast<long>(x));
  return t > x ? t - 1.0 : t;
}
double CeilToInteger(double x) {
  if (!(std::abs(x) < kMaxTurns)) return std::ceil(x);
  const double t = static_cast<double>(static_cast<long>(x));
  return t < x ? t + 1.0 : t;
}

// The 2pi-equivalent of `q` nearest `seed` inside `limits`. Returns false when
// none lies inside; *out is then the equivalent nearest `seed`.
bool NearestEquivalent(double q, double seed, const JointLimits& limits, double* out) {
  // Fast path: q within half a turn of the seed and inside the limits is its
  // own nearest equivalent.
  if (std::abs(seed - q) <= M_PI && q >= limits.min_rad - kLimitToleranceRad &&
      q <= limits.max_rad + kLimitToleranceRad) {
    *out = q;
    return true;
  }
  constexpr double kInverseTwoPi = 1.0 / kTwoPi;
  const double k_seed = RoundToInteger((seed - q) * kInverseTwoPi);
  const double k_min = CeilToInteger((limits.min_rad - kLimitToleranceRad - q) * kInverseTwoPi);
  const double k_max = FloorToInteger((limits.max_rad + kLimitToleranceRad - q) * kInverseTwoPi);
  if (k_min > k_max) {
    *out = q + kTwoPi * k_seed;
    return false;
  }
  // |q + 2 pi k - seed| is convex in k: clamping the unconstrained optimum is optimal.
  *out = q + kTwoPi * std::clamp(k_seed, k_min, k_max);
  return true;
}

// The 2pi-equivalent of `q` nearest the middle of the limits, for messages.
double EquivalentNearestLimits(double q, const JointLimits& limits) {
  const double middle = 0.5 * (limits.min_rad + limits.max_rad);
  return q + kTwoPi * std::round((middle - q) / kTwoPi);
}

// Rz(theta) Rx(sign * 90 deg), sign = +-1: exact zeros where the structure has them.
Mat3 RzRxRightAngle(double theta, double sign) {
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  Mat3 r;
  r << c, 0.0, sign * s,  //
      s, 0.0, -sign * c,  //
      0.0, sign, 0.0;
  return r;
}

// Solves a x = b by Gaussian elimination with partial pivoting, fixed-size
// so the compiler unrolls it: Eigen's general PartialPivLU took ~12 % of a
// Solve in a profile, this about a third of that. Returns false for a
// singular or non-finite system.
bool SolveLinear6(Mat6 a, Vec6 b, Vec6* x) {
  for (int col = 0; col < 6; ++col) {
    int pivot = col;
    for (int row = col + 1; row < 6; ++row) {
      if (std::abs(a(row, col)) > std::abs(a(pivot, col))) pivot = row;
    }
    if (!(std::abs(a(pivot, col)) > 0.0)) return false;
    if (pivot != col) {
      a.row(pivot).swap(a.row(col));
      std::swap(b[pivot], b[col]);
    }
    const double inverse = 1.0 / a(col, col);
    for (int row = col + 1; row < 6; ++row) {
      const double factor = a(row, col) * inverse;
      for (int k = col + 1; k < 6; ++k) a(row, k) -= factor * a(col, k);
      b[row] -= factor * b[col];
    }
  }
  for (int row = 5; row >= 0; --row) {
    double sum = b[row];
    for (int k = row + 1; k < 6; ++k) sum -= a(row, k) * (*x)[k];
    (*x)[row] = sum / a(row, row);
  }
  return x->allFinite();
}

// log of a rotation matrix: the rotation vector w with R = exp([w]x).
// Accurate near the identity, where Newton evaluates it.
Vec3 RotationVector(const Mat3& r) {
  const Vec3 v(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));  // 2 sin(angle) axis
  const double cos_angle = 0.5 * (r.trace() - 1.0);
  if (cos_angle > -0.9) {
    const double sin_angle = 0.5 * v.norm();
    if (sin_angle == 0.0) return Vec3::Zero();
    return v * (0.5 * std::atan2(sin_angle, cos_angle) / sin_angle);
  }
  const Eigen::AngleAxisd angle_axis(r);  // robust near pi, where v vanishes
  return angle_axis.angle() * angle_axis.axis();
}

// Pose errors of `actual` against `target`: dp in mm and w in rad, both in
// the base frame, with R_target = exp([w]x) R_actual (the convention of the
// geometric Jacobian's angular rows).
struct PoseError {
  Vec6 e;  // [dp; w]
  double position_mm = 0.0;
  double orientation_rad = 0.0;
  double cost = 0.0;  // position^2 + (kRotationWeightMm * orientation)^2
};

PoseError ComputePoseError(const Pose& target, const Pose& actual) {
  PoseError error;
  error.e.head<3>() = target.translation() - actual.translation();
  error.e.tail<3>() = RotationVector(target.linear() * actual.linear().transpose());
  error.position_mm = error.e.head<3>().norm();
  error.orientation_rad = error.e.tail<3>().norm();
  const double weighted = kRotationWeightMm * error.orientation_rad;
  error.cost = error.position_mm * error.position_mm + weighted * weighted;
  return error;
}

std::string NotConvergedMessage(const IkResult& result, const IkOptions& options,
                                bool beyond_nominal_reach) {
  char message[320];
  std::snprintf(message, sizeof message,
                "%sNewton refinement stopped after %d iterations at %.3g mm, %.3g rad "
                "(tolerances %.3g mm, %.3g rad), joint 5 at %.4g deg",
                beyond_nominal_reach ? "pose beyond the nominal reach and " : "",
                result.newton_iterations, result.position_error_mm, result.orientation_error_rad,
                options.position_tolerance_mm, options.orientation_tolerance_rad,
                RadToDeg(result.q[4]));
  return message;
}

}  // namespace

const char* IkStatusToString(IkStatus status) {
  switch (status) {
    case IkStatus::kSolved:
      return "solved";
    case IkStatus::kUnreachable:
      return "unreachable";
    case IkStatus::kJointLimits:
      return "joint limits";
    case IkStatus::kNotConverged:
      return "not converged";
  }
  return "unknown";
}

InverseKinematics::InverseKinematics(const KinematicModel& nominal) : nominal_(nominal) {}

std::optional<InverseKinematics> InverseKinematics::ForModel(const KinematicModel& nominal,
                                                             std::string* why_not) {
  const auto& links = nominal.links;
  char message[256];
  auto reject = [&](int link, const char* parameter, double value, const char* unit,
                    const char* needed) -> std::optional<InverseKinematics> {
    if (why_not != nullptr) {
      std::snprintf(message, sizeof message,
                    "links[%d] (joint %d): %s = %.9g %s, but the spherical-wrist closed form "
                    "needs %s",
                    link, link + 1, parameter, value, unit, needed);
      *why_not = message;
    }
    return std::nullopt;
  };

  // alpha of links 1, 3, 4, 5 must be +-90 deg (cos = 0), of link 2 zero.
  for (int i : {0, 2, 3, 4}) {
    if (!(std::abs(std::cos(links[i].alpha_rad)) <= kStructureToleranceRad)) {
      return reject(i, "alpha", RadToDeg(links[i].alpha_rad), "deg", "+90 or -90 deg");
    }
  }
  if (!(std::abs(std::sin(links[1].alpha_rad)) <= kStructureToleranceRad &&
        std::cos(links[1].alpha_rad) > 0.0)) {
    return reject(1, "alpha", RadToDeg(links[1].alpha_rad), "deg", "0 deg (axes 2 and 3 parallel)");
  }
  for (int i = 0; i < kRobotJoints - 1; ++i) {
    if (!(std::abs(links[i].beta_rad) <= kStructureToleranceRad)) {
      return reject(i, "beta", RadToDeg(links[i].beta_rad), "deg", "0 (a nominal model)");
    }
  }
  if (!(std::abs(links[3].a_mm) <= kStructureToleranceMm)) {
    return reject(3, "a", links[3].a_mm, "mm", "0 (axes 4, 5, 6 meet in the wrist centre)");
  }
  if (!(std::abs(links[4].a_mm) <= kStructureToleranceMm)) {
    return reject(4, "a", links[4].a_mm, "mm", "0 (axes 4, 5, 6 meet in the wrist centre)");
  }
  if (!(std::abs(links[4].d_mm) <= kStructureToleranceMm)) {
    return reject(4, "d", links[4].d_mm, "mm", "0 (axes 4, 5, 6 meet in the wrist centre)");
  }
  if (!(std::abs(links[1].a_mm) > kStructureToleranceMm)) {
    return reject(1, "a", links[1].a_mm, "mm", "a non-zero upper arm");
  }
  if (!(std::hypot(links[2].a_mm, links[3].d_mm) > kStructureToleranceMm)) {
    return reject(3, "d", links[3].d_mm, "mm", "a non-zero forearm: hypot(a3, d4) > 0");
  }
  for (int i = 0; i < kRobotJoints; ++i) {
    if (!(nominal.limits[i].min_rad <= nominal.limits[i].max_rad)) {
      if (why_not != nullptr) {
        std::snprintf(message, sizeof message, "limits[%d] (joint %d): min %.9g deg > max %.9g deg",
                      i, i + 1, RadToDeg(nominal.limits[i].min_rad),
                      RadToDeg(nominal.limits[i].max_rad));
        *why_not = message;
      }
      return std::nullopt;
    }
  }

  InverseKinematics ik(nominal);
  auto sign = [](double x) { return x < 0.0 ? -1.0 : 1.0; };
  ik.s1_ = sign(std::sin(links[0].alpha_rad));
  ik.s3_ = sign(std::sin(links[2].alpha_rad));
  ik.s4_ = sign(std::sin(links[3].alpha_rad));
  ik.s5_ = sign(std::sin(links[4].alpha_rad));
  ik.a1_ = links[0].a_mm;
  ik.d1_ = links[0].d_mm;
  ik.d23_ = links[1].d_mm + links[2].d_mm;
  ik.a2_ = links[1].a_mm;
  ik.l3_ = std::hypot(links[2].a_mm, links[3].d_mm);
  ik.phi_ = std::atan2(-ik.s3_ * links[3].d_mm, links[2].a_mm);
  ik.d6_ = links[5].d_mm;
  ik.base_inverse_ = nominal.base_offset.inverse(Eigen::Isometry);
  // Link 6 is Rz(theta6) Tz(d6) * [Tx(a6) Rx(alpha6) Ry(beta6)]; the bracket is
  // constant, so it belongs to the flange offset as far as the closed form goes.
  Pose tail = Pose::Identity();
  tail.linear() = (Eigen::AngleAxisd(links[5].alpha_rad, Vec3::UnitX()) *
                   Eigen::AngleAxisd(links[5].beta_rad, Vec3::UnitY()))
                      .toRotationMatrix();
  tail.translation() = Vec3(links[5].a_mm, 0.0, 0.0);
  ik.flange_inverse_ = (tail * nominal.flange_offset).inverse(Eigen::Isometry);
  return ik;
}

IkBranches InverseKinematics::AllBranches(const Pose& b_T_f, const Joints& seed) const {
  return Branches(b_T_f, seed, 0.0, nullptr);
}

Joints InverseKinematics::ThetaOffsets() const {
  Joints offset;
  for (int i = 0; i < kRobotJoints; ++i) offset[i] = nominal_.links[i].theta_offset_rad;
  return offset;
}

IkArmFamilies InverseKinematics::ArmFamilies(const Pose& b_T_f, const Joints& seed,
                                             double reach_slack_mm, bool* beyond_reach) const {
  IkArmFamilies out;
  if (beyond_reach != nullptr) *beyond_reach = false;
  const double slack = kReachToleranceMm + reach_slack_mm;
  const Joints offset = ThetaOffsets();

  // T06 = base^-1 * bTf * flange^-1, composed by hand (rotation, translation).
  const Mat3& rb = base_inverse_.linear();
  const Mat3& rf = flange_inverse_.linear();
  out.r06 = rb * (b_T_f.linear() * rf);
  const Vec3 p06 = rb * (b_T_f.linear() * flange_inverse_.translation() + b_T_f.translation()) +
                   base_inverse_.translation();
  // Wrist centre: the flange frame (before the flange offset) is d6 along its
  // own z from the point where axes 4, 5, 6 meet.
  const Vec3 wc = p06 - d6_ * out.r06.col(2);

  // p_wc = Rz(theta1) [a1 + x', -s1 (d2 + d3), d1 + s1 y'], (x', y') the
  // planar two-link point a2 (cos t2, sin t2) + l3 (cos(t2 + t3 + phi), sin(..)).
  const double w = -s1_ * d23_;
  // sqrt(x^2 + y^2) rather than std::hypot: lengths are ~1e3 mm, far from
  // overflow, and glibc's hypot costs several times more.
  const double r = std::sqrt(wc.x() * wc.x() + wc.y() * wc.y());
  double theta1[2];
  double u[2];
  int shoulder_sign[2];
  int shoulders = 0;
  if (d23_ == 0.0 && r < kShoulderSingularMm) {
    theta1[0] = seed[0] + offset[0];
    u[0] = wc.x() * std::cos(theta1[0]) + wc.y() * std::sin(theta1[0]);
    shoulder_sign[0] = 1;
    shoulders = 1;
  } else if (r >= std::abs(w) - slack) {
    if (beyond_reach != nullptr && r < std::abs(w) - kReachToleranceMm) *beyond_reach = true;
    const double u_abs = std::sqrt(std::max(0.0, (r - std::abs(w)) * (r + std::abs(w))));
    const double azimuth = std::atan2(wc.y(), wc.x());
    const double offset_angle = std::atan2(w, u_abs);  // 0 without a shoulder offset
    for (int sign : {1, -1}) {
      if (sign < 0 && u_abs == 0.0) break;  // the two coincide on the offset cylinder
      u[shoulders] = sign * u_abs;
      // atan2(w, -u) = pi - atan2(w, u) (up to a turn, which the mapping removes)
      theta1[shoulders] = sign > 0 ? azimuth - offset_angle : azimuth - (M_PI - offset_angle);
      shoulder_sign[shoulders] = sign;
      ++shoulders;
    }
  }

  const double a2 = a2_;
  const double l3 = l3_;
  // |a2 +- l3| enter the law of cosines; the reach is the interval they span
  // (a2 may be negative in some tables).
  const double r_plus = std::abs(a2 + l3);
  const double r_minus = std::abs(a2 - l3);
  const double reach_max = std::max(r_plus, r_minus);
  const double reach_min = std::min(r_plus, r_minus);

  for (int k = 0; k < shoulders; ++k) {
    const double x = u[k] - a1_;
    const double y = s1_ * (wc.z() - d1_);
    const double distance = std::sqrt(x * x + y * y);  // joint 2's axis to the wrist centre
    if (distance > reach_max + slack || distance < reach_min - slack) continue;
    if (beyond_reach != nullptr &&
        (distance > reach_max + kReachToleranceMm || distance < reach_min - kReachToleranceMm)) {
      *beyond_reach = true;
    }
    // Law of cosines for psi = theta3 + phi, with 1 -+ cos(psi) as products of
    // length differences: accurate near full stretch, where 1 - c^2 is not.
    const double denominator = 2.0 * a2 * l3;
    const double one_minus_c =
        std::max(0.0, (r_plus - distance) * (r_plus + distance) / denominator);
    const double one_plus_c =
        std::max(0.0, (distance - r_minus) * (distance + r_minus) / denominator);
    const double cos_psi =
        std::clamp((distance * distance - a2 * a2 - l3 * l3) / denominator, -1.0, 1.0);
    const double sin_psi_abs = std::sqrt(one_minus_c * one_plus_c);
    // psi and the angle of the forearm triangle at joint 2 change sign with the elbow.
    const double psi_abs = std::atan2(sin_psi_abs, cos_psi);
    const double triangle_abs = std::atan2(l3 * sin_psi_abs, a2 + l3 * cos_psi);
    const double planar_angle = std::atan2(y, x);
    for (int elbow : {1, -1}) {
      if (elbow < 0 && sin_psi_abs == 0.0) break;  // stretched or folded: one elbow
      IkArmFamily& family = out.family[out.count++];
      family.theta[0] = theta1[k];
      family.theta[1] = planar_angle - elbow * triangle_abs;
      family.theta[2] = elbow * psi_abs - phi_;
      family.shoulder = shoulder_sign[k];
      family.elbow = elbow;
    }
  }
  return out;
}

void InverseKinematics::AddWristBranches(const IkArmFamily& family, const Mat3& r06,
                                         const Joints& seed, IkBranches* out) const {
  const Joints offset = ThetaOffsets();
  auto add_branch = [&](const double* theta, int wrist) {
    IkBranch& branch = out->branch[out->count++];
    branch.shoulder = family.shoulder;
    branch.elbow = family.elbow;
    branch.wrist = wrist;
    branch.joint_outside_limits = -1;
    for (int i = 0; i < kRobotJoints; ++i) {
      if (!NearestEquivalent(theta[i] - offset[i], seed[i], nominal_.limits[i], &branch.q[i]) &&
          branch.joint_outside_limits < 0) {
        branch.joint_outside_limits = i;
      }
    }
    branch.distance_to_seed_rad = (branch.q - seed).norm();
  };
  double theta[kRobotJoints] = {family.theta[0], family.theta[1], family.theta[2]};
  const double c1 = std::cos(theta[0]);
  const double s1 = std::sin(theta[0]);
  // R01 = Rz(theta1) Rx(s1 90 deg), as columns x1, y1, z1.
  const Vec3 x1(c1, s1, 0.0);
  const Vec3 y1(0.0, 0.0, s1_);
  const Vec3 z1(s1_ * s1, -s1_ * c1, 0.0);
  // R03 = R01 Rz(theta2 + theta3) Rx(s3 90 deg).
  const double c23 = std::cos(theta[1] + theta[2]);
  const double s23 = std::sin(theta[1] + theta[2]);
  Mat3 r03;
  r03.col(0) = c23 * x1 + s23 * y1;
  r03.col(1) = s3_ * z1;
  r03.col(2) = s3_ * (s23 * x1 - c23 * y1);
  // R36 = Rz(t4) Rx(a4) Rz(t5) Rx(a5) Rz(t6), with Ci, Si = cos, sin ti
  // and s4, s5 the signs of alpha4, alpha5, has third column
  // (s5 S5 C4, s5 S5 S4, -s4 s5 C5) and third row (s4 S5 C6, -s4 S5 S6, -s4 s5 C5).
  const Mat3 m = r03.transpose() * r06;
  const double sin5_abs = std::sqrt(m(0, 2) * m(0, 2) + m(1, 2) * m(1, 2));
  const double cos5 = -s4_ * s5_ * m(2, 2);
  if (sin5_abs < kWristSingularSin) {
    // Axes 4 and 6 aligned: keep theta4 at the seed, solve theta6 from
    // Rz(theta6) = (Rz(t4) Rx(a4) Rz(t5) Rx(a5))^T R36.
    theta[3] = seed[3] + offset[3];
    theta[4] = std::atan2(sin5_abs, cos5);
    const Mat3 wrist = RzRxRightAngle(theta[3], s4_) * RzRxRightAngle(theta[4], s5_);
    const Mat3 rz6 = wrist.transpose() * m;
    theta[5] = std::atan2(rz6(1, 0), rz6(0, 0));
    add_branch(theta, 1);
    return;
  }
  theta[3] = std::atan2(s5_ * m(1, 2), s5_ * m(0, 2));
  theta[4] = std::atan2(sin5_abs, cos5);
  theta[5] = std::atan2(-s4_ * m(2, 1), s4_ * m(2, 0));
  add_branch(theta, 1);
  // The other wrist: (theta4 + pi, -theta5, theta6 + pi) gives the same R36.
  theta[3] += M_PI;
  theta[4] = -theta[4];
  theta[5] += M_PI;
  add_branch(theta, -1);
}

IkBranches InverseKinematics::Branches(const Pose& b_T_f, const Joints& seed, double reach_slack_mm,
                                       bool* beyond_reach) const {
  const IkArmFamilies arms = ArmFamilies(b_T_f, seed, reach_slack_mm, beyond_reach);
  IkBranches out;
  for (int f = 0; f < arms.count; ++f) AddWristBranches(arms.family[f], arms.r06, seed, &out);
  return out;
}

int InverseKinematics::NearestWithinLimits(const Pose& b_T_f, const Joints& seed,
                                           double reach_slack_mm, bool* beyond_reach,
                                           IkBranches* evaluated) const {
  const IkArmFamilies arms = ArmFamilies(b_T_f, seed, reach_slack_mm, beyond_reach);
  // A lower bound on every branch distance of a family: the distance of its
  // arm joints alone, mapped as add_branch maps them (the wrist joints only
  // add squares). It is shrunk by a relative margin far above the rounding
  // of the two norms, so a family is skipped only when none of its branches
  // can be as near as the best one found.
  constexpr double kBoundMargin = 1e-9;
  const Joints offset = ThetaOffsets();
  std::array<double, kMaxIkArmFamilies> bound{};
  std::array<int, kMaxIkArmFamilies> order{};
  for (int f = 0; f < arms.count; ++f) {
    double squares = 0.0;
    for (int i = 0; i < 3; ++i) {
      double q = 0.0;
      NearestEquivalent(arms.family[f].theta[i] - offset[i], seed[i], nominal_.limits[i], &q);
      squares += (q - seed[i]) * (q - seed[i]);
    }
    bound[static_cast<std::size_t>(f)] = std::sqrt(squares) * (1.0 - kBoundMargin);
    order[static_cast<std::size_t>(f)] = f;
  }
  // Ascending bounds (insertion sort of at most 4).
  for (int n = 1; n < arms.count; ++n) {
    for (int m = n; m > 0 && bound[static_cast<std::size_t>(order[m])] <
                                 bound[static_cast<std::size_t>(order[m - 1])];
         --m) {
      std::swap(order[static_cast<std::size_t>(m)], order[static_cast<std::size_t>(m - 1)]);
    }
  }
  // The choice of SolveClosedForm over all branches: the nearest within the
  // limits, ties to the first in AllBranches' order (family, then wrist).
  int best = -1, best_rank = 0;
  evaluated->count = 0;
  for (int n = 0; n < arms.count; ++n) {
    const int f = order[static_cast<std::size_t>(n)];
    if (best >= 0 && bound[static_cast<std::size_t>(f)] > evaluated->branch[best].distance_to_seed_rad) {
      break;  // this family and the ones after it are all farther
    }
    const int first = evaluated->count;
    AddWristBranches(arms.family[f], arms.r06, seed, evaluated);
    for (int i = first; i < evaluated->count; ++i) {
      const IkBranch& b = evaluated->branch[i];
      const int rank = 2 * f + (i - first);
      if (!b.within_limits()) continue;
      const double d_best = best >= 0 ? evaluated->branch[best].distance_to_seed_rad : 0.0;
      if (best < 0 || b.distance_to_seed_rad < d_best ||
          (b.distance_to_seed_rad == d_best && rank < best_rank)) {
        best = i;
        best_rank = rank;
      }
    }
  }
  return best;
}

std::string InverseKinematics::UnreachableReason(const Pose& b_T_f) const {
  const Pose t06 = base_inverse_ * b_T_f * flange_inverse_;
  const Vec3 wc = t06.translation() - d6_ * t06.linear().col(2);
  const double r = std::hypot(wc.x(), wc.y());
  char message[256];
  if (r < std::abs(d23_) - kReachToleranceMm) {
    std::snprintf(message, sizeof message,
                  "the wrist centre is %.6g mm from joint 1's axis, inside the shoulder offset "
                  "|d2 + d3| = %.6g mm",
                  r, std::abs(d23_));
    return message;
  }
  const double u = std::sqrt(std::max(0.0, r * r - d23_ * d23_));
  const double y = s1_ * (wc.z() - d1_);
  const double front = std::hypot(u - a1_, y);
  const double back = std::hypot(-u - a1_, y);
  std::snprintf(message, sizeof message,
                "the wrist centre is %.6g mm (front) / %.6g mm (back) from joint 2's axis; the "
                "arm reaches %.6g to %.6g mm",
                front, back, std::abs(std::abs(a2_) - l3_), std::abs(a2_) + l3_);
  return message;
}

IkResult InverseKinematics::SolveClosedForm(const Pose& b_T_f, const Joints& seed,
                                            double reach_slack_mm, bool* beyond_reach) const {
  IkResult result;
  IkBranches pruned;
  const int nearest = NearestWithinLimits(b_T_f, seed, reach_slack_mm, beyond_reach, &pruned);
  if (nearest >= 0) {
    result.status = IkStatus::kSolved;
    result.q = pruned.branch[nearest].q;
    return result;
  }
  // No branch within the limits (every family was evaluated) or none at
  // all: the message is made from all branches in their usual order.
  const IkBranches branches = Branches(b_T_f, seed, reach_slack_mm, nullptr);
  if (branches.count == 0) {
    result.status = IkStatus::kUnreachable;
    result.message = "pose unreachable: " + UnreachableReason(b_T_f);
    return result;
  }
  // Every branch violates a limit: report the one nearest the seed.
  int nearest_any = 0;
  for (int i = 1; i < branches.count; ++i) {
    if (branches.branch[i].distance_to_seed_rad <
        branches.branch[nearest_any].distance_to_seed_rad) {
      nearest_any = i;
    }
  }
  const IkBranch& branch = branches.branch[nearest_any];
  const int j = branch.joint_outside_limits;
  const JointLimits& limits = nominal_.limits[j];
  char message[256];
  std::snprintf(message, sizeof message,
                "all %d branches violate a joint limit; the one nearest the seed needs joint %d "
                "at %.6g deg, outside its limits [%.6g, %.6g] deg",
                branches.count, j + 1, RadToDeg(EquivalentNearestLimits(branch.q[j], limits)),
                RadToDeg(limits.min_rad), RadToDeg(limits.max_rad));
  result.status = IkStatus::kJointLimits;
  result.q = branch.q;
  result.message = message;
  return result;
}

IkResult InverseKinematics::SolveNominalUnchecked(const Pose& b_T_f, const Joints& seed) const {
  return SolveClosedForm(b_T_f, seed, 0.0, nullptr);
}

IkResult InverseKinematics::SolveNominal(const Pose& b_T_f, const Joints& seed) const {
  IkResult result = SolveClosedForm(b_T_f, seed, 0.0, nullptr);
  if (result.ok()) {
    const PoseError error = ComputePoseError(b_T_f, nominal_.Forward(result.q));
    result.position_error_mm = error.position_mm;
    result.orientation_error_rad = error.orientation_rad;
  }
  return result;
}

IkResult InverseKinematics::Solve(const KinematicModel& model, const Pose& b_T_f,
                                  const Joints& seed, const IkOptions& options) const {
  bool beyond_nominal_reach = false;
  const IkResult start =
      SolveClosedForm(b_T_f, seed, kRefinementReachSlackMm, &beyond_nominal_reach);
  if (!start.ok()) return start;
  IkResult result = RefineFrom(model, b_T_f, start.q, seed, options, beyond_nominal_reach);
  if (result.status != IkStatus::kNotConverged) return result;

  Joints corrected = start.q;
  for (int k = 0; k < kFixedPointCorrections; ++k) {
    const Pose error =
        nominal_.Forward(corrected).inverse(Eigen::Isometry) * model.Forward(corrected);
    const IkResult step = SolveClosedForm(b_T_f * error.inverse(Eigen::Isometry), corrected,
                                          kRefinementReachSlackMm, nullptr);
    if (!step.ok()) break;
    corrected = step.q;
  }
  IkResult second = RefineFrom(model, b_T_f, corrected, seed, options, beyond_nominal_reach);
  second.newton_iterations += result.newton_iterations;
  if (second.status == IkStatus::kNotConverged || second.status == IkStatus::kUnreachable) {
    second.message = NotConvergedMessage(second, options, beyond_nominal_reach);
  }
  return second;
}

IkResult InverseKinematics::Refine(const KinematicModel& model, const Pose& b_T_f,
                                   const Joints& start, const IkOptions& options) const {
  return RefineFrom(model, b_T_f, start, start, options, false);
}

IkResult InverseKinematics::RefineFrom(const KinematicModel& model, const Pose& b_T_f,
                                       const Joints& start, const Joints& seed,
                                       const IkOptions& options, bool beyond_nominal_reach) const {
  IkResult result;
  result.status = IkStatus::kSolved;
  // Gauss-Newton on the geometric Jacobian: J dq = [dp; w]. When the step is
  // not finite, too large or does not reduce the weighted error (near a
  // singularity, where the perturbed robot's solution can lie far from the
  // nominal one), Levenberg-Marquardt on the weighted system takes over, with
  // Nielsen's gain-ratio damping update, until plain steps work again. One
  // iteration = one linear solve + one FK with Jacobian, accepted or not.
  Joints q = start;
  Pose pose;
  Jacobian6 jacobian;
  model.ForwardWithJacobian(q, &pose, &jacobian);
  PoseError error = ComputePoseError(b_T_f, pose);
  double damping = 0.0;  // relative to max diag(Jw^T Jw); 0 = plain Gauss-Newton
  double growth = 2.0;   // Nielsen's nu: damping growth after a rejected step
  int iterations = 0;
  auto converged = [&](const PoseError& e) {
    return e.position_mm < options.position_tolerance_mm &&
           e.orientation_rad < options.orientation_tolerance_rad;
  };
  while (!converged(error) && iterations < options.max_newton_iterations) {
    ++iterations;
    Joints step;
    bool plain = damping == 0.0;
    double predicted_decrease = 0.0;
    if (plain) {
      if (!SolveLinear6(jacobian, error.e, &step) ||
          step.cwiseAbs().maxCoeff() > kMaxNewtonStepRad) {
        plain = false;
        damping = kInitialDampingRelative;
      }
    }
    if (!plain) {
      Jacobian6 weighted = jacobian;
      weighted.bottomRows<3>() *= kRotationWeightMm;
      Vec6 weighted_error = error.e;
      weighted_error.tail<3>() *= kRotationWeightMm;
      Mat6 normal = weighted.transpose() * weighted;
      const Joints gradient = weighted.transpose() * weighted_error;
      const double mu = damping * normal.diagonal().maxCoeff();
      normal.diagonal().array() += mu;
      step = normal.ldlt().solve(gradient);
      // |e|^2 - |e - Jw h|^2 for the damped step h.
      predicted_decrease = step.dot(mu * step + gradient);
    }
    Pose next_pose;
    Jacobian6 next_jacobian;
    const Joints next = q + step;
    model.ForwardWithJacobian(next, &next_pose, &next_jacobian);
    const PoseError next_error = ComputePoseError(b_T_f, next_pose);
    if (next_error.cost < error.cost) {
      if (!plain) {
        const double gain = (error.cost - next_error.cost) / predicted_decrease;
        damping *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * gain - 1.0, 3));
        growth = 2.0;
        if (damping < kMinDampingRelative) damping = 0.0;
      }
      q = next;
      jacobian = next_jacobian;
      error = next_error;
    } else if (plain) {
      damping = kInitialDampingRelative;
    } else {
      damping *= growth;
      growth *= 2.0;
    }
  }

  result.newton_iterations = iterations;
  result.position_error_mm = error.position_mm;
  result.orientation_error_rad = error.orientation_rad;
  if (!converged(error)) {
    result.q = q;
    result.status = beyond_nominal_reach ? IkStatus::kUnreachable : IkStatus::kNotConverged;
    result.message = NotConvergedMessage(result, options, beyond_nominal_reach);
    return result;
  }
  for (int i = 0; i < kRobotJoints; ++i) {
    if (!NearestEquivalent(q[i], seed[i], model.limits[i], &result.q[i])) {
      char message[256];
      std::snprintf(message, sizeof message,
                    "the refined solution needs joint %d at %.6g deg, outside its limits "
                    "[%.6g, %.6g] deg",
                    i + 1, RadToDeg(EquivalentNearestLimits(q[i], model.limits[i])),
                    RadToDeg(model.limits[i].min_rad), RadToDeg(model.limits[i].max_rad));
      result.status = IkStatus::kJointLimits;
      result.message = message;
      return result;
    }
  }
  return result;
}

}  // namespace posebudget
