"""Figures of the seed (Akoz & Moored 2018) from the study's netCDF results.

Every ``*_figure`` function takes xarray Datasets (per-case files, ``sweep.nc``, ``scaling.nc``,
``normalised.nc``, or sampled flow fields) and returns a :class:`matplotlib.figure.Figure`. Nothing
here simulates, shows a window or touches pyplot's global state: figures are built on
``matplotlib.figure.Figure`` directly and written with :func:`save_figure`.

Conventions shared by all figures (so that they read as one set):

* colour per duty cycle: :func:`dc_color` (plasma from DC = 0.2 to 0.9, black for the continuous
  swimmer DC = 1); colour per amplitude: :func:`astar_color`; marker per Lighthill number:
  :func:`li_marker`;
* ``WIDTH`` = 5.5 in (a journal text width) with 8 pt text;
* sweep-based figures use the converged cases at the sweep's reference resolution
  (:func:`panelsim.scaling.reference_mask`). When the seed's Li / A* / DC / f is absent from the
  data the nearest available value is used and a note on the figure says so (:func:`pick`).

Flow fields are sampled from stored wake snapshots (``panelsim.flowfield``) on a grid fixed to the
swimmer: x is measured from the leading edge, in chords, positive downstream (the swimmer moves
toward -x); :func:`vorticity_field` and :func:`mean_velocity_field` return them as Datasets.
"""
from __future__ import annotations

import functools
import json
import math
from fractions import Fraction
from pathlib import Path

import matplotlib
import numpy as np
import xarray as xr
from matplotlib import colors as mcolors
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.path import Path as MplPath

__all__ = [
    "WIDTH", "RC", "dc_color", "astar_color", "li_marker", "save_figure", "pick",
    "velocity_figure", "thrust_over_cycle_figure", "performance_figure", "ct_cp_unscaled_figure",
    "ct_and_cp_figure", "scaling_vs_simulation_figure", "mechanism_figure",
    "discretisation_figure", "snapshot_fractions", "snapshot_index", "vorticity_field",
    "mean_velocity_field", "vorticity_panels_figure", "generic_flow_field_figure",
    "dc_similarity_figure", "average_jet_figure", "fraction_label",
]

WIDTH = 5.5            # inches: a journal text width at 8 pt text
RC = {
    "font.size": 8, "axes.labelsize": 8, "axes.titlesize": 8, "legend.fontsize": 6.5,
    "xtick.labelsize": 7, "ytick.labelsize": 7, "lines.linewidth": 1.1, "lines.markersize": 4,
    "axes.linewidth": 0.6, "xtick.major.width": 0.6, "ytick.major.width": 0.6,
    "xtick.direction": "in", "ytick.direction": "in", "xtick.top": True, "ytick.right": True,
    "legend.frameon": False, "legend.handlelength": 1.6, "mathtext.fontset": "dejavusans",
    "axes.titlelocation": "left", "figure.constrained_layout.use": False, "pdf.fonttype": 42,
}
NOTE_STYLE = {"fontsize": 6.5, "color": "0.35"}
SEED_RESOLUTION = (150, 150)

_A_PALETTE = {0.3: "#0072B2", 0.4: "#56B4E9", 0.5: "#009E73", 0.6: "#E69F00", 0.7: "#D55E00"}
_LI_MARKERS = {0.04: "o", 0.08: "s", 0.4: "^"}
_MORE_MARKERS = ("D", "v", "P", "X", "<", ">")
_VORTICITY_CMAP = "RdBu_r"
_VELOCITY_CMAP = "PuOr_r"


def _styled(func):
    """Build the figure under the shared rc settings (fonts, ticks)."""
    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        with matplotlib.rc_context(RC):
            return func(*args, **kwargs)
    return wrapper


# --------------------------------------------------------------------------------------------
# colours, markers, output
# --------------------------------------------------------------------------------------------
def dc_color(DC):
    """Colour of a duty cycle: plasma from DC = 0.2 (purple) to 0.9 (orange); black for DC = 1."""
    DC = float(DC)
    if DC >= 1.0 - 1e-9:
        return (0.0, 0.0, 0.0, 1.0)
    x = float(np.clip((DC - 0.2) / 0.7, 0.0, 1.0))
    return matplotlib.colormaps["plasma"](0.08 + 0.77 * x)


def astar_color(A_star):
    """Colour of an amplitude A* (Okabe-Ito for the seed's 0.3 ... 0.7, a colormap otherwise)."""
    A_star = float(A_star)
    for a, c in _A_PALETTE.items():
        if abs(a - A_star) < 1e-6:
            return c
    return matplotlib.colormaps["viridis"](float(np.clip((A_star - 0.2) / 0.6, 0, 0.9)))


def li_marker(Li):
    """Marker of a Lighthill number (circle, square, triangle for the seed's 0.04, 0.08, 0.4)."""
    Li = float(Li)
    for v, m in _LI_MARKERS.items():
        if abs(v - Li) < 1e-9:
            return m
    return _MORE_MARKERS[int(abs(round(math.log(Li) * 7))) % len(_MORE_MARKERS)]


def _dc_colorbar(fig, axes, DCs, **kw):
    """A discrete colour bar of the duty cycles present (the same colours as dc_color)."""
    DCs = np.unique(np.round(np.asarray(DCs, float), 6))
    cmap = mcolors.ListedColormap([dc_color(d) for d in DCs])
    edges = np.concatenate([[DCs[0] - 0.05], 0.5 * (DCs[1:] + DCs[:-1]), [DCs[-1] + 0.05]])
    norm = mcolors.BoundaryNorm(edges, cmap.N)
    sm = matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap)
    cb = fig.colorbar(sm, ax=axes, ticks=DCs, **kw)
    cb.set_label("duty cycle DC")
    cb.set_ticklabels([f"{d:g}" for d in DCs])
    cb.ax.tick_params(length=0)
    return cb


def _li_legend(ax, Lis, loc="best", **kw):
    handles = [Line2D([], [], ls="none", marker=li_marker(v), mfc="0.6", mec="0.2", mew=0.5,
                      label=f"Li = {v:g}") for v in sorted(set(np.round(Lis, 6)))]
    return ax.legend(handles=handles, loc=loc, **kw)


def _astar_legend(ax, As, loc="best", title=None, **kw):
    handles = [Line2D([], [], color=astar_color(a), marker="o", ms=3, label=f"A* = {a:g}")
               for a in sorted(set(np.round(As, 6)))]
    return ax.legend(handles=handles, loc=loc, title=title, **kw)


def save_figure(fig, paths, dpi=300):
    """Write ``fig`` to every path in ``paths`` (format from the suffix: .png, .pdf, ...)."""
    if isinstance(paths, (str, Path)):
        paths = [paths]
    for p in paths:
        p = Path(p)
        p.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(p, dpi=dpi, bbox_inches="tight", pad_inches=0.03,
                    metadata={"Creator": "panelsim.plotting"} if p.suffix == ".png" else None)
    return [str(p) for p in paths]


def _note(fig, notes):
    """Notes on the figure (substitutions, resolution), as a small suptitle."""
    notes = [n for n in dict.fromkeys(notes or []) if n]
    if notes:
        fig.suptitle("; ".join(notes), **NOTE_STYLE, ha="left", x=0.01, wrap=True)


def _label(ax, text):
    ax.set_title(text, loc="left", fontsize=8)


# --------------------------------------------------------------------------------------------
# data helpers
# --------------------------------------------------------------------------------------------
def _v(ds, name):
    return np.asarray(ds[name].values, dtype=float)


def _case(ds):
    """Inputs of a per-case file (from its case_json attribute, else its scalar coordinates)."""
    if "case_json" in ds.attrs:
        return json.loads(ds.attrs["case_json"])
    return {k: float(ds[k]) for k in ("Li", "A_star", "DC", "f", "chord", "rho", "N", "N_step")
            if k in ds.variables}


def _aligned(sweep, scaling):
    """``sweep`` in the case order of ``scaling`` (scaling.nc is built from sweep.nc)."""
    if "case" in sweep.dims and "case" in scaling.dims:
        ids = [str(c) for c in scaling["case"].values]
        if [str(c) for c in sweep["case"].values] != ids:
            return sweep.sel(case=scaling["case"].values)
    return sweep


def _fit_mask(sweep):
    """Converged cases at the reference resolution, and that resolution."""
    from .scaling import reference_mask
    mask, N, N_step = reference_mask(sweep)
    ok = mask & np.isfinite(_v(sweep, "U_mean"))
    return ok, N, N_step


def _resolution_note(N, N_step):
    if (int(N), int(N_step)) != SEED_RESOLUTION:
        return f"low resolution: N = {int(N)}, N_step = {int(N_step)} (seed 150, 150)"
    return ""


def pick(ds, mask, order=("Li", "A_star", "f", "DC"), what="", **targets):
    """Narrow ``mask`` (over ``case``) to the nearest available value of each target, in order.

    Returns (mask, chosen, notes): ``chosen`` maps each name to the value used and ``notes`` says
    where it differs from the requested one ("Li = 0.08 (seed 0.04: nearest available)").
    """
    mask = np.asarray(mask, bool).copy()
    chosen, notes = {}, []
    for name in order:
        if name not in targets or targets[name] is None:
            continue
        want = float(targets[name])
        vals = _v(ds, name)
        avail = np.unique(vals[mask & np.isfinite(vals)])
        if avail.size == 0:
            notes.append(f"{what}no data for {name} = {want:g}")
            return mask & False, chosen, notes
        scale = np.log if name in ("Li", "f") and np.all(avail > 0) and want > 0 else (lambda x: x)
        got = float(avail[np.argmin(np.abs(scale(avail) - scale(want)))])
        if not math.isclose(got, want, rel_tol=1e-6, abs_tol=1e-9):
            notes.append(f"{what}{_pretty(name)} = {got:g} (seed {want:g}: nearest available)")
        chosen[name] = got
        mask &= np.isclose(vals, got, rtol=1e-6, atol=1e-9)
    return mask, chosen, notes


def _pretty(name):
    return {"A_star": "A*", "N_step": "N_step"}.get(name, name)


def _loglog_axes(ax):
    ax.set_xscale("log")
    ax.set_yscale("log")


def _plain_log_ticks(axis, lo=None, hi=None):
    """Plain numbers (0.2, 0.5, 1, 2) on a log axis; more ticks per decade on short ranges."""
    if lo is None or hi is None:
        lo, hi = axis.get_view_interval()
    decades = math.log10(hi / lo) if lo > 0 and hi > lo else 3.0
    subs = ((1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0) if decades < 0.6 else (1.0, 2.0, 3.0, 5.0)
            if decades < 1.2 else (1.0, 2.0, 5.0) if decades < 2.5 else (1.0,))
    axis.set_major_locator(matplotlib.ticker.LogLocator(base=10, subs=subs))
    axis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
    axis.set_minor_locator(matplotlib.ticker.LogLocator(base=10, subs=np.arange(1, 10)))
    axis.set_minor_formatter(matplotlib.ticker.NullFormatter())


# --------------------------------------------------------------------------------------------
# time series: velocity, thrust_over_cycle
# --------------------------------------------------------------------------------------------
def _period(case):
    return 1.0 / (float(case["f"]) * float(case["DC"]))


def _last_cycle(ds):
    """(t/T_cycle within the last full averaging cycle, index slice) of a per-case file."""
    case = _case(ds)
    T = _period(case)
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
    runs = sorted(runs, key=lambda d: -float(_case(d)["DC"]))
    fig = Figure(figsize=(WIDTH, 1.9 + 1.05 * len(runs)), layout="constrained")
    gs = fig.add_gridspec(1 + len(runs), 1, height_ratios=[1.6] + [1.0] * len(runs))
    ax = fig.add_subplot(gs[0])
    case0 = _case(runs[0])
    for ds in runs:
        c = _case(ds)
        T = _period(c)
        ax.plot(ds.time.values / T, ds.U.values, color=dc_color(c["DC"]), lw=0.7,
                label=f"DC = {c['DC']:g}, $\\bar{{U}}$ = {float(ds.U_mean):.3f} m s$^{{-1}}$")
    ax.set_xlabel(r"$t/T_{cyc}$")
    ax.set_ylabel(r"$U$ (m s$^{-1}$)")
    ax.set_xlim(0, None)
    ax.legend(loc="lower right")
    _label(ax, f"(a)  Li = {case0['Li']:g}, A* = {case0['A_star']:g}, f = {case0['f']:g} Hz")
    axes = []
    for j, ds in enumerate(runs):
        c = _case(ds)
        a = fig.add_subplot(gs[1 + j], sharex=axes[0] if axes else None)
        x, sel = _last_cycle(ds)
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
    runs = sorted(runs, key=lambda d: -float(_case(d)["DC"]))
    fig = Figure(figsize=(WIDTH, 3.9), layout="constrained")
    axT, axP = fig.subplots(2, 1, sharex=True)
    for ds in runs:
        c = _case(ds)
        A = c["A_star"] * c["chord"]
        q = c["rho"] * c["chord"] * c["f"] ** 2 * A ** 2
        x, sel = _last_cycle(ds)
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
    c = _case(runs[0])
    _label(axT, f"(a)  Li = {c['Li']:g}, A* = {c['A_star']:g}, f = {c['f']:g} Hz")
    _label(axP, "(b)")
    _note(fig, notes)
    return fig


# --------------------------------------------------------------------------------------------
# performance
# --------------------------------------------------------------------------------------------
@_styled
def performance_figure(sweep, normalised, Li=0.4, A_star=0.7, Li_panels=(0.04, 0.08, 0.4)):
    """Seed fig. ``performance``: (a) CoT vs Ubar (log-log) of the continuous f-sweep and the
    intermittent DC-sweep (f = 1 Hz) at Li, A*, with a slope-2 reference; (b-d) CoT-hat vs Ubar
    for each Li, one curve per A* (DC = 1 at f = 1 Hz is CoT-hat = 1; open: extrapolated)."""
    ok, N, N_step = _fit_mask(sweep)
    notes = [_resolution_note(N, N_step)]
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


def _span(vals):
    vals = np.asarray(vals, float)
    vals = vals[np.isfinite(vals) & (vals > 0)]
    return (float(vals.min()), float(vals.max())) if vals.size else (0.1, 1.0)


def _range_text(vals):
    vals = np.unique(np.round(np.asarray(vals, float), 6))
    if vals.size == 0:
        return "-"
    if vals.size == 1:
        return f"{vals[0]:g}"
    return f"{vals.min():g}-{vals.max():g}"


# --------------------------------------------------------------------------------------------
# scaling: Ct_Cp_unscaled, Ct_and_Cp, Scaling_vs_simulation
# --------------------------------------------------------------------------------------------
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
    _note(fig, [_resolution_note(N, N_step)])
    return fig


def _k_curve(k):
    lo, hi = np.nanmin(k), np.nanmax(k)
    return np.geomspace(lo * 0.9, hi * 1.1, 200)


@_styled
def ct_and_cp_figure(sweep, scaling):
    """Seed fig. ``Ct_and_Cp``: (a) C_T/DC vs k with the fitted c1 - c2 w(k) (and Garrick's
    theory); (b) C_P/DC vs k; (c) R_U = U_scale/U_sim vs DC (seed: within 3 %)."""
    from .scaling import ct_cont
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
    _note(fig, [_resolution_note(int(sc.attrs.get("reference_N", 150)),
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
    _note(fig, [_resolution_note(int(sc.attrs.get("reference_N", 150)),
                                 int(sc.attrs.get("reference_N_step", 150)))])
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
    from .scaling import ct_cont
    sweep = _aligned(sweep, scaling)
    ok, N, N_step = _fit_mask(sweep)
    notes = [_resolution_note(N, N_step)]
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


# --------------------------------------------------------------------------------------------
# discretisation
# --------------------------------------------------------------------------------------------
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


# --------------------------------------------------------------------------------------------
# flow fields
# --------------------------------------------------------------------------------------------
def fraction_label(x, max_den=40):
    """1/20, 1/5, 3/5, 1 ... for t/T fractions."""
    fr = Fraction(float(x)).limit_denominator(max_den)
    return f"{fr.numerator}" if fr.denominator == 1 else f"{fr.numerator}/{fr.denominator}"


def snapshot_fractions(ds):
    """t/T_cycle of every snapshot within its cycle (the snapshot cycle follows the last one)."""
    if "snapshot_fraction" in ds:
        return np.asarray(ds["snapshot_fraction"].values, float)
    T = _period(_case(ds))
    n = int(ds.sizes["cycle"])
    return np.asarray(ds["snapshot_time"].values, float) / T - n


def snapshot_index(ds, fraction):
    """Index of the snapshot closest to t/T_cycle = fraction."""
    return int(np.argmin(np.abs(snapshot_fractions(ds) - float(fraction))))


def _grid(window, spacing):
    x0, x1, z0, z1 = (float(v) for v in window)
    xs = np.arange(x0, x1 + 0.5 * spacing, spacing)
    zs = np.arange(z0, z1 + 0.5 * spacing, spacing)
    return xs, zs


def _body_rel(ds, i):
    from .flowfield import body_outline
    c = _case(ds)["chord"]
    xb, zb = body_outline(ds, i)
    return (np.asarray(xb) - float(ds.snapshot_x_le[i])) / c, np.asarray(zb) / c


def vorticity_field(ds, i, window=(-1, 22, -2.5, 2.5), spacing=0.025):
    """Wake vorticity (1/s) of snapshot i on a grid fixed to the swimmer.

    window = (x_min, x_max, z_min, z_max) in chords, x from the leading edge (downstream +),
    spacing in chords. Only blobs within 12 core radii of the window contribute (the Krasny
    vorticity decays like r^-4: beyond that it is < 1e-4 of a blob's peak).
    Returns a Dataset with ``omega`` (z, x), the body outline (``x_body``, ``z_body``) and attrs.
    """
    from .flowfield import blob_vorticity
    case = _case(ds)
    c = case["chord"]
    delta = case["delta"] * c
    xs, zs = _grid(window, spacing)
    xle = float(ds.snapshot_x_le[i])
    X, Z = np.meshgrid(xs * c + xle, zs * c)
    wx, wz, g = (np.asarray(ds[n].values[i], float) for n in ("wake_x", "wake_z", "wake_gamma"))
    keep = np.isfinite(wx)
    mrg = 12 * delta
    keep &= (wx >= X.min() - mrg) & (wx <= X.max() + mrg) & (wz >= Z.min() - mrg) & (wz <= Z.max() + mrg)
    om = blob_vorticity(X.ravel(), Z.ravel(), wx[keep], wz[keep], g[keep], delta).reshape(X.shape)
    xb, zb = _body_rel(ds, i)
    frac = float(snapshot_fractions(ds)[i])
    return xr.Dataset(
        {"omega": (("z", "x"), om, {"units": "s-1", "long_name": "vorticity (CCW positive)"}),
         "x_body": ("body_node", xb), "z_body": ("body_node", zb)},
        coords={"x": ("x", xs, {"units": "1", "long_name": "x / c from the leading edge"}),
                "z": ("z", zs, {"units": "1", "long_name": "z / c"})},
        attrs={"t_over_T_cycle": frac, "DC": float(case["DC"]), "f": float(case["f"]),
               "Li": float(case["Li"]), "A_star": float(case["A_star"]),
               "U_mean": float(ds.U_mean), "N": int(case["N"]), "N_step": int(case["N_step"]),
               "chord": float(c)})


def mean_snapshot_indices(ds, n=None):
    """Snapshots uniform in t/T_cycle (k/n, k = 1..n) for time averages; n from the file's
    ``n_mean_snapshots`` attribute when not given, else every snapshot."""
    fr = snapshot_fractions(ds)
    n = n or int(ds.attrs.get("n_mean_snapshots", 0))
    if not n:
        return np.arange(fr.size)
    want = np.arange(1, n + 1) / n
    idx = sorted({int(np.argmin(np.abs(fr - w))) for w in want})
    return np.array(idx)


def _inside_or_near(xq, zq, xb, zb, dist):
    """Points inside the closed outline (xb, zb) or within ``dist`` of it."""
    path = MplPath(np.column_stack([xb, zb]))
    pts = np.column_stack([xq.ravel(), zq.ravel()])
    inside = path.contains_points(pts)
    # distance to the outline, resampled so that segment gaps are < dist
    seg = np.hypot(np.diff(xb), np.diff(zb))
    nsub = np.maximum(1, np.ceil(seg / (0.5 * dist)).astype(int))
    rx = np.concatenate([np.linspace(xb[j], xb[j + 1], nsub[j], endpoint=False) for j in range(seg.size)])
    rz = np.concatenate([np.linspace(zb[j], zb[j + 1], nsub[j], endpoint=False) for j in range(seg.size)])
    near = np.zeros(pts.shape[0], bool)
    box = (pts[:, 0] > rx.min() - dist) & (pts[:, 0] < rx.max() + dist) & \
          (pts[:, 1] > rz.min() - dist) & (pts[:, 1] < rz.max() + dist)
    jj = np.nonzero(box)[0]
    for s in range(0, jj.size, 4096):
        q = jj[s:s + 4096]
        d2 = (pts[q, 0, None] - rx[None, :]) ** 2 + (pts[q, 1, None] - rz[None, :]) ** 2
        near[q] = d2.min(axis=1) < dist * dist
    return (inside | near).reshape(xq.shape)


def mean_velocity_field(ds, window=(-1, 12, -2.5, 2.5), spacing=0.025, indices=None,
                        body_margin=0.03):
    """Time-averaged streamwise fluid velocity (inertial frame, m/s) on a grid fixed to the
    swimmer, averaged over the snapshots ``indices`` (default: the uniform ones).

    Points covered by the body (or within ``body_margin`` chords of it) in any snapshot are
    masked (NaN): the swept region of the pitching foil.
    """
    from .flowfield import snapshot_velocity
    case = _case(ds)
    c = case["chord"]
    xs, zs = _grid(window, spacing)
    Xr, Zr = np.meshgrid(xs, zs)
    idx = mean_snapshot_indices(ds) if indices is None else np.asarray(indices, int)
    acc = np.zeros(Xr.shape)
    masked = np.zeros(Xr.shape, bool)
    for i in idx:
        xle = float(ds.snapshot_x_le[i])
        u, _ = snapshot_velocity(ds, int(i), Xr * c + xle, Zr * c)
        acc += u
        xb, zb = _body_rel(ds, int(i))
        masked |= _inside_or_near(Xr, Zr, xb, zb, body_margin)
    u_mean = acc / len(idx)
    u_mean[masked] = np.nan
    from .geometry import teardrop_nodes
    xb, zb = teardrop_nodes(case["N"], c, case["thickness"])      # the body at theta = 0
    xb, zb = np.asarray(xb) / c, np.asarray(zb) / c
    theta = np.asarray(ds.snapshot_theta.values, float)[idx]
    return xr.Dataset(
        {"u_mean": (("z", "x"), u_mean, {"units": "m s-1",
                                         "long_name": "time-averaged streamwise fluid velocity"}),
         "x_body": ("body_node", xb), "z_body": ("body_node", zb)},
        coords={"x": ("x", xs, {"units": "1", "long_name": "x / c from the leading edge"}),
                "z": ("z", zs, {"units": "1", "long_name": "z / c"})},
        attrs={"n_snapshots": int(len(idx)), "DC": float(case["DC"]), "f": float(case["f"]),
               "Li": float(case["Li"]), "A_star": float(case["A_star"]),
               "U_mean": float(ds.U_mean), "theta_max": float(np.max(np.abs(theta))),
               "N": int(case["N"]), "N_step": int(case["N_step"]), "chord": float(c)})


def _robust_max(arrays, q=99.7, frac=0.6):
    vals = np.concatenate([np.abs(np.asarray(a, float)).ravel() for a in arrays])
    vals = vals[np.isfinite(vals)]
    if vals.size == 0:
        return 1.0
    v = float(np.percentile(vals[vals > 0], q)) if np.any(vals > 0) else 1.0
    return max(frac * v, 1e-12)


def _field_panel(ax, field, var, cmap, vmax, body_color="0.25"):
    x, z = field["x"].values, field["z"].values
    dx = x[1] - x[0] if x.size > 1 else 1.0
    dz = z[1] - z[0] if z.size > 1 else 1.0
    data = np.ma.masked_invalid(field[var].values)
    im = ax.imshow(data, origin="lower", cmap=cmap, vmin=-vmax, vmax=vmax, interpolation="bilinear",
                   extent=(x[0] - dx / 2, x[-1] + dx / 2, z[0] - dz / 2, z[-1] + dz / 2),
                   aspect="equal", rasterized=True)
    if "x_body" in field:
        ax.fill(field["x_body"].values, field["z_body"].values, color=body_color, lw=0, zorder=3)
    ax.set_ylabel(r"$z/c$")
    return im


@_styled
def vorticity_panels_figure(fields, labels, vmax=None, notes=None, title=None):
    """Stacked vorticity panels with one colour scale (red: anticlockwise, blue: clockwise)."""
    n = len(fields)
    x, z = fields[0]["x"].values, fields[0]["z"].values
    aspect = (z[-1] - z[0]) / (x[-1] - x[0])
    h_panel = (WIDTH - 0.5) * aspect + 0.28
    fig = Figure(figsize=(WIDTH, n * h_panel + 0.75), layout="constrained")
    axs = np.atleast_1d(fig.subplots(n, 1, sharex=True))
    vmax = vmax or _robust_max([f["omega"].values for f in fields])
    for ax, fld, lab in zip(axs, fields, labels):
        im = _field_panel(ax, fld, "omega", _VORTICITY_CMAP, vmax)
        _label(ax, lab)
    axs[-1].set_xlabel(r"$x/c$ (from the leading edge; swimming toward $-x$)")
    cb = fig.colorbar(im, ax=list(axs), orientation="horizontal", fraction=0.05, pad=0.02,
                      aspect=40, extend="both")
    cb.set_label(r"vorticity $\omega$ (s$^{-1}$): red anticlockwise, blue clockwise")
    if title:
        notes = [title] + list(notes or [])
    _note(fig, notes)
    return fig


def _flow_title(f):
    a = f.attrs
    return f"Li = {a['Li']:g}, A* = {a['A_star']:g}, f = {a['f']:g} Hz"


def generic_flow_field_figure(fields, notes=None):
    """Seed fig. ``generic_flow_field``: one intermittent swimmer at several t/T_cycle."""
    a = fields[0].attrs
    labels = [f"({'abcdefgh'[j]})  $t/T_{{cyc}}$ = {fraction_label(f.attrs['t_over_T_cycle'])}"
              for j, f in enumerate(fields)]
    return vorticity_panels_figure(fields, labels, notes=notes,
                                   title=f"DC = {a['DC']:g}, {_flow_title(fields[0])}, "
                                         f"$\\bar{{U}}$ = {a['U_mean']:.3f} m s$^{{-1}}$")


def _group_spacing(field):
    """Distance (chords) the swimmer travels per cycle: the spacing of successive vortex groups."""
    a = field.attrs
    return a["U_mean"] / (a["f"] * a["DC"]) / a.get("chord", 0.07)


def dc_similarity_figure(fields, notes=None):
    """Seed fig. ``DC_similarity``: the wake at one burst phase for several duty cycles."""
    labels = [f"({'abcdefgh'[j]})  DC = {f.attrs['DC']:g}, $t/T_{{cyc}}$ = "
              f"{f.attrs['t_over_T_cycle']:.2f}, $\\bar{{U}}$ = {f.attrs['U_mean']:.3f} m s$^{{-1}}$, "
              f"$\\bar{{U}} T_{{cyc}}/c$ = {_group_spacing(f):.1f}"
              for j, f in enumerate(fields)]
    return vorticity_panels_figure(fields, labels, notes=notes, title=_flow_title(fields[0]))


@_styled
def average_jet_figure(vort_cont, vort_int, mean_cont, mean_int, notes=None, vmax=None,
                       umax=None):
    """Seed fig. ``average_jet``: vorticity of (a) the continuous swimmer and (b) its intermittent
    counterpart at the same mean speed; their time-averaged streamwise velocity (c), (d)."""
    x, z = vort_cont["x"].values, vort_cont["z"].values
    aspect = (z[-1] - z[0]) / (x[-1] - x[0])
    panel_w = WIDTH - 1.05
    fig = Figure(figsize=(WIDTH, 4 * (panel_w * aspect + 0.27) + 0.75), layout="constrained")
    axs = fig.subplots(4, 1, sharex=True)
    vmax = vmax or _robust_max([vort_cont["omega"].values, vort_int["omega"].values])
    umax = umax or _robust_max([mean_cont["u_mean"].values, mean_int["u_mean"].values], q=99.5,
                               frac=1.0)

    def lab(f, kind, extra):
        a = f.attrs
        gait = "continuous" if a["DC"] >= 1 - 1e-9 else "intermittent"
        return f"{kind}  {gait}, DC = {a['DC']:g}, f = {a['f']:.2f} Hz: {extra}"

    im0 = _field_panel(axs[0], vort_cont, "omega", _VORTICITY_CMAP, vmax)
    _field_panel(axs[1], vort_int, "omega", _VORTICITY_CMAP, vmax)
    im2 = _field_panel(axs[2], mean_cont, "u_mean", _VELOCITY_CMAP, umax, body_color="0.6")
    _field_panel(axs[3], mean_int, "u_mean", _VELOCITY_CMAP, umax, body_color="0.6")
    for ax, f in ((axs[0], vort_cont), (axs[1], vort_int)):
        _label(ax, lab(f, "(b)" if ax is axs[1] else "(a)",
                       f"vorticity at $t/T_{{cyc}}$ = {fraction_label(f.attrs['t_over_T_cycle'])}"))
    for ax, f, k in ((axs[2], mean_cont, "(c)"), (axs[3], mean_int, "(d)")):
        _label(ax, lab(f, k, f"mean $\\bar{{u}}$ over {f.attrs['n_snapshots']} snapshots"))
    axs[-1].set_xlabel(r"$x/c$ (from the leading edge; swimming toward $-x$)")
    cb1 = fig.colorbar(im0, ax=list(axs[:2]), fraction=0.04, pad=0.01, extend="both")
    cb1.set_label(r"$\omega$ (s$^{-1}$), red anticlockwise")
    cb2 = fig.colorbar(im2, ax=list(axs[2:]), fraction=0.04, pad=0.01, extend="both")
    cb2.set_label(r"$\bar{u}$ (m s$^{-1}$), + downstream")
    a = vort_int.attrs
    head = (f"Li = {a['Li']:g}, A* = {a['A_star']:g}; $\\bar{{U}}$ = {vort_cont.attrs['U_mean']:.3f} "
            f"(continuous) and {a['U_mean']:.3f} m s$^{{-1}}$ (intermittent)")
    _note(fig, [head] + list(notes or []))
    return fig
