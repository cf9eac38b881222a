"""Compiled kernels of the school's pair terms (docs/method.md §7): the onset flow of the other
wakes with its potential rate, and the far-field expansion of a body's panels.

Both use the complex form (Z = x + i z): a point vortex Gamma at Z_k has the conjugate velocity
u - i w = -i Gamma / (2 pi (Z - Z_k)), so the onset velocity and the rate term
sum_k u_k(Z) . dZ_k/dt = Re[(u_k - i w_k)(dx_k/dt + i dz_k/dt)] are one Cauchy sum
S(Z) = sum_k W_k / (Z - Z_k) with complex weights W_k (Gamma_k, resp. Gamma_k dZ_k/dt).
Sources far from a target set go through a local (Taylor) expansion about the set's centre c
(Greengard & Rokhlin 1987): 1/(Z - Z_k) = -sum_n (Z - c)^n / (Z_k - c)^(n+1), the coefficients
summed over the far sources once and evaluated at every target, O((n_far + N) p) instead of
O(n_far N). Near sources keep the exact Gaussian-core kernel.

Lengths in m, circulations in m^2/s, velocities in m/s.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..flow.kernels import doublet_panel_potential

#: a source is "far" from a target set of radius R about c if |Z_k - c| >= R / FAR_RATIO; the
#: terms of its expansion then fall at least as FAR_RATIO^n
FAR_RATIO = 0.5
#: ... and if it is at least CORE_MARGIN core sizes from every target: there the Gaussian core
#: differs from the point vortex by exp(-CORE_MARGIN^2) = 2e-16 (relative)
CORE_MARGIN = 6.0
#: relative truncation of each far source's expansion (its last term / its first term)
ONSET_TOLERANCE = 1e-16
#: most terms a far source can need: FAR_RATIO^n < ONSET_TOLERANCE (1 - FAR_RATIO)
ONSET_TERMS = 56


@njit(cache=True)
def _core(r2, d2):
    """(1 - exp(-r^2/delta^2)) / r^2: the Gaussian-core vortex's 1/r^2, -> 1/delta^2 at r = 0."""
    if r2 == 0.0:
        return 1.0 / d2
    return -math.expm1(-r2 / d2) / r2


@njit(cache=True, fastmath=True)
def _sum_and_advance(tr, ti, qr, qi, n):
    """Sum of the terms 0..n-1 (complex), each then multiplied by its ratio: one term of the
    local expansion of n far sources. fastmath lets the sum be reordered (vectorised); it
    changes it by round-off only."""
    sr = 0.0
    si = 0.0
    for m in range(n):
        sr += tr[m]
        si += ti[m]
    for m in range(n):
        a = tr[m] * qr[m] - ti[m] * qi[m]
        ti[m] = tr[m] * qi[m] + ti[m] * qr[m]
        tr[m] = a
    return complex(sr, si)


@njit(cache=True)
def onset_sums(tx, tz, t_off, sx, sz, wr, wi, s_off, delta, out_re, out_im):
    """ADD the Gaussian-core Cauchy sums of every other source set at every target set.

    For target set i (targets t_off[i]:t_off[i+1]) and every source set j != i (sources
    s_off[j]:s_off[j+1]) this adds S(Z) = sum_k W_k (1 - exp(-|d|^2/delta^2)) conj(d)/|d|^2,
    d = Z - Z_k, W_k = wr_k + i wi_k: direct for sources near the set, by a local expansion
    about the set's centroid for the far ones (module docstring; the error of each far source
    is below ONSET_TOLERANCE of its largest term, the Gaussian core's below exp(-36)).
    :func:`onset_plan` then :func:`onset_apply`; a caller with two weight sets on the same
    sources plans once.

    Parameters
    ----------
    tx, tz : (N_t,) targets, m; t_off : (M+1,) int64 offsets of the target sets.
    sx, sz : (N_s,) sources, m; wr, wi : (N_s,) real and imaginary weights; s_off : (M+1,)
        int64 offsets of the source sets (set j belongs to body j).
    delta : (M,) Gaussian core size of each source set, m.
    out_re, out_im : (N_t,) float64, S added in place.
    """
    plan = onset_plan(tx, tz, t_off, sx, sz, s_off, delta)
    onset_apply(tx, tz, t_off, sx, sz, wr, wi, plan, out_re, out_im)


@njit(cache=True)
def onset_plan(tx, tz, t_off, sx, sz, s_off, delta):
    """The weight-independent part of :func:`onset_sums` (same arguments): per target set its
    centre and radius, its near sources with their core sizes, and its far sources sorted by
    their number of terms (most first) with 1 / (Z_k - c).

    Returns
    -------
    tuple (centre (M, 2) m, R (M,) m, n_near (M,), near (M, N_s) source indices, near_d2
    (M, N_s) delta^2 m^2, far (M, N_s) source indices in term order, inv (M, N_s) complex
    1 / (Z_k - c) 1/m, count (M, ONSET_TERMS + 1) far sources with n terms), for
    :func:`onset_apply`.
    """
    M = t_off.shape[0] - 1
    ns = sx.shape[0]
    centre = np.zeros((M, 2))
    radius = np.ones(M)
    n_near = np.zeros(M, dtype=np.int64)
    near = np.empty((M, ns), dtype=np.int64)
    near_d2 = np.empty((M, ns))
    far = np.empty((M, ns), dtype=np.int64)
    inv = np.empty((M, ns), dtype=np.complex128)
    count = np.zeros((M, ONSET_TERMS + 1), dtype=np.int64)
    far_k = np.empty(ns, dtype=np.int64)
    far_terms = np.empty(ns, dtype=np.int64)
    start = np.empty(ONSET_TERMS + 1, dtype=np.int64)
    r2_min = np.empty(ONSET_TERMS + 1)
    log_tol = math.log(ONSET_TOLERANCE)
    for i in range(M):
        t0, t1 = t_off[i], t_off[i + 1]
        if t1 <= t0:
            continue
        cx = tx[t0:t1].mean()
        cz = tz[t0:t1].mean()
        R = 0.0
        for t in range(t0, t1):
            R = max(R, math.hypot(tx[t] - cx, tz[t] - cz))
        R = max(R, 1e-300)
        centre[i, 0] = cx
        centre[i, 1] = cz
        radius[i] = R
        nn = 0
        n_far = 0
        for n in range(1, ONSET_TERMS + 1):
            r2_min[n] = R * R * math.exp(-2.0 * log_tol / n)
        nk = ONSET_TERMS
        for j in range(M):
            if j == i:
                continue
            r_far = max(R / FAR_RATIO, R + CORE_MARGIN * delta[j])
            for k in range(s_off[j], s_off[j + 1]):
                ex = sx[k] - cx
                ez = sz[k] - cz
                r2 = ex * ex + ez * ez
                if r2 < r_far * r_far:
                    near[i, nn] = k
                    near_d2[i, nn] = delta[j] * delta[j]
                    nn += 1
                    continue
                # its terms -W_k / e_k (R / e_k)^n fall as (R/|e_k|)^n: keep them while
                # >= ONSET_TOLERANCE of the first, nk = ceil(2 ln tol / ln(R^2 / r^2)), the
                # least n with r^2 >= r2_min[n]; walked from the previous source's (a chain's
                # nodes are in order along it, so mostly 0 or 1 step: no log per source)
                while nk > 1 and r2 >= r2_min[nk - 1]:
                    nk -= 1
                while nk < ONSET_TERMS and r2 < r2_min[nk]:
                    nk += 1
                far_k[n_far] = k
                far_terms[n_far] = nk
                count[i, nk] += 1
                n_far += 1
        n_near[i] = nn
        # the far sources sorted by their number of terms, most first (counting sort), so
        # that term n sums a prefix; its loop over sources has no dependency but the sum
        acc_n = 0
        for nk in range(ONSET_TERMS, -1, -1):
            start[nk] = acc_n
            acc_n += count[i, nk]
        for m in range(n_far):
            k = far_k[m]
            slot = start[far_terms[m]]
            start[far_terms[m]] += 1
            ex = sx[k] - cx
            ez = sz[k] - cz
            far[i, slot] = k
            inv[i, slot] = complex(ex, -ez) / (ex * ex + ez * ez)     # 1 / e_k
    return centre, radius, n_near, near, near_d2, far, inv, count


@njit(cache=True)
def onset_apply(tx, tz, t_off, sx, sz, wr, wi, plan, out_re, out_im):
    """ADD :func:`onset_sums` (same arguments) for the weights wr + i wi of the sources sx, sz
    planned by :func:`onset_plan`."""
    centre, radius, n_near, near, near_d2, far, inv, count = plan
    M = t_off.shape[0] - 1
    ns = far.shape[1]
    L = np.empty(ONSET_TERMS, dtype=np.complex128)
    tr = np.empty(ns)      # the far sources' current terms and ratios R / e_k, re and im
    ti = np.empty(ns)
    qr = np.empty(ns)
    qi = np.empty(ns)
    for i in range(M):
        t0, t1 = t_off[i], t_off[i + 1]
        if t1 <= t0:
            continue
        cx = centre[i, 0]
        cz = centre[i, 1]
        R = radius[i]
        n_far = 0
        for n in range(ONSET_TERMS + 1):
            n_far += count[i, n]
        for m in range(n_far):
            k = far[i, m]
            t = -complex(wr[k], wi[k]) * inv[i, m]
            tr[m] = t.real
            ti[m] = t.imag
            qr[m] = R * inv[i, m].real
            qi[m] = R * inv[i, m].imag
        n_terms = 0
        active = n_far
        for n in range(ONSET_TERMS):
            active -= count[i, n]          # the sources with n terms are done
            if active <= 0:
                break
            L[n] = _sum_and_advance(tr, ti, qr, qi, active)
            n_terms = n + 1
        for t in range(t0, t1):
            acc = 0j
            if n_terms:
                zeta = complex(tx[t] - cx, tz[t] - cz) / R
                acc = L[n_terms - 1]
                for n in range(n_terms - 2, -1, -1):
                    acc = acc * zeta + L[n]
            sr = acc.real
            si = acc.imag
            for m in range(n_near[i]):
                k = near[i, m]
                dx = tx[t] - sx[k]
                dz = tz[t] - sz[k]
                c = _core(dx * dx + dz * dz, near_d2[i, m])
                # W c conj(d)
                sr += c * (wr[k] * dx + wi[k] * dz)
                si += c * (wi[k] * dx - wr[k] * dz)
            out_re[t] += sr
            out_im[t] += si


@njit(cache=True)
def shed_panel_rates(px, pz, t_off, panels, mu_te, dt, out):
    """ADD the potential rate of the panel every body's sheet gains this step at every OTHER
    body's targets (docs/method.md §7, onset flow): mu_te,j phi_j / dt, phi_j the unit doublet
    panel P1 -> P2 of body j (next tip -> moved tip); a panel of zero length adds nothing.

    Parameters
    ----------
    px, pz : (N_t,) targets, m; t_off : (M+1,) int64 offsets of the bodies' targets.
    panels : (M, 4) each body's (x1, z1, x2, z2), m; mu_te : (M,) strengths, m^2/s; dt : s.
    out : (N_t,) float64, m^2/s^2, added to in place (bodies in order).
    """
    M = t_off.shape[0] - 1
    for j in range(M):
        x1, z1, x2, z2 = panels[j, 0], panels[j, 1], panels[j, 2], panels[j, 3]
        if not (x1 - x2) ** 2 + (z1 - z2) ** 2 > 0.0:
            continue
        for i in range(M):
            if i == j:
                continue
            for t in range(t_off[i], t_off[i + 1]):
                out[t] += mu_te[j] * doublet_panel_potential(px[t], pz[t], x1, z1, x2, z2) / dt


@njit(cache=True)
def onset_sums_direct(tx, tz, t_off, sx, sz, wr, wi, s_off, delta, out_re, out_im):
    """:func:`onset_sums` by the direct O(N_t N_s) sum (the reference of the tests)."""
    M = t_off.shape[0] - 1
    for i in range(M):
        for t in range(t_off[i], t_off[i + 1]):
            sr = 0.0
            si = 0.0
            for j in range(M):
                if j == i:
                    continue
                d2 = delta[j] * delta[j]
                for k in range(s_off[j], s_off[j + 1]):
                    dx = tx[t] - sx[k]
                    dz = tz[t] - sz[k]
                    c = _core(dx * dx + dz * dz, d2)
                    sr += c * (wr[k] * dx + wi[k] * dz)
                    si += c * (wi[k] * dx - wr[k] * dz)
            out_re[t] += sr
            out_im[t] += si


# ------------------------------------------------------------ far field of a body's panels
@njit(cache=True)
def panel_expansion(bx, bz, cx, cz, R, p, sigma, V, moments):
    """A body's panels expanded about (cx, cz) with lengths scaled by R (p terms).

    A unit doublet panel P1 -> P2 has phi(Z) = Im sum_{n=1..p} A_n zeta^n / 2 pi with
    zeta = R / (Z - c) and A_n = [a2^n - a1^n] / n, a = (P - c) / R; a source panel of strength
    sigma and length L: phi = Re[sigma L log(Z - c) - sum_n I_n zeta^n] / 2 pi with
    I_n = sigma L (a2^(n+1) - a1^(n+1)) / (n (n+1) (a2 - a1)) (Katz & Plotkin 2001 panels,
    expanded as in Greengard & Rokhlin 1987).

    Parameters
    ----------
    bx, bz : (N+1,) panel nodes, m; cx, cz, R : centre and scale, m; p : number of terms.
    sigma : (N,) source strengths, m/s.
    V : (N, 2p) float64 out: row k = (Re A_1, Im A_1, Re A_2, ...) / 2 pi of panel k, so that a
        target row (Im zeta^1, Re zeta^1, Im zeta^2, ...) times V^T mu is the doublets' phi;
        a (0, 0) array skips it (the source moments only).
    moments : (2p,) float64 out: (Im I_1, -Re I_1, Im I_2, ...) / 2 pi, so that the same target
        row times it is the sources' phi without the log term.

    Returns
    -------
    float : sum_k sigma_k L_k, m^2/s (the log term's weight).
    """
    N = bx.shape[0] - 1
    fill = V.shape[0] > 0
    total = 0.0
    for q in range(2 * p):
        moments[q] = 0.0
    for k in range(N):
        a1 = complex(bx[k] - cx, bz[k] - cz) / R
        a2 = complex(bx[k + 1] - cx, bz[k + 1] - cz) / R
        da = a2 - a1
        Lk = abs(da) * R
        total += sigma[k] * Lk
        p1 = a1
        p2 = a2
        f = sigma[k] * Lk / da
        for n in range(1, p + 1):
            if fill:
                A = (p2 - p1) * (1.0 / (2.0 * math.pi * n))
                V[k, 2 * n - 2] = A.real
                V[k, 2 * n - 1] = A.imag
            p1 *= a1
            p2 *= a2
            I = f * (p2 - p1) * (1.0 / (2.0 * math.pi * n * (n + 1)))
            moments[2 * n - 2] += I.imag
            moments[2 * n - 1] -= I.real
    return total


@njit(cache=True)
def target_powers(px, pz, cx, cz, R, p, out, row0, col0):
    """Write the rows (Im zeta, Re zeta, Im zeta^2, Re zeta^2, ...), zeta = R / (Z - c), of
    targets px, pz into out[row0 + i, col0:col0 + 2p] (see :func:`panel_expansion`)."""
    for i in range(px.shape[0]):
        zeta = R / complex(px[i] - cx, pz[i] - cz)
        w = zeta
        for n in range(p):
            out[row0 + i, col0 + 2 * n] = w.imag
            out[row0 + i, col0 + 2 * n + 1] = w.real
            w *= zeta


@njit(cache=True)
def log_distance(px, pz, cx, cz, weight, out, row0):
    """ADD weight * ln|Z - c| / 2 pi at targets into out[row0:]: the sources' log term."""
    for i in range(px.shape[0]):
        out[row0 + i] += weight * 0.5 * math.log((px[i] - cx) ** 2 + (pz[i] - cz) ** 2) / (
            2.0 * math.pi)


@njit(cache=True, fastmath=True)
def expansion_coefficients(v, off, H, h_off, p, col, omega, b, kutta, den, g):
    """g(P v) of the coupled system (coupled_solve.CoupledSystem.preconditioned): for every
    body j the expansion coefficients m_n = w^n (H_n v_j - b_n s_j), n = 1..p_j, of its
    preconditioned doublets P_j v_j, s_j = v^T D_j^-1 v_j, stored as (Re m_1, Im m_1, ...) in
    g[col[j]:col[j+1]], and its Kutta difference s_j / den_j in g[col[M] + j].

    Parameters
    ----------
    v : (sum N_j,) stacked vector; off : (M+1,) its body offsets.
    H : (sum 2 p_j, N_max) rows (Re H_1, Im H_1, ...) of every body; h_off : (M+1,) row
        offsets. p, col : (M,), (M+1,) terms and g offsets. omega, b : (sum p_j,) complex w^n
        and the Sherman-Morrison coefficients (offsets h_off / 2). kutta : (M, N_max) the rows
        v^T D_j^-1. den : (M,) 1 + v^T q_j. g : (col[M] + M,) out.
    fastmath: the dot products may be reordered (round-off only).
    """
    M = p.shape[0]
    k0 = col[M]
    for j in range(M):
        o = off[j]
        nj = off[j + 1] - o
        s = 0.0
        for c in range(nj):
            s += kutta[j, c] * v[o + c]
        g[k0 + j] = s / den[j]
        r0 = h_off[j]
        if nj == H.shape[1]:      # whole rows: one BLAS product (the order of sums aside)
            hv = np.dot(H[r0:r0 + 2 * p[j]], v[o:o + nj])
        else:
            hv = np.zeros(2 * p[j])
            for r in range(2 * p[j]):
                for c in range(nj):
                    hv[r] += H[r0 + r, c] * v[o + c]
        for n in range(p[j]):
            m = omega[r0 // 2 + n] * (complex(hv[2 * n], hv[2 * n + 1]) - b[r0 // 2 + n] * s)
            g[col[j] + 2 * n] = m.real
            g[col[j] + 2 * n + 1] = m.imag


@njit(cache=True)
def rigid_placement(bx, bz, rx0, rz0):
    """A placed body's centroid and rotation relative to its body frame.

    Parameters
    ----------
    bx, bz : (N+1,) placed nodes, m (the last repeats the first).
    rx0, rz0 : (N+1,) body-frame nodes relative to the body-frame centroid, m.

    Returns
    -------
    cx, cz : centroid of nodes 0..N-1, m; w : complex, |w| = 1, the least-squares rotation
    (P - c) = w (P0 - c0); dev : max |(P - c) - w (P0 - c0)|, m (0 for a rigid motion, to
    round-off).
    """
    n = bx.shape[0] - 1
    cx = bx[:n].mean()
    cz = bz[:n].mean()
    num = 0j
    for k in range(n + 1):
        num += complex(bx[k] - cx, bz[k] - cz) * complex(rx0[k], -rz0[k])
    w = num / abs(num)
    dev = 0.0
    for k in range(n + 1):
        dev = max(dev, abs(complex(bx[k] - cx, bz[k] - cz) - w * complex(rx0[k], rz0[k])))
    return cx, cz, w, dev


@njit(cache=True)
def pair_ratios(cx, cz, off, xc, zc, R):
    """q[i, j] = R_j / (distance from body j's centre to body i's nearest collocation point),
    the convergence ratio of body j's expansion at body i (0 on the diagonal)."""
    M = off.shape[0] - 1
    q = np.zeros((M, M))
    for j in range(M):
        for i in range(M):
            if i == j:
                continue
            d2 = np.inf
            for t in range(off[i], off[i + 1]):
                d2 = min(d2, (cx[t] - xc[j]) ** 2 + (cz[t] - zc[j]) ** 2)
            q[i, j] = R[j] / math.sqrt(d2)
    return q


@njit(cache=True)
def far_field_rows(tx, tz, off, xc, zc, R, p, col, expand, totals, G, phi):
    """Fill every expanded pair's block of G (:func:`target_powers`) and ADD its sources' log
    term to phi (:func:`log_distance`): body j's expansion (centre xc[j], zc[j], scale R[j],
    p[j] terms, columns col[j]:) at body i's targets tx, tz[off[i]:off[i+1]] where
    expand[i, j]."""
    M = off.shape[0] - 1
    for j in range(M):
        for i in range(M):
            if expand[i, j]:
                a, b = off[i], off[i + 1]
                target_powers(tx[a:b], tz[a:b], xc[j], zc[j], R[j], p[j], G, a, col[j])
                log_distance(tx[a:b], tz[a:b], xc[j], zc[j], totals[j], phi, a)


@njit(cache=True)
def school_placement(bx, bz, n_off, rx0, rz0, R, cx, cz, off):
    """Every body's :func:`rigid_placement` and the :func:`pair_ratios` of the school.

    Parameters
    ----------
    bx, bz : stacked placed nodes (body j: n_off[j]:n_off[j+1]), m; rx0, rz0 : the same
        body-frame nodes relative to each body-frame centroid, m. R : (M,) body radii, m.
    cx, cz : stacked collocation points (body i: off[i]:off[i+1]), m.

    Returns
    -------
    xc, zc : (M,) centroids, m; w : (M,) complex rotations; dev : (M,) deviations from a
    rigid motion, m; q : (M, M) the ratios R_j / distance (docs/method.md §7, Coupled solve).
    """
    M = R.shape[0]
    xc = np.empty(M)
    zc = np.empty(M)
    w = np.empty(M, dtype=np.complex128)
    dev = np.empty(M)
    for j in range(M):
        a, b = n_off[j], n_off[j + 1]
        xc[j], zc[j], w[j], dev[j] = rigid_placement(bx[a:b], bz[a:b], rx0[a:b], rz0[a:b])
    return xc, zc, w, dev, pair_ratios(cx, cz, off, xc, zc, R)


@njit(cache=True)
def assemble_school(cx, cz, off, bx, bz, n_off, sigma, te, xc, zc, R, w, p, col, expand,
                    A, a_off, p_max, D_inv, d_off, G, phi, src, d_self, q, den, omega, coef):
    """The per-step arrays of coupled_solve.CoupledSystem in one call (docs/method.md §7,
    Coupled solve): the expanded pairs' rows of G with their sources' potentials, the TE
    panels' columns, and each body's Sherman-Morrison preconditioner (bem.solve_doublets).

    Parameters
    ----------
    cx, cz : (n,) stacked collocation points, m; off : (M+1,) their body offsets.
    bx, bz : stacked panel nodes, m; n_off : (M+1,) their body offsets. sigma : (n,) m/s.
    te : (M, 4) each TE panel (te_x, te_z, tip_x, tip_z), m.
    xc, zc, R, w : (M,) expansion centres and scales (m) and rotations (complex).
    p, col : (M,) terms and (M+1,) column offsets of G; expand : (M, M) bool, pair (i, j) by
        body j's expansion (the exact-kernel pairs are added by the caller).
    A : flat complex body-frame coefficients A_n(0) / 2 pi, body j's (N_j, p_max) at a_off[j].
    D_inv : flat inverses, body j's (N_j, N_j) at d_off[j].
    G : (n, col[M] + M) out, phi : (n,) ADDED to (it may hold the exact pairs' sources).
    src : (col[M] + M,) out, the source moments (0 at the TE columns).
    d_self, q : (n,) out, each body's own TE panel potential and q_i = D_i^-1 d_ii.
    den : (M,) out, 1 + v^T q_i. omega, coef : (col[M] / 2,) complex out, w^n and the
        Sherman-Morrison coefficients A_n(0)^T q_i / den_i (expansion_coefficients).
    """
    M = p.shape[0]
    n = cx.shape[0]
    k0 = col[M]
    no_V = np.empty((0, 0))
    totals = np.empty(M)
    src[:] = 0.0
    for j in range(M):
        a, b = n_off[j], n_off[j + 1]
        totals[j] = panel_expansion(bx[a:b], bz[a:b], xc[j], zc[j], R[j], p[j],
                                    sigma[off[j]:off[j + 1]], no_V, src[col[j]:col[j + 1]])
        # body j's TE panel at every collocation point: G's Kutta column j
        for t in range(n):
            G[t, k0 + j] = doublet_panel_potential(cx[t], cz[t], te[j, 0], te[j, 1], te[j, 2],
                                                   te[j, 3])
        for i in range(M):      # the blocks not expanded stay zero (G is reused)
            if not expand[i, j]:
                G[off[i]:off[i + 1], col[j]:col[j + 1]] = 0.0
    far_field_rows(cx, cz, off, xc, zc, R, p, col, expand, totals, G, phi)
    phi += np.dot(G, src)
    for i in range(M):
        a, b = off[i], off[i + 1]
        ni = b - a
        for t in range(a, b):
            d_self[t] = G[t, k0 + i]
            G[t, k0 + i] = 0.0     # the preconditioned operator has no own TE panel
        Di = D_inv[d_off[i]:d_off[i] + ni * ni].reshape((ni, ni))
        q[a:b] = np.dot(Di, d_self[a:b])
        den[i] = 1.0 + q[b - 1] - q[a]
        Ai = A[a_off[i]:a_off[i] + ni * p_max].reshape((ni, p_max))
        h0 = col[i] // 2
        wn = w[i]
        for m in range(p[i]):
            s = 0j
            for c in range(ni):
                s += Ai[c, m] * q[a + c]
            coef[h0 + m] = s / den[i]
            omega[h0 + m] = wn
            wn *= w[i]


@njit(cache=True)
def gmres_expansion(b, G, off, H, h_off, p, col, omega, coef, kutta, den, tol, max_it):
    """GMRES (Saad & Schultz 1986; Givens rotations, classical Gram-Schmidt twice, Giraud et
    al. 2005) for (I + G g(P .)) y = b, the right-preconditioned school system of
    coupled_solve.CoupledSystem without exact-kernel pairs (g from
    :func:`expansion_coefficients`, same arguments).

    Returns
    -------
    y : (n,) the solution in the preconditioned variable (mu = P y); converged : bool, the
    relative residual reached tol within max_it iterations.
    """
    n = b.shape[0]
    beta = math.sqrt(np.dot(b, b))
    if beta == 0.0:
        return np.zeros(n), True
    V = np.empty((max_it + 1, n))
    Hh = np.zeros((max_it + 1, max_it))
    cs = np.zeros(max_it)
    sn = np.zeros(max_it)
    gg = np.zeros(max_it + 1)
    g = np.zeros(G.shape[1])
    gg[0] = beta
    V[0] = b / beta
    for k in range(max_it):
        expansion_coefficients(V[k], off, H, h_off, p, col, omega, coef, kutta, den, g)
        w = np.dot(G, g) + V[k]
        Vk = V[:k + 1]
        h = np.dot(Vk, w)
        w -= np.dot(h, Vk)
        h2 = np.dot(Vk, w)
        w -= np.dot(h2, Vk)
        for i in range(k + 1):
            Hh[i, k] = h[i] + h2[i]
        nrm = math.sqrt(np.dot(w, w))
        Hh[k + 1, k] = nrm
        for i in range(k):       # the previous rotations on the new column
            t = cs[i] * Hh[i, k] + sn[i] * Hh[i + 1, k]
            Hh[i + 1, k] = -sn[i] * Hh[i, k] + cs[i] * Hh[i + 1, k]
            Hh[i, k] = t
        r = math.hypot(Hh[k, k], Hh[k + 1, k])
        cs[k] = Hh[k, k] / r
        sn[k] = Hh[k + 1, k] / r
        Hh[k, k] = r
        Hh[k + 1, k] = 0.0
        gg[k + 1] = -sn[k] * gg[k]
        gg[k] = cs[k] * gg[k]
        if abs(gg[k + 1]) < tol * beta or nrm == 0.0:
            # back substitution with the triangular Hessenberg factor
            m = k + 1
            y = np.zeros(m)
            for i in range(m - 1, -1, -1):
                s = gg[i]
                for c in range(i + 1, m):
                    s -= Hh[i, c] * y[c]
                y[i] = s / Hh[i, i]
            return np.dot(y, V[:m]), True
        V[k + 1] = w / nrm
    return np.zeros(n), False
