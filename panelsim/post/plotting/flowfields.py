"""Flow-field figures: stacked vorticity panels (seed figs. ``generic_flow_field`` and
``DC_similarity``) and the average jet (``average_jet``).

The fields are sampled beforehand by :func:`panelsim.post.flowfield.vorticity_field` and
:func:`panelsim.post.flowfield.mean_velocity_field` on a grid fixed to the swimmer: x is measured from
the leading edge, in chords, positive downstream (the swimmer moves toward -x).
"""
from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from .style import WIDTH, _label, _note, _styled, fraction_label

__all__ = ["vorticity_panels_figure", "generic_flow_field_figure", "dc_similarity_figure",
           "average_jet_figure"]

VORTICITY_CMAP = "RdBu_r"        # red anticlockwise, blue clockwise
VELOCITY_CMAP = "PuOr_r"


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
        im = _field_panel(ax, fld, "omega", VORTICITY_CMAP, vmax)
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

    im0 = _field_panel(axs[0], vort_cont, "omega", VORTICITY_CMAP, vmax)
    _field_panel(axs[1], vort_int, "omega", VORTICITY_CMAP, vmax)
    im2 = _field_panel(axs[2], mean_cont, "u_mean", VELOCITY_CMAP, umax, body_color="0.6")
    _field_panel(axs[3], mean_int, "u_mean", VELOCITY_CMAP, umax, body_color="0.6")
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
