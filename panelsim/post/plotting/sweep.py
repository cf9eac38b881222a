"""Figures of the sweep's performance: cost of transport vs speed (seed fig. ``performance``) and
the mechanism behind the duty-cycle trends (``mechanism``).

Sweep-based figures use the converged cases at the sweep's reference resolution
(:func:`panelsim.study.scaling.reference_mask`); the normalised quantities (CoT-hat, eta-hat, the
optimal DC) follow docs/method.md §8.3.
"""
from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from ...study.scaling import ct_cont
from .scaling_laws import _k_curve
from .style import (WIDTH, _aligned, _astar_legend, _fit_mask, _label, _loglog_axes, _note, _plain_log_ticks,
                    _range_text, _span, _styled, _v, astar_color, dc_color, pick, resolution_note)

__all__ = ["performance_figure", "mechanism_figure"]


@_styled
def performance_figure(sweep, normalised, Li=0.4, A_star=0.7, Li_panels=(0.04, 0.08, 0.4)):
    """Seed fig. ``performance``: (a) CoT vs Ubar (log-log) of the continuous f-sweep and the
    intermittent DC-sweep (f = 1 Hz) at Li, A*, with a slope-2 reference; (b-d) CoT-hat vs Ubar
    for each Li, one curve per A* (DC = 1 at f = 1 Hz is CoT-hat = 1; open: extrapolated)."""
    ok, N, N_step = _fit_mask(sweep)
    notes = [resolution_note(N, N_step)]
    fig = Figure(figsize=(WIDTH, 4.9), layout="constrained")
    axs = fig.subplots(2, 2)
    ax = axs[0, 0]
    m, ch, nt = pick(sweep, ok, order=("Li", "A_star"), what="(a) ", Li=Li, A_star=A_star)
    notes += nt
    DC, f = _v(sweep, "DC"), _v(sweep, "f")
    U, CoT = _v(sweep, "U_mean"), _v(sweep, "CoT")
    cont = m & np.isclose(DC, 1.0)
    order = np.argsort(U[cont])
    ax.plot(U[cont][order], CoT[cont][order], "o-", color="k", mfc="w", ms=4,
            label=r"continuous, DC = 1, $f$ = " + _range_text(f[cont]) + " Hz")
    mi, chf, nt = pick(sweep, m & (DC < 1 - 1e-9), order=("f",), what="(a) ", f=1.0)
    notes += nt
    f1 = chf.get("f", 1.0)
    inter = mi | (cont & np.isclose(f, f1))
    o = np.argsort(-DC[inter])
    ax.plot(U[inter][o], CoT[inter][o], "-", color="0.55", lw=0.8, zorder=1)
    for u, c, d in zip(U[inter][o], CoT[inter][o], DC[inter][o]):
        ax.plot(u, c, "s", color=dc_color(d), ms=4.5, zorder=3)
    ax.plot([], [], "s-", color="0.55", mfc=dc_color(0.5), mec=dc_color(0.5),
            label=f"intermittent, f = {f1:g} Hz, DC = " + _range_text(DC[inter]))
    if cont.sum() >= 2:
        u0 = np.exp(np.mean(np.log(U[cont])))
        c0 = np.exp(np.mean(np.log(CoT[cont])))
        uu = np.array([U[m].min() * 0.9, U[m].max() * 1.1])
        ax.plot(uu, c0 * (uu / u0) ** 2 * 0.6, "--", color="0.4", lw=0.7, label="slope 2")
    _loglog_axes(ax)
    _plain_log_ticks(ax.xaxis, *_span(U[m]))
    _plain_log_ticks(ax.yaxis, *_span(np.concatenate([CoT[m], ax.lines[-1].get_ydata()])))
    ax.set_xlabel(r"$\bar{U}$ (m s$^{-1}$)")
    ax.set_ylabel(r"$CoT$ (J kg$^{-1}$ m$^{-1}$)")
    ax.legend(loc="upper left", fontsize=6)
    _label(ax, f"(a)  Li = {ch.get('Li', Li):g}, A* = {ch.get('A_star', A_star):g}")

    nm = normalised
    valid = _v(nm, "valid") == 1 if "valid" in nm else np.isfinite(_v(nm, "CoT_hat"))
    Lis_avail = np.unique(_v(nm, "Li")[valid]) if valid.any() else np.array([])
    panels = list(axs.ravel()[1:])
    # the seed's three Li when present, else whatever the data hold
    want = [li for li in Li_panels if np.any(np.isclose(Lis_avail, li))]
    extra = [li for li in Lis_avail if not np.any(np.isclose(want, li))]
    shown = (want + extra)[:3]
    missing = [li for li in Li_panels if not np.any(np.isclose(Lis_avail, li))]
    if missing:
        notes.append("(b-d) no data for Li = " + ", ".join(f"{v:g}" for v in missing))
    nU, nC, nA = _v(nm, "U_mean"), _v(nm, "CoT_hat"), _v(nm, "A_star")
    nLi, nDC = _v(nm, "Li"), _v(nm, "DC")
    ex = _v(nm, "extrapolated") == 1 if "extrapolated" in nm else np.zeros(nU.shape, bool)
    sLi, sA = _v(sweep, "Li"), _v(sweep, "A_star")
    letters = "bcd"
    for k, ax in enumerate(panels):
        if k >= len(shown):
            ax.set_axis_off()
            continue
        li = shown[k]
        for a in np.unique(nA[valid & np.isclose(nLi, li)]):
            g = valid & np.isclose(nLi, li) & np.isclose(nA, a)
            uu, cc, dd, ee = list(nU[g]), list(nC[g]), list(nDC[g]), list(ex[g])
            c1 = ok & np.isclose(sLi, li) & np.isclose(sA, a) & np.isclose(DC, 1.0) \
                & np.isclose(f, f1)
            if c1.any():
                uu.append(float(U[c1][0]))
                cc.append(1.0)
                dd.append(1.0)
                ee.append(False)
            o = np.argsort(dd)
            uu, cc, ee = np.array(uu)[o], np.array(cc)[o], np.array(ee)[o]
            col = astar_color(a)
            ax.plot(uu, cc, "-", color=col, lw=0.9)
            ax.plot(uu[~ee], cc[~ee], "o", color=col, ms=3.2)
            ax.plot(uu[ee], cc[ee], "o", mfc="w", mec=col, ms=3.2)
        ax.axhline(1.0, color="0.4", lw=0.6, ls="--")
        ax.set_xlabel(r"$\bar{U}$ (m s$^{-1}$)")
        ax.set_ylabel(r"$\widehat{CoT}$")
        _label(ax, f"({letters[k]})  Li = {li:g}")
        if k == 0:
            _astar_legend(ax, np.unique(nA[valid]), loc="best", ncol=1)
    if ex[valid].any():
        notes.append("open symbols: CoT_cont extrapolated beyond the continuous sweep's speeds")
    _note(fig, notes)
    return fig


# --------------------------------------------------------------------------------------------
# mechanism
# --------------------------------------------------------------------------------------------
@_styled
def mechanism_figure(sweep, scaling, normalised, Li=0.08, A_star=0.7,
                     highlight=((0.04, 0.7), (0.4, 0.3)), highlight_DC=(1.0, 0.2), f=1.0):
    """Seed fig. ``mechanism``: (a) St and k vs DC and (b) phi1, phi2 vs DC at Li, A*, f;
    (c) C_T/DC vs k and (d) C_P/DC vs c3 + c4 phi1 + c5 phi2 for every case, two swimmers marked
    at DC = highlight_DC (circle -> square; filled: first, open: second); (e) CoT-hat and
    (f) eta-hat vs DC at Li, one curve per A*, the optimal DC marked by black circles."""
    sweep = _aligned(sweep, scaling)
    ok, N, N_step = _fit_mask(sweep)
    notes = [resolution_note(N, N_step)]
    sc, nm = scaling, normalised
    fig = Figure(figsize=(WIDTH, 6.6), layout="constrained")
    axs = fig.subplots(3, 2)
    DC, k, St = _v(sweep, "DC"), _v(sweep, "k"), _v(sweep, "St")
    p1, p2 = _v(sc, "phi1"), _v(sc, "phi2")
    m, ch, nt = pick(sweep, ok, order=("Li", "A_star", "f"), what="(a, b) ", Li=Li, A_star=A_star, f=f)
    notes += nt
    o = np.argsort(DC[m])
    ax = axs[0, 0]
    ax.plot(DC[m][o], k[m][o], "o-", color="k", ms=3.5, label=r"$k$")
    ax.plot(DC[m][o], St[m][o], "s--", color="0.45", ms=3.5, label=r"$St$")
    ax.set_xlabel("DC")
    ax.set_ylabel(r"$k$, $St$")
    ax.legend()
    _label(ax, f"(a)  Li = {ch.get('Li', Li):g}, A* = {ch.get('A_star', A_star):g}")
    ax = axs[0, 1]
    ax.plot(DC[m][o], p1[m][o], "o-", color="k", ms=3.5, label=r"$\phi_1$ (shear layer)")
    ax.plot(DC[m][o], p2[m][o], "s--", color="0.45", ms=3.5, label=r"$\phi_2$ (vortex proximity)")
    ax.set_xlabel("DC")
    ax.set_ylabel(r"$\phi_1$, $\phi_2$")
    ax.legend()
    _label(ax, "(b)")

    fit = _v(sc, "in_fit") == 1
    CTb, CPb = _v(sc, "C_T_burst"), _v(sc, "C_P_burst")
    c1, c2 = float(sc["c1"]), float(sc["c2"])
    c3, c4, c5 = (float(sc[c]) for c in ("c3", "c4", "c5"))
    plane = c3 + c4 * p1 + c5 * p2
    axC, axD = axs[1, 0], axs[1, 1]
    for a, x, y in ((axC, k, CTb), (axD, plane, CPb)):
        a.scatter(x[fit], y[fit], c=[dc_color(d) for d in DC[fit]], s=7, alpha=0.55, lw=0)
    if fit.any():
        kk = _k_curve(k[fit])
        axC.plot(kk, ct_cont(kk, c1, c2), "k-", lw=0.8)
        lim = [np.nanmin(plane[fit]), np.nanmax(plane[fit])]
        axD.plot(lim, lim, "k-", lw=0.8)
    axC.set_xscale("log")
    _plain_log_ticks(axC.xaxis, *_span(k[fit]))
    axC.set_xlabel(r"$k$")
    axC.set_ylabel(r"$C_T/DC$")
    axD.set_xlabel(r"$c_3 + c_4\phi_1 + c_5\phi_2$")
    axD.set_ylabel(r"$C_P/DC$")
    _label(axC, "(c)")
    _label(axD, "(d)")
    legend = []
    for j, pair in enumerate(highlight or []):
        li_h, a_h = (pair["Li"], pair["A_star"]) if isinstance(pair, dict) else pair
        filled = j == 0
        pts, subs = [], []
        for d in highlight_DC:
            mh, chh, nth = pick(sweep, fit & ok, order=("Li", "A_star", "f", "DC"),
                                Li=li_h, A_star=a_h, f=f, DC=d)
            subs += [n.split(" (")[0] + " for " + n.split("(seed ")[1].split(":")[0]
                     for n in nth if "(seed " in n]
            idx = np.nonzero(mh)[0]
            pts.append((int(idx[0]) if idx.size else None, chh))
        if subs:
            notes.append(f"(c, d) swimmer {j + 1} nearest available: " + ", ".join(dict.fromkeys(subs)))
        (i0, ch0), (i1, ch1) = pts
        ls = "-" if filled else "--"
        for a, x, y in ((axC, k, CTb), (axD, plane, CPb)):
            for i, mk in ((i0, "o"), (i1, "s")):
                if i is not None:
                    a.plot(x[i], y[i], mk, ms=6.5, mfc="k" if filled else "none", mec="k",
                           mew=1.0, zorder=5)
            if i0 is not None and i1 is not None and i0 != i1:
                a.annotate("", xy=(x[i1], y[i1]), xytext=(x[i0], y[i0]), zorder=4,
                           arrowprops=dict(arrowstyle="->", ls=ls, lw=0.8, color="k",
                                           shrinkA=4, shrinkB=4))
        if i0 is not None and i1 is not None and i0 != i1:
            dT = 100 * (CTb[i1] / CTb[i0] - 1)
            dP = 100 * (CPb[i1] / CPb[i0] - 1)
            legend.append(Line2D([], [], color="k", ls=ls, marker="o", mfc="k" if filled else "none",
                                 label=f"Li = {ch0.get('Li', li_h):g}, A* = {ch0.get('A_star', a_h):g}: "
                                       f"DC {ch0.get('DC', 1):g}$\\to${ch1.get('DC', 0.2):g}, "
                                       f"$C_T/DC$ {dT:+.1f} %, $C_P/DC$ {dP:+.1f} %"))
    if legend:
        axs[0, 0].figure.legend(handles=legend, loc="outside lower center", ncol=1, fontsize=6.5)

    valid = _v(nm, "valid") == 1 if "valid" in nm else np.isfinite(_v(nm, "CoT_hat"))
    mn, chn, ntn = pick(nm, valid, order=("Li",), what="(e, f) ", Li=Li)
    notes += ntn
    nA, nDC = _v(nm, "A_star"), _v(nm, "DC")
    axE, axF = axs[2, 0], axs[2, 1]
    li_used = chn.get("Li", Li)
    for a in np.unique(nA[mn]):
        g = mn & np.isclose(nA, a)
        d = np.concatenate([nDC[g], [1.0]])
        o = np.argsort(d)
        col = astar_color(a)
        axE.plot(d[o], np.concatenate([_v(nm, "CoT_hat")[g], [1.0]])[o], "o-", color=col, ms=3,
                 label=f"A* = {a:g}")
        axF.plot(d[o], np.concatenate([_v(nm, "eta_hat")[g], [1.0]])[o], "o-", color=col, ms=3)
    if "DC_opt" in nm and mn.any():
        gi = int(np.argmin(np.abs(_v(nm, "Li_grid") - li_used)))
        for b, a in enumerate(_v(nm, "A_star_grid")):
            dopt = float(nm["DC_opt"].values[gi, b])
            if np.isfinite(dopt):
                axE.plot(dopt, float(nm["CoT_hat_min"].values[gi, b]), "o", ms=7, mfc="none",
                         mec="k", mew=1.2, zorder=5)
                axF.plot(dopt, float(nm["eta_hat_at_opt"].values[gi, b]), "o", ms=7, mfc="none",
                         mec="k", mew=1.2, zorder=5)
    for a, lab, txt in ((axE, r"$\widehat{CoT}$", "(e)"), (axF, r"$\hat{\eta}$", "(f)")):
        a.axhline(1.0, color="0.4", lw=0.6, ls="--")
        a.set_xlabel("DC")
        a.set_ylabel(lab)
        _label(a, f"{txt}  Li = {li_used:g}" if txt == "(e)" else txt)
    axE.legend(loc="best", ncol=2)
    _note(fig, notes)
    return fig

