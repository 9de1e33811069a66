#!/usr/bin/python3
"""Parameter sweeps of winglbm: expand a sweep file into run directories, run them here one
after another, write Slurm array jobs for a cluster, and report where each point stands.

    jobs/sweep.py expand SWEEP.toml [--dir D]     one folder per point with its input.toml
    jobs/sweep.py run    SWEEP.toml|D --ranks N   run the unfinished points here, in order
    jobs/sweep.py slurm  SWEEP.toml|D             Slurm array script(s) sized by winglbm check
    jobs/sweep.py status SWEEP.toml|D             one line per point

The sweep folder defaults to output/sweeps/<name>/ and holds manifest.json and one folder
per point (input.toml, and the run's outputs: output.dir is set to that folder). A point is
finished when its summary.json says neither interrupted nor diverged and its steps reach
time.periods; finished (and diverged) points are skipped, interrupted ones restart from their
newest checkpoint. A free flight whose body reached a wall (summary.json "stopped", exit
status 1) is "stopped" and skipped like a diverged point: a restart would stop again. A point
whose run.lock names a live process (winglbm run writes it while it runs) is "running" and
skipped; "running?" is another host's lock, which cannot be checked. `kill -USR1` (or -TERM)
to a running `sweep.py run` checkpoints the current run and stops the sweep; run it again to
continue. The sweep file format is described
in jobs/sweep_spec.py.
"""

import argparse
import json
import os
import pathlib
import shlex
import signal
import socket
import subprocess
import sys
import tomllib

import slurm_sizing  # jobs/, the script's own folder, is first on sys.path
import sweep_spec

REPO = sweep_spec.REPO
MANIFEST = "manifest.json"


# ---- expansion ---------------------------------------------------------------------------
def default_dir(name):
    return REPO / "output" / "sweeps" / name


def expand(sweep_file, out_dir=None):
    """Writes the point folders and the manifest; returns the manifest."""
    sweep = sweep_spec.load_sweep(sweep_file)
    out_dir = pathlib.Path(out_dir or default_dir(sweep["name"])).resolve()
    points = sweep_spec.expand(sweep)
    entries = []
    for i, p in enumerate(points):
        run_dir = out_dir / p["name"]
        config = sweep_spec.apply_overrides(p["config"], {
            "case.name": f"{sweep['name']}_{p['name']}", "output.dir": str(run_dir)})
        over = ", ".join(f"{k} = {v!r}" for k, v in p["overrides"].items()) or "none"
        header = (f"Sweep {sweep['name']} ({sweep['file'].name}), point {i}: {p['name']}\n"
                  f"base {p['base']}\noverrides {over}\nwritten by jobs/sweep.py expand")
        text = sweep_spec.to_toml(config, header)
        run_dir.mkdir(parents=True, exist_ok=True)
        path = run_dir / "input.toml"
        if path.is_file() and path.read_text() != text and (run_dir / "summary.json").exists():
            print(f"warning: {path} changes but the point has results", file=sys.stderr)
        path.write_text(text)
        entries.append({"index": i, "name": p["name"], "dir": p["name"], "base": p["base"],
                        "overrides": p["overrides"]})
    manifest = {"name": sweep["name"], "sweep_file": str(sweep["file"]),
                "description": sweep["description"], "points": entries}
    (out_dir / MANIFEST).write_text(json.dumps(manifest, indent=1) + "\n")
    return out_dir, manifest


def open_sweep(target, out_dir=None):
    """(sweep folder, manifest) from a sweep file (expanded first) or an expanded folder."""
    target = pathlib.Path(target)
    if target.is_dir():
        return target.resolve(), json.loads((target / MANIFEST).read_text())
    return expand(target, out_dir)


# ---- state of a point --------------------------------------------------------------------
def run_time(run_dir, sets=()):
    """The point's time table: its input.toml's, with the run's --set KEY=VALUE overrides of
    time.* applied (so `run --set time.periods=4` is finished at four periods)."""
    with open(pathlib.Path(run_dir) / "input.toml", "rb") as f:
        t = dict(tomllib.load(f)["time"])
    for item in sets:
        key, _, value = item.partition("=")
        section, _, name = key.strip().partition(".")
        if section == "time" and name:
            t[name] = tomllib.loads(f"v = {value.strip()}")["v"]
    return t


def lock_state(run_dir):
    """From run_dir/run.lock (written by winglbm run while it runs): "running" (a live process
    of this host), "running?" (another host's, which cannot be checked from here), or None (no
    lock, or a stale one: its process ended without removing it)."""
    try:
        fields = dict(line.split("=", 1) for line in
                      (pathlib.Path(run_dir) / "run.lock").read_text().splitlines() if "=" in line)
        host, pid = fields["host"], int(fields["pid"])
    except (OSError, KeyError, ValueError):
        return None
    if host != socket.gethostname():
        return "running?"
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return None
    except PermissionError:
        pass
    return "running"


def point_state(run_dir, sets=()):
    """"running" or "running?" (lock_state), "finished", "diverged", "stopped" (a free flight
    whose body reached a wall: summary.json "stopped"), "interrupted" (stopped by a signal
    with a checkpoint, or a summary from a mid-run checkpoint), or "pending"; with the summary
    (or None). `sets`: the run's --set overrides."""
    run_dir = pathlib.Path(run_dir)
    try:
        summary = json.loads((run_dir / "summary.json").read_text())
    except (OSError, json.JSONDecodeError):
        summary = None
    running = lock_state(run_dir)
    if running:
        return running, summary
    if summary is None:
        return "pending", None
    if summary.get("diverged"):
        return "diverged", summary
    if summary.get("stopped"):
        return "stopped", summary
    t = run_time(run_dir, sets)
    total = round(float(t["periods"]) * int(t["period_steps"]))
    if summary.get("interrupted") or int(summary.get("steps", 0)) < total:
        return "interrupted", summary
    return "finished", summary


def has_checkpoint(run_dir):
    return any((pathlib.Path(run_dir) / "checkpoints").glob("checkpoint_*.h5"))


def selected(manifest, only):
    """The points --only names: a value that is a point's whole name picks that point alone
    (a name can be the start of another's: ..._retraction_cells0 and ..._retraction_cells0.65),
    any other value every point whose name contains it."""
    names = {p["name"] for p in manifest["points"]}

    def picks(o, name):
        return name == o if o in names else o in name

    return [p for p in manifest["points"]
            if not only or any(picks(o, p["name"]) for o in only)]


# ---- subcommands -------------------------------------------------------------------------
def cmd_expand(a):
    out_dir, manifest = expand(a.sweep, a.dir)
    print(f"{out_dir}: {len(manifest['points'])} points")
    for p in manifest["points"]:
        print(f"  {p['name']}")
    return 0


def cmd_status(a):
    out_dir, manifest = open_sweep(a.sweep, a.dir)
    counts = {}
    print(f"{out_dir}")
    print(f"{'point':<36} {'state':<12} {'t/T':>7} {'CL':>9} {'CP':>9}  (last period)")
    for p in selected(manifest, a.only):
        state, s = point_state(out_dir / p["dir"], a.set)
        counts[state] = counts.get(state, 0) + 1
        last = (s or {}).get("periods") or [{}]
        t = f"{s['t_over_T']:.2f}" if s else "-"
        cl, cp = (f"{last[-1][c]:.4f}" if c in last[-1] else "-" for c in ("CL", "CP"))
        print(f"{p['name']:<36} {state:<12} {t:>7} {cl:>9} {cp:>9}")
    print(", ".join(f"{n} {k}" for k, n in sorted(counts.items())))
    return 0


def run_forwarding_signals(cmd, log):
    """Runs cmd; a SIGTERM or SIGUSR1 to this script reaches it as SIGUSR1, which mpirun
    forwards to winglbm: the run writes a checkpoint and stops, and so does the sweep."""
    child = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT)

    def forward(signum, frame):
        child.send_signal(signal.SIGUSR1)

    old = {s: signal.signal(s, forward) for s in (signal.SIGTERM, signal.SIGUSR1)}
    try:
        return child.wait()
    finally:
        for s, handler in old.items():
            signal.signal(s, handler)


def progress(points, desc, unit):
    """tqdm's bar (count, ETA) over the points when stderr is a terminal and tqdm is there."""
    try:
        from tqdm import tqdm
    except ImportError:
        return points
    return tqdm(points, desc=desc, unit=unit, disable=None)


def cmd_run(a):
    out_dir, manifest = open_sweep(a.sweep, a.dir)
    binary = slurm_sizing.winglbm_binary(a.binary)
    launcher = shlex.split(a.mpirun) + ["-np", str(a.ranks)]
    failed = 0
    for p in progress(selected(manifest, a.only), "sweep points", "point"):
        run_dir = out_dir / p["dir"]
        state, _ = point_state(run_dir, a.set)
        if state in ("finished", "stopped", "running", "running?") or (
                state == "diverged" and not a.retry_diverged):
            print(f"skip  {p['name']}: {state}")
            continue
        cmd = launcher + [str(binary), "run", str(run_dir / "input.toml")]
        cmd += [x for s in a.set for x in ("--set", s)]
        if state != "diverged" and has_checkpoint(run_dir):
            cmd += ["--restart", "latest"]
        print(f"run   {p['name']}: {' '.join(shlex.quote(c) for c in cmd)}", flush=True)
        if a.dry_run:
            continue
        with open(run_dir / "run.log", "a") as log:
            rc = run_forwarding_signals(cmd, log)
        state, s = point_state(run_dir, a.set)
        print(f"      {p['name']}: exit {rc}, {state}", flush=True)
        if rc != 0 or state != "finished":
            failed += 1
            if state == "interrupted":  # a signal: stop the sweep, as the run did
                return 1
    return 1 if failed else 0


def _group_key(config):
    """Points of one resolution share a job script (and its resources)."""
    keep = {s: config.get(s, {}) for s in ("grid", "lattice", "parallel")}
    keep["time"] = {k: config.get("time", {}).get(k) for k in ("period_steps", "periods")}
    return json.dumps(keep, sort_keys=True)


def sweep_scripts(out_dir, manifest, points, sizing, binary=None):
    """{script path: text}, one Slurm array script per resolution among `points`, and a
    submit_all.sh that submits them."""
    groups = {}
    for p in points:
        with open(out_dir / p["dir"] / "input.toml", "rb") as f:
            groups.setdefault(_group_key(tomllib.load(f)), []).append(p)
    scripts = {}
    for g, members in enumerate(groups.values()):
        first = out_dir / members[0]["dir"] / "input.toml"
        s = slurm_sizing.size(first, binary=binary, **sizing)
        path = out_dir / "slurm" / f"{manifest['name']}_{g}.sh"
        names = "\n".join(f"  {shlex.quote(p['dir'])}" for p in members)
        body = (f"root=${{WINGLBM_ROOT:-{shlex.quote(str(REPO))}}}\n"
                f"{slurm_sizing.binary_line(binary)}"
                f"sweep={shlex.quote(str(out_dir))}\n"
                f"points=(\n{names}\n)\n"
                "point=$sweep/${points[$SLURM_ARRAY_TASK_ID]}\n"
                f"export WINGLBM_RESUBMIT=\"sbatch --array=$SLURM_ARRAY_TASK_ID "
                f"{shlex.quote(str(path))}\"\n"
                'exec bash "$root/jobs/slurm_run.sh" "$point/input.toml"')
        comment = (f"Sweep {manifest['name']}, group {g}: {len(members)} points like "
                   f"{members[0]['name']}, sized by winglbm check: {s['core_hours']:.3g} "
                   f"core-hours per point, {s['hours']:.3g} h on {s['ranks']} ranks, "
                   f"{s['mib_per_rank']:.0f} MiB per rank.\nSubmit with: sbatch {path}")
        options = [f"--array=0-{len(members) - 1}", *slurm_sizing.sbatch_options(s),
                   f"--output={out_dir}/slurm/%x-%A_%a.out"]
        scripts[path] = slurm_sizing.job_script(f"{manifest['name']}_{g}", options, body,
                                                comment)
    submit = ["#!/usr/bin/env bash", f"# Submits every array job of sweep {manifest['name']}.",
              "set -euo pipefail"] + [f"sbatch {shlex.quote(str(p))}" for p in scripts]
    scripts[out_dir / "slurm" / "submit_all.sh"] = "\n".join(submit) + "\n"
    return scripts


def cmd_slurm(a):
    out_dir, manifest = open_sweep(a.sweep, a.dir)
    todo = [p for p in selected(manifest, a.only)
            if point_state(out_dir / p["dir"])[0] not in ("finished", "diverged", "stopped",
                                                          "running", "running?")]
    if not todo:
        print("every point is finished; nothing to submit")
        return 0
    sizing = dict(ranks=a.ranks, mlups_per_rank=a.mlups_per_rank, target_hours=a.target_hours,
                  max_hours=a.max_hours, max_mem_mib=a.max_mem_mib)
    try:
        scripts = sweep_scripts(out_dir, manifest, todo, sizing, a.binary)
    except RuntimeError as e:
        print(e, file=sys.stderr)
        return 2
    for path, text in scripts.items():
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
        os.chmod(path, 0o755)
        print(f"wrote {path}")
    print(f"{len(todo)} points to run; submit with: bash {out_dir}/slurm/submit_all.sh")
    return 0


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="command", required=True)
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("sweep", help="a sweep file (inputs/sweeps/*.toml) or an expanded folder")
    common.add_argument("--dir", help="sweep folder (default output/sweeps/<name>)")
    common.add_argument("--only", action="append", default=[],
                        help="points whose name contains this, or the point of this "
                        "exact name (repeatable)")
    common.add_argument("--binary", help="winglbm executable (default $WINGLBM_BINARY, else "
                        "build/winglbm of this repository)")
    sub.add_parser("expand", parents=[common], help="write the point folders")
    st = sub.add_parser("status", parents=[common], help="one line per point")
    st.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="the run's time.* overrides, to judge whether a point is finished")
    r = sub.add_parser("run", parents=[common], help="run unfinished points here")
    r.add_argument("--ranks", type=int, default=2)
    r.add_argument("--mpirun", default="mpirun --allow-run-as-root",
                   help="launcher, -np N is appended")
    r.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="extra override for every run (e.g. output.progress_seconds=60)")
    r.add_argument("--retry-diverged", action="store_true")
    r.add_argument("--dry-run", action="store_true", help="print the commands only")
    s = sub.add_parser("slurm", parents=[common], help="write Slurm array job scripts")
    s.add_argument("--ranks", type=int, help="ranks per point (default: from winglbm check)")
    s.add_argument("--mlups-per-rank", type=float,
                   help="the cluster's per-rank speed (default: the rate winglbm check assumes)")
    s.add_argument("--target-hours", type=float, default=12.0)
    s.add_argument("--max-hours", type=float, default=24.0)
    s.add_argument("--max-mem-mib", type=float, default=4000.0)
    a = p.parse_args(argv)
    try:
        return {"expand": cmd_expand, "status": cmd_status, "run": cmd_run,
                "slurm": cmd_slurm}[a.command](a)
    except sweep_spec.SweepError as e:
        print(f"sweep: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
