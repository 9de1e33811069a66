#!/usr/bin/python3
"""`winglbm check --json`: one JSON object with the numbers the text form prints, and the
relations they must obey (independent of the code that printed them): tau_c = 1/2 + (tau_f -
1/2)/2 (eq. A.7), cells = the product of a level's nodes, updates per fine step = (coarse +
2 x fine nodes) / 2, the split's extreme per-rank node counts bracket an even share, and the
text form's memory and core-hours agree to its 6 printed digits.

    test_check_json.py WINGLBM
"""

import json
import math
import pathlib
import re
import subprocess
import sys
import unittest

REPO = pathlib.Path(__file__).resolve().parents[2]
BINARY = sys.argv.pop(1)


def check(*args):
    return subprocess.run([BINARY, "check", *map(str, args)], capture_output=True, text=True,
                          check=True).stdout


class CheckJson(unittest.TestCase):
    def test_two_level_plan(self):
        config = REPO / "inputs" / "revolving_re1000_a45.toml"
        plan = json.loads(check(config, "--ranks", 64, "--json"))
        text = check(config, "--ranks", 64)
        self.assertTrue(plan["two_level"])
        self.assertAlmostEqual(plan["tau_coarse"], 0.5 + (plan["tau_fine"] - 0.5) / 2, places=14)
        self.assertEqual(plan["total_steps"], round(plan["periods"] * plan["period_steps"]))
        coarse, fine = plan["levels"]
        self.assertEqual([coarse["name"], fine["name"]], ["coarse", "fine"])
        for level in (coarse, fine):
            self.assertEqual(level["cells"], math.prod(level["nodes"]))
            share = level["cells"] / math.prod(level["rank_grid"])
            self.assertLessEqual(level["min_nodes_per_rank"], share)
            self.assertGreaterEqual(level["max_nodes_per_rank"], share)
        self.assertEqual(math.prod(coarse["rank_grid"]), 64)
        # The input's domain: periodic in x, walls in y and z; the block's faces interface.
        self.assertEqual(coarse["faces"], [["periodic"] * 2, ["wall"] * 2, ["wall"] * 2])
        self.assertEqual(fine["faces"], [["interface"] * 2] * 3)
        self.assertAlmostEqual(plan["updates_per_fine_step"],
                               (coarse["cells"] + 2 * fine["cells"]) / 2)
        mib = float(re.search(r"^memory\s+([0-9.e+]+) MiB per rank", text, re.M).group(1))
        hours = float(re.search(r"about ([0-9.e+]+) core-hours", text).group(1))
        self.assertAlmostEqual(plan["mib_per_rank"] / mib, 1, delta=1e-5)
        self.assertAlmostEqual(plan["core_hours"] / hours, 1, delta=1e-5)
        self.assertEqual(plan["output_dir"], re.search(r"^output dir\s+(.*)$", text, re.M)[1])

    def test_names_with_quotes_stay_json(self):
        config = REPO / "inputs" / "taylor_green_re100.toml"
        plan = json.loads(check(config, "--json", "--set", 'case.name="a \\"quoted\\" name"'))
        self.assertEqual(plan["case"], 'a "quoted" name')
        self.assertFalse(plan["two_level"])
        self.assertEqual(len(plan["levels"]), 1)


if __name__ == "__main__":
    unittest.main()
