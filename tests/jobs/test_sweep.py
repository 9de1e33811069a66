#!/usr/bin/python3
"""jobs/sweep.py: a small sweep file expands to the right run folders and inputs, finished
points are skipped (fake summary.json files), interrupted ones restart from their checkpoint,
and the Slurm scripts pass `bash -n` and name the right array size.

    test_sweep.py [WINGLBM]     (the Slurm tests need the winglbm binary for its check)
"""

import json
import os
import pathlib
import re
import socket
import subprocess
import sys
import tempfile
import textwrap
import tomllib
import unittest

REPO = pathlib.Path(__file__).resolve().parents[2]
SWEEP = REPO / "jobs" / "sweep.py"
import sweep_spec  # jobs/ on PYTHONPATH (tests/jobs/CMakeLists.txt)

# The winglbm binary, the first argument (ctest passes it); without it the Slurm tests skip.
BINARY = sys.argv.pop(1) if len(sys.argv) > 1 and not sys.argv[1].startswith("-") else None

# Re 100 and 300 have different resolutions (L = 12 and 16): two Slurm groups.
SWEEP_TEXT = """
[sweep]
name = "tiny"
[set]
"time.periods" = 2            # an integer for a float key
"output.fields_every_periods" = 0
[product]
"revolving.alpha_deg" = [10, 45]
[zip]
base = ["inputs/revolving_re100_a45_reduced.toml", "../bases/re300.toml"]
"flow.Re" = [100, 300]
"""

FAKE_MPIRUN = """
import json, pathlib, sys, tomllib
args = sys.argv[1:]
with open(pathlib.Path(__file__).parent / "calls.txt", "a") as f:
    f.write(json.dumps(args) + "\\n")
with open(args[args.index("run") + 1], "rb") as f:
    config = tomllib.load(f)
steps = round(config["time"]["periods"] * config["time"]["period_steps"])
summary = {"steps": steps, "t_over_T": config["time"]["periods"], "interrupted": False,
           "diverged": False, "periods": [{"period": 1, "CL": 0.1, "CP": 0.4}]}
pathlib.Path(config["output"]["dir"], "summary.json").write_text(json.dumps(summary))
"""


def sweep(*args, check=True):
    proc = subprocess.run([sys.executable, str(SWEEP), *map(str, args)], capture_output=True,
                          text=True)
    if check and proc.returncode != 0:
        raise AssertionError(f"sweep.py {args} -> {proc.returncode}\n{proc.stdout}{proc.stderr}")
    return proc


def read_toml(path):
    with open(path, "rb") as f:
        return tomllib.load(f)


def summary(run_dir, steps, interrupted=False, diverged=False, stopped=None):
    (run_dir / "summary.json").write_text(json.dumps(
        {"steps": steps, "t_over_T": steps / 1800, "interrupted": interrupted,
         "diverged": diverged, "stopped": stopped, "periods": []}))


class Sweep(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        root = pathlib.Path(self.tmp.name)
        (root / "bases").mkdir()
        base = (REPO / "inputs" / "revolving_re300_a45_reduced.toml").read_text()
        (root / "bases" / "re300.toml").write_text(base)
        (root / "sweeps").mkdir()
        self.file = root / "sweeps" / "tiny.toml"
        self.file.write_text(SWEEP_TEXT)
        self.dir = root / "out"

    def tearDown(self):
        self.tmp.cleanup()

    def expand(self):
        sweep("expand", self.file, "--dir", self.dir)
        return json.loads((self.dir / "manifest.json").read_text())

    def test_expansion_writes_one_input_per_point(self):
        manifest = self.expand()
        names = [p["name"] for p in manifest["points"]]
        self.assertEqual(names, ["Re100_alpha_deg10", "Re100_alpha_deg45", "Re300_alpha_deg10",
                                 "Re300_alpha_deg45"])
        self.assertEqual(sorted(p.name for p in self.dir.iterdir() if p.is_dir()), sorted(names))
        for name in names:
            re_, alpha = (float(x) for x in re.match(r"Re(\d+)_alpha_deg(\d+)", name).groups())
            c = read_toml(self.dir / name / "input.toml")
            base = read_toml(REPO / "inputs" / f"revolving_re{int(re_)}_a45_reduced.toml")
            self.assertEqual(c["revolving"]["alpha_deg"], alpha)
            self.assertIsInstance(c["revolving"]["alpha_deg"], float)
            self.assertEqual(c["flow"]["Re"], re_)
            self.assertEqual(c["time"]["periods"], 2.0)
            self.assertIsInstance(c["time"]["periods"], float)
            self.assertEqual(c["output"]["fields_every_periods"], 0.0)
            self.assertEqual(c["output"]["dir"], str((self.dir / name).resolve()))
            self.assertEqual(c["case"]["name"], f"tiny_{name}")
            # everything else is the base's
            for section in ("grid", "ib"):
                self.assertEqual(c[section], base[section])
            self.assertEqual(c["time"]["period_steps"], base["time"]["period_steps"])

    def test_only_picks_an_exact_name_alone(self):
        import sweep as sweep_module
        manifest = {"points": [{"name": n} for n in ("L20_r0", "L20_r0.65", "L24_r0")]}
        pick = lambda *only: [p["name"] for p in sweep_module.selected(manifest, list(only))]
        self.assertEqual(pick("L20_r0"), ["L20_r0"])  # not L20_r0.65, whose name it starts
        self.assertEqual(pick("L20_"), ["L20_r0", "L20_r0.65"])
        self.assertEqual(pick("r0"), ["L20_r0", "L20_r0.65", "L24_r0"])
        self.assertEqual(pick("L20_r0", "L24"), ["L20_r0", "L24_r0"])
        self.assertEqual(pick(), ["L20_r0", "L20_r0.65", "L24_r0"])

    def test_parts_union_without_duplicates(self):
        self.file.write_text(textwrap.dedent("""
            [sweep]
            base = "inputs/flapping_re500_base_reduced.toml"
            [[part]]
            product = { "flapping.alpha_m_deg" = [45, 90] }
            [[part]]
            product = { "flapping.theta_m_deg" = [30, 45] }
        """))
        names = [p["name"] for p in self.expand()["points"]]
        # (90, 45, 90) is in both parts and is kept once
        self.assertEqual(names, ["alpha_m_deg45", "alpha_m_deg90", "theta_m_deg30"])
        self.assertEqual(read_toml(self.dir / "theta_m_deg30" / "input.toml")["flapping"],
                         {"alpha_m_deg": 90.0, "theta_m_deg": 30.0, "gamma_deg": 90.0})

    def test_bad_sweep_files_are_refused(self):
        for text in ('[sweep]\nbase = "inputs/revolving_re100_a45_reduced.toml"\n'
                     '[zip]\n"flow.Re" = [1, 2]\n"revolving.alpha_deg" = [3]\n',
                     '[sweep]\nbase = "inputs/nowhere.toml"\n',
                     '[sweep]\nbase = "inputs/revolving_re100_a45_reduced.toml"\n[vary]\n'):
            self.file.write_text(text)
            with self.assertRaises(sweep_spec.SweepError):
                sweep_spec.expand(sweep_spec.load_sweep(self.file))
            self.assertEqual(sweep("expand", self.file, check=False).returncode, 2)

    def test_run_skips_finished_and_restarts_interrupted(self):
        names = [p["name"] for p in self.expand()["points"]]
        fake = pathlib.Path(self.tmp.name) / "fake_mpirun.py"
        fake.write_text(FAKE_MPIRUN)
        done, stopped, refreshed, pending = (self.dir / n for n in names)
        summary(done, 3600)  # finished: 2 periods of 1800 steps
        summary(stopped, 1000, interrupted=True)
        (stopped / "checkpoints").mkdir()
        (stopped / "checkpoints" / "checkpoint_1000.h5").write_bytes(b"")
        summary(refreshed, 1800)  # a summary refreshed at a mid-run checkpoint
        status = sweep("status", self.dir).stdout
        for name, state in zip(names, ("finished", "interrupted", "interrupted", "pending")):
            self.assertRegex(status, rf"{name}\s+{state}")
        out = sweep("run", self.dir, "--ranks", 3, "--mpirun", f"{sys.executable} {fake}",
                    "--binary", "/bin/winglbm").stdout
        self.assertIn(f"skip  {names[0]}: finished", out)
        calls = [json.loads(line) for line in
                 (fake.parent / "calls.txt").read_text().splitlines()]
        self.assertEqual([c[c.index("run") + 1] for c in calls],
                         [str(d / "input.toml") for d in (stopped, refreshed, pending)])
        for c in calls:
            self.assertEqual(c[:3], ["-np", "3", "/bin/winglbm"])
        self.assertEqual(calls[0][-2:], ["--restart", "latest"])
        self.assertNotIn("--restart", calls[2])
        # every point is finished now: a second run runs nothing
        sweep("run", self.dir, "--mpirun", f"{sys.executable} {fake}")
        self.assertEqual(len((fake.parent / "calls.txt").read_text().splitlines()), 3)
        self.assertIn("4 finished", sweep("status", self.dir).stdout)

    def test_free_flight_stopped_at_a_wall_is_skipped(self):
        """A run whose body reached a wall (summary.json "stopped", exit 1) would stop again
        on a restart: it is reported and skipped, and the sweep goes on to the next point."""
        names = [p["name"] for p in self.expand()["points"]]
        fake = pathlib.Path(self.tmp.name) / "fake_mpirun.py"
        fake.write_text(FAKE_MPIRUN)
        at_wall = self.dir / names[0]
        summary(at_wall, 1000, stopped="free flight: the fine block reached the y wall")
        (at_wall / "checkpoints").mkdir()
        (at_wall / "checkpoints" / "checkpoint_1000.h5").write_bytes(b"")
        self.assertRegex(sweep("status", self.dir).stdout, rf"{names[0]}\s+stopped")
        out = sweep("run", self.dir, "--mpirun", f"{sys.executable} {fake}",
                    "--binary", "/bin/winglbm").stdout
        self.assertIn(f"skip  {names[0]}: stopped", out)
        calls = [json.loads(line) for line in
                 (fake.parent / "calls.txt").read_text().splitlines()]
        self.assertEqual([c[c.index("run") + 1] for c in calls],
                         [str(self.dir / n / "input.toml") for n in names[1:]])

    def test_running_points_are_seen_and_skipped(self):
        # run.lock as winglbm run writes it: a live process of this host (this test's own) is
        # "running", an ended one is ignored (stale), another host's is "running?".
        names = [p["name"] for p in self.expand()["points"]]
        live, stale, elsewhere = (self.dir / n for n in names[:3])
        ended = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                               capture_output=True, text=True, check=True)
        host = socket.gethostname()
        (live / "run.lock").write_text(f"host={host}\npid={os.getpid()}\nstarted=now\n")
        summary(live, 1000)  # a mid-run summary
        (stale / "run.lock").write_text(f"host={host}\npid={ended.stdout.strip()}\nstarted=x\n")
        (elsewhere / "run.lock").write_text("host=some-other-node\npid=1\nstarted=x\n")
        status = sweep("status", self.dir).stdout
        for name, state in zip(names, ("running", "pending", r"running\?", "pending")):
            self.assertRegex(status, rf"{name}\s+{state}\s")
        fake = pathlib.Path(self.tmp.name) / "fake_mpirun.py"
        fake.write_text(FAKE_MPIRUN)
        out = sweep("run", self.dir, "--mpirun", f"{sys.executable} {fake}").stdout
        self.assertIn(f"skip  {names[0]}: running", out)
        self.assertIn(f"skip  {names[2]}: running?", out)
        calls = [json.loads(line) for line in
                 (fake.parent / "calls.txt").read_text().splitlines()]
        self.assertEqual([c[c.index("run") + 1] for c in calls],
                         [str(d / "input.toml") for d in (stale, self.dir / names[3])])

    def test_run_time_overrides_decide_when_a_point_is_finished(self):
        # Points of 2 periods of 1800 steps run with --set time.periods=1: 1800 steps finish them
        # (a run judged against its input.toml's 2 periods would stop the sweep as interrupted).
        names = [p["name"] for p in self.expand()["points"]]
        summary(self.dir / names[0], 1800)
        self.assertRegex(sweep("status", self.dir).stdout, rf"{names[0]}\s+interrupted")
        self.assertRegex(sweep("status", self.dir, "--set", "time.periods=1").stdout,
                         rf"{names[0]}\s+finished")
        fake = pathlib.Path(self.tmp.name) / "fake_mpirun.py"
        fake.write_text(FAKE_MPIRUN)
        out = sweep("run", self.dir, "--set", "time.periods=1", "--mpirun",
                    f"{sys.executable} {fake}").stdout
        self.assertIn(f"skip  {names[0]}: finished", out)

    @unittest.skipUnless(BINARY, "needs the winglbm binary")
    def test_slurm_scripts_size_the_array(self):
        self.expand()
        sweep("slurm", self.dir, "--binary", BINARY)
        scripts = sorted((self.dir / "slurm").glob("tiny_*.sh"))
        self.assertEqual(len(scripts), 2)  # two resolutions
        for script in scripts:
            text = script.read_text()
            subprocess.run(["bash", "-n", str(script)], check=True)
            self.assertIn("#SBATCH --array=0-1\n", text)
            self.assertRegex(text, r"#SBATCH --ntasks=\d+\n")
            self.assertRegex(text, r"#SBATCH --mem-per-cpu=\d+M\n")
            self.assertRegex(text, r"#SBATCH --time=\d\d:\d\d:00\n")
            self.assertIn("jobs/slurm_run.sh", text)
        submit = self.dir / "slurm" / "submit_all.sh"
        subprocess.run(["bash", "-n", str(submit)], check=True)
        self.assertEqual(submit.read_text().count("sbatch "), 2)

    @unittest.skipUnless(BINARY, "needs the winglbm binary")
    def test_slurm_array_leaves_out_finished_points(self):
        self.file.write_text('[sweep]\nname = "one"\n'
                             'base = "inputs/revolving_re100_a45_reduced.toml"\n'
                             '[product]\n"revolving.alpha_deg" = [10, 20, 30, 40, 45]\n')
        names = [p["name"] for p in self.expand()["points"]]
        sweep("slurm", self.dir, "--binary", BINARY, "--ranks", 4)
        text = (self.dir / "slurm" / "one_0.sh").read_text()
        self.assertIn(f"#SBATCH --array=0-{len(names) - 1}\n", text)
        self.assertIn("#SBATCH --ntasks=4\n", text)
        summary(self.dir / names[0], 18000)
        sweep("slurm", self.dir, "--binary", BINARY)
        text = (self.dir / "slurm" / "one_0.sh").read_text()
        subprocess.run(["bash", "-n", str(self.dir / "slurm" / "one_0.sh")], check=True)
        self.assertIn(f"#SBATCH --array=0-{len(names) - 2}\n", text)
        self.assertNotIn(f"  {names[0]}\n", text)

    @unittest.skipUnless(BINARY, "needs the winglbm binary")
    def test_single_run_job_script(self):
        job = pathlib.Path(self.tmp.name) / "job.sh"
        subprocess.run([sys.executable, str(REPO / "jobs" / "slurm_sizing.py"),
                        str(REPO / "inputs" / "revolving_re100_a45_reduced.toml"), "--ranks",
                        "2", "--write", str(job), "--binary", BINARY],
                       check=True, capture_output=True)
        subprocess.run(["bash", "-n", str(job)], check=True)
        # The job runs the executable it was sized with, wherever the build is.
        self.assertIn(f"export WINGLBM_BINARY={pathlib.Path(BINARY).resolve()}\n",
                      job.read_text())
        self.assertIn("#SBATCH --ntasks=2\n", job.read_text())
        self.assertIn(f"WINGLBM_RESUBMIT='sbatch {job}'", job.read_text())


if __name__ == "__main__":
    unittest.main()
