#!/usr/bin/python3
"""Slurm resources for a winglbm input from `winglbm check`: ranks, memory per rank and time.

    jobs/slurm_sizing.py CONFIG.toml [--set k=v ...] [--ranks N] [--write job.sh]

prints the sbatch options (`--ntasks=64 --mem-per-cpu=2400M --time=10:30:00`) or, with
--write, a job script for that one run with the options as #SBATCH lines, which runs
jobs/slurm_run.sh and resubmits itself (same resources) until the run is complete. The per-rank
rate the time is sized for, and where it came from (--mlups-per-rank, check's calibrated rate
from `winglbm bench --calibrate`, or check's assumed one), goes to stderr and into the job
script's comment, so that stdout stays the options alone (`sbatch $(jobs/slurm_sizing.py ...)`).

Without --ranks the rank count is the smallest power of two whose estimated run time
(check's core-hours, rescaled from the per-rank rate check uses, `assumed_mlups_per_rank`
of its JSON, to --mlups-per-rank where given) fits in
--target-hours and whose peak memory per rank (check's `peak_mib_per_rank`: the populations
and interface buffers, plus a field file's buffers while one is written) fits in
--max-mem-mib. The memory asked for is that peak plus a quarter and 256 MiB. The time limit is
the estimate plus a quarter and 20 minutes, at most --max-hours; a longer run continues in
resubmitted jobs from its checkpoints.
"""

import argparse
import json
import math
import os
import pathlib
import shlex
import subprocess
import sys

REPO = pathlib.Path(__file__).resolve().parents[1]


def winglbm_binary(binary=None):
    """The executable: `binary` if given, else $WINGLBM_BINARY, else the in-tree build/winglbm."""
    return pathlib.Path(binary or os.environ.get("WINGLBM_BINARY") or REPO / "build" / "winglbm")


def check(config, sets=(), ranks=None, binary=None):
    """Runs `winglbm check --json` and returns its plan (every key of check's JSON object:
    mib_per_rank, core_hours, ranks, output_dir, warnings, levels, ...). Raises RuntimeError
    with check's message on failure."""
    cmd = [str(winglbm_binary(binary)), "check", str(config), "--json"]
    for s in sets:
        cmd += ["--set", s]
    if ranks:
        cmd += ["--ranks", str(ranks)]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError((proc.stdout + proc.stderr).strip())
    try:
        return json.loads(proc.stdout)
    except json.JSONDecodeError as e:
        raise RuntimeError(f"winglbm check --json printed no JSON ({e}):\n{proc.stdout}")


def hhmmss(hours):
    minutes = max(10, math.ceil(hours * 60))
    return f"{minutes // 60:02d}:{minutes % 60:02d}:00"


def size(config, sets=(), ranks=None, mlups_per_rank=None, target_hours=12.0,
         max_hours=24.0, max_mem_mib=4000.0, max_ranks=1024, binary=None):
    """{ranks, mem_per_cpu_mib, time, hours, core_hours, mib_per_rank, mlups_per_rank,
    rate_source} for one input; `mlups_per_rank`: the cluster's rate (default: the rate check
    uses for the chosen rank count, calibrated or assumed)."""
    def core_hours_of(plan):
        # --mlups-per-rank rescales the lattice updates' part; the immersed boundary's
        # calibrated forcing time (ib_core_hours, 0 without one) stays.
        scale = plan["assumed_mlups_per_rank"] / mlups_per_rank if mlups_per_rank else 1.0
        ib = plan.get("ib_core_hours", 0.0)
        return (plan["core_hours"] - ib) * scale + ib

    def peak(plan):  # older builds of check have no peak figure
        return plan.get("peak_mib_per_rank", plan["mib_per_rank"])

    first = check(config, sets, 1, binary)
    plan = first
    if ranks is None:
        # From the one-rank plan (time and memory scale about as 1/ranks), then confirmed.
        need = max(core_hours_of(first) / target_hours, peak(first) / max_mem_mib, 1.0)
        ranks = min(max_ranks, 2 ** math.ceil(math.log2(need) - 1e-9))
        while True:
            plan = first if ranks == 1 else check(config, sets, ranks, binary)
            if peak(plan) <= max_mem_mib or ranks >= max_ranks:
                break
            ranks *= 2
    elif ranks != 1:
        plan = check(config, sets, ranks, binary)
    # The plan of the chosen rank count: a calibration file may hold a rate for it.
    core_hours = core_hours_of(plan)
    rate = mlups_per_rank or plan["assumed_mlups_per_rank"]
    source = ("given (--mlups-per-rank)" if mlups_per_rank else
              f"winglbm check: {plan.get('rate_source', 'assumed')}")
    hours = core_hours / ranks
    return {"ranks": ranks, "mib_per_rank": plan["mib_per_rank"], "peak_mib_per_rank": peak(plan),
            "mem_per_cpu_mib": math.ceil(peak(plan) * 1.25 + 256),
            "hours": hours, "time": hhmmss(min(max_hours, hours * 1.25 + 1 / 3)),
            "core_hours": core_hours, "output_dir": plan["output_dir"],
            "mlups_per_rank": rate, "rate_source": source}


def rate_line(s):
    return f"rate {s['mlups_per_rank']:.4g} MLUPS per rank: {s['rate_source']}"


def sbatch_options(s):
    return [f"--ntasks={s['ranks']}", f"--mem-per-cpu={s['mem_per_cpu_mib']}M",
            f"--time={s['time']}"]


def job_script(name, options, body, comment):
    """A Slurm job script: #SBATCH lines for `options` and the checkpoint signal, then body."""
    lines = ["#!/usr/bin/env bash", *[f"# {c}" for c in comment.splitlines()],
             f"#SBATCH --job-name={name}", *[f"#SBATCH {o}" for o in options],
             "#SBATCH --signal=USR1@300", "#SBATCH --requeue", "set -euo pipefail", body]
    return "\n".join(lines) + "\n"


def binary_line(binary):
    """The job's `export WINGLBM_BINARY=...` line for jobs/slurm_run.sh ("" for the default)."""
    if not binary:
        return ""
    return f"export WINGLBM_BINARY={shlex.quote(str(pathlib.Path(binary).resolve()))}\n"


def single_run_script(config, sets, s, path, binary=None):
    config = pathlib.Path(config).resolve()
    path = pathlib.Path(path).resolve()
    args = " ".join(shlex.quote(a) for x in sets for a in ("--set", x))
    body = (f"root=${{WINGLBM_ROOT:-{shlex.quote(str(REPO))}}}\n{binary_line(binary)}"
            f"export WINGLBM_RESUBMIT={shlex.quote('sbatch ' + shlex.quote(str(path)))}\n"
            f"exec bash \"$root/jobs/slurm_run.sh\" {shlex.quote(str(config))} {args}")
    comment = (f"One winglbm run of {config.name}, sized by winglbm check: about "
               f"{s['core_hours']:.3g} core-hours, {s['hours']:.3g} h on {s['ranks']} ranks, "
               f"{s['mib_per_rank']:.0f} MiB per rank ({s['peak_mib_per_rank']:.0f} while a field "
               f"file is written).\n{rate_line(s)}\n"
               f"Submit with: sbatch {path}")
    options = sbatch_options(s) + [f"--output={path.parent}/{path.stem}-%j.out"]
    return job_script(config.stem, options, body, comment)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("config")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    p.add_argument("--ranks", type=int, help="rank count (default: chosen as above)")
    p.add_argument("--mlups-per-rank", type=float,
                   help="the cluster's per-rank speed for this case (default: the rate "
                   "winglbm check assumes, its assumed_mlups_per_rank)")
    p.add_argument("--target-hours", type=float, default=12.0)
    p.add_argument("--max-hours", type=float, default=24.0, help="the partition's limit")
    p.add_argument("--max-mem-mib", type=float, default=4000.0, help="memory per core")
    p.add_argument("--write", metavar="JOB.sh", help="write a job script for this run")
    p.add_argument("--binary", help="winglbm executable (default $WINGLBM_BINARY, else "
                   "build/winglbm of this repository)")
    a = p.parse_args(argv)
    try:
        s = size(a.config, a.set, a.ranks, a.mlups_per_rank, a.target_hours, a.max_hours,
                 a.max_mem_mib, binary=a.binary)
    except RuntimeError as e:
        print(e, file=sys.stderr)
        return 2
    print(rate_line(s), file=sys.stderr)
    if a.write:
        pathlib.Path(a.write).write_text(single_run_script(a.config, a.set, s, a.write, a.binary))
        print(f"wrote {a.write}: {' '.join(sbatch_options(s))}")
    else:
        print(" ".join(sbatch_options(s)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
