#!/usr/bin/env python3
"""Simulates a tracker test: repeated measurements of fixed points, as CSV.

Writes what `posebudget tracker-fit` reads: rows station,point,x,y,z (mm, in
the tracker's frame, Z up) and station_x,station_y,station_z (the tracker's
position in those coordinates: 0 here). Each point is measured --repeats
times with posebudget's tracker noise model (src/metrology/tracker.h): a
range error along the beam, two transverse errors (azimuth and elevation
directions) with sigma = a + b * d each, and an isotropic in-situ term.

  scripts/simulate_tracker_measurements.py            # the own-cell example's file
  scripts/simulate_tracker_measurements.py --range-um 10 0.3 --transverse-um 15 6 \\
      --in-situ-um 20 --points 12 --max-distance-m 20 --repeats 50 --out FILE.csv

The default truth (half the Leica AT960 class MPE: range 5 um + 0.2 um/m,
transverse 7.5 um + 3 um/m; 10 um in situ) is what the fit must recover.
"""
import argparse
import math
import pathlib
import random


def main():
    root = pathlib.Path(__file__).resolve().parent.parent
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--range-um", nargs=2, type=float, default=[5.0, 0.2],
                        metavar=("A_UM", "B_UM_PER_M"))
    parser.add_argument("--transverse-um", nargs=2, type=float, default=[7.5, 3.0],
                        metavar=("A_UM", "B_UM_PER_M"))
    parser.add_argument("--in-situ-um", type=float, default=10.0)
    parser.add_argument("--points", type=int, default=20)
    parser.add_argument("--min-distance-m", type=float, default=1.5)
    parser.add_argument("--max-distance-m", type=float, default=30.0)
    parser.add_argument("--repeats", type=int, default=100)
    parser.add_argument("--seed", type=int, default=17)
    parser.add_argument("--out", default=str(root / "configs" / "own_cell" /
                                             "tracker_measurements.csv"))
    args = parser.parse_args()
    rng = random.Random(args.seed)

    lines = ["station,point,x,y,z,station_x,station_y,station_z"]
    for k in range(args.points):
        t = k / max(1, args.points - 1)
        d_mm = 1e3 * (args.min_distance_m + (args.max_distance_m - args.min_distance_m) * t)
        azimuth, elevation = 0.7 * k, 0.05 * (k % 5) - 0.1
        beam = (math.cos(elevation) * math.cos(azimuth), math.cos(elevation) * math.sin(azimuth),
                math.sin(elevation))
        along_azimuth = (-math.sin(azimuth), math.cos(azimuth), 0.0)
        along_elevation = (beam[1] * along_azimuth[2] - beam[2] * along_azimuth[1],
                           beam[2] * along_azimuth[0] - beam[0] * along_azimuth[2],
                           beam[0] * along_azimuth[1] - beam[1] * along_azimuth[0])
        d_m = d_mm / 1e3
        sr = 1e-3 * (args.range_um[0] + args.range_um[1] * d_m)
        st = 1e-3 * (args.transverse_um[0] + args.transverse_um[1] * d_m)
        si = 1e-3 * args.in_situ_um
        for _ in range(args.repeats):
            r, h, v = rng.gauss(0, sr), rng.gauss(0, st), rng.gauss(0, st)
            p = [d_mm * beam[i] + r * beam[i] + h * along_azimuth[i] + v * along_elevation[i] +
                 rng.gauss(0, si) for i in range(3)]
            lines.append(f"S1,F{k + 1:02d}," + ",".join(f"{c:.5f}" for c in p) + ",0,0,0")
    pathlib.Path(args.out).write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
