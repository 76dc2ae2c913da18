# A two-parameter sweep, small enough for a test (a few seconds): the page
# builds its heat map (tests/report/report_page_test.cc, and in Chromium
# tests/browser/report_test.mjs).
study:
  name: sweep_two_parameters
  type: sweep
  description: a small two-parameter sweep (test fixture), reference-hole tolerance against tracker noise
  samples: 40
  seed: 7
robot: ../../configs/robots/kuka_kr500_r2830.yaml
tracker: ../../configs/trackers/leica_at500.yaml
end_effector: ../../configs/end_effectors/drilling_end_effector.yaml
workpiece: ../../configs/workpieces/wing_panel.yaml
cell: ../../configs/cells/wing_panel_cell.yaml
errors: ../../configs/errors/shop_floor.yaml
compensation: {position_tolerance_mm: 0.05, angle_tolerance_deg: 0.2, max_iterations: 5}
spec: {position_mm: 0.2, normality_deg: 0.5}
sweep:
  parameters:
    - path: errors.reference_holes.position_mm.max
      values: [0.05, 0.2]
    - path: errors.tracker.in_situ_sigma_mm
      values: [0.01, 0.03]
  target:
    metric: holes
    conformance_pct: 99.73
