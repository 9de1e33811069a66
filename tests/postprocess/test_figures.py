#!/usr/bin/python3
"""postprocess/figures.py on a tiny synthetic sweep: runs whose forces.h5 hold
C_L = A + B sin(2 pi t/T) + E t/T, C_P = P0 + Q cos(2 pi t/T) + G t/T, C_T = C0 + D sin(4 pi t/T)
with constants that differ per run. Sampled every step, the sine and cosine sum to zero over
a period, so the mean over (k-1)T < t <= kT is A + E m_k (and P0 + G m_k, C0) with
m_k = (k - 1) + (N + 1)/(2N): the test checks every CSV against these closed forms."""

import csv
import json
import math
import pathlib
import subprocess
import sys
import tempfile
import unittest

import h5py
import numpy as np

from synthetic import AIR_KEYS, script

N = 20  # steps per period
RHO, NU, LENGTH = 1.205, 1.512e-5, 18.1e-3  # air and L = 18.1 mm (DESIGN.md section 1)


def run_specs():
    """(name, model, Re, parameters, periods) of the synthetic sweep."""
    specs = []
    for a in (0, 45, 90):
        specs.append((f"f_am{a}", "flapping", 500, dict(alpha_m_deg=a), 10))
    for t in (30, 60):
        specs.append((f"f_tm{t}", "flapping", 500, dict(theta_m_deg=t), 12))  # 12: use the 10th
    for g in (60, 120):
        specs.append((f"f_g{g}", "flapping", 500, dict(gamma_deg=g), 10))
    specs.append(("f_best100", "flapping", 100, {}, 10))
    specs.append(("f_best200_short", "flapping", 200, {}, 3))  # fewer periods: the third
    for re in (100, 200):
        for a in (30, 45, 60):
            specs.append((f"r_re{re}_a{a}", "revolving", re, dict(alpha_deg=a), 10))
    specs.append(("r_re200_a45_h2", "revolving", 200, dict(alpha_deg=45, height_L=2.0), 10))
    return specs


def constants(i):
    return dict(A=0.3 + 0.05 * i, B=0.7, E=0.01 * (i % 4), P0=1.0 + 0.1 * i, Q=0.4,
                G=-0.005 * (i % 3), C0=0.02 * i - 0.1, D=0.3)


def signals(c, t):
    return (c["A"] + c["B"] * np.sin(2 * np.pi * t) + c["E"] * t,
            c["P0"] + c["Q"] * np.cos(2 * np.pi * t) + c["G"] * t,
            c["C0"] + c["D"] * np.sin(4 * np.pi * t))


def expected(c, k, re):
    """Closed-form means over period k and the dimensional values for air."""
    m = (k - 1) + (N + 1) / (2 * N)
    cl, cp, ct = c["A"] + c["E"] * m, c["P0"] + c["G"] * m, c["C0"]
    u = re * NU / LENGTH
    q = 0.5 * RHO * u * u * 2 * LENGTH ** 2  # N per unit C_L
    return {"CL": cl, "CP": cp, "CT": ct, "CPL": cl / cp, "F_L_mN": 1e3 * cl * q,
            "P_mW": 1e3 * cp * q * u, "PL_N_per_W": cl / (cp * u),
            "F_net_mN": 1e3 * RHO * u * u * LENGTH ** 2 * math.hypot(cl, ct)}


def write_run(run_dir, model, re, params, periods, c):
    run_dir.mkdir(parents=True)
    steps = np.arange(0, periods * N + 1, dtype=np.float64)
    t = steps / N
    cl, cp, ct = signals(c, t)
    with h5py.File(run_dir / "forces.h5", "w") as h:
        for name, v in dict(step=steps, t_over_T=t, CL=cl, CP=cp, CT=ct,
                            Fx=-ct, Fy=cl, Fz=0 * t, P=cp).items():
            h.create_dataset(name, data=v, maxshape=(None,))
        for name, v in dict(Re=re, U_ref=0.05, L_cells=10.0, period_steps=float(N),
                            tau_fine=0.52, tau_coarse=0.51, **AIR_KEYS).items():
            h.attrs[name] = np.float64(v)
    flap = dict(alpha_m_deg=90.0, theta_m_deg=45.0, gamma_deg=90.0)
    rev = dict(alpha_deg=45.0)
    height = params.pop("height_L", 6.0)
    (flap if model == "flapping" else rev).update({k: float(v) for k, v in params.items()})
    (run_dir / "config.toml").write_text(
        f'[case]\nname = "{run_dir.name}"\nmodel = "{model}"\n[flow]\nRe = {float(re)}\n'
        f"[grid]\nL_cells = 10\nheight_L = {height}\n[time]\nperiod_steps = {N}\n"
        f"periods = {float(periods)}\n[revolving]\nalpha_deg = {rev['alpha_deg']}\n"
        "[flapping]\n" + "".join(f"{k} = {v}\n" for k, v in flap.items()))


class Figures(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.sweep = pathlib.Path(cls.tmp.name) / "sweep"
        cls.runs = {}
        points = []
        for i, (name, model, re, params, periods) in enumerate(run_specs()):
            c = constants(i)
            write_run(cls.sweep / name, model, re, dict(params), periods, c)
            cls.runs[name] = dict(c=c, re=re, periods=periods)
            points.append({"index": i, "name": name, "dir": name})
        (cls.sweep / "manifest.json").write_text(json.dumps({"name": "syn", "points": points}))

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def draw(self, figure):
        out = pathlib.Path(self.tmp.name) / f"out{figure}"
        proc = subprocess.run([*script("figures"), figure, str(self.sweep), "-o",
                               str(out)], capture_output=True, text=True)
        self.assertEqual(proc.returncode, 0, proc.stdout + proc.stderr)
        png = out / f"fig{figure}.png"
        self.assertTrue(png.is_file() and png.stat().st_size > 5000)
        self.assertEqual(png.read_bytes()[:8], b"\x89PNG\r\n\x1a\n")
        self.assertTrue((out / f"fig{figure}.pdf").is_file())
        with open(out / f"fig{figure}.csv") as f:
            return list(csv.DictReader(f))

    def check_means(self, rows, keys=("CL", "CP", "CT", "CPL")):
        for row in rows:
            run = self.runs[row["name"]]
            k = 10 if run["periods"] >= 10 else run["periods"]
            self.assertEqual(int(row["period"]), k, row["name"])
            want = expected(run["c"], k, run["re"])
            for key in keys:
                self.assertAlmostEqual(float(row[key]), want[key],
                                       delta=1e-9 * max(1.0, abs(want[key])),
                                       msg=f"{row['name']} {key}")

    def names(self, rows, panel=None):
        return sorted(r["name"] for r in rows if panel is None or r["panel"] == panel)

    def test_figure4_three_parameter_sweeps(self):
        rows = self.draw("4")
        self.assertEqual(self.names(rows, "a"), ["f_am0", "f_am45", "f_am90"])
        self.assertEqual(self.names(rows, "b"), ["f_am90", "f_tm30", "f_tm60"])
        self.assertEqual(self.names(rows, "c"), ["f_am90", "f_g120", "f_g60"])
        self.check_means(rows)

    def test_figure6_histories_over_the_tenth_period(self):
        rows = self.draw("6")
        self.assertEqual(sorted({r["name"] for r in rows}), ["r_re100_a45", "r_re200_a45"])
        for row in rows:
            t = float(row["t_over_T"])
            self.assertTrue(9 < t <= 10 + 1e-12)
            cl, cp, _ = signals(self.runs[row["name"]]["c"], t)
            self.assertAlmostEqual(float(row["CL"]), cl, delta=1e-12)
            self.assertAlmostEqual(float(row["CP"]), cp, delta=1e-12)
        self.assertEqual(len(rows), 2 * N)

    def test_figure7_alpha_sweep_at_the_default_height(self):
        rows = self.draw("7")
        self.assertEqual(self.names(rows), sorted(f"r_re{re}_a{a}" for re in (100, 200)
                                                   for a in (30, 45, 60)))
        self.check_means(rows)

    def test_figure10_height(self):
        rows = self.draw("10")
        self.assertEqual(self.names(rows), ["r_re100_a45", "r_re200_a45", "r_re200_a45_h2"])
        self.check_means(rows)
        self.assertEqual(sorted(float(r["height_L"]) for r in rows), [2.0, 6.0, 6.0])

    def test_figures11_to_13_best_parameters(self):
        # flapping at (90, 45, 90) and revolving at 45 deg, H = 6 L; the short run by its third
        for figure in ("11", "12", "13"):
            rows = self.draw(figure)
            self.assertEqual(self.names(rows),
                             sorted(["f_am90", "f_best100", "f_best200_short",
                                     "r_re100_a45", "r_re200_a45"]), figure)
            self.check_means(rows, ("CL", "CP", "CPL", "F_L_mN", "P_mW", "PL_N_per_W",
                                    "F_net_mN"))


if __name__ == "__main__":
    unittest.main()
