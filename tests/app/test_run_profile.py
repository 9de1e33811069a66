#!/usr/bin/python3
"""`winglbm run --profile` and summary.json's "profile" (app/run_profile.hpp): where the wall
time went. No timing value is asserted, only relations that hold whatever the machine's speed:

- the phases partition the profiled interval: each named phase >= 0 and `other` (the
  remainder) >= -1 ms, so no two phases hold the same time (a phase timed twice, or a sweep
  that still held the halo exchange or the immersed boundary, would make it negative), and
  they sum to total_seconds to rounding;
- the interval holds the time loop: total_seconds >= summary.json's wall_seconds (the progress
  clock, started and read inside it) and <= the process's own wall time measured here;
- the checkpoint and field-file bytes are the sizes of the files on disk;
- --profile prints the table, whose printed rows sum to its printed total (3 decimals each);
  without it nothing is printed, and summary.json has the profile all the same;
- on one level there are no coarse or interface rows;
- each phase's least and most seconds over the ranks bracket rank 0's (equal on one rank), and
  the table prints them on 2 ranks.

    test_run_profile.py WINGLBM MPIEXEC [MPIEXEC_FLAGS...]
"""

import json
import pathlib
import re
import subprocess
import sys
import tempfile
import time
import unittest

BINARY = sys.argv.pop(1)
MPIEXEC = sys.argv[1:]
del sys.argv[1:]
REPO = pathlib.Path(__file__).resolve().parents[2]
TWO_LEVEL = REPO / "inputs" / "default_revolving_re100_a45.toml"
ONE_LEVEL = REPO / "inputs" / "taylor_green_re100.toml"
TWO_LEVEL_PHASES = ["coarse_sweep", "fine_sweep", "interface_c2f", "interface_f2c",
                    "halo_exchange", "immersed_boundary", "immersed_boundary_sums",
                    "rank_wait_before_ib", "body_follow", "history",
                    "field_files", "checkpoints", "health_checks", "other"]


class RunProfile(unittest.TestCase):
    def run_case(self, config, ranks, *args):
        tmp = tempfile.TemporaryDirectory()
        self.addCleanup(tmp.cleanup)
        out = pathlib.Path(tmp.name) / "out"
        t0 = time.monotonic()
        proc = subprocess.run([*MPIEXEC, "-np", str(ranks), BINARY, "run", str(config),
                               "--out", str(out), *args], capture_output=True, text=True)
        elapsed = time.monotonic() - t0
        self.assertEqual(proc.returncode, 0, proc.stdout + proc.stderr)
        summary = json.loads((out / "summary.json").read_text())
        return out, proc.stdout, summary, elapsed

    def check_partition(self, summary, elapsed, phases):
        p = summary["profile"]
        self.assertEqual(list(p["phases"]), phases)
        for name, seconds in p["phases"].items():
            self.assertGreaterEqual(seconds, -1e-3 if name == "other" else 0.0, name)
        self.assertAlmostEqual(sum(p["phases"].values()), p["total_seconds"], delta=1e-9)
        self.assertGreaterEqual(p["total_seconds"], summary["wall_seconds"])
        self.assertLessEqual(p["total_seconds"], elapsed)
        self.assertGreaterEqual(p["ib_share_of_step"], 0.0)
        self.assertLessEqual(p["ib_share_of_step"], 1.0)
        self.assertGreaterEqual(p["ib_work_share_of_step"], 0.0)
        self.assertLessEqual(p["ib_work_share_of_step"], p["ib_share_of_step"])
        self.assertGreaterEqual(p["rank_wait_share_of_step"], 0.0)
        self.assertLessEqual(p["rank_wait_share_of_step"], 1.0)
        self.assertEqual(p["steps"] * (2 if "coarse_sweep" in phases else 1), summary["steps"])
        # The spread over the ranks (gathered at the end): rank 0's seconds of each phase lie
        # between the least and the most of any rank.
        least, most = p["phases_least_over_ranks"], p["phases_most_over_ranks"]
        self.assertEqual(list(least), phases)
        self.assertEqual(list(most), phases)
        for name, seconds in p["phases"].items():
            self.assertLessEqual(least[name], seconds, name)
            self.assertGreaterEqual(most[name], seconds, name)
            if p["ranks"] == 1:
                self.assertEqual(least[name], most[name], name)

    def test_two_levels_with_profile(self):
        out, stdout, summary, elapsed = self.run_case(
            TWO_LEVEL, 2, "--profile", "--set", "time.periods=0.1", "--set",
            "output.checkpoint_every_steps=90", "--set", "output.keep_checkpoints=10", "--set",
            "output.fields_every_periods=0.05")
        self.check_partition(summary, elapsed, TWO_LEVEL_PHASES)
        p = summary["profile"]
        self.assertEqual(p["ranks"], 2)
        checkpoints = sorted((out / "checkpoints").glob("*.h5"))
        fields = sorted((out / "fields").glob("*.h5"))
        self.assertEqual(p["checkpoints"]["count"], len(checkpoints))
        self.assertEqual(p["checkpoints"]["bytes"], sum(f.stat().st_size for f in checkpoints))
        self.assertEqual(p["field_files"]["count"], len(fields))
        self.assertEqual(p["field_files"]["bytes"], sum(f.stat().st_size for f in fields))
        self.assertGreaterEqual(len(checkpoints), 2)
        self.assertGreaterEqual(len(fields), 2)
        # The printed table: a row per phase, which sum to its total.
        table = stdout[stdout.index("profile     where the wall time went"):]
        rows = dict(re.findall(r"^ {12}(\S.*?)\s+(-?[0-9]+\.[0-9]{3})\s+-?[0-9.]+ %", table,
                               re.M))
        total = float(rows.pop("total"))
        self.assertEqual(len(rows), len(TWO_LEVEL_PHASES), rows)
        self.assertAlmostEqual(sum(map(float, rows.values())), total,
                               delta=0.0005 * len(rows) + 1e-9)
        self.assertRegex(table, r"over the ranks: least, most \(rank\)")
        self.assertRegex(table, r"immersed boundary: [0-9.]+ % of the time step \(the grid step "
                                r"with it\), [0-9.]+ % without its sums over the ranks; the "
                                r"ranks' wait for the slowest before it [0-9.]+ %")
        self.assertRegex(table, r"checkpoints: [0-9]+ written, [0-9.]+ MB in [0-9.]+ s: "
                                r"[0-9]+ MB/s")

    def test_one_level_without_profile(self):
        _, stdout, summary, elapsed = self.run_case(ONE_LEVEL, 1, "--set", "time.periods=0.01")
        self.assertNotIn("where the wall time went", stdout)
        self.check_partition(summary, elapsed,
                             [n for n in TWO_LEVEL_PHASES if n not in
                              ("coarse_sweep", "interface_c2f", "interface_f2c")])


if __name__ == "__main__":
    unittest.main()
