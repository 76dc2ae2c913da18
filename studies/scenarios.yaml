# Calibrate the robot or buy a better tracker? What-if scenarios of the
# baseline wing-panel cell, every one on the same samples (common random
# numbers: sample i draws the same reference holes, fitting, tracker noise,
# repeatability and temperature in every scenario), each compared with the
# first by paired differences.
study:
  name: scenarios
  type: scenarios
  description: calibrate the robot or buy a better tracker, on the baseline cell
  samples: 4000
  seed: 20261213
robot: ../configs/robots/kuka_kr500_r2830.yaml
tracker: ../configs/trackers/leica_at500.yaml
end_effector: ../configs/end_effectors/drilling_end_effector.yaml
workpiece: ../configs/workpieces/wing_panel.yaml
cell: ../configs/cells/wing_panel_cell.yaml
errors: ../configs/errors/shop_floor.yaml
compensation: {position_tolerance_mm: 0.2, angle_tolerance_deg: 1.0, max_iterations: 5}
spec: {position_mm: 0.2, normality_deg: 0.5}
scenarios:
  metrics: [position_inplane, normality_angle]
  bootstrap_resamples: 200
  confidence: 0.95
  variants:                       # the first is the reference of every paired difference
    - name: baseline
      description: shop-floor errors, KR 500 uncalibrated, AT500 class, delta_p 0.2 mm
    - name: calibrated_robot
      description: the robot's kinematics identified (absolute accuracy ~0.25 mm)
      override:
        errors: ../configs/errors/calibrated_robot.yaml
    - name: better_tracker
      description: a tracker class with half the AT500's MPE
      override:
        tracker: ../configs/trackers/half_mpe_class.yaml
    - name: delta_p_0.1
      description: the loop's position tolerance halved
      override:
        compensation: {position_tolerance_mm: 0.1}
    - name: calibrated_robot_delta_p_0.1
      description: the calibrated robot with the tighter loop
      override:
        errors: {file: ../configs/errors/calibrated_robot.yaml}
        compensation: {position_tolerance_mm: 0.1}
    - name: controlled_temperature
      description: panel and cell held within +-0.5 K instead of +-2 K
      override:
        errors: {temperature: {delta_k: {uniform: 0.5}}}
