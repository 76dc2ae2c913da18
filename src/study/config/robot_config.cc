#include "study/config/robot_config.h"

#include "geometry/pose_deviation.h"
#include "geometry/pose_math.h"
#include "io/input_limits.h"

namespace posebudget {

Pose ReadPose(const ConfigReader& r) {
  const NumberRule length = Within(kMaxLengthMm), angle = Within(kMaxAngleDeg);
  const Vec3 translation(r.Number("x_mm", 0.0, length), r.Number("y_mm", 0.0, length),
                         r.Number("z_mm", 0.0, length));
  const Vec3 euler(DegToRad(r.Number("rz_deg", 0.0, angle)),
                   DegToRad(r.Number("ry_deg", 0.0, angle)),
                   DegToRad(r.Number("rx_deg", 0.0, angle)));
  return MakePose(RotationFromEulerZyx(euler), translation);
}

RobotPreset ReadRobotPreset(const ConfigReader& r) {
  RobotPreset preset;
  const std::string name = r.String("name");
  preset.source = r.String("source");
  const std::string convention = r.Choice("convention", {"dh", "modified_dh"});
  const int joints = r.SequenceSize("joints");
  if (joints != kRobotJoints) {
    r.Fail("joints",
           "expected " + std::to_string(kRobotJoints) + " joints, got " + std::to_string(joints));
  }
  std::array<DhLink, kRobotJoints> dh;
  std::array<ModifiedDhLink, kRobotJoints> mdh;
  std::array<JointLimits, kRobotJoints> limits;
  const NumberRule length = Within(kMaxLengthMm), angle = Within(kMaxAngleDeg);
  r.ForEachMap("joints", [&](const ConfigReader& j, int i) {
    const double theta_offset = DegToRad(j.Number("theta_offset_deg", 0.0, angle));
    const double d = j.Number("d_mm", 0.0, length);
    if (convention == "dh") {
      dh[i].a_mm = j.Number("a_mm", 0.0, length);
      dh[i].alpha_rad = DegToRad(j.Number("alpha_deg", 0.0, angle));
      dh[i].d_mm = d;
      dh[i].theta_offset_rad = theta_offset;
    } else {
      mdh[i].a_prev_mm = j.Number("a_prev_mm", 0.0, length);
      mdh[i].alpha_prev_rad = DegToRad(j.Number("alpha_prev_deg", 0.0, angle));
      mdh[i].d_mm = d;
      mdh[i].theta_offset_rad = theta_offset;
    }
    limits[i].min_rad = DegToRad(j.Number("min_deg", angle));
    limits[i].max_rad = DegToRad(j.Number("max_deg", angle));
    if (!(limits[i].min_rad < limits[i].max_rad)) {
      j.Fail("max_deg", "must be greater than min_deg");
    }
  });
  Pose flange_offset = Pose::Identity(), base_offset = Pose::Identity();
  r.ReadOptionalMap("flange_offset", [&](const ConfigReader& f) { flange_offset = ReadPose(f); });
  // A constant frame between the robot base B and the first DH frame (e.g.
  // Rx(180) when joint 1 turns about -z, to keep the source's joint signs).
  r.ReadOptionalMap("base_offset", [&](const ConfigReader& b) { base_offset = ReadPose(b); });
  if (convention == "dh") {
    preset.model.name = name;
    preset.model.links = dh;
    preset.model.limits = limits;
    preset.model.flange_offset = flange_offset;
  } else {
    preset.model = FromModifiedDh(name, mdh, limits, flange_offset);
  }
  preset.model.base_offset = base_offset * preset.model.base_offset;
  preset.repeatability_rp_mm = r.Number("repeatability_rp_mm", 0.0, Within(kMaxErrorMm, AtLeast(0)));
  const std::vector<double> home = r.Numbers("home_deg", kRobotJoints, angle);
  for (int i = 0; i < kRobotJoints; ++i) preset.home[i] = DegToRad(home[i]);
  const int outside = preset.model.FirstJointOutsideLimits(preset.home);
  if (outside >= 0) {
    r.Fail("home_deg", "joint " + std::to_string(outside + 1) + " is outside its limits");
  }
  return preset;
}

RobotPreset LoadRobotPresetFile(const std::string& path) {
  const ConfigNode root = LoadConfigFile(path);
  const ConfigReader reader(root, "");
  RobotPreset preset = ReadRobotPreset(reader);
  reader.Finish();
  return preset;
}

}  // namespace posebudget
