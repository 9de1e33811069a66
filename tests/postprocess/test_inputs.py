#!/usr/bin/python3
"""Every post-processing script on a file it cannot use -- missing, not HDF5, or another
program's HDF5 -- prints one line naming the file and what is missing and exits with status 2;
--help shows the defaults. Also the defaults that show the paper's pictures: plot_history's last
complete period, fields.py's window and vector spacing, qcriterion.py's automatic level (said
in the title) and its exit status 1 on an empty surface."""

import pathlib
import subprocess
import sys
import tempfile
import unittest

import h5py
import numpy as np

from synthetic import assert_png, write_fields, write_forces
from synthetic import script as command

from postprocess import plot_history

SCRIPTS = {"coefficients": [], "plot_history": ["-o", "x.png"], "fields": ["-o", "x.png"],
           "qcriterion": ["-o", "x.png"]}


def script(name, *args, cwd=None):
    return subprocess.run([*command(name), *map(str, args)],
                          capture_output=True, text=True, cwd=cwd)


class BadInputs(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        d = pathlib.Path(self.dir.name)
        self.missing = d / "missing.h5"
        self.text = d / "notes.h5"
        self.text.write_text("not HDF5\n")
        self.foreign = d / "other.h5"
        with h5py.File(self.foreign, "w") as f:
            f["temperature"] = np.zeros(3)

    def tearDown(self):
        self.dir.cleanup()

    def test_one_line_and_status_2(self):
        for name, extra in SCRIPTS.items():
            for path, says in ((self.missing, "no such file"), (self.text, "not an HDF5 file"),
                               (self.foreign, "not a winglbm")):
                with self.subTest(script=name, file=path.name):
                    run = script(name, path, *extra, cwd=self.dir.name)
                    self.assertEqual(run.returncode, 2, run.stderr)
                    lines = run.stderr.strip().splitlines()
                    self.assertEqual(len(lines), 1, run.stderr)
                    self.assertIn(str(path), lines[0])
                    self.assertIn(says, lines[0])

    def test_figures_missing_folder(self):
        run = script("figures", "7", self.missing)
        self.assertEqual(run.returncode, 2)
        self.assertEqual(len(run.stderr.strip().splitlines()), 1)
        self.assertIn(str(self.missing), run.stderr)

    def test_help_shows_defaults(self):
        for name in (*SCRIPTS, "figures"):
            with self.subTest(script=name):
                run = script(name, "--help")
                self.assertEqual(run.returncode, 0)
                self.assertIn("default", run.stdout)


class Progress(unittest.TestCase):
    def test_bar_with_counts(self):
        # tqdm wraps the items (a bar on a terminal, silent in a pipe) and yields them all.
        from postprocess import sweep_results
        from tqdm import tqdm
        bar = sweep_results.progress([1, 2, 3], "reading runs", "run")
        self.assertIsInstance(bar, tqdm)
        self.assertEqual(list(bar), [1, 2, 3])
        self.assertEqual(bar.total, 3)


class Defaults(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.d = pathlib.Path(self.dir.name)

    def tearDown(self):
        self.dir.cleanup()

    def test_history_window_is_the_last_complete_period(self):
        forces = self.d / "forces.h5"
        write_forces(forces, last_step=350)
        t_end = float(plot_history.load_forces(forces)["t_over_T"].max())
        k = int(np.floor(t_end + 1e-9))
        self.assertEqual(plot_history.last_complete_period([forces]), (k - 1.0, float(k)))

    def test_fields_default_window(self):
        path = self.d / "fields.h5"
        write_fields(path)
        run = script("fields", path, "-o", self.d / "slice.png")
        self.assertEqual(run.returncode, 0, run.stderr)
        assert_png(self, self.d / "slice.png")

    def test_automatic_level_and_empty_surface(self):
        path = self.d / "fields.h5"
        write_fields(path)
        # The synthetic vortex reaches Q = 15 (U_ref/L)^2: the paper's level is kept.
        run = script("qcriterion", path, "-o", self.d / "q.png")
        self.assertEqual(run.returncode, 0, run.stderr)
        self.assertNotIn("instead", run.stdout)
        # Weakened 100 times, it does not: a level is chosen and said.
        with h5py.File(path, "r+") as f:
            for level in ("coarse", "fine"):
                f[level]["Q"][...] = f[level]["Q"][...] / 100
        run = script("qcriterion", path, "-o", self.d / "q2.png")
        self.assertEqual(run.returncode, 0, run.stderr)
        self.assertIn("instead", run.stdout)
        assert_png(self, self.d / "q2.png")
        # An explicit level above every Q: no picture, status 1.
        run = script("qcriterion", path, "-o", self.d / "q3.png", "--level", "1000")
        self.assertEqual(run.returncode, 1)
        self.assertIn("empty", run.stderr)
        self.assertFalse((self.d / "q3.png").exists())


if __name__ == "__main__":
    unittest.main()
