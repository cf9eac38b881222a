"""Shared look of the figures: rc settings, colours per DC / A*, markers per Li, legends, notes,
nearest-value selection and output.

Conventions shared by all figures (so that they read as one set):

* colour per duty cycle: :func:`dc_color` (plasma from DC = 0.2 to 0.9, black for the continuous
  swimmer DC = 1); colour per amplitude: :func:`astar_color`; marker per Lighthill number:
  :func:`li_marker`;
* ``WIDTH`` = 5.5 in (a journal text width) with 8 pt text;
* when the seed's Li / A* / DC / f is absent from the data the nearest available value is used
  and a note on the figure says so (:func:`pick`); figures below the seed's resolution say so
  (:func:`resolution_note`).
"""
from __future__ import annotations

import functools
import math
from fractions import Fraction
from pathlib import Path

import matplotlib
import numpy as np
from matplotlib import colors as mcolors
from matplotlib.lines import Line2D

from ...study.scaling import reference_mask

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
                    metadata={"Creator": "panelsim.post.plotting"} if p.suffix == ".png" else None)
    return [str(p) for p in paths]


def _note(fig, notes):
    """Notes on the figure (substitutions, resolution), as a small suptitle."""
    notes = [n for n in dict.fromkeys(notes or []) if n]
    if notes:
        fig.suptitle("; ".join(notes), **NOTE_STYLE, ha="left", x=0.01, wrap=True)


def _label(ax, text):
    ax.set_title(text, loc="left", fontsize=8)


def fraction_label(x, max_den=40):
    """1/20, 1/5, 3/5, 1 ... for t/T fractions."""
    fr = Fraction(float(x)).limit_denominator(max_den)
    return f"{fr.numerator}" if fr.denominator == 1 else f"{fr.numerator}/{fr.denominator}"


# --------------------------------------------------------------------------------------------
# data helpers
# --------------------------------------------------------------------------------------------
def _v(ds, name):
    return np.asarray(ds[name].values, dtype=float)


def _aligned(sweep, scaling):
    """``sweep`` in the case order of ``scaling`` (scaling.nc is built from sweep.nc)."""
    if "case" in sweep.dims and "case" in scaling.dims:
        ids = [str(c) for c in scaling["case"].values]
        if [str(c) for c in sweep["case"].values] != ids:
            return sweep.sel(case=scaling["case"].values)
    return sweep


def _fit_mask(sweep):
    """Converged cases at the reference resolution, and that resolution."""
    mask, N, N_step = reference_mask(sweep)
    ok = mask & np.isfinite(_v(sweep, "U_mean"))
    return ok, N, N_step


def resolution_note(N, N_step):
    """A figure note when (N, N_step) is below the seed's (150, 150); empty otherwise."""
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

