#!/usr/bin/env python3
"""Writes the hole lists of the "own cell" example as a CAD system exports them.

Developer tool (the CSVs are committed; posebudget does not need Python).
A flat skin panel in its design frame O: x along the rows, y across them,
z the outward skin normal (the panel lies in z = 0). The drill holes sit in
ROWS rows (stringers, ROW_PITCH_MM apart) of PER_ROW holes at PITCH_MM;
four reference holes sit outside the drilled area near the corners.

The normals are CAD's, out of the skin: a study names the file with
`normals: out_of_skin`. There is no x-axis column: the study gives the rule
`x_axis: {project: [0, -1, 0]}`.

  scripts/generate_own_cell_holes.py                   # configs/own_cell/{holes,refs}.csv
  scripts/generate_own_cell_holes.py --rows 25 --per-row 200 --holes OUT.csv   # 5000 holes
"""
import argparse
import pathlib


def fmt(value):
    text = f"{value:.4f}".rstrip("0").rstrip(".")
    return "0" if text in ("", "-0") else text


def main():
    root = pathlib.Path(__file__).resolve().parent.parent / "configs" / "own_cell"
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rows", type=int, default=10)
    parser.add_argument("--per-row", type=int, default=100)
    parser.add_argument("--pitch-mm", type=float, default=15.0)
    parser.add_argument("--row-pitch-mm", type=float, default=70.0)
    parser.add_argument("--holes", default=str(root / "holes.csv"))
    parser.add_argument("--refs", default=str(root / "refs.csv"))
    args = parser.parse_args()

    half_x = (args.per_row - 1) * args.pitch_mm / 2
    half_y = (args.rows - 1) * args.row_pitch_mm / 2
    lines = ["id,x,y,z,nx,ny,nz"]
    for row in range(args.rows):
        y = -half_y + row * args.row_pitch_mm
        for k in range(args.per_row):
            x = -half_x + k * args.pitch_mm
            lines.append(f"R{row + 1:02d}-{k + 1:03d},{fmt(x)},{fmt(y)},0,0,0,1")
    pathlib.Path(args.holes).write_text("\n".join(lines) + "\n")

    # Reference holes 50 mm outside the drilled area's corners.
    rx, ry = half_x + 50.0, half_y + 50.0
    refs = ["id,x,y,z,nx,ny,nz"]
    for name, (x, y) in zip(["P1", "P2", "P3", "P4"], [(-rx, -ry), (rx, -ry), (rx, ry), (-rx, ry)]):
        refs.append(f"{name},{fmt(x)},{fmt(y)},0,0,0,1")
    pathlib.Path(args.refs).write_text("\n".join(refs) + "\n")


if __name__ == "__main__":
    main()
