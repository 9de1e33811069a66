"""The results of a sweep (jobs/sweep.py) or of any folder of runs: one record per run with
its parameters (from the run's resolved config.toml, else its input.toml) and the means over
one stroke of its forces.h5 -- the tenth (9 <= t/T <= 10, the paper's), or the last complete
one where the run has fewer."""

import json
import math
import pathlib
import sys
import tomllib

import numpy as np

from . import coefficients

PAPER_STROKE = 10
BEST_FLAPPING = (90.0, 45.0, 90.0)  # (alpha_m, theta_m, gamma), paper section 6.1
BEST_REVOLVING = 45.0  # alpha_r, section 6.2
# (key in a record, section, key in the input, default)
PARAMETERS = (("model", "case", "model", ""), ("Re", "flow", "Re", math.nan),
              ("alpha_r_deg", "revolving", "alpha_deg", math.nan),
              ("alpha_m_deg", "flapping", "alpha_m_deg", math.nan),
              ("theta_m_deg", "flapping", "theta_m_deg", math.nan),
              ("gamma_deg", "flapping", "gamma_deg", math.nan),
              ("height_L", "grid", "height_L", 6.0), ("L_cells", "grid", "L_cells", math.nan),
              ("periods", "time", "periods", math.nan),
              ("free", "body", "free", False), ("N_M", "body", "N_M", math.nan),
              ("Fr", "body", "Fr", math.nan))


def run_dirs(sweep_dir):
    """The run folders of a sweep folder, in manifest order; without a manifest, every
    sub-folder holding a forces.h5."""
    sweep_dir = pathlib.Path(sweep_dir)
    manifest = sweep_dir / "manifest.json"
    if manifest.is_file():
        return [sweep_dir / p["dir"] for p in json.loads(manifest.read_text())["points"]]
    return sorted(p.parent for p in sweep_dir.glob("*/forces.h5"))


def run_parameters(run_dir):
    """The parameters of PARAMETERS from config.toml (every key resolved) or input.toml;
    `free` (body.free, free flight) stays a bool, strings stay str, the rest are floats."""
    for name in ("config.toml", "input.toml"):
        path = pathlib.Path(run_dir) / name
        if path.is_file():
            with open(path, "rb") as f:
                config = tomllib.load(f)
            break
    else:
        config = {}
    out = {}
    for key, section, name, default in PARAMETERS:
        value = config.get(section, {}).get(name, default)
        out[key] = value if isinstance(value, (str, bool)) else float(value)
    other = {"revolving": ("alpha_m_deg", "theta_m_deg", "gamma_deg"),
             "flapping": ("alpha_r_deg",)}.get(out["model"], ())
    for key in other:  # the resolved config holds both models' sections
        out[key] = math.nan
    return out


def stroke_means(data, stroke=PAPER_STROKE):
    """The coefficients.period_means row of period `stroke`, else of the last complete period
    before it; None without a complete period."""
    rows = [r for r in coefficients.period_means(data) if r["period"] <= stroke]
    if not rows:
        return None
    exact = [r for r in rows if r["period"] == stroke]
    return exact[0] if exact else rows[-1]


def net_force_mN(cl, ct, re, constants):
    """Eq. (14): F_net = rho U^2 L^2 sqrt(C_L^2 + C_T^2) in mN, for the run's
    coefficients.physical_constants (air and L = 18.1 mm)."""
    u = re * constants["nu"] / constants["L"]
    return 1e3 * constants["rho"] * u * u * constants["L"] ** 2 * math.hypot(cl, ct)


def progress(items, desc, unit):
    """A tqdm progress bar (counts, rate, ETA) over `items` on a terminal; the items alone where
    tqdm (Debian's python3-tqdm) is missing or stderr is not a terminal."""
    try:
        from tqdm import tqdm
    except ImportError:
        return items
    return tqdm(items, desc=desc, unit=unit, disable=None)


def load_records(sweep_dirs, stroke=PAPER_STROKE):
    """One dict per run with a complete period: "dir", the parameters, "period" (the stroke
    used), CL, CP, CT, CPL, F_L_mN, P_mW, PL_N_per_W, F_net_mN, and "data" (its forces)."""
    records = []
    dirs = [run_dir for sweep_dir in sweep_dirs for run_dir in run_dirs(sweep_dir)]
    for run_dir in progress(dirs, "reading runs", "run"):
        forces = run_dir / "forces.h5"
        if not forces.is_file():
            continue
        summary = run_dir / "summary.json"
        if summary.is_file() and json.loads(summary.read_text()).get("diverged"):
            print(f"figures: skipping {run_dir.name}: the run diverged", file=sys.stderr)
            continue
        try:
            data = coefficients.load_forces(forces)
        except OSError as err:  # a run still writing it holds HDF5's file lock
            print(f"figures: skipping {run_dir.name}: {forces} cannot be read now ({err})",
                  file=sys.stderr)
            continue
        row = stroke_means(data, stroke)
        if row is None:
            continue
        rec = {"dir": str(run_dir), "name": run_dir.name, **run_parameters(run_dir)}
        if not math.isfinite(rec["Re"]):
            rec["Re"] = data["attrs"].get("Re", math.nan)
        rec.update({k: row[k] for k in coefficients.COLUMNS})
        rec["constants"] = coefficients.physical_constants(data["attrs"], str(forces))
        rec["F_net_mN"] = net_force_mN(row["CL"], row["CT"], rec["Re"], rec["constants"])
        rec["data"] = data
        records.append(rec)
    return records


def stroke_note(records, stroke=PAPER_STROKE, what="means"):
    """What the plotted values cover, for the figure: the paper's tenth stroke, or the
    periods used where runs have fewer."""
    used = sorted({r["period"] for r in records})
    if used == [stroke]:
        return f"{what} over stroke {stroke}, {stroke - 1} \u2264 t/T \u2264 {stroke}"
    parts = ", ".join(f"{k - 1} \u2264 t/T \u2264 {k}" for k in used)
    return (f"{what} over the last complete period ({parts}); "
            f"the paper's are over {stroke - 1} \u2264 t/T \u2264 {stroke}")


def close(a, b, tol=1e-6):
    return math.isfinite(a) and abs(a - b) <= tol * max(1.0, abs(b))


def series(records, x, where=None, group="Re"):
    """{group value: (x values, records)} sorted by x, for the records that pass `where`."""
    out = {}
    for r in records:
        if where is None or where(r):
            out.setdefault(r[group], []).append(r)
    return {g: (np.array([r[x] for r in sorted(rs, key=lambda r: r[x])]),
                sorted(rs, key=lambda r: r[x])) for g, rs in sorted(out.items())}
