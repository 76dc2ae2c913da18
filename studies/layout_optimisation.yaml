# Where should the wing panel's reference holes go? A first-order search over
# the trim strips (the workpiece piece's surface zones) proposes layouts that
# minimise the worst drill hole's predicted in-plane workpiece-frame error;
# the best three, the panel's own four corner holes and a user layout are
# then verified by the full Monte Carlo chain on common random numbers.
study:
  name: layout_optimisation
  type: layout_optimisation
  description: reference-hole layout optimisation for the wing panel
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
layout_optimisation:
  k: 4                        # or {from: 3, to: 8} with target_mm: the smallest k that meets it
  objective: worst_hole       # worst_hole | mean | p95 (Gaussian approximation)
  error: inplane              # inplane | 3d
  zones: [leading_edge_trim, trailing_edge_trim, root_trim, tip_trim]
  seed: 7
  search: {starts: 6, global_evaluations: 20000, local_evaluations: 6000}
  verify: 3                   # best distinct found layouts run through the Monte Carlo
  metrics: [position_inplane, normality_angle]
  bootstrap_resamples: 200
  confidence: 0.95
  user_layouts:
    - name: six_along_edges
      reference_holes:
        - {id: E1, position_mm: [-420, -560, -75.9004], normal: [-0.35, 0, 0.9367]}
        - {id: E2, position_mm: [-420, 0, -75.9004], normal: [-0.35, 0, 0.9367]}
        - {id: E3, position_mm: [-420, 560, -75.9004], normal: [-0.35, 0, 0.9367]}
        - {id: E4, position_mm: [420, -560, -75.9004], normal: [0.35, 0, 0.9367]}
        - {id: E5, position_mm: [420, 0, -75.9004], normal: [0.35, 0, 0.9367]}
        - {id: E6, position_mm: [420, 560, -75.9004], normal: [0.35, 0, 0.9367]}
