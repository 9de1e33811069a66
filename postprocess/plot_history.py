"""Lift and power histories in the manner of the paper's figure 6.

Reads one or more forces.h5 files and draws C_L(t/T) above C_P(t/T) on a shared t/T axis,
with each completed period's mean (coefficients.period_means) as a horizontal dashed segment
over that period. Several files (e.g. Re = 50 ... 1000 at alpha_r = 45 deg, as in figure 6)
are overlaid and labelled by case and Re. By default only the last complete period is drawn
(figure 6's window: the start-up transient, C_L up to ~11, would flatten the periodic signal);
--all draws the whole history. Writes a PNG; for -o X.pdf writes X.pdf and X.png.

    /usr/bin/python3 -m postprocess.plot_history OUT/forces.h5 [MORE.h5 ...] -o history.png
        [--from 9 --to 10 | --all]
"""

import argparse
import math
import sys
import tomllib

import h5py

from .coefficients import load_forces, period_means
from .figure_output import plt, save_figure
from .inputs import HelpFormatter, require_h5, run


def _label(data, path, several, show_case=True):
    a = data["attrs"]
    parts = []
    if "case" in a and several and show_case:
        parts.append(a["case"])
    if "Re" in a:
        parts.append(f"Re = {a['Re']:g}")
    if several and "L_cells" in a:
        parts.append(f"L = {a['L_cells']:g}")
    if several:  # the collision, so that runs of one case tell apart
        with h5py.File(path, "r") as f:
            text = f.attrs.get("config", "")
        text = text.decode() if isinstance(text, bytes) else str(text)
        lattice = tomllib.loads(text).get("lattice", {}) if text else {}
        kind = lattice.get("collision", "bgk")
        if kind != "bgk":
            kind += f" (bulk x {lattice.get('bulk_viscosity_ratio', 10):g})" if kind != "trt" else ""
        parts.append(kind)
    return ", ".join(parts) if parts else str(path)


def last_complete_period(paths):
    """(k - 1, k) for the last period k that every file has completed; None when one has not
    completed any."""
    ends = [float(load_forces(p)["t_over_T"].max(initial=0.0)) for p in paths]
    k = math.floor(min(ends) + 1e-9)
    return (k - 1.0, float(k)) if k >= 1 else None


def plot_history(paths, out, t_from=None, t_to=None):
    """Draws the two panels for the files in `paths` over t_from <= t/T <= t_to (all of the
    history by default) and saves them to `out`. Returns the paths written."""
    fig, (ax_l, ax_p) = plt.subplots(2, 1, sharex=True, figsize=(6.4, 6.0))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    cases = {load_forces(p)["attrs"].get("case") for p in paths}
    for i, path in enumerate(paths):
        data = load_forces(path)
        colour = colours[i % len(colours)]
        t = data["t_over_T"]
        lo = t.min() if t_from is None else t_from
        hi = t.max() if t_to is None else t_to
        sel = (t >= lo - 1e-12) & (t <= hi + 1e-12)
        label = _label(data, path, len(paths) > 1, show_case=len(cases) > 1)
        ax_l.plot(t[sel], data["CL"][sel], color=colour, lw=1.2, label=label)
        ax_p.plot(t[sel], data["CP"][sel], color=colour, lw=1.2, label=label)
        for row in period_means(data):
            k = row["period"]
            a, b = max(k - 1, lo), min(k, hi)
            if b <= a:
                continue
            ax_l.hlines(row["CL"], a, b, colors=colour, linestyles="--", lw=1.0)
            ax_p.hlines(row["CP"], a, b, colors=colour, linestyles="--", lw=1.0)
    ax_l.set_ylabel(r"$C_L$")
    ax_p.set_ylabel(r"$C_P$")
    ax_p.set_xlabel(r"$t/T$")
    ax_l.text(0.01, 0.97, "(a)", transform=ax_l.transAxes, va="top")
    ax_p.text(0.01, 0.97, "(b)", transform=ax_p.transAxes, va="top")
    for ax in (ax_l, ax_p):
        ax.grid(True, lw=0.3, alpha=0.6)
    if t_from is not None or t_to is not None:
        ax_p.set_xlim(t_from, t_to)
    handles, labels = ax_l.get_lines(), [ln.get_label() for ln in ax_l.get_lines()]
    handles.append(plt.Line2D([], [], color="0.3", ls="--", lw=1.0))
    labels.append("period mean")
    ax_l.legend(handles, labels, fontsize=8, loc="lower right", bbox_to_anchor=(1.0, 1.0),
                ncol=min(len(labels), 4), frameon=False)
    fig.tight_layout()
    return save_figure(fig, out)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=HelpFormatter)
    parser.add_argument("forces", nargs="+", help="forces.h5 files written by winglbm run")
    parser.add_argument("-o", "--output", required=True, help="PNG (or PDF) to write")
    window = parser.add_argument_group("window (default: the last complete period, k-1 to k)")
    window.add_argument("--from", dest="t_from", type=float, help="first t/T drawn")
    window.add_argument("--to", dest="t_to", type=float, help="last t/T drawn")
    window.add_argument("--all", action="store_true", help="the whole history")
    args = parser.parse_args(argv)
    for path in args.forces:
        require_h5(path, "forces file (forces.h5)", datasets=("CL", "CP"), any_of=("t_over_T", "step"))
    t_from, t_to = args.t_from, args.t_to
    if not args.all and t_from is None and t_to is None:
        t_from, t_to = last_complete_period(args.forces) or (None, None)
    for path in plot_history(args.forces, args.output, t_from, t_to):
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(run(main))
