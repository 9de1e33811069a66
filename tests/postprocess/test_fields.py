#!/usr/bin/python3
"""postprocess/fields.py: the reader against what the synthetic file holds, slices of a
linear velocity field (which linear interpolation reproduces exactly) on the three planes,
the fine level drawn over the coarse one where it exists, and the figure-8 style PNG."""

import pathlib
import subprocess
import sys
import tempfile
import unittest

import numpy as np

from synthetic import FIELDS, assert_png, linear_u, wing_points, write_fields, script

from postprocess import fields

FINE_ORIGIN = (21.5, 19.5, 23.5)  # distinct per axis, so a swapped axis shows


class Fields(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.path = pathlib.Path(self.dir.name) / "fields_6000.h5"
        write_fields(self.path, kind="linear", fine_marker=0.5, fine_origin=FINE_ORIGIN)

    def tearDown(self):
        self.dir.cleanup()

    def test_load_fields(self):
        data = fields.load_fields(self.path)
        self.assertEqual(set(data["levels"]), {"coarse", "fine"})
        self.assertEqual(data["attrs"]["U_ref"], FIELDS["U_ref"])
        self.assertEqual(data["attrs"]["t_over_T"], FIELDS["t_over_T"])
        coarse, fine = data["levels"]["coarse"], data["levels"]["fine"]
        self.assertEqual(coarse["u"].shape, (32, 32, 32, 3))
        self.assertEqual(fine["Q"].shape, (24, 24, 24))
        np.testing.assert_array_equal(fine["origin"], FINE_ORIGIN)
        np.testing.assert_array_equal(coarse["spacing"], [2, 2, 2])
        self.assertIn("eq. 13", fine["Q_convention"])
        lo, hi = fields.level_extent(fine)
        np.testing.assert_array_equal(hi - lo, [23, 23, 23])
        np.testing.assert_array_equal(data["points"], wing_points()[0])
        self.assertEqual(set(data["points_part"]), {0, 1, 2})
        np.testing.assert_array_equal(fields.domain_centre(data), [32, 32, 32])

    def test_box_reads_a_window(self):
        full = fields.load_fields(self.path)
        part = fields.load_fields(self.path, names=("u",), box=((10, -np.inf, 40),
                                                                (20, np.inf, 41)))
        coarse = part["levels"]["coarse"]
        self.assertNotIn("Q", coarse)
        self.assertNotIn("fine", part["levels"])  # the fine block starts at x = 21.5
        # nodes 1, 3, ..., 63 within one spacing of the box: x 9..21, z 39..43
        np.testing.assert_array_equal(coarse["origin"], [9, 1, 39])
        np.testing.assert_array_equal(coarse["shape"], [7, 32, 3])
        i0, k0 = 4, 19
        np.testing.assert_array_equal(coarse["u"],
                                      full["levels"]["coarse"]["u"][k0:k0 + 3, :, i0:i0 + 7])

    def test_slices_of_a_linear_field_are_exact(self):
        data = fields.load_fields(self.path)
        coarse = data["levels"]["coarse"]
        for plane, at in (("z", 32.3), ("y", 17.0), ("x", 40.75)):
            h, v, values = fields.slice_level(coarse, plane, at)
            hh, vv = np.meshgrid(h, v)
            pos = {"x": None, "y": None, "z": None}
            ah, av = fields.PLANE_AXES[plane]
            pos["xyz"[ah]], pos["xyz"[av]] = hh, vv
            pos[plane] = np.full_like(hh, at)
            want = linear_u(pos["x"], pos["y"], pos["z"])
            np.testing.assert_allclose(values, want, atol=2e-7, err_msg=plane)
        self.assertIsNone(fields.slice_level(coarse, "z", 70.0))

    def test_fine_level_drawn_over_coarse(self):
        data = fields.load_fields(self.path)
        ph, pv = np.meshgrid(np.arange(4.0, 60.0, 3.0), np.arange(5.0, 60.0, 4.0))
        at = 30.2
        u, which = fields.sample_plane(data, "z", at, ph, pv)
        inside = ((ph >= FINE_ORIGIN[0]) & (ph <= FINE_ORIGIN[0] + 23) &
                  (pv >= FINE_ORIGIN[1]) & (pv <= FINE_ORIGIN[1] + 23))
        self.assertTrue(inside.any() and (~inside).any())
        np.testing.assert_array_equal(which, np.where(inside, 1, 0))
        want = linear_u(ph, pv, np.full_like(ph, at))
        want[..., 2] += np.where(inside, 0.5, 0.0)  # the fine level's marker
        np.testing.assert_allclose(u, want, atol=2e-7)

    def test_command_line_writes_png_for_each_plane(self):
        write_fields(self.path)  # the vortex, with wing points
        for extra in ([], ["--plane", "y", "--every", "4"], ["--plane", "x", "--at", "30",
                                                              "--half-width", "2"]):
            out = pathlib.Path(self.dir.name) / "slice.png"
            subprocess.run([*script("fields"), str(self.path),
                            "-o", str(out)] + extra, capture_output=True, text=True, check=True)
            assert_png(self, out)
            out.unlink()


if __name__ == "__main__":
    unittest.main()
