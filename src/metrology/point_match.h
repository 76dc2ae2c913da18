// The shop-floor best-fit: measured points against their nominal positions,
// paired by id. Answers "where is this part / end effector, relative to where
// it should be": the deviation D with measured ~ D * nominal.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "geometry/rigid_fit.h"
#include "io/point_file.h"

namespace posebudget {

struct PointMatchOptions {
  bool estimate_scale = false;           // also fit a uniform scale (temperature)
  std::optional<Vec3> evaluation_point;  // report the translation here too (nominal frame)
  double max_condition_number = 1e6;
};

struct PointMatch {
  RigidFit fit;  // D: nominal -> measured
  Vec3 nominal_centroid_mm = Vec3::Zero();
  Vec3 translation_at_centroid_mm = Vec3::Zero();  // D*c - c
  std::optional<Vec3> translation_at_point_mm;     // D*X - X
  double rotation_angle_deg = 0.0;                 // 2 acos|q0|
  Vec3 euler_zyx_deg = Vec3::Zero();               // rz, ry, rx of D's rotation
  // measured[measured_of[i]] is nominal[i]'s partner (the residuals are
  // not stored: PointMatchResidual gives them one at a time, so a million
  // points stream to the output).
  std::vector<std::size_t> measured_of;
  double rms_mm = 0.0;
  double max_mm = 0.0;
};

// Pairs by id. Throws InputError (naming both files and the ids) when an id
// is in one file only, fewer than 3 pairs remain, or the nominal points are
// collinear (with the condition number).
PointMatch MatchPoints(const std::vector<NamedPoint>& nominal, const std::string& nominal_file,
                       const std::vector<NamedPoint>& measured, const std::string& measured_file,
                       const PointMatchOptions& options = {});

// The residual of nominal[i]: measured - D * nominal (mm), from the vectors
// MatchPoints was given.
Vec3 PointMatchResidual(const PointMatch& match, const std::vector<NamedPoint>& nominal,
                        const std::vector<NamedPoint>& measured, std::size_t i);

}  // namespace posebudget
