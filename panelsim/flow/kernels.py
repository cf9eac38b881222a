"""Numba kernels: constant-strength line panels and desingularised point vortices (2-D).

Conventions used everywhere in panelsim
---------------------------------------
* A panel runs from node P1 = (x1, z1) to node P2 = (x2, z2); its unit tangent is
  t = (P2 - P1)/|P2 - P1| and its normal is t rotated by +90 degrees, n = (-t_z, t_x).
  Body nodes run TE -> lower surface -> LE -> upper surface -> TE, so n points out of the body.
* Unit-strength source panel (Katz & Plotkin 2001, eq. 10.21, with the constant term kept):
  phi = 1/(4 pi) [ (x-x1) ln r1^2 - (x-x2) ln r2^2 + 2 z (th2 - th1) - 2 L ]  (panel frame).
* Unit-strength doublet panel (seed eq. IntPertPot with -mu = phi_outside - phi_inside):
  phi = -(th2 - th1)/(2 pi), th_k = atan2(z, x - x_k) in the panel frame; the jump across the
  panel from its -n side to its +n side is -mu. The inside (-n side) limit at the panel is +mu/2.
* A constant doublet panel of strength mu is a vortex pair: +mu at P1 and -mu at P2, with the
  vortex potential phi = Gamma theta / (2 pi) (counter-clockwise positive). Velocities of doublet
  elements are therefore point-vortex velocities; Krasny's (1986) desingularised kernel
  u = Gamma/(2 pi) * (-(z - z0), x - x0)/(r^2 + delta^2)   (seed, Biot-Savart eq.)
  is used for everything that moves the wake.
* A wake *chain* stores nodes 0..n (oldest first); panel k (k = 0..n-1) runs from
  P1 = node k+1 to P2 = node k with strength mu[k]. Node circulation
  Gamma_j = mu[j-1] - mu[j] (mu[-1] = 0, mu[n] = 0).

All lengths in metres, velocities in m/s, potentials in m^2/s per unit strength.
"""
import math

import numpy as np
from numba import njit, prange

TWO_PI = 2.0 * math.pi
FOUR_PI = 4.0 * math.pi


@njit(cache=True)
def _subtended_angle(px, pz, x1, z1, x2, z2):
    """th2 - th1 in (-pi, pi]: the angle P1 -> P2 seen from p (rotation invariant)."""
    ax, az = px - x1, pz - z1
    bx, bz = px - x2, pz - z2
    return math.atan2(ax * bz - az * bx, ax * bx + az * bz)


@njit(cache=True)
def _panel_frame(px, pz, x1, z1, x2, z2):
    """Panel length, unit tangent, target in the panel frame (x along t from P1, z along n) and
    the squared distances to P1 and P2."""
    L = math.hypot(x2 - x1, z2 - z1)
    tx, tz = (x2 - x1) / L, (z2 - z1) / L
    dx, dz = px - x1, pz - z1
    xl = dx * tx + dz * tz
    zl = -dx * tz + dz * tx
    return L, tx, tz, xl, zl, xl * xl + zl * zl, (xl - L) * (xl - L) + zl * zl


@njit(cache=True)
def doublet_panel_potential(px, pz, x1, z1, x2, z2):
    """Potential at (px, pz) of a unit constant-strength doublet panel P1 -> P2. Scalar floats."""
    return -_subtended_angle(px, pz, x1, z1, x2, z2) / TWO_PI


@njit(cache=True)
def source_panel_potential(px, pz, x1, z1, x2, z2):
    """Potential at (px, pz) of a unit constant-strength source panel P1 -> P2 (exact).

    Unit strength means a volume flux of 1 m^2/s per metre of panel.
    """
    L, tx, tz, xl, zl, r1sq, r2sq = _panel_frame(px, pz, x1, z1, x2, z2)
    term1 = xl * math.log(r1sq) if r1sq > 0.0 else 0.0
    term2 = (xl - L) * math.log(r2sq) if r2sq > 0.0 else 0.0
    dth = _subtended_angle(px, pz, x1, z1, x2, z2)
    return (term1 - term2 + 2.0 * zl * dth - 2.0 * L) / FOUR_PI


@njit(cache=True)
def source_panel_velocity(px, pz, x1, z1, x2, z2):
    """Velocity (u, w) at (px, pz) induced by a unit source panel P1 -> P2 (exact, K&P eq. 10.23).

    On the panel itself (z_local = 0, inside the panel) the limit from the +n side is returned.
    """
    L, tx, tz, xl, zl, r1sq, r2sq = _panel_frame(px, pz, x1, z1, x2, z2)
    ul = math.log(r1sq / r2sq) / FOUR_PI if (r1sq > 0.0 and r2sq > 0.0) else 0.0
    dth = _subtended_angle(px, pz, x1, z1, x2, z2)
    if zl == 0.0 and 0.0 < xl < L:
        dth = math.pi
    wl = dth / TWO_PI
    return ul * tx - wl * tz, ul * tz + wl * tx


@njit(cache=True)
def vortex_velocity(px, pz, x0, z0, gamma, delta):
    """Velocity at p of a point vortex of circulation gamma at (x0, z0), Krasny core delta.

    delta = 0 gives the singular Biot-Savart law (and zero velocity at the vortex itself).
    """
    dx, dz = px - x0, pz - z0
    r2 = dx * dx + dz * dz + delta * delta
    if r2 == 0.0:
        return 0.0, 0.0
    c = gamma / (TWO_PI * r2)
    return -c * dz, c * dx


@njit(cache=True)
def doublet_panel_velocity(px, pz, x1, z1, x2, z2, delta):
    """Velocity at p of a unit doublet panel P1 -> P2 = vortex +1 at P1 and -1 at P2."""
    u1, w1 = vortex_velocity(px, pz, x1, z1, 1.0, delta)
    u2, w2 = vortex_velocity(px, pz, x2, z2, -1.0, delta)
    return u1 + u2, w1 + w2


@njit(cache=True)
def influence_matrices(cx, cz, body_x, body_z):
    """Source and doublet influence matrices of a closed body.

    Parameters
    ----------
    cx, cz : (M,) collocation points.
    body_x, body_z : (N+1,) panel nodes; panel j runs from node j to node j+1.

    Returns
    -------
    S, D : (M, N) potentials at collocation point i of unit source / doublet on panel j.
    """
    M = cx.shape[0]
    N = body_x.shape[0] - 1
    S = np.empty((M, N))
    D = np.empty((M, N))
    for i in range(M):
        for j in range(N):
            x1, z1, x2, z2 = body_x[j], body_z[j], body_x[j + 1], body_z[j + 1]
            S[i, j] = source_panel_potential(cx[i], cz[i], x1, z1, x2, z2)
            D[i, j] = doublet_panel_potential(cx[i], cz[i], x1, z1, x2, z2)
    return S, D


@njit(cache=True)
def doublet_panel_potentials(px, pz, x1, z1, x2, z2):
    """(M,) potentials at targets of one unit doublet panel P1 -> P2."""
    out = np.empty(px.shape[0])
    for i in range(px.shape[0]):
        out[i] = doublet_panel_potential(px[i], pz[i], x1, z1, x2, z2)
    return out


@njit(cache=True, parallel=True)
def chain_potential(px, pz, wx, wz, mu, n_panels):
    """Potential at targets of a wake chain of doublet panels (exact, no desingularisation).

    Parameters
    ----------
    px, pz : (M,) targets.
    wx, wz : (>= n_panels+1,) chain nodes, oldest first; panel k runs node k+1 -> node k.
    mu : (>= n_panels,) panel strengths.
    n_panels : number of panels used.

    Returns
    -------
    (M,) potential, m^2/s.
    """
    M = px.shape[0]
    out = np.zeros(M)
    for i in prange(M):
        s = 0.0
        for k in range(n_panels):
            s += mu[k] * _subtended_angle(px[i], pz[i], wx[k + 1], wz[k + 1], wx[k], wz[k])
        out[i] = -s / TWO_PI
    return out


@njit(cache=True)
def chain_node_circulation(mu, n_panels, out):
    """Node circulations of a chain: out[j] = mu[j-1] - mu[j], j = 0..n_panels. Returns out."""
    prev = 0.0
    for j in range(n_panels):
        out[j] = prev - mu[j]
        prev = mu[j]
    out[n_panels] = prev
    return out


@njit(cache=True, parallel=True)
def blob_velocity(px, pz, sx, sz, gamma, n_sources, delta, out_u, out_w):
    """Add to (out_u, out_w) the Krasny-blob velocity at targets of n_sources point vortices.

    O(M * n_sources) direct summation (the reference for the fast wake evaluation).
    """
    M = px.shape[0]
    d2 = delta * delta
    for i in prange(M):
        u = 0.0
        w = 0.0
        xi = px[i]
        zi = pz[i]
        for j in range(n_sources):
            dx = xi - sx[j]
            dz = zi - sz[j]
            r2 = dx * dx + dz * dz + d2
            if r2 > 0.0:
                c = gamma[j] / r2
                u -= c * dz
                w += c * dx
        out_u[i] += u / TWO_PI
        out_w[i] += w / TWO_PI


@njit(cache=True, parallel=True)
def source_panels_velocity(px, pz, body_x, body_z, sigma, out_u, out_w):
    """Add to (out_u, out_w) the exact velocity at targets of source panels with strengths sigma."""
    M = px.shape[0]
    N = sigma.shape[0]
    for i in prange(M):
        u = 0.0
        w = 0.0
        for j in range(N):
            du, dw = source_panel_velocity(px[i], pz[i], body_x[j], body_z[j], body_x[j + 1],
                                           body_z[j + 1])
            u += sigma[j] * du
            w += sigma[j] * dw
        out_u[i] += u
        out_w[i] += w


@njit(cache=True, parallel=True)
def source_panels_potential(px, pz, body_x, body_z, sigma):
    """(M,) exact potential at targets of source panels with strengths sigma."""
    M = px.shape[0]
    out = np.zeros(M)
    for i in prange(M):
        s = 0.0
        for j in range(sigma.shape[0]):
            s += sigma[j] * source_panel_potential(px[i], pz[i], body_x[j], body_z[j],
                                                   body_x[j + 1], body_z[j + 1])
        out[i] = s
    return out


# 3-point Gauss-Legendre nodes/weights on [0, 1]
_GL3_S = np.array([0.5 - 0.5 * math.sqrt(0.6), 0.5, 0.5 + 0.5 * math.sqrt(0.6)])
_GL3_W = np.array([5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0])


@njit(cache=True, parallel=True)
def body_induced_velocity(px, pz, body_x, body_z, sigma, mu, mu_te, delta, near_factor,
                          out_u, out_w):
    """Add the velocity induced by the body and its trailing-edge panel at targets (rollup).

    Body sources: exact panel formula within ``near_factor`` panel lengths of the panel midpoint,
    3-point Gauss quadrature of point sources beyond (relative error ~ (L/2r)^6). Body doublets and
    the TE panel are vortex pairs with Krasny's kernel (seed): node j of the body carries
    mu_j - mu_{j-1}; the TE node's total (mu_0 - mu_{N-1} + mu_te) vanishes by the Kutta
    condition; the TE-panel tip's vortex is handled with the wake (WakeState.tip_circulation,
    velocity.induced_velocity).

    Parameters
    ----------
    px, pz : (M,) targets; body_x, body_z : (N+1,) body nodes; sigma, mu : (N,) strengths.
    mu_te : TE-panel strength (its +mu_te vortex sits on the TE node).
    """
    M = px.shape[0]
    N = sigma.shape[0]
    d2 = delta * delta
    te_gamma = mu[0] - mu[N - 1] + mu_te
    for i in prange(M):
        xi = px[i]
        zi = pz[i]
        u = 0.0
        w = 0.0
        for j in range(N):
            x1 = body_x[j]
            z1 = body_z[j]
            x2 = body_x[j + 1]
            z2 = body_z[j + 1]
            mxj = 0.5 * (x1 + x2)
            mzj = 0.5 * (z1 + z2)
            L2 = (x2 - x1) ** 2 + (z2 - z1) ** 2
            r2m = (xi - mxj) ** 2 + (zi - mzj) ** 2
            if r2m < near_factor * near_factor * L2:
                du, dw = source_panel_velocity(xi, zi, x1, z1, x2, z2)
                u += sigma[j] * du
                w += sigma[j] * dw
            else:
                L = math.sqrt(L2)
                for q in range(3):
                    sx = x1 + _GL3_S[q] * (x2 - x1)
                    sz = z1 + _GL3_S[q] * (z2 - z1)
                    dx = xi - sx
                    dz = zi - sz
                    c = sigma[j] * L * _GL3_W[q] / (TWO_PI * (dx * dx + dz * dz))
                    u += c * dx
                    w += c * dz
        # body doublet vortices at interior nodes, and the TE node remainder (zero with Kutta)
        for j in range(N + 1):
            if j == 0:
                g = te_gamma
            elif j == N:
                continue
            else:
                g = mu[j] - mu[j - 1]
            dx = xi - body_x[j]
            dz = zi - body_z[j]
            r2 = dx * dx + dz * dz + d2
            c = g / (TWO_PI * r2)
            u -= c * dz
            w += c * dx
        out_u[i] += u
        out_w[i] += w
