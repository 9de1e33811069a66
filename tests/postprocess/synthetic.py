"""Small synthetic winglbm output files, written with h5py in the layout of DESIGN.md
section 5, whose per-period means, velocities and Q isosurfaces are known in closed form."""

import math
import pathlib
import sys

import h5py
import numpy as np

POSTPROCESS = pathlib.Path(__file__).resolve().parents[2] / "postprocess"
sys.path.insert(0, str(POSTPROCESS))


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
