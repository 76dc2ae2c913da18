#include "metrology/point_match.h"

#include <string_view>
#include <unordered_map>

#include "geometry/pose_deviation.h"
#include "geometry/pose_math.h"
#include "io/input_error.h"

namespace posebudget {
namespace {

std::string ListIds(const std::vector<std::string>& ids) {
  std::string text;
  const std::size_t shown = std::min<std::size_t>(ids.size(), 8);
  for (std::size_t i = 0; i < shown; ++i) text += (i ? ", " : "") + ids[i];
  if (ids.size() > shown) text += ", ... (" + std::to_string(ids.size()) + " in all)";
  return text;
}

// measured_of[i]: the index in `measured` of nominal[i]'s id. Throws
// InputError naming both files when an id is in one of them only.
void PairById(const std::vector<NamedPoint>& nominal, const std::string& nominal_file,
              const std::vector<NamedPoint>& measured, const std::string& measured_file,
              std::vector<std::size_t>* measured_of) {
  // Hash maps of views into the points: linear in the points.
  std::unordered_map<std::string_view, std::size_t> measured_by_id, nominal_by_id;
  measured_by_id.reserve(measured.size());
  nominal_by_id.reserve(nominal.size());
  for (std::size_t i = 0; i < measured.size(); ++i) measured_by_id.emplace(measured[i].id, i);
  for (std::size_t i = 0; i < nominal.size(); ++i) nominal_by_id.emplace(nominal[i].id, i);

  std::vector<std::string> only_nominal, only_measured;
  for (const NamedPoint& p : nominal)
    if (!measured_by_id.count(p.id)) only_nominal.push_back(p.id);
  for (const NamedPoint& p : measured)
    if (!nominal_by_id.count(p.id)) only_measured.push_back(p.id);
  if (only_nominal.empty() && only_measured.empty()) {
    for (std::size_t i = 0; i < nominal.size(); ++i) {
      (*measured_of)[i] = measured_by_id.at(nominal[i].id);
    }
    return;
  }
  std::string message = "point ids do not match:";
  if (!only_nominal.empty())
    message += " only in " + nominal_file + ": " + ListIds(only_nominal) + ";";
  if (!only_measured.empty())
    message += " only in " + measured_file + ": " + ListIds(only_measured) + ";";
  message.pop_back();
  throw InputError(message);
}

}  // namespace

PointMatch MatchPoints(const std::vector<NamedPoint>& nominal, const std::string& nominal_file,
                       const std::vector<NamedPoint>& measured, const std::string& measured_file,
                       const PointMatchOptions& options) {
  // Pairing: the files in the same order (the usual export) need no
  // lookup; otherwise hash maps of views into the points, linear too.
  std::vector<std::size_t> measured_of(nominal.size());
  bool same_order = nominal.size() == measured.size();
  for (std::size_t i = 0; same_order && i < nominal.size(); ++i) {
    same_order = nominal[i].id == measured[i].id;
    measured_of[i] = i;
  }
  if (!same_order) PairById(nominal, nominal_file, measured, measured_file, &measured_of);
  if (nominal.size() < 3) {
    throw InputError(nominal_file + ", " + measured_file + ": a best-fit needs at least 3 " +
                     "paired points, found " + std::to_string(nominal.size()));
  }

  const Eigen::Index n = static_cast<Eigen::Index>(nominal.size());
  PointSet nominal_points(3, n), measured_points(3, n);
  PointMatch match;
  match.measured_of = std::move(measured_of);
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::size_t j = match.measured_of[static_cast<std::size_t>(i)];
    nominal_points.col(i) = nominal[static_cast<std::size_t>(i)].position_mm;
    measured_points.col(i) = measured[j].position_mm;
  }
  RigidFitOptions fit_options;
  fit_options.estimate_scale = options.estimate_scale;
  fit_options.max_condition_number = options.max_condition_number;

  match.fit = FitRigid(nominal_points, measured_points, fit_options);
  if (!match.fit.report.ok()) {
    throw InputError(nominal_file +
                     ": the nominal points cannot define a best-fit: " + match.fit.report.message);
  }
  match.nominal_centroid_mm = nominal_points.rowwise().mean();
  match.translation_at_centroid_mm =
      match.fit.Apply(match.nominal_centroid_mm) - match.nominal_centroid_mm;
  if (options.evaluation_point) {
    match.translation_at_point_mm =
        match.fit.Apply(*options.evaluation_point) - *options.evaluation_point;
  }
  const Mat3 rotation = match.fit.transform.linear();
  match.rotation_angle_deg = RadToDeg(RotationAngleRad(rotation));
  match.euler_zyx_deg = EulerZyxRad(rotation) * (180.0 / M_PI);
  double sum_squares = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec3 r = measured_points.col(i) - match.fit.Apply(nominal_points.col(i));
    sum_squares += r.squaredNorm();
    match.max_mm = std::max(match.max_mm, r.norm());
  }
  match.rms_mm = std::sqrt(sum_squares / static_cast<double>(n));
  return match;
}

Vec3 PointMatchResidual(const PointMatch& match, const std::vector<NamedPoint>& nominal,
                        const std::vector<NamedPoint>& measured, std::size_t i) {
  return measured[match.measured_of[i]].position_mm - match.fit.Apply(nominal[i].position_mm);
}

}  // namespace posebudget
