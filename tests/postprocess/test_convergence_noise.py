#!/usr/bin/python3
"""postprocess/convergence.py (observed order, Richardson estimate) and force_noise.py (the
low-pass noise measure of issue 13) on synthetic inputs whose answers are known in closed form:
period means f(L) = f_inf + C L^-p with chosen p and f_inf, and a force history made of a slow
harmonic plus a fast one of known amplitude."""

import json
import math
import pathlib
import tempfile
import unittest

import h5py
import numpy as np

from postprocess import convergence
from postprocess import force_noise


def write_run(folder, model, re, L, retraction, cl, cp, periods=10):
    folder.mkdir(parents=True)
    (folder / "config.toml").write_text(f"[ib]\nretraction_cells = {retraction}\n")
    rows = [{"period": k, "CL": cl, "CP": cp, "CT": 0.0, "CPL": cl / cp}
            for k in range(1, periods + 1)]
    (folder / "summary.json").write_text(json.dumps(
        {"model": model, "Re": re, "L_cells": L, "diverged": False, "periods": rows}))


class Convergence(unittest.TestCase):
    def test_order_and_richardson_of_a_power_law(self):
        for p, f_inf, c in ((2.0, 1.0, 2.0), (1.3, 0.3, -0.5), (0.7, 0.14, 0.9)):
            L = [16, 20, 24]
            f = [f_inf + c * x ** -p for x in L]
            q = convergence.observed_order(L, f)
            self.assertAlmostEqual(q, p, places=8)
            self.assertAlmostEqual(convergence.richardson(L, f, q), f_inf, places=10)

    def test_non_monotone_differences_have_no_order(self):
        self.assertIsNone(convergence.observed_order([12, 16, 20], [0.10, 0.12, 0.11]))

    def test_table_from_run_folders(self):
        with tempfile.TemporaryDirectory() as d:
            root = pathlib.Path(d)
            for L in (12, 16, 20):
                write_run(root / f"rev_{L}", "revolving", 100.0, L, 0.0,
                          0.3 - 0.5 * L ** -1.5, 0.4 + 2.0 * L ** -2.0)
            write_run(root / "rev_24_short", "revolving", 100.0, 24, 0.0, 0.29, 0.41, periods=4)
            runs = [convergence.load_run(f, 10) for f in convergence.run_dirs([str(root)])]
            text = convergence.table(runs, 10, markdown=True)
            cl_row = next(line for line in text.splitlines() if "C̄_L" in line)
            self.assertIn("(4)", cl_row)  # the short run is marked with its period
            # the three finest are 16, 20, 24 with the short run: not a power law any more,
            # so check the 12/16/20 estimate through the functions instead
            L = [12, 16, 20]
            f = [0.3 - 0.5 * x ** -1.5 for x in L]
            self.assertAlmostEqual(convergence.observed_order(L, f), 1.5, places=8)


class ForceNoise(unittest.TestCase):
    def test_noise_of_a_known_fast_harmonic(self):
        T, periods, fast, amp = 600, 4, 40, 0.01
        step = np.arange(0, periods * T + 1, dtype=np.float64)
        t = step / T
        cl = 0.1 + 0.05 * np.sin(2 * math.pi * t) + amp * np.sin(2 * math.pi * fast * t)
        with tempfile.TemporaryDirectory() as d:
            path = pathlib.Path(d) / "forces.h5"
            with h5py.File(path, "w") as h:
                for name, v in (("step", step), ("t_over_T", t), ("CL", cl),
                                ("CP", np.ones_like(t)), ("CT", np.zeros_like(t))):
                    h.create_dataset(name, data=v)
                h.attrs["period_steps"] = float(T)
            r = force_noise.analyse(str(path), 3, "CL", 20.0, 2)
        # rms of the fast harmonic over the rms of the whole signal, over whole periods
        want = (amp / math.sqrt(2)) / math.sqrt(0.1 ** 2 + 0.05 ** 2 / 2 + amp ** 2 / 2)
        self.assertAlmostEqual(r["noise_over_rms"] / want, 1.0, delta=0.02)
        self.assertAlmostEqual(r["mean"], 0.1, delta=1e-3)
        self.assertAlmostEqual(r["mean_filtered"], r["mean"], delta=1e-4)
        self.assertAlmostEqual(r["peaks_steps_amplitude"][0][0], T / fast, delta=0.5)


if __name__ == "__main__":
    unittest.main()
