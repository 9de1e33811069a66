"""Terminal velocity of a freely falling sphere (case.model = "sphere") against the standard
drag curve, from a run's forces.h5 (body_y, body_vy) and its resolved input.

The terminal speed U_t is the mean settling speed over the last `--window` of the run; its
drift (the change from the window before) shows whether the sphere is still accelerating.
From it: Re_t = U_t D / nu and C_D = 4/3 (rho_p/rho_f - 1) g D / U_t^2 (weight less buoyancy
equals drag). The reference is the terminal speed at the run's Galileo number
Ga = sqrt((rho_p/rho_f - 1) g D^3) / nu on the standard drag curve of Clift, Grace & Weber
(1978, Table 5.2), that is the root of Ga^2 = 3/4 C_D(Re) Re^2; Schiller & Naumann (1933)
is printed beside it. With periodic sides the sphere drives a uniform return flow
U_t (pi D^2 / 4) / (W_x W_z) up through the box; the speed relative to it is printed too.
Exit status 1 when |U_t / U_ref - 1| exceeds --tolerance.

    /usr/bin/python3 -m postprocess.falling_sphere OUT/forces.h5 [--window 0.1] [--tolerance 0.05]
"""

import argparse
import math
import sys
import tomllib

import h5py
import numpy as np

from .inputs import HelpFormatter, require_h5, run


def standard_drag_curve(re):
    """Clift, Grace & Weber (1978), Table 5.2."""
    if re <= 20:
        return 24 / re * (1 + 0.1315 * re ** (0.82 - 0.05 * math.log10(re)))
    return 24 / re * (1 + 0.1935 * re**0.6305)


def schiller_naumann(re):
    return 24 / re * (1 + 0.15 * re**0.687)


def terminal_re(ga, drag):
    """Root of Ga^2 = 3/4 C_D(Re) Re^2 (the left side grows with Re) by bisection."""
    lo, hi = 1e-6, 1e5
    for _ in range(200):
        mid = math.sqrt(lo * hi)
        if 0.75 * drag(mid) * mid * mid < ga * ga:
            lo = mid
        else:
            hi = mid
    return math.sqrt(lo * hi)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=HelpFormatter)
    p.add_argument("forces", help="the run's forces.h5")
    p.add_argument("--window", type=float, default=0.1,
                   help="fraction of the run, at its end, that the terminal speed averages")
    p.add_argument("--tolerance", type=float, default=0.05,
                   help="allowed |U_t / U_ref - 1| against the standard drag curve")
    a = p.parse_args(argv)
    require_h5(a.forces, "forces.h5 of a falling sphere", datasets=("step", "body_y", "body_vy"))
    with h5py.File(a.forces, "r") as f:
        config = f.attrs["config"]
        config = config.decode() if isinstance(config, bytes) else str(config)
        tau = float(f.attrs["tau_fine"])
        step = f["step"][:]
        vy = f["body_vy"][:]
        y = f["body_y"][:]
    c = tomllib.loads(config)
    s = c["sphere"]
    d, ratio, g = s["diameter_cells"], s["density_ratio"], s["gravity_lattice"]
    nu = (tau - 0.5) / 3
    ga = math.sqrt((ratio - 1) * g * d**3) / nu
    n = len(step)
    w = max(1, int(round(a.window * n)))
    if 2 * w > n:
        print("falling_sphere.py: too few samples for two windows", file=sys.stderr)
        return 2
    speed = -vy
    u_t = float(np.mean(speed[-w:]))
    u_before = float(np.mean(speed[-2 * w:-w]))
    drift = u_t / u_before - 1
    # Still approaching: extrapolate the last three windows geometrically (an exponential
    # approach), which the run's end value is compared with too.
    u_limit = u_t
    if 3 * w <= n:
        u_first = float(np.mean(speed[-3 * w:-2 * w]))
        ratio_windows = (u_t - u_before) / (u_before - u_first) if u_before != u_first else 0
        if 0 < ratio_windows < 1:
            u_limit = u_t + (u_t - u_before) * ratio_windows / (1 - ratio_windows)
    re_t = u_t * d / nu
    cd = 4 / 3 * (ratio - 1) * g * d / u_t**2
    re_ref = terminal_re(ga, standard_drag_curve)
    u_ref = re_ref * nu / d
    re_sn = terminal_re(ga, schiller_naumann)
    box = s["box_D"]
    periodic = c["boundary"]["x"] == "periodic" and c["boundary"]["z"] == "periodic"
    back = math.pi / 4 / (box[0] * box[2]) if periodic else 0.0
    print(f"sphere D = {d:g} cells, rho_p/rho_f = {ratio:g}, Ga = {ga:.3f}, tau = {tau:.4f}, "
          f"box {box[0]:g} x {box[1]:g} x {box[2]:g} D")
    print(f"  terminal speed U_t = {u_t:.6f} (mean of steps {int(step[-w])}..{int(step[-1])}, "
          f"centre y = {y[-w] / d:.2f}..{y[-1] / d:.2f} D, drift from the window before "
          f"{100 * drift:+.2f} %)")
    print(f"  Re_t = {re_t:.3f}, C_D = {cd:.4f}; standard drag curve at Re_t "
          f"{standard_drag_curve(re_t):.4f} ({100 * (cd / standard_drag_curve(re_t) - 1):+.1f} %), "
          f"Schiller-Naumann {schiller_naumann(re_t):.4f} "
          f"({100 * (cd / schiller_naumann(re_t) - 1):+.1f} %)")
    print(f"  at this Ga the standard drag curve gives Re = {re_ref:.3f}, U = {u_ref:.6f}: "
          f"U_t {100 * (u_t / u_ref - 1):+.2f} %; Schiller-Naumann Re = {re_sn:.3f} "
          f"({100 * (re_t / re_sn - 1):+.2f} %)")
    print(f"  extrapolated from the last three windows: U = {u_limit:.6f}, "
          f"Re = {u_limit * d / nu:.3f}: {100 * (u_limit / u_ref - 1):+.2f} % against the curve")
    if back:
        print(f"  relative to the return flow ({100 * back:.2f} % of U_t): "
              f"{100 * (u_t * (1 + back) / u_ref - 1):+.2f} % against the curve")
    ok = abs(u_t / u_ref - 1) <= a.tolerance
    print(f"  {'PASS' if ok else 'FAIL'}: |U_t / U_ref - 1| = {abs(u_t / u_ref - 1):.4f}, "
          f"tolerance {a.tolerance:g}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(run(main))
