// How far a tool pose is from a hole, in the hole's own frame (Tag frame:
// origin at the hole centre, Z the drilling direction).
#pragma once

#include "geometry/pose_deviation.h"
#include "geometry/types.h"

namespace posebudget {

struct HoleResidual {
  double position_3d_mm = 0.0;       // |tool point - hole centre|
  double position_inplane_mm = 0.0;  // in the hole's XY plane: hole position tolerance
  double position_normal_mm = 0.0;  // along the hole normal, signed (+ = deeper): countersink depth
  double position_x_mm = 0.0;       // along the hole's (Tag) X axis, signed
  double position_y_mm = 0.0;       // along the hole's (Tag) Y axis, signed
  double normality_deg = 0.0;       // angle between tool Z and the hole normal
  double rotation_deg = 0.0;        // full rotation angle 2 acos|q0|, includes the spin about Z
  Vec3 euler_zyx_deg = Vec3::Zero();  // of the rotation, in hole axes (rz, ry, rx)
};

// The residual of `tool` with respect to `hole`, expressed in the hole frame.
HoleResidual ComputeHoleResidual(const Pose& hole, const Pose& tool);

}  // namespace posebudget
