# The "own cell" example's workpiece: a flat skin panel whose holes come from CAD as CSV
# (scripts/generate_own_cell_holes.py writes holes.csv and refs.csv). Design frame O: x along
# the rows, y across them, z the outward skin normal; the panel lies in z = 0.
# 1000 drill holes in 10 rows (70 mm apart) of 100 at 15 mm pitch; 4 reference holes 50 mm
# outside the drilled area's corners. The CSV's normals are CAD's (out of the skin); Tag X is
# -y projected onto each hole's plane.
name: flat skin panel, 10 rows x 100 holes (CSV from CAD)
reference_holes: {csv: refs.csv, units: mm}
drill_holes: {csv: holes.csv, units: mm, normals: out_of_skin, x_axis: {project: [0, -1, 0]}}
surface:
  plane: {origin_mm: [0, 0, 0], u_axis: [1, 0, 0], v_axis: [0, 1, 0]}
