"""Compiled kernels of the school's rollup: the bodies' terms (docs/method.md §7), used by
panelsim.school.rollup for three or more bodies.

cross_body_velocity: every body's multipole series (fastwake.body_far_field) vectorised over
the targets, and its TE-panel tip. school_body_velocity: every body's far field, tip and exact
near-field panel sums at every target set of a step in one call, except at the wake nodes
where school_wakes.school_wake_velocity took the body's far field (``covered``).
body_multipoles: every body's far-field moments in one call. Same series and kernels as the
per-pair path (BodyFarField, kernels.body_induced_velocity), so at the nodes they evaluate the
numbers differ from it by round-off only. The wakes' terms are panelsim.school.wakes. Lengths
in m, velocities in m/s.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..flow.fastwake.body_far_field import body_multipole
from ..flow.fastwake.tree import _HOT, TWO_PI
from ..flow.kernels import body_induced_velocity

#: terms of each body's multipole (BodyFarField's default, the lone body's)
FAR_ORDER = 18
_SOA_CHUNK = 64   # targets per pass of _far_velocity_soa


@njit(inline="always")
def _cmul(ar, ai, br, bi):
    """(ar + i ai)(br + i bi) in real arithmetic, so that the loops over targets vectorise."""
    return ar * br - ai * bi, ar * bi + ai * br


@njit(**_HOT)
def _far_velocity_soa(zr, zi, sr, si, mom_s, mom_g, mom_c, d2, out_u, out_w):
    """fastwake.body_far_velocity at targets Z = zr + i zi relative to the body centre,
    each term an elementwise loop over the targets (real arithmetic, so that it vectorises):
    the same series in the same Horner order, so it differs from body_far_velocity by
    round-off only. sr, si: (>= 7 M) scratch."""
    M = zr.shape[0]
    n1 = mom_s.shape[0]
    K = mom_c.shape[0] - 1
    ir = sr[0:M]       # 1/Z
    ii = si[0:M]
    ar = sr[M:2 * M]   # sum_q A_q Z^-(q+1) (sources), then u - i w
    ai = si[M:2 * M]
    gr = sr[2 * M:3 * M]   # sum_q B_q Z^-(q+1) (vortices)
    gi = si[2 * M:3 * M]
    t1r = sr[3 * M:4 * M]
    t1i = si[3 * M:4 * M]
    t2r = sr[4 * M:5 * M]
    t2i = si[4 * M:5 * M]
    h1r = sr[5 * M:6 * M]
    h1i = si[5 * M:6 * M]
    h2r = sr[6 * M:7 * M]
    h2i = si[6 * M:7 * M]
    for t in range(M):
        r2 = zr[t] * zr[t] + zi[t] * zi[t]
        ir[t] = zr[t] / r2
        ii[t] = -zi[t] / r2
        ar[t] = mom_s[n1 - 1].real
        ai[t] = mom_s[n1 - 1].imag
        gr[t] = mom_g[n1 - 1].real
        gi[t] = mom_g[n1 - 1].imag
        t1r[t] = 0.0
        t1i[t] = 0.0
        t2r[t] = 0.0
        t2i[t] = 0.0
    for q in range(n1 - 2, -1, -1):
        msr, msi = mom_s[q].real, mom_s[q].imag
        mgr, mgi = mom_g[q].real, mom_g[q].imag
        for t in range(M):
            a = ar[t] * ir[t] - ai[t] * ii[t] + msr
            ai[t] = ar[t] * ii[t] + ai[t] * ir[t] + msi
            ar[t] = a
            g = gr[t] * ir[t] - gi[t] * ii[t] + mgr
            gi[t] = gr[t] * ii[t] + gi[t] * ir[t] + mgi
            gr[t] = g
    # Krasny corrections (body_far_velocity): T1 = sum_a (a+1) Z^-(a+2) h1_a,
    # T2 = sum_a C(a+2, 2) Z^-(a+3) h2_a, h1_a = sum_b M_ab conj(Z)^-(b+1), h2_a the same with
    # (b+1) M_ab; both by Horner in 1/Z over a and in conj(1/Z) = ir - i ii over b
    for a in range(K, -1, -1):
        nb = K + 1 - a
        for t in range(M):
            h1r[t] = 0.0
            h1i[t] = 0.0
            h2r[t] = 0.0
            h2i[t] = 0.0
        for b in range(nb - 1, -1, -1):
            mr, mi = mom_c[a, b].real, mom_c[a, b].imag
            f = b + 1.0
            for t in range(M):
                # h = (h + m) conj(1/Z)
                xr = h1r[t] + mr
                xi = h1i[t] + mi
                h1r[t] = xr * ir[t] + xi * ii[t]
                h1i[t] = xi * ir[t] - xr * ii[t]
                xr = h2r[t] + f * mr
                xi = h2i[t] + f * mi
                h2r[t] = xr * ir[t] + xi * ii[t]
                h2i[t] = xi * ir[t] - xr * ii[t]
        c1 = a + 1.0
        c2 = 0.5 * (a + 1) * (a + 2)
        for t in range(M):
            # T = (T + c h_a) / Z
            xr = t1r[t] + c1 * h1r[t]
            xi = t1i[t] + c1 * h1i[t]
            t1r[t] = xr * ir[t] - xi * ii[t]
            t1i[t] = xr * ii[t] + xi * ir[t]
            xr = t2r[t] + c2 * h2r[t]
            xi = t2i[t] + c2 * h2i[t]
            t2r[t] = xr * ir[t] - xi * ii[t]
            t2i[t] = xr * ii[t] + xi * ir[t]
    for t in range(M):
        # ss, sg, T1, T2 times 1/Z (T's powers Z^-(a+2); the |1/Z|^2 of T2 below)
        ar[t], ai[t] = _cmul(ar[t], ai[t], ir[t], ii[t])
        gr[t], gi[t] = _cmul(gr[t], gi[t], ir[t], ii[t])
        t1r[t], t1i[t] = _cmul(t1r[t], t1i[t], ir[t], ii[t])
        t2r[t], t2i[t] = _cmul(t2r[t], t2i[t], ir[t], ii[t])
        # corr = T1 - d2 |1/Z|^2 T2 ; W = (ss - i (sg - d2 corr)) / 2 pi
        m2 = ir[t] * ir[t] + ii[t] * ii[t]
        cr = t1r[t] - d2 * m2 * t2r[t]
        ci = t1i[t] - d2 * m2 * t2i[t]
        vr = gr[t] - d2 * cr
        vi = gi[t] - d2 * ci
        out_u[t] += (ar[t] + vi) / TWO_PI
        out_w[t] -= (ai[t] - vr) / TWO_PI


@njit(cache=True)
def cross_body_velocity(px, pz, sources, zc, r_far, mom_s, mom_g, mom_c, delta, tip_x, tip_z,
                        tip_gamma, skip, out_u, out_w):
    """ADD the far-field velocity of several bodies (fastwake.body_far_velocity's series, to
    round-off) at the targets beyond each one's far-field radius, and each body's TE-panel tip
    vortex (Krasny blob, as kernels.blob_velocity) at all targets, m/s.

    Parameters
    ----------
    px, pz : (M,) targets, m. sources : (S,) int64, the bodies to evaluate (indices b below,
        B >= S bodies given). zc : (B,) complex body centres, m; r_far : (B,) far-field radii
        (fastwake's BodyFarField.add_velocity: 3 body radii), m; mom_s, mom_g : (B, q) and
        mom_c : (B, KC+1, KC+1) the bodies' moments
        (fastwake.body_multipole).
    delta : (B,) Krasny cores, m. tip_x, tip_z, tip_gamma : (B,) tip vortices (m, m^2/s).
    skip : (S, M) bool, or (S, 0): the targets whose far field and near sums of body
        sources[k] are left out (school_wakes.school_wake_velocity took them; its tip is not).
    out_u, out_w : (M,) float64, ADDed.

    Returns
    -------
    near : (S, M) int64, row k's first n_near[k] entries the targets within r_far of body
        sources[k] (left to the caller: kernels.body_induced_velocity); n_near : (S,) int64.
    """
    M = px.shape[0]
    S = sources.shape[0]
    near = np.empty((S, M), dtype=np.int64)
    n_near = np.zeros(S, dtype=np.int64)
    idx = np.empty(M, dtype=np.int64)
    zr = np.empty(M)
    zi = np.empty(M)
    fu = np.empty(M)
    fw = np.empty(M)
    sr = np.empty(7 * min(M, _SOA_CHUNK))
    si = np.empty(7 * min(M, _SOA_CHUNK))
    masked = skip.shape[1] > 0
    for k in range(S):
        b = sources[k]
        r2 = r_far[b] * r_far[b]
        nf = 0
        for i in range(M):
            if masked and skip[k, i]:
                continue
            dx = px[i] - zc[b].real
            dz = pz[i] - zc[b].imag
            if dx * dx + dz * dz > r2:
                idx[nf] = i
                zr[nf] = dx
                zi[nf] = dz
                fu[nf] = 0.0
                fw[nf] = 0.0
                nf += 1
            else:
                near[k, n_near[k]] = i
                n_near[k] += 1
        # in chunks whose 14 scratch rows stay in the L1 cache (each target's terms are
        # independent of the others': the same numbers)
        for c0 in range(0, nf, _SOA_CHUNK):
            c1 = min(c0 + _SOA_CHUNK, nf)
            _far_velocity_soa(zr[c0:c1], zi[c0:c1], sr, si, mom_s[b], mom_g[b], mom_c[b],
                              delta[b] * delta[b], fu[c0:c1], fw[c0:c1])
        for k in range(nf):
            out_u[idx[k]] += fu[k]
            out_w[idx[k]] += fw[k]
        d2 = delta[b] * delta[b]
        g = tip_gamma[b] / TWO_PI
        for i in range(M):
            dx = px[i] - tip_x[b]
            dz = pz[i] - tip_z[b]
            r2 = dx * dx + dz * dz + d2
            if r2 > 0.0:
                out_u[i] -= g * dz / r2
                out_w[i] += g * dx / r2
    return near, n_near


@njit(cache=True)
def school_body_velocity(tx, tz, t_off, bodies, zc, r_far, mom_s, mom_g, mom_c, delta, tip_x,
                         tip_z, tip_gamma, body_x, body_z, n_off, sigma, mu, s_off, mu_te,
                         near_factor, covered, target_node, out_u, out_w):
    """ADD, at every target set of the school, the velocity of every fast body and its TE-panel
    tip: its far field and tip (:func:`cross_body_velocity`), then its exact panel sums at the
    targets within its far-field radius (kernels.body_induced_velocity), in body order. One
    call per step instead of one per pair: the same operations, so the per-pair numbers to
    round-off.

    Parameters
    ----------
    tx, tz : stacked target sets (set j: t_off[j]:t_off[j+1]), m; out_u, out_w : the same
        layout, ADDed. bodies : (S,) int64 rows of the fast bodies in the stacked body arrays
        (zc .. tip_gamma as for cross_body_velocity; body_x, body_z at n_off, sigma, mu at
        s_off, mu_te : (B,) their singularities; near_factor as kernels').
    covered : (B, n) bool, and target_node : (M,) int64: the targets t_off[j] + t of set j
        (t < its size - 1: the nodes before its tip) are the nodes target_node[j] + t of the
        layout of covered (-1: none); a body's far field and near sums are left out where
        covered (school_wakes.school_wake_velocity evaluated it there). covered (B, 0): none.
    """
    M = t_off.shape[0] - 1
    S = bodies.shape[0]
    if S == 0:
        return
    for j in range(M):
        a, b = t_off[j], t_off[j + 1]
        if b == a:
            continue
        px = tx[a:b]
        pz = tz[a:b]
        u = out_u[a:b]
        w = out_w[a:b]
        node = target_node[j] if covered.shape[1] else -1
        skip = np.zeros((S, b - a if node >= 0 else 0), dtype=np.bool_)
        if node >= 0:
            for k in range(S):
                skip[k, :b - a - 1] = covered[bodies[k], node:node + b - a - 1]
        near, n_near = cross_body_velocity(px, pz, bodies, zc, r_far, mom_s, mom_g, mom_c,
                                           delta, tip_x, tip_z, tip_gamma, skip, u, w)
        for k in range(S):
            nk = n_near[k]
            if nk:
                i = bodies[k]
                idx = near[k, :nk]
                un = np.zeros(nk)
                wn = np.zeros(nk)
                body_induced_velocity(px[idx], pz[idx], body_x[n_off[i]:n_off[i + 1]],
                                      body_z[n_off[i]:n_off[i + 1]],
                                      sigma[s_off[i]:s_off[i + 1]],
                                      mu[s_off[i]:s_off[i + 1]], mu_te[i], delta[i],
                                      near_factor, un, wn)
                for q in range(nk):
                    u[idx[q]] += un[q]
                    w[idx[q]] += wn[q]


@njit(cache=True)
def body_multipoles(body_x, body_z, n_off, sigma, mu, s_off, mu_te, order, kc):
    """Every body's BodyFarField (fastwake.body_far_field: centre of its bounding box, radius,
    body_multipole's moments) in one call, the same operations: bodies stacked as in
    :func:`school_body_velocity`. Returns zc (B,) complex, r_body (B,) m, mom_s, mom_g
    (B, order) and mom_c (B, kc+1, kc+1) complex."""
    B = n_off.shape[0] - 1
    zc = np.empty(B, dtype=np.complex128)
    r_body = np.empty(B)
    mom_s = np.empty((B, order), dtype=np.complex128)
    mom_g = np.empty((B, order), dtype=np.complex128)
    mom_c = np.empty((B, kc + 1, kc + 1), dtype=np.complex128)
    for i in range(B):
        bx = body_x[n_off[i]:n_off[i + 1]]
        bz = body_z[n_off[i]:n_off[i + 1]]
        c = complex(0.5 * (bx.min() + bx.max()), 0.5 * (bz.min() + bz.max()))
        r2 = 0.0
        for k in range(bx.shape[0]):
            dx = bx[k] - c.real
            dz = bz[k] - c.imag
            r2 = max(r2, dx * dx + dz * dz)
        zc[i] = c
        r_body[i] = math.sqrt(r2)
        body_multipole(bx, bz, sigma[s_off[i]:s_off[i + 1]], mu[s_off[i]:s_off[i + 1]],
                       mu_te[i], c, mom_s[i], mom_g[i], mom_c[i])
    return zc, r_body, mom_s, mom_g, mom_c
