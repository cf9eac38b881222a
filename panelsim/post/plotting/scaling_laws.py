"""Figures of the scaling laws: cycle-averaged C_T and C_P vs k (seed fig. ``Ct_Cp_unscaled``),
the fitted thrust law and R_U (``Ct_and_Cp``), and the fitted power plane and R_CoT
(``Scaling_vs_simulation``); fits and normalisation as in docs/method.md §8.3."""
from __future__ import annotations

import matplotlib
import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from ...study.scaling import ct_cont
from .style import (WIDTH, _aligned, _astar_legend, _dc_colorbar, _fit_mask, _label, _li_legend, _note,
                    _plain_log_ticks, _span, _styled, _v, astar_color, dc_color, li_marker,
                    resolution_note)

__all__ = ["ct_cp_unscaled_figure", "ct_and_cp_figure", "scaling_vs_simulation_figure"]


def _scatter_dc_li(ax, x, y, DC, Li, ms=14, alpha=0.9, **kw):
    for li in np.unique(Li):
        g = np.isclose(Li, li)
        ax.scatter(x[g], y[g], c=[dc_color(d) for d in DC[g]], marker=li_marker(li), s=ms,
                   linewidths=0.3, edgecolors="0.15", alpha=alpha, **kw)


@_styled
def ct_cp_unscaled_figure(sweep, log_k=True):
    """Seed fig. ``Ct_Cp_unscaled``: cycle-averaged (a) C_T and (b) C_P vs k for every case,
    coloured by DC, marker per Li."""
    ok, N, N_step = _fit_mask(sweep)
    k, CT, CP = _v(sweep, "k")[ok], _v(sweep, "C_T")[ok], _v(sweep, "C_P")[ok]
    DC, Li = _v(sweep, "DC")[ok], _v(sweep, "Li")[ok]
    fig = Figure(figsize=(WIDTH, 2.5), layout="constrained")
    axT, axP = fig.subplots(1, 2)
    _scatter_dc_li(axT, k, CT, DC, Li)
    _scatter_dc_li(axP, k, CP, DC, Li)
    for a, lab, txt in ((axT, r"$C_T$", "(a)"), (axP, r"$C_P$", "(b)")):
        a.set_xlabel(r"$k = fc/\bar{U}$")
        a.set_ylabel(lab)
        if log_k:
            a.set_xscale("log")
            _plain_log_ticks(a.xaxis, *_span(k))
        _label(a, txt)
    _li_legend(axT, Li, loc="upper left")
    _dc_colorbar(fig, [axT, axP], DC, fraction=0.04, pad=0.01)
    _note(fig, [resolution_note(N, N_step)])
    return fig


def _k_curve(k):
    lo, hi = np.nanmin(k), np.nanmax(k)
    return np.geomspace(lo * 0.9, hi * 1.1, 200)


@_styled
def ct_and_cp_figure(sweep, scaling):
    """Seed fig. ``Ct_and_Cp``: (a) C_T/DC vs k with the fitted c1 - c2 w(k) (and Garrick's
    theory); (b) C_P/DC vs k; (c) R_U = U_scale/U_sim vs DC (seed: within 3 %)."""
    sc = scaling
    sweep = _aligned(sweep, sc)
    fit = _v(sc, "in_fit") == 1
    k = _v(sweep, "k")
    CTb, CPb = _v(sc, "C_T_burst"), _v(sc, "C_P_burst")
    DC, Li, A = _v(sc, "DC"), _v(sc, "Li"), _v(sc, "A_star")
    c1, c2 = float(sc["c1"]), float(sc["c2"])
    fig = Figure(figsize=(WIDTH, 4.6), layout="constrained")
    gs = fig.add_gridspec(2, 2, height_ratios=[1.15, 1])
    axT, axP = fig.add_subplot(gs[0, 0]), fig.add_subplot(gs[0, 1])
    axR = fig.add_subplot(gs[1, :])
    _scatter_dc_li(axT, k[fit], CTb[fit], DC[fit], Li[fit])
    _scatter_dc_li(axP, k[fit], CPb[fit], DC[fit], Li[fit])
    if fit.any():
        kk = _k_curve(k[fit])
        axT.plot(kk, ct_cont(kk, c1, c2), "k-", lw=0.9,
                 label=f"fit: {c1:.3f} $-$ {c2:.3f} $w(k)$")
        if "c1_garrick" in sc:
            g1, g2 = float(sc["c1_garrick"]), float(sc["c2_garrick"])
            axT.plot(kk, ct_cont(kk, g1, g2), "--", color="0.45", lw=0.8,
                     label="Garrick (linear theory)")
        axT.legend(loc="lower right")
    for a, lab, txt in ((axT, r"$C_T/DC$", "(a)"), (axP, r"$C_P/DC$", "(b)")):
        a.set_xlabel(r"$k$")
        a.set_ylabel(lab)
        a.set_xscale("log")
        _plain_log_ticks(a.xaxis, *_span(k[fit]))
        _label(a, txt)
    _li_legend(axP, Li[fit], loc="upper left")
    _dc_colorbar(fig, [axT, axP], DC[fit], fraction=0.04, pad=0.01)
    RU = _v(sc, "R_U")
    _ratio_panel(axR, DC[fit], RU[fit], A[fit], Li[fit], band=0.03, ylabel=r"$R_U = \bar{U}_{scale}/\bar{U}_{sim}$",
                 band_label="seed: within 3 %")
    worst = float(np.nanmax(np.abs(RU[fit] - 1))) if fit.any() else np.nan
    _label(axR, f"(c)  max $|R_U - 1|$ = {worst:.3f}")
    _note(fig, [resolution_note(int(sc.attrs.get("reference_N", 150)),
                                 int(sc.attrs.get("reference_N_step", 150)))])
    return fig


def _ratio_panel(ax, DC, R, A, Li, band, ylabel, band_label):
    ax.axhspan(1 - band, 1 + band, color="0.9", lw=0, zorder=0, label=band_label)
    ax.axhline(1.0, color="0.4", lw=0.6)
    # small horizontal offsets per A* so that points at the same DC do not hide each other
    As = np.unique(A)
    off = {a: (j - (len(As) - 1) / 2) * 0.012 for j, a in enumerate(As)}
    for li in np.unique(Li):
        for a in As:
            g = np.isclose(Li, li) & np.isclose(A, a)
            ax.plot(DC[g] + off[a], R[g], ls="none", marker=li_marker(li), color=astar_color(a),
                    ms=3.5, mec="0.15", mew=0.3)
    ax.set_xlabel("duty cycle DC")
    ax.set_ylabel(ylabel)
    h1 = _astar_legend(ax, A, loc="upper left", ncol=len(As), columnspacing=1.0)
    ax.add_artist(h1)
    handles = [Line2D([], [], ls="none", marker=li_marker(v), mfc="0.6", mec="0.2", mew=0.5,
                      label=f"Li = {v:g}") for v in np.unique(Li)]
    handles.append(matplotlib.patches.Patch(color="0.9", label=band_label))
    ax.legend(handles=handles, loc="lower left", ncol=len(handles), columnspacing=1.0)
    vals = R[np.isfinite(R)]
    lo = min(vals.min(), 1 - band) if vals.size else 1 - band
    hi = max(vals.max(), 1 + band) if vals.size else 1 + band
    span = hi - lo
    ax.set_ylim(lo - 0.3 * span, hi + 0.3 * span)


@_styled
def scaling_vs_simulation_figure(scaling):
    """Seed fig. ``Scaling_vs_simulation``: C_P/DC over (phi1, phi2) (a) in 3-D with the fitted
    plane, (b) edge-on (against c3 + c4 phi1 + c5 phi2), (c) R_CoT vs DC (seed: within 18 %)."""
    sc = scaling
    fit = _v(sc, "in_fit") == 1
    p1, p2, CPb = _v(sc, "phi1")[fit], _v(sc, "phi2")[fit], _v(sc, "C_P_burst")[fit]
    DC, Li, A = _v(sc, "DC")[fit], _v(sc, "Li")[fit], _v(sc, "A_star")[fit]
    c3, c4, c5 = (float(sc[c]) for c in ("c3", "c4", "c5"))
    fig = Figure(figsize=(WIDTH, 4.9), layout="constrained")
    gs = fig.add_gridspec(2, 2, height_ratios=[1.2, 1])
    ax3 = fig.add_subplot(gs[0, 0], projection="3d")
    axE = fig.add_subplot(gs[0, 1])
    axR = fig.add_subplot(gs[1, :])
    cols = [dc_color(d) for d in DC]
    ax3.scatter(p1, p2, CPb, c=cols, s=8, depthshade=False, edgecolors="0.15", linewidths=0.2)
    if p1.size:
        g1 = np.linspace(p1.min(), p1.max(), 12)
        g2 = np.linspace(p2.min(), p2.max(), 12)
        G1, G2 = np.meshgrid(g1, g2)
        ax3.plot_surface(G1, G2, c3 + c4 * G1 + c5 * G2, color="0.6", alpha=0.25, lw=0,
                         shade=False)
        ax3.plot_wireframe(G1, G2, c3 + c4 * G1 + c5 * G2, color="0.5", lw=0.2, rstride=3,
                           cstride=3)
    ax3.set_xlabel(r"$\phi_1$", labelpad=-6)
    ax3.set_ylabel(r"$\phi_2$", labelpad=-6)
    ax3.tick_params(pad=-3, labelsize=6)
    ax3.view_init(elev=20, azim=-60)
    ax3.set_title(r"(a)  $C_P/DC$ over $(\phi_1, \phi_2)$", loc="left", fontsize=8)
    plane = c3 + c4 * p1 + c5 * p2
    _scatter_dc_li(axE, plane, CPb, DC, Li)
    if plane.size:
        lim = [min(plane.min(), CPb.min()), max(plane.max(), CPb.max())]
        axE.plot(lim, lim, "k-", lw=0.8, label="fitted plane (edge-on)")
    axE.set_xlabel(rf"$c_3 + c_4\phi_1 + c_5\phi_2$ ($c_3$={c3:.2f}, $c_4$={c4:.2f}, $c_5$={c5:.2f})",
                   fontsize=6.5)
    axE.set_ylabel(r"$C_P/DC$")
    axE.legend(loc="upper left")
    _label(axE, "(b)")
    _dc_colorbar(fig, [axE], DC, fraction=0.06, pad=0.01)
    RC_ = _v(sc, "R_CoT")[fit]
    _ratio_panel(axR, DC, RC_, A, Li, band=0.18,
                 ylabel=r"$R_{CoT} = CoT_{scale}/CoT_{sim}$", band_label="seed: within 18 %")
    worst = float(np.nanmax(np.abs(RC_ - 1))) if RC_.size else np.nan
    _label(axR, f"(c)  max $|R_{{CoT}} - 1|$ = {worst:.3f}")
    _note(fig, [resolution_note(int(sc.attrs.get("reference_N", 150)),
                                 int(sc.attrs.get("reference_N_step", 150)))])
    return fig

