#!/usr/bin/python3
"""postprocess/plot_history.py draws the figure-6 style C_L and C_P histories of one or
several synthetic forces.h5 files into a PNG (and a PDF beside it when asked)."""

import pathlib
import subprocess
import sys
import tempfile
import unittest

from synthetic import assert_png, write_forces, script

from postprocess import plot_history


class PlotHistory(unittest.TestCase):
    def setUp(self):
        self.dir = pathlib.Path(tempfile.mkdtemp())
        self.forces = self.dir / "forces.h5"
        write_forces(self.forces, last_step=1000)

    def tearDown(self):
        for p in sorted(self.dir.iterdir()):
            p.unlink()
        self.dir.rmdir()

    def test_png(self):
        written = plot_history.plot_history([self.forces], self.dir / "history.png")
        self.assertEqual(written, [self.dir / "history.png"])
        assert_png(self, written[0], min_bytes=20000)

    def test_command_line_window_and_pdf(self):
        other = self.dir / "forces_b.h5"
        write_forces(other, last_step=1000)
        out = self.dir / "fig6.pdf"
        run = subprocess.run([*script("plot_history"), str(self.forces), str(other), "-o", str(out),
                              "--from", "9", "--to", "10"],
                             capture_output=True, text=True, check=True)
        self.assertIn("fig6.png", run.stdout)
        with open(out, "rb") as f:
            self.assertEqual(f.read(5), b"%PDF-")
        assert_png(self, out.with_suffix(".png"), min_bytes=20000)


if __name__ == "__main__":
    unittest.main()
