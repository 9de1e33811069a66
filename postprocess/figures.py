#!/usr/bin/python3
"""The paper's figures 4, 6, 7, 10, 11, 12 and 13 from sweep results (jobs/sweep.py).

    /usr/bin/python3 postprocess/figures.py FIGURE SWEEP_DIR [SWEEP_DIR ...] [-o OUT]

FIGURE is 4, 6, 7, 10, 11, 12, 13 or all. Each writes figN.png, figN.pdf and figN.csv (the
plotted numbers) into OUT (default SWEEP_DIR/figures). The means are over the tenth stroke,
9 <= t/T <= 10, or the last complete period of a run with fewer (said on the figure). The
runs are chosen by their parameters, so any sweep folder holding the right runs will do:
  4   flapping at Re_f = 500 (else at every Re run): C_L, C_P, C_PL against alpha_m
      (theta_m = 45, gamma = 90), theta_m (alpha_m = 90, gamma = 90), gamma (90, 45)
  6   revolving, alpha_r = 45: C_L(t), C_P(t) over that stroke, one line per Re_r
  7   revolving, H = 6L: C_L, C_P, C_PL against alpha_r, one line per Re_r
  10  revolving, alpha_r = 45, Re_r = 500 (else every Re): C_L, C_P, C_PL against H/L
  11  both models at their best parameters (flapping (90, 45, 90), revolving 45) against Re:
      C_L, C_P, C_PL and the dimensional F_L (mN), P (mW), PL (N/W), air and L = 18.1 mm
  12  the same runs: F_L and PL against P;   13  F_net (eq. 14) against P
"""

import argparse
import csv
import math
import pathlib
import sys

from figure_output import plt, save_figure
from inputs import HelpFormatter, require_dir, run
from sweep_results import PAPER_STROKE, close, load_records, progress, series, stroke_note

CSV_COLUMNS = ("panel", "name", "model", "Re", "alpha_r_deg", "alpha_m_deg", "theta_m_deg",
               "gamma_deg", "height_L", "period", "CL", "CP", "CT", "CPL", "F_L_mN", "P_mW",
               "PL_N_per_W", "F_net_mN")
BEST_FLAPPING = (90.0, 45.0, 90.0)  # (alpha_m, theta_m, gamma), paper section 6.1
BEST_REVOLVING = 45.0  # alpha_r, section 6.2
MODEL_STYLE = {"flapping": dict(marker="s", color="tab:red", label="flapping wing-body"),
               "revolving": dict(marker="o", color="tab:blue", label="revolving wing")}


def is_flapping(r, alpha_m=None, theta_m=None, gamma=None):
    if r["model"] != "flapping":
        return False
    return all(want is None or close(r[key], want) for key, want in
               (("alpha_m_deg", alpha_m), ("theta_m_deg", theta_m), ("gamma_deg", gamma)))


def is_revolving(r, alpha=None, height=None):
    return r["model"] == "revolving" and (alpha is None or close(r["alpha_r_deg"], alpha)) \
        and (height is None or close(r["height_L"], height))


def is_best(r):
    return (is_flapping(r, *BEST_FLAPPING) or is_revolving(r, BEST_REVOLVING)) \
        and close(r["height_L"], 6.0)


def at_paper_re(records, re=500.0):
    """The runs at the paper's Re (500 for figures 4 and 10) if there are any, else all."""
    at = [r for r in records if close(r["Re"], re)]
    return at or records


def new_figure(rows, cols, title, note, width=4.2, height=3.4):
    fig, axes = plt.subplots(rows, cols, figsize=(width * cols, height * rows), squeeze=False)
    fig.suptitle(f"{title}\n{note}", fontsize=10)
    return fig, axes


def finish(ax, xlabel, ylabel, tag, legend=True):
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(f"({tag})", loc="left", fontsize=10)
    ax.grid(alpha=0.3)
    if legend and ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)


def by_re(ax, groups, y):
    """One line per Reynolds number."""
    for re, (xs, rs) in groups.items():
        ax.plot(xs, [r[y] for r in rs], marker="o", label=f"Re = {re:g}")


def lift_and_power(ax, groups, sub):
    """Mean C_L (solid) and C_P (dashed) on one axis, a pair of lines per Reynolds number;
    `sub` is the paper's subscript, f or r."""
    for re, (xs, rs) in groups.items():
        ax.plot(xs, [r["CL"] for r in rs], "o-",
                label=rf"$\overline{{C_{{L_{sub}}}}}$, Re = {re:g}")
        ax.plot(xs, [r["CP"] for r in rs], "s--",
                label=rf"$\overline{{C_{{P_{sub}}}}}$, Re = {re:g}")


def by_model(ax, records, x, y, log=False, annotate=False):
    groups = series(records, x, group="model")
    for model, (xs, rs) in groups.items():
        ax.plot(xs, [r[y] for r in rs], linestyle="-", **MODEL_STYLE.get(model, {}))
        if annotate:
            for r in rs:
                ax.annotate(f"{r['Re']:g}", (r[x], r[y]), fontsize=7,
                            textcoords="offset points", xytext=(3, 3))
    if log:
        ax.set_xscale("log")
        ax.set_yscale("log")


def figure4(records):
    rows = []
    flapping = at_paper_re([r for r in records if r["model"] == "flapping"])
    fig, axes = new_figure(2, 3, "Figure 4: flapping wing-body model", stroke_note(flapping))
    panels = (("a", "alpha_m_deg", r"$\alpha_m$ (deg)", dict(theta_m=45.0, gamma=90.0)),
              ("b", "theta_m_deg", r"$\theta_m$ (deg)", dict(alpha_m=90.0, gamma=90.0)),
              ("c", "gamma_deg", r"$\gamma$ (deg)", dict(alpha_m=90.0, theta_m=45.0)))
    for col, (tag, x, label, fixed) in enumerate(panels):
        groups = series(flapping, x, lambda r: is_flapping(r, **fixed))
        lift_and_power(axes[0, col], groups, "f")
        by_re(axes[1, col], groups, "CPL")
        rows += [{**r, "panel": tag} for _, rs in groups.values() for r in rs]
        finish(axes[0, col], label, r"$\overline{C_{L_f}}$, $\overline{C_{P_f}}$", tag)
        finish(axes[1, col], label, r"$C_{PL_f}$", tag)
    return fig, rows


def figure6(records):
    chosen = [r for r in records if is_revolving(r, BEST_REVOLVING, 6.0)]
    fig, axes = new_figure(1, 2, r"Figure 6: revolving wing, $\alpha_r$ = 45$^\circ$",
                           stroke_note(chosen, what="histories (dashed: their means)"))
    rows = []
    for r in sorted(chosen, key=lambda r: r["Re"]):
        d, k = r["data"], r["period"]
        t = d["t_over_T"]
        sel = (t > k - 1 + 1e-12) & (t <= k + 1e-12)
        for ax, c in zip(axes[0], ("CL", "CP")):
            line, = ax.plot(t[sel], d[c][sel], label=f"Re$_r$ = {r['Re']:g}")
            ax.axhline(r[c], color=line.get_color(), linestyle="--", linewidth=0.8)
        rows += [{"name": r["name"], "Re": r["Re"], "period": k, "t_over_T": tt, "CL": cl,
                  "CP": cp} for tt, cl, cp in zip(t[sel], d["CL"][sel], d["CP"][sel])]
    finish(axes[0, 0], r"$t/T_r$", r"$C_{L_r}$", "a")
    finish(axes[0, 1], r"$t/T_r$", r"$C_{P_r}$", "b")
    return fig, rows


def figure7(records):
    chosen = [r for r in records if is_revolving(r, height=6.0)]
    fig, axes = new_figure(1, 3, "Figure 7: revolving wing", stroke_note(chosen))
    groups = series(chosen, "alpha_r_deg")
    for ax, (y, label, tag) in zip(axes[0], (("CL", r"$\overline{C_{L_r}}$", "a"),
                                             ("CP", r"$\overline{C_{P_r}}$", "b"),
                                             ("CPL", r"$C_{PL_r}$", "c"))):
        by_re(ax, groups, y)
        finish(ax, r"$\alpha_r$ (deg)", label, tag)
    return fig, [r for _, rs in groups.values() for r in rs]


def figure10(records):
    chosen = at_paper_re([r for r in records if is_revolving(r, BEST_REVOLVING)])
    fig, axes = new_figure(1, 2, r"Figure 10: revolving wing near the ground, "
                           r"$\alpha_r$ = 45$^\circ$", stroke_note(chosen))
    groups = series(chosen, "height_L")
    lift_and_power(axes[0, 0], groups, "r")
    by_re(axes[0, 1], groups, "CPL")
    finish(axes[0, 0], r"$H/L$", r"$\overline{C_{L_r}}$, $\overline{C_{P_r}}$", "a")
    finish(axes[0, 1], r"$H/L$", r"$C_{PL_r}$", "b")
    return fig, [r for _, rs in groups.values() for r in rs]


def figure11(records):
    chosen = [r for r in records if is_best(r)]
    fig, axes = new_figure(2, 3, "Figure 11: the two models at the same Reynolds number",
                           stroke_note(chosen))
    panels = (("CL", r"$\overline{C_L}$"), ("CP", r"$\overline{C_P}$"), ("CPL", r"$C_{PL}$"),
              ("F_L_mN", r"$\overline{F_L}$ (mN)"), ("P_mW", r"$\overline{P}$ (mW)"),
              ("PL_N_per_W", r"$PL$ (N/W)"))
    for i, (y, label) in enumerate(panels):
        ax = axes[i // 3, i % 3]
        by_model(ax, chosen, "Re", y)
        if i >= 3:
            ax.set_yscale("log")
        finish(ax, r"$Re = Re_f = Re_r$", label, "abcdef"[i])
    return fig, sorted(chosen, key=lambda r: (r["model"], r["Re"]))


def figure12(records):
    chosen = [r for r in records if is_best(r)]
    fig, axes = new_figure(1, 2, "Figure 12: the two models at the same power "
                           "(points labelled by Re)", stroke_note(chosen))
    for ax, (y, label, tag) in zip(axes[0], (("F_L_mN", r"$\overline{F_L}$ (mN)", "a"),
                                             ("PL_N_per_W", r"$PL$ (N/W)", "b"))):
        by_model(ax, chosen, "P_mW", y, log=True, annotate=True)
        finish(ax, r"$\overline{P}$ (mW)", label, tag)
    return fig, sorted(chosen, key=lambda r: (r["model"], r["Re"]))


def figure13(records):
    chosen = [r for r in records if is_best(r)]
    fig, axes = new_figure(1, 1, "Figure 13: net force at the same power (labels: Re)",
                           stroke_note(chosen), width=5.0, height=4.0)
    by_model(axes[0, 0], chosen, "P_mW", "F_net_mN", log=True, annotate=True)
    finish(axes[0, 0], r"$\overline{P}$ (mW)", r"$\overline{F}_{net}$ (mN)", "")
    return fig, sorted(chosen, key=lambda r: (r["model"], r["Re"]))


FIGURES = {"4": figure4, "6": figure6, "7": figure7, "10": figure10, "11": figure11,
           "12": figure12, "13": figure13}


def cell(value):
    """Floats at full precision, NaN (a parameter the model lacks) as an empty cell."""
    if isinstance(value, float):
        return "" if math.isnan(value) else repr(value)
    return value


def write_csv(rows, path, columns):
    with open(path, "w", newline="") as out:
        w = csv.DictWriter(out, fieldnames=columns, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({c: cell(r.get(c, "")) for c in columns})


def draw(number, records, out_dir):
    """Draws figure `number` into out_dir; returns the paths written, or [] without data."""
    fig, rows = FIGURES[number](records)
    if not rows:
        plt.close(fig)
        return []
    fig.tight_layout()
    out_dir = pathlib.Path(out_dir)
    written = save_figure(fig, out_dir / f"fig{number}.pdf")
    columns = ("name", "Re", "period", "t_over_T", "CL", "CP") if number == "6" else CSV_COLUMNS
    write_csv(rows, out_dir / f"fig{number}.csv", columns)
    return written + [out_dir / f"fig{number}.csv"]


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=HelpFormatter,
                                epilog=__doc__.split("\n\n", 1)[1])
    p.add_argument("figure", choices=[*FIGURES, "all"])
    p.add_argument("sweep_dirs", nargs="+", help="sweep folders (jobs/sweep.py) or run folders")
    p.add_argument("-o", "--out", help="output folder (default SWEEP_DIR/figures)")
    p.add_argument("--stroke", type=int, default=PAPER_STROKE,
                   help="the stroke to average over (the paper's)")
    a = p.parse_args(argv)
    for d in a.sweep_dirs:
        require_dir(d, "a sweep folder (jobs/sweep.py) or a run folder")
    records = load_records(a.sweep_dirs, a.stroke)
    if not records:
        print("no run with a complete period in " + ", ".join(a.sweep_dirs), file=sys.stderr)
        return 1
    out_dir = pathlib.Path(a.out or pathlib.Path(a.sweep_dirs[0]) / "figures")
    status = 0
    for number in progress(FIGURES if a.figure == "all" else [a.figure], "figures", "figure"):
        written = draw(number, records, out_dir)
        if written:
            print(f"figure {number}: " + ", ".join(str(w) for w in written))
        else:
            print(f"figure {number}: no suitable runs", file=sys.stderr)
            status = 1 if a.figure != "all" else status
    return status


if __name__ == "__main__":
    sys.exit(run(main))
