// Robot presets (configs/robots/*.yaml): a DH or modified-DH table with
// joint limits, read into a KinematicModel.
#pragma once

#include "io/config_tree.h"
#include "robot/kinematic_model.h"

namespace posebudget {

struct RobotPreset {
  KinematicModel model;
  Joints home = Joints::Zero();  // a typical working configuration; the IK seed
  std::string source;            // where the numbers come from
  // ISO 9283 pose repeatability RP from the data sheet (0: not given). For
  // reference only (it is recorded in the manifest's resolved study); the
  // error model takes its own errors.robot_repeatability.rp_mm.
  double repeatability_rp_mm = 0.0;
};

// Reads a robot map (the root of a configs/robots file). Throws ConfigError.
RobotPreset ReadRobotPreset(const ConfigReader& reader);
RobotPreset LoadRobotPresetFile(const std::string& path);

// A pose written as {x_mm, y_mm, z_mm, rz_deg, ry_deg, rx_deg} (ZYX Euler),
// every key optional (0).
Pose ReadPose(const ConfigReader& reader);

}  // namespace posebudget
