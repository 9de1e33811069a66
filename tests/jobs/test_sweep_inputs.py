#!/usr/bin/python3
"""Every sweep of inputs/sweeps/ expands, each paper sweep has a reduced twin with the same
points, and every point's input passes `winglbm check` (when the binary is given).

    test_sweep_inputs.py [WINGLBM]
"""

import concurrent.futures
import json
import pathlib
import subprocess
import sys
import tempfile
import tomllib
import unittest

REPO = pathlib.Path(__file__).resolve().parents[2]
SWEEPS = sorted((REPO / "inputs" / "sweeps").glob("*.toml"))
BINARY = sys.argv.pop(1) if len(sys.argv) > 1 and not sys.argv[1].startswith("-") else None


def expand(sweep_file, out):
    subprocess.run([sys.executable, str(REPO / "jobs" / "sweep.py"), "expand", str(sweep_file),
                    "--dir", str(out)], check=True, capture_output=True)
    return json.loads((out / "manifest.json").read_text())


class SweepInputs(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.manifests = {f.stem: expand(f, pathlib.Path(cls.tmp.name) / f.stem) for f in SWEEPS}

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_every_paper_figure_has_both_resolutions(self):
        figures = {"fig4_flapping_params", "fig7_revolving_alpha", "fig10_revolving_height",
                   "fig11_13_best_parameters", "fig14_15_free_flight"}
        for stem in figures:
            paper, reduced = self.manifests[stem], self.manifests[stem + "_reduced"]
            self.assertEqual([p["name"] for p in paper["points"]],
                             [p["name"] for p in reduced["points"]], stem)
        self.assertEqual(len(self.manifests["fig4_flapping_params"]["points"]), 17)
        self.assertEqual(len(self.manifests["fig7_revolving_alpha"]["points"]), 6 * 9)
        self.assertEqual(len(self.manifests["fig11_13_best_parameters"]["points"]), 12)
        self.assertEqual(len(self.manifests["fig14_15_free_flight"]["points"]), 2)

    def test_free_flight_points_are_the_papers(self):
        """Figures 14-15: (Re_f, N_M) = (1000, 2.27) and (1190, 3.36), body free from rest,
        Fr from Re (0), at the paper's resolution (L = 120, T = 12000) and reduced (24, 1200)."""
        for stem, (length, period) in (("fig14_15_free_flight", (120, 12000)),
                                       ("fig14_15_free_flight_reduced", (24, 1200))):
            got = []
            for p in self.manifests[stem]["points"]:
                with open(pathlib.Path(self.tmp.name) / stem / p["dir"] / "input.toml", "rb") as f:
                    c = tomllib.load(f)
                self.assertIs(c["body"]["free"], True, p["name"])
                self.assertEqual(c["body"]["Fr"], 0.0, p["name"])
                self.assertEqual((c["grid"]["L_cells"], c["time"]["period_steps"]),
                                 (length, period), p["name"])
                got.append((c["flow"]["Re"], c["body"]["N_M"]))
            self.assertEqual(got, [(1000, 2.27), (1190, 3.36)], stem)

    def test_names_match_files(self):
        for stem, manifest in self.manifests.items():
            self.assertEqual(manifest["name"], stem)
            self.assertTrue(manifest["points"], stem)

    @unittest.skipUnless(BINARY, "needs the winglbm binary")
    def test_every_point_passes_winglbm_check(self):
        inputs = sorted(pathlib.Path(self.tmp.name).glob("*/*/input.toml"))
        self.assertGreater(len(inputs), 150)

        def check(path):
            proc = subprocess.run([BINARY, "check", str(path)], capture_output=True, text=True)
            return path, proc.returncode, proc.stdout + proc.stderr

        with concurrent.futures.ThreadPoolExecutor(4) as pool:  # each check mostly waits
            failed = [(p, out) for p, rc, out in pool.map(check, inputs) if rc != 0]
        self.assertEqual(failed, [])


if __name__ == "__main__":
    unittest.main()
