#!/usr/bin/python3
"""postprocess/qcriterion.py on a two-level field file holding a Lamb-Oseen vortex tube along
y, whose Q (eq. 13) is known in closed form: the isosurface Q = 15 (U_ref/L)^2 must lie at the
radius r* where the analytic Q crosses that level, on both levels, and the coarse level must
give no triangles inside the fine block. Also Q from velocities (eq. 13) against solid-body
rotation (Q = 2 Omega^2 exactly) and against the vortex's analytic Q."""

import pathlib
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import synthetic
from synthetic import FIELDS, assert_png, write_fields, script

from postprocess import fields
from postprocess import qcriterion


def radii(vertices):
    cx, cz = FIELDS["centre"]
    return np.hypot(vertices[:, 0] - cx, vertices[:, 2] - cz)


class QCriterion(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.path = pathlib.Path(self.dir.name) / "fields_6000.h5"
        write_fields(self.path)
        self.r_star = synthetic.vortex_radius(15.0)

    def tearDown(self):
        self.dir.cleanup()

    def test_isosurface_at_the_analytic_radius(self):
        surfaces = qcriterion.q_surfaces(fields.load_fields(self.path), 15.0)
        self.assertEqual(set(surfaces), {"coarse", "fine"})
        # linear interpolation along cube edges: well under a node spacing on each level
        for name, tolerance in (("fine", 0.05), ("coarse", 0.2)):
            verts, faces = surfaces[name]
            self.assertGreater(len(faces), 100, name)
            r = radii(verts)
            self.assertLess(np.max(np.abs(r - self.r_star)), tolerance, name)
        # the fine surface spans the fine block along the tube axis
        fine_y = surfaces["fine"][0][:, 1]
        self.assertAlmostEqual(fine_y.min(), 20.5)
        self.assertAlmostEqual(fine_y.max(), 43.5)

    def test_coarse_triangles_only_outside_the_fine_block(self):
        data = fields.load_fields(self.path)
        lo, hi = fields.level_extent(data["levels"]["fine"])
        verts, faces = qcriterion.q_surfaces(data, 15.0)["coarse"]
        centroids = verts[faces].mean(axis=1)
        inside = np.all((centroids >= lo) & (centroids <= hi), axis=1)
        self.assertFalse(np.any(inside))
        self.assertTrue(np.any(centroids[:, 1] < lo[1]) and np.any(centroids[:, 1] > hi[1]))

    def test_vertices_in_world_coordinates(self):
        # Q = x on a level with distinct node counts, origin and spacing per axis: the surface
        # Q = c is the plane x = c across the level's whole y and z extent.
        origin, h = np.array([10.0, 20.0, 30.0]), np.array([2.0, 2.0, 2.0])
        z, y, x = np.meshgrid(30 + 2 * np.arange(5), 20 + 2 * np.arange(6),
                              10 + 2 * np.arange(7), indexing="ij")
        level = {"Q": x.astype(np.float32), "origin": origin, "spacing": h}
        verts, faces = qcriterion.level_surface(level, 15.0)
        self.assertGreater(len(faces), 0)
        np.testing.assert_allclose(verts[:, 0], 15.0, atol=1e-6)
        self.assertAlmostEqual(verts[:, 1].min(), 20.0)
        self.assertAlmostEqual(verts[:, 1].max(), 30.0)
        self.assertAlmostEqual(verts[:, 2].min(), 30.0)
        self.assertAlmostEqual(verts[:, 2].max(), 38.0)

    def test_level_outside_the_q_range_gives_no_surface(self):
        surfaces = qcriterion.q_surfaces(fields.load_fields(self.path), 1000.0)
        self.assertEqual(sum(len(f) for _, f in surfaces.values()), 0)

    def test_q_of_solid_body_rotation_is_two_omega_squared(self):
        omega = 0.003
        z, y, x = np.meshgrid(np.arange(9.0), np.arange(7.0), np.arange(8.0), indexing="ij")
        u = np.stack([omega * (z - 4), 0 * x, -omega * (x - 3)], axis=-1)
        for h in (1.0, 2.0):
            q = qcriterion.q_from_velocity(u, h)
            np.testing.assert_allclose(q, 2 * omega ** 2 / h ** 2, rtol=1e-10)

    def test_q_from_velocity_matches_the_vortex(self):
        level = fields.load_fields(self.path)["levels"]["fine"]
        q = qcriterion.q_from_velocity(level["u"], level["spacing"])
        err = np.abs(q - level["Q"]).max() / np.abs(level["Q"]).max()
        self.assertLess(err, 0.05)  # second-order differences, core radius 6 cells

    def test_command_line_prints_counts_and_writes_png(self):
        out = pathlib.Path(self.dir.name) / "q.png"
        for extra in ([], ["--view", "top", "--whole"]):
            run = subprocess.run([*script("qcriterion"), str(self.path), "-o", str(out)] + extra,
                                 capture_output=True, text=True, check=True)
            self.assertRegex(run.stdout, r"isosurface Q = 15 \(U_ref/L\)\^2 = [0-9.e-]+ "
                                         r"lattice: [1-9][0-9]* triangles")
            self.assertRegex(run.stdout, r"Q range fine: \[")
            assert_png(self, out)
            out.unlink()

    def test_coarse_only_file(self):
        write_fields(self.path, fine=False, points=False)
        out = pathlib.Path(self.dir.name) / "q.pdf"
        subprocess.run([*script("qcriterion"), str(self.path),
                        "-o", str(out)], capture_output=True, text=True, check=True)
        self.assertGreater(out.stat().st_size, 1000)
        assert_png(self, out.with_suffix(".png"))


if __name__ == "__main__":
    unittest.main()
