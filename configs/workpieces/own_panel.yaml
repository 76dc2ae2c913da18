# The "own cell" example's panel: a flat skin panel of 1 000 drill holes
# (40 rows x 25, 15 mm pitch, 1.5 m x 0.6 m) and 4 reference holes, as CAD
# exports them (configs/own_cell/holes.csv, refs.csv: mm, normals out of
# the skin, no x-axis column; written by scripts/generate_own_cell_holes.py).
# Design frame O: x along the panel, y across, z out of the skin.
name: own flat panel, 1000 holes from CSV
reference_holes: {csv: ../own_cell/refs.csv, units: mm, normals: out_of_skin}
drill_holes:
  csv: ../own_cell/holes.csv
  units: mm
  normals: out_of_skin              # CAD's outward normals; posebudget drills into the skin
  x_axis: {project: [0, -1, 0]}     # Tag X: -y projected onto each hole's plane
surface:
  plane: {origin_mm: [0, 0, 0], u_axis: [1, 0, 0], v_axis: [0, 1, 0]}
