"""Flow fields from stored wake snapshots: vorticity of the Krasny blobs and induced velocity.

A snapshot (written by ``panelsim.simulate(..., snapshot_cycle_fractions=...)``) holds the wake
nodes and circulations, the body doublets and sources, the TE panel and the pose (x_le, heave h
and pitch theta with their rates), so the velocity field can be rebuilt anywhere without
re-simulating, for any section, heave and pivot (docs/method.md §3).
"""
from __future__ import annotations

import json
import math

import numpy as np
from numba import njit, prange

from ..flow.bem import BodyPose, BodySystem
from ..flow.velocity import BodySingularities, DirectWake, induced_velocity
from ..flow.wake import WakeState


@njit(cache=True, parallel=True)
def blob_vorticity(gx, gz, wx, wz, gamma, delta):
    """Vorticity (1/s) at points (gx, gz) of Krasny blobs: the curl of the desingularised kernel,
    omega = sum_j Gamma_j delta^2 / (pi (r_j^2 + delta^2)^2) (Krasny 1986)."""
    out = np.zeros(gx.shape[0])
    d2 = delta * delta
    for i in prange(gx.shape[0]):
        s = 0.0
        for j in range(wx.shape[0]):
            r2 = (gx[i] - wx[j]) ** 2 + (gz[i] - wz[j]) ** 2 + d2
            s += gamma[j] / (r2 * r2)
        out[i] = s * d2 / math.pi
    return out


def _case(ds):
    return json.loads(ds.attrs["case_json"])


def _valid(ds, i):
    wx = ds.wake_x.values[i]
    ok = np.isfinite(wx)
    return wx[ok], ds.wake_z.values[i][ok], ds.wake_gamma.values[i][ok]


def snapshot_vorticity(ds, i, gx, gz):
    """Wake vorticity (1/s) of snapshot i on points gx, gz (m, inertial frame)."""
    case = _case(ds)
    wx, wz, g = _valid(ds, i)
    delta = case["delta"] * case["chord"]
    shape = np.shape(gx)
    return blob_vorticity(np.ravel(gx).astype(float), np.ravel(gz).astype(float), wx, wz, g,
                          delta).reshape(shape)


def _gait_case(case):
    """The case's gait and section fields over the seed's defaults (a case_json omits fields at
    their defaults), as attributes for :func:`panelsim.motion.case_gait.case_section`."""
    from types import SimpleNamespace

    from ..params import GAIT_FIELDS
    return SimpleNamespace(**{**GAIT_FIELDS, "collocation_inset": 0.15, "thickness": 0.1,
                              **case})


def _snapshot_heave(ds, i):
    """Heave h (m) and its rate (m/s) of the pivot at snapshot i; 0 for files written before
    snapshots stored them (they only pitched)."""
    h = float(ds.snapshot_h[i]) if "snapshot_h" in ds else 0.0
    h_dot = float(ds.snapshot_h_dot[i]) if "snapshot_h_dot" in ds else 0.0
    return h, h_dot


def _snapshot_pose(ds, i, case):
    """BodySystem and BodyPose of snapshot i: the case's section (docs/method.md §3) placed with
    its heave, pitch about the pivot and the frame speed, as the solver placed it."""
    from ..motion.case_gait import case_section

    body = BodySystem.assemble(case_section(_gait_case(case)))
    h, h_dot = _snapshot_heave(ds, i)
    pose = BodyPose.place(body, float(ds.snapshot_x_le[i]), h, float(ds.snapshot_theta[i]),
                          float(ds.snapshot_theta_dot[i]), -float(ds.snapshot_U[i]),
                          pivot=float(case.get("pivot", 0.0)), h_dot=h_dot)
    return body, pose


def snapshot_velocity(ds, i, gx, gz):
    """Velocity (u, w) in m/s of snapshot i on points gx, gz (inertial frame): body sources and
    doublets, the TE-panel tip vortex and the wake blobs (velocity.induced_velocity, summed
    directly). The body is the case's section at the snapshot's pose (heave, pitch about the
    pivot; docs/method.md §3).

    Body doublets use the exact (singular) vortex-pair velocity, so the field satisfies the
    no-penetration condition near the surface; the rollup itself desingularises them (seed)."""
    case = _case(ds)
    delta = case["delta"] * case["chord"]
    _, pose = _snapshot_pose(ds, i, case)
    singularities = BodySingularities(pose.x, pose.z, ds.snapshot_sigma.values[i],
                                      ds.snapshot_mu.values[i], float(ds.snapshot_mu_te[i]),
                                      float(ds.snapshot_tip_x[i]), float(ds.snapshot_tip_z[i]))
    wake = WakeState.from_nodes(*_valid(ds, i))
    model = DirectWake(delta)
    model.update(wake)
    shape = np.shape(gx)
    u, w = induced_velocity(np.ravel(gx).astype(float), np.ravel(gz).astype(float),
                            singularities, wake, model, body_delta=0.0)
    return u.reshape(shape), w.reshape(shape)


def body_outline(ds, i):
    """Body nodes (x, z) of snapshot i in the inertial frame: the case's section, heaved by the
    snapshot's h and pitched about its pivot (as :meth:`panelsim.flow.bem.BodyPose.place`)."""
    from ..motion.case_gait import case_section
    from ..body.geometry import to_inertial

    case = _case(ds)
    sec = case_section(_gait_case(case))
    h, _ = _snapshot_heave(ds, i)
    xp = float(case.get("pivot", 0.0)) * case["chord"]
    x_le = float(ds.snapshot_x_le[i])
    # relative to the pivot, as BodyPose.place (unchanged floats for the seed's LE pivot)
    bx, x_piv = (sec.x - xp, x_le + xp) if xp else (sec.x, x_le)
    return to_inertial(bx, sec.z, x_piv, h, float(ds.snapshot_theta[i]))


# --------------------------------------------------------------------------------------------
# fields on a grid fixed to the swimmer (what the flow-field figures and the animation draw)
# --------------------------------------------------------------------------------------------
def case_config(ds):
    """Inputs of a per-case file: its ``case_json`` attribute, else its scalar coordinates
    (Li, A_star, DC, f, chord, rho, N, N_step) as floats."""
    if "case_json" in ds.attrs:
        return json.loads(ds.attrs["case_json"])
    return {k: float(ds[k]) for k in ("Li", "A_star", "DC", "f", "chord", "rho", "N", "N_step")
            if k in ds.variables}


def cycle_period(case):
    """T_cycle = T_burst / DC = 1 / (f DC) in s (docs/method.md §3.1)."""
    return 1.0 / (float(case["f"]) * float(case["DC"]))


def snapshot_fractions(ds):
    """t/T_cycle of every snapshot within its cycle (the snapshot cycle follows the last one)."""
    if "snapshot_fraction" in ds:
        return np.asarray(ds["snapshot_fraction"].values, float)
    T = cycle_period(case_config(ds))
    n = int(ds.sizes["cycle"])
    return np.asarray(ds["snapshot_time"].values, float) / T - n


def snapshot_index(ds, fraction):
    """Index of the snapshot closest to t/T_cycle = fraction."""
    return int(np.argmin(np.abs(snapshot_fractions(ds) - float(fraction))))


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


def _grid(window, spacing):
    """Grid axes (chords) of window = (x_min, x_max, z_min, z_max), both ends included."""
    x0, x1, z0, z1 = (float(v) for v in window)
    xs = np.arange(x0, x1 + 0.5 * spacing, spacing)
    zs = np.arange(z0, z1 + 0.5 * spacing, spacing)
    return xs, zs


def _body_rel(ds, i):
    """Body outline of snapshot i in chords, x from the leading edge."""
    c = case_config(ds)["chord"]
    xb, zb = body_outline(ds, i)
    return (np.asarray(xb) - float(ds.snapshot_x_le[i])) / c, np.asarray(zb) / c


def vorticity_field(ds, i, window=(-1, 22, -2.5, 2.5), spacing=0.025):
    """Wake vorticity (1/s) of snapshot i on a grid fixed to the swimmer.

    window = (x_min, x_max, z_min, z_max) in chords, x from the leading edge (downstream +),
    spacing in chords. Only blobs within 12 core radii of the window contribute (the Krasny
    vorticity decays like r^-4: beyond that it is < 1e-4 of a blob's peak; docs/method.md §4.4).
    Returns a Dataset with ``omega`` (z, x), the body outline (``x_body``, ``z_body``) and attrs.
    """
    import xarray as xr

    case = case_config(ds)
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


def _inside_or_near(xq, zq, xb, zb, dist):
    """Points inside the closed outline (xb, zb) or within ``dist`` of it."""
    from matplotlib.path import Path as MplPath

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
    import xarray as xr

    from ..motion.case_gait import case_section

    case = case_config(ds)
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
    sec = case_section(_gait_case(case))                           # the body at theta = 0
    xb, zb = sec.x, sec.z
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
