"""The paper's figures 4, 6, 7, 10-15 from sweep results (jobs/sweep.py) and free-flight runs.

    /usr/bin/python3 -m postprocess.figures FIGURE SWEEP_DIR [SWEEP_DIR ...] [-o OUT]
    /usr/bin/python3 -m postprocess.figures 15 RUN_DIR [--revolving SWEEP_DIR] [-o OUT]

FIGURE is 4, 6, 7, 10, 11, 12, 13, 14, 15 or all (all but 15). Each writes figN.png, figN.pdf
and figN.csv (the plotted numbers) into OUT (default SWEEP_DIR/figures, RUN_DIR/figures for
15). The means are over the tenth stroke, 9 <= t/T <= 10, or the last complete period of a
run with fewer (said on the figure); free flight's over its last complete stroke, or the
strokes of --strokes. The runs are chosen by their parameters, so any sweep folder holding
the right runs will do:
  4   flapping at Re_f = 500 (else at every Re run): C_L, C_P, C_PL against alpha_m
      (theta_m = 45, gamma = 90), theta_m (alpha_m = 90, gamma = 90), gamma (90, 45)
  6   revolving, alpha_r = 45: C_L(t), C_P(t) over that stroke, one line per Re_r
  7   revolving, H = 6L: C_L, C_P, C_PL against alpha_r, one line per Re_r
  10  revolving, alpha_r = 45, Re_r = 500 (else every Re): C_L, C_P, C_PL against H/L
  11  both models at their best parameters (flapping (90, 45, 90), revolving 45) against Re:
      C_L, C_P, C_PL and the dimensional F_L (mN), P (mW), PL (N/W), air and L = 18.1 mm
  12  the same runs: F_L and PL against P;   13  F_net (eq. 14) against P
  14  figure 12 with the free-flight runs (body.free = true; from their summary.json) and
      the revolving curve extended at constant C_L, C_P (figure 15's estimate)
  15  one free-flight run: F_L(t) (mN) over the stroke with F_L,max and the mean F_L, the
      weight M G, the revolving wing's lift at the same mean power (estimated from the
      summary.json of --revolving's alpha_r = 45, H = 6L run of highest Re_r, C_L and C_P held
      above it), and the body's x and y against t/T; fig15_values.csv holds the numbers
Missing or foreign inputs are refused with one line on stderr and exit status 2.
"""

import argparse
import csv
import math
import pathlib
import sys

import numpy as np

from . import coefficients
from . import free_flight
from .figure_output import plt, save_figure
from .free_flight import InputError, parse_strokes, strokes_label, strokes_span
from .inputs import HelpFormatter, run
from .sweep_results import (BEST_FLAPPING, BEST_REVOLVING, PAPER_STROKE, close, load_records,
                           progress, series, stroke_note)

CSV_COLUMNS = ("panel", "name", "model", "Re", "alpha_r_deg", "alpha_m_deg", "theta_m_deg",
               "gamma_deg", "height_L", "period", "CL", "CP", "CT", "CPL", "F_L_mN", "P_mW",
               "PL_N_per_W", "F_net_mN")
FREE_COLUMNS = ("N_M", "Fr", "F_L_max_mN", "F_L_max_t_over_T", "weight_mN", "climb_over_L",
                "Vx_over_U_ref", "Vy_over_U_ref", "Vz_over_U_ref", "F_L_revolving_same_P_mN",
                "stopped")
MODEL_STYLE = {"flapping": dict(marker="s", color="tab:red",
                                label="flapping wing-body, fixed body"),
               "revolving": dict(marker="o", color="tab:blue", label="revolving wing")}
FREE_STYLE = dict(marker="*", markersize=13, color="tab:green", linestyle="none",
                  label="flapping wing-body, free flight")


def is_flapping(r, alpha_m=None, theta_m=None, gamma=None):
    """A fixed-body flapping run (free-flight runs belong to figures 14 and 15 only)."""
    if r["model"] != "flapping" or r.get("free"):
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


def revolving_extension(chosen, powers_mW):
    """Figure 12's revolving curve carried past its highest Re_r at that run's C_L and C_P
    (the paper's assumption for figure 15): F_L ~ P^(2/3), PL ~ P^(-1/3). Rows from the
    run's P to 1.5 x the largest of `powers_mW`; [] without a revolving run or when every
    power is below its P."""
    revolving = [r for r in chosen if r["model"] == "revolving"]
    if not revolving or not powers_mW:
        return []
    top = max(revolving, key=lambda r: r["Re"])
    if max(powers_mW) <= top["P_mW"]:
        return []
    rows = []
    for p_mw in np.geomspace(top["P_mW"], 1.5 * max(powers_mW), 24):
        est = free_flight.revolving_at_power(1e-3 * p_mw, top["CL"], top["CP"], top["constants"])
        rows.append({"panel": "extension", "name": f"{top['name']} at constant C_L, C_P",
                     "model": "revolving_extension", "Re": est["Re"], "period": top["period"],
                     "CL": top["CL"], "CP": top["CP"], "CPL": top["CPL"], "P_mW": p_mw,
                     "F_L_mN": 1e3 * est["F_L_N"], "PL_N_per_W": est["F_L_N"] / (1e-3 * p_mw)})
    return rows


def figure14(records, free):
    chosen = [r for r in records if is_best(r)]
    note = stroke_note(chosen) if chosen else "no fixed-body or revolving runs given"
    spans = sorted({strokes_span(r["strokes"]) for r in free})
    note = "fixed body and revolving: " + note + "\nfree flight: means over " + ", ".join(spans)
    stopped = [r["name"] for r in free if r["stopped"]]
    if stopped:
        note += f" ({', '.join(stopped)}: stopped early at a wall, its last complete stroke)"
    fig, axes = new_figure(1, 2, "Figure 14: free flight beside figure 12's fixed body and "
                           "revolving wing (labels: Re; free flight: (Re_f, N_M))", note,
                           width=5.6, height=4.6)
    extension = revolving_extension(chosen, [r["P_mW"] for r in free + chosen])
    revolving = [r for r in chosen if r["model"] == "revolving"]
    top = max(revolving, key=lambda r: r["Re"]) if revolving else None
    free_rows = []
    for r in free:
        row = {**r, "panel": "free"}
        if top is not None:
            est = free_flight.revolving_at_power(1e-3 * r["P_mW"], top["CL"], top["CP"],
                                                 top["constants"])
            row["F_L_revolving_same_P_mN"] = 1e3 * est["F_L_N"]
        free_rows.append(row)
    for ax, (y, label, tag) in zip(axes[0], (("F_L_mN", r"$\overline{F_L}$ (mN)", "a"),
                                             ("PL_N_per_W", r"$PL$ (N/W)", "b"))):
        by_model(ax, chosen, "P_mW", y, log=True, annotate=True)
        if extension:
            ax.plot([e["P_mW"] for e in extension], [e[y] for e in extension], "--",
                    color="tab:blue", alpha=0.6, linewidth=1.2,
                    label=f"revolving, C$_L$, C$_P$ of Re$_r$ = {top['Re']:g} held "
                          "(fig. 15's estimate)")
        # labels stacked down from the highest point in (a), up from the lowest in (b)
        for i, r in enumerate(sorted(free_rows, key=lambda r: -r[y] if tag == "a" else r[y])):
            ax.plot([r["P_mW"]], [r[y]], **{**FREE_STYLE, "label": FREE_STYLE["label"]
                                            if i == 0 else None})
            text = f"({r['Re']:g}, {r['N_M']:g})" + (", stopped" if r["stopped"] else "")
            ax.annotate(text, (r["P_mW"], r[y]), fontsize=7, textcoords="offset points",
                        xytext=(8, -12 - 9 * i) if tag == "a" else (8, 8 + 9 * i),
                        color="tab:green",
                        arrowprops=dict(arrowstyle="-", color="tab:green", linewidth=0.5))
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlim(right=ax.get_xlim()[1] * 4)  # room for the free-flight labels
        finish(ax, r"$\overline{P}$ (mW)", label, tag, legend=False)
    # one legend for both panels, below them, clear of the points (draw leaves it room)
    fig.legend(*axes[0, 0].get_legend_handles_labels(), fontsize=8, loc="lower center", ncol=2)
    rows = [{**r, "panel": ""} for r in sorted(chosen, key=lambda r: (r["model"], r["Re"]))]
    return fig, rows + extension + free_rows


def figure15(run_dir, strokes=None, revolving=None, stroke=PAPER_STROKE):
    """Figure 15 of one free-flight run; returns (figure, series rows, value rows)."""
    run_dir = pathlib.Path(run_dir)
    hist = free_flight.flight_history(run_dir, strokes)
    params = free_flight.run_parameters(run_dir)
    summary = free_flight.read_summary(run_dir) or {}
    chosen = hist["strokes"]
    flight = [p for p in summary.get("periods", []) if int(p["period"]) in chosen
              and "weight_mN" in p]
    if flight:
        weight = float(flight[-1]["weight_mN"])
    elif params["N_M"] > 0:  # M G = N_M rho L^3 G for the run's air and L = 18.1 mm
        air = hist["constants"]
        weight = 1e3 * params["N_M"] * air["rho"] * air["L"] ** 3 * air["G"]
    else:
        weight = math.nan
    mean, power, peak = hist["F_L_mean_mN"], hist["P_mW"], hist["F_L_max_mN"]
    source = est = None
    if revolving is not None:
        source = free_flight.revolving_source(revolving, stroke)
        est = free_flight.revolving_at_power(1e-3 * power, source["CL"], source["CP"],
                                             source["constants"])
    n_m = params["N_M"] if params["free"] else math.nan
    title = (f"Figure 15: free flight, Re$_f$ = {hist['Re']:g}, N$_M$ = {n_m:g} "
             f"({run_dir.name})")
    lines = [f"stroke {strokes_label(chosen)} ({strokes_span(chosen)}): "
             rf"$\overline{{F_L}}$ = {mean:.3g} mN at $\overline{{P}}$ = {power:.3g} mW, "
             rf"$F_{{L,max}}$ = {peak:.3g} mN = {peak / mean:.2f} $\overline{{F_L}}$"
             if mean else f"stroke {strokes_label(chosen)}"]
    if source is not None:
        lines.append(f"revolving wing at the same power, estimated from {source['name']} "
                     rf"(Re$_r$ = {source['Re']:g}, $\alpha_r$ = {source['alpha_r_deg']:g}"
                     rf"$^\circ$, period {source['period']}: C$_{{L,r}}$ = {source['CL']:.4g}, "
                     rf"C$_{{P,r}}$ = {source['CP']:.4g}) held at Re$_r$ = {est['Re']:.0f}")
    else:
        lines.append("no revolving estimate (give --revolving SWEEP_DIR)")
    if summary.get("stopped"):
        lines.append(f"the run stopped early: {summary['stopped']}")
    if summary.get("diverged"):
        lines.append("the run diverged (summary.json)")
    fig, axes = plt.subplots(1, 2, figsize=(12.0, 4.8), squeeze=False,
                             gridspec_kw=dict(width_ratios=(1.8, 1.0)))
    fig.suptitle(title + "\n" + "\n".join(lines), fontsize=9)
    ax = axes[0, 0]
    t, sel, shown = hist["t"], hist["in"], hist["shown"]
    ax.plot(t[shown], hist["F_L_mN"][shown], color="tab:red", linewidth=1.0,
            label=r"$F_L(t)$, flapping wing-body, free flight")
    ax.axhline(mean, color="tab:red", linestyle="-", linewidth=1.8, alpha=0.5,
               label=rf"$\overline{{F_L}}$ = {mean:.3g} mN")
    ax.plot([hist["F_L_max_t_over_T"]], [peak], "v", color="k", markersize=8,
            label=rf"$F_{{L,max}}$ = {peak:.3g} mN at t/T = {hist['F_L_max_t_over_T']:.3f}")
    if est is not None:
        ax.axhline(1e3 * est["F_L_N"], color="tab:blue", linestyle="--", linewidth=1.4,
                   label=rf"revolving wing at $\overline{{P}}$ = {power:.3g} mW (estimate): "
                         f"{1e3 * est['F_L_N']:.3g} mN")
    if math.isfinite(weight) and weight > 0:
        ax.axhline(weight, color="grey", linestyle=":", linewidth=1.4,
                   label=f"weight M G = {weight:.3g} mN")
    ax.axhline(0.0, color="k", linewidth=0.5)
    finish(ax, r"$t/T$", r"$F_L$ (mN)", "a")
    ax.legend(fontsize=7, loc="best")
    ax = axes[0, 1]
    ax.plot(t, hist["y_L"], color="tab:green", label=r"$(y - y_0)/L$ (up)")
    ax.plot(t, hist["x_L"], color="tab:purple", linestyle="--", label=r"$(x - x_0)/L$ (forward)")
    ax.axvspan(chosen[0] - 1, chosen[-1], color="tab:red", alpha=0.08,
               label=f"stroke {strokes_label(chosen)}")
    ax.axhline(0.0, color="k", linewidth=0.5)
    finish(ax, r"$t/T$", "body centre (L)", "b")
    series_rows = [{"t_over_T": tt, "in_strokes": int(s_), "CL": cl, "F_L_mN": f,
                    "body_x_minus_x0_over_L": x, "body_y_minus_y0_over_L": y}
                   for tt, s_, cl, f, x, y in zip(t, sel, hist["CL"], hist["F_L_mN"],
                                                   hist["x_L"], hist["y_L"])]
    summary_max = max((float(p["F_L_max_mN"]) for p in flight), default=math.nan)
    values = [("run", run_dir.name, "", str(run_dir)),
              ("Re_f", hist["Re"], "", "forces.h5 attribute"),
              ("N_M", n_m, "", "config.toml body.N_M"),
              ("strokes", strokes_label(chosen), "", strokes_span(chosen)),
              ("F_L_mean_mN", mean, "mN", "mean of C_L over the strokes' rows x 1/2 rho U^2 2L^2"),
              ("P_mean_mW", power, "mW", "mean of C_P (eq. 8 power) x 1/2 rho U^3 2L^2"),
              ("F_L_max_mN", peak, "mN", "largest row of forces.h5 in the strokes"),
              ("F_L_max_t_over_T", hist["F_L_max_t_over_T"], "", "its time"),
              ("F_L_max_over_mean", peak / mean if mean else math.nan, "", ""),
              ("F_L_max_mN_summary", summary_max, "mN", "summary.json (every step)"),
              ("weight_mN", weight, "mN", "M G for air and L = 18.1 mm"),
              ("climb_over_L", hist["climb_L"], "L", "y at the strokes' end minus their start")]
    if source is not None:
        values += [("revolving_run", source["name"], "", source["dir"]),
                   ("revolving_Re_r", source["Re"], "", "summary.json"),
                   ("revolving_alpha_r_deg", source["alpha_r_deg"], "deg", "config.toml"),
                   ("revolving_period", source["period"], "", "summary.json"),
                   ("revolving_CL", source["CL"], "", "summary.json, held"),
                   ("revolving_CP", source["CP"], "", "summary.json, held"),
                   ("revolving_U_m_s", est["U_m_s"], "m/s",
                    "P = C_P,r 1/2 rho U_r^3 2L^2 at the free flight's mean P"),
                   ("revolving_Re_at_same_P", est["Re"], "", "U_r L / nu"),
                   ("revolving_F_L_mN", 1e3 * est["F_L_N"], "mN", "C_L,r 1/2 rho U_r^2 2L^2")]
    return fig, series_rows, [dict(zip(("quantity", "value", "unit", "source"), v))
                              for v in values]


FIGURES = {"4": figure4, "6": figure6, "7": figure7, "10": figure10, "11": figure11,
           "12": figure12, "13": figure13, "14": figure14}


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


def draw(number, records, out_dir, free=()):
    """Draws figure `number` into out_dir; returns the paths written, or [] without data.
    `free`: the free-flight records (figure 14)."""
    if number == "14":
        if not free:
            return []
        fig, rows = figure14(records, list(free))
    else:
        fig, rows = FIGURES[number](records)
    if not rows:
        plt.close(fig)
        return []
    fig.tight_layout(rect=LAYOUT_RECT.get(number, (0, 0, 1, 1)))
    out_dir = pathlib.Path(out_dir)
    written = save_figure(fig, out_dir / f"fig{number}.pdf")
    columns = ("name", "Re", "period", "t_over_T", "CL", "CP") if number == "6" else \
        CSV_COLUMNS + FREE_COLUMNS if number == "14" else CSV_COLUMNS
    write_csv(rows, out_dir / f"fig{number}.csv", columns)
    return written + [out_dir / f"fig{number}.csv"]


LAYOUT_RECT = {"14": (0, 0.1, 1, 1)}  # figure 14's legend is below the panels


FIG15_SERIES = ("t_over_T", "in_strokes", "CL", "F_L_mN", "body_x_minus_x0_over_L",
                "body_y_minus_y0_over_L")


def draw15(run_dir, out_dir, strokes=None, revolving=None, stroke=PAPER_STROKE):
    """Figure 15 of one free-flight run: fig15.png/.pdf, fig15.csv (every row of forces.h5:
    in_strokes marks the plotted stroke(s)), fig15_values.csv (the marked values)."""
    fig, series_rows, values = figure15(run_dir, strokes, revolving, stroke)
    fig.tight_layout()
    out_dir = pathlib.Path(out_dir)
    written = save_figure(fig, out_dir / "fig15.pdf")
    write_csv(series_rows, out_dir / "fig15.csv", FIG15_SERIES)
    write_csv(values, out_dir / "fig15_values.csv", ("quantity", "value", "unit", "source"))
    return written + [out_dir / "fig15.csv", out_dir / "fig15_values.csv"]


def fail(message):
    print(f"figures.py: {message}", file=sys.stderr)
    return 2


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=HelpFormatter,
                                epilog=__doc__.split("\n\n", 1)[1])
    p.add_argument("figure", choices=[*FIGURES, "15", "all"])
    p.add_argument("sweep_dirs", nargs="+", metavar="DIR",
                   help="sweep folders (jobs/sweep.py) or run folders; for 15 one free-flight "
                        "run folder")
    p.add_argument("-o", "--out", help="output folder (default: the first DIR's figures/)")
    p.add_argument("--stroke", type=int, default=PAPER_STROKE,
                   help="the stroke to average the fixed-body and revolving runs over "
                        "(default: %(default)s, the paper's; else a run's last complete one "
                        "before it)")
    p.add_argument("--strokes", type=parse_strokes, default=None, metavar="K[-M]",
                   help="14, 15: the free-flight stroke(s) to average (default: the last "
                        "complete stroke of each run)")
    p.add_argument("--revolving", metavar="SWEEP_DIR", default=None,
                   help="15: the revolving run, or a sweep holding revolving runs (its "
                        "alpha_r = 45, H = 6L run of highest Re_r is used), whose summary.json "
                        "C_L, C_P give the revolving lift at the same power (default: none, "
                        "no estimate drawn)")
    a = p.parse_args(argv)
    try:
        if a.figure == "15":
            if len(a.sweep_dirs) != 1:
                return fail("figure 15 takes one free-flight run folder, not "
                            f"{len(a.sweep_dirs)}")
            out_dir = pathlib.Path(a.out or pathlib.Path(a.sweep_dirs[0]) / "figures")
            written = draw15(a.sweep_dirs[0], out_dir, a.strokes, a.revolving, a.stroke)
            print("figure 15: " + ", ".join(str(w) for w in written))
            return 0
        if a.revolving is not None:
            return fail("--revolving is for figure 15")
        missing = [d for d in a.sweep_dirs if not pathlib.Path(d).is_dir()]
        if missing:
            return fail(f"{missing[0]}: no such folder")
        free = free_flight.free_flight_records(
            a.sweep_dirs, a.strokes, warn=lambda m: print(m, file=sys.stderr)) \
            if a.figure in ("14", "all") else []
        if a.figure == "14" and not free:
            return fail("figure 14: no free-flight run (body.free = true) with a complete "
                        "stroke in " + ", ".join(a.sweep_dirs))
    except InputError as err:
        return fail(str(err))
    records = load_records(a.sweep_dirs, a.stroke)
    if not records:
        print("no run with a complete period in " + ", ".join(a.sweep_dirs), file=sys.stderr)
        return 1
    out_dir = pathlib.Path(a.out or pathlib.Path(a.sweep_dirs[0]) / "figures")
    status = 0
    for number in progress(FIGURES if a.figure == "all" else [a.figure], "figures", "figure"):
        written = draw(number, records, out_dir, free)
        if written:
            print(f"figure {number}: " + ", ".join(str(w) for w in written))
        else:
            print(f"figure {number}: no suitable runs", file=sys.stderr)
            status = 1 if a.figure != "all" else status
    return status


if __name__ == "__main__":
    sys.exit(run(main))
