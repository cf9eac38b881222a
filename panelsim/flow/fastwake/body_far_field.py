"""The body's far field for the fast path: a multipole of its sources and doublet vortices.

Wake targets far from the body (beyond ``far_factor`` body radii) get the body's velocity from
one expansion about the body's centre instead of a sum over its N panels, so the body-on-wake
velocity costs O(N + M p) instead of O(N M) (docs/method.md §4.6).
"""
from __future__ import annotations

import numpy as np
from numba import njit

from ..kernels import body_induced_velocity
from .tree import TWO_PI, _HOT


@njit(**_HOT)
def body_multipole(body_x, body_z, sigma, mu, mu_te, zc, mom_s, mom_g, mom_c):
    """Raw moments about zc of a body's source panels and doublet (vortex) nodes.

    The vortex set is that of ``kernels.body_induced_velocity``: node j = 1..N-1 carries
    mu[j] - mu[j-1], the TE node 0 carries mu[0] - mu[N-1] + mu_te, node N (= node 0) nothing.

    Parameters
    ----------
    body_x, body_z : (N+1,) body nodes, m; sigma, mu : (N,) source / doublet strengths
        (m/s, m^2/s).
    mu_te : TE-panel strength, m^2/s. zc : complex expansion centre, m.
    mom_s : (p,) complex128 out, A_q = sigma_j * integral over panel j of (Z - zc)^q ds, exact.
    mom_g : (p,) complex128 out, B_q = sum_j Gamma_j (Z_j - zc)^q.
    mom_c : (K+1, K+1) complex128 out, M_ab = sum_j Gamma_j zeta_j^a conj(zeta_j)^b for
        a + b <= K (zeta_j = Z_j - zc), for the Krasny correction of :func:`body_far_velocity`.
    """
    N = sigma.shape[0]
    n1 = mom_s.shape[0]
    for q in range(n1):
        mom_s[q] = 0.0
        mom_g[q] = 0.0
    for j in range(N):
        za = complex(body_x[j], body_z[j]) - zc
        zb = complex(body_x[j + 1], body_z[j + 1]) - zc
        L = abs(zb - za)
        if L == 0.0:
            continue
        e = (zb - za) / L
        pa = za
        pb = zb
        for q in range(n1):
            mom_s[q] += sigma[j] * (pb - pa) / ((q + 1) * e)
            pa *= za
            pb *= zb
    K = mom_c.shape[0] - 1
    mom_c[:, :] = 0.0
    for j in range(N):
        g = mu[0] - mu[N - 1] + mu_te if j == 0 else mu[j] - mu[j - 1]
        w = complex(body_x[j], body_z[j]) - zc
        pw = 1.0 + 0j
        for q in range(n1):
            mom_g[q] += g * pw
            pw *= w
        pa = g + 0j
        for a in range(K + 1):
            pb = pa
            for b in range(K + 1 - a):
                mom_c[a, b] += pb
                pb *= w.conjugate()
            pa *= w


@njit(**_HOT)
def body_far_velocity(px, pz, idx, zc, mom_s, mom_g, mom_c, delta, out_u, out_w):
    """ADD the body's far-field velocity at targets px[idx], pz[idx] (multipole about zc).

    With Z = target - zc: u - i w = (1/2 pi) [sum_q A_q Z^-(q+1)
    - i (sum_q B_q Z^-(q+1) - delta^2 sum_{a+b<=K} (a+1) M_ab Z^-(a+2) conj(Z)^-(b+1))].
    The last sum is the leading Krasny-blob correction, conj(w)/(|w|^2 + delta^2) =
    1/w - delta^2 w^-2 conj(w)^-1 + O(delta^4/|w|^4), expanded about zc.
    """
    n1 = mom_s.shape[0]
    K = mom_c.shape[0] - 1
    d2 = delta * delta
    for ii in range(idx.shape[0]):
        i = idx[ii]
        Z = complex(px[i], pz[i]) - zc
        inv = 1.0 / Z
        ss = mom_s[n1 - 1]
        sg = mom_g[n1 - 1]
        for q in range(n1 - 2, -1, -1):
            ss = ss * inv + mom_s[q]
            sg = sg * inv + mom_g[q]
        ss *= inv
        sg *= inv
        # Krasny corrections: T1 = sum (a+1) M_ab Z^-(a+2) Zc^-(b+1),
        # T2 = sum C(a+2, 2) (b+1) M_ab Z^-(a+3) Zc^-(b+2)   (Zc = conj(Z))
        invc = inv.conjugate()
        t1 = 0j
        t2 = 0j
        pa = inv * inv
        for a in range(K + 1):
            h1 = 0j
            h2 = 0j
            pb = invc
            for b in range(K + 1 - a):
                m = mom_c[a, b] * pb
                h1 += m
                h2 += (b + 1) * m
                pb *= invc
            t1 += (a + 1) * pa * h1
            t2 += (0.5 * (a + 1) * (a + 2)) * pa * h2
            pa *= inv
        corr = t1 - d2 * (inv * invc) * t2
        W = (ss - 1j * (sg - d2 * corr)) / TWO_PI
        out_u[i] += W.real
        out_w[i] -= W.imag


@njit(cache=True)
def _split_far(px, pz, zc, r_far):
    """Indices of the targets farther than r_far from zc, and of the others."""
    M = px.shape[0]
    far = np.empty(M, dtype=np.int64)
    near = np.empty(M, dtype=np.int64)
    nf = 0
    nn = 0
    r2 = r_far * r_far
    for i in range(M):
        if (px[i] - zc.real) ** 2 + (pz[i] - zc.imag) ** 2 > r2:
            far[nf] = i
            nf += 1
        else:
            near[nn] = i
            nn += 1
    return far[:nf], near[:nn]


KC = 6  # total degree of the bivariate Krasny-correction moments of the body far field


def body_induced_velocity_fast(px, pz, body_x, body_z, sigma, mu, mu_te, delta, near_factor,
                               out_u, out_w, far_factor=3.0, order=18):
    """``kernels.body_induced_velocity`` with a multipole far field (same arguments, ADDs).

    Targets closer than ``far_factor`` body radii (max node distance from the bbox centre)
    to the body's centre go to ``kernels.body_induced_velocity`` unchanged; the others get the
    body's ``order``-term multipole (:func:`body_multipole`, :func:`body_far_velocity`): exact
    line-source moments, and the doublet nodes' vortices with Krasny corrections to
    O(delta^4/r^4). O(N + M order) instead of O(N M); ~1e-5 relative rms at far_factor=3.

    Parameters
    ----------
    px, pz : (M,) targets, m; body_x, body_z : (N+1,) body nodes, m; sigma, mu : (N,) strengths.
    mu_te : TE-panel strength; delta : Krasny core, m; near_factor : as in kernels.
    out_u, out_w : (M,) float64, modified in place.
    far_factor : float, far-field radius / body radius (the series converges like
        far_factor^-order).
    order : int, number of multipole terms.
    """
    px = np.ascontiguousarray(px, dtype=np.float64)
    pz = np.ascontiguousarray(pz, dtype=np.float64)
    BodyFarField(body_x, body_z, sigma, mu, mu_te, order).add_velocity(
        px, pz, body_x, body_z, sigma, mu, mu_te, delta, near_factor, out_u, out_w, far_factor)


class BodyFarField:
    """A body's multipole at one instant (:func:`body_multipole` about the centre of its
    bounding box), kept so that several target sets can use it (a school's rollup evaluates
    every body at every wake); :meth:`add_velocity` is :func:`body_induced_velocity_fast`.

    Parameters
    ----------
    body_x, body_z : (N+1,) body nodes, m; sigma, mu : (N,) strengths; mu_te : TE-panel strength.
    order : int, number of multipole terms.
    """

    def __init__(self, body_x, body_z, sigma, mu, mu_te, order=18):
        x0, x1, z0, z1 = body_x.min(), body_x.max(), body_z.min(), body_z.max()
        self.zc = complex(0.5 * (x0 + x1), 0.5 * (z0 + z1))
        self.r_body = float(np.sqrt(((body_x - self.zc.real) ** 2
                                     + (body_z - self.zc.imag) ** 2).max()))
        self.mom_s = np.empty(order, dtype=np.complex128)
        self.mom_g = np.empty(order, dtype=np.complex128)
        self.mom_c = np.empty((KC + 1, KC + 1), dtype=np.complex128)
        body_multipole(body_x, body_z, sigma, mu, mu_te, self.zc, self.mom_s, self.mom_g,
                       self.mom_c)

    def add_velocity(self, px, pz, body_x, body_z, sigma, mu, mu_te, delta, near_factor,
                     out_u, out_w, far_factor=3.0):
        """ADD the body's velocity at targets: ``kernels.body_induced_velocity`` within
        ``far_factor`` body radii of the centre, the multipole beyond."""
        far, near = _split_far(px, pz, self.zc, far_factor * self.r_body)
        if near.shape[0]:
            un = np.zeros(near.shape[0])
            wn = np.zeros(near.shape[0])
            body_induced_velocity(px[near], pz[near], body_x, body_z, sigma, mu, mu_te, delta,
                                  near_factor, un, wn)
            out_u[near] += un
            out_w[near] += wn
        if far.shape[0]:
            body_far_velocity(px, pz, far, self.zc, self.mom_s, self.mom_g, self.mom_c, delta,
                              out_u, out_w)
