#!/usr/bin/python3
"""ParaView 5.11 (pvpython under xvfb-run -a) on a short run's fields.xmf, checked against
h5py: every XDMF reader shows the snapshots' times, the coarse, fine and points blocks with
their arrays and ranges; the fine block where its origin and spacing put it; one vertex cell
per wing point; a Q isosurface that the hidden coarse cells leave out of the fine block, drawn
to a PNG.   Usage: test_paraview.py RUN_DIR OUT.png
"""
import glob
import json
import os
import re
import subprocess
import time
import sys

import h5py
import numpy as np

run_dir, png = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what)


# What the field files hold (h5py).
files = sorted(glob.glob(os.path.join(run_dir, "fields", "fields_*.h5")))
times, expect = [], {}
for path in files:
    with h5py.File(path, "r") as f:
        times.append(float(f.attrs["t_over_T"]))
with h5py.File(files[-1], "r") as f:
    for level in ("coarse", "fine"):
        g = f[level]
        u = g["u"][...]
        expect[level] = {
            "u": [[float(u[..., c].min()), float(u[..., c].max())] for c in range(3)],
            "p": [[float(g["p"][...].min()), float(g["p"][...].max())]],
            "Q": [[float(g["Q"][...].min()), float(g["Q"][...].max())]],
            "nodes": g["p"].shape[::-1], "origin": g.attrs["origin"], "spacing": g.attrs["spacing"]}
    n_points = f["points"].shape[0]
    q_level = 0.5 * expect["fine"]["Q"][0][1]
fine = expect["fine"]
fine_hi = fine["origin"] + (np.array(fine["nodes"]) - 1) * fine["spacing"]
inner = [v for a in range(3) for v in (fine["origin"][a] + 2, fine_hi[a] - 2)]

probe = os.path.join(os.path.dirname(os.path.abspath(__file__)), "paraview_probe.py")
# A 24-bit screen (xvfb-run's default is 8-bit) for the OpenGL window. Once, under a loaded
# suite, the render window's creation aborted in the X server's start-up (SIGABRT in
# vtkXOpenGLRenderWindow::CreateAWindow, before any of our code ran); a second try then passed.
# So a pvpython killed by a signal before it printed its report is tried up to four times, and the
# failures are shown; a wrong report is never retried.
# xvfb-run -a takes the first free display from :99, which two suites started at once (several
# checkouts on one machine) both take: start the search at a number of this process's own.
cmd = ["xvfb-run", "-a", "-n", str(100 + os.getpid() % 400), "-s", "-screen 0 1280x1024x24",
       "pvpython", probe,
       os.path.join(run_dir, "fields.xmf"), png, repr(q_level)] + [repr(v) for v in inner]
attempts = 4
for attempt in range(1, attempts + 1):
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    lines = [ln for ln in out.stdout.splitlines() if ln.startswith("PARAVIEW_REPORT ")]
    if lines or attempt == attempts or "Loguru caught a signal" not in out.stdout + out.stderr:
        break
    # "bad X server connection" (XOpenDisplay failed) is the X server, not ParaView or our files.
    print(f"pvpython died by a signal before its report (try {attempt} of {attempts}):",
          (out.stdout + out.stderr)[-1500:])
    time.sleep(2)
if not lines:
    print(out.stdout[-3000:], out.stderr[-3000:])
    sys.exit("pvpython printed no report (is Debian's paraview, python3-paraview, xvfb installed?)")
report = json.loads(lines[0][len("PARAVIEW_REPORT "):])


def which(block):
    """coarse, fine or points, by name where the reader gives one, else by shape."""
    m = re.fullmatch(r"(coarse|fine|points)(\[\d+\])?", block["name"].split("/")[-1])
    if m:
        return m.group(1)
    if block["type"] == "vtkUnstructuredGrid":
        return "points"
    nodes = np.prod(expect["fine"]["nodes"])
    return "fine" if block["points"] == nodes else "coarse"


check(report["OpenDataFile"]["reader"] == "Xdmf3ReaderS", "OpenDataFile picks Xdmf3ReaderS")
for reader in ("OpenDataFile", "XDMFReader", "Xdmf3ReaderS", "Xdmf3ReaderT"):
    r = report[reader]
    check(np.allclose(r["times"], times), f"{reader}: times {r['times']} vs the files' {times}")
    blocks = {which(b): b for b in r["blocks"]}
    check(sorted(blocks) == ["coarse", "fine", "points"] and len(r["blocks"]) == 3,
          f"{reader}: blocks {[b['name'] for b in r['blocks']]}")
    if reader in ("XDMFReader", "Xdmf3ReaderT"):
        names = sorted(re.sub(r"\[\d+\]$", "", b["name"].split("/")[-1]) for b in r["blocks"])
        check(names == ["coarse", "fine", "points"], f"{reader}: block names {names}")
    for level in ("coarse", "fine"):
        b = blocks.get(level)
        if b is None:
            continue
        for name in ("u", "p", "Q"):
            got = b["arrays"].get(name, {}).get("range")
            check(got is not None and np.allclose(got, expect[level][name], rtol=1e-6, atol=0),
                  f"{reader} {level} {name} range {got} vs h5py {expect[level][name]}")
    if "coarse" in blocks:
        check(blocks["coarse"]["ghost_cells"] and "vtkGhostType" in blocks["coarse"]["arrays"],
              f"{reader}: coarse block without vtkGhostType")
    if "fine" in blocks:
        bounds = blocks["fine"]["bounds"]
        want = [v for a in range(3) for v in (fine["origin"][a], fine_hi[a])]
        check(np.allclose(bounds, want), f"{reader}: fine bounds {bounds} vs {want}")
    if "points" in blocks:
        p = blocks["points"]
        check(p["points"] == n_points and p["cells"] == n_points,
              f"{reader}: points {p['points']} points, {p['cells']} cells, want {n_points} each")
        check("part" in p["arrays"] and p["arrays"]["part"]["range"][0] == [0.0, 2.0],
              f"{reader}: points without their part (0 .. 2)")
contour_points = sum(b["points"] for b in report["contour"])
check(contour_points > 0, f"Q = {q_level:g} isosurface is empty")
check(all(n == 0 for n in report["contour_inside_fine"][:-1])
      and report["contour_inside_fine"][-1] > 0,
      f"isosurface points inside the fine block, per piece: {report['contour_inside_fine']}")
check(os.path.exists(png) and os.path.getsize(png) > 10000, f"no rendered PNG {png}")
print(f"{len(times)} snapshots, {contour_points} isosurface points, picture {png}")
sys.exit(1 if failures else 0)
