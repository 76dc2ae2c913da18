#include "compensation/compensation_loop.h"

#include <cmath>

namespace posebudget {

std::string CompensationSettings::Validate() const {
  if (!(position_tolerance_mm > 0.0)) return "position_tolerance_mm must be > 0";
  if (!(angle_tolerance_deg > 0.0)) return "angle_tolerance_deg must be > 0";
  if (max_corrections < 0 || max_corrections > kMaxCorrectionsLimit) {
    return "max_iterations must be in [0, " + std::to_string(kMaxCorrectionsLimit) + "]";
  }
  return "";
}

const char* HoleStateToString(HoleState state) {
  switch (state) {
    case HoleState::kConverged:
      return "converged";
    case HoleState::kMaxIterations:
      return "max_iterations";
    case HoleState::kUnreachable:
      return "unreachable";
    case HoleState::kFitFailed:
      return "fit_failed";
  }
  return "unknown";
}

Pose GoalPose(const RigidFit& w_T_o, const Pose& o_T_h) {
  Pose goal = Pose::Identity();
  goal.linear() = w_T_o.transform.linear() * o_T_h.linear();
  goal.translation() = w_T_o.Apply(o_T_h.translation());
  return goal;
}

namespace {

bool WithinTolerance(const HoleResidual& d, const CompensationSettings& settings) {
  return d.position_3d_mm < settings.position_tolerance_mm &&
         std::abs(d.euler_zyx_deg[0]) < settings.angle_tolerance_deg &&
         std::abs(d.euler_zyx_deg[1]) < settings.angle_tolerance_deg &&
         std::abs(d.euler_zyx_deg[2]) < settings.angle_tolerance_deg;
}

}  // namespace

void CompensateHole(const ControllerKnowledge& controller, const InverseKinematics& ik,
                    const Pose& o_T_h, const Joints& seed, const CompensationSettings& settings,
                    CompensationPlant& plant, CompensationScratch& scratch,
                    CompensationRecord* record) {
  record->corrections = 0;
  record->moves = 0;
  const Pose goal = GoalPose(controller.w_T_o, o_T_h);
  const Pose b_T_w = controller.w_T_b.inverse(Eigen::Isometry);
  const Pose t_T_f = controller.f_T_t.inverse(Eigen::Isometry);
  // eq. (8), column by column into the scratch: `goal * targets` would make
  // a temporary (one heap allocation per hole).
  const PointSet& targets = controller.targets_in_tool;
  scratch.theoretical.resize(3, targets.cols());
  for (Eigen::Index j = 0; j < targets.cols(); ++j) {
    scratch.theoretical.col(j).noalias() = goal.linear() * targets.col(j) + goal.translation();
  }
  Pose command = goal;
  Joints q_seed = seed;
  for (int k = 0;; ++k) {
    const IkResult solution = ik.SolveNominalUnchecked(b_T_w * command * t_T_f, q_seed);
    if (!solution.ok()) {
      record->state = HoleState::kUnreachable;
      record->corrections = k;
      return;
    }
    plant.MoveTo(solution.q);
    ++record->moves;
    record->last_q = q_seed = solution.q;
    plant.MeasureTargets(&scratch.measured);

    // V maps the measured targets onto the theoretical ones; the tool the
    // tracker sees is therefore R = V^-1 S.
    const RigidFit v = FitRigid(scratch.measured, scratch.theoretical);
    if (!v.report.ok()) {
      record->state = HoleState::kFitFailed;
      record->corrections = k;
      return;
    }
    record->apparent[k] = ComputeHoleResidual(goal, v.transform.inverse(Eigen::Isometry) * goal);
    record->corrections = k;
    if (WithinTolerance(record->apparent[k], settings)) {
      record->state = HoleState::kConverged;
      return;
    }
    if (k == settings.max_corrections) {
      record->state = HoleState::kMaxIterations;
      return;
    }
    command = v.transform * command;  // eq. (9): S = V R
  }
}

}  // namespace posebudget
