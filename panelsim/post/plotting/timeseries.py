"""Figures of per-case time series: the speed over whole runs and one steady cycle (seed fig.
``velocity``), thrust and power over one cycle (``thrust_over_cycle``), and the discretisation
study (``DiscInd``, from a gathered dataset of one case at several resolutions)."""
from __future__ import annotations

import json

import matplotlib
import numpy as np
from matplotlib.figure import Figure

from ..flowfield import case_config, cycle_period
from .style import WIDTH, NOTE_STYLE, _label, _note, _styled, _v, dc_color

__all__ = ["last_cycle", "velocity_figure", "thrust_over_cycle_figure", "discretisation_figure"]


def last_cycle(ds):
    """(t/T_cycle within the last full averaging cycle, index slice) of a per-case file."""
    case = case_config(ds)
    T = cycle_period(case)
    n = int(ds.sizes.get("cycle", 0)) or int(round(float(ds.time.values[-1]) / T))
    t = np.asarray(ds.time.values, float)
    t0 = (n - 1) * T
    sel = (t >= t0 - 1e-9 * T) & (t <= t0 + T * (1 + 1e-9))
    return (t[sel] - t0) / T, sel


def _shade_coast(ax, DC, **kw):
    if DC < 1.0 - 1e-9:
        ax.axvspan(DC, 1.0, color="0.92", lw=0, zorder=0, **kw)


@_styled
def velocity_figure(runs, notes=None):
    """Seed fig. ``velocity``: (a) U vs t/T_cycle of whole runs; (b) one steady cycle of each run
    (one inlay per run, continuous first), coasting phase shaded."""
    runs = sorted(runs, key=lambda d: -float(case_config(d)["DC"]))
    fig = Figure(figsize=(WIDTH, 1.9 + 1.05 * len(runs)), layout="constrained")
    gs = fig.add_gridspec(1 + len(runs), 1, height_ratios=[1.6] + [1.0] * len(runs))
    ax = fig.add_subplot(gs[0])
    case0 = case_config(runs[0])
    for ds in runs:
        c = case_config(ds)
        T = cycle_period(c)
        ax.plot(ds.time.values / T, ds.U.values, color=dc_color(c["DC"]), lw=0.7,
                label=f"DC = {c['DC']:g}, $\\bar{{U}}$ = {float(ds.U_mean):.3f} m s$^{{-1}}$")
    ax.set_xlabel(r"$t/T_{cyc}$")
    ax.set_ylabel(r"$U$ (m s$^{-1}$)")
    ax.set_xlim(0, None)
    ax.legend(loc="lower right")
    _label(ax, f"(a)  Li = {case0['Li']:g}, A* = {case0['A_star']:g}, f = {case0['f']:g} Hz")
    axes = []
    for j, ds in enumerate(runs):
        c = case_config(ds)
        a = fig.add_subplot(gs[1 + j], sharex=axes[0] if axes else None)
        x, sel = last_cycle(ds)
        a.plot(x, ds.U.values[sel], color=dc_color(c["DC"]), lw=1.1)
        a.axhline(float(ds.U_mean), color="0.5", ls="--", lw=0.6)
        _shade_coast(a, c["DC"])
        a.set_ylabel(r"$U$ (m s$^{-1}$)")
        a.set_title(f"DC = {c['DC']:g}" + (", coasting phase shaded" if c["DC"] < 1 else "")
                    + r"; dashed: $\bar{U}$", loc="right", fontsize=7)
        a.set_xlim(0, 1)
        axes.append(a)
        if j < len(runs) - 1:
            a.tick_params(labelbottom=False)
    axes[-1].set_xlabel(r"$t/T_{cyc}$ over one steady-state cycle")
    _label(axes[0], "(b)")
    _note(fig, notes)
    return fig


@_styled
def thrust_over_cycle_figure(runs, notes=None):
    """Seed fig. ``thrust_over_cycle``: instantaneous (a) C_T = T/(rho S_p f^2 A^2) and
    (b) C_P = P/(rho S_p f^2 A^2 Ubar) over one steady cycle, one line per duty cycle."""
    runs = sorted(runs, key=lambda d: -float(case_config(d)["DC"]))
    fig = Figure(figsize=(WIDTH, 3.9), layout="constrained")
    axT, axP = fig.subplots(2, 1, sharex=True)
    for ds in runs:
        c = case_config(ds)
        A = c["A_star"] * c["chord"]
        q = c["rho"] * c["chord"] * c["f"] ** 2 * A ** 2
        x, sel = last_cycle(ds)
        col = dc_color(c["DC"])
        lab = f"DC = {c['DC']:g}"
        axT.plot(x, ds.thrust.values[sel] / q, color=col, label=lab)
        axP.plot(x, ds.power.values[sel] / (q * float(ds.U_mean)), color=col, label=lab)
        if c["DC"] < 1:
            for a in (axT, axP):
                a.axvline(c["DC"], color=col, ls=":", lw=0.8)
    for a in (axT, axP):
        a.axhline(0, color="0.6", lw=0.5)
        a.set_xlim(0, 1)
    axT.set_ylabel(r"$C_T(t)$")
    axP.set_ylabel(r"$C_P(t)$")
    axP.set_xlabel(r"$t/T_{cyc}$ (dotted: end of the burst)")
    axT.legend(loc="lower right", bbox_to_anchor=(1.0, 1.0), ncol=len(runs), borderaxespad=0.2)
    c = case_config(runs[0])
    _label(axT, f"(a)  Li = {c['Li']:g}, A* = {c['A_star']:g}, f = {c['f']:g} Hz")
    _label(axP, "(b)")
    _note(fig, notes)
    return fig


@_styled
def discretisation_figure(cases, N_ref=150, N_step_ref=150, notes=None):
    """Seed fig. ``DiscInd``: mean speed vs (a) N_step and (b) N; CoT vs (c) N_step and (d) N.
    ``cases``: a gathered dataset (``case`` dim) of one (Li, A*, DC, f) at several resolutions."""
    N, S = _v(cases, "N"), _v(cases, "N_step")
    U, CoT = _v(cases, "U_mean"), _v(cases, "CoT")
    fig = Figure(figsize=(WIDTH, 3.9), layout="constrained")
    axs = fig.subplots(2, 2, sharex="col")
    series = {"N_step": (np.isclose(N, N_ref), S, N_step_ref), "N": (np.isclose(S, N_step_ref), N, N_ref)}
    for row, (y, ylab) in enumerate(((U, r"$\bar{U}$ (m s$^{-1}$)"),
                                     (CoT, r"$CoT$ (J kg$^{-1}$ m$^{-1}$)"))):
        for col, name in enumerate(("N_step", "N")):
            ax = axs[row, col]
            g, x, ref = series[name]
            o = np.argsort(x[g])
            xs, ys = x[g][o], y[g][o]
            ax.plot(xs, ys, "o-", color="k", ms=4)
            ax.set_xscale("log", base=2)
            ax.set_xticks(xs)
            ax.xaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
            ax.xaxis.set_minor_locator(matplotlib.ticker.NullLocator())
            ax.set_ylabel(ylab)
            if row == 1:
                ax.set_xlabel({"N_step": r"time steps per burst $N_{step}$ ($N$ = %d)" % N_ref,
                               "N": r"body panels $N$ ($N_{step}$ = %d)" % N_step_ref}[name])
            r = np.nonzero(np.isclose(xs, ref))[0]
            if r.size and xs.size > 1 and xs[-1] > ref:
                dv = 100 * (ys[-1] / ys[r[0]] - 1)
                ax.text(0.97, 0.93, f"doubled ({xs[-1]:g} vs {ref:g}): {dv:+.2f} %",
                        transform=ax.transAxes, ha="right", va="top", fontsize=7)
            ax.margins(x=0.12)
            if ys.size:                      # headroom for the annotation above the data
                span = float(np.ptp(ys)) or abs(float(ys[0])) * 0.01 or 1.0
                ax.set_ylim(ys.min() - 0.15 * span, ys.max() + 0.5 * span)
            _label(ax, "(" + "abcd"[2 * row + col] + ")")
    c = json.loads(str(cases["case_json"].values[0])) if "case_json" in cases else {}
    if c:
        fig.suptitle(f"Li = {c.get('Li'):g}, A* = {c.get('A_star'):g}, DC = {c.get('DC'):g}, "
                     f"f = {c.get('f'):g} Hz", fontsize=8)
    if notes:
        fig.text(0.01, -0.01, "; ".join(notes), **NOTE_STYLE, ha="left", va="top")
    return fig
