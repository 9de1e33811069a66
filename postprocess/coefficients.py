"""Per-period aerodynamic performance from a run's forces.h5 (paper section 5, eqs. 9-12).

Reads the per-step series `step`, `t_over_T`, `Fx`, `Fy`, `Fz`, `P` and the coefficients
`CL`, `CT`, `CP` (recomputed from the forces with eqs. 10-11 where a file lacks them) and
prints, for every completed period k, the means over (k-1)T < t <= kT of C_L, C_P and C_T,
the power-loading coefficient C_PL = mean(C_L)/mean(C_P) (eq. 12) and the dimensional lift
(mN), power (mW) and power loading PL (N/W, eq. 9) for air and L = 18.1 mm (section 3.1), with
the constants the run wrote into its forces.h5 -- the numbers behind the paper's figures 4, 7,
10, 11 and 12.

    /usr/bin/python3 -m postprocess.coefficients OUT/forces.h5 [--csv table.csv]
"""

import argparse
import csv
import math
import sys

import h5py
import numpy as np

from .h5attrs import attr_float, attr_str
from .inputs import HelpFormatter, require_h5, run

# The physical constants of the dimensional values (air at 20 C, the wing side L, gravity;
# paper section 3.1): the solver writes them into every run's forces.h5 attributes and
# summary.json (analysis/coefficients.hpp, Dimensional); they are read from there.
CONSTANTS = {"rho": "air_rho", "nu": "air_nu", "L": "wing_L_m", "G": "gravity_G"}

SERIES = ("step", "t_over_T", "Fx", "Fy", "Fz", "P", "CL", "CT", "CP",
          "body_x", "body_y", "body_z", "body_vx", "body_vy", "body_vz")
SCALAR_ATTRS = ("Re", "U_ref", "L_cells", "period_steps", "tau_fine", "tau_coarse",
                *CONSTANTS.values())
COLUMNS = ("period", "CL", "CP", "CT", "CPL", "F_L_mN", "P_mW", "PL_N_per_W")


def physical_constants(source, where="the run"):
    """{"rho" (kg/m^3), "nu" (m^2/s), "L" (m), "G" (m/s^2)} from a run's forces.h5 attributes
    (load_forces' "attrs") or its summary.json (a dict). Raises ValueError naming `where` when
    they are missing (files written before winglbm wrote them)."""
    missing = [key for key in CONSTANTS.values() if key not in source]
    if missing:
        raise ValueError(f"{where}: no {', '.join(missing)} (a run of an older winglbm: give the "
                         "constants, e.g. --rho --nu --length-mm)")
    return {name: float(source[key]) for name, key in CONSTANTS.items()}


def load_forces(path):
    """The series of a forces.h5 as float64 numpy arrays, keyed by dataset name, with the
    file's attributes under "attrs" (floats, and str for `case` and `model`). CL, CT and CP
    are computed from Fx, Fy and P (eqs. 10-11, rho = 1) when the file does not hold them."""
    data = {}
    with h5py.File(path, "r") as f:
        for name in SERIES:
            if name in f:
                data[name] = np.asarray(f[name][...], dtype=np.float64).reshape(-1)
        attrs = {name: attr_float(f.attrs, name) for name in SCALAR_ATTRS if name in f.attrs}
        for name in ("case", "model"):
            if name in f.attrs:
                attrs[name] = attr_str(f.attrs, name)
    data["attrs"] = attrs
    if "t_over_T" not in data and "step" in data and "period_steps" in attrs:
        data["t_over_T"] = data["step"] / attrs["period_steps"]
    if "t_over_T" not in data:
        raise ValueError(f"{path}: neither t_over_T nor step with period_steps")
    _fill_coefficients(data, path)
    return data


def _fill_coefficients(data, path):
    attrs = data["attrs"]
    missing = [c for c in ("CL", "CT", "CP") if c not in data]
    if not missing:
        return
    if "U_ref" not in attrs or "L_cells" not in attrs:
        raise ValueError(f"{path}: no {', '.join(missing)} and no U_ref, L_cells to compute them")
    u, length = attrs["U_ref"], attrs["L_cells"]
    force_scale = 0.5 * u * u * 2 * length * length  # 0.5 rho U^2 (2 L^2), rho = 1
    # C_T = F.e_x / (...): F is the force on the model (eq. A.20), x forward (eq. 14, fig. 13)
    sources = {"CL": ("Fy", 1.0 / force_scale), "CT": ("Fx", 1.0 / force_scale),
               "CP": ("P", 1.0 / (force_scale * u))}
    for name in missing:
        source, factor = sources[name]
        if source not in data:
            raise ValueError(f"{path}: neither {name} nor {source}")
        data[name] = factor * data[source]


def period_index(data):
    """The period k each row belongs to, (k-1)T < t <= kT; from the integer steps when the
    file has them (exact), else from t_over_T."""
    period_steps = data["attrs"].get("period_steps")
    if "step" in data and period_steps:
        steps = np.rint(data["step"]).astype(np.int64)
        n = int(round(period_steps))
        return -((-steps) // n)  # ceil(step / n) in integers
    return np.ceil(data["t_over_T"] - 1e-9).astype(np.int64)


def _row_stride(data):
    """Steps between rows (forces_every_steps), in units of t/T."""
    t = data["t_over_T"]
    d = np.diff(t)
    d = d[d > 0]
    return float(np.min(d)) if d.size else 0.0


def period_means(data, rho=None, nu=None, length_m=None):
    """One dict per completed period k >= 1 with the keys of COLUMNS and `samples`: the means
    of C_L, C_P, C_T over the rows with (k-1)T < t <= kT, C_PL = mean(C_L)/mean(C_P), and the
    dimensional F_L (mN), P (mW), PL = F_L/P (N/W) for fluid density `rho` (kg/m^3), viscosity
    `nu` (m^2/s) and wing side `length_m` (m), U = Re nu / L, each by default the run's own
    (physical_constants of its attributes). A period is completed when the
    rows reach t = kT and start no later than one row after (k-1)T; a partial first or last
    period (a restart in mid-period, a run still going) is left out. Without the Re attribute,
    or without the constants in the file and in the arguments, the dimensional entries are
    NaN."""
    attrs = data["attrs"]
    given = {"rho": rho, "nu": nu, "L": length_m}
    if any(v is None for v in given.values()):
        try:
            given = {k: v if v is not None else physical_constants(attrs)[k]
                     for k, v in given.items()}
        except ValueError:
            given = {k: v if v is not None else math.nan for k, v in given.items()}
    rho, nu, length_m = given["rho"], given["nu"], given["L"]
    k_of_row = period_index(data)
    t = data["t_over_T"]
    stride = _row_stride(data)
    re = data["attrs"].get("Re")
    u_dim = re * nu / length_m if re else math.nan
    force_scale = 0.5 * rho * u_dim ** 2 * 2 * length_m ** 2  # N per unit C_L
    rows = []
    for k in np.unique(k_of_row):
        if k < 1:
            continue
        sel = k_of_row == k
        t_k = t[sel]
        if abs(t_k.max() - k) > 1e-9 or t_k.min() > (k - 1) + stride + 1e-9:
            continue
        cl, cp, ct = (float(np.mean(data[c][sel])) for c in ("CL", "CP", "CT"))
        lift_n = cl * force_scale
        power_w = cp * force_scale * u_dim
        rows.append({
            "period": int(k), "CL": cl, "CP": cp, "CT": ct,
            "CPL": cl / cp if cp != 0 else math.nan,
            "F_L_mN": 1e3 * lift_n, "P_mW": 1e3 * power_w,
            "PL_N_per_W": lift_n / power_w if power_w != 0 else math.nan,
            "samples": int(np.count_nonzero(sel)),
        })
    return rows


def format_table(rows):
    """The per-period table as text, one line per period."""
    head = f"{'period':>6} {'CL':>12} {'CP':>12} {'CT':>12} {'CPL':>12} " \
           f"{'F_L_mN':>12} {'P_mW':>12} {'PL_N_per_W':>12}"
    lines = [head]
    for r in rows:
        lines.append(f"{r['period']:>6d} " + " ".join(f"{r[c]:>12.6g}" for c in COLUMNS[1:]))
    return "\n".join(lines)


def write_csv(rows, path):
    """The per-period table as CSV with the header of COLUMNS, values at full precision."""
    with open(path, "w", newline="") as out:
        w = csv.writer(out)
        w.writerow(COLUMNS)
        for r in rows:
            w.writerow([r["period"]] + [repr(r[c]) for c in COLUMNS[1:]])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=HelpFormatter)
    parser.add_argument("forces", help="forces.h5 written by winglbm run")
    parser.add_argument("--csv", help="also write the table to this CSV file (default: none)")
    parser.add_argument("--rho", type=float,
                        help="fluid density, kg/m^3 (default: the run's, attribute air_rho)")
    parser.add_argument("--nu", type=float,
                        help="kinematic viscosity, m^2/s (default: the run's, air_nu)")
    parser.add_argument("--length-mm", type=float,
                        help="wing side L in mm (default: the run's, wing_L_m)")
    args = parser.parse_args(argv)
    require_h5(args.forces, "forces file (forces.h5)", any_of=("t_over_T", "step"))
    data = load_forces(args.forces)
    if data["t_over_T"].size == 0:
        print(f"{args.forces}: no rows yet", file=sys.stderr)
        return 1
    a = data["attrs"]
    length_m = args.length_mm * 1e-3 if args.length_mm is not None else None
    rows = period_means(data, args.rho, args.nu, length_m)
    label = " ".join(f"{k}={a[k]}" for k in ("case", "model") if k in a)
    print(f"# {args.forces}: {label} Re={a.get('Re', float('nan')):g} "
          f"U_ref={a.get('U_ref', float('nan')):g} L_cells={a.get('L_cells', float('nan')):g} "
          f"rows={data['t_over_T'].size} t/T={data['t_over_T'][0]:g}..{data['t_over_T'][-1]:g}")
    print(format_table(rows))
    if not rows:
        print("# no completed period", file=sys.stderr)
    if args.csv:
        write_csv(rows, args.csv)
    return 0


if __name__ == "__main__":
    sys.exit(run(main))
