#!/usr/bin/env python3
"""Stability map of the collision operators: stable / blown up, BGK against TRT and MRT.

Runs `winglbm run` point by point (one rank each) over tau_f x U x {uniform, two-level} x
{bgk, trt, mrt} and writes a markdown table. A point is "blown up" when the run stops on
non-finite values (exit status 1, "DIVERGED"), "stable" when it reaches the end.

Cases (lattice units of the fine level; nu = (tau_f - 1/2)/3, Re = U L / nu, T = 2 pi L / U):
  taylor_green  model none, a Taylor-Green vortex of amplitude U in a periodic box of
                4L = 32 cells (L = 8), uniform; two-level with a fine block of 2L = 16 cells
                in the middle, which the vortices' fluid crosses. --steps fine steps.
  revolving     the paper's revolving wing (alpha_r = 45 deg) at L = 8 in the 12L box with
                the 3L fine block (two-level) or on one uniform fine level; --periods periods.

Usage: /usr/bin/python3 jobs/stability_map.py [--case taylor_green|revolving] [--steps N]
         [--periods P] [--taus 0.5005,0.501,...] [--speeds 0.02,0.05,0.1]
         [--levels uniform,two_level] [--collisions bgk,trt,mrt] [--out docs/...md]
"""
import argparse
import math
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def point(args, case, level, collision, tau, u):
    L = 8
    T = max(1, round(2 * math.pi * L / u))
    u_ref = 2 * math.pi * L / T
    re = u_ref * L / ((tau - 0.5) / 3)
    sets = [f"flow.Re={re!r}", f"time.period_steps={T}", f"grid.L_cells={L}",
            f"lattice.collision={collision}", "output.fields_every_periods=0",
            "output.forces_every_steps=100", "output.progress_seconds=1000"]
    if case == "taylor_green":
        config = os.path.join(ROOT, "inputs", "taylor_green_re100.toml")
        sets += ["grid.domain_L=4", "grid.height_L=2",
                 f"grid.fine_L={2 if level == 'two_level' else 0}",
                 f"time.periods={args.steps / T!r}"]
    else:
        config = os.path.join(ROOT, "inputs", "default_revolving_re100_a45.toml")
        sets += [f"grid.fine_L={3 if level == 'two_level' else 0}",
                 f"time.periods={args.periods!r}", "output.checkpoint_every_steps=0"]
    out = f"/tmp/stability_map/{case}_{level}_{collision}_{tau}_{u}"
    cmd = [args.winglbm, "run", config, "--out", out]
    for s in sets:
        cmd += ["--set", s]
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True)
    text = p.stdout + p.stderr
    if p.returncode == 0:
        verdict = "stable"
    elif "DIVERGED" in text or p.returncode == 1:
        verdict = "blown up"
        for line in text.splitlines():
            if "DIVERGED" in line or "diverged" in line:
                verdict = "blown up (" + line.strip()[:60] + ")"
                break
    else:
        verdict = f"error {p.returncode}: {text.strip().splitlines()[-1][:80] if text.strip() else ''}"
    return verdict, time.time() - t0, re, T


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--case", default="taylor_green", choices=["taylor_green", "revolving"])
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--periods", type=float, default=1.0)
    ap.add_argument("--taus", default="0.5005,0.501,0.502,0.505,0.51,0.52")
    ap.add_argument("--speeds", default="0.02,0.05,0.1")
    ap.add_argument("--levels", default="uniform,two_level")
    ap.add_argument("--collisions", default="bgk,trt,mrt")
    ap.add_argument("--winglbm", default=os.path.join(ROOT, "build", "winglbm"))
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    taus = [float(t) for t in args.taus.split(",")]
    speeds = [float(u) for u in args.speeds.split(",")]
    rows = []
    for level in args.levels.split(","):
        for u in speeds:
            for tau in taus:
                cells = []
                for col in args.collisions.split(","):
                    verdict, seconds, re, T = point(args, args.case, level, col, tau, u)
                    cells.append(verdict)
                    print(f"{args.case} {level} U={u} tau_f={tau} (Re {re:.0f}, T {T}) {col}: "
                          f"{verdict}", flush=True)
                rows.append((level, u, tau, re, cells))
    header = ("| level | U | tau_f | Re | " + " | ".join(args.collisions.split(",")) + " |\n"
              "|---|---|---|---|" + "---|" * len(args.collisions.split(",")) + "\n")
    table = header + "".join(f"| {l} | {u} | {t} | {re:.0f} | " + " | ".join(c) + " |\n"
                             for l, u, t, re, c in rows)
    print(table)
    if args.out:
        with open(args.out, "a") as f:
            f.write(table + "\n")


if __name__ == "__main__":
    sys.exit(main())
