"""Free flight (body.free = true; paper section 6.3.3, figures 14 and 15): the per-stroke
values of a free-flight run from its summary.json, its lift history and body trajectory
from its forces.h5, and the revolving wing's lift at the same power estimated the paper's
way (C_L and C_P of a revolving run held fixed above its Re_r).

Dimensional values are for air and L = 18.1 mm (DESIGN.md section 1, the solver's
analysis/coefficients.hpp Dimensional): U = Re nu / L, F = C_L 1/2 rho U^2 2L^2,
P = C_P 1/2 rho U^3 2L^2, weight M G = N_M rho L^3 G.
"""

import json
import math
import pathlib

import numpy as np

from . import coefficients
from .sweep_results import BEST_REVOLVING, close, run_parameters

FLIGHT_KEYS = ("body_velocity_over_U_ref", "climb_over_L", "F_L_max_mN", "F_L_max_t_over_T",
               "weight_mN")
BODY_COLUMNS = ("body_x", "body_y", "body_z", "body_vx", "body_vy", "body_vz")


class InputError(ValueError):
    """A missing or foreign input: figures.py prints the message on one line, exit 2."""


def parse_strokes(text):
    """"K" or "K-M" (1 <= K <= M) as (K, M); for argparse's type=."""
    import argparse
    parts = str(text).split("-")
    try:
        first, last = (int(parts[0]), int(parts[-1])) if len(parts) in (1, 2) else (0, 0)
    except ValueError:
        first = last = 0
    if first < 1 or last < first:
        raise argparse.ArgumentTypeError(f"{text!r}: expected K or K-M with 1 <= K <= M")
    return first, last


def strokes_label(strokes):
    """[9, 10] -> "9-10", [10] -> "10"."""
    return f"{strokes[0]}" if len(strokes) == 1 else f"{strokes[0]}-{strokes[-1]}"


def strokes_span(strokes):
    """The t/T interval the strokes cover, as text."""
    return f"{strokes[0] - 1} \u2264 t/T \u2264 {strokes[-1]}"


def choose_strokes(available, wanted, where):
    """The strokes to average: `wanted` = (K, M) if every one of them is complete, else the
    last complete stroke when wanted is None. `available`: the complete strokes."""
    available = sorted(int(k) for k in available)
    if not available:
        raise InputError(f"{where}: no complete stroke yet")
    if wanted is None:
        return [available[-1]]
    strokes = list(range(wanted[0], wanted[1] + 1))
    missing = [k for k in strokes if k not in available]
    if missing:
        raise InputError(f"{where}: stroke {', '.join(map(str, missing))} not complete "
                         f"(complete strokes: {available[0]}..{available[-1]})")
    return strokes


def run_folders(path):
    """A run folder itself (it holds forces.h5 or summary.json), else the run folders of a
    sweep folder: its manifest's points, or every sub-folder with a summary.json or forces.h5."""
    path = pathlib.Path(path)
    if not path.is_dir():
        raise InputError(f"{path}: no such folder")
    if (path / "forces.h5").is_file() or (path / "summary.json").is_file():
        return [path]
    manifest = path / "manifest.json"
    if manifest.is_file():
        try:
            return [path / p["dir"] for p in json.loads(manifest.read_text())["points"]]
        except (ValueError, KeyError, TypeError) as err:
            raise InputError(f"{manifest}: not a sweep manifest ({err})") from None
    return sorted({p.parent for pattern in ("*/summary.json", "*/forces.h5")
                   for p in path.glob(pattern)})


def read_summary(run_dir):
    """summary.json as a dict, or None where the run has none."""
    path = pathlib.Path(run_dir) / "summary.json"
    if not path.is_file():
        return None
    try:
        return json.loads(path.read_text())
    except ValueError as err:
        raise InputError(f"{path}: not JSON ({err})") from None


def constants(summary, run_dir):
    """The run's coefficients.physical_constants from its summary.json, as InputError."""
    try:
        return coefficients.physical_constants(summary, str(pathlib.Path(run_dir) / "summary.json"))
    except ValueError as err:
        raise InputError(str(err)) from None


def derived_fr(re, constants):
    """Fr = U / sqrt(G L) with U = Re nu / L (body.Fr = 0: the solver derives it so), for the
    run's coefficients.physical_constants."""
    length = constants["L"]
    return re * constants["nu"] / length / math.sqrt(constants["G"] * length)


def _mean(values):
    return float(sum(values) / len(values))


def free_flight_record(run_dir, strokes=None):
    """One free-flight run as a record for figure 14, from its summary.json: the parameters
    (Re, N_M, Fr), `strokes` (the list averaged: the last complete one, or K..M asked for) and
    over them the means of CL, CP, CT, F_L_mN, P_mW with CPL, PL_N_per_W of those means, the
    largest F_L_max_mN (and its t/T), the climb over them (in L), the mean body velocity
    (over U_ref), weight_mN; `stopped` (null or why the run stopped early)."""
    run_dir = pathlib.Path(run_dir)
    params = run_parameters(run_dir)
    if not params["free"]:
        raise InputError(f"{run_dir}: not a free-flight run (body.free is not true in its "
                         "config.toml or input.toml)")
    summary = read_summary(run_dir)
    if summary is None:
        raise InputError(f"{run_dir}: no summary.json")
    periods = {int(p["period"]): p for p in summary.get("periods", [])}
    chosen = choose_strokes(periods, strokes, run_dir)
    rows = [periods[k] for k in chosen]
    lacking = [key for key in FLIGHT_KEYS if any(key not in r for r in rows)]
    if lacking:
        raise InputError(f"{run_dir / 'summary.json'}: stroke {chosen[-1]} has no "
                         f"{', '.join(lacking)} (not written by a free-flight run)")
    re = float(summary.get("Re", params["Re"]))
    rec = {"dir": str(run_dir), "name": run_dir.name, **params, "Re": re,
           "model": "free flight", "strokes": chosen, "period": strokes_label(chosen),
           "stopped": summary.get("stopped"), "U_ref": summary.get("U_ref", math.nan),
           "L_cells": summary.get("L_cells", params["L_cells"]),
           "constants": constants(summary, run_dir)}
    if not (params["Fr"] > 0):
        rec["Fr"] = derived_fr(re, rec["constants"])
    for key in ("CL", "CP", "CT", "F_L_mN", "P_mW"):
        rec[key] = _mean([float(r[key]) for r in rows])
    rec["CPL"] = rec["CL"] / rec["CP"] if rec["CP"] else math.nan
    rec["PL_N_per_W"] = rec["F_L_mN"] / rec["P_mW"] if rec["P_mW"] else math.nan
    top = max(rows, key=lambda r: float(r["F_L_max_mN"]))
    rec["F_L_max_mN"] = float(top["F_L_max_mN"])
    rec["F_L_max_t_over_T"] = float(top["F_L_max_t_over_T"])
    rec["climb_over_L"] = float(sum(float(r["climb_over_L"]) for r in rows))
    for a, axis in enumerate("xyz"):
        rec[f"V{axis}_over_U_ref"] = _mean([float(r["body_velocity_over_U_ref"][a]) for r in rows])
    rec["weight_mN"] = float(rows[-1]["weight_mN"])
    return rec


def free_flight_records(dirs, strokes=None, warn=print):
    """The free-flight runs among the run folders of `dirs` (other runs are left out; one
    that diverged, or has no complete stroke yet, is reported through `warn` and left out)."""
    records = []
    for d in dirs:
        for run_dir in run_folders(d):
            if not run_dir.is_dir() or not run_parameters(run_dir)["free"]:
                continue
            summary = read_summary(run_dir)
            if summary is not None and summary.get("diverged"):
                warn(f"figures: skipping {run_dir.name}: the run diverged")
                continue
            if summary is None or not summary.get("periods"):
                warn(f"figures: skipping {run_dir.name}: no complete stroke yet")
                continue
            records.append(free_flight_record(run_dir, strokes))
    return records


# ---- the revolving wing at the same power ----------------------------------------------
def revolving_at_power(power_w, cl_r, cp_r, constants):
    """The paper's estimate (section 6.3.3): a revolving wing keeping its C_L and C_P at a
    higher speed U_r. P = C_P 1/2 rho U_r^3 2L^2 gives U_r, then F_L = C_L 1/2 rho U_r^2 2L^2,
    for the revolving run's coefficients.physical_constants. Returns {"U_m_s", "Re", "F_L_N"}."""
    rho, length, nu = constants["rho"], constants["L"], constants["nu"]
    q_area = 0.5 * rho * 2 * length ** 2  # 1/2 rho 2L^2
    u = (power_w / (cp_r * q_area)) ** (1.0 / 3.0)
    return {"U_m_s": u, "Re": u * length / nu, "F_L_N": cl_r * q_area * u * u}


def revolving_source(path, stroke):
    """The revolving data behind the estimate, from summary.json: a revolving run folder
    (any alpha_r), or a sweep folder, whose revolving runs at alpha_r = 45 deg and H = 6L
    (the paper's best, figure 12's curve) give the one of highest Re_r. The period is
    `stroke` (the paper's tenth) or the last complete one before it. Returns {"name", "dir",
    "Re", "alpha_r_deg", "height_L", "period", "CL", "CP"}."""
    path = pathlib.Path(path)
    folders = run_folders(path)
    single = len(folders) == 1 and folders[0] == path
    found = []
    for run_dir in folders:
        params = run_parameters(run_dir)
        summary = read_summary(run_dir)
        if params["model"] != "revolving" and (summary or {}).get("model") != "revolving":
            continue
        if summary is None or summary.get("diverged"):
            continue
        if not single and not (close(params["alpha_r_deg"], BEST_REVOLVING)
                               and close(params["height_L"], 6.0)):
            continue
        periods = [p for p in summary.get("periods", []) if int(p["period"]) <= stroke]
        if not periods:
            continue
        exact = [p for p in periods if int(p["period"]) == stroke]
        p = exact[0] if exact else periods[-1]
        found.append({"name": run_dir.name, "dir": str(run_dir),
                      "Re": float(summary.get("Re", params["Re"])),
                      "alpha_r_deg": params["alpha_r_deg"], "height_L": params["height_L"],
                      "period": int(p["period"]), "CL": float(p["CL"]), "CP": float(p["CP"]),
                      "constants": constants(summary, run_dir)})
    if not found:
        what = "is not a revolving run with a complete period in its summary.json" if single \
            else ("holds no revolving run at alpha_r = 45 deg, H = 6L with a complete period "
                  "in its summary.json")
        raise InputError(f"--revolving {path} {what}")
    return max(found, key=lambda r: r["Re"])


# ---- one run's history --------------------------------------------------------------------
def flight_history(run_dir, strokes=None):
    """A free-flight run's forces.h5 for figure 15: {"t", "CL", "F_L_mN" (every row), "x_L",
    "y_L" (body centre minus its first position, in L), "in" (the rows of the chosen
    strokes, (K-1)T < t <= MT), "shown" (those and the row at t = (K-1)T, for the plot),
    "strokes", "F_L_mean_mN", "P_mW", "F_L_max_mN", "F_L_max_t_over_T", "climb_L" (y at MT
    minus y at (K-1)T), "Re", "attrs"}; the means over the strokes' rows as
    coefficients.period_means takes them."""
    run_dir = pathlib.Path(run_dir)
    forces = run_dir / "forces.h5"
    if not run_dir.is_dir():
        raise InputError(f"{run_dir}: no such folder")
    if not forces.is_file():
        raise InputError(f"{run_dir}: no forces.h5 (not a run folder)")
    try:
        data = coefficients.load_forces(forces)
    except (OSError, ValueError) as err:
        raise InputError(f"{forces}: cannot be read ({err})".replace("\n", " ")) from None
    missing = [c for c in BODY_COLUMNS if c not in data]
    if missing:
        raise InputError(f"{forces}: no {', '.join(missing)}: not a free-flight run "
                         "(body.free = true writes them)")
    attrs = data["attrs"]
    if "Re" not in attrs or "L_cells" not in attrs:
        raise InputError(f"{forces}: no Re or L_cells attribute")
    re, length_cells = attrs["Re"], attrs["L_cells"]
    complete = [r["period"] for r in coefficients.period_means(data)]
    chosen = choose_strokes(complete, strokes, forces)
    k_of_row = coefficients.period_index(data)
    sel = np.isin(k_of_row, chosen)
    air = coefficients.physical_constants(attrs, str(forces))
    u = re * air["nu"] / air["L"]
    force_scale = 0.5 * air["rho"] * u * u * 2 * air["L"] ** 2
    f_l = 1e3 * force_scale * data["CL"]
    rows = np.flatnonzero(sel)
    i_max = rows[np.argmax(f_l[sel])]
    t = data["t_over_T"]
    y_l = (data["body_y"] - data["body_y"][0]) / length_cells
    start = rows[0] - 1 if rows[0] > 0 else rows[0]  # the row at t = (K-1) T, if written
    shown = sel.copy()
    shown[start] = True
    return {"t": t, "CL": data["CL"], "F_L_mN": f_l, "in": sel, "shown": shown,
            "strokes": chosen, "climb_L": float(y_l[rows[-1]] - y_l[start]),
            "x_L": (data["body_x"] - data["body_x"][0]) / length_cells, "y_L": y_l,
            "F_L_mean_mN": float(np.mean(f_l[sel])),
            "P_mW": float(1e3 * force_scale * u * np.mean(data["CP"][sel])),
            "F_L_max_mN": float(f_l[i_max]), "F_L_max_t_over_T": float(t[i_max]),
            "Re": re, "attrs": attrs, "constants": air}
