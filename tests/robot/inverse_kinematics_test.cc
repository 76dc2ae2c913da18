#include "robot/inverse_kinematics.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "geometry/pose_math.h"
#include "random/random_stream.h"
#include "robot/kinematic_errors.h"
#include "robot/test_robots.h"
#include "support/expect_eigen.h"
#include "support/test_geometry.h"

namespace posebudget {
namespace {

using testing::KukaKr500R2830;
using testing::KukaKr500R2830Home;
using testing::RandomJointsWithinLimits;
using testing::Rng;
using testing::UniformReal;

// FK of a closed-form branch against the pose it was solved for. The closed
// form's atan2/acos chain keeps ~1e-15 relative accuracy (1e-12 mm on a 3 m
// arm); the accurate-near-stretch law of cosines keeps the elbow that good
// even at full stretch; the wrist singularity threshold bounds the error
// there by 2e-12 rad (6e-10 mm at d6 = 290 mm). 1e-9 mm / 1e-11 rad covers
// both with margin and still fails any wrong branch by orders of magnitude.
constexpr double kBranchToleranceMm = 1e-9;
constexpr double kBranchToleranceRad = 1e-11;
// Joint values recovered from an FK'd pose: sensitivity of q to rounding of
// the pose is ~1/arm length per mm away from singularities.
constexpr double kJointToleranceRad = 1e-9;
// The brief's Newton acceptance (the default IkOptions ask for 1e-10 mm,
// 1e-12 rad; this checks FK independently).
constexpr double kNewtonToleranceMm = 1e-9;
constexpr double kNewtonToleranceRad = 1e-9;

InverseKinematics MakeIk(const KinematicModel& model) {
  std::string why_not;
  std::optional<InverseKinematics> ik = InverseKinematics::ForModel(model, &why_not);
  EXPECT_TRUE(ik.has_value()) << why_not;
  return *ik;
}

// Largest difference modulo 2 pi over the first `joints` joints.
double WrappedDistance(const Joints& a, const Joints& b, int joints = kRobotJoints) {
  double max = 0.0;
  for (int i = 0; i < joints; ++i) {
    max = std::max(max, std::abs(std::remainder(a[i] - b[i], 2.0 * M_PI)));
  }
  return max;
}

void ExpectEveryBranchReproducesThePose(const InverseKinematics& ik, const Joints& q,
                                        const Joints& seed) {
  const KinematicModel& model = ik.nominal();
  const Pose target = model.Forward(q);
  const IkBranches branches = ik.AllBranches(target, seed);
  ASSERT_GE(branches.count, 1);
  double nearest_to_q = 1e300;
  for (int i = 0; i < branches.count; ++i) {
    EXPECT_POSE_NEAR(model.Forward(branches.branch[i].q), target, kBranchToleranceMm,
                     kBranchToleranceRad)
        << "branch " << i << " of " << branches.count << ", q = " << q.transpose();
    nearest_to_q = std::min(nearest_to_q, WrappedDistance(branches.branch[i].q, q));
  }
  // The configuration the pose came from is one of the branches.
  EXPECT_LT(nearest_to_q, kJointToleranceRad) << "q = " << q.transpose();
}

TEST(InverseKinematics, ForModelAcceptsTheKukaPreset) {
  std::string why_not;
  EXPECT_TRUE(InverseKinematics::ForModel(KukaKr500R2830(), &why_not).has_value()) << why_not;
  EXPECT_TRUE(InverseKinematics::ForModel(KukaKr500R2830(), nullptr).has_value());
}

TEST(InverseKinematics, ForModelRejectsUnsupportedModelsNamingTheParameter) {
  struct Case {
    const char* what;
    void (*change)(KinematicModel*);
    const char* expected_in_message;
  };
  const Case cases[] = {
      {"alpha2 not zero", [](KinematicModel* m) { m->links[1].alpha_rad = DegToRad(10.0); },
       "links[1] (joint 2): alpha = 10"},
      {"alpha4 not +-90", [](KinematicModel* m) { m->links[3].alpha_rad = DegToRad(60.0); },
       "links[3] (joint 4): alpha = 60"},
      {"wrist offset a4", [](KinematicModel* m) { m->links[3].a_mm = 12.5; },
       "links[3] (joint 4): a = 12.5 mm"},
      {"wrist offset d5", [](KinematicModel* m) { m->links[4].d_mm = 3.0; },
       "links[4] (joint 5): d = 3 mm"},
      {"beta on a nominal model", [](KinematicModel* m) { m->links[1].beta_rad = 1e-4; },
       "links[1] (joint 2): beta"},
      {"no upper arm", [](KinematicModel* m) { m->links[1].a_mm = 0.0; },
       "links[1] (joint 2): a = 0 mm"},
  };
  for (const Case& c : cases) {
    KinematicModel model = KukaKr500R2830();
    c.change(&model);
    std::string why_not;
    EXPECT_FALSE(InverseKinematics::ForModel(model, &why_not).has_value()) << c.what;
    EXPECT_NE(why_not.find(c.expected_in_message), std::string::npos)
        << c.what << ": got \"" << why_not << "\"";
  }
}

TEST(InverseKinematics, FkOfEveryBranchIsTheTargetKuka) {
  const InverseKinematics ik = MakeIk(KukaKr500R2830());
  Rng rng(10);
  for (int k = 0; k < 2000; ++k) {
    const Joints q = RandomJointsWithinLimits(ik.nominal(), rng);
    const Joints seed = RandomJointsWithinLimits(ik.nominal(), rng);
    ExpectEveryBranchReproducesThePose(ik, q, seed);
  }
}

TEST(InverseKinematics, FkOfEveryBranchIsTheTargetRandomStructures) {
  // Every sign of the four +-90 deg twists, any theta offsets, base and
  // flange offsets, a6/alpha6, with and without a shoulder offset.
  Rng rng(11);
  for (int robot = 0; robot < 200; ++robot) {
    const KinematicModel model = testing::RandomSphericalWristRobot(rng, robot % 2 == 1);
    const InverseKinematics ik = MakeIk(model);
    for (int k = 0; k < 10; ++k) {
      const Joints q = RandomJointsWithinLimits(model, rng);
      const Joints seed = RandomJointsWithinLimits(model, rng);
      ExpectEveryBranchReproducesThePose(ik, q, seed);
    }
  }
}

TEST(InverseKinematics, ReturnsTheSeedWhenTheSeedIsASolution) {
  const InverseKinematics ik = MakeIk(KukaKr500R2830());
  Rng rng(12);
  for (int k = 0; k < 1000; ++k) {
    const Joints q = RandomJointsWithinLimits(ik.nominal(), rng);
    const IkResult result = ik.SolveNominal(ik.nominal().Forward(q), q);
    ASSERT_TRUE(result.ok()) << result.message;
    EXPECT_MATRIX_NEAR(result.q, q, kJointToleranceRad);
    EXPECT_LT(result.position_error_mm, kBranchToleranceMm);
    EXPECT_LT(result.orientation_error_rad, kBranchToleranceRad);
  }
}

TEST(InverseKinematics, PicksTheBranchNearestTheSeed) {
  const InverseKinematics ik = MakeIk(KukaKr500R2830());
  Rng rng(13);
  for (int k = 0; k < 1000; ++k) {
    const Joints q = RandomJointsWithinLimits(ik.nominal(), rng, 0.1);
    Joints seed = q;
    for (int i = 0; i < kRobotJoints; ++i) seed[i] += UniformReal(rng, -0.05, 0.05);
    const Pose target = ik.nominal().Forward(q);
    const IkResult result = ik.SolveNominal(target, seed);
    ASSERT_TRUE(result.ok()) << result.message;
    // Brute force over the branches: none inside the limits is nearer.
    const IkBranches branches = ik.AllBranches(target, seed);
    for (int i = 0; i < branches.count; ++i) {
      if (branches.branch[i].within_limits()) {
        EXPECT_LE((result.q - seed).norm(), (branches.branch[i].q - seed).norm() + 1e-12);
      }
    }
    // A seed within 0.05 rad per joint of a solution lies nearer to it than to
    // any other branch, unless the pose is near a singularity (where branches
    // merge); with q5 and the elbow away from their singular values that is q.
    const bool near_singular = std::abs(std::sin(q[4])) < 0.2 ||
                               std::abs(std::cos(q[2] + ik.nominal().links[2].theta_offset_rad +
                                                 std::atan2(1025.0, -55.0))) > 0.98;
    if (!near_singular) {
      EXPECT_MATRIX_NEAR(result.q, q, kJointToleranceRad);
    }
  }
}

// The documented choice, by brute force over AllBranches: the branch nearest
// the seed within the limits, the first one on a tie; -1 if none.
int ReferenceChoice(const IkBranches& branches) {
  int best = -1;
  for (int i = 0; i < branches.count; ++i) {
    const IkBranch& b = branches.branch[i];
    if (b.within_limits() &&
        (best < 0 || b.distance_to_seed_rad < branches.branch[best].distance_to_seed_rad)) {
      best = i;
    }
  }
  return best;
}

// SolveNominal solves the wrists of only the arm families that can beat the
// best branch so far; its answer must be bit-identical to the choice over
// all 8 branches. Poses and seeds: random, near each other, the seed on a
// limit-mapped turn, on robots of every supported structure, and with
// narrow limits so that some or all branches violate one.
void ExpectPrunedChoiceIsTheFullChoice(const InverseKinematics& ik, const Pose& target,
                                       const Joints& seed) {
  const IkBranches branches = ik.AllBranches(target, seed);
  const int best = ReferenceChoice(branches);
  const IkResult pruned = ik.SolveNominal(target, seed);
  const IkResult unchecked = ik.SolveNominalUnchecked(target, seed);
  ASSERT_EQ(pruned.ok(), best >= 0) << pruned.message;
  EXPECT_EQ(unchecked.status, pruned.status);
  EXPECT_EQ(unchecked.message, pruned.message);
  if (best < 0) return;
  for (int i = 0; i < kRobotJoints; ++i) {
    ASSERT_EQ(pruned.q[i], branches.branch[best].q[i]) << "joint " << i + 1;
    ASSERT_EQ(unchecked.q[i], pruned.q[i]) << "joint " << i + 1;
  }
}

TEST(InverseKinematics, PrunedBranchChoiceIsTheFullChoice) {
  Rng rng(17);
  int solved = 0, limited = 0;
  for (int robot = 0; robot < 60; ++robot) {
    const KinematicModel wide =
        robot == 0 ? KukaKr500R2830() : testing::RandomSphericalWristRobot(rng, robot % 2 == 1);
    KinematicModel model = wide;
    if (robot % 3 == 2) {  // narrow limits: some branches (or all) violate one
      for (int i = 0; i < 3; ++i) model.limits[i] = JointLimits{-1.0, 1.0};
    }
    const InverseKinematics ik = MakeIk(model);
    for (int k = 0; k < 200; ++k) {
      const Joints q = RandomJointsWithinLimits(wide, rng);
      Joints seed = RandomJointsWithinLimits(wide, rng);
      if (k % 2 == 1) {  // a seed near the solution, as in a compensation loop
        seed = q;
        for (int i = 0; i < kRobotJoints; ++i) seed[i] += UniformReal(rng, -0.3, 0.3);
      }
      const Pose target = model.Forward(q);
      ExpectPrunedChoiceIsTheFullChoice(ik, target, seed);
      ExpectPrunedChoiceIsTheFullChoice(ik, target, q);  // the seed a solution itself
      const bool ok = ik.SolveNominal(target, seed).ok();
      solved += ok;
      limited += !ok;
    }
  }
  // Both outcomes are exercised.
  EXPECT_GT(solved, 1000);
  EXPECT_GT(limited, 10);
}

TEST(InverseKinematics, MapsWideRangeJointsToTheSeedsTurn) {
  // Joints 4 and 6 turn +-350 deg: 300 deg and -60 deg are the same pose,
  // and the seed decides which one comes back.
  const InverseKinematics ik = MakeIk(KukaKr500R2830());
  Joints q = KukaKr500R2830Home();
  q[3] = DegToRad(300.0);
  q[5] = DegToRad(-300.0);
  const Pose target = ik.nominal().Forward(q);
  const IkResult same_turn = ik.SolveNominal(target, q);
  ASSERT_TRUE(same_turn.ok()) << same_turn.message;
  EXPECT_MATRIX_NEAR(same_turn.q, q, kJointToleranceRad);
  Joints other_seed = q;
  other_seed[3] = DegToRad(-50.0);
  other_seed[5] = DegToRad(50.0);
  const IkResult other_turn = ik.SolveNominal(target, other_seed);
  ASSERT_TRUE(other_turn.ok()) << other_turn.message;
  EXPECT_NEAR(other_turn.q[3], DegToRad(-60.0), kJointToleranceRad);
  EXPECT_NEAR(other_turn.q[5], DegToRad(60.0), kJointToleranceRad);
}

TEST(InverseKinematics, WristSingularityKeepsJoint4AtTheSeed) {
  const InverseKinematics ik = MakeIk(KukaKr500R2830());
  Rng rng(14);
  for (int k = 0; k < 100; ++k) {
    Joints q = RandomJointsWithinLimits(ik.nominal(), rng, 0.2);
    q[4] = 0.0;  // axes 4 and 6 aligned: only q4 + q6 matters for this arm
    const Pose target = ik.nominal().Forward(q);
    Joints seed = q;
    seed[3] = q[3] + UniformReal(rng, -1.0, 1.0);
    // The branch with q's arm (joints 1-3) is the singular one: a single
    // wrist, q4 at the seed's value, q6 taking up the sum.
    const IkBranches branches = ik.AllBranches(target, seed);
    int singular = -1, same_arm = 0;
    for (int i = 0; i < branches.count; ++i) {
      const Joints& b = branches.branch[i].q;
      if (WrappedDistance(b, q, /*joints=*/3) < kJointToleranceRad) {
        singular = i;
        ++same_arm;
      }
    }
    ASSERT_EQ(same_arm, 1) << "the singular arm must have one wrist, q = " << q.transpose();
    const Joints& solution = branches.branch[singular].q;
    // The seed's q4, up to the turn that keeps it inside +-350 deg.
    EXPECT_NEAR(std::remainder(solution[3] - seed[3], 2.0 * M_PI), 0.0, kJointToleranceRad);
    EXPECT_NEAR(solution[4], 0.0, kJointToleranceRad);
    EXPECT_NEAR(std::remainder(solution[3] + solution[5] - q[3] - q[5], 2.0 * M_PI), 0.0,
                kJointToleranceRad);
    EXPECT_POSE_NEAR(ik.nominal().Forward(solution), target, kBranchToleranceMm,
                     kBranchToleranceRad);

    // A seed off q in joint 4 only is nearest the singular branch (distance
    // |q4 shift|, all in q6), so SolveNominal returns it.
    Joints near_seed = q;
    near_seed[3] += 0.05;
    const IkResult result = ik.SolveNominal(target, near_seed);
    ASSERT_TRUE(result.ok()) << result.message;
    EXPECT_NEAR(result.q[3], near_seed[3], kJointToleranceRad);
    EXPECT_NEAR(result.q[5], q[5] - 0.05, kJointToleranceRad);
    EXPECT_NEAR(result.q[4], 0.0, kJointToleranceRad);
  }
}

TEST(InverseKinematics, NewtonAtTheWristSingularityOfAPerturbedRobot) {
  // Targets the sampled robot reaches with q5 = 0 (its own near-singular
  // wrist; the nominal closed form starts O(1e-3) away with joint 4 at the
  // seed). The Jacobian is near-singular there, so Newton is not guaranteed:
  // measured, 98 % converge (1000 cases); the test asks for 95 % and that no
  // failure is reported as solved. Away from the singularity (|q5| >= 0.3
  // rad) all 1000 of the same cases converge.
  constexpr int kCases = 200;
  constexpr double kMinConvergedFraction = 0.95;
  const KinematicModel nominal = KukaKr500R2830();
  const InverseKinematics ik = MakeIk(nominal);
  Rng rng(15);
  int solved = 0;
  for (int k = 0; k < kCases; ++k) {
    RandomStream stream(15, 1, k);
    const KinematicModel truth =
        SampleTrueModel(nominal, testing::UncalibratedKinematicErrors(), stream);
    Joints q = RandomJointsWithinLimits(nominal, rng, 0.2);
    q[4] = 0.0;
    const Pose target = truth.Forward(q);
    const IkResult result = ik.Solve(truth, target, q);
    if (result.ok()) {
      ++solved;
      EXPECT_POSE_NEAR(truth.Forward(result.q), target, kNewtonToleranceMm, kNewtonToleranceRad);
    } else {
      EXPECT_TRUE(result.status == IkStatus::kNotConverged ||
                  result.status == IkStatus::kUnreachable)
          << IkStatusToString(result.status);
      EXPECT_FALSE(result.message.empty());
    }
  }
  EXPECT_GE(solved, kMinConvergedFraction * kCases);
  RecordProperty("converged", solved);

  // A pose singular for the nominal robot: a perturbed wrist (alpha4 +
  // alpha5 off 0) cannot align axes 4 and 6, so the pose may be out of its
  // reach on this arm branch; either way the result must be right or say so.
  for (int k = 0; k < 50; ++k) {
    RandomStream stream(15, 2, k);
    const KinematicModel truth =
        SampleTrueModel(nominal, testing::UncalibratedKinematicErrors(), stream);
    Joints q = RandomJointsWithinLimits(nominal, rng, 0.2);
    q[4] = 0.0;
    const Pose target = nominal.Forward(q);
    const IkResult result = ik.Solve(truth, target, q);
    if (result.ok()) {
      EXPECT_POSE_NEAR(truth.Forward(result.q), target, kNewtonToleranceMm, kNewtonToleranceRad);
    } else {
      EXPECT_FALSE(result.message.empty());
    }
  }
}

TEST(InverseKinematics, UnreachablePoseIsAResultWithAReason) {
  const InverseKinematics ik = MakeIk(KukaKr500R2830());
  Pose far = Pose::Identity();
  far.translation() = Vec3(4000.0, 0.0, 1000.0);  // the arm reaches 2.83 m
  const IkResult result = ik.SolveNominal(far, KukaKr500R2830Home());
  EXPECT_EQ(result.status, IkStatus::kUnreachable);
  EXPECT_FALSE(result.ok());
  EXPECT_NE(result.message.find("reaches"), std::string::npos) << result.message;
  EXPECT_EQ(ik.AllBranches(far, KukaKr500R2830Home()).count, 0);
  EXPECT_EQ(ik.Solve(ik.nominal(), far, KukaKr500R2830Home()).status, IkStatus::kUnreachable);
  EXPECT_STREQ(IkStatusToString(result.status), "unreachable");
}

TEST(InverseKinematics, JointLimitViolationNamesTheJointTheValueAndTheLimits) {
  // Joint 1 limited to +-20 deg, pose needing 30 deg: the front branches need
  // 30 deg, the back ones -150 deg; all violate joint 1.
  KinematicModel model = KukaKr500R2830();
  model.limits[0] = JointLimits{DegToRad(-20.0), DegToRad(20.0)};
  const InverseKinematics ik = MakeIk(model);
  Joints q = KukaKr500R2830Home();
  q[0] = DegToRad(30.0);
  const IkResult result = ik.SolveNominal(model.Forward(q), KukaKr500R2830Home());
  EXPECT_EQ(result.status, IkStatus::kJointLimits);
  EXPECT_NE(result.message.find("joint 1 at 30 deg, outside its limits [-20, 20] deg"),
            std::string::npos)
      << result.message;
  EXPECT_EQ(ik.Solve(model, model.Forward(q), q).status, IkStatus::kJointLimits);
}

TEST(InverseKinematics, SolveOnTheNominalModelMatchesSolveNominal) {
  const InverseKinematics ik = MakeIk(KukaKr500R2830());
  Rng rng(16);
  for (int k = 0; k < 200; ++k) {
    const Joints q = RandomJointsWithinLimits(ik.nominal(), rng);
    const Pose target = ik.nominal().Forward(q);
    const IkResult nominal = ik.SolveNominal(target, q);
    const IkResult refined = ik.Solve(ik.nominal(), target, q);
    ASSERT_TRUE(refined.ok()) << refined.message;
    EXPECT_MATRIX_NEAR(refined.q, nominal.q, kJointToleranceRad);
    EXPECT_LE(refined.newton_iterations, 2);
  }
}

// Newton on sampled "true" robots: the closed form on the nominal model
// starts ~1 mm away, Gauss-Newton converges quadratically in ~3 steps.
void ExpectNewtonConvergesOnPerturbedRobots(const KinematicErrorModel& errors, int robots,
                                            std::uint64_t seed, int* max_iterations) {
  const KinematicModel nominal = KukaKr500R2830();
  const InverseKinematics ik = MakeIk(nominal);
  Rng rng(seed);
  *max_iterations = 0;
  for (int robot = 0; robot < robots; ++robot) {
    RandomStream stream(seed, 2, robot);
    const KinematicModel truth = SampleTrueModel(nominal, errors, stream);
    for (int k = 0; k < 5; ++k) {
      const Joints q = RandomJointsWithinLimits(nominal, rng, 0.05);
      const Pose target = truth.Forward(q);
      const IkResult result = ik.Solve(truth, target, q);
      ASSERT_TRUE(result.ok()) << result.message << " (robot " << robot << ", q = " << q.transpose()
                               << ")";
      EXPECT_POSE_NEAR(truth.Forward(result.q), target, kNewtonToleranceMm, kNewtonToleranceRad);
      EXPECT_LT(result.position_error_mm, IkOptions().position_tolerance_mm);
      EXPECT_LT(result.orientation_error_rad, IkOptions().orientation_tolerance_rad);
      *max_iterations = std::max(*max_iterations, result.newton_iterations);
    }
  }
}

TEST(InverseKinematics, NewtonConvergesOnPerturbedRobots) {
  int max_iterations = 0;
  ExpectNewtonConvergesOnPerturbedRobots(testing::UncalibratedKinematicErrors(), 250, 17,
                                         &max_iterations);
  RecordProperty("max_newton_iterations", max_iterations);
}

TEST(InverseKinematics, NewtonConvergesOnGrosslyPerturbedRobots) {
  // Ten times the uncalibrated deviations (6 mm, 0.4 deg): still converges.
  KinematicErrorModel errors = testing::UncalibratedKinematicErrors();
  errors.a_mm = errors.a_mm.Scaled(10.0);
  errors.d_mm = errors.d_mm.Scaled(10.0);
  errors.alpha_deg = errors.alpha_deg.Scaled(10.0);
  errors.theta_offset_deg = errors.theta_offset_deg.Scaled(10.0);
  errors.beta_deg = errors.beta_deg.Scaled(10.0);
  int max_iterations = 0;
  ExpectNewtonConvergesOnPerturbedRobots(errors, 200, 18, &max_iterations);
  RecordProperty("max_newton_iterations", max_iterations);
}

TEST(InverseKinematics, RefineWarmStartsFromThePreviousSolution) {
  // A compensation loop corrects the pose by a small step: Newton from the
  // previous joints converges without the closed form.
  const KinematicModel nominal = KukaKr500R2830();
  const InverseKinematics ik = MakeIk(nominal);
  Rng rng(23);
  for (int k = 0; k < 100; ++k) {
    RandomStream stream(23, 1, k);
    const KinematicModel truth =
        SampleTrueModel(nominal, testing::UncalibratedKinematicErrors(), stream);
    const Joints q = RandomJointsWithinLimits(nominal, rng, 0.3);
    // Near the wrist singularity a 1 mrad correction can need a large joint-4
    // swing (tested above); a warm start is for regular poses.
    if (std::abs(std::sin(q[4])) < 0.2) continue;
    const Pose first = truth.Forward(q);
    const Pose corrected =
        first *
        MakePose(Eigen::AngleAxisd(1e-3, Vec3::UnitZ()).toRotationMatrix(), Vec3(0.1, -0.05, 0.2));
    const IkResult result = ik.Refine(truth, corrected, q);
    ASSERT_TRUE(result.ok()) << result.message;
    EXPECT_POSE_NEAR(truth.Forward(result.q), corrected, kNewtonToleranceMm, kNewtonToleranceRad);
    EXPECT_LT((result.q - q).norm(), 0.05);  // the same branch, a small move
  }
}

TEST(InverseKinematics, NewtonReportsNotConvergedWhenOutOfIterations) {
  // A tolerance of 0 cannot be met: both attempts (closed-form start and
  // fixed-point start) run out of iterations.
  const KinematicModel nominal = KukaKr500R2830();
  const InverseKinematics ik = MakeIk(nominal);
  RandomStream stream(19, 1, 0);
  const KinematicModel truth =
      SampleTrueModel(nominal, testing::UncalibratedKinematicErrors(), stream);
  const Joints q = KukaKr500R2830Home();
  IkOptions options;
  options.max_newton_iterations = 3;
  options.position_tolerance_mm = 0.0;
  const IkResult result = ik.Solve(truth, truth.Forward(q), q, options);
  EXPECT_EQ(result.status, IkStatus::kNotConverged);
  EXPECT_EQ(result.newton_iterations, 6);
  EXPECT_NE(result.message.find("after 6 iterations"), std::string::npos) << result.message;
  EXPECT_LT(result.position_error_mm, 1e-9);  // the pose is fine, just not "0"
}

}  // namespace
}  // namespace posebudget
