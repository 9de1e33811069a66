#!/usr/bin/python3
"""The C++ writer and the Python reader meet: two short real runs of the built winglbm on 2
ranks, whose files the postprocess package reads, and the numbers it gets checked against the
run's own: summary.json, the table the run printed, and `winglbm check --json` for the grid.

- A revolving wing on the two-level grid (one period of 150 steps at L = 4): forces.h5 holds
  one row per step with t/T = step/period_steps; the coefficients the Python computes from
  Fx, Fy and P (eqs. 10-11) equal the C_L, C_T, C_P the C++ wrote; the per-period means the
  Python computes (coefficients.period_means: one implementation in Python, tested equal to
  the C++ PeriodAverager's), with the air constants the run wrote, equal summary.json's to
  1e-12, and the printed table to its 4 decimals; the field file's levels have the nodes, origins and spacings check plans.
- A Taylor-Green vortex on one periodic level (80 steps): the kinetic energy the Python sums
  from the field file (float32) equals summary.json's kinetic_energy_end to 1e-6, the last
  row of history.h5 equals it exactly, and the start equals the analytic 1/8 (U_ref^2 units:
  the mean of U^2 (sin^2 cos^2 cos^2 + cos^2 sin^2 cos^2) / 2 over whole wavelengths).

    test_round_trip.py WINGLBM WORKDIR MPIEXEC [MPIEXEC_FLAGS...]
"""

import json
import math
import pathlib
import re
import shutil
import subprocess
import sys
import unittest

import h5py
import numpy as np

from postprocess import coefficients, fields

BINARY, WORK, MPIEXEC = sys.argv[1], pathlib.Path(sys.argv[2]), sys.argv[3:]
del sys.argv[1:]
REPO = pathlib.Path(__file__).resolve().parents[2]
REL = 1e-12

WING_SETS = ["grid.L_cells=4", "grid.fine_L=5", "grid.domain_L=8", "grid.height_L=4",
             "time.period_steps=150", "time.periods=1", "output.fields_every_periods=1",
             "output.checkpoint_every_steps=0", "output.progress_seconds=1000"]
VORTEX_SETS = ["grid.L_cells=4", "time.period_steps=160", "time.periods=0.5",
               "output.fields_every_periods=0.5", "output.checkpoint_every_steps=0",
               "output.progress_seconds=1000"]


def sets(values):
    return [a for v in values for a in ("--set", v)]


def run(input_name, out, values):
    shutil.rmtree(out, ignore_errors=True)
    proc = subprocess.run([*MPIEXEC, "-np", "2", BINARY, "run", str(REPO / "inputs" / input_name),
                           "--out", str(out), *sets(values)], capture_output=True, text=True)
    if proc.returncode != 0:
        raise AssertionError(f"winglbm run failed:\n{proc.stdout}\n{proc.stderr}")
    return proc.stdout


def check_json(input_name, values):
    proc = subprocess.run([BINARY, "check", str(REPO / "inputs" / input_name), *sets(values),
                           "--ranks", "2", "--json"], capture_output=True, text=True, check=True)
    return json.loads(proc.stdout)


def close(a, b, rel=REL):
    return abs(a - b) <= rel * max(abs(a), abs(b), 1e-300)


class RevolvingWing(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = WORK / "wing"
        cls.stdout = run("default_revolving_re100_a45.toml", cls.dir, WING_SETS)
        cls.plan = check_json("default_revolving_re100_a45.toml", WING_SETS)
        cls.summary = json.loads((cls.dir / "summary.json").read_text())
        cls.data = coefficients.load_forces(cls.dir / "forces.h5")

    def test_rows_and_attributes(self):
        a, s = self.data["attrs"], self.summary
        steps = int(s["steps"])
        np.testing.assert_array_equal(self.data["step"], np.arange(1, steps + 1))
        np.testing.assert_allclose(self.data["t_over_T"], self.data["step"] / a["period_steps"],
                                   rtol=REL, atol=0)
        for key in ("Re", "U_ref", "L_cells", "period_steps", "tau_fine", "tau_coarse"):
            self.assertTrue(close(a[key], float(s[key])), key)
        for key in ("U_ref", "tau_fine", "tau_coarse", "period_steps"):
            self.assertTrue(close(a[key], float(self.plan[key])), key)
        self.assertEqual(a["case"], s["case"])
        # The physical constants behind F_L, P, PL: the same in forces.h5 and summary.json.
        self.assertEqual(coefficients.physical_constants(a), coefficients.physical_constants(s))
        self.assertEqual(a["model"], "revolving")

    def test_python_coefficients_equal_the_written_ones(self):
        stripped = {k: v for k, v in self.data.items() if k not in ("CL", "CT", "CP")}
        coefficients._fill_coefficients(stripped, "forces.h5")
        for c in ("CL", "CT", "CP"):
            scale = np.max(np.abs(self.data[c]))
            self.assertGreater(scale, 0, c)
            np.testing.assert_allclose(stripped[c], self.data[c], rtol=0, atol=REL * scale,
                                       err_msg=c)

    def test_period_means_equal_summary_and_printed_table(self):
        rows = coefficients.period_means(self.data)
        periods = self.summary["periods"]
        self.assertEqual([r["period"] for r in rows], [p["period"] for p in periods])
        self.assertEqual(len(rows), 1)
        for r, p in zip(rows, periods):
            for key in ("CL", "CP", "CT", "CPL", "F_L_mN", "P_mW", "PL_N_per_W"):
                scale = max(abs(p[key]), abs(p["CL"]), abs(p["CP"])) if key == "CT" else None
                if scale is None:
                    self.assertTrue(close(r[key], p[key]), f"{key}: {r[key]!r} vs {p[key]!r}")
                else:  # C_T of the revolving wing is ~0: relative to the period's coefficients
                    self.assertLessEqual(abs(r[key] - p[key]), REL * scale, key)
            self.assertEqual(r["samples"], 150)
        # The table the run printed: period, CL, CP, CT, CPL with 4 decimals.
        printed = re.findall(r"^\s*(\d+)\s+(-?[\d.]+)\s+(-?[\d.]+)\s+(-?[\d.]+)\s+(-?[\d.]+)\s",
                             self.stdout, flags=re.M)
        self.assertEqual(len(printed), len(rows), self.stdout)
        for r, line in zip(rows, printed):
            self.assertEqual(int(line[0]), r["period"])
            for key, text in zip(("CL", "CP", "CT", "CPL"), line[1:]):
                self.assertLessEqual(abs(float(text) - r[key]), 5e-5 + 1e-12, key)

    def test_field_file_matches_the_plan(self):
        data = fields.load_fields(self.dir / "fields" / "fields_00000150.h5")
        self.assertEqual(data["attrs"]["step"], 150)
        self.assertTrue(close(data["attrs"]["t_over_T"], 1.0))
        self.assertTrue(close(data["attrs"]["U_ref"], float(self.summary["U_ref"])))
        planned = {l["name"]: l for l in self.plan["levels"]}
        self.assertEqual(set(data["levels"]), set(planned))
        for name, level in data["levels"].items():
            np.testing.assert_array_equal(level["shape"], planned[name]["nodes"], err_msg=name)
            np.testing.assert_array_equal(level["origin"], planned[name]["origin"], err_msg=name)
            np.testing.assert_array_equal(level["spacing"], [planned[name]["spacing"]] * 3,
                                          err_msg=name)
            self.assertEqual(level["u"].shape, tuple(planned[name]["nodes"][::-1]) + (3,))
            self.assertTrue(np.all(np.isfinite(level["u"])) and np.all(np.isfinite(level["p"])))
        self.assertGreater(len(data["points"]), 0)


class TaylorGreen(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = WORK / "vortex"
        run("taylor_green_re100.toml", cls.dir, VORTEX_SETS)
        cls.summary = json.loads((cls.dir / "summary.json").read_text())

    def test_kinetic_energy_from_the_field_file(self):
        s = self.summary
        self.assertTrue(close(s["kinetic_energy_start"], 1 / 8), s["kinetic_energy_start"])
        with h5py.File(self.dir / "history.h5", "r") as f:
            energy, step = f["kinetic_energy"][...], f["step"][...]
        self.assertEqual(step[-1], s["steps"])
        self.assertEqual(energy[0], s["kinetic_energy_start"])
        self.assertEqual(energy[-1], s["kinetic_energy_end"])
        data = fields.load_fields(self.dir / "fields" / f"fields_{s['steps']:08d}.h5")
        (level,) = data["levels"].values()  # one periodic level
        u = level["u"].astype(np.float64) / s["U_ref"]
        from_fields = float(np.mean(0.5 * np.sum(u * u, axis=-1)))
        self.assertLess(abs(from_fields / s["kinetic_energy_end"] - 1), 1e-6,
                        (from_fields, s["kinetic_energy_end"]))
        self.assertLess(s["kinetic_energy_end"], s["kinetic_energy_start"])  # it decays


if __name__ == "__main__":
    unittest.main()
