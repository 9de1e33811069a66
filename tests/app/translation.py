#!/usr/bin/env python3
"""Compares a run whose fine block follows a body translating at constant velocity with a run
whose larger static block covers the whole path (tests/app/free_flight.sh translate).

Reference: the static-block run. The block shift must not change the period-mean force and
power (within 0.5 %) nor put a spike into the force history: the step-to-step change of the
difference between the two force histories at the shifts (found by replaying the follow rule
of refinement/block_shift.hpp on the body positions) must stay below 1 % of the force
amplitude. Prints both, and the largest change away from the shifts for comparison.
Usage: translation.py FOLLOW_DIR STATIC_DIR BLOCK_ORIGIN_X BLOCK_ORIGIN_Y BLOCK_ORIGIN_Z EXTENT"""
import sys

import h5py
import numpy as np


def main():
    follow, static = sys.argv[1], sys.argv[2]
    origin = np.array([float(v) for v in sys.argv[3:6]])
    extent = float(sys.argv[6])
    with h5py.File(follow + "/forces.h5", "r") as a, h5py.File(static + "/forces.h5", "r") as b:
        F = np.stack([a["Fx"][:], a["Fy"][:], a["Fz"][:]], 1)
        G = np.stack([b["Fx"][:], b["Fy"][:], b["Fz"][:]], 1)
        P, Q = a["P"][:], b["P"][:]
        X = np.stack([a["body_x"][:], a["body_y"][:], a["body_z"][:]], 1)
        steps = a["step"][:].astype(int)
    mean_diff = np.linalg.norm(F.mean(0) - G.mean(0)) / np.linalg.norm(G.mean(0))
    power_diff = abs(P.mean() - Q.mean()) / abs(Q.mean())
    # Shifts happen between coarse steps (even steps k) when the body at k is more than one
    # coarse cell (2 fine cells) from the block centre on an axis.
    centre = origin + extent / 2
    shifts = []
    for i, k in enumerate(steps):
        if k % 2:
            continue
        d = X[i] - centre
        by = np.where(np.abs(d) > 2, 2 * np.round(d / 2), 0)
        if np.any(by):
            centre = centre + by
            shifts.append(k)
    start = len(steps) // 4  # past the start-up transient (its spike is no amplitude)
    amplitude = np.abs(G[start:]).max()
    jump = np.abs(np.diff(F - G, axis=0)).max(1)  # jump[i]: from steps[i] to steps[i + 1]
    at_shift = [jump[i] for i, k in enumerate(steps[:-1]) if any(abs(k - s) <= 1 for s in shifts)]
    worst = max(at_shift) / amplitude if at_shift else 0.0

    away = max(jump[i] for i in range(start, len(jump))
               if not any(abs(steps[i] - s) <= 1 for s in shifts)) / amplitude
    print(f"shifts at steps {shifts}")
    print(f"period-mean force differs by {100 * mean_diff:.4f} %, power by {100 * power_diff:.4f} %")
    print(f"largest jump of the force difference at a shift: {100 * worst:.4f} % of the force "
          f"amplitude {amplitude:.4g} (away from shifts, after t = T/4: {100 * away:.4f} %)")
    ok = len(shifts) >= 2 and mean_diff < 5e-3 and power_diff < 5e-3 and worst < 1e-2
    sys.exit(0 if ok else 1)


main()
