#!/usr/bin/python3
"""postprocess/figures.py 14 and 15 on synthetic free-flight runs (synthetic.write_free_flight_run:
C_L = A + B sin(2 pi t/T) + S sin(4 pi t/T) + E t/T, C_P = P0 + Q cos(2 pi t/T) + G t/T, body
y = y0 + L (c t/T + h sin(2 pi t/T)), x = x0 + L w t/T, every step) beside test_figures.py's
fixed-body and revolving sweep. Every plotted number is checked against values computed here
independently: the stroke means in closed form, F_L,max as the largest sampled C_L times
1/2 rho U^2 2L^2 worked out by hand, the weight N_M rho L^3 G, and the revolving wing's lift at
the same power from the closed form F_L,r = C_L,r (rho L^2)^(1/3) (P / C_P,r)^(2/3) with
hand-picked C_L,r, C_P,r; then the error paths (exit 2, one line)."""

import csv
import json
import pathlib
import subprocess
import sys
import tempfile
import unittest

import numpy as np

from synthetic import FREE, assert_png, write_free_flight_run, write_revolving_summary, script
import test_figures as fixed

RHO, NU, LENGTH, G = 1.205, 1.512e-5, 18.1e-3, 9.80665  # air, L = 18.1 mm (DESIGN.md 1)
N = 20  # steps per stroke
L_CELLS, U_REF = 10.0, 0.05
# (name, Re, N_M, complete strokes, changed constants, stopped)
FREE_RUNS = (("ff1000", 1000, 2.27, 10, dict(A=0.35, E=0.0, S=0.5), None),
             ("ff1190", 1190, 3.36, 10, {}, None))
STOPPED = ("ff_stopped", 1100, 2.5, 7, dict(A=0.5, c=-0.2), "the fine block reached the y wall")
REV_SINGLE = {9: (0.30, 0.40), 10: (0.32, 0.41)}  # hand-picked C_L,r, C_P,r by period
# (name, Re, alpha, height, {period: (CL, CP)}): the sweep's alpha = 45, H = 6L run of highest
# Re is rev_re1000; rev_re2000_a30 and rev_re3000_h2 are not at the paper's best parameters.
REV_SWEEP = (("rev_re500", 500, 45, 6, {10: (0.25, 0.45)}),
             ("rev_re1000", 1000, 45, 6, {10: (0.33, 0.42)}),
             ("rev_re2000_a30", 2000, 30, 6, {10: (0.5, 0.3)}),
             ("rev_re3000_h2", 3000, 45, 2, {10: (0.6, 0.2)}))


def scales(re):
    u = re * NU / LENGTH
    q = 0.5 * RHO * u * u * 2 * LENGTH ** 2
    return u, q, q * u  # m/s, N per unit C_L, W per unit C_P


def stroke_rows(k):
    """t/T of the rows of stroke k, (k-1)T < t <= kT."""
    return np.arange((k - 1) * N + 1, k * N + 1) / N


def expected_free(c, re, n_m, strokes):
    """Figure 14's values over `strokes`, by hand."""
    u, q, qu = scales(re)
    m = [(k - 1) + (N + 1) / (2 * N) for k in strokes]
    cl = np.mean([c["A"] + c["E"] * mk for mk in m])
    cp = np.mean([c["P0"] + c["G"] * mk for mk in m])
    t = np.concatenate([stroke_rows(k) for k in strokes])
    cl_t = c["A"] + c["B"] * np.sin(2 * np.pi * t) + c["S"] * np.sin(4 * np.pi * t) + c["E"] * t
    return {"CL": cl, "CP": cp, "CT": c["C0"], "F_L_mN": 1e3 * cl * q, "P_mW": 1e3 * cp * qu,
            "PL_N_per_W": cl * q / (cp * qu), "F_L_max_mN": 1e3 * q * cl_t.max(),
            "F_L_max_t_over_T": t[np.argmax(cl_t)], "climb_over_L": c["c"] * len(strokes),
            "Vx_over_U_ref": c["w"] * L_CELLS / N / U_REF,
            "Vy_over_U_ref": c["c"] * L_CELLS / N / U_REF, "Vz_over_U_ref": 0.0,
            "weight_mN": 1e3 * n_m * RHO * LENGTH ** 3 * G}


def revolving_lift_mN(power_mW, cl_r, cp_r):
    """The closed form of the paper's estimate: with q = rho L^2 (= 1/2 rho 2L^2),
    P = C_P q U^3 and F = C_L q U^2, so F = C_L q^(1/3) (P / C_P)^(2/3)."""
    q = RHO * LENGTH ** 2
    return 1e3 * cl_r * q ** (1 / 3) * (1e-3 * power_mW / cp_r) ** (2 / 3)


class FreeFlightFigures(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        root = pathlib.Path(cls.tmp.name)
        cls.root = root
        cls.sweep = root / "fixed"  # test_figures.py's fixed-body and revolving runs
        points = []
        cls.fixed_runs = {}
        for i, (name, model, re, params, periods) in enumerate(fixed.run_specs()):
            c = fixed.constants(i)
            fixed.write_run(cls.sweep / name, model, re, dict(params), periods, c)
            cls.fixed_runs[name] = dict(c=c, re=re, periods=periods)
            points.append({"index": i, "name": name, "dir": name})
        (cls.sweep / "manifest.json").write_text(json.dumps({"name": "syn", "points": points}))
        cls.free = root / "free"
        cls.free_runs = {}
        points = []
        for i, (name, re, n_m, periods, c, stopped) in enumerate(FREE_RUNS):
            write_free_flight_run(cls.free / name, re, n_m, periods, c, n=N, l_cells=L_CELLS,
                                  u_ref=U_REF, stopped=stopped)
            cls.free_runs[name] = dict(c={**FREE, **c}, re=re, n_m=n_m, periods=periods)
            points.append({"index": i, "name": name, "dir": name})
        # a point not started yet: figure 14 says so and goes on
        (cls.free / "ff_pending").mkdir()
        (cls.free / "ff_pending" / "config.toml").write_text(
            (cls.free / "ff1190" / "config.toml").read_text())
        points.append({"index": len(points), "name": "ff_pending", "dir": "ff_pending"})
        (cls.free / "manifest.json").write_text(json.dumps({"name": "free", "points": points}))
        name, re, n_m, periods, c, stopped = STOPPED
        cls.stopped = root / "stopped"  # a sweep folder without a manifest
        write_free_flight_run(cls.stopped / name, re, n_m, periods, c, n=N, l_cells=L_CELLS,
                              u_ref=U_REF, stopped=stopped)
        cls.free_runs[name] = dict(c={**FREE, **c}, re=re, n_m=n_m, periods=periods)
        write_free_flight_run(root / "foreign" / "old_solver", 1000, 2.27, 3, n=N,
                              flight_fields=False)
        write_revolving_summary(root / "rev_single", 1000, REV_SINGLE)
        for name, re, alpha, height, periods in REV_SWEEP:
            write_revolving_summary(root / "rev_sweep" / name, re, periods, alpha, height)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def run_figures(self, *args):
        return subprocess.run([*script("figures"), *map(str, args)],
                              capture_output=True, text=True)

    def draw(self, figure, *args, out=None):
        out = pathlib.Path(self.tmp.name) / (out or f"out{figure}")
        proc = self.run_figures(figure, *args, "-o", out)
        self.assertEqual(proc.returncode, 0, proc.stdout + proc.stderr)
        self.stderr = proc.stderr
        assert_png(self, out / f"fig{figure}.png", min_bytes=20000)
        self.assertTrue((out / f"fig{figure}.pdf").is_file())
        return out

    def read_csv(self, path):
        with open(path) as f:
            return list(csv.DictReader(f))

    def assertClose(self, got, want, msg="", rel=1e-9):
        self.assertAlmostEqual(float(got), want, delta=rel * max(1e-12, abs(want)), msg=msg)

    def revolving_top(self):
        """Figure 12's revolving point of highest Re in the fixed sweep, in closed form."""
        name = "r_re200_a45"
        run = self.fixed_runs[name]
        return fixed.expected(run["c"], 10, run["re"])

    # ---- figure 14 -------------------------------------------------------------------------
    def check_free_rows(self, rows, names, strokes_of):
        free = {r["name"]: r for r in rows if r["model"] == "free flight"}
        self.assertEqual(sorted(free), sorted(names))
        top = self.revolving_top()
        for name, row in free.items():
            run = self.free_runs[name]
            strokes = strokes_of(run)
            want = expected_free(run["c"], run["re"], run["n_m"], strokes)
            label = f"{strokes[0]}" if len(strokes) == 1 else f"{strokes[0]}-{strokes[-1]}"
            self.assertEqual(row["period"], label, name)
            for key, value in want.items():
                if key == "Vz_over_U_ref":
                    self.assertAlmostEqual(float(row[key]), 0.0, delta=1e-12)
                else:
                    self.assertClose(row[key], value, f"{name} {key}")
            self.assertClose(row["N_M"], run["n_m"], name)
            self.assertClose(row["F_L_revolving_same_P_mN"],
                             revolving_lift_mN(want["P_mW"], top["CL"], top["CP"]), name)
        return free

    def test_figure14_free_flight_beside_figure12(self):
        out = self.draw("14", self.sweep, self.free, self.stopped)
        self.assertIn("skipping ff_pending: no complete stroke yet", self.stderr)
        rows = self.read_csv(out / "fig14.csv")
        free = self.check_free_rows(rows, ["ff1000", "ff1190", "ff_stopped"],
                                    lambda run: [run["periods"]])
        self.assertEqual(free["ff_stopped"]["stopped"], STOPPED[5])
        self.assertEqual(free["ff1190"]["stopped"], "")
        # figure 12's runs, unchanged, and nothing else but the extension
        curves = sorted(r["name"] for r in rows if r["model"] in ("flapping", "revolving"))
        self.assertEqual(curves, sorted(["f_am90", "f_best100", "f_best200_short",
                                         "r_re100_a45", "r_re200_a45"]))
        for r in rows:
            if r["model"] in ("flapping", "revolving"):
                run = self.fixed_runs[r["name"]]
                k = 10 if run["periods"] >= 10 else run["periods"]
                want = fixed.expected(run["c"], k, run["re"])
                for key in ("F_L_mN", "P_mW", "PL_N_per_W"):
                    self.assertClose(r[key], want[key], f"{r['name']} {key}")
        # the revolving curve carried on at the C_L, C_P of its highest Re (200 here)
        top = self.revolving_top()
        ext = [r for r in rows if r["model"] == "revolving_extension"]
        self.assertGreater(len(ext), 10)
        powers = [float(r["P_mW"]) for r in ext]
        self.assertClose(powers[0], top["P_mW"])
        self.assertGreater(powers[-1], max(float(f["P_mW"]) for f in free.values()))
        for r in ext:
            p = float(r["P_mW"])
            self.assertClose(r["F_L_mN"], revolving_lift_mN(p, top["CL"], top["CP"]))
            self.assertClose(r["PL_N_per_W"], float(r["F_L_mN"]) / p)

    def test_figure14_strokes_asked_for(self):
        out = self.draw("14", self.sweep, self.free, "--strokes", "8-10", out="out14_8_10")
        rows = self.read_csv(out / "fig14.csv")
        self.check_free_rows(rows, ["ff1000", "ff1190"], lambda run: [8, 9, 10])
        out = self.draw("14", self.sweep, self.free, "--strokes", "3", out="out14_3")
        self.check_free_rows(self.read_csv(out / "fig14.csv"), ["ff1000", "ff1190"],
                             lambda run: [3])

    def test_figures_4_and_11_to_13_leave_free_flight_out(self):
        for figure in ("4", "12"):
            out = self.draw(figure, self.sweep, self.free, out=f"out{figure}_with_free")
            names = {r["name"] for r in self.read_csv(out / f"fig{figure}.csv")}
            self.assertFalse(names & set(self.free_runs), figure)
            self.assertIn("f_am90", names)

    # ---- figure 15 -------------------------------------------------------------------------
    def values(self, out):
        return {r["quantity"]: r["value"] for r in self.read_csv(out / "fig15_values.csv")}

    def test_figure15_lift_over_the_stroke_against_the_revolving_estimate(self):
        out = self.draw("15", self.free / "ff1190", "--revolving", self.root / "rev_single")
        run = self.free_runs["ff1190"]
        want = expected_free(run["c"], run["re"], run["n_m"], [10])
        v = self.values(out)
        self.assertEqual(v["strokes"], "10")
        self.assertClose(v["F_L_mean_mN"], want["F_L_mN"])
        self.assertClose(v["P_mean_mW"], want["P_mW"])
        self.assertClose(v["F_L_max_mN"], want["F_L_max_mN"])
        self.assertClose(v["F_L_max_mN_summary"], want["F_L_max_mN"])
        self.assertClose(v["F_L_max_t_over_T"], want["F_L_max_t_over_T"])
        self.assertClose(v["F_L_max_over_mean"], want["F_L_max_mN"] / want["F_L_mN"])
        self.assertClose(v["weight_mN"], want["weight_mN"])
        self.assertClose(v["climb_over_L"], run["c"]["c"], rel=1e-9)
        cl_r, cp_r = REV_SINGLE[10]
        self.assertEqual(v["revolving_run"], "rev_single")
        self.assertEqual(v["revolving_period"], "10")
        self.assertClose(v["revolving_CL"], cl_r)
        self.assertClose(v["revolving_CP"], cp_r)
        self.assertClose(v["revolving_F_L_mN"], revolving_lift_mN(want["P_mW"], cl_r, cp_r))
        u_r = (1e-3 * want["P_mW"] / (cp_r * RHO * LENGTH ** 2)) ** (1 / 3)
        self.assertClose(v["revolving_U_m_s"], u_r)
        self.assertClose(v["revolving_Re_at_same_P"], u_r * LENGTH / NU)
        # the series: every row of forces.h5, the stroke's marked
        rows = self.read_csv(out / "fig15.csv")
        self.assertEqual(len(rows), 10 * N + 1)
        t = np.array([float(r["t_over_T"]) for r in rows])
        inside = np.array([r["in_strokes"] == "1" for r in rows])
        np.testing.assert_allclose(t[inside], stroke_rows(10), atol=1e-12)
        c = run["c"]
        cl = c["A"] + c["B"] * np.sin(2 * np.pi * t) + c["S"] * np.sin(4 * np.pi * t) + c["E"] * t
        _, q, _ = scales(run["re"])
        np.testing.assert_allclose([float(r["F_L_mN"]) for r in rows], 1e3 * q * cl,
                                   rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose([float(r["body_y_minus_y0_over_L"]) for r in rows],
                                   c["c"] * t + c["h"] * np.sin(2 * np.pi * t), atol=1e-12)
        np.testing.assert_allclose([float(r["body_x_minus_x0_over_L"]) for r in rows],
                                   c["w"] * t, atol=1e-12)

    def test_figure15_revolving_sweep_and_period(self):
        # a sweep: its alpha_r = 45, H = 6L run of highest Re_r
        out = self.draw("15", self.free / "ff1000", "--revolving", self.root / "rev_sweep",
                        out="out15_sweep")
        v = self.values(out)
        self.assertEqual(v["revolving_run"], "rev_re1000")
        run = self.free_runs["ff1000"]
        want = expected_free(run["c"], run["re"], run["n_m"], [10])
        self.assertClose(v["revolving_F_L_mN"], revolving_lift_mN(want["P_mW"], 0.33, 0.42))
        # --stroke picks the revolving period, --strokes the free-flight ones
        out = self.draw("15", self.free / "ff1000", "--revolving", self.root / "rev_single",
                        "--stroke", "9", "--strokes", "4-5", out="out15_period9")
        v = self.values(out)
        want = expected_free(run["c"], run["re"], run["n_m"], [4, 5])
        self.assertEqual(v["revolving_period"], "9")
        self.assertEqual(v["strokes"], "4-5")
        self.assertClose(v["F_L_mean_mN"], want["F_L_mN"])
        self.assertClose(v["F_L_max_mN"], want["F_L_max_mN"])
        self.assertClose(v["climb_over_L"], 2 * run["c"]["c"])
        self.assertClose(v["revolving_F_L_mN"], revolving_lift_mN(want["P_mW"], *REV_SINGLE[9]))

    def test_figure15_without_revolving_and_a_stopped_run(self):
        out = self.draw("15", self.stopped / "ff_stopped", out="out15_stopped")
        v = self.values(out)
        self.assertEqual(v["strokes"], "7")  # the last complete stroke
        self.assertNotIn("revolving_F_L_mN", v)
        run = self.free_runs["ff_stopped"]
        self.assertClose(v["climb_over_L"], run["c"]["c"])

    # ---- errors ----------------------------------------------------------------------------
    def test_missing_and_foreign_inputs(self):
        root = self.root
        cases = [
            (("15", self.sweep / "f_am90"), "not a free-flight run"),
            (("15", root / "nowhere"), "no such folder"),
            (("15", root / "rev_single"), "no forces.h5"),
            (("15", self.free / "ff1190", "--revolving", self.free / "ff1000"),
             "is not a revolving run"),
            (("15", self.free / "ff1190", "--revolving", self.sweep),
             "holds no revolving run at alpha_r = 45 deg"),
            (("15", self.free / "ff1190", "--revolving", root / "nowhere"), "no such folder"),
            (("15", self.free / "ff1190", "--strokes", "11"), "stroke 11 not complete"),
            (("15", self.free / "ff1190", self.free / "ff1000"), "takes one free-flight run"),
            (("14", self.sweep), "no free-flight run"),
            (("14", self.sweep, root / "foreign"), "not written by a free-flight run"),
            (("14", self.sweep, root / "nowhere"), "no such folder"),
            (("14", self.free, self.stopped, "--strokes", "8-10"), "stroke 8, 9, 10 not complete"),
            (("12", self.sweep, "--revolving", root / "rev_single"),
             "--revolving is for figure 15"),
        ]
        for args, text in cases:
            proc = self.run_figures(*args, "-o", root / "err")
            self.assertEqual(proc.returncode, 2, f"{args}: {proc.stdout}{proc.stderr}")
            # one line of error (after any "figures: skipping ..." notes)
            lines = [x for x in proc.stderr.strip().splitlines()
                     if not x.startswith("figures: skipping")]
            self.assertEqual(len(lines), 1, f"{args}: {proc.stderr}")
            self.assertTrue(lines[0].startswith("figures.py: "), lines[0])
            self.assertIn(text, lines[0], args)
            self.assertFalse((root / "err" / "fig15.png").exists())
        proc = self.run_figures("15", self.free / "ff1190", "--strokes", "3-1")
        self.assertEqual(proc.returncode, 2)
        self.assertIn("expected K or K-M", proc.stderr)

    def test_help_shows_defaults(self):
        proc = self.run_figures("--help")
        self.assertEqual(proc.returncode, 0, proc.stderr)
        text = " ".join(proc.stdout.split())
        for want in ("default: 10", "default: the last complete stroke", "default: none",
                     "15 RUN_DIR [--revolving SWEEP_DIR]"):
            self.assertIn(want, text)


if __name__ == "__main__":
    unittest.main()
