#include "simulation/true_cell.h"

#include "calibration/tool_frame.h"
#include "geometry/pose_math.h"

namespace posebudget {

Pose TrueCell::HoleInWorld(const CellDesign& design, const Pose& o_T_h) const {
  Pose hole = design.w_T_o * o_T_h;
  // The part expands about its design origin.
  hole.translation() = design.w_T_o * (workpiece_expansion * o_T_h.translation());
  return hole;
}

void DrawTrueCell(const CellDesign& design, const ErrorModel& errors, const SourceMask& mask,
                  const SampleAddress& address, TrueCell* cell) {
  auto on = [&mask](ErrorSource s) { return mask[static_cast<int>(s)]; };

  cell->delta_k = 0.0;
  if (on(ErrorSource::kTemperature)) {
    RandomStream stream = address.Stream(ErrorSource::kTemperature, substream::kTrueCell);
    cell->delta_k = errors.temperature.delta_k.Sample(stream);
  }
  const double frame_expansion = 1.0 + errors.temperature.frame_expansion_per_k * cell->delta_k;
  cell->workpiece_expansion = 1.0 + errors.temperature.workpiece_expansion_per_k * cell->delta_k;

  // ERS: the survey is off by an error; the frame carrying them expands
  // about the world origin.
  cell->ers_mm = design.ers_mm;
  if (on(ErrorSource::kErsSurvey)) {
    RandomStream stream = address.Stream(ErrorSource::kErsSurvey, substream::kTrueCell);
    for (Eigen::Index i = 0; i < cell->ers_mm.cols(); ++i) {
      cell->ers_mm.col(i) += errors.ers_survey_mm.SampleVector(stream, 3);
    }
  }
  cell->ers_mm *= frame_expansion;

  if (on(ErrorSource::kRobotKinematics)) {
    RandomStream stream = address.Stream(ErrorSource::kRobotKinematics, substream::kTrueCell);
    cell->robot = SampleTrueModel(design.robot, errors.robot_kinematics, stream);
  } else {
    cell->robot = design.robot;
  }

  // Seats as made, then one SMR placement for the calibration and one for
  // drilling; drawn in that order, seat by seat.
  cell->targets_mm = design.end_effector.targets_mm;
  cell->drilling_targets_mm = cell->targets_mm;
  if (on(ErrorSource::kFlangeSeats)) {
    RandomStream stream = address.Stream(ErrorSource::kFlangeSeats, substream::kTrueCell);
    const Eigen::Index seats = cell->targets_mm.cols();
    for (Eigen::Index i = 0; i < seats; ++i) {
      cell->targets_mm.col(i) += errors.flange_seat_mm.SampleVector(stream, 3);
    }
    cell->drilling_targets_mm = cell->targets_mm;
    for (Eigen::Index i = 0; i < seats; ++i) {
      cell->targets_mm.col(i) += errors.flange_reseat_mm.SampleVector(stream, 3);
    }
    for (Eigen::Index i = 0; i < seats; ++i) {
      cell->drilling_targets_mm.col(i) += errors.flange_reseat_mm.SampleVector(stream, 3);
    }
  }
  const EndEffectorDesign& e = design.end_effector;
  cell->f_T_t = ToolFrameFromGeometry(e.StickOutPoint(), e.spindle_axis, e.stick_out_mm,
                                      e.tool_length_mm, TargetPlane(cell->targets_mm).normal);

  const std::vector<ReferenceHole>& holes = design.workpiece.reference_holes;
  cell->reference_holes_mm.resize(3, static_cast<Eigen::Index>(holes.size()));
  RandomStream stream = address.Stream(ErrorSource::kReferenceHoles, substream::kTrueCell);
  for (std::size_t i = 0; i < holes.size(); ++i) {
    Vec3 p = holes[i].position_mm;
    if (on(ErrorSource::kReferenceHoles) && holes[i].as_built_deviation_mm) {
      p += *holes[i].as_built_deviation_mm;  // measured: fixed, not sampled
    } else if (on(ErrorSource::kReferenceHoles)) {
      // The error lies in the hole's tangent plane: a position tolerance.
      Vec3 u, v;
      OrthonormalBasis(holes[i].normal, &u, &v);
      const Vec3 e2 = errors.reference_hole_mm.SampleVector(stream, 2);
      p += e2.x() * u + e2.y() * v;
    }
    cell->reference_holes_mm.col(static_cast<Eigen::Index>(i)) =
        design.w_T_o * (cell->workpiece_expansion * p);
  }
}

}  // namespace posebudget
