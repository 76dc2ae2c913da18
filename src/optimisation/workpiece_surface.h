// An analytic model of the workpiece skin, parameterised by surface
// coordinates (u, v) in mm, for placing reference holes: where a hole at
// (u, v) is in the design frame O, which way its normal points, and which
// (u, v) are allowed (zones: polygons in (u, v)) and clear of keep-outs.
//
// Cylinder (axis point a, unit axis direction d, radius R, reference
// direction e1 orthogonalised against d, e2 = d x e1):
//   u = arc length around the axis from e1, positive towards e2 (mm),
//   v = position along d from a (mm),
//   P(u, v) = a + v d + R (cos(u/R) e1 + sin(u/R) e2).
// The normal is the radial direction, away from the axis (a convex skin)
// or towards it (`inward`). Plane (origin o, unit u-axis e_u, v-axis e_v
// orthogonalised against e_u): P(u, v) = o + u e_u + v e_v, normal
// e_u x e_v. Reference holes carry the skin's outward normal (their
// manufacturing error lies in its tangent plane), as the workpiece piece
// writes them; drill holes' Tag Z is the opposite, into the skin.
#pragma once

#include <string>
#include <vector>

#include "geometry/types.h"

namespace posebudget {

using Vec2 = Eigen::Vector2d;

struct SurfaceZone {
  std::string name;
  std::vector<Vec2> polygon_uv_mm;  // vertices in order (either sense), >= 3
};

// Minimum distances (3-D, mm) of a reference hole to every drill hole and to
// every other reference hole.
struct KeepOut {
  double drill_hole_mm = 0.0;
  double reference_hole_mm = 0.0;
};

class WorkpieceSurface {
 public:
  enum class Kind { kCylinder, kPlane };

  static WorkpieceSurface Cylinder(const Vec3& axis_point_mm, const Vec3& axis_direction,
                                   double radius_mm, const Vec3& reference_direction,
                                   bool normal_towards_axis = false);
  static WorkpieceSurface Plane(const Vec3& origin_mm, const Vec3& u_axis, const Vec3& v_axis);

  Kind kind() const { return kind_; }
  double radius_mm() const { return radius_mm_; }
  const Vec3& origin_mm() const { return origin_; }
  const Vec3& axis() const { return d_; }  // cylinder axis, or plane v-axis
  const Vec3& e1() const { return e1_; }   // cylinder reference direction, or plane u-axis
  const Vec3& e2() const { return e2_; }   // d x e1 (cylinder), or plane normal
  bool normal_towards_axis() const { return towards_axis_; }

  Vec3 Point(const Vec2& uv_mm) const;
  Vec3 Normal(const Vec2& uv_mm) const;  // unit, the reference holes' convention
  // Both at once (the same values as Point and Normal).
  void PointAndNormal(const Vec2& uv_mm, Vec3* point_mm, Vec3* normal) const;
  // The (u, v) of the surface point nearest to `point_mm` (u in (-pi R, pi R]
  // for the cylinder), and its distance to the surface.
  Vec2 Coordinates(const Vec3& point_mm, double* distance_mm = nullptr) const;
  // Valid range of u: |u| < pi R for the cylinder, unbounded for a plane.
  double MaxAbsU() const;

  std::vector<SurfaceZone> zones;
  KeepOut keep_out;

 private:
  Kind kind_ = Kind::kPlane;
  Vec3 origin_ = Vec3::Zero();
  Vec3 d_ = Vec3::UnitY();
  Vec3 e1_ = Vec3::UnitX();
  Vec3 e2_ = Vec3::UnitZ();
  double radius_mm_ = 0.0;
  bool towards_axis_ = false;
};

// Polygon helpers in (u, v). The area is unsigned.
double PolygonArea(const std::vector<Vec2>& polygon);
bool PolygonContains(const std::vector<Vec2>& polygon, const Vec2& p);
// Distance to the boundary, negative inside: the zone constraint g <= 0.
double PolygonSignedDistance(const std::vector<Vec2>& polygon, const Vec2& p);
// True when two non-adjacent edges cross (the polygon is not simple).
bool PolygonSelfIntersects(const std::vector<Vec2>& polygon);

}  // namespace posebudget
