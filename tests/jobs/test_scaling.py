#!/usr/bin/python3
"""The scaling model (jobs/scaling_model.py) and the scaling job scripts (jobs/slurm_strong_scaling.sh,
jobs/slurm_weak_scaling.sh, through jobs/scaling_measure.py), run for real:

- the halo of 8 ranks on a periodic 64^3 cube (2 x 2 x 2 ranks, boxes of 32^3), by hand: across
  each of the 6 faces 32 x 32 values of the population along the normal and 31 x 31 of each of
  the 4 diagonals leaving through it, 4868; across each of the 12 edges the 2 diagonals along
  it, 2 x 31; across each of the 8 corners 1: 6 x 4868 + 12 x 62 + 8 = 29960 values, 239680 B
  in double, 26 messages; the same from `winglbm check --json` of the Taylor-Green input (whose
  rank grid is the code's own choice) through the script;
- halo_exchange against a brute-force count (every owned node's every D3Q15 population that
  streams out of the box into a region with a neighbour), on boxes with walls and single ranks
  along some axes: an independent implementation of the same rule;
- the model's times follow its formula (latency x messages + bytes / bandwidth; updates / rate;
  the immersed boundary's forcing over the ranks its wings cross and its allreduces), by hand;
- the Slurm scripts with `srun` replaced on PATH by a recorder that runs the real binary on one
  process: strong and weak scaling print a row per rank count 1, 2, 4 (SLURM_NTASKS=4), the
  launcher gets --ntasks=1, 2, 4, weak scaling grows the domain as cells x ranks^(1/3), and a
  short run of an input reports the halo's share.

    test_scaling.py WINGLBM
"""

import itertools
import json
import os
import pathlib
import re
import stat
import subprocess
import sys
import tempfile
import unittest

BINARY = sys.argv.pop(1)
REPO = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "jobs"))
import scaling_model  # noqa: E402

D3Q15 = [c for c in itertools.product((-1, 0, 1), repeat=3)
         if sum(map(abs, c)) in (0, 1, 3)]
PERIODIC = [["periodic", "periodic"]] * 3


def brute_force(box, axis_sides):
    """Values and messages of one exchange: each owned node's each population that streams
    into a region beyond the box, where every axis it leaves by has a neighbour that side."""
    regions = {}
    for x, y, z in itertools.product(*(range(n) for n in box)):
        for c in D3Q15:
            to = (x + c[0], y + c[1], z + c[2])
            d = tuple(-1 if t < 0 else 1 if t >= n else 0 for t, n in zip(to, box))
            if d == (0, 0, 0) or any(d[a] and d[a] not in axis_sides[a] for a in range(3)):
                continue
            regions[d] = regions.get(d, 0) + 1
    return sum(regions.values()), len(regions)


class Model(unittest.TestCase):
    def test_eight_ranks_on_a_periodic_64_cube_by_hand(self):
        sides = scaling_model.sides([2, 2, 2], PERIODIC)
        self.assertEqual(sides, [(-1, 1)] * 3)
        self.assertEqual(scaling_model.halo_exchange([32, 32, 32], sides), (29960, 26))
        plan = {"ranks": 8, "two_level": False, "mib_per_rank": 0, "precision": "double",
                "levels": [{"name": "fine", "nodes": [64, 64, 64], "rank_grid": [2, 2, 2],
                            "faces": PERIODIC, "max_nodes_per_rank": 32 ** 3}]}
        row = scaling_model.model_row(plan, 50.0, 12.5e9, 1.5e-6, 1, 8)
        self.assertEqual(row["bytes_halo"], 239680)
        self.assertEqual(row["bytes_interface"], 0)
        self.assertAlmostEqual(row["comm_s"], 26 * 1.5e-6 + 239680 / 12.5e9, delta=1e-15)
        self.assertAlmostEqual(row["compute_s"], 32 ** 3 / 50e6, delta=1e-15)
        self.assertAlmostEqual(row["step_s"], row["compute_s"] + row["comm_s"], delta=1e-15)

    def test_immersed_boundary_by_hand(self):
        # 1000 points, 5 iterations (6 passes), wings of L = 20 on fine boxes of 20^3 (a 40^3
        # block on 2 x 2 x 2 ranks): 2 ceil(20/20)^2 = 2 ranks hold the points, 500 each.
        # Shared points: a support crosses a cut on an axis with probability 3/20, so
        # 1 - (17/20)^3 = 0.385875 of them: 6 allreduces of 3 x 385.875 doubles, then one of
        # 3 x 1000 + 4 (the velocities of all, the force and the power), over 8 ranks, one
        # rank per node.
        plan = {"ranks": 8, "ib_points": 1000, "ib_iterations": 5, "L_cells": 20,
                "levels": [{"nodes": [40, 40, 40], "rank_grid": [2, 2, 2]}]}
        lat, bw = 1.5e-6, 12.5e9
        compute, comm = scaling_model.ib_seconds(plan, 3.75, lat, bw)
        self.assertAlmostEqual(compute, 3.75e-6 * 500, delta=1e-15)
        allreduce = lambda b: 2 * 3 * lat + 2 * 7 / 8 * b / bw
        shared_bytes = 3 * 385.875 * 8
        self.assertAlmostEqual(comm, 6 * allreduce(shared_bytes) + allreduce(3004 * 8),
                               delta=1e-15)
        # 4 ranks on a node: reduced there first (2 latencies of log2 4), then over 2 nodes.
        _, comm = scaling_model.ib_seconds(plan, 3.75, lat, bw, ranks_per_node=4)
        node = lambda b: 2 * 2 * lat + (2 * 1 * lat + 2 * 1 / 2 * b / bw)
        self.assertAlmostEqual(comm, 6 * node(shared_bytes) + node(3004 * 8), delta=1e-15)
        # Split along one axis only (2 x 1 x 1 of 40 x 40 x 40): 3/20 of the points shared.
        plan["ranks"] = 2
        plan["levels"][0]["rank_grid"] = [2, 1, 1]
        _, comm = scaling_model.ib_seconds(plan, 3.75, lat, bw)
        two = lambda b: 2 * 1 * lat + 2 * 1 / 2 * b / bw
        self.assertAlmostEqual(comm, 6 * two(3 * 150 * 8) + two(3004 * 8), delta=1e-15)

    def test_halo_against_brute_force(self):
        cases = [([5, 7, 9], [(-1, 1), (-1, 1), (-1, 1)]),
                 ([6, 4, 5], [(1,), (), (-1, 1)]),   # 2 ranks between walls; 1 rank; interior
                 ([3, 8, 4], [(), (), (1,)]),
                 ([4, 4, 4], [(), (), ()])]
        for box, sides in cases:
            self.assertEqual(scaling_model.halo_exchange(box, sides), brute_force(box, sides),
                             (box, sides))

    def test_sides_of_walls_interfaces_and_periodic_axes(self):
        faces = [["periodic", "periodic"], ["wall", "wall"], ["interface", "interface"]]
        self.assertEqual(scaling_model.sides([2, 2, 1], faces), [(-1, 1), (1,), ()])
        self.assertEqual(scaling_model.sides([1, 4, 3], faces), [(), (-1, 1), (-1, 1)])

    def test_the_script_on_check_plans(self):
        tg = REPO / "inputs" / "taylor_green_re100.toml"
        out = subprocess.run([sys.executable, str(REPO / "jobs" / "scaling_model.py"), str(tg),
                              "--ranks", "1,8", "--json", "--mlups-per-rank", "50",
                              "--binary", BINARY], capture_output=True, text=True, check=True)
        one, eight = json.loads(out.stdout)
        self.assertEqual(eight["grids"], [[2, 2, 2]])
        self.assertEqual(eight["bytes_halo"], 239680)
        self.assertEqual(one["bytes_halo"], 0)  # one rank exchanges with itself only
        # The paper's Re = 1000 case, its table and where it stops scaling.
        out = subprocess.run([sys.executable, str(REPO / "jobs" / "scaling_model.py"),
                              "--ranks", "1,64,4096", "--mlups-per-rank", "50",
                              "--binary", BINARY], capture_output=True, text=True, check=True)
        rows = [l for l in out.stdout.splitlines() if re.match(r"^ +[0-9]+ ", l)]
        self.assertEqual([int(l.split()[0]) for l in rows], [1, 64, 4096])
        self.assertIn(" 16x16x16 ", rows[-1])
        self.assertRegex(out.stdout, r"communication (exceeds|stays below) 20 % of the step")


RECORDER = """#!/bin/sh
echo "srun $*" >> "{log}"
while [ "${{1#-}}" != "$1" ]; do shift; done
exec "$@"
"""


class SlurmScripts(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = pathlib.Path(self.tmp.name)
        (self.root / "bin").mkdir()
        self.log = self.root / "calls.txt"
        srun = self.root / "bin" / "srun"
        srun.write_text(RECORDER.format(log=self.log))
        srun.chmod(srun.stat().st_mode | stat.S_IEXEC)
        self.env = dict(os.environ, PATH=f"{self.root / 'bin'}:{os.environ['PATH']}",
                        WINGLBM_BINARY=BINARY, SLURM_NTASKS="4")

    def tearDown(self):
        self.tmp.cleanup()

    def job(self, script, *args, **env):
        proc = subprocess.run(["bash", str(REPO / "jobs" / script), *map(str, args)],
                              capture_output=True, text=True, env=dict(self.env, **env),
                              cwd=self.root)
        self.assertEqual(proc.returncode, 0, proc.stdout + proc.stderr)
        rows = [l.split() for l in proc.stdout.splitlines() if re.match(r"^ +[0-9]+ ", l)]
        return rows, self.log.read_text().splitlines()

    def test_strong_scaling_bench(self):
        rows, calls = self.job("slurm_strong_scaling.sh", 16, 0.25, 1, 1)
        self.assertEqual([r[0] for r in rows], ["1", "2", "4"])
        self.assertEqual([re.search(r"--ntasks=(\d+)", c)[1] for c in calls], ["1", "2", "4"])
        self.assertTrue(all(" bench --cells 16 --fine-fraction 0.25 " in c for c in calls))
        self.assertEqual(rows[0][-1], "100.0")  # efficiency against the first row
        for r in rows:
            self.assertAlmostEqual(float(r[3]), float(r[2]) / int(r[0]), delta=0.011)

    def test_weak_scaling_grows_the_domain(self):
        rows, calls = self.job("slurm_weak_scaling.sh", 16, 0.25, 1, 1)
        # 16 x 2^(1/3) = 20.2 -> 20; 16 x 4^(1/3) = 25.4 -> 25 -> 26 (even)
        self.assertEqual([r[1] for r in rows], ["16", "20", "26"])
        self.assertEqual([re.search(r"--cells (\d+)", c)[1] for c in calls], ["16", "20", "26"])

    def test_strong_scaling_of_a_short_run(self):
        tg = REPO / "inputs" / "taylor_green_re100.toml"
        rows, calls = self.job("slurm_strong_scaling.sh", CONFIG=str(tg), PERIODS="0.005",
                               OUT=str(self.root / "runs"))
        self.assertEqual([r[0] for r in rows], ["1", "2", "4"])
        self.assertTrue(all(" run " in c and "--profile" in c for c in calls))
        for r in rows:
            self.assertGreaterEqual(float(r[5]), 0.0)  # the halo's share, measured
            self.assertLessEqual(float(r[5]), 100.0)
        self.assertTrue((self.root / "runs" / "ranks_4" / "summary.json").exists())


if __name__ == "__main__":
    unittest.main()
