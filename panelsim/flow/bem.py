"""The boundary-element solve: Dirichlet condition with an explicit Kutta condition.

Seed eq. IntPertPot with phi_i = 0: at every collocation point
    sum_j D_ij mu_j + d_TE,i mu_w,TE + phi_wake,i + sum_j S_ij sigma_j = 0,
with sigma_j = n_j . V_j (V the velocity of the body point in the inertial frame) and the explicit
Kutta condition mu_w,TE = mu_top,TE - mu_bottom,TE = mu_{N-1} - mu_0.

S and D depend only on the body shape (rigid motion does not change them), so they are assembled
and D is LU-factored once per case; the Kutta condition is a rank-one update (d_TE v^T with
v = e_{N-1} - e_0) handled by the Sherman-Morrison formula, because d_TE changes whenever the
trailing-edge panel's length 0.4 |U| dt changes.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import lu_factor, lu_solve

from ..body.geometry import Section, rotate, to_inertial
from .kernels import doublet_panel_potentials, influence_matrices


def arc_length_derivative_weights(s):
    """Weights (w_minus, w_center, w_plus) of a second-order derivative on a non-uniform grid s.

    Interior points use the three-point central formula; the two ends use one-sided three-point
    formulas (so the trailing edge is never differenced across). Returns (3, n) so that
    d/ds f_i = W[0,i] f_{i-1} + W[1,i] f_i + W[2,i] f_{i+1} in the interior, and at the ends
    d/ds f_0 = W[0,0] f_0 + W[1,0] f_1 + W[2,0] f_2, d/ds f_n-1 with f_{n-3}, f_{n-2}, f_{n-1}.
    """
    n = s.shape[0]
    W = np.zeros((3, n))
    h1 = s[1:-1] - s[:-2]
    h2 = s[2:] - s[1:-1]
    W[0, 1:-1] = -h2 / (h1 * (h1 + h2))
    W[1, 1:-1] = (h2 - h1) / (h1 * h2)
    W[2, 1:-1] = h1 / (h2 * (h1 + h2))
    # start: points 0, 1, 2
    a, b = s[1] - s[0], s[2] - s[0]
    W[:, 0] = [-(a + b) / (a * b), b / (a * (b - a)), -a / (b * (b - a))]
    # end: points n-3, n-2, n-1 (differences measured from the last point)
    a, b = s[-1] - s[-2], s[-1] - s[-3]
    W[:, -1] = [a / (b * (b - a)), -b / (a * (b - a)), (a + b) / (a * b)]
    return W


def tangential_derivative(W, f):
    """d f / d s along the panel midpoints, using weights from arc_length_derivative_weights."""
    d = np.empty_like(f)
    d[1:-1] = W[0, 1:-1] * f[:-2] + W[1, 1:-1] * f[1:-1] + W[2, 1:-1] * f[2:]
    d[0] = W[0, 0] * f[0] + W[1, 0] * f[1] + W[2, 0] * f[2]
    d[-1] = W[0, -1] * f[-3] + W[1, -1] * f[-2] + W[2, -1] * f[-1]
    return d


@dataclass
class BodySystem:
    """Everything about the body that is constant over a case (assembled once)."""

    section: Section
    S: np.ndarray            # (N, N) source influence (body frame == any frame)
    D: np.ndarray            # (N, N) doublet influence
    D_lu: tuple              # LU factors of D
    ds_weights: np.ndarray   # (3, N) arc-length derivative weights
    te_direction_body: np.ndarray  # (2,) TE bisector in the body frame

    @classmethod
    def assemble(cls, section: Section) -> "BodySystem":
        S, D = influence_matrices(section.cx, section.cz, section.x, section.z)
        s_mid = np.concatenate([[0.0], np.cumsum(0.5 * (section.length[:-1] + section.length[1:]))])
        return cls(section=section, S=S, D=D, D_lu=lu_factor(D),
                   ds_weights=arc_length_derivative_weights(s_mid),
                   te_direction_body=section.te_bisector())


@dataclass
class BodyPose:
    """The body placed in the inertial frame at one instant (all arrays inertial).

    Frames (docs/method.md §2, §3.1 and §3): the body frame has the LE at the origin and the
    chord along +x; the inertial frame is fixed to the undisturbed fluid, the body swims toward -x.
    A frame translating with the swimmer carries the body-frame origin (at theta = 0) at
    (x_le, z_le) with velocity (u_frame, w_frame).  Relative to that frame the body heaves (its
    pivot has z velocity h_dot) and pitches by theta (nose up) about the pivot, the body point
    (x_p, 0) with x_p = pivot * chord, so the pivot sits at (x_le + x_p, z_le) and a body point
    (xb, zb) at

        x = x_le + x_p + (xb - x_p) cos(theta) + zb sin(theta)
        z = z_le - (xb - x_p) sin(theta) + zb cos(theta)

    (:func:`panelsim.body.geometry.to_inertial` about the pivot).  With heave, z_le is the heave h(t).
    """

    x: np.ndarray        # (N+1,) nodes
    z: np.ndarray
    cx: np.ndarray       # (N,) collocation points
    cz: np.ndarray
    mx: np.ndarray       # (N,) panel midpoints
    mz: np.ndarray
    tx: np.ndarray       # (N,) tangents and outward normals
    tz: np.ndarray
    nx: np.ndarray
    nz: np.ndarray
    vx: np.ndarray       # (N,) velocity of each panel midpoint, m/s (translation + heave + pitch)
    vz: np.ndarray
    vpx: np.ndarray      # (N,) heave + pitch part of it (relative to the translating frame)
    vpz: np.ndarray
    te_x: float          # trailing-edge point
    te_z: float
    te_dir_x: float      # unit vector along the TE bisector (downstream)
    te_dir_z: float
    pivot_x: float = 0.0  # inertial position of the pivot, m (moments are taken about it)
    pivot_z: float = 0.0

    @classmethod
    def place(cls, body: BodySystem, x_le, z_le, theta, theta_dot, u_frame, w_frame=0.0,
              pivot=0.0, h_dot=0.0):
        """Place the body at one instant.

        Parameters
        ----------
        x_le, z_le : m, position of the body-frame origin (the LE) at theta = 0; the pivot is at
            (x_le + pivot * chord, z_le).  With the default pivot = 0 it is the LE position.
        theta, theta_dot : pitch about the pivot (rad, nose up) and its rate (rad/s).
        u_frame, w_frame : m/s, velocity of the translating frame in the inertial frame.
        pivot : x_p / c of the pitch axis along the chord from the LE (0 = LE, the seed).
        h_dot : m/s, heave velocity of the pivot relative to the translating frame.

        The defaults (pivot = 0, h_dot = 0) give bit for bit the seed's pitch about the LE.
        """
        sec = body.section
        xp = pivot * sec.chord if pivot else 0.0
        x_piv = x_le + xp if xp else x_le
        # body coordinates relative to the pivot (unchanged floats for pivot = 0)
        bx, bnx, bmx = (sec.x - xp, sec.cx - xp, sec.mx - xp) if xp else (sec.x, sec.cx, sec.mx)
        x, z = to_inertial(bx, sec.z, x_piv, z_le, theta)
        cx, cz = to_inertial(bnx, sec.cz, x_piv, z_le, theta)
        mx, mz = to_inertial(bmx, sec.mz, x_piv, z_le, theta)
        tx, tz = rotate(sec.tx, sec.tz, theta)
        nx, nz = rotate(sec.nx, sec.nz, theta)
        # d/dt of to_inertial at fixed body coordinates: theta_dot * (z - z_piv, -(x - x_piv)),
        # plus the heave of the pivot
        vpx = theta_dot * (mz - z_le)
        vpz = -theta_dot * (mx - x_piv)
        if h_dot:
            vpz = vpz + h_dot
        dx, dz = rotate(body.te_direction_body[0], body.te_direction_body[1], theta)
        return cls(x=x, z=z, cx=cx, cz=cz, mx=mx, mz=mz, tx=tx, tz=tz, nx=nx, nz=nz,
                   vx=u_frame + vpx, vz=w_frame + vpz, vpx=vpx, vpz=vpz,
                   te_x=float(x[0]), te_z=float(z[0]), te_dir_x=float(dx), te_dir_z=float(dz),
                   pivot_x=float(x_piv), pivot_z=float(z_le))

    @classmethod
    def place_motion(cls, body: BodySystem, x_frame, u_frame, motion, pivot=0.0):
        """Place the body for a :class:`panelsim.motion.gaits.Motion` (scalars) in a frame at x_frame
        moving at u_frame (m/s) along x: pivot at (x_frame + x_p, h)."""
        return cls.place(body, x_frame, float(motion.h), float(motion.theta),
                         float(motion.theta_dot), u_frame, 0.0, pivot, float(motion.h_dot))

    def source_strengths(self):
        """sigma = n . (u_rel + U) (seed, Dirichlet formulation), m/s."""
        return self.nx * self.vx + self.nz * self.vz


def pitching_moment(pose: BodyPose, pressure, length):
    """Pressure moment about the pivot, nose-up positive, N m/m (docs/method.md §3).

    With the panel forces F_j = -p_j L_j n_j (seed eq. Forces) at the midpoints r_j,
    M = sum_j [(z_j - z_p) F_x,j - (x_j - x_p) F_z,j]: nose up is a clockwise rotation in the
    (x, z) plane (TE to -z).  With it the power into the fluid P = -sum F_j . v_j splits into the
    heave part P_h = -F_z h_dot and the pitch part P_theta = -M theta_dot, P = P_h + P_theta.
    """
    pl = pressure * length
    fx, fz = -pl * pose.nx, -pl * pose.nz
    return float(np.sum((pose.mz - pose.pivot_z) * fx - (pose.mx - pose.pivot_x) * fz))


def trailing_edge_wake_panel(pose: BodyPose, length):
    """Tip of the trailing-edge wake panel: from the TE along the bisector, given length (m)."""
    return pose.te_x + length * pose.te_dir_x, pose.te_z + length * pose.te_dir_z


def solve_doublets(body: BodySystem, pose: BodyPose, sigma, phi_wake, tip_x, tip_z):
    """Solve the Dirichlet system with the explicit Kutta condition.

    Parameters
    ----------
    sigma : (N,) source strengths, m/s.
    phi_wake : (N,) potential of the free wake at the collocation points, m^2/s.
    tip_x, tip_z : end of the trailing-edge wake panel (its start is the TE).

    Returns
    -------
    mu : (N,) body doublet strengths, m^2/s; mu_te : float, the TE wake-panel strength.
    """
    rhs = -(body.S @ sigma) - phi_wake
    d_te = doublet_panel_potentials(pose.cx, pose.cz, pose.te_x, pose.te_z, tip_x, tip_z)
    y = lu_solve(body.D_lu, rhs)
    q = lu_solve(body.D_lu, d_te)
    # Sherman-Morrison for (D + d_te v^T) mu = rhs, v = e_{N-1} - e_0 (Kutta condition)
    vy = y[-1] - y[0]
    vq = q[-1] - q[0]
    mu = y - q * (vy / (1.0 + vq))
    return mu, float(mu[-1] - mu[0])


def surface_velocity(body: BodySystem, pose: BodyPose, mu, sigma):
    """Perturbation velocity on the surface u_b = -dmu/ds s_hat + sigma n_hat (seed), (N,) each."""
    dmu_ds = tangential_derivative(body.ds_weights, mu)
    return -dmu_ds * pose.tx + sigma * pose.nx, -dmu_ds * pose.tz + sigma * pose.nz
