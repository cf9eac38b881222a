"""The wake of a snapshot run over one cycle, as an animated GIF (``panelsim animate``).

Each frame is one stored wake snapshot: the wake vorticity on a grid fixed to the swimmer
(computed by :func:`panelsim.post.flowfield.vorticity_field`, one colour scale for all frames), the
body, and a small panel of the swimming speed U over the snapshot cycle with a marker at the
frame's time. Snapshots are stored by ``panelsim run ... --snapshots N`` (N evenly spaced
fractions of the cycle after steady state) or ``panelsim.simulate(case,
snapshot_cycle_fractions=...)``. The GIF is written with matplotlib's Pillow writer through
:func:`panelsim.io.atomic_write`, the helper of every output: a temporary file in the target's
folder moved into place, a new file with the umask's mode, an overwritten one keeping its mode,
symlinks written through (docs/method.md §8.2).

A GIF stores each frame's delay in whole 1/100 s (at least 1, at most 65535), and browsers and
many viewers play delays under 2/100 s at 10 frames per second; ``fps`` is therefore limited to
``panelsim.params.RANGES['fps']``, [0.01, 50] (a 100 s frame to a 20 ms one).
"""
from __future__ import annotations

import os

import matplotlib
import numpy as np
from matplotlib import animation
from matplotlib.figure import Figure

from ... import io
from ...errors import ParameterError
from ..flowfield import case_config, cycle_period, snapshot_fractions, vorticity_field
from ...params import check_range, describe_range
from .flowfields import VORTICITY_CMAP, _robust_max
from .style import RC, dc_color

__all__ = ["has_snapshots", "frame_indices", "animate_wake", "animate_file", "check_fps"]

_SNAPSHOT_HINT = "a case file with wake snapshots (panelsim run ... --snapshots N)"

#: what a case file must hold to be animated (variables, then global attributes)
REQUIRED_VARIABLES = ("snapshot_time", "snapshot_x_le", "snapshot_theta", "wake_z", "wake_gamma",
                      "U_mean", "time", "U")
REQUIRED_ATTRIBUTES = ("case_json",)


def check_fps(fps):
    """``fps`` as a float; ParameterError unless it is a real in params.RANGES['fps']."""
    try:
        return check_range("fps", fps)
    except ParameterError:
        raise ParameterError("fps", fps, f"{describe_range('fps')} frames per second (a GIF "
                             "stores frame delays in whole 1/100 s, and viewers clamp delays "
                             "under 20 ms)") from None


def _check_contents(ds, name):
    """ParameterError naming the case file ``name`` and what it lacks to be animated."""
    missing = [v for v in REQUIRED_VARIABLES if v not in ds.variables]
    missing += [f"attribute {a}" for a in REQUIRED_ATTRIBUTES if a not in ds.attrs]
    if missing:
        raise ParameterError("case file", name, f"{_SNAPSHOT_HINT}; missing: "
                             + ", ".join(missing))


def has_snapshots(ds):
    """Whether a per-case dataset holds wake snapshots."""
    return "wake_x" in ds and ds.sizes.get("snapshot", 0) > 0


def frame_indices(ds, frames=None):
    """Snapshot indices of the frames in time order: every distinct snapshot time, or ``frames``
    of them evenly spaced (first and last included)."""
    fr = snapshot_fractions(ds)
    _, first = np.unique(np.round(fr, 9), return_index=True)   # sorted, duplicates dropped
    idx = first[np.argsort(fr[first], kind="stable")]
    if frames is None:
        return idx
    if not (isinstance(frames, (int, np.integer)) and 1 <= frames <= idx.size):
        raise ParameterError("frames", frames, f"an integer in [1, {idx.size}] (the distinct "
                                               "snapshots in the file)")
    return idx[np.unique(np.round(np.linspace(0, idx.size - 1, frames)).astype(int))]


def _speed_over_cycle(ds, T):
    """(t/T_cycle, U) of the time series over the snapshot cycle, and U at each snapshot."""
    n = int(ds.sizes.get("cycle", 0))
    x = np.asarray(ds.time.values, float) / T - n
    sel = (x >= -1e-9) & (x <= 1 + 1e-9)
    U = np.asarray(ds.U.values, float)
    if "snapshot_U" in ds:
        U_snap = np.asarray(ds.snapshot_U.values, float)
    else:
        U_snap = np.interp(np.asarray(ds.snapshot_time.values, float), ds.time.values, U)
    return x[sel], U[sel], U_snap


def animate_wake(ds, path, fps=8.0, frames=None, window=(-1, 12, -2.5, 2.5), spacing=0.05,
                 size=(960, 540), dpi=100):
    """Write the wake of a snapshot run over one cycle to the GIF ``path``.

    Parameters
    ----------
    ds : xarray.Dataset
        A per-case file with wake snapshots (``wake_x``, ``snapshot_*``).
    path : str or path-like
        Output, ``.gif``; written atomically.
    fps : float
        Frames per second, in params.RANGES['fps'] = [0.01, 50] (what a GIF plays).
    frames : int, optional
        Number of frames, evenly spaced over the distinct snapshots; default every snapshot.
    window : (x_min, x_max, z_min, z_max)
        Field window in chords, x from the leading edge (downstream +).
    spacing : float
        Grid spacing of the vorticity field, chords.
    size : (int, int)
        Width and height of the GIF in pixels.
    dpi : float
        Dots per inch (sets the text size relative to the frame).

    Returns
    -------
    dict
        ``path``, ``n_frames`` and ``size`` (pixels) of the written file.
    """
    path = os.fspath(path)
    if not path.lower().endswith(".gif"):
        raise ParameterError("output", path, "a .gif file")
    fps = check_fps(fps)
    io.check_output_path(path)                 # before the fields are computed
    name = ds.attrs.get("source", "dataset")
    if not has_snapshots(ds):
        raise ParameterError("case file", name, _SNAPSHOT_HINT)
    _check_contents(ds, name)
    idx = frame_indices(ds, frames)
    fields = [vorticity_field(ds, int(i), window, spacing) for i in idx]
    case = case_config(ds)
    T = cycle_period(case)
    xs, Us, U_snap = _speed_over_cycle(ds, T)
    fr = snapshot_fractions(ds)
    with matplotlib.rc_context(RC):
        fig, draw = _frame_figure(fields, case, xs, Us, float(ds.U_mean), size, dpi)
        writer = animation.PillowWriter(fps=fps, metadata={"Software": "panelsim"})

        def write_gif(tmp):
            with writer.saving(fig, tmp, dpi):
                for fld, i in zip(fields, idx):
                    draw(fld, float(fr[i]), float(U_snap[i]))
                    writer.grab_frame()

        io.atomic_write(path, write_gif, suffix=".gif")
    return {"path": path, "n_frames": int(idx.size), "size": tuple(int(s) for s in size)}


def _frame_figure(fields, case, xs, Us, U_mean, size, dpi):
    """The figure of the first frame, and a function that redraws it for another snapshot."""
    fig = Figure(figsize=(size[0] / dpi, size[1] / dpi), dpi=dpi, layout="constrained")
    gs = fig.add_gridspec(2, 1, height_ratios=[3.0, 1.0])
    axW, axU = fig.add_subplot(gs[0]), fig.add_subplot(gs[1])
    f0 = fields[0]
    x, z = f0["x"].values, f0["z"].values
    dx, dz = x[1] - x[0], z[1] - z[0]
    vmax = _robust_max([f["omega"].values for f in fields])
    im = axW.imshow(f0["omega"].values, origin="lower", cmap=VORTICITY_CMAP, vmin=-vmax,
                    vmax=vmax, interpolation="bilinear", aspect="equal",
                    extent=(x[0] - dx / 2, x[-1] + dx / 2, z[0] - dz / 2, z[-1] + dz / 2))
    (body,) = axW.fill(f0["x_body"].values, f0["z_body"].values, color="0.25", lw=0, zorder=3)
    axW.set_xlabel(r"$x/c$ (from the leading edge; swimming toward $-x$)")
    axW.set_ylabel(r"$z/c$")
    cb = fig.colorbar(im, ax=axW, fraction=0.04, pad=0.01, extend="both")
    cb.set_label(r"$\omega$ (s$^{-1}$), red anticlockwise")
    title = axW.set_title("", loc="left", fontsize=8)
    DC = float(case["DC"])
    axU.plot(xs, Us, color=dc_color(DC), lw=1.1)
    axU.axhline(U_mean, color="0.5", ls="--", lw=0.6)
    if DC < 1.0 - 1e-9:
        axU.axvspan(DC, 1.0, color="0.92", lw=0, zorder=0)
    (marker,) = axU.plot([], [], "o", color="k", ms=5, zorder=5)
    cursor = axU.axvline(0.0, color="k", lw=0.5)
    axU.set_xlim(0, 1)
    axU.set_xlabel(r"$t/T_{cyc}$" + (" (coasting phase shaded)" if DC < 1 - 1e-9 else "")
                   + r"; dashed: $\bar{U}$")
    axU.set_ylabel(r"$U$ (m s$^{-1}$)")
    head = (f"Li = {case['Li']:g}, A* = {case['A_star']:g}, DC = {DC:g}, f = {case['f']:g} Hz, "
            f"$\\bar{{U}}$ = {U_mean:.3f} m s$^{{-1}}$")

    def draw(field, frac, U):
        im.set_data(field["omega"].values)
        body.set_xy(np.column_stack([field["x_body"].values, field["z_body"].values]))
        marker.set_data([frac], [U])
        cursor.set_xdata([frac, frac])
        title.set_text(f"{head};  $t/T_{{cyc}}$ = {frac:.3f}")

    draw(f0, float(f0.attrs["t_over_T_cycle"]), float("nan"))
    fig.draw_without_rendering()       # lay out once, then keep the axes still between frames
    fig.set_layout_engine("none")
    return fig, draw


def animate_file(case_path, output, fps=8.0, frames=None, **kw):
    """:func:`animate_wake` of the per-case netCDF file ``case_path``; errors name the file."""
    from ...io import read_dataset

    case_path = os.fspath(case_path)
    try:
        ds = read_dataset(case_path)
    except (OSError, ValueError) as exc:
        raise ParameterError("case file", case_path, "a readable netCDF case file") from exc
    if not has_snapshots(ds):
        raise ParameterError("case file", case_path, _SNAPSHOT_HINT)
    _check_contents(ds, case_path)
    return animate_wake(ds, output, fps=fps, frames=frames, **kw)
