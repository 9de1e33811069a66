#!/usr/bin/python3
"""`winglbm bench --calibrate` and the rate `winglbm check` estimates with (app/calibration.hpp).

- calibrate writes the calibration file named by WINGLBM_CALIBRATION with the fields it
  promises (date, host, ranks, precision, kernel and two-level MLUPS per rank, the latter also
  with the coarse steps paired, code version),
  and a second precision adds an entry beside the first;
- check, given a hand-written file with known rates, estimates the run's hours as the whole
  run's lattice updates over (rate x ranks): the updates counted here from the levels' node
  counts, (coarse nodes + 2 x fine nodes) per coarse step, or the nodes of one level per step,
  times the fine steps (periods x period_steps), so the relation is analytic, not check's own
  output read back; the paired two-level rate where the plan's coarse steps pair and its block
  stays put, the unpaired one otherwise; plus, when the entry timed the immersed boundary, fine steps x (fixed +
  per point x points) x (iterations + 1) / 6, the points counted by hand; it names the file
  and the entry it used, in the text and in --json;
- without a file, or without an entry of the plan's precision, check assumes its 15 MLUPS per
  rank and says so; of several entries the one of the nearest rank count is used;
- a malformed file (not JSON, a missing or mistyped field) is refused by check and by
  calibrate with exit status 2 and a message that names the file; a run goes on with the
  assumed rate and says why.

    test_calibration.py WINGLBM
"""

import json
import math
import os
import pathlib
import re
import subprocess
import sys
import tempfile
import unittest

BINARY = sys.argv.pop(1)
REPO = pathlib.Path(__file__).resolve().parents[2]
TWO_LEVEL = REPO / "inputs" / "default_revolving_re100_a45.toml"
ONE_LEVEL = REPO / "inputs" / "taylor_green_re100.toml"
FIELDS = {"precision": str, "ranks": int, "kernel_mlups_per_rank": float,
          "two_level_mlups_per_rank": float, "date": str, "host": str, "code_version": str}


def entry(precision="double", ranks=2, kernel=40.0, two_level=25.0, **more):
    return {"precision": precision, "ranks": ranks, "kernel_mlups_per_rank": kernel,
            "two_level_mlups_per_rank": two_level, "date": "2026-01-02T03:04:05Z",
            "host": "testhost", "code_version": "test", **more}


class Calibration(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.path = pathlib.Path(self.tmp.name) / "sub" / "calibration.json"
        self.env = dict(os.environ, WINGLBM_CALIBRATION=str(self.path))

    def tearDown(self):
        self.tmp.cleanup()

    def winglbm(self, *args):
        return subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True,
                              env=self.env)

    def check(self, config, *args):
        proc = self.winglbm("check", config, *args)
        self.assertEqual(proc.returncode, 0, proc.stdout + proc.stderr)
        return proc.stdout

    def write(self, *entries):
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.path.write_text(json.dumps({"format": "winglbm calibration",
                                         "entries": list(entries)}))

    def test_calibrate_writes_the_fields(self):
        proc = self.winglbm("bench", "--calibrate", "--cells", 16, "--steps", 1, "--repeat", 1)
        self.assertEqual(proc.returncode, 0, proc.stdout + proc.stderr)
        self.assertIn(str(self.path), proc.stdout)
        doc = json.loads(self.path.read_text())
        self.assertEqual(doc["format"], "winglbm calibration")
        [e] = doc["entries"]
        for key, kind in FIELDS.items():
            self.assertIsInstance(e[key], int if kind is int else (int, float) if kind is float
                                  else str, key)
        self.assertEqual((e["precision"], e["ranks"]), ("double", 1))
        self.assertGreaterEqual(e["ib_seconds_fixed"], 0)
        self.assertGreaterEqual(e["ib_seconds_per_point"], 0)
        self.assertGreater(e["kernel_mlups_per_rank"], 0)
        self.assertGreater(e["two_level_mlups_per_rank"], 0)
        self.assertGreater(e["two_level_paired_mlups_per_rank"], 0)
        self.assertRegex(e["date"], r"^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ$")
        self.assertTrue(e["host"] and e["code_version"])
        # Timed by this very build: check names the rate without asking for a new calibration.
        plan = json.loads(self.check(TWO_LEVEL, "--ranks", 1, "--json"))
        self.assertTrue(plan["rate_calibrated"])
        self.assertNotIn("timed by build", plan["rate_source"])
        # Another precision is added beside it; the same precision and ranks replace it.
        for _ in range(2):
            proc = self.winglbm("bench", "--calibrate", "--cells", 16, "--steps", 1, "--repeat",
                                1, "--precision", "float")
            self.assertEqual(proc.returncode, 0, proc.stdout + proc.stderr)
        entries = json.loads(self.path.read_text())["entries"]
        self.assertEqual(sorted(e["precision"] for e in entries), ["double", "float"])

    def test_check_estimates_from_the_calibrated_rate(self):
        self.write(entry(kernel=40.0, two_level=25.0))
        plan = json.loads(self.check(TWO_LEVEL, "--ranks", 2, "--json"))
        coarse, fine = (math.prod(level["nodes"]) for level in plan["levels"])
        fine_steps = round(plan["periods"] * plan["period_steps"])
        updates = (coarse + 2 * fine) / 2 * fine_steps  # two fine steps per coarse step
        self.assertEqual(plan["assumed_mlups_per_rank"], 25.0)
        self.assertTrue(plan["rate_calibrated"])
        self.assertIn(str(self.path), plan["rate_source"])
        self.assertIn("two-level", plan["rate_source"])
        self.assertAlmostEqual(plan["hours"], updates / (25e6 * 2) / 3600, delta=1e-12)
        self.assertAlmostEqual(plan["core_hours"], updates / 25e6 / 3600, delta=1e-12)
        text = self.check(TWO_LEVEL, "--ranks", 2)
        self.assertRegex(text, r"h on 2 ranks at 25 MLUPS per rank")
        self.assertRegex(text, r"rate\s+calibrated two-level step \(unpaired: the entry has "
                               r"none paired; bench --calibrate times it\), 2 ranks, double, on "
                               r"testhost at 2026-01-02T03:04:05Z \(" + re.escape(str(self.path)) +
                         r"\)")
        # The entry's build ("test") is not this one: check says so and how to renew it.
        self.assertRegex(plan["rate_source"], r"; timed by build test, this is \S+: `winglbm bench "
                                              r"--calibrate` again for its rate$")
        self.assertEqual(plan["ib_points"], 300)
        self.assertIn("not counted", plan["ib_source"])  # the entry did not time the IB
        # With the immersed boundary timed: its forcing of each fine step on top, at the
        # input's ib.iterations = 5 (the calibration's). The default wing body, L = 12 fine
        # cells and points dx = 1 apart: two L x L wings of 12 x 12 points and a rod of 12,
        # 300 points (ib/lagrangian_points.cpp).
        self.write(entry(kernel=40.0, two_level=25.0, ib_seconds_fixed=2e-4,
                         ib_seconds_per_point=3e-6))
        plan = json.loads(self.check(TWO_LEVEL, "--ranks", 2, "--json"))
        ib = fine_steps * (2e-4 + 3e-6 * 300)
        self.assertAlmostEqual(plan["hours"], (updates / (25e6 * 2) + ib) / 3600, delta=1e-12)
        self.assertAlmostEqual(plan["ib_core_hours"], 2 * ib / 3600, delta=1e-12)
        self.assertIn("300 points, 5 iterations: 1.1 ms per fine step", plan["ib_source"])
        # ib.iterations = 2: 3 of the calibration's 6 passes.
        plan = json.loads(self.check(TWO_LEVEL, "--ranks", 2, "--json", "--set",
                                     "ib.iterations=2"))
        self.assertAlmostEqual(plan["hours"], (updates / (25e6 * 2) + ib / 2) / 3600,
                               delta=1e-12)
        # With a paired rate: the plans whose coarse steps pair use it (the default case
        # pairs on 2 ranks, check's `coarse_pairs`), those that do not the unpaired one.
        self.write(entry(kernel=40.0, two_level=25.0, two_level_paired_mlups_per_rank=32.0))
        plan = json.loads(self.check(TWO_LEVEL, "--ranks", 2, "--json"))
        self.assertTrue(plan["coarse_pairs"])
        self.assertEqual(plan["assumed_mlups_per_rank"], 32.0)
        self.assertIn("two-level step with its coarse steps paired", plan["rate_source"])
        self.assertAlmostEqual(plan["hours"], updates / (32e6 * 2) / 3600, delta=1e-12)
        for why in (["--set", "parallel.ranks=[2,1,1]"],  # ranks along x: no pairs
                    ["--set", 'lattice.streaming="two_array"']):
            plan = json.loads(self.check(TWO_LEVEL, "--ranks", 2, "--json", *why))
            self.assertFalse(plan["coarse_pairs"], why)
            self.assertEqual(plan["assumed_mlups_per_rank"], 25.0, why)
            self.assertNotIn("paired", plan["rate_source"], why)
        # Paired slower than one at a time in the entry: run --pair auto steps one at a time,
        # so the estimate takes that rate.
        self.write(entry(kernel=40.0, two_level=25.0, two_level_paired_mlups_per_rank=22.0))
        plan = json.loads(self.check(TWO_LEVEL, "--ranks", 2, "--json"))
        self.assertEqual(plan["assumed_mlups_per_rank"], 25.0)
        self.assertIn("one at a time: faster than paired", plan["rate_source"])
        self.write(entry(kernel=40.0, two_level=25.0, two_level_paired_mlups_per_rank=32.0))
        # A block that follows a moving body pairs only now and then: the unpaired rate.
        plan = json.loads(self.check(TWO_LEVEL, "--ranks", 2, "--json", "--set",
                                     "body.velocity=[-1,0,0]", "--set", "grid.fine_L=4"))
        self.assertTrue(plan["coarse_pairs"])
        self.assertEqual(plan["assumed_mlups_per_rank"], 25.0)
        self.assertIn("unpaired: the block follows the body", plan["rate_source"])
        # One level: the kernel's rate.
        self.write(entry(kernel=40.0, two_level=25.0))
        plan = json.loads(self.check(ONE_LEVEL, "--ranks", 2, "--json"))
        [level] = plan["levels"]
        updates = math.prod(level["nodes"]) * round(plan["periods"] * plan["period_steps"])
        self.assertEqual(plan["assumed_mlups_per_rank"], 40.0)
        self.assertIn("one-level kernel", plan["rate_source"])
        self.assertAlmostEqual(plan["hours"], updates / (40e6 * 2) / 3600, delta=1e-12)

    def test_the_entry_nearest_in_ranks_and_of_the_precision(self):
        self.write(entry(ranks=1, two_level=30.0), entry(ranks=4, two_level=20.0),
                   entry(ranks=16, two_level=10.0))
        rate = lambda ranks: json.loads(self.check(TWO_LEVEL, "--ranks", ranks, "--json"))
        self.assertEqual(rate(1)["assumed_mlups_per_rank"], 30.0)
        self.assertEqual(rate(2)["assumed_mlups_per_rank"], 20.0)  # 2 is as near 1 as 4
        self.assertEqual(rate(64)["assumed_mlups_per_rank"], 10.0)
        plan = json.loads(self.check(TWO_LEVEL, "--json", "--set", 'lattice.precision="float"'))
        self.assertEqual(plan["assumed_mlups_per_rank"], 15.0)
        self.assertFalse(plan["rate_calibrated"])
        self.assertIn("no calibration of float in " + str(self.path), plan["rate_source"])

    def test_without_a_file_the_assumed_rate(self):
        plan = json.loads(self.check(TWO_LEVEL, "--json"))
        self.assertEqual(plan["assumed_mlups_per_rank"], 15.0)
        self.assertFalse(plan["rate_calibrated"])
        self.assertIn("assumed", plan["rate_source"])
        self.assertRegex(self.check(TWO_LEVEL), r"rate\s+assumed \(no calibration file ")

    def test_a_malformed_file_is_refused_naming_it(self):
        cases = {'{"format": "winglbm calibration", "entries": [': "not JSON: line 1",
                 '{"entries": []}': '"format": "winglbm calibration"',
                 json.dumps({"format": "winglbm calibration",
                             "entries": [{k: v for k, v in entry().items()
                                          if k != "two_level_mlups_per_rank"}]}):
                     "entries.0..two_level_mlups_per_rank missing",
                 json.dumps({"format": "winglbm calibration",
                             "entries": [dict(entry(), kernel_mlups_per_rank="fast")]}):
                     "entries.0..kernel_mlups_per_rank is not a number",
                 json.dumps({"format": "winglbm calibration",
                             "entries": [dict(entry(), ranks=0)]}):
                     "entries.0..ranks = 0 must be > 0"}
        self.path.parent.mkdir(parents=True)
        for text, message in cases.items():
            self.path.write_text(text)
            for command in (["check", TWO_LEVEL],
                            ["bench", "--calibrate", "--cells", 16, "--steps", 1]):
                proc = self.winglbm(*command)
                self.assertEqual(proc.returncode, 2, (text, proc.stdout, proc.stderr))
                self.assertIn(f"calibration file {self.path}: ", proc.stderr)
                self.assertRegex(proc.stderr, message)
        # A run does not stop for it: it says the assumed rate and why.
        out = pathlib.Path(self.tmp.name) / "run"
        proc = self.winglbm("run", ONE_LEVEL, "--out", out, "--set", "time.periods=0.005")
        self.assertEqual(proc.returncode, 0, proc.stdout + proc.stderr)
        self.assertIn(f"rate        assumed (calibration file {self.path}: ", proc.stdout)


if __name__ == "__main__":
    unittest.main()
