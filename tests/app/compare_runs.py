#!/usr/bin/env python3
"""Compares two winglbm run directories: forces.h5 (every column, row by row), or history.h5
for a run without wings, and the populations of their newest checkpoints. Exits non-zero on a difference above the relative
tolerance (0 asks for bitwise equality). Usage: compare_runs.py DIR_A DIR_B [TOL]"""
import glob
import os
import sys

import h5py
import numpy as np


def newest_checkpoint(d):
    files = glob.glob(os.path.join(d, "checkpoints", "checkpoint_*.h5"))
    return max(files, key=lambda f: int(f.rsplit("_", 1)[1][:-3]))


def close(a, b, tol, scale=None):
    if a.shape != b.shape:
        return False, f"shapes {a.shape} and {b.shape}"
    if tol == 0:
        same = np.array_equal(a, b)
        return same, "bitwise equal" if same else f"max |diff| {np.max(np.abs(a - b)):.3e}"
    scale = max(scale if scale is not None else np.max(np.abs(a)), 1e-300)
    diff = np.max(np.abs(a - b)) / scale
    return diff <= tol, f"max relative diff {diff:.3e}"


def main():
    a, b = sys.argv[1], sys.argv[2]
    tol = float(sys.argv[3]) if len(sys.argv) > 3 else 0.0
    ok = True
    if not os.path.exists(os.path.join(a, "forces.h5")):  # case.model = "none"
        with h5py.File(os.path.join(a, "history.h5"), "r") as fa, h5py.File(
            os.path.join(b, "history.h5"), "r"
        ) as fb:
            for name in fa:
                good, what = close(fa[name][:], fb[name][:], tol)
                print(f"history.h5 {name} ({len(fa[name])} rows): {what}")
                ok &= good
        return compare_checkpoints(a, b, tol, ok)
    with h5py.File(os.path.join(a, "forces.h5"), "r") as fa, h5py.File(
        os.path.join(b, "forces.h5"), "r"
    ) as fb:
        steps = fb["step"][:]
        if not np.array_equal(steps, np.arange(1, len(steps) + 1)):
            print("forces.h5 of", b, "has gaps or duplicates in its steps")
            ok = False
        # A force component that vanishes by symmetry (F_x of two opposite revolving wings)
        # is compared on the scale of the whole force, not of its own round-off.
        groups = {"Fx": ("Fx", "Fy", "Fz"), "Fy": ("Fx", "Fy", "Fz"), "Fz": ("Fx", "Fy", "Fz"),
                  "CL": ("CL", "CT"), "CT": ("CL", "CT")}
        # The body's velocity likewise (free flight: no lateral motion by symmetry).
        for v in ("body_vx", "body_vy", "body_vz"):
            groups[v] = ("body_vx", "body_vy", "body_vz")
        for name in fa:
            scale = None
            if name in groups:
                scale = max(np.max(np.abs(fa[g][:])) for g in groups[name])
            good, what = close(fa[name][:], fb[name][:], tol, scale)
            print(f"forces.h5 {name}: {what}")
            ok &= good
    compare_checkpoints(a, b, tol, ok)


def compare_checkpoints(a, b, tol, ok):
    ca, cb = newest_checkpoint(a), newest_checkpoint(b)
    with h5py.File(ca, "r") as fa, h5py.File(cb, "r") as fb:
        if fa.attrs["step"] != fb.attrs["step"]:
            print("checkpoints at different steps", fa.attrs["step"], fb.attrs["step"])
            ok = False
        for level in ("coarse", "fine"):
            if level in fa:
                good, what = close(fa[level]["f"][:], fb[level]["f"][:], tol)
                print(f"checkpoint {level}/f: {what}")
                ok &= good
    sys.exit(0 if ok else 1)


main()
