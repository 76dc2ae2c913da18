#!/usr/bin/env python3
"""NumPy peer of posebudget's per-sample kernel, for scripts/benchmark.sh.

Vectorised over samples, it does the kernel subset of one baseline sample:
for each of 55 holes, twice (a move and one correction), forward kinematics
of a 6R arm (standard DH) at that hole's joints plus a small per-sample
perturbation, the 4 end-effector targets moved with the flange, laser
tracker noise in spherical coordinates (range, azimuth, elevation) about
the tracker, and a batched 4-point rigid best-fit (Kabsch, SVD) of the
measured targets onto the nominal ones. No IK, no calibration, no
statistics: a vectorised lower bound of what a sample costs in NumPy.

Prints the samples per CPU second (process time, one thread).
Usage: numpy_peer.py [samples] [repeats]
"""
import sys
import time

import numpy as np

HOLES = 55
MOVES_PER_HOLE = 2
# KUKA KR 500 R2830-like standard DH table: a (mm), alpha (rad), d (mm).
DH_A = np.array([500.0, 1300.0, 55.0, 0.0, 0.0, 0.0])
DH_ALPHA = np.array([-np.pi / 2, 0.0, -np.pi / 2, np.pi / 2, -np.pi / 2, 0.0])
DH_D = np.array([1045.0, 0.0, 0.0, 1025.0, 0.0, 290.0])
TARGETS_MM = np.array([[100.0, 0.0, 150.0], [0.0, 100.0, 150.0], [-100.0, 0.0, 150.0],
                       [0.0, -100.0, 200.0]])
TRACKER_MM = np.array([3000.0, -2000.0, 500.0])
RANGE_SD_MM = 0.01
ANGLE_SD_RAD = 2e-6


def forward(q):
    """Flange poses (S, 4, 4) for joints q (S, 6)."""
    s = q.shape[0]
    t = np.broadcast_to(np.eye(4), (s, 4, 4)).copy()
    for i in range(6):
        ct, st = np.cos(q[:, i]), np.sin(q[:, i])
        ca, sa = np.cos(DH_ALPHA[i]), np.sin(DH_ALPHA[i])
        link = np.zeros((s, 4, 4))
        link[:, 0, 0], link[:, 0, 1], link[:, 0, 2], link[:, 0, 3] = ct, -st * ca, st * sa, DH_A[i] * ct
        link[:, 1, 0], link[:, 1, 1], link[:, 1, 2], link[:, 1, 3] = st, ct * ca, -ct * sa, DH_A[i] * st
        link[:, 2, 1], link[:, 2, 2], link[:, 2, 3] = sa, ca, DH_D[i]
        link[:, 3, 3] = 1.0
        t = t @ link
    return t


def measure(points, rng):
    """Tracker readings of points (S, 4, 3): noise in range, azimuth, elevation."""
    v = points - TRACKER_MM
    r = np.linalg.norm(v, axis=2)
    azimuth = np.arctan2(v[..., 1], v[..., 0])
    elevation = np.arcsin(v[..., 2] / r)
    r = r + RANGE_SD_MM * rng.standard_normal(r.shape)
    azimuth = azimuth + ANGLE_SD_RAD * rng.standard_normal(r.shape)
    elevation = elevation + ANGLE_SD_RAD * rng.standard_normal(r.shape)
    ce = np.cos(elevation)
    out = np.stack([r * ce * np.cos(azimuth), r * ce * np.sin(azimuth), r * np.sin(elevation)],
                   axis=2)
    return out + TRACKER_MM


def kabsch(source, target):
    """Rotations (S, 3, 3) and translations (S, 3) mapping source onto target."""
    cs, ct = source.mean(axis=1, keepdims=True), target.mean(axis=1, keepdims=True)
    h = np.swapaxes(source - cs, 1, 2) @ (target - ct)
    u, _, vt = np.linalg.svd(h)
    d = np.sign(np.linalg.det(np.swapaxes(vt, 1, 2) @ np.swapaxes(u, 1, 2)))
    fix = np.ones((source.shape[0], 3))
    fix[:, 2] = d
    r = np.swapaxes(vt, 1, 2) @ (fix[:, :, None] * np.swapaxes(u, 1, 2))
    return r, ct[:, 0, :] - np.einsum("sij,sj->si", r, cs[:, 0, :])


def sample_batch(samples, rng, hole_joints):
    checksum = 0.0
    for q_hole in hole_joints:
        for _ in range(MOVES_PER_HOLE):
            q = q_hole + 1e-4 * rng.standard_normal((samples, 6))
            flange = forward(q)
            seats = np.einsum("sij,kj->ski", flange[:, :3, :3], TARGETS_MM) + flange[:, None, :3, 3]
            measured = measure(seats, rng)
            rotation, translation = kabsch(measured, seats)
            checksum += float(translation[:, 0].sum() + rotation[:, 0, 0].sum())
    return checksum


def main():
    samples = int(sys.argv[1]) if len(sys.argv) > 1 else 2000
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 3
    rng = np.random.default_rng(1)
    hole_joints = rng.uniform(-0.5, 0.5, (HOLES, 6)) + np.array([0.0, -1.2, 1.4, 0.0, 0.8, 0.0])
    best = 0.0
    for _ in range(repeats):
        start = time.process_time()
        sample_batch(samples, rng, hole_joints)
        best = max(best, samples / (time.process_time() - start))
    print(f"numpy_peer_samples_per_cpu_s {best:.0f}")


if __name__ == "__main__":
    main()
