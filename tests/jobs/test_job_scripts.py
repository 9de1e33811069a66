#!/usr/bin/python3
"""The job scripts run for real where they can run here:

- jobs/slurm_sizing.py: its --ranks 2 sbatch options and --write job script against the
  numbers of `winglbm check --json --ranks 2` and the rule its docstring states (memory per
  rank x 1.25 + 256 MiB; time: check's core-hours / ranks, rescaled from check's assumed
  per-rank rate to --mlups-per-rank, plus a quarter and 20 minutes, in whole minutes); with a
  calibration file, the time follows its rate and the rate's source is printed;
- jobs/slurm_run.sh with `srun` and `sbatch` replaced on PATH by recorders: a real tiny run
  (a 16^3 Taylor-Green box for 40 steps) completes and is not resubmitted; a run whose
  summary.json says interrupted is resubmitted with WINGLBM_RESUBMIT; with a checkpoint in
  the output folder the run is started with --restart latest;
- jobs/bench_common.sh's `ratio`: a figure against the ceilings measured before and after
  it, checked against the divisions done by hand;
- jobs/bench_sampled.py: its fractions and medians from hand-made ceilings and samples
  (computed by hand in the tests), and its reading of the real bench's per-repeat lines (a
  tiny `winglbm bench --fine-fraction --pair`) against the numbers those lines print.

    test_job_scripts.py WINGLBM
"""

import json
import math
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
INPUT = REPO / "inputs" / "revolving_re100_a45_reduced.toml"
TINY = ["--set", "grid.L_cells=4", "--set", "time.period_steps=160", "--set", "time.periods=0.25",
        "--set", "output.fields_every_periods=0", "--set", "output.progress_seconds=1000"]


def check_json(config, *args):
    out = subprocess.run([BINARY, "check", str(config), "--json", *args], capture_output=True,
                         text=True, check=True).stdout
    return json.loads(out)


def sizing(*args, env=None, stderr=False):
    proc = subprocess.run([sys.executable, str(REPO / "jobs" / "slurm_sizing.py"), str(INPUT),
                           "--binary", BINARY, *args], capture_output=True, text=True, env=env)
    if proc.returncode != 0:
        raise AssertionError(proc.stdout + proc.stderr)
    return (proc.stdout, proc.stderr) if stderr else proc.stdout


def expected_options(plan, ranks, mlups=None):
    """The sbatch options slurm_sizing.py's docstring promises for this plan."""
    rate = plan["assumed_mlups_per_rank"]
    hours = plan["core_hours"] * (rate / mlups if mlups else 1.0) / ranks
    minutes = max(10, math.ceil(min(24.0, hours * 1.25 + 1 / 3) * 60))
    mem = math.ceil(plan["peak_mib_per_rank"] * 1.25 + 256)
    return [f"--ntasks={ranks}", f"--mem-per-cpu={mem}M",
            f"--time={minutes // 60:02d}:{minutes % 60:02d}:00"]


class SlurmSizing(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.plan = check_json(INPUT, "--ranks", "2")

    def test_options_follow_check(self):
        plan = self.plan
        self.assertEqual(plan["ranks"], 2)
        self.assertGreater(plan["core_hours"], 0)
        self.assertEqual(sizing("--ranks", "2").split(), expected_options(plan, 2))
        # A cluster twice as fast as check assumes halves the time.
        fast = 2 * plan["assumed_mlups_per_rank"]
        self.assertEqual(sizing("--ranks", "2", "--mlups-per-rank", str(fast)).split(),
                         expected_options(plan, 2, fast))

    def test_peak_counts_field_files_at_explicit_times(self):
        # check's peak memory adds a field file's buffers exactly when the run writes one:
        # every output.fields_every_periods, or at an output.fields_at time within the run.
        def plan(*sets):
            args = ["--ranks", "2", "--set", "output.fields_every_periods=0"]
            for s in sets:
                args += ["--set", s]
            return check_json(INPUT, *args)
        file_mib = self.plan["field_file_bytes_per_rank"] / 2**20
        self.assertGreater(file_mib, 0)
        none = plan()
        self.assertEqual(none["peak_mib_per_rank"], none["mib_per_rank"])
        beyond = plan(f"output.fields_at=[{self.plan['periods'] + 1}]")
        self.assertEqual(beyond["peak_mib_per_rank"], beyond["mib_per_rank"])
        within = plan("output.fields_at=[0.5]")
        self.assertAlmostEqual(within["peak_mib_per_rank"], within["mib_per_rank"] + file_mib,
                               places=3)

    def test_job_script_carries_the_options(self):
        plan = self.plan
        with tempfile.TemporaryDirectory() as tmp:
            job = pathlib.Path(tmp) / "job.sh"
            sizing("--ranks", "2", "--write", str(job))
            text = job.read_text()
        sbatch = re.findall(r"^#SBATCH (\S+)$", text, flags=re.M)
        for option in expected_options(plan, 2):
            self.assertIn(option, sbatch)
        self.assertIn("--signal=USR1@300", sbatch)
        self.assertIn(f"--job-name={INPUT.stem}", sbatch)
        # The comment's estimate is check's.
        self.assertIn(f"{plan['core_hours']:.3g} core-hours", text)


class SlurmSizingRate(unittest.TestCase):
    """The rate the time is sized for and its source: a calibration file's entry (check's
    rate_source), or --mlups-per-rank; on stderr and in the job script, stdout unchanged."""

    def test_the_calibrated_rate_and_its_source(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = pathlib.Path(tmp) / "calibration.json"
            path.write_text(json.dumps({"format": "winglbm calibration", "entries": [
                {"precision": "double", "ranks": 2, "kernel_mlups_per_rank": 80.0,
                 "two_level_mlups_per_rank": 60.0, "date": "2026-01-02T03:04:05Z",
                 "host": "testhost", "code_version": "test"}]}))
            env = dict(os.environ, WINGLBM_CALIBRATION=str(path))
            plan = json.loads(subprocess.run(
                [BINARY, "check", str(INPUT), "--json", "--ranks", "2"], capture_output=True,
                text=True, check=True, env=env).stdout)
            self.assertEqual(plan["assumed_mlups_per_rank"], 60.0)
            out, err = sizing("--ranks", "2", env=env, stderr=True)
            self.assertEqual(out.split(), expected_options(plan, 2))
            # (the plan pairs its coarse steps; the entry has no paired rate: the unpaired one)
            self.assertIn("rate 60 MLUPS per rank: winglbm check: calibrated two-level step "
                          "(unpaired: the entry has none paired; bench --calibrate times it), "
                          f"2 ranks, double, on testhost at 2026-01-02T03:04:05Z ({path})", err)
            job = pathlib.Path(tmp) / "job.sh"
            sizing("--ranks", "2", "--write", str(job), env=env)
            self.assertIn(f"# rate 60 MLUPS per rank: winglbm check: calibrated", job.read_text())
            _, err = sizing("--ranks", "2", "--mlups-per-rank", "7", env=env, stderr=True)
            self.assertIn("rate 7 MLUPS per rank: given (--mlups-per-rank)", err)


RECORDER = """#!/bin/sh
echo "$(basename "$0") $*" >> "{log}"
{action}
"""


class SlurmRun(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = pathlib.Path(self.tmp.name)
        self.bin = self.root / "bin"
        self.bin.mkdir()
        self.log = self.root / "calls.txt"
        self.out = self.root / "out"
        self.config = self.root / "tiny.toml"
        # The Taylor-Green input with its output folder here: the job finds it through check.
        text = (REPO / "inputs" / "taylor_green_re100.toml").read_text()
        self.config.write_text(re.sub(r'^dir = ".*"$', f'dir = "{self.out}"', text, flags=re.M))

    def tearDown(self):
        self.tmp.cleanup()

    def tool(self, name, action):
        path = self.bin / name
        path.write_text(RECORDER.format(log=self.log, action=action))
        path.chmod(path.stat().st_mode | stat.S_IEXEC)

    def job(self, resubmit=True):
        env = dict(os.environ, PATH=f"{self.bin}:{os.environ['PATH']}", WINGLBM_BINARY=BINARY)
        if resubmit:
            env["WINGLBM_RESUBMIT"] = f"{self.bin / 'sbatch'} job.sh"
        proc = subprocess.run(["bash", str(REPO / "jobs" / "slurm_run.sh"), str(self.config),
                               *TINY], capture_output=True, text=True, env=env, cwd=self.root)
        self.assertEqual(proc.returncode, 0, proc.stdout + proc.stderr)
        return proc.stdout, self.log.read_text().splitlines() if self.log.exists() else []

    def test_a_complete_run_is_not_resubmitted(self):
        self.tool("srun", 'exec "$@"')  # one rank, the real binary
        self.tool("sbatch", "")
        _, calls = self.job()
        self.assertEqual(len(calls), 1, calls)
        self.assertTrue(calls[0].startswith(f"srun {BINARY} run {self.config} "), calls)
        self.assertNotIn("--restart", calls[0])
        summary = json.loads((self.out / "summary.json").read_text())
        self.assertEqual(summary["steps"], 40)
        self.assertFalse(summary["interrupted"])
        # A second job finds the checkpoint of the first and continues from it.
        self.log.unlink()
        self.job()
        self.assertIn("--restart latest", self.log.read_text())

    def test_an_interrupted_run_resubmits_itself(self):
        self.out.mkdir()
        self.tool("srun", f"echo '{{\"interrupted\": true}}' > {self.out}/summary.json")
        self.tool("sbatch", "")
        stdout, calls = self.job()
        self.assertEqual([c.split()[0] for c in calls], ["srun", "sbatch"], calls)
        self.assertEqual(calls[1], "sbatch job.sh")
        self.assertIn("resubmitting", stdout)
        # Without WINGLBM_RESUBMIT: sbatch of the script itself, after this job (singleton).
        self.log.unlink()
        _, calls = self.job(resubmit=False)
        self.assertTrue(calls[1].startswith("sbatch --dependency=singleton "), calls)
        self.assertIn(str(self.config), calls[1])


class BenchRatio(unittest.TestCase):
    def ratio(self, *args):
        script = f'root={REPO}; source "$root/jobs/bench_common.sh"; ratio {" ".join(args)}'
        return subprocess.run(["bash", "-c", script], capture_output=True, text=True,
                              check=True).stdout

    def test_both_ceilings_and_both_fractions(self):
        # 200 / 250 = 0.80 and 200 / 220 = 0.909: the higher ceiling gives the lower fraction.
        self.assertEqual(self.ratio("200", "250", "220"), "ceiling=250.0..220.0 fraction=0.80..0.91")
        self.assertEqual(self.ratio("200", "220", "250"), "ceiling=220.0..250.0 fraction=0.80..0.91")

    def test_one_ceiling_twice(self):
        self.assertEqual(self.ratio("90", "100", "100"), "ceiling=100.0..100.0 fraction=0.90..0.90")


class BenchSampled(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        import bench_sampled
        cls.m = bench_sampled

    def test_each_sample_against_the_mean_of_the_ceilings_around_it(self):
        # Ceilings 100, 300, 200, 200 around samples 180, 225, 150: fractions 180/200 = 0.9,
        # 225/250 = 0.9, 150/200 = 0.75; of the higher ceiling 0.6, 0.75, 0.75.
        ceilings = iter([100.0, 300.0, 200.0, 200.0])
        figures = iter([180.0, 225.0, 150.0])
        samples = self.m.sample_with_ceilings(lambda: next(figures), lambda: next(ceilings), 3)
        self.assertEqual([s["ceiling_before"] for s in samples], [100.0, 300.0, 200.0])
        self.assertEqual([s["ceiling_after"] for s in samples], [300.0, 200.0, 200.0])
        for got, want in zip([s["fraction"] for s in samples], [0.9, 0.9, 0.75]):
            self.assertAlmostEqual(got, want, places=12)
        for got, want in zip([s["fraction_of_higher"] for s in samples], [0.6, 0.75, 0.75]):
            self.assertAlmostEqual(got, want, places=12)
        text = self.m.describe_fractions(samples, 0.9)
        # Median 0.9; quartiles (inclusive) of 0.75, 0.9, 0.9: 0.825 and 0.9.
        self.assertIn("median 0.90 (quartiles 0.82..0.90, range 0.75..0.90; of the higher "
                      "ceiling 0.75), 2 of 3 samples >= 0.9", text)
        self.assertIn("MLUPS median 180.0, ceilings 100.0..300.0", text)

    def test_summary_of_an_even_count(self):
        # 1, 2, 3, 10: median 2.5; inclusive quartiles 1.75 and 4.75 (linear between ranks).
        s = self.m.summary([10, 1, 3, 2])
        self.assertEqual((s["median"], s["q1"], s["q3"], s["min"], s["max"]),
                         (2.5, 1.75, 4.75, 1, 10))

    def test_the_bench_lines_it_reads(self):
        out = subprocess.run([BINARY, "bench", "--cells", "32", "--fine-fraction", "0.25", "--pair",
                              "--steps", "2", "--repeat", "3"],
                             capture_output=True, text=True, check=True).stdout
        rows = self.m.two_level_repeats(out)
        lines = [l for l in out.splitlines() if l.startswith("bench: repeat ")]
        self.assertEqual(len(rows), 3)
        self.assertEqual(len(lines), 3)
        for row, line in zip(rows, lines):
            numbers = [float(x) for x in re.findall(r"-?[0-9]+(?:\.[0-9]+)?", line)]
            # repeat, two-level, uncoupled, one level, coupling, overhead, paired, overhead
            self.assertEqual(numbers[0], row["repeat"])
            self.assertEqual(numbers[1:], [row["two_level"], row["uncoupled"], row["one_level"],
                                           row["coupling_overhead"], row["overhead"],
                                           row["paired"], row["paired_overhead"]])
        text = self.m.describe_overheads(
            [{"o": 4.0}, {"o": 12.0}, {"o": -2.0}, {"o": 10.0}], "o", 10)
        # Sorted -2, 4, 10, 12: median 7.0, quartiles 2.5 and 10.5; three of four <= 10.
        self.assertEqual(text, "median 7.0 % (quartiles 2.5..10.5, range -2.0..12.0), "
                               "3 of 4 repeats <= 10 %")


if __name__ == "__main__":
    unittest.main()
