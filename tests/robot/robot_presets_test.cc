// The robot presets of configs/robots/ against their sources: each
// ROS-Industrial URDF joint chain, hard-coded here as the xacro states it
// (origin xyz in m, rpy, joint axis), evaluated independently of the DH
// model, gives the same tool0 pose as the preset's forward kinematics at
// many joint sets, to 1e-9 mm. Also: the limits are the URDF's, and the
// closed-form IK handles each preset.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "geometry/pose_math.h"
#include "robot/inverse_kinematics.h"
#include "study/config/robot_config.h"
#include "support/expect_eigen.h"
#include "support/test_geometry.h"
#include "robot/test_robots.h"

namespace posebudget {
namespace {

// Metre-scale coordinates of ~3 m and six chained rotations: rounding is
// ~1e-12 mm; the promise is 1e-9 mm and 1e-9 rad.
constexpr double kExactMm = 1e-9;
constexpr double kExactRad = 1e-9;

struct UrdfJoint {
  Vec3 xyz_m;
  Vec3 rpy_rad;  // URDF fixed-axis roll, pitch, yaw: R = Rz(y) Ry(p) Rx(r)
  Vec3 axis;     // zero for a fixed joint
  double min_rad = 0.0, max_rad = 0.0;
  double sign_in_preset = 1.0;  // preset q = sign * URDF q
};

Pose UrdfOrigin(const UrdfJoint& j) {
  const Mat3 r = (Eigen::AngleAxisd(j.rpy_rad.z(), Vec3::UnitZ()) *
                  Eigen::AngleAxisd(j.rpy_rad.y(), Vec3::UnitY()) *
                  Eigen::AngleAxisd(j.rpy_rad.x(), Vec3::UnitX()))
                     .toRotationMatrix();
  return MakePose(r, 1000.0 * j.xyz_m);
}

// base_link -> tool0 for the six revolute joints' URDF values, then the
// fixed joints.
Pose UrdfForward(const std::vector<UrdfJoint>& chain, const std::vector<double>& q_urdf) {
  Pose t = Pose::Identity();
  std::size_t k = 0;
  for (const UrdfJoint& j : chain) {
    t = t * UrdfOrigin(j);
    if (j.axis.norm() > 0.0) {
      t = t * MakePose(Eigen::AngleAxisd(q_urdf[k++], j.axis).toRotationMatrix(), Vec3::Zero());
    }
  }
  return t;
}

const double kDeg = M_PI / 180.0;
const Vec3 kNone = Vec3::Zero();

// kuka_experimental commit 01ae9a4c28bd13178449bd3c5937190cc3b7e25a,
// kuka_kr210_support/urdf/kr210r2700extra_macro.xacro.
std::vector<UrdfJoint> KukaKr210R2700Extra() {
  return {{{0, 0, 0.675}, kNone, {0, 0, -1}, -185 * kDeg, 185 * kDeg},
          {{0.350, 0, 0}, kNone, {0, 1, 0}, -140 * kDeg, -5 * kDeg},
          {{1.150, 0, 0}, kNone, {0, 1, 0}, -120 * kDeg, 155 * kDeg},
          {{0, 0, -0.041}, kNone, {-1, 0, 0}, -350 * kDeg, 350 * kDeg},
          {{1.200, 0, 0}, kNone, {0, 1, 0}, -125 * kDeg, 125 * kDeg},
          {{0.215, 0, 0}, kNone, {-1, 0, 0}, -350 * kDeg, 350 * kDeg},
          {{0, 0, 0}, {0, 90 * kDeg, 0}, kNone}};
}

// abb_experimental commit 4311c284783e882cc1548e2b253e97c007b2dce9,
// abb_irb6700_support/urdf/irb6700_235_265_macro.xacro.
std::vector<UrdfJoint> AbbIrb6700_235_265() {
  return {{{0, 0, 0.288}, kNone, {0, 0, 1}, -170 * kDeg, 170 * kDeg},
          {{0.32, 0, 0.492}, kNone, {0, 1, 0}, -65 * kDeg, 85 * kDeg},
          {{0, 0, 1.135}, kNone, {0, 1, 0}, -180 * kDeg, 70 * kDeg},
          {{0, 0, 0.2}, kNone, {1, 0, 0}, -300 * kDeg, 300 * kDeg},
          {{1.1825, 0, 0}, kNone, {0, 1, 0}, -130 * kDeg, 130 * kDeg},
          {{0.165, 0, 0}, kNone, {1, 0, 0}, -360 * kDeg, 360 * kDeg},
          {{0.035, 0, 0}, {0, 90 * kDeg, 0}, kNone}};
}

// fanuc commit 25cb10c1bb9bba22500cc4308827d5929124b71c,
// fanuc_m900ib_support/urdf/m900ib700_macro.xacro. The URDF's limits are
// radians to 4 decimals; the preset gives the whole degrees they round.
std::vector<UrdfJoint> FanucM900ib700() {
  return {{{0, 0, 0.940}, kNone, {0, 0, 1}, -3.1415, 3.1415},
          {{0.410, 0, 0}, kNone, {0, 1, 0}, -1.1170, 1.5707},
          {{0, 0, 1.120}, kNone, {0, -1, 0}, -2.2689, 0.5235, -1.0},
          {{0, 0, 0.250}, kNone, {-1, 0, 0}, -6.2831, 6.2831},
          {{1.285, 0, 0}, kNone, {0, -1, 0}, -2.1293, 2.1293},
          {{0.300, 0, 0}, kNone, {-1, 0, 0}, -6.2831, 6.2831},
          {{0, 0, 0}, {M_PI, -M_PI / 2.0, 0}, kNone}};
}

struct PresetCase {
  std::string file;
  std::vector<UrdfJoint> chain;
  double limit_rounding_rad;  // how far the preset's limits may lie from the URDF's
};

std::vector<PresetCase> Cases() {
  return {{"kuka_kr210_r2700.yaml", KukaKr210R2700Extra(), 1e-12},
          {"abb_irb6700_235_265.yaml", AbbIrb6700_235_265(), 1e-12},
          {"fanuc_m900ib_700.yaml", FanucM900ib700(), 1e-4}};
}

RobotPreset Load(const std::string& file) {
  return LoadRobotPresetFile(std::string(POSEBUDGET_SOURCE_DIR) + "/configs/robots/" + file);
}

TEST(RobotPresets, ForwardKinematicsEqualsTheUrdfChain) {
  testing::Rng rng(20261218);
  for (const PresetCase& c : Cases()) {
    const RobotPreset preset = Load(c.file);
    for (int k = 0; k < 200; ++k) {
      // Zero, then random sets over the whole limits (URDF values).
      std::vector<double> q_urdf(kRobotJoints, 0.0);
      Joints q;
      for (int i = 0; i < kRobotJoints; ++i) {
        const UrdfJoint& j = c.chain[static_cast<std::size_t>(i)];
        if (k > 0) q_urdf[i] = testing::UniformReal(rng, j.min_rad, j.max_rad);
        q[i] = j.sign_in_preset * q_urdf[i];
      }
      EXPECT_POSE_NEAR(preset.model.Forward(q), UrdfForward(c.chain, q_urdf), kExactMm, kExactRad)
          << c.file << ", joint set " << k;
    }
  }
}

TEST(RobotPresets, LimitsAreTheSourcesAndTheIkHandlesEachPreset) {
  testing::Rng rng(7);
  for (const PresetCase& c : Cases()) {
    const RobotPreset preset = Load(c.file);
    EXPECT_FALSE(preset.source.empty());
    EXPECT_GT(preset.repeatability_rp_mm, 0.0) << c.file;
    for (int i = 0; i < kRobotJoints; ++i) {
      const UrdfJoint& j = c.chain[static_cast<std::size_t>(i)];
      const double lo = j.sign_in_preset > 0 ? j.min_rad : -j.max_rad;
      const double hi = j.sign_in_preset > 0 ? j.max_rad : -j.min_rad;
      EXPECT_NEAR(preset.model.limits[i].min_rad, lo, c.limit_rounding_rad) << c.file << " " << i;
      EXPECT_NEAR(preset.model.limits[i].max_rad, hi, c.limit_rounding_rad) << c.file << " " << i;
    }
    std::string why;
    const std::optional<InverseKinematics> ik = InverseKinematics::ForModel(preset.model, &why);
    ASSERT_TRUE(ik) << c.file << ": " << why;
    // Round trip at random joint sets away from the wrist singularity.
    for (int k = 0; k < 100; ++k) {
      Joints q = testing::RandomJointsWithinLimits(preset.model, rng, 0.05);
      if (std::abs(std::sin(q[4])) < 0.1) continue;
      const IkResult r = ik->SolveNominal(preset.model.Forward(q), q);
      ASSERT_TRUE(r.ok()) << c.file << ": " << r.message;
      EXPECT_POSE_NEAR(preset.model.Forward(r.q), preset.model.Forward(q), kExactMm, kExactRad);
    }
    // The home configuration points the tool forward and down.
    const Pose home = preset.model.Forward(preset.home);
    const Vec3 z = home.linear().col(2);
    EXPECT_GT(z.x(), 0.5) << c.file;
    EXPECT_LT(z.z(), -0.5) << c.file;
  }
}

}  // namespace
}  // namespace posebudget
