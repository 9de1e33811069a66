#!/usr/bin/env python3
"""Issue 15's speed figures as medians over samples interleaved with the ceiling.

On this shared host the memory bandwidth moves by up to 2x within seconds
(../shared/tools/roofline gave 397.7 and 232.8 MLUPS double two seconds apart on 2026-12-24),
so a figure against a ceiling taken a minute before it says little, and "best of five repeats
against the ceilings before and after" (jobs/bench_issue15.sh) gives ranges like 0.61-1.17.
Here each figure is many short samples, each lying between two ceilings measured right before
and right after it. A sample is one `winglbm bench` (the best of its few repeats, as roofline
keeps the best of its ten copies); its fraction is its MLUPS over the mean of the two ceilings
around it (and, the cautious reading, over the higher of the two). The figure is the median
of the samples' fractions, with the quartiles, the range and how many reached the target.

Figures (--figures, comma-separated; both by default):
  kernel     `bench --cells 160`, in place (aa), on 1 and 2 ranks, double and float; the
             target is 0.9 of the ceiling (issue 15, target 2).
  two_level  `bench --cells 480 --fine-fraction 0.25 --pair` on 2 ranks: the paper's grid
             (coarse 240^3, fine block 121^3). One bench of --rounds repeats, the modes of a
             repeat timed in turn, the order reversed every other repeat; per repeat the
             multi-block overhead against one level of as many updates, one step at a time
             with the coarse steps paired (run --pair always), and the faster of the two (at best
             run --pair auto, the default); the medians over the repeats
             against the target of 10 % (issue 15, target 3), and the paired two-level's
             fraction of the ceilings around the bench.

Usage: jobs/bench_sampled.py [--rounds N] [--figures kernel,two_level] [--json FILE]
  WINGLBM   the binary (default build/winglbm of this checkout)
  ROOFLINE  the ceiling tool (default ../shared/tools/roofline beside the checkout)
  MPIRUN    the launcher (default mpirun; --bind-to core, and --allow-run-as-root as root)
About 6 minutes with the default 9 rounds on the 2-core development machine (the two-level
bench holds ~9 GB); run it with nothing else running.
"""

import argparse
import json
import os
import re
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def ceiling(roofline, threads, precision):
    """The D3Q15 ceiling in MLUPS that roofline measures now, on `threads` threads."""
    out = subprocess.run([roofline, str(threads)], capture_output=True, text=True,
                         check=True).stdout
    m = re.search(rf"d3q15_ceiling_MLUPS_{precision}=([0-9.]+)", out)
    if not m:
        raise RuntimeError(f"{roofline} printed no d3q15_ceiling_MLUPS_{precision}: {out!r}")
    return float(m.group(1))


def launcher():
    """mpirun and its flags: one rank per core; mpirun refuses root without the second flag."""
    cmd = [os.environ.get("MPIRUN", "mpirun"), "--bind-to", "core"]
    if os.geteuid() == 0:
        cmd.append("--allow-run-as-root")
    return cmd


def bench(winglbm, ranks, args):
    cmd = launcher() + ["-np", str(ranks), winglbm, "bench"] + [str(a) for a in args]
    return subprocess.run(cmd, capture_output=True, text=True, check=True).stdout


def mlups(text):
    m = re.search(r"^mlups=([0-9.]+)", text, re.M)
    if not m:
        raise RuntimeError(f"bench printed no mlups= line: {text[-400:]!r}")
    return float(m.group(1))


REPEAT = re.compile(
    r"^bench: repeat (\d+): two-level ([0-9.]+) MLUPS, uncoupled levels ([0-9.]+), "
    r"one level ([0-9.]+): coupling overhead (-?[0-9.]+) %, multi-block overhead "
    r"(-?[0-9.]+) %(?:; paired ([0-9.]+) MLUPS, multi-block overhead (-?[0-9.]+) %)?", re.M)


def two_level_repeats(text):
    """The per-repeat lines of `bench --fine-fraction` (with --pair: the paired figures too)."""
    rows = []
    for m in REPEAT.finditer(text):
        row = {"repeat": int(m.group(1)), "two_level": float(m.group(2)),
               "uncoupled": float(m.group(3)), "one_level": float(m.group(4)),
               "coupling_overhead": float(m.group(5)), "overhead": float(m.group(6))}
        if m.group(7):
            row["paired"] = float(m.group(7))
            row["paired_overhead"] = float(m.group(8))
        rows.append(row)
    return rows


def summary(values):
    """Median, quartiles (inclusive method) and range of a list of numbers."""
    v = sorted(values)
    if len(v) >= 2:
        q1, _, q3 = statistics.quantiles(v, n=4, method="inclusive")
    else:
        q1 = q3 = v[0]
    return {"n": len(v), "median": statistics.median(v), "q1": q1, "q3": q3,
            "min": v[0], "max": v[-1]}


def sample_with_ceilings(measure, read_ceiling, rounds):
    """`rounds` samples, each between two ceilings: c0, m1, c1, m2, c2, ..."""
    samples = []
    before = read_ceiling()
    for _ in range(rounds):
        m = measure()
        after = read_ceiling()
        samples.append({"mlups": m, "ceiling_before": before, "ceiling_after": after,
                        "fraction": m / ((before + after) / 2),
                        "fraction_of_higher": m / max(before, after)})
        before = after
    return samples


def describe_fractions(samples, target):
    f = summary([s["fraction"] for s in samples])
    h = summary([s["fraction_of_higher"] for s in samples])
    m = summary([s["mlups"] for s in samples])
    c = [x for s in samples for x in (s["ceiling_before"], s["ceiling_after"])]
    reached = sum(s["fraction"] >= target for s in samples)
    return (f"fraction of the ceiling median {f['median']:.2f} (quartiles {f['q1']:.2f}.."
            f"{f['q3']:.2f}, range {f['min']:.2f}..{f['max']:.2f}; of the higher ceiling "
            f"{h['median']:.2f}), {reached} of {f['n']} samples >= {target}; MLUPS median "
            f"{m['median']:.1f}, ceilings {min(c):.1f}..{max(c):.1f}")


def kernel_figures(winglbm, roofline, rounds, out):
    for precision in ("double", "float"):
        for ranks in (1, 2):
            samples = sample_with_ceilings(
                lambda: mlups(bench(winglbm, ranks, ["--cells", 160, "--steps", 20, "--repeat", 3,
                                                     "--precision", precision])),
                lambda: ceiling(roofline, ranks, precision), rounds)
            print(f"kernel {precision} ranks={ranks}: {describe_fractions(samples, 0.9)}",
                  flush=True)
            out.append({"figure": "kernel", "precision": precision, "ranks": ranks,
                        "samples": samples})


def describe_overheads(rows, key, target):
    s = summary([r[key] for r in rows])
    reached = sum(r[key] <= target for r in rows)
    return (f"median {s['median']:.1f} % (quartiles {s['q1']:.1f}..{s['q3']:.1f}, range "
            f"{s['min']:.1f}..{s['max']:.1f}), {reached} of {s['n']} repeats <= {target:g} %")


def two_level_figures(winglbm, roofline, rounds, out):
    before = ceiling(roofline, 2, "double")
    text = bench(winglbm, 2, ["--cells", 480, "--fine-fraction", 0.25, "--pair", "--steps", 6,
                              "--repeat", rounds])
    after = ceiling(roofline, 2, "double")
    rows = two_level_repeats(text)
    if not rows or "paired_overhead" not in rows[0]:
        raise RuntimeError("bench --fine-fraction --pair printed no paired repeat lines")
    paired = summary([r["paired"] for r in rows])
    print("two-level (bench --cells 480 --fine-fraction 0.25 --pair, 2 ranks, "
          f"{len(rows)} repeats; ceiling {before:.1f} before, {after:.1f} after):")
    # run --pair auto measures both as it goes and keeps the faster (app/pair_choice.hpp); the
    # lower of a repeat's two noisy figures is at best what it reaches
    for r in rows:
        r["chosen_overhead"] = min(r["overhead"], r["paired_overhead"])
    print(f"  multi-block overhead, one step at a time: {describe_overheads(rows, 'overhead', 10)}")
    print("  multi-block overhead, coarse steps paired (run --pair always): "
          f"{describe_overheads(rows, 'paired_overhead', 10)}")
    print("  multi-block overhead, the faster of the two in each repeat (at best run --pair "
          "auto): "
          f"{describe_overheads(rows, 'chosen_overhead', 10)}")
    print(f"  coupling (interface) overhead: {describe_overheads(rows, 'coupling_overhead', 10)}")
    print(f"  paired two-level MLUPS median {paired['median']:.1f}: "
          f"{paired['median'] / ((before + after) / 2):.2f} of the mean ceiling", flush=True)
    out.append({"figure": "two_level", "ceiling_before": before, "ceiling_after": after,
                "repeats": rows})


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--rounds", type=int, default=9,
                   help="samples per kernel figure, repeats of the two-level bench (default 9)")
    p.add_argument("--figures", default="kernel,two_level")
    p.add_argument("--json", help="write every sample here")
    a = p.parse_args(argv)
    figures = a.figures.split(",")
    unknown = set(figures) - {"kernel", "two_level"}
    if unknown:
        p.error(f"--figures: unknown {', '.join(sorted(unknown))} (allowed: kernel, two_level)")
    if a.rounds < 1:
        p.error(f"--rounds: {a.rounds} (at least 1)")
    winglbm = os.environ.get("WINGLBM", str(ROOT / "build" / "winglbm"))
    roofline = os.environ.get("ROOFLINE", str(ROOT.parent / "shared" / "tools" / "roofline"))
    src = subprocess.run(["git", "-C", str(ROOT), "log", "--oneline", "-1"], capture_output=True,
                         text=True).stdout.strip()
    print(f"binary {winglbm}\nsource {src[:60]}\nload at start {os.getloadavg()[0]:.2f}",
          flush=True)
    out = []
    if "kernel" in figures:
        kernel_figures(winglbm, roofline, a.rounds, out)
    if "two_level" in figures:
        two_level_figures(winglbm, roofline, a.rounds, out)
    print(f"load at end {os.getloadavg()[0]:.2f}")
    if a.json:
        Path(a.json).write_text(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
