#include "compensation/residual.h"

#include <cmath>

#include "geometry/pose_math.h"

namespace posebudget {

HoleResidual ComputeHoleResidual(const Pose& hole, const Pose& tool) {
  const PoseDeviation d = ComputePoseDeviation(hole, tool);
  HoleResidual r;
  r.position_3d_mm = d.position_mm;
  r.position_inplane_mm = std::hypot(d.translation_mm.x(), d.translation_mm.y());
  r.position_normal_mm = d.translation_mm.z();
  r.position_x_mm = d.translation_mm.x();
  r.position_y_mm = d.translation_mm.y();
  r.normality_deg = RadToDeg(d.z_axis_angle_rad);
  r.rotation_deg = RadToDeg(d.rotation_angle_rad);
  r.euler_zyx_deg = d.euler_zyx_rad * (180.0 / M_PI);
  return r;
}

}  // namespace posebudget
