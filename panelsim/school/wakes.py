"""Every wake of a school on every wake, in one symmetric dual-tree traversal (docs/method.md §7).

The rollup moves each active wake node with the Krasny-blob velocity of every wake's nodes
(its own and the others'). For a pair of wakes A, B the velocity of A at B's nodes and of B at
A's nodes need the same node-to-node distances and the same cell separations, so one traversal
of the pair serves both directions (a mutual, or symmetric, dual-tree traversal: Dehnen 2002,
J. Comput. Phys. 179): an accepted cell pair gives two multipole-to-local translations, one
into each cell; an exact leaf pair computes each distance and its Krasny denominator once for
the two nodes. Every wake's implicit chain-block tree (panelsim.flow.fastwake.tree) is both its
source and its target tree, so no target tree is built. A wake with itself is traversed the
same way, each pair of its cells once.

Same kernels and acceptance rule as the fast wake (fastwake.wake_evaluator): a cell pair is
expanded when (r_A + r_B) < theta d and d - (r_A + r_B) >= cutoff, with p expansion terms; the
other pairs are summed with the exact Krasny kernel. So the error is the fast wake's (its
expansions and the blob-point difference beyond the cutoff), only the cells differ. Where the
wakes' settings differ, the pair uses the stricter of them (smaller theta, larger cutoff); a
node's velocity always uses the core of the node that induces it.

The same traversal takes the bodies' far fields (three or more bodies): a body's multipole
(fastwake.body_far_field, about its centre, radius r_b) goes into the local expansion of every
wake cell that it accepts by the fast wake's rule, (r_b + r_cell) < theta d and
d - (r_b + r_cell) >= cutoff (the larger of the wake's and the body's own wake's), its own
wake's cells included, on the downward pass, which evaluates it with the wakes' own. The cells'
nodes are marked as covered, and school_cross.school_body_velocity leaves them out (the nearer
nodes keep the body's series and exact panel sums). The series' Krasny correction is dropped
there, as for an accepted wake cell (every node at least cutoff away: relative
delta^2 / cutoff^2 at most). Lengths in m, circulations in m^2/s, velocities in m/s.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from ..flow.fastwake.tree import _HOT, TWO_PI, _horner, _l2l, _m2l, root_level
from ..flow.fastwake.wake_evaluator import _p2p_velocity

_STACK = 512   # as fastwake.wake_evaluator: about the two trees' depths added
_TIE = 1.0 - 1e-12   # radii this close count as equal (split both cells)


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
def _p2p_mutual(ax, az, ag, bx, bz, bg, d2, au, aw, bu, bw):
    """ADD the Krasny-blob velocity of nodes B (bx, bz, bg) at nodes A (ax, az: to au, aw)
    and of A at B (to bu, bw), m/s, one core d2 for both: each pair's denominator once, and
    one division for two rows of A (1/a = b/(ab), 1/b = a/(ab), as
    :func:`_p2p_velocity_paired`). Views, so that every loop starts at 0 and vectorises."""
    na = ax.shape[0]
    m = bx.shape[0]
    i = 0
    while i < na:
        pair = i + 1 < na
        i1 = i + 1 if pair else i
        xa = ax[i]
        za = az[i]
        ga = ag[i] / TWO_PI
        xb = ax[i1]
        zb = az[i1]
        gb = ag[i1] / TWO_PI if pair else 0.0
        ua = 0.0
        wa = 0.0
        ub = 0.0
        wb = 0.0
        for j in range(m):
            dxa = xa - bx[j]
            dza = za - bz[j]
            dxb = xb - bx[j]
            dzb = zb - bz[j]
            ra = dxa * dxa + dza * dza + d2
            rb = dxb * dxb + dzb * dzb + d2
            q = 1.0 / (ra * rb)
            inv_a = rb * q
            inv_b = ra * q
            ca = bg[j] * inv_a
            cb = bg[j] * inv_b
            ua -= ca * dza
            wa += ca * dxa
            ub -= cb * dzb
            wb += cb * dxb
            ea = ga * inv_a
            eb = gb * inv_b
            bu[j] += ea * dza + eb * dzb
            bw[j] -= ea * dxa + eb * dxb
        au[i] += ua / TWO_PI
        aw[i] += wa / TWO_PI
        if pair:
            au[i1] += ub / TWO_PI
            aw[i1] += wb / TWO_PI
        i += 2


@njit(**_HOT)
def _traverse_pair(sa, sb, wx, wz, gamma, node_off, n_nodes, first, leaf, lvl_off, offsets,
                   blk_off, cen, rad, mom, theta, cutoff, delta, p, binom, cs, loc, has_loc,
                   out_u, out_w):
    """The mutual traversal of wakes sa and sb (sa == sb: the wake with itself).

    A cell is a block (l, k) of a wake's chain tree: nodes [k L 2^l, (k+1) L 2^l) below
    n_nodes; it receives (targets) only if it holds a node >= first (the active ones)."""
    na = n_nodes[sa]
    nb = n_nodes[sb]
    oa = node_off[sa]
    ob = node_off[sb]
    La = leaf[sa]
    Lb = leaf[sb]
    th = min(theta[sa], theta[sb])
    cut = max(cutoff[sa], cutoff[sb])
    d2a = delta[sa] * delta[sa]
    d2b = delta[sb] * delta[sb]
    stLa = np.empty(_STACK, dtype=np.int64)
    stKa = np.empty(_STACK, dtype=np.int64)
    stLb = np.empty(_STACK, dtype=np.int64)
    stKb = np.empty(_STACK, dtype=np.int64)
    stLa[0] = root_level(na, La)
    stKa[0] = 0
    stLb[0] = root_level(nb, Lb)
    stKb[0] = 0
    top = 1
    while top > 0:
        top -= 1
        la = stLa[top]
        ka = stKa[top]
        lb = stLb[top]
        kb = stKb[top]
        a0 = ka * (La << la)
        b0 = kb * (Lb << lb)
        if a0 >= na or b0 >= nb:
            continue
        a1 = min(a0 + (La << la), na)
        b1 = min(b0 + (Lb << lb), nb)
        ta = a1 > first[sa]     # cell a receives
        tb = b1 > first[sb]
        if not (ta or tb):
            continue
        same = sa == sb and la == lb and ka == kb
        ia = blk_off[sa] + offsets[lvl_off[sa] + la] + ka
        ib = blk_off[sb] + offsets[lvl_off[sb] + lb] + kb
        if not same:
            dz = cen[ia] - cen[ib]
            d = abs(dz)
            rr = rad[ia] + rad[ib]
            if rr < th * d and d - rr >= cut:
                if ta:
                    _m2l(mom[ib], False, dz, p, binom, cs, loc[ia])
                    has_loc[ia] = True
                if tb:
                    _m2l(mom[ia], False, -dz, p, binom, cs, loc[ib])
                    has_loc[ib] = True
                continue
        if la == 0 and lb == 0:
            pa0, pa1, pb0, pb1 = oa + a0, oa + a1, ob + b0, ob + b1
            if same or not (ta and tb and d2a == d2b):
                # one way (a leaf with itself: every target against every node; a node
                # induces nothing at itself, the Krasny kernel vanishing at zero distance)
                if ta:
                    _p2p_velocity_paired(wx, wz, pa0, pa1, wx, wz, gamma, pb0, pb1, d2b,
                                         out_u, out_w)
                if tb and not same:
                    _p2p_velocity_paired(wx, wz, pb0, pb1, wx, wz, gamma, pa0, pa1, d2a,
                                         out_u, out_w)
            else:
                _p2p_mutual(wx[pa0:pa1], wz[pa0:pa1], gamma[pa0:pa1], wx[pb0:pb1],
                            wz[pb0:pb1], gamma[pb0:pb1], d2a, out_u[pa0:pa1],
                            out_w[pa0:pa1], out_u[pb0:pb1], out_w[pb0:pb1])
            continue
        if same:
            # a cell with itself: its two children with themselves and with each other
            for c0, c1 in ((0, 0), (0, 1), (1, 1)):
                stLa[top] = la - 1
                stKa[top] = 2 * ka + c0
                stLb[top] = la - 1
                stKb[top] = 2 * ka + c1
                top += 1
            continue
        # split the larger cell, both if their radii agree to round-off (a leaf is never
        # split): the choice then does not depend on which wake is a, so mirrored wakes get
        # mirrored cell pairs and the same expansions
        split_a = la > 0 and (lb == 0 or rad[ia] >= rad[ib] * _TIE)
        split_b = lb > 0 and (la == 0 or rad[ib] >= rad[ia] * _TIE)
        for ca in range(2 if split_a else 1):
            for cb in range(2 if split_b else 1):
                stLa[top] = la - 1 if split_a else la
                stKa[top] = 2 * ka + ca if split_a else ka
                stLb[top] = lb - 1 if split_b else lb
                stKb[top] = 2 * kb + cb if split_b else kb
                top += 1


@njit(**_HOT)
def _m2l_body(coef, dz, binom, cs, loc):
    """Add to loc (p,) the local expansion about Z_T of a body's far field
    F(Z) = sum_q coef_q (Z - Z_B)^-(q+1), q < Q; dz = Z_T - Z_B:
    L_l = (-1)^l dz^-l sum_q C(q+l, l) coef_q dz^-(q+1) (fastwake.tree._m2l with Q multipole
    terms and p local ones). binom : table of size >= Q + p - 1; cs : (Q,) scratch."""
    inv = 1.0 / dz
    f = inv
    Q = coef.shape[0]
    for q in range(Q):
        cs[q] = coef[q] * f
        f *= inv
    g = 1.0 + 0j
    for l in range(loc.shape[0]):
        acc = 0j
        for q in range(Q):
            acc += binom[q + l, l] * cs[q]
        loc[l] += g * acc
        g *= -inv


@njit(**_HOT)
def _downward(s, wx, wz, node_off, n_nodes, first, leaf, lvl_off, offsets, blk_off, cen, rad,
              theta, cutoff, body_cen, body_rad, body_coef, body_cutoff, body_binom, cs,
              cs_body, loc, has_loc, covered, out_u, out_w):
    """Wake s's local expansions shifted down its chain tree (L2L) and evaluated at its
    active nodes (L2P), ADDed to out_u, out_w, m/s. On the way down, every body's far field
    goes into the first cell of each branch that accepts it (module docstring), whose nodes
    are then marked in covered[b]: a stack entry carries the bodies not yet taken above it."""
    n = n_nodes[s]
    L = leaf[s]
    o = node_off[s]
    B = body_cen.shape[0]
    stL = np.empty(_STACK, dtype=np.int64)
    stK = np.empty(_STACK, dtype=np.int64)
    st_open = np.empty((_STACK, B), dtype=np.bool_)
    stL[0] = root_level(n, L)
    stK[0] = 0
    st_open[0, :] = True
    open_b = np.empty(B, dtype=np.bool_)
    top = 1
    while top > 0:
        top -= 1
        l = stL[top]
        k = stK[top]
        s0 = k * (L << l)
        s1 = min(s0 + (L << l), n)
        if s0 >= n or s1 <= first[s]:
            continue
        b = blk_off[s] + offsets[lvl_off[s] + l] + k
        open_b[:] = st_open[top]
        for j in range(B):
            if open_b[j]:
                dz = cen[b] - body_cen[j]
                d = abs(dz)
                rr = body_rad[j] + rad[b]
                if rr < theta[s] * d and d - rr >= max(cutoff[s], body_cutoff[j]):
                    _m2l_body(body_coef[j], dz, body_binom, cs_body, loc[b])
                    has_loc[b] = True
                    covered[j, o + s0:o + s1] = True
                    open_b[j] = False
        if l > 0:
            for c in range(2):
                if (2 * k + c) * (L << (l - 1)) >= n:
                    continue
                if has_loc[b]:
                    bc = blk_off[s] + offsets[lvl_off[s] + l - 1] + 2 * k + c
                    _l2l(loc[b], cen[bc] - cen[b], cs, loc[bc])
                    has_loc[bc] = True
                stL[top] = l - 1
                stK[top] = 2 * k + c
                st_open[top] = open_b
                top += 1
        elif has_loc[b]:
            zb = cen[b]
            for i in range(max(s0, first[s]), s1):
                v = _horner(loc[b], complex(wx[o + i], wz[o + i]) - zb)
                out_u[o + i] += v.imag / TWO_PI
                out_w[o + i] += v.real / TWO_PI


@njit(cache=True)
def school_wake_velocity(wx, wz, gamma, node_off, n_nodes, first, leaf, lvl_off, offsets,
                         blk_off, cen, rad, mom, theta, cutoff, delta, p, binom, tip_x, tip_z,
                         body_cen, body_rad, body_coef, body_cutoff, body_binom, covered,
                         out_u, out_w, tip_u, tip_w):
    """ADD the velocity of every wake's nodes at every wake's active nodes and TE-panel tips,
    and of the given bodies' far fields at the wake cells that accept them.

    Parameters
    ----------
    wx, wz, gamma : every wake's nodes (m) and circulations (m^2/s), concatenated; wake s
        starts at node_off[s] (node_off (S+1,) int64) and has n_nodes[s] nodes; its nodes
        first[s].. are active (the targets; the frozen ones before them are sources only).
    leaf : (S,) int64 nodes per leaf block; lvl_off (S+1,) int64 where wake s's level offsets
        (fastwake.block_layout) start in ``offsets``; blk_off (S+1,) int64 where its blocks
        start in cen (complex centres), rad (radii, m) and mom ((n_blocks, >= p+1) complex
        velocity moments): its fast wake's refreshed source tree.
    theta, cutoff, delta : (S,) opening criterion, near cutoff (m), Krasny core (m).
    p : expansion terms (all wakes'). binom : binomial table of size >= 2p.
    tip_x, tip_z : (T,) further targets off the wakes (the TE-panel tips), m: exact sums.
    body_cen : (B,) complex body centres, m; body_rad : (B,) radii, m; body_coef : (B, Q)
        complex, each body's far field 2 pi i (u - i w) = sum_q body_coef_q (Z - Z_B)^-(q+1)
        (i A_q + B_q of fastwake.body_multipole); body_cutoff : (B,) the near cutoff of each
        body's own wake (m: its Krasny core sets the correction dropped), the larger of it and
        the target wake's applies; body_binom : binomial table of size >= Q + p - 1.
        B = 0: no bodies.
    covered : (B, len(wx)) bool, set True at the nodes of the cells body b entered (the
        caller leaves its series out there).
    out_u, out_w : like wx, ADDed at the active nodes (the frozen ones get partial sums: do
        not use them). tip_u, tip_w : (T,), ADDed.
    """
    S = n_nodes.shape[0]
    n_blocks = cen.shape[0]
    loc = np.zeros((n_blocks, p), dtype=np.complex128)
    has_loc = np.zeros(n_blocks, dtype=np.bool_)
    cs = np.empty(p, dtype=np.complex128)
    acc_u = np.zeros(wx.shape[0])
    acc_w = np.zeros(wx.shape[0])
    for sa in range(S):
        if n_nodes[sa] == 0:
            continue
        for sb in range(sa, S):
            if n_nodes[sb] == 0:
                continue
            _traverse_pair(sa, sb, wx, wz, gamma, node_off, n_nodes, first, leaf, lvl_off,
                           offsets, blk_off, cen, rad, mom, theta, cutoff, delta, p, binom, cs,
                           loc, has_loc, acc_u, acc_w)
    cs_body = np.empty(body_coef.shape[1], dtype=np.complex128)
    for s in range(S):
        if n_nodes[s]:
            _downward(s, wx, wz, node_off, n_nodes, first, leaf, lvl_off, offsets, blk_off,
                      cen, rad, theta, cutoff, body_cen, body_rad, body_coef, body_cutoff,
                      body_binom, cs, cs_body, loc, has_loc, covered, acc_u, acc_w)
    for s in range(S):
        o = node_off[s]
        for i in range(o + first[s], o + n_nodes[s]):
            out_u[i] += acc_u[i]
            out_w[i] += acc_w[i]
    # the tips: exact Krasny sums over every wake's nodes
    for t in range(tip_x.shape[0]):
        u = 0.0
        w = 0.0
        for s in range(S):
            d2 = delta[s] * delta[s]
            for j in range(node_off[s], node_off[s] + n_nodes[s]):
                dx = tip_x[t] - wx[j]
                dz = tip_z[t] - wz[j]
                c = gamma[j] / (dx * dx + dz * dz + d2)
                u -= c * dz
                w += c * dx
        tip_u[t] += u / TWO_PI
        tip_w[t] += w / TWO_PI
