"""Small synthetic winglbm output files, written with h5py in the layout of DESIGN.md
section 5, whose per-period means, velocities and Q isosurfaces are known in closed form."""

import json
import math
import pathlib
import sys

import h5py
import numpy as np


# The physical constants a run writes into its forces.h5 and summary.json (air at 20 C, the
# wing side, gravity: DESIGN.md section 1; tests/postprocess/test_round_trip.py checks that the
# solver writes these numbers).
AIR = dict(rho=1.205, nu=1.512e-5, L=18.1e-3, G=9.80665)
AIR_KEYS = {"air_rho": AIR["rho"], "air_nu": AIR["nu"], "wing_L_m": AIR["L"],
            "gravity_G": AIR["G"]}


def script(name):
    """The command line that runs postprocess/<name>.py as a module of the package (the
    repository root is on PYTHONPATH: tests/postprocess/CMakeLists.txt sets it)."""
    return [sys.executable, "-m", f"postprocess.{name}"]


# ---- forces.h5 --------------------------------------------------------------------------
# C_L = a + b sin(2 pi t/T) + e t/T, C_P = p + q cos(2 pi t/T) + g t/T,
# C_T = c + d sin(4 pi t/T), sampled every step: over the N rows of period k the sine and
# cosine sum to zero and the mean of t/T is (k - 1) + (N + 1)/(2N).
FORCES = dict(Re=200.0, U_ref=0.05, L_cells=20.0, period_steps=100, tau_fine=0.515,
              tau_coarse=0.5075, a=1.2, b=0.8, e=0.05, p=2.5, q=0.6, g=-0.1, c=0.3, d=0.2)


def forces_signals(t):
    f = FORCES
    cl = f["a"] + f["b"] * np.sin(2 * np.pi * t) + f["e"] * t
    cp = f["p"] + f["q"] * np.cos(2 * np.pi * t) + f["g"] * t
    ct = f["c"] + f["d"] * np.sin(4 * np.pi * t)
    return cl, cp, ct


def expected_period_means(k):
    """Closed-form means over (k-1)T < t <= kT of the signals above (every-step sampling)."""
    f = FORCES
    n = f["period_steps"]
    mean_t = (k - 1) + (n + 1) / (2 * n)
    return (f["a"] + f["e"] * mean_t, f["p"] + f["g"] * mean_t, f["c"])


def write_forces(path, last_step=350, with_coefficients=True, with_steps=True, first_step=0):
    """Rows for steps first_step..last_step (a step-0 row belongs to no period; 350 leaves a
    partial fourth period)."""
    f = FORCES
    step = np.arange(first_step, last_step + 1, dtype=np.float64)
    t = step / f["period_steps"]
    cl, cp, ct = forces_signals(t)
    force_scale = 0.5 * f["U_ref"] ** 2 * 2 * f["L_cells"] ** 2
    columns = {"t_over_T": t, "Fx": ct * force_scale, "Fy": cl * force_scale,
               "Fz": np.zeros_like(t), "P": cp * force_scale * f["U_ref"]}
    if with_steps:
        columns["step"] = step
    if with_coefficients:
        columns.update(CL=cl, CT=ct, CP=cp)
    with h5py.File(path, "w") as h:
        for name, values in columns.items():
            h.create_dataset(name, data=values, maxshape=(None,), chunks=True)
        for name in ("Re", "U_ref", "L_cells", "period_steps", "tau_fine", "tau_coarse"):
            h.attrs[name] = np.float64(f[name])
        for name, v in AIR_KEYS.items():
            h.attrs[name] = np.float64(v)
        h.attrs["case"] = np.bytes_("synthetic_revolving")
        h.attrs["model"] = np.bytes_("revolving")


# ---- fields_<step>.h5 --------------------------------------------------------------------
# Domain of 64 fine cells: coarse nodes 32^3 at spacing 2 from 1 (centre 32); fine block of
# 24^3 nodes at spacing 1 from 20.5 (centre 32). A Lamb-Oseen vortex tube along y through the
# centre: u_theta = G/(2 pi r) (1 - exp(-r^2/rc^2)), whose Q (eq. 13; for a planar swirl
# Q = 2 det(grad u) = 2 (u_theta/r) du_theta/dr) is known in closed form.
FIELDS = dict(U_ref=0.05, L_cells=8.0, step=6000.0, t_over_T=1.0, rc=6.0,
              coarse=dict(origin=(1.0, 1.0, 1.0), spacing=2.0, n=32),
              fine=dict(origin=(20.5, 20.5, 20.5), spacing=1.0, n=24), centre=(32.0, 32.0))
Q_CONVENTION = "Q = -(du_i/dx_j)(du_j/dx_i) (paper eq. 13)"


def q_unit():
    return (FIELDS["U_ref"] / FIELDS["L_cells"]) ** 2


def vortex_omega0():
    """Core rotation rate: Q(0) = 2 omega0^2 = 40 (U_ref/L)^2, so the paper's level 15 lies
    inside the core."""
    return math.sqrt(20.0 * q_unit())


def vortex_u_theta(r):
    rc, w0 = FIELDS["rc"], vortex_omega0()
    r = np.asarray(r, dtype=np.float64)
    safe = np.where(r > 0, r, 1.0)
    return np.where(r > 0, w0 * rc * rc / safe * (1 - np.exp(-safe ** 2 / rc ** 2)), 0.0)


def vortex_q(r):
    """Q(r) = 2 (u_theta / r) u_theta'(r), with its limit 2 omega0^2 on the axis."""
    rc, w0 = FIELDS["rc"], vortex_omega0()
    r = np.asarray(r, dtype=np.float64)
    s = np.where(r > 0, r, 1.0) ** 2 / rc ** 2
    over_r = w0 * np.where(r > 0, (1 - np.exp(-s)) / s, 1.0)  # u_theta / r
    du_dr = w0 * np.where(r > 0, 2 * np.exp(-s) - (1 - np.exp(-s)) / s, 1.0)
    return 2 * over_r * du_dr


def vortex_radius(level):
    """r* with Q(r*) = level (U_ref/L)^2, by bisection (Q decreases on 0 < r < 2 rc)."""
    target = level * q_unit()
    lo, hi = 0.0, 2 * FIELDS["rc"]
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if vortex_q(mid) > target:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def linear_u(x, y, z):
    """A linear velocity field, reproduced exactly by (bi)linear interpolation."""
    return np.stack([0.01 + 1e-4 * x - 2e-4 * y + 3e-4 * z,
                     -0.02 + 2e-4 * x + 1e-4 * y - 1e-4 * z,
                     0.005 - 1e-4 * x + 3e-4 * y + 2e-4 * z], axis=-1)


def level_nodes(spec):
    """Node positions X, Y, Z as (nz, ny, nx) arrays."""
    n, h = spec["n"], spec["spacing"]
    ox, oy, oz = spec["origin"]
    z, y, x = np.meshgrid(oz + h * np.arange(n), oy + h * np.arange(n), ox + h * np.arange(n),
                          indexing="ij")
    return x, y, z


def wing_points():
    """Two flat square wings of side L revolving about the y axis through the centre
    (radial span 0..L along +-x, chord along z, pitched 45 deg) and a rod along y."""
    length = FIELDS["L_cells"]
    cx = cz = FIELDS["centre"][0]
    cy = 32.0
    n = int(length)
    pts, part = [], []
    s = (np.arange(n) + 0.5) / n
    for k, sign in enumerate((1.0, -1.0)):
        for eta in s * length:
            for xi in (s - 0.5) * length:
                pts.append((cx + sign * eta, cy + sign * xi * math.sin(math.pi / 4),
                            cz + xi * math.cos(math.pi / 4)))
                part.append(k)
    for y in np.arange(-length / 2, length / 2 + 0.5):
        pts.append((cx, cy + y, cz))
        part.append(2)
    return np.array(pts), np.array(part, dtype=np.int32)


def write_fields(path, kind="vortex", fine=True, points=True, fine_marker=0.0,
                 fine_origin=None):
    """kind "vortex": the Lamb-Oseen tube with analytic Q; kind "linear": linear_u with
    Q = 0. `fine_marker` is added to the fine level's u_z so a test can tell the levels
    apart; `fine_origin` moves the fine block."""
    f = FIELDS
    with h5py.File(path, "w") as h:
        for name in ("step", "t_over_T", "U_ref", "L_cells"):
            h.attrs[name] = np.float64(f[name])
        for level in ("coarse", "fine") if fine else ("coarse",):
            spec = dict(f[level])
            if level == "fine" and fine_origin is not None:
                spec["origin"] = tuple(fine_origin)
            x, y, z = level_nodes(spec)
            if kind == "vortex":
                dx, dz = x - f["centre"][0], z - f["centre"][1]
                r = np.hypot(dx, dz)
                ut = vortex_u_theta(r)
                safe = np.where(r > 0, r, 1.0)
                # counter-clockwise seen from +y: u = u_theta e_theta in the z-x plane
                u = np.stack([ut * dz / safe, np.zeros_like(r), -ut * dx / safe], axis=-1)
                q = vortex_q(r)
            else:
                u = linear_u(x, y, z)
                q = np.zeros_like(x)
            if level == "fine":
                u[..., 2] += fine_marker
            g = h.create_group(level)
            g.create_dataset("u", data=u.astype(np.float32))
            g.create_dataset("p", data=(1 / 3 + 0 * x).astype(np.float32))
            g.create_dataset("Q", data=q.astype(np.float32))
            g.attrs["origin"] = np.array(spec["origin"], dtype=np.float64)
            g.attrs["spacing"] = np.full(3, spec["spacing"], dtype=np.float64)
            g.attrs["Q_convention"] = np.bytes_(Q_CONVENTION)
        if points:
            pts, part = wing_points()
            h.create_dataset("points", data=pts)
            h.create_dataset("points_part", data=part)


def assert_png(testcase, path, min_bytes=5000):
    """`path` is a PNG image of at least min_bytes."""
    path = pathlib.Path(path)
    testcase.assertTrue(path.is_file(), f"{path} missing")
    testcase.assertGreater(path.stat().st_size, min_bytes)
    with open(path, "rb") as f:
        testcase.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")


# ---- a free-flight run folder (body.free = true) -----------------------------------------
# forces.h5 with the free-flight columns, config.toml and the summary.json the solver writes
# (src/app/run.cpp). Signals, sampled every step, N steps per period:
#   C_L = A + B sin(2 pi t/T) + S sin(4 pi t/T) + E t/T,  C_P = P0 + Q cos(2 pi t/T) + G t/T,
#   C_T = C0 + D sin(2 pi t/T),
#   body y = y0 + L (c t/T + h sin(2 pi t/T)), x = x0 + L w t/T, z = z0 (fine cells),
# so over the N rows of stroke k the means are A + E m_k, P0 + G m_k, C0 with
# m_k = (k - 1) + (N + 1)/(2N), the climb is c L and the mean velocity (w L / N, c L / N, 0).
FREE = dict(A=0.62, B=1.1, S=0.9, E=0.004, P0=0.95, Q=0.5, G=0.002, C0=0.05, D=0.3,
            c=0.4, h=0.05, w=0.7, x0=180.0, y0=60.0, z0=180.0)


def free_flight_signals(c, t):
    """C_L, C_P, C_T and the body centre (x, y, z) in units of L relative to (x0, y0, z0)."""
    cl = c["A"] + c["B"] * np.sin(2 * np.pi * t) + c["S"] * np.sin(4 * np.pi * t) + c["E"] * t
    cp = c["P0"] + c["Q"] * np.cos(2 * np.pi * t) + c["G"] * t
    ct = c["C0"] + c["D"] * np.sin(2 * np.pi * t)
    return cl, cp, ct, c["w"] * t, c["c"] * t + c["h"] * np.sin(2 * np.pi * t)


def dimensional_scale(re):
    """(N per unit C_L, W per unit C_P) for air and L = 18.1 mm: 1/2 rho U^2 2L^2 and
    1/2 rho U^3 2L^2 with U = Re nu / L."""
    u = re * AIR["nu"] / AIR["L"]
    q = AIR["rho"] * u * u * AIR["L"] ** 2
    return q, q * u


def write_free_flight_run(run_dir, re, n_m, periods, c=None, n=20, l_cells=10.0, u_ref=0.05,
                          stopped=None, flight_fields=True, config=True):
    """A free-flight run folder with `periods` complete strokes of `n` steps. The summary's
    per-stroke values are computed from the rows as the solver does; `stopped` goes into
    summary.json; flight_fields=False leaves the free-flight entries out of it (a foreign
    summary); config=False writes no config.toml."""
    c = {**FREE, **(c or {})}
    run_dir = pathlib.Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    step = np.arange(0, periods * n + 1, dtype=np.float64)
    t = step / n
    cl, cp, ct, x_l, y_l = free_flight_signals(c, t)
    scale = 0.5 * u_ref ** 2 * 2 * l_cells ** 2  # lattice force per unit C_L (rho = 1)
    vx = np.full_like(t, c["w"] * l_cells / n)
    vy = l_cells * (c["c"] + 2 * np.pi * c["h"] * np.cos(2 * np.pi * t)) / n
    columns = dict(step=step, t_over_T=t, Fx=-ct * scale, Fy=cl * scale, Fz=0 * t,
                   P=cp * scale * u_ref, CL=cl, CT=ct, CP=cp, rms_slip=0 * t,
                   P_rel=0.8 * cp * scale * u_ref, body_x=c["x0"] + l_cells * x_l,
                   body_y=c["y0"] + l_cells * y_l, body_z=np.full_like(t, c["z0"]),
                   body_vx=vx, body_vy=vy, body_vz=0 * t)
    with h5py.File(run_dir / "forces.h5", "w") as h:
        for name, v in columns.items():
            h.create_dataset(name, data=v, maxshape=(None,))
        for name, v in dict(Re=re, U_ref=u_ref, L_cells=l_cells, period_steps=float(n),
                            tau_fine=0.51, tau_coarse=0.505, **AIR_KEYS).items():
            h.attrs[name] = np.float64(v)
    if config:
        (run_dir / "config.toml").write_text(
            f'[case]\nname = "{run_dir.name}"\nmodel = "flapping"\n[flow]\nRe = {float(re)}\n'
            f"[grid]\nL_cells = {int(l_cells)}\nheight_L = 6.0\n[time]\nperiod_steps = {n}\n"
            f"periods = 10.0\n[revolving]\nalpha_deg = 45.0\n[flapping]\nalpha_m_deg = 90.0\n"
            "theta_m_deg = 45.0\ngamma_deg = 90.0\n"
            f"[body]\nfree = true\nN_M = {n_m}\ngravity = true\nFr = 0.0\n"
            "release_periods = 0.0\n")
    q, qu = dimensional_scale(re)
    weight = 1e3 * n_m * AIR["rho"] * AIR["L"] ** 3 * AIR["G"]
    rows = []
    for k in range(1, periods + 1):
        sel = (step > (k - 1) * n) & (step <= k * n)
        m = {key: float(np.mean(columns[key][sel])) for key in ("CL", "CP", "CT")}
        row = {"period": k, **m, "CPL": m["CL"] / m["CP"], "F_L_mN": 1e3 * m["CL"] * q,
               "P_mW": 1e3 * m["CP"] * qu, "PL_N_per_W": m["CL"] * q / (m["CP"] * qu)}
        if flight_fields:
            i = np.flatnonzero(sel)[np.argmax(columns["Fy"][sel])]
            row.update({"body_velocity_over_U_ref": [float(np.mean(columns[v][sel])) / u_ref
                                                     for v in ("body_vx", "body_vy", "body_vz")],
                        "climb_over_L": float(y_l[k * n] - y_l[(k - 1) * n]),
                        "F_L_max_mN": 1e3 * float(cl[i]) * q, "F_L_max_t_over_T": float(t[i]),
                        "weight_mN": weight})
        rows.append(row)
    summary = {"case": run_dir.name, "model": "flapping", "Re": float(re), "U_ref": u_ref,
               "L_cells": l_cells, "period_steps": n, "steps": periods * n,
               "t_over_T": float(periods), "interrupted": False, "diverged": False,
               "stopped": stopped, **AIR_KEYS, "periods": rows}
    (run_dir / "summary.json").write_text(json.dumps(summary, indent=1))


def write_revolving_summary(run_dir, re, periods, alpha=45.0, height=6.0):
    """A revolving run folder holding only config.toml and a summary.json whose `periods` are
    the given {period: (CL, CP)} (hand-picked coefficients)."""
    run_dir = pathlib.Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    (run_dir / "config.toml").write_text(
        f'[case]\nname = "{run_dir.name}"\nmodel = "revolving"\n[flow]\nRe = {float(re)}\n'
        f"[grid]\nL_cells = 10\nheight_L = {float(height)}\n[revolving]\nalpha_deg = "
        f"{float(alpha)}\n[body]\nfree = false\n")
    rows = [{"period": k, "CL": cl, "CP": cp, "CT": 0.0, "CPL": cl / cp}
            for k, (cl, cp) in sorted(periods.items())]
    (run_dir / "summary.json").write_text(json.dumps(
        {"case": run_dir.name, "model": "revolving", "Re": float(re), "diverged": False,
         "stopped": None, **AIR_KEYS, "periods": rows}))
