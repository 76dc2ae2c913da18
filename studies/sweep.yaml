# Tolerance allocation: how large may the reference holes' position error be
# while 99.73 % of the drilled holes stay within every spec limit (position
# +-0.2 mm in-plane and along the normal, normality +-0.5 deg)? The loop runs
# tighter than the paper's (delta_p 0.05 mm, delta_r 0.2 deg), as a cell
# aiming at +-0.2 mm would. Every point runs on the same samples.
study:
  name: sweep
  type: sweep
  description: reference-hole tolerance allocation on the wing panel
  samples: 2000
  seed: 20261213
robot: ../configs/robots/kuka_kr500_r2830.yaml
tracker: ../configs/trackers/leica_at500.yaml
end_effector: ../configs/end_effectors/drilling_end_effector.yaml
workpiece: ../configs/workpieces/wing_panel.yaml
cell: ../configs/cells/wing_panel_cell.yaml
errors: ../configs/errors/shop_floor.yaml
compensation: {position_tolerance_mm: 0.05, angle_tolerance_deg: 0.2, max_iterations: 5}
spec: {position_mm: 0.2, normality_deg: 0.5}
sweep:
  parameters:
    - path: errors.reference_holes.position_mm.max     # the 'max' tolerance, mm
      values: [0.05, 0.1, 0.15, 0.2, 0.25, 0.3]
  target:
    metric: holes               # every spec limit; or one metric, e.g. position_inplane
    conformance_pct: 99.73
    tolerance: 0.002            # lower bound: bisection stops at the crossing's Monte Carlo u, or at a 2 um bracket
