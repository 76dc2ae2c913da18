# A drilling end effector whose SMR seats all sit behind the drill tip (the
# plate ends 100 mm short of it), so the tracker sees them over the skin at
# every hole: the end effector cell.generate plans are checked with (the
# wing panel's drilling_end_effector.yaml has seats at and past the tip,
# which a line-of-sight check finds behind the skin when drilling).
# Flange frame F, mm: spindle along flange Z, 150 mm to -y, tip 420 mm out.
name: drilling end effector, inline spindle, 4 targets behind the tip
spindle_axis: [0, 0, 1]
tool_tip_mm: [0, -150, 420]
tool_length_mm: 80                # L: spindle nose to drill tip
calibration_stick_out_mm: 50      # l: the gauge cylinder out of the nose
gauge_radius_mm: 10               # certified radius of the gauge cylinder
targets_mm:
  - [-120, -40, 200]
  - [-121, -250, 220]
  - [-119, -60, 300]
  - [-120, -240, 320]
