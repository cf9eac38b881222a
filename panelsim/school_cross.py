"""Compiled kernels of the school's rollup cross terms (docs/method.md §7), used by
panelsim.school_rollup for three or more bodies.

cross_wake_velocity: fastwake's dual-tree traversal of several source wakes against one Morton
target tree, into one set of local expansions shifted down once. cross_body_velocity: every
body's multipole series (fastwake.body_far_field) vectorised over the targets, and its TE-panel
tip. cross_terms: a whole step of the combined rollup (own wake, bodies, other wakes, every
target set) in one call. Same series, cell pairs and exact leaf pairs as the per-pair path, so
the numbers differ from it by round-off only. Lengths in m, velocities in m/s.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .fastwake import build_target_tree, morton_order, target_subroots, tree_evaluate_serial
from .fastwake.body_far_field import body_multipole
from .fastwake.tree import _HOT, TWO_PI, _horner, _l2l, _m2l, root_level
from .fastwake.wake_evaluator import _p2p_velocity
from .kernels import body_induced_velocity

# ---------------------------------------------------------------------------- rollup cross terms
# The other wakes and bodies at one wake's nodes (docs/method.md §7): the
# same dual-tree decisions and kernels as fastwake.tree_evaluate_serial and
# fastwake.body_far_velocity for every source, in one compiled call per target set, so that the
# local expansions of the target tree collect every source wake before ONE downward pass.
#: terms of each body's multipole (BodyFarField's default, the lone body's)
FAR_ORDER = 18
_SOA_CHUNK = 64   # targets per pass of _far_velocity_soa
_STACK = 512   # as fastwake.wake_evaluator: about the target plus the source tree's depth


@njit(**_HOT)
def _p2p_velocity_paired(px, pz, i0, i1, wx, wz, gamma, s0, s1, d2, out_u, out_w):
    """fastwake's exact leaf-pair sum (_p2p_velocity: the Krasny-blob velocity of nodes
    s0..s1-1 added at targets i0..i1-1) with the targets taken two at a time and one division
    for both: 1/a = b/(ab), 1/b = a/(ab). The division bounds that loop (one per pair); this
    one costs ~25 % less and differs by round-off only (~1 ulp more per pair). a, b >= delta^2,
    so ab cannot underflow for any core the code allows."""
    sx = wx[s0:s1]
    sz = wz[s0:s1]
    sg = gamma[s0:s1]
    m = sx.shape[0]
    i = i0
    while i + 1 < i1:
        xa = px[i]
        za = pz[i]
        xb = px[i + 1]
        zb = pz[i + 1]
        ua = 0.0
        wa = 0.0
        ub = 0.0
        wb = 0.0
        for j in range(m):
            dxa = xa - sx[j]
            dza = za - sz[j]
            dxb = xb - sx[j]
            dzb = zb - sz[j]
            ra = dxa * dxa + dza * dza + d2
            rb = dxb * dxb + dzb * dzb + d2
            r = sg[j] / (ra * rb)
            ca = rb * r
            cb = ra * r
            ua -= ca * dza
            wa += ca * dxa
            ub -= cb * dzb
            wb += cb * dxb
        out_u[i] += ua / TWO_PI
        out_w[i] += wa / TWO_PI
        out_u[i + 1] += ub / TWO_PI
        out_w[i + 1] += wb / TWO_PI
        i += 2
    if i < i1:
        _p2p_velocity(px, pz, i, i1, wx, wz, gamma, s0, s1, d2, out_u, out_w)


@njit(**_HOT)
def _traverse_velocity(root, px, pz, t_start, t_end, t_child, t_cen, t_rad, wx, wz, gamma,
                       n, leaf, offsets, s_cen, s_rad, mom, p, theta, cutoff, d2, binom, cs,
                       loc, has_loc, out_u, out_w):
    """The velocity traversal of fastwake's _evaluate_subtree (one target subtree against one
    source tree): M2L into loc where (r_T + r_S) < theta d and d - (r_T + r_S) >= cutoff,
    exact Krasny P2P at leaf pairs; the downward pass is left to :func:`_downward`."""
    stT = np.empty(_STACK, dtype=np.int64)
    stL = np.empty(_STACK, dtype=np.int64)
    stK = np.empty(_STACK, dtype=np.int64)
    stT[0] = root
    stL[0] = root_level(n, leaf)
    stK[0] = 0
    top = 1
    while top > 0:
        top -= 1
        T = stT[top]
        l = stL[top]
        k = stK[top]
        s0 = k * (leaf << l)
        if s0 >= n or t_end[T] <= t_start[T]:
            continue
        b = offsets[l] + k
        dz = t_cen[T] - s_cen[b]
        d = abs(dz)
        rr = t_rad[T] + s_rad[b]
        if rr < theta * d and d - rr >= cutoff:
            _m2l(mom[b], False, dz, p, binom, cs, loc[T])
            has_loc[T] = True
            continue
        t_leaf = t_child[T] < 0
        if l == 0:
            if t_leaf:
                _p2p_velocity_paired(px, pz, t_start[T], t_end[T], wx, wz, gamma, s0,
                                     min(s0 + leaf, n), d2, out_u, out_w)
                continue
            split_target = True
        else:
            split_target = (not t_leaf) and t_rad[T] > s_rad[b]
        if split_target:
            c = t_child[T]
            stT[top] = c
            stL[top] = l
            stK[top] = k
            stT[top + 1] = c + 1
            stL[top + 1] = l
            stK[top + 1] = k
        else:
            stT[top] = T
            stL[top] = l - 1
            stK[top] = 2 * k
            stT[top + 1] = T
            stL[top + 1] = l - 1
            stK[top + 1] = 2 * k + 1
        top += 2


@njit(**_HOT)
def _downward(root, px, pz, t_start, t_end, t_child, t_cen, cs, loc, has_loc, out_u, out_w):
    """fastwake's downward pass: L2L to the leaves of the subtree, L2P at their targets."""
    st = np.empty(_STACK, dtype=np.int64)
    st[0] = root
    top = 1
    while top > 0:
        top -= 1
        T = st[top]
        c = t_child[T]
        if c >= 0:
            if has_loc[T]:
                for cc in range(c, c + 2):
                    _l2l(loc[T], t_cen[cc] - t_cen[T], cs, loc[cc])
                    has_loc[cc] = True
            st[top] = c
            st[top + 1] = c + 1
            top += 2
        elif has_loc[T]:
            zT = t_cen[T]
            for i in range(t_start[T], t_end[T]):
                v = _horner(loc[T], complex(px[i], pz[i]) - zT)
                out_u[i] += v.imag / TWO_PI
                out_w[i] += v.real / TWO_PI


@njit(cache=True)
def cross_wake_velocity(px, pz, t_start, t_end, t_child, t_cen, t_rad, subroots, sources,
                        wx, wz, gamma, node_off, n_nodes, leaf, lvl_off, offsets, blk_off, s_cen,
                        s_rad, mom, theta, cutoff, delta, p, binom, out_u, out_w):
    """ADD the Krasny-blob velocity of several fast-wake source trees at one target set.

    For each source s this is what ``fastwake.tree_evaluate_serial(..., potential=False)`` adds
    (the same cell pairs are expanded, the same leaf pairs summed exactly), except that the
    local expansions of all sources are summed in the target cells and shifted to the leaves
    once, and the exact leaf pairs take two targets at a time (:func:`_p2p_velocity_paired`).
    One source gives tree_evaluate_serial's numbers to round-off (~1 ulp per leaf pair);
    several differ from the sum of separate evaluations by round-off only.

    Parameters
    ----------
    px, pz : (M,) targets in tree order, m; t_start .. t_rad, subroots : the target tree
        (fastwake.build_target_tree, target_subroots).
    sources : (S_used,) int64, the sources to evaluate, in this order (indices s below).
    wx, wz, gamma : source nodes (m) and circulations (m^2/s) of all sources, concatenated;
        node_off (S+1,) int64 where source s starts; n_nodes (S,) int64 its node count.
    leaf : (S,) int64 nodes per leaf block; lvl_off (S+1,) int64 where source s's level
        offsets (fastwake.block_layout) start in ``offsets``; blk_off (S+1,) int64 where its
        blocks start in s_cen (complex centres), s_rad (radii, m) and mom ((n_blocks, >= p+1)
        complex velocity moments).
    theta, cutoff, delta : (S,) opening criterion, near cutoff (m) and Krasny core (m).
    p : number of expansion terms (every source's). binom : binomial table of size >= 2p.
    out_u, out_w : (M,) float64, ADDed in tree order.
    """
    n_cells = t_start.shape[0]
    loc = np.zeros((n_cells, p), dtype=np.complex128)
    has_loc = np.zeros(n_cells, dtype=np.bool_)
    cs = np.empty(p, dtype=np.complex128)
    for s in sources:
        n = n_nodes[s]
        a = node_off[s]
        b0 = blk_off[s]
        b1 = blk_off[s + 1]
        for si in range(subroots.shape[0]):
            _traverse_velocity(subroots[si], px, pz, t_start, t_end, t_child, t_cen, t_rad,
                               wx[a:a + n], wz[a:a + n], gamma[a:a + n], n, leaf[s],
                               offsets[lvl_off[s]:lvl_off[s + 1]], s_cen[b0:b1], s_rad[b0:b1],
                               mom[b0:b1], p, theta[s], cutoff[s], delta[s] * delta[s], binom,
                               cs, loc, has_loc, out_u, out_w)
    for si in range(subroots.shape[0]):
        _downward(subroots[si], px, pz, t_start, t_end, t_child, t_cen, cs, loc, has_loc,
                  out_u, out_w)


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
        xr = ar[t] * ir[t] - ai[t] * ii[t]
        ai[t] = ar[t] * ii[t] + ai[t] * ir[t]
        ar[t] = xr
        xr = gr[t] * ir[t] - gi[t] * ii[t]
        gi[t] = gr[t] * ii[t] + gi[t] * ir[t]
        gr[t] = xr
        xr = t1r[t] * ir[t] - t1i[t] * ii[t]
        t1i[t] = t1r[t] * ii[t] + t1i[t] * ir[t]
        t1r[t] = xr
        xr = t2r[t] * ir[t] - t2i[t] * ii[t]
        t2i[t] = t2r[t] * ii[t] + t2i[t] * ir[t]
        t2r[t] = xr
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
                        tip_gamma, out_u, out_w):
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
    for k in range(S):
        b = sources[k]
        r2 = r_far[b] * r_far[b]
        nf = 0
        for i in range(M):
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
def cross_terms(tx, tz, t_off, bodies, zc, r_far, mom_s, mom_g, mom_c, delta, tip_x, tip_z,
                tip_gamma, body_x, body_z, n_off, sigma, mu, s_off, mu_te, near_factor,
                wake_of, leaf_t, src_wx, src_wz, src_gamma, node_off, n_nodes, leaf, lvl_off,
                offsets, blk_off, s_cen, s_rad, s_mom, theta, cutoff, w_delta, p, binom,
                out_u, out_w):
    """ADD, at every target set of the school, what :func:`_school_rollup_combined` adds, in
    its order: the own wake (tree_evaluate_serial on the set's chain-order tree, as
    FastWake.velocity with ordered=True), every fast body's far field and tip
    (:func:`cross_body_velocity`), its exact panel sums at the targets within its far-field
    radius (kernels.body_induced_velocity), then every OTHER fast wake's tree on the set's
    Morton target tree (:func:`cross_wake_velocity`). One call per step instead of about ten
    per target set: the same operations in the same order, so the same numbers.

    Parameters
    ----------
    tx, tz : stacked target sets (set j: t_off[j]:t_off[j+1]), m; out_u, out_w : the same
        layout, ADDed. bodies : (S,) int64 rows of the fast bodies in the stacked body arrays
        (zc .. tip_gamma as for cross_body_velocity; body_x, body_z at n_off, sigma, mu at
        s_off, mu_te : (B,) their singularities; near_factor as kernels'). wake_of : (M,) int64
        source index (in the _SourceTrees layout src_wx .. w_delta) of body j's wake, -1 if it
        has no source tree. leaf_t : target leaf size; p, binom : expansion order and table.
    """
    M = t_off.shape[0] - 1
    S = bodies.shape[0]
    for j in range(M):
        a, b = t_off[j], t_off[j + 1]
        n_t = b - a
        if n_t == 0:
            continue
        px = tx[a:b]
        pz = tz[a:b]
        u = out_u[a:b]
        w = out_w[a:b]
        s = wake_of[j]
        if s >= 0:     # the own wake: FastWake.velocity(..., ordered=True), the same call
            start, end, child, cen, rad = build_target_tree(px, pz, leaf_t)
            oa = np.zeros(n_t)
            ob = np.zeros(n_t)
            n0, n1 = node_off[s], node_off[s] + n_nodes[s]
            tree_evaluate_serial(px, pz, start, end, child, cen, rad, target_subroots(child, 1),
                                 src_wx[n0:n1], src_wz[n0:n1], src_gamma[n0:n1],
                                 src_gamma[n0:n1], n_nodes[s], leaf[s],
                                 offsets[lvl_off[s]:lvl_off[s + 1]],
                                 s_cen[blk_off[s]:blk_off[s + 1]],
                                 s_rad[blk_off[s]:blk_off[s + 1]],
                                 s_mom[blk_off[s]:blk_off[s + 1]], False, p, theta[s],
                                 cutoff[s], w_delta[s], binom, oa, ob)
            for q in range(n_t):
                u[q] += oa[q]
                w[q] += ob[q]
        if S:
            near, n_near = cross_body_velocity(px, pz, bodies, zc, r_far, mom_s, mom_g, mom_c,
                                               delta, tip_x, tip_z, tip_gamma, u, w)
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
        n_src = 0
        for i in range(M):
            if i != j and wake_of[i] >= 0:
                n_src += 1
        if n_src == 0:
            continue
        sources = np.empty(n_src, dtype=np.int64)
        n_src = 0
        for i in range(M):
            if i != j and wake_of[i] >= 0:
                sources[n_src] = wake_of[i]
                n_src += 1
        order = morton_order(px, pz)
        qx = px[order]
        qz = pz[order]
        start, end, child, cen, rad = build_target_tree(qx, qz, leaf_t)
        subroots = target_subroots(child, 1)
        ca = np.zeros(n_t)
        cb = np.zeros(n_t)
        cross_wake_velocity(qx, qz, start, end, child, cen, rad, subroots, sources, src_wx,
                            src_wz, src_gamma, node_off, n_nodes, leaf, lvl_off, offsets,
                            blk_off, s_cen, s_rad, s_mom, theta, cutoff, w_delta, p, binom,
                            ca, cb)
        for q in range(n_t):
            u[order[q]] += ca[q]
            w[order[q]] += cb[q]


@njit(cache=True)
def body_multipoles(body_x, body_z, n_off, sigma, mu, s_off, mu_te, order, kc):
    """Every body's BodyFarField (fastwake.body_far_field: centre of its bounding box, radius,
    body_multipole's moments) in one call, the same operations: bodies stacked as in
    :func:`cross_terms`. Returns zc (B,) complex, r_body (B,) m, mom_s, mom_g (B, order) and
    mom_c (B, kc+1, kc+1) complex."""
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
