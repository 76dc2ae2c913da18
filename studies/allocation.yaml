# Tolerance allocation by cost on the baseline wing-panel cell: how tight
# must the reference holes be, how good the tracker, and how tight the
# loop's delta_p, for the least cost per panel with 99 % of the drilled
# holes within every spec limit (at the lower end of the 95 % interval)?
# Costs are in one currency unit per panel (illustrative figures):
# - reference holes: a + b/t, NC drilling time grows as the tolerance
#   shrinks (2 / 0.15 mm = 13.3 at the shop-floor 0.15 mm);
# - tracker: a + b exp(-c t) of its transverse MPE constant term (um),
#   a better instrument class costs more per panel (amortised);
# - delta_p costs nothing by itself but every correction adds cycle time:
#   cost_per_iteration per mean correction per hole.
study:
  name: allocation
  type: allocation
  description: cheapest reference-hole tolerance, tracker class and delta_p for 99 % conformance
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
allocation:
  parameters:
    - path: errors.reference_holes.position_mm.max      # mm
      bounds: [0.05, 0.3]
      start: 0.15
      cost: {reciprocal: {a: 0, b: 2}}
    - path: tracker.noise.transverse.constant_um         # um (MPE constant term)
      bounds: [5, 15]
      start: 15
      cost: {exponential: {a: 0, b: 200, c: 0.25}}
    - path: compensation.position_tolerance_mm           # delta_p, mm
      bounds: [0.05, 0.3]
      start: 0.2
      cost: {reciprocal: {a: 0, b: 0}}
  cost_per_iteration: 10                                 # per mean correction per hole
  target: {conformance_pct: 99, confidence: 0.95}
  search:
    max_steps: 10
    initial_radius: 0.25        # of each parameter's range
    min_radius: 0.02
    verification_samples: 8000  # the fresh run, seed + 1
