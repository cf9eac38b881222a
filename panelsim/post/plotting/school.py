"""Figures of the school example study (docs/method.md §7): a leader and a free follower in
tandem. Each function takes the study's gathered tables (pandas DataFrames) or Datasets and
returns a :class:`matplotlib.figure.Figure`; nothing here simulates.

* :func:`school_gap_figure` -- the follower's gap after every cycle, and the settled gap (or the
  contact) against the phase lag;
* :func:`school_cot_ratio_figure` -- each body's CoT relative to the lone swimmer against the lag;
* :func:`follower_thrust_map_figure` -- towed at the lone swimmer's speed, the follower's mean
  thrust over the leader's against a fixed gap: where a free follower could hold station;
* :func:`follower_thrust_series_figure` -- the follower's per-step C_T in a towed tandem whose
  leader's wake runs into it, against the lone foil's.
"""
from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from .style import WIDTH, _note, _styled, dc_color

# one colour per 45-degree step of the follower's lag (Okabe-Ito, then two greys)
_LAG_COLORS = ("#000000", "#E69F00", "#56B4E9", "#009E73", "#D55E00", "#0072B2", "#CC79A7",
               "#999999")


def _lag_color(lag_deg):
    return _LAG_COLORS[int(round(float(lag_deg) % 360.0 / 45.0)) % len(_LAG_COLORS)]


def _dc_style(dc):
    return "-" if float(dc) >= 1.0 - 1e-9 else "--"


@_styled
def school_gap_figure(table, notes=()):
    """(a) The follower's cycle-mean gap (LE to LE, chords) after every cycle, one line per lag
    (solid DC = 1, dashed DC < 1), ending where it touched the leader (x); (b) the settled gap
    against the lag (filled circles), or, for a follower that ran into the leader, the cycles
    it took (crosses, right axis).

    Parameters
    ----------
    table : DataFrame with columns DC, lag_deg, status, gap, collision_cycle and gap_history (a
        list of per-cycle gaps, chords).
    """
    fig = Figure(figsize=(WIDTH, 2.4))
    ax, bx = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.25, 1.0], "wspace": 0.45})
    for _, r in table.iterrows():
        hist = list(r["gap_history"]) if isinstance(r["gap_history"], (list, tuple)) else []
        if not hist:
            continue
        cyc = np.arange(1, len(hist) + 1)
        ax.plot(cyc, hist, _dc_style(r["DC"]), color=_lag_color(r["lag_deg"]), lw=0.9)
        if r["status"] == "collided":
            ax.plot(cyc[-1], hist[-1], "x", color=_lag_color(r["lag_deg"]), ms=4)
    ax.axhline(1.0, color="0.6", lw=0.6)
    ax.text(0.98, 0.03, "bodies touch (gap = 1 c)", transform=ax.transAxes, ha="right",
            fontsize=6, color="0.4")
    ax.set_xlabel("cycle")
    ax.set_ylabel(r"follower gap $x_{le,f}-x_{le,l}$ (c)")
    ax.set_title("(a) gap after each cycle (colour: lag)")
    tx = bx.twinx()
    any_settled = False
    for dc, g in table.groupby("DC"):
        g = g.sort_values("lag_deg")
        col = dc_color(dc)
        settled = (g["status"] == "converged").to_numpy()
        limit = (g["status"] == "cycle limit").to_numpy()
        hit = (g["status"] == "collided").to_numpy()
        if settled.any():
            any_settled = True
            bx.plot(g["lag_deg"][settled], g["gap"][settled], "o", color=col,
                    label=f"settled, DC = {dc:g}")
        if limit.any():
            bx.plot(g["lag_deg"][limit], g["gap"][limit], "o", color=col, mfc="none",
                    label=f"cycle limit (last gap), DC = {dc:g}")
        if hit.any():
            tx.plot(g["lag_deg"][hit], g["collision_cycle"][hit], "x" + _dc_style(dc), color=col,
                    lw=0.7, label=f"contact, DC = {dc:g}")
    bx.set_xlabel("follower phase lag (deg)")
    bx.set_ylabel("settled gap (c)")
    tx.set_ylabel("cycles until contact")
    bx.set_xticks(range(0, 360, 90))
    bx.set_xlim(-20, 335)
    tx.set_ylim(bottom=0.0)
    if not any_settled:
        bx.set_yticks([])
        bx.text(0.5, 0.5, "no follower settled", transform=bx.transAxes, ha="center",
                fontsize=7, color="0.35")
    handles = bx.get_legend_handles_labels()
    handles2 = tx.get_legend_handles_labels()
    bx.legend(handles[0] + handles2[0], handles[1] + handles2[1], loc="upper left", fontsize=6)
    bx.set_title("(b) settled gap or contact")
    _note(fig, notes)
    return fig


@_styled
def school_cot_ratio_figure(table, notes=()):
    """Each body's CoT relative to the lone swimmer at the same DC against the follower's lag;
    filled markers: a settled school, open: the last full cycle of a run that did not settle
    (the follower touched the leader, or the cycle limit)."""
    fig = Figure(figsize=(WIDTH * 0.62, 2.4))
    ax = fig.subplots()
    for dc, g in table.groupby("DC"):
        g = g.sort_values("lag_deg")
        col = dc_color(dc)
        settled = (g["status"] == "converged").to_numpy()
        for who, marker in (("leader", "s"), ("follower", "o")):
            y = g[f"CoT_ratio_{who}"].to_numpy(float)
            ax.plot(g["lag_deg"], y, marker + _dc_style(dc), color=col, lw=0.7, mfc="none",
                    label=f"{who}, DC = {dc:g}")
            ax.plot(g["lag_deg"][settled], y[settled], marker, color=col)
    ax.axhline(1.0, color="0.6", lw=0.6)
    ax.set_xlabel("follower phase lag (deg)")
    ax.set_ylabel("CoT / CoT alone")
    ax.set_xticks(range(0, 360, 90))
    ax.legend(fontsize=6, ncol=2)
    _note(fig, notes)
    return fig


@_styled
def follower_thrust_map_figure(thrust_map, notes=()):
    """Towed at the lone swimmer's speed with the follower at a fixed gap (LE to LE): the
    follower's mean thrust over the leader's (o, solid) and the leader's over the lone foil's
    (s, dotted), one panel per DC, one colour per lag. Both bodies have the same drag law at the
    same speed, so a free follower can hold station only where the ratio crosses 1 rising with
    the gap (closer: less thrust, it drops back); above 1 it catches up.

    Parameters
    ----------
    thrust_map : DataFrame with columns DC, lag_deg, U, gap, C_T_leader, C_T_follower, C_T_lone.
    """
    dcs = sorted(thrust_map["DC"].unique(), reverse=True)
    fig = Figure(figsize=(WIDTH, 2.3))
    axes = np.atleast_1d(fig.subplots(1, len(dcs), sharey=True, gridspec_kw={"wspace": 0.08}))
    for ax, dc in zip(axes, dcs):
        d = thrust_map[thrust_map["DC"] == dc]
        for lag, g in d.groupby("lag_deg"):
            g = g.sort_values("gap")
            col = _lag_color(lag)
            ax.plot(g["gap"], g["C_T_follower"] / g["C_T_leader"], "o-", color=col, ms=2.5,
                    label=f"follower / leader, lag {lag:g}°")
            ax.plot(g["gap"], g["C_T_leader"] / g["C_T_lone"], "s:", color=col, ms=2, lw=0.7,
                    label=f"leader / lone, lag {lag:g}°")
        ax.axhline(1.0, color="0.5", lw=0.6)
        U = float(d["U"].iloc[0])
        ax.set_title(f"DC = {dc:g}, towed at U = {U:.3f} m/s")
        ax.set_xlabel(r"gap $x_{le,f}-x_{le,l}$ (c)")
    axes[0].set_ylabel("mean thrust ratio")
    axes[-1].legend(fontsize=5.5, loc="upper right")
    _note(fig, notes)
    return fig


@_styled
def follower_thrust_series_figure(runs, notes=()):
    """Per-step C_T of the leader and the follower of a towed tandem (the leader's wake runs
    into the follower) over the last two cycles, against the lone foil's; one panel per lag,
    one line style per resolution.

    Parameters
    ----------
    runs : list of Datasets with variables C_T_step(lag, body, time), C_T_lone_step(time),
        coordinates lag_deg, time, and attributes N, T_cycle (s).
    """
    lags = list(runs[0]["lag_deg"].values)
    fig = Figure(figsize=(WIDTH, 2.3))
    axes = np.atleast_1d(fig.subplots(1, len(lags), sharey=True, gridspec_kw={"wspace": 0.08}))
    styles = ["-", "--", ":"]
    for ds, ls in zip(sorted(runs, key=lambda d: -int(d.attrs["N"])), styles):
        T = float(ds.attrs["T_cycle"])
        t = ds["time"].values / T
        last = t >= t[-1] - 2.0 + 1e-9
        tt = t[last] - t[last][0]
        N = int(ds.attrs["N"])
        for ax, lag in zip(axes, lags):
            ct = ds["C_T_step"].sel(lag_deg=lag).values
            ax.plot(tt, ds["C_T_lone_step"].values[last], ls, color="0.6", lw=0.8,
                    label=f"lone, N = {N}")
            ax.plot(tt, ct[0][last], ls, color="#0072B2", lw=0.8, label=f"leader, N = {N}")
            ax.plot(tt, ct[1][last], ls, color="#D55E00", lw=1.0, label=f"follower, N = {N}")
    for ax, lag in zip(axes, lags):
        ax.set_title(f"follower lag {lag:g}°")
        ax.set_xlabel("t / T (last two cycles)")
    axes[0].set_ylabel(r"$C_T(t)$ per step")
    axes[-1].legend(fontsize=5.5, ncol=1, loc="upper right")
    _note(fig, notes)
    return fig
