#!/usr/bin/python3
"""postprocess/coefficients.py against a forces.h5 whose per-period means are known in
closed form (tests/postprocess/synthetic.py), and the dimensional values of DESIGN.md
section 1 computed here by hand."""

import csv
import math
import pathlib
import subprocess
import sys
import tempfile
import unittest

import h5py
import numpy as np

from synthetic import FORCES, expected_period_means, write_forces, script

from postprocess import coefficients


def expected_row(k):
    cl, cp, ct = expected_period_means(k)
    u = FORCES["Re"] * 1.512e-5 / 18.1e-3  # m/s
    lift = cl * 0.5 * 1.205 * u ** 2 * 2 * 18.1e-3 ** 2  # N
    power = cp * 0.5 * 1.205 * u ** 3 * 2 * 18.1e-3 ** 2  # W
    return {"period": k, "CL": cl, "CP": cp, "CT": ct, "CPL": cl / cp,
            "F_L_mN": 1e3 * lift, "P_mW": 1e3 * power, "PL_N_per_W": lift / power}


class Coefficients(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.path = pathlib.Path(self.dir.name) / "forces.h5"
        write_forces(self.path)

    def tearDown(self):
        self.dir.cleanup()

    def check_rows(self, rows):
        self.assertEqual([r["period"] for r in rows], [1, 2, 3])  # the partial 4th is left out
        for r in rows:
            want = expected_row(r["period"])
            self.assertEqual(r["samples"], FORCES["period_steps"])
            for key, value in want.items():
                self.assertAlmostEqual(r[key], value, delta=1e-12 * max(1.0, abs(value)),
                                       msg=f"period {r['period']} {key}")

    def test_load_forces_reads_series_and_attributes(self):
        data = coefficients.load_forces(self.path)
        self.assertEqual(data["step"].size, 351)
        self.assertEqual(data["attrs"]["Re"], 200.0)
        self.assertEqual(data["attrs"]["period_steps"], 100.0)
        self.assertEqual(data["attrs"]["case"], "synthetic_revolving")
        self.assertAlmostEqual(data["CL"][25], FORCES["a"] + FORCES["b"] + FORCES["e"] * 0.25)

    def test_period_means_match_closed_form(self):
        self.check_rows(coefficients.period_means(coefficients.load_forces(self.path)))

    def test_coefficients_recomputed_from_forces(self):
        # Without CL, CT, CP datasets: eqs. (10)-(11) from Fy, Fx, P give the same table.
        write_forces(self.path, with_coefficients=False)
        self.check_rows(coefficients.period_means(coefficients.load_forces(self.path)))

    def test_periods_from_t_over_T_alone(self):
        write_forces(self.path, with_steps=False)
        self.check_rows(coefficients.period_means(coefficients.load_forces(self.path)))

    def test_partial_first_period_left_out(self):
        # A history that starts in mid-period (e.g. rows lost before a restart) has no
        # complete first period.
        write_forces(self.path, first_step=40)
        rows = coefficients.period_means(coefficients.load_forces(self.path))
        self.assertEqual([r["period"] for r in rows], [2, 3])

    def test_dimensional_values_scale_with_air_constants(self):
        data = coefficients.load_forces(self.path)
        row = coefficients.period_means(data, rho=2 * 1.205)[0]
        self.assertAlmostEqual(row["F_L_mN"], 2 * expected_row(1)["F_L_mN"], delta=1e-12)
        self.assertAlmostEqual(row["PL_N_per_W"], expected_row(1)["PL_N_per_W"], delta=1e-9)
        # eq. (12): C_PL = U_ref PL with U_ref the dimensional tip speed
        u = FORCES["Re"] * 1.512e-5 / 18.1e-3
        self.assertAlmostEqual(row["CPL"], u * row["PL_N_per_W"], delta=1e-12)

    def test_air_constants_come_from_the_file(self):
        # A run that says its fluid is twice as dense: twice the lift and power, same PL.
        with h5py.File(self.path, "a") as h:
            h.attrs["air_rho"] = np.float64(2 * 1.205)
        row = coefficients.period_means(coefficients.load_forces(self.path))[0]
        self.assertAlmostEqual(row["F_L_mN"], 2 * expected_row(1)["F_L_mN"], delta=1e-12)
        self.assertAlmostEqual(row["P_mW"], 2 * expected_row(1)["P_mW"], delta=1e-12)
        # Without the constants (an older run) the dimensional values are NaN, the means kept.
        with h5py.File(self.path, "a") as h:
            del h.attrs["air_nu"]
        row = coefficients.period_means(coefficients.load_forces(self.path))[0]
        self.assertTrue(math.isnan(row["F_L_mN"]))
        self.assertAlmostEqual(row["CL"], expected_row(1)["CL"], delta=1e-12)
        with self.assertRaises(ValueError):
            coefficients.physical_constants(coefficients.load_forces(self.path)["attrs"])

    def test_command_line_table_and_csv(self):
        out_csv = pathlib.Path(self.dir.name) / "table.csv"
        run = subprocess.run([*script("coefficients"), str(self.path), "--csv", str(out_csv)],
                             capture_output=True, text=True, check=True)
        lines = [ln for ln in run.stdout.splitlines() if not ln.startswith("#")]
        self.assertEqual(lines[0].split(), list(coefficients.COLUMNS))
        self.assertEqual(len(lines), 4)
        first = lines[1].split()
        self.assertEqual(first[0], "1")
        self.assertAlmostEqual(float(first[1]), expected_row(1)["CL"], places=5)
        with open(out_csv, newline="") as f:
            table = list(csv.DictReader(f))
        self.assertEqual(len(table), 3)
        for entry in table:
            want = expected_row(int(entry["period"]))
            for key in coefficients.COLUMNS[1:]:
                self.assertTrue(math.isclose(float(entry[key]), want[key], rel_tol=1e-12),
                                f"csv period {entry['period']} {key}")


if __name__ == "__main__":
    unittest.main()
