"""Grid convergence of period means: the table of issue 13 part 3.

Reads the runs of a resolution study (a sweep folder of jobs/sweep.py, or run folders), groups
them by model, Re and wing retraction, and prints for each group and coefficient (C_L, C_P,
C_PL) the period mean at every L, the observed order of convergence p from the three finest
L that reached the period, and a Richardson estimate of the L -> infinity value:

    f(L) = f_inf + C L^-p          (dx = L^-1 in wing units; T = 150 L keeps U_tip fixed)
    (f1 - f2) / (f2 - f3) = (L1^-p - L2^-p) / (L2^-p - L3^-p)      solved for p
    f_inf = f3 + (f3 - f2) / ((L3 / L2)^p - 1)

The period means are the solver's own (summary.json "periods", written by the run; the
same eqs. 10-12 as postprocess/coefficients.py). A run that has not reached `--period` takes
part with its last complete period, marked "(k)" in the table; it is then a different point
of the transient, said next to the value. With non-monotone differences p is undefined ("-")
and no estimate is given.

    /usr/bin/python3 -m postprocess.convergence SWEEP_DIR [--period 10] [--markdown]
"""

import argparse
import json
import math
import pathlib
import sys
import tomllib

from .inputs import HelpFormatter, InputError, run

COEFFICIENTS = ("CL", "CP", "CPL")
LABELS = {"CL": "C̄_L", "CP": "C̄_P", "CPL": "C_PL"}


def run_dirs(paths):
    """Run folders: each argument itself when it holds summary.json, else its sub-folders
    that do (a sweep folder)."""
    found = []
    for p in map(pathlib.Path, paths):
        if (p / "summary.json").is_file():
            found.append(p)
        elif p.is_dir():
            found.extend(sorted(d for d in p.iterdir() if (d / "summary.json").is_file()))
        else:
            raise InputError(f"{p}: no such folder")
    if not found:
        raise InputError("no run folder with a summary.json among " + ", ".join(paths))
    return found


def load_run(folder, period):
    with open(folder / "summary.json") as f:
        summary = json.load(f)
    retraction = 0.0
    config = folder / "config.toml"
    if config.is_file():
        with open(config, "rb") as f:
            retraction = float(tomllib.load(f).get("ib", {}).get("retraction_cells", 0.0))
    periods = [p for p in summary.get("periods", []) if p["period"] <= period]
    if not periods or summary.get("diverged"):
        return None
    chosen = periods[-1]
    return {"model": summary["model"], "Re": float(summary["Re"]), "retraction": retraction,
            "L": int(summary["L_cells"]), "period": int(chosen["period"]),
            **{c: float(chosen[c]) for c in COEFFICIENTS}}


def observed_order(L, f):
    """p of f(L) = f_inf + C L^-p through three points (L ascending), or None."""
    d12, d23 = f[0] - f[1], f[1] - f[2]
    if d12 == 0 or d23 == 0 or (d12 > 0) != (d23 > 0):
        return None
    target = d12 / d23

    def ratio(p):
        a, b, c = (x ** -p for x in L)
        return (a - b) / (b - c)

    lo, hi = 0.05, 8.0
    if not (min(ratio(lo), ratio(hi)) <= target <= max(ratio(lo), ratio(hi))):
        return None
    for _ in range(200):  # ratio(p) increases with p for L1 < L2 < L3
        mid = 0.5 * (lo + hi)
        if ratio(mid) < target:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def richardson(L, f, p):
    return f[2] + (f[2] - f[1]) / ((L[2] / L[1]) ** p - 1)


def table(runs, period, markdown):
    groups = {}
    for r in runs:
        groups.setdefault((r["model"], r["Re"], r["retraction"]), []).append(r)
    all_L = sorted({r["L"] for r in runs})
    lines = []
    head = ["model", "Re", "r (cells)", "coef."] + [f"L = {L}" for L in all_L] + ["p", "L → ∞"]
    lines.append("| " + " | ".join(head) + " |")
    lines.append("|" + "---|" * len(head))
    for (model, Re, retraction), rs in sorted(groups.items()):
        by_L = {r["L"]: r for r in rs}
        Ls = sorted(by_L)
        for c in COEFFICIENTS:
            cells = []
            for L in all_L:
                if L not in by_L:
                    cells.append("")
                    continue
                r = by_L[L]
                mark = "" if r["period"] == period else f" ({r['period']})"
                cells.append(f"{r[c]:.4f}{mark}")
            p = est = None
            if len(Ls) >= 3:
                L3 = Ls[-3:]
                f3 = [by_L[L][c] for L in L3]
                p = observed_order(L3, f3)
                if p is not None:
                    est = richardson(L3, f3, p)
            row = [model, f"{Re:g}", f"{retraction:g}", LABELS[c]] + cells
            row += [f"{p:.2f}" if p else "-", f"{est:.4f}" if est is not None else "-"]
            lines.append("| " + " | ".join(row) + " |")
    if not markdown:
        return "\n".join(line.replace("|", " ").strip() for line in lines if "---" not in line)
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=HelpFormatter)
    parser.add_argument("runs", nargs="+", help="a sweep folder or run folders")
    parser.add_argument("--period", type=int, default=10, help="the period whose means are compared")
    parser.add_argument("--markdown", action="store_true", help="a Markdown table")
    parser.add_argument("--json", action="store_true", help="the per-run means as JSON")
    args = parser.parse_args(argv)
    runs = [r for r in (load_run(d, args.period) for d in run_dirs(args.runs)) if r]
    if args.json:
        print(json.dumps(runs, indent=1))
        return 0
    print(table(runs, args.period, args.markdown))
    return 0


if __name__ == "__main__":
    sys.exit(run(main))
