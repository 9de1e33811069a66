#!/usr/bin/env python3
"""Compares the per-period means of two winglbm runs: every period of DIR_B/summary.json must
equal DIR_A's (the same periods, each value to a relative 1e-12 of the period's largest
coefficient), and for each FORCES file given, the means postprocess/coefficients.py computes
from it must equal the summary.json beside it. Usage: compare_summaries.py DIR_A DIR_B [FORCES...]"""
import json
import os
import sys

from postprocess import coefficients  # the repository root on PYTHONPATH (long_runs.sh)

KEYS = ("CL", "CP", "CT", "CPL", "F_L_mN", "P_mW", "PL_N_per_W")
TOL = 1e-12


def periods(d):
    with open(os.path.join(d, "summary.json")) as f:
        return json.load(f)["periods"]


def same(a, b, what):
    """True when the period lists a and b agree; prints each difference."""
    ok = [p["period"] for p in a] == [p["period"] for p in b]
    if not ok:
        print(f"{what}: periods {[p['period'] for p in a]} and {[p['period'] for p in b]}")
    for pa, pb in zip(a, b):
        for k in KEYS:
            scale = max(abs(pa["CL"]), abs(pa["CP"]), abs(pa[k]), 1e-300)
            if k in ("F_L_mN", "P_mW", "PL_N_per_W"):
                scale = max(abs(pa[k]), 1e-300)
            diff = abs(pa[k] - pb[k]) / scale
            if diff > TOL:
                print(f"{what}: period {pa['period']} {k}: {pa[k]!r} and {pb[k]!r} ({diff:.2e})")
                ok = False
    print(f"{what}: {len(a)} periods, {'equal' if ok else 'DIFFERENT'}")
    return ok


def main():
    a, b, forces = sys.argv[1], sys.argv[2], sys.argv[3:]
    ok = same(periods(a), periods(b), f"{a} and {b}")
    for path in forces:
        rows = coefficients.period_means(coefficients.load_forces(path))
        ok &= same(periods(os.path.dirname(path) or "."), rows, f"summary and {path}")
    sys.exit(0 if ok else 1)


main()
