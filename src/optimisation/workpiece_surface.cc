#include "optimisation/workpiece_surface.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace posebudget {
namespace {

constexpr double kPi = 3.14159265358979323846;

double Cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

double SegmentSquaredDistance(const Vec2& a, const Vec2& b, const Vec2& p) {
  const Vec2 ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).squaredNorm();
}

bool SegmentsCross(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = Cross(b - a, c - a), d2 = Cross(b - a, d - a);
  const double d3 = Cross(d - c, a - c), d4 = Cross(d - c, b - c);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 &&
         d4 != 0;
}

}  // namespace

WorkpieceSurface WorkpieceSurface::Cylinder(const Vec3& axis_point_mm, const Vec3& axis_direction,
                                            double radius_mm, const Vec3& reference_direction,
                                            bool normal_towards_axis) {
  WorkpieceSurface s;
  s.kind_ = Kind::kCylinder;
  s.origin_ = axis_point_mm;
  s.d_ = axis_direction.normalized();
  s.e1_ = (reference_direction - reference_direction.dot(s.d_) * s.d_).normalized();
  s.e2_ = s.d_.cross(s.e1_);
  s.radius_mm_ = radius_mm;
  s.towards_axis_ = normal_towards_axis;
  return s;
}

WorkpieceSurface WorkpieceSurface::Plane(const Vec3& origin_mm, const Vec3& u_axis,
                                         const Vec3& v_axis) {
  WorkpieceSurface s;
  s.kind_ = Kind::kPlane;
  s.origin_ = origin_mm;
  s.e1_ = u_axis.normalized();
  s.d_ = (v_axis - v_axis.dot(s.e1_) * s.e1_).normalized();
  s.e2_ = s.e1_.cross(s.d_);
  return s;
}

Vec3 WorkpieceSurface::Point(const Vec2& uv) const {
  if (kind_ == Kind::kPlane) return origin_ + uv.x() * e1_ + uv.y() * d_;
  const double phi = uv.x() / radius_mm_;
  return origin_ + uv.y() * d_ + radius_mm_ * (std::cos(phi) * e1_ + std::sin(phi) * e2_);
}

void WorkpieceSurface::PointAndNormal(const Vec2& uv, Vec3* point_mm, Vec3* normal) const {
  if (kind_ == Kind::kPlane) {
    *point_mm = origin_ + uv.x() * e1_ + uv.y() * d_;
    *normal = e2_;
    return;
  }
  const double phi = uv.x() / radius_mm_;
  const Vec3 radial = std::cos(phi) * e1_ + std::sin(phi) * e2_;
  *point_mm = origin_ + uv.y() * d_ + radius_mm_ * radial;
  *normal = towards_axis_ ? Vec3(-radial) : radial;
}

Vec3 WorkpieceSurface::Normal(const Vec2& uv) const {
  if (kind_ == Kind::kPlane) return e2_;
  const double phi = uv.x() / radius_mm_;
  const Vec3 radial = std::cos(phi) * e1_ + std::sin(phi) * e2_;
  return towards_axis_ ? Vec3(-radial) : radial;
}

Vec2 WorkpieceSurface::Coordinates(const Vec3& p, double* distance_mm) const {
  const Vec3 r = p - origin_;
  if (kind_ == Kind::kPlane) {
    if (distance_mm) *distance_mm = std::abs(r.dot(e2_));
    return Vec2(r.dot(e1_), r.dot(d_));
  }
  const double v = r.dot(d_);
  const Vec3 radial = r - v * d_;
  if (distance_mm) *distance_mm = std::abs(radial.norm() - radius_mm_);
  return Vec2(radius_mm_ * std::atan2(radial.dot(e2_), radial.dot(e1_)), v);
}

double WorkpieceSurface::MaxAbsU() const {
  return kind_ == Kind::kCylinder ? kPi * radius_mm_ : std::numeric_limits<double>::infinity();
}

double PolygonArea(const std::vector<Vec2>& polygon) {
  double twice = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    twice += Cross(polygon[i], polygon[(i + 1) % polygon.size()]);
  }
  return 0.5 * std::abs(twice);
}

bool PolygonContains(const std::vector<Vec2>& polygon, const Vec2& p) {
  // Crossing number: a ray towards +u crosses the boundary an odd number of
  // times from inside.
  bool inside = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Vec2& a = polygon[i];
    const Vec2& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

double PolygonSignedDistance(const std::vector<Vec2>& polygon, const Vec2& p) {
  // The nearest edge by squared distance, one square root (the same value:
  // the square root is monotonic and correctly rounded).
  double d2 = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    d2 = std::min(d2, SegmentSquaredDistance(polygon[j], polygon[i], p));
  }
  const double d = std::sqrt(d2);
  return PolygonContains(polygon, p) ? -d : d;
}

bool PolygonSelfIntersects(const std::vector<Vec2>& polygon) {
  const std::size_t n = polygon.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing edge
      if (SegmentsCross(polygon[i], polygon[(i + 1) % n], polygon[j], polygon[(j + 1) % n])) {
        return true;
      }
    }
  }
  return false;
}

}  // namespace posebudget
