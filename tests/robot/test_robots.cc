#include "robot/test_robots.h"

#include "geometry/pose_math.h"
#include "io/config_tree.h"
#include "study/config/piece_configs.h"
#include "study/config/robot_config.h"

namespace posebudget::testing {
namespace {

double RandomSign(Rng& rng) { return UniformReal(rng, 0.0, 1.0) < 0.5 ? -1.0 : 1.0; }

const std::string kConfigs = std::string(POSEBUDGET_SOURCE_DIR) + "/configs/";

const RobotPreset& Preset() {
  static const RobotPreset preset = LoadRobotPresetFile(kConfigs + "robots/kuka_kr500_r2830.yaml");
  return preset;
}

KinematicErrorModel KinematicErrorsOf(const std::string& errors_file) {
  const ConfigNode root = LoadConfigFile(kConfigs + "errors/" + errors_file);
  const ConfigReader reader(root, "errors");
  SourceMask mask;
  const ErrorModel model = ReadErrorModel(reader, &mask);
  reader.Finish();
  return model.robot_kinematics;
}

}  // namespace

KinematicModel KukaKr500R2830() { return Preset().model; }

Joints KukaKr500R2830Home() { return Preset().home; }

DrillingWorkspace KukaKr500R2830DrillingWorkspace() {
  DrillingWorkspace workspace;
  // TCP x 1500..2300 mm (0.8 m deep), y -750..750 mm, z 700..1700 mm: the
  // wrist centre stays 0.9-1.7 m in front of joint 1, well inside the
  // 2.83 m reach, with the tool horizontal along +x +- 20 deg.
  workspace.center_mm = Vec3(1900.0, 0.0, 1200.0);
  workspace.size_mm = Vec3(800.0, 1500.0, 1000.0);
  workspace.tool_axis = Vec3::UnitX();
  workspace.max_tilt_deg = 20.0;
  workspace.max_roll_deg = 90.0;
  return workspace;
}

Vec3 DrillTcpInFlangeMm() { return Vec3(0.0, 0.0, 300.0); }

KinematicErrorModel UncalibratedKinematicErrors() {
  static const KinematicErrorModel errors = KinematicErrorsOf("shop_floor.yaml");
  return errors;
}

KinematicErrorModel CalibratedKinematicErrors() {
  static const KinematicErrorModel errors = KinematicErrorsOf("calibrated_robot.yaml");
  return errors;
}

KinematicModel RandomSphericalWristRobot(Rng& rng, bool shoulder_offset) {
  KinematicModel model;
  model.name = "random spherical-wrist arm";
  const double right = M_PI / 2.0;
  auto offset = [&rng]() { return UniformReal(rng, -M_PI, M_PI); };
  model.links[0] = {RandomSign(rng) * UniformReal(rng, 0.0, 600.0), RandomSign(rng) * right,
                    UniformReal(rng, 200.0, 1200.0), offset(), 0.0};
  model.links[1] = {RandomSign(rng) * UniformReal(rng, 400.0, 1500.0), 0.0,
                    shoulder_offset ? UniformReal(rng, -250.0, 250.0) : 0.0, offset(), 0.0};
  model.links[2] = {UniformReal(rng, -250.0, 250.0), RandomSign(rng) * right,
                    shoulder_offset ? UniformReal(rng, -250.0, 250.0) : 0.0, offset(), 0.0};
  model.links[3] = {0.0, RandomSign(rng) * right, RandomSign(rng) * UniformReal(rng, 300.0, 1500.0),
                    offset(), 0.0};
  model.links[4] = {0.0, RandomSign(rng) * right, 0.0, offset(), 0.0};
  model.links[5] = {UniformReal(rng, -100.0, 100.0), UniformReal(rng, -M_PI, M_PI),
                    UniformReal(rng, -300.0, 300.0), offset(), 0.0};
  for (JointLimits& limits : model.limits) limits = JointLimits{-M_PI, M_PI};
  model.base_offset = RandomPose(rng, 500.0);
  model.flange_offset = RandomPose(rng, 150.0);
  return model;
}

Joints RandomJointsWithinLimits(const KinematicModel& model, Rng& rng, double margin_rad) {
  Joints q;
  for (int i = 0; i < kRobotJoints; ++i) {
    q[i] = UniformReal(rng, model.limits[i].min_rad + margin_rad,
                       model.limits[i].max_rad - margin_rad);
  }
  return q;
}

}  // namespace posebudget::testing
