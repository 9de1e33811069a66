"""Per-period aerodynamic performance from a run's forces.h5 (paper section 5, eqs. 9-12).

Reads the per-step series `step`, `t_over_T`, `Fx`, `Fy`, `Fz`, `P` and the coefficients
`CL`, `CT`, `CP` (recomputed from the forces with eqs. 10-11 where a file lacks them) and
prints, for every completed period k, the means over (k-1)T < t <= kT of C_L, C_P and C_T,
the power-loading coefficient C_PL = mean(C_L)/mean(C_P) (eq. 12) and the dimensional lift
(mN), power (mW) and power loading PL (N/W, eq. 9) for air and L = 18.1 mm (section 3.1) --
the numbers behind the paper's figures 4, 7, 10, 11 and 12.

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

# Air at 20 C and the wing side of a small butterfly (paper section 3.1, DESIGN.md section 1).
AIR_RHO = 1.205  # kg/m^3
AIR_NU = 1.512e-5  # m^2/s
WING_L_M = 18.1e-3  # m

SERIES = ("step", "t_over_T", "Fx", "Fy", "Fz", "P", "CL", "CT", "CP",
          "body_x", "body_y", "body_z", "body_vx", "body_vy", "body_vz")
SCALAR_ATTRS = ("Re", "U_ref", "L_cells", "period_steps", "tau_fine", "tau_coarse")
COLUMNS = ("period", "CL", "CP", "CT", "CPL", "F_L_mN", "P_mW", "PL_N_per_W")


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


def period_means(data, rho=AIR_RHO, nu=AIR_NU, length_m=WING_L_M):
    """One dict per completed period k >= 1 with the keys of COLUMNS and `samples`: the means
    of C_L, C_P, C_T over the rows with (k-1)T < t <= kT, C_PL = mean(C_L)/mean(C_P), and the
    dimensional F_L (mN), P (mW), PL = F_L/P (N/W) for fluid density `rho` (kg/m^3), viscosity
    `nu` (m^2/s) and wing side `length_m` (m), U = Re nu / L. A period is completed when the
    rows reach t = kT and start no later than one row after (k-1)T; a partial first or last
    period (a restart in mid-period, a run still going) is left out. Without the Re attribute
    the dimensional entries are NaN."""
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
    parser.add_argument("--rho", type=float, default=AIR_RHO, help="fluid density, kg/m^3")
    parser.add_argument("--nu", type=float, default=AIR_NU, help="kinematic viscosity, m^2/s")
    parser.add_argument("--length-mm", type=float, default=WING_L_M * 1e3,
                        help="wing side L in mm")
    args = parser.parse_args(argv)
    require_h5(args.forces, "forces file (forces.h5)", any_of=("t_over_T", "step"))
    data = load_forces(args.forces)
    if data["t_over_T"].size == 0:
        print(f"{args.forces}: no rows yet", file=sys.stderr)
        return 1
    a = data["attrs"]
    rows = period_means(data, args.rho, args.nu, args.length_mm * 1e-3)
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
