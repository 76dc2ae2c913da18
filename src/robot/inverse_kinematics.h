// Inverse kinematics of a 6R robot with a spherical wrist (KUKA, ABB, Fanuc
// arms used for drilling): all closed-form branches on the nominal structure,
// the one nearest a seed, then Newton refinement on the model actually asked
// for (a perturbed "true" robot has no closed form).
//
// Unreachable poses and joint-limit violations are results, not exceptions:
// a study counts the holes the robot cannot reach.
//
// The structure handled (standard DH, kinematic_model.h):
//   alpha = (+-90deg, 0, +-90deg, +-90deg, +-90deg, any), any sign of each +-90,
//   a4 = a5 = 0, d5 = 0, beta1..5 = 0, a2 != 0, hypot(a3, d4) != 0;
//   a1, d1, a3, d4, d6, every theta offset, base and flange offsets free;
//   a shoulder offset d2 + d3 != 0 is handled; a6, alpha6, beta6 are constant
//   after joint 6 and are folded into the flange offset.
// Parameters within kStructureTolerance* of these values are treated as
// exactly these values, so the closed form's error is bounded by them.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "robot/kinematic_model.h"

namespace posebudget {

enum class IkStatus {
  kSolved,
  kUnreachable,   // no closed-form branch reaches the pose
  kJointLimits,   // branches exist, but every one violates a joint limit
  kNotConverged,  // Newton refinement on the target model did not converge
};
const char* IkStatusToString(IkStatus status);

struct IkOptions {
  // Newton iterations on the target model after the closed-form start, per
  // attempt (Solve makes a second attempt when the first does not converge).
  // Each iteration is one linear solve and one forward kinematics with
  // Jacobian; a regular pose on a robot with ~1 mm kinematic errors needs 3.
  int max_newton_iterations = 20;
  // Convergence: flange position and orientation error below both.
  double position_tolerance_mm = 1e-10;
  double orientation_tolerance_rad = 1e-12;
};

struct IkResult {
  Joints q = Joints::Zero();
  IkStatus status = IkStatus::kUnreachable;
  int newton_iterations = 0;
  double position_error_mm = 0.0;  // |FK(q) - target| after refinement
  double orientation_error_rad = 0.0;
  std::string message;  // empty when solved

  bool ok() const { return status == IkStatus::kSolved; }
};

// A spherical-wrist arm has up to 8 closed-form solutions: 2 for joint 1
// (wrist centre in front of / behind joint 1's axis), 2 elbows, 2 wrists
// (theta5 and -theta5). At a wrist singularity the two wrists coincide and
// only one is listed; at a shoulder singularity (wrist centre on joint 1's
// axis, no shoulder offset) joint 1 keeps the seed's value.
constexpr int kMaxIkBranches = 8;

struct IkBranch {
  // Each joint is mapped to the 2pi-equivalent nearest the seed inside its
  // limits; when a joint has no 2pi-equivalent inside its limits, to the one
  // nearest the seed (and joint_outside_limits names it).
  Joints q = Joints::Zero();
  int shoulder = 1;  // +1: wrist centre in front of joint 1's axis, -1 behind
  int elbow = 1;     // sign of sin(theta3 + phi), phi the forearm's offset angle
  int wrist = 1;     // sign of sin(theta5); +1 at a wrist singularity
  // 0-based index of the first joint outside its limits, or -1 (messages
  // number joints from 1, as robot controllers do: "joint 5" is index 4).
  int joint_outside_limits = -1;
  // Euclidean joint-space distance |q - seed| (rad, unweighted): the
  // selection criterion of SolveNominal and Solve.
  double distance_to_seed_rad = 0.0;

  bool within_limits() const { return joint_outside_limits < 0; }
};

struct IkBranches {
  std::array<IkBranch, kMaxIkBranches> branch;
  int count = 0;  // 0: the pose is out of reach
};

// The arm joints (1-3) of one shoulder/elbow family; its wrists complete it
// into one or two branches.
constexpr int kMaxIkArmFamilies = 4;
struct IkArmFamily {
  double theta[3] = {0.0, 0.0, 0.0};  // DH angles, theta offsets included
  int shoulder = 1;
  int elbow = 1;
};
struct IkArmFamilies {
  std::array<IkArmFamily, kMaxIkArmFamilies> family;
  int count = 0;
  Mat3 r06 = Mat3::Identity();  // the wrist's target rotation in link 0
};

class InverseKinematics {
 public:
  // Structural tolerances of ForModel (see the file comment).
  static constexpr double kStructureToleranceRad = 1e-12;
  static constexpr double kStructureToleranceMm = 1e-9;

  // Fails (returns nullopt, with `why_not`) when `nominal` is not a
  // spherical-wrist 6R arm this closed form handles; the message names the
  // offending parameter. `why_not` may be null.
  static std::optional<InverseKinematics> ForModel(const KinematicModel& nominal,
                                                   std::string* why_not);

  // Every closed-form branch on the nominal model, inside the limits or not.
  // Allocation-free.
  IkBranches AllBranches(const Pose& b_T_f, const Joints& seed) const;

  // The closed-form solution on the nominal model nearest `seed` within the
  // joint limits (no refinement; exact for the nominal model).
  IkResult SolveNominal(const Pose& b_T_f, const Joints& seed) const;
  // The same solution without the FK check: position_error_mm and
  // orientation_error_rad stay 0. For loops that measure the pose anyway.
  IkResult SolveNominalUnchecked(const Pose& b_T_f, const Joints& seed) const;

  // Closed form on the nominal model, then Newton on `model` (which may be a
  // perturbed copy of the nominal one) to the tolerances in `options`.
  // Poses up to kRefinementReachSlackMm beyond the nominal arm's reach start
  // from the stretched (clamped) closed form, since a perturbed arm may reach
  // them; if Newton then fails, the result is kUnreachable. Every joint of
  // the refined solution is mapped to its 2pi-equivalent nearest the seed
  // inside the limits (near a wrist singularity Newton may swing joint 4 far).
  // When Newton does not converge, a second attempt starts from a
  // closed-form fixed point that accounts for the model's own errors (see
  // the .cc); newton_iterations then counts both attempts.
  // Near a wrist singularity a perturbed wrist (alpha4 + alpha5 off 0) cannot
  // align axes 4 and 6, so some nominal-singular poses are out of its reach
  // on that arm branch: those end as kNotConverged.
  static constexpr double kRefinementReachSlackMm = 50.0;
  IkResult Solve(const KinematicModel& model, const Pose& b_T_f, const Joints& seed,
                 const IkOptions& options = {}) const;

  // Newton on `model` from `start` alone (no closed form): e.g. from the
  // previous solution when a compensation loop corrects the pose by a small
  // step. Joints are mapped to the 2pi-equivalent nearest `start` inside the
  // limits.
  IkResult Refine(const KinematicModel& model, const Pose& b_T_f, const Joints& start,
                  const IkOptions& options = {}) const;

  const KinematicModel& nominal() const { return nominal_; }

 private:
  explicit InverseKinematics(const KinematicModel& nominal);
  // AllBranches, with poses up to `reach_slack_mm` beyond the reach solved at
  // full stretch (or on the shoulder-offset cylinder); *beyond_reach (may be
  // null) tells whether that happened.
  IkBranches Branches(const Pose& b_T_f, const Joints& seed, double reach_slack_mm,
                      bool* beyond_reach) const;
  // The arm families of Branches, before the wrists.
  IkArmFamilies ArmFamilies(const Pose& b_T_f, const Joints& seed, double reach_slack_mm,
                            bool* beyond_reach) const;
  // The one or two branches (wrists) of a family, appended to *out.
  void AddWristBranches(const IkArmFamily& family, const Mat3& r06, const Joints& seed,
                        IkBranches* out) const;
  // The branch of AllBranches' choice (nearest the seed within the limits,
  // the first in AllBranches' order on a tie) as an index into *evaluated,
  // solving the wrists of only those families whose arm joints alone are
  // not farther from the seed than the best branch so far; -1 when no
  // branch is within the limits (every family was then evaluated).
  int NearestWithinLimits(const Pose& b_T_f, const Joints& seed, double reach_slack_mm,
                          bool* beyond_reach, IkBranches* evaluated) const;
  Joints ThetaOffsets() const;
  // The closed form's branch nearest the seed, without the FK check.
  IkResult SolveClosedForm(const Pose& b_T_f, const Joints& seed, double reach_slack_mm,
                           bool* beyond_reach) const;
  // The Newton loop of Solve and Refine; `beyond_nominal_reach` turns a
  // failure into kUnreachable.
  IkResult RefineFrom(const KinematicModel& model, const Pose& b_T_f, const Joints& start,
                      const Joints& seed, const IkOptions& options,
                      bool beyond_nominal_reach) const;
  // Why no branch exists (for kUnreachable).
  std::string UnreachableReason(const Pose& b_T_f) const;

  KinematicModel nominal_;

  // Precomputed structure of the closed form (see ForModel for the symbols).
  Pose base_inverse_ = Pose::Identity();              // base_offset^-1
  Pose flange_inverse_ = Pose::Identity();            // (tail of link 6 * flange_offset)^-1
  double s1_ = 1.0, s3_ = 1.0, s4_ = 1.0, s5_ = 1.0;  // signs of alpha1, 3, 4, 5
  double a1_ = 0.0, d1_ = 0.0;
  double d23_ = 0.0;  // shoulder offset d2 + d3
  double a2_ = 0.0;
  double l3_ = 0.0;   // hypot(a3, d4): joint 3 to wrist centre
  double phi_ = 0.0;  // atan2(-s3 d4, a3): the forearm's angle at theta3 = 0
  double d6_ = 0.0;
};

}  // namespace posebudget
