#!/usr/bin/python3
"""Measured strong or weak scaling: `winglbm bench` (or a short `winglbm run --profile` of an
input) over 1, 2, 4, ... ranks, printed as the measured columns of jobs/scaling_model.py's
table (ranks, ms per fine step, communication share, strong or weak efficiency). Run by
jobs/slurm_strong_scaling.sh and jobs/slurm_weak_scaling.sh inside a Slurm job.

    jobs/scaling_measure.py strong|weak [--max-ranks N] [--cells C] [--fine-fraction F]
                            [--steps S] [--repeat R] [--config CONFIG.toml --periods P]
                            [--launcher srun] [--binary WINGLBM] [--out DIR]

- bench (default): the two-level grid of --cells (the domain at the fine spacing; weak
  scaling grows it as cells x ranks^(1/3), rounded to even, so that each rank keeps its
  nodes) with a block of --fine-fraction; time per fine step = updates per coarse step /
  (MLUPS x 2). bench does not time the halo on its own, so the comm column is empty.
- --config (strong only): a short run of the input (--periods of it, no field files or
  checkpoints) with --profile; time per fine step and the halo exchange's share of the time
  step (sweeps, interface, halo, immersed boundary) from summary.json's "profile", the
  column the model's comm % predicts.

Efficiency: strong, (rate per rank at N) / (rate per rank at the first N); weak, (time per
step at the first N) / (time per step at N).
"""

import argparse
import json
import os
import pathlib
import re
import shlex
import subprocess
import sys

REPO = pathlib.Path(__file__).resolve().parents[1]


def rank_counts(max_ranks):
    counts, r = [], 1
    while r <= max_ranks:
        counts.append(r)
        r *= 2
    return counts


def weak_cells(cells, ranks):
    """The weak-scaling domain side: cells x ranks^(1/3), even (the two-level grid's rule)."""
    side = round(cells * ranks ** (1 / 3))
    return side + side % 2


def launch(launcher, ranks, args):
    cmd = [*shlex.split(launcher), f"--ntasks={ranks}", *map(str, args)]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed:\n{proc.stdout}{proc.stderr}")
    return proc.stdout


def bench_point(a, binary, ranks, cells):
    out = launch(a.launcher, ranks, [binary, "bench", "--cells", cells, "--fine-fraction",
                                     a.fine_fraction, "--steps", a.steps, "--repeat",
                                     a.repeat])
    mlups = float(re.search(r"^mlups=([0-9.]+)$", out, re.M)[1])
    updates = float(re.search(r"([0-9.e+]+) updates per coarse step", out)[1])
    return {"ranks": ranks, "cells": cells, "mlups": mlups,
            "step_ms": 1e3 * updates / (mlups * 1e6) / 2, "comm": None}


def run_point(a, binary, ranks):
    out_dir = pathlib.Path(a.out) / f"ranks_{ranks}"
    launch(a.launcher, ranks, [binary, "run", a.config, "--out", out_dir, "--profile",
                               "--set", f"time.periods={a.periods}",
                               "--set", "output.fields_every_periods=0",
                               "--set", "output.checkpoint_every_steps=0"])
    summary = json.loads((out_dir / "summary.json").read_text())
    phases = summary["profile"]["phases"]
    step = sum(phases.get(k, 0.0) for k in ("coarse_sweep", "fine_sweep", "interface_c2f",
                                             "interface_f2c", "halo_exchange",
                                             "immersed_boundary", "immersed_boundary_sums",
                                             "rank_wait_before_ib"))
    fine_steps = max(1, summary["steps"])
    return {"ranks": ranks, "cells": None, "mlups": summary["mlups"],
            "step_ms": 1e3 * step / fine_steps, "comm": phases["halo_exchange"] / step}


def table(mode, rows):
    lines = [f"{'ranks':>6} {'cells':>6} {'MLUPS':>10} {'MLUPS/rank':>11} {'step ms':>9} "
             f"{'comm %':>7} {'eff %':>6}"]
    first = rows[0]
    for r in rows:
        if mode == "strong":
            eff = (r["mlups"] / r["ranks"]) / (first["mlups"] / first["ranks"])
        else:
            eff = first["step_ms"] / r["step_ms"]
        comm = "-" if r["comm"] is None else f"{100 * r['comm']:.1f}"
        cells = "-" if r["cells"] is None else str(r["cells"])
        lines.append(f"{r['ranks']:>6} {cells:>6} {r['mlups']:>10.2f} "
                     f"{r['mlups'] / r['ranks']:>11.2f} {r['step_ms']:>9.3f} {comm:>7} "
                     f"{100 * eff:>6.1f}")
    return "\n".join(lines)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("mode", choices=["strong", "weak"])
    p.add_argument("--max-ranks", type=int,
                   default=int(os.environ.get("SLURM_NTASKS", "1")),
                   help="largest rank count (default $SLURM_NTASKS)")
    p.add_argument("--cells", type=int, default=480,
                   help="bench's domain side (weak: at the first rank count)")
    p.add_argument("--fine-fraction", type=float, default=0.25)
    p.add_argument("--steps", type=int, default=10)
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--config", help="strong: a short run of this input instead of bench")
    p.add_argument("--periods", type=float, default=0.05, help="with --config")
    p.add_argument("--launcher", default=os.environ.get("WINGLBM_LAUNCHER", "srun"))
    p.add_argument("--binary", default=os.environ.get("WINGLBM_BINARY") or
                   str(REPO / "build" / "winglbm"))
    p.add_argument("--out", default="scaling_runs", help="with --config: the runs' folders")
    a = p.parse_args(argv)
    if a.config and a.mode == "weak":
        p.error("--config measures strong scaling only (weak scaling needs the grid to grow)")
    rows = []
    try:
        for ranks in rank_counts(a.max_ranks):
            if a.config:
                rows.append(run_point(a, a.binary, ranks))
            else:
                cells = a.cells if a.mode == "strong" else weak_cells(a.cells, ranks)
                rows.append(bench_point(a, a.binary, ranks, cells))
            print(table(a.mode, rows).splitlines()[-1], file=sys.stderr, flush=True)
    except RuntimeError as e:
        print(e, file=sys.stderr)
        return 1
    what = f"a short run of {a.config}" if a.config else (
        f"bench --cells {a.cells} --fine-fraction {a.fine_fraction}")
    print(f"# {a.mode} scaling, {what}; step ms per fine step"
          + ("" if a.config else "; comm: not timed by bench"))
    print(table(a.mode, rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
