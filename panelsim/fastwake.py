"""Fast evaluation of the free wake: a dual-tree multipole method on the chronological chain.

What is computed (kernels.py conventions, complex coordinate Z = x + i z)
--------------------------------------------------------------------------
* Velocity: the Krasny-blob velocity of the wake *nodes* 0..n_nodes-1 with circulations
  gamma[0:n_nodes] -- exactly what ``kernels.blob_velocity(..., n_sources=n_nodes, ...)`` sums.
* Potential: the exact potential of the wake *panels* 0..n_nodes-2 (panel k runs node k+1 ->
  node k with strength mu[k]) -- exactly what ``kernels.chain_potential(..., n_panels=n_nodes-1)``
  sums. The newest free panel (TE-panel tip -> node n_nodes-1, strength mu[n_nodes-1]) and the
  trailing-edge panel itself are NOT included: the solver adds them (they move every step and
  sit next to the body).

Method
------
Sources are organised in an *implicit* binary tree of aligned index blocks of the chain: block
(l, k) holds nodes [k*L*2^l, (k+1)*L*2^l) (L = ``leaf_size``). Because the wake is a curve, a
contiguous index range is spatially compact, so no sorting is needed, and -- the point -- a block
never changes once all its nodes are frozen: its geometry and moments are cached from step to step.
Refreshing the tree each step costs O(active nodes), whatever the length of the frozen far wake.

Each block stores the raw moments a_q = sum_j s_j (Z_j - Z_c)^q, q = 0..p, of two sets of point
vortices s_j:
* velocity set: the node circulations gamma_j;
* potential set: a contiguous range of panels a..b-1 is exactly the vortex set -mu[a] at node a,
  gamma_j = mu[j-1] - mu[j] at nodes a < j < b, +mu[b-1] at node b; its net circulation is zero, so
  its complex potential has no log term and no branch cut outside the block's disc:
  phi = Im(H)/(2 pi), H(Z) = -sum_{q>=1} a_q / (q (Z - Z_c)^q).
The conjugate velocity of the velocity set is u - i w = -i G/(2 pi), G(Z) = sum_q a_q/(Z-Z_c)^(q+1),
i.e. u = Im(G)/(2 pi), w = Re(G)/(2 pi).

Targets are put in their own binary tree (halving an ordering: Morton order, or the given order
for chain targets). A dual-tree traversal (Dehnen 2002) accepts a (target cell, source block) pair
for a multipole-to-local translation when (r_T + r_S) < theta * d AND d - r_T - r_S >= cutoff; the
cutoff (a multiple of delta) keeps every source within ``cutoff`` of a target on the exact kernel
(the Krasny blob differs from a point vortex by a relative delta^2/r^2). Leaf-leaf pairs that fail
are summed directly with the exact kernels (Krasny blob; exact panel angle). Then local expansions
are shifted down and evaluated. Target subtrees are processed in parallel (numba prange).

Per time step (see :class:`FastWake`)::

    fw.update(wake)                          # O(active) refresh; frozen blocks reused
    phi = fw.potential(cx, cz)               # body collocation points (panels 0..n-2)
    fw.velocity(tx, tz, u, w, ordered=True)  # active nodes (+ TE tip), chain order; ADDs

plus :func:`body_induced_velocity_fast`, a drop-in for ``kernels.body_induced_velocity`` (body
sources and doublets at the active nodes) with a multipole far field.

Accuracy with the defaults (tests/unit/test_fastwake.py, benchmarks/bench_fastwake.py): relative
rms error ~2-4e-4 for wake-node velocities (the blob/point-vortex difference beyond the cutoff
dominates; near_cutoff=20 gives ~1e-4), ~1e-4 for velocities at body points with body_cutoff,
~2e-5 for body potentials (theta=0.5, order=16: ~3e-8). Cost: ~0.25 us per active node and
evaluation on one core, independent of the frozen wake's length.

All lengths in metres, circulations and doublet strengths in m^2/s, velocities in m/s,
potentials in m^2/s.
"""
from __future__ import annotations

import math

import numpy as np
from numba import get_num_threads, njit, prange

from .kernels import blob_velocity, chain_potential

TWO_PI = 2.0 * math.pi
_STACK = 512
# hot kernels: no zero-division checks (error_model="numpy") and reassociation (fastmath) so
# that LLVM vectorises the direct sums; the kernels never divide by zero for delta > 0.
_HOT = dict(cache=True, fastmath=True, error_model="numpy")


# ---------------------------------------------------------------------------- small utilities
@njit(cache=True)
def binomial_table(n):
    """(n+1, n+1) table C[i, k] = binomial(i, k) (0 for k > i), float64."""
    C = np.zeros((n + 1, n + 1))
    for i in range(n + 1):
        C[i, 0] = 1.0
        for k in range(1, i + 1):
            C[i, k] = C[i - 1, k - 1] + C[i - 1, k]
    return C


@njit(cache=True)
def root_level(n_nodes, leaf):
    """Smallest level l whose block 0 (nodes [0, leaf*2^l)) holds all n_nodes nodes."""
    l = 0
    while (leaf << l) < n_nodes:
        l += 1
    return l


def block_layout(capacity, leaf):
    """Offsets of the levels of the implicit source tree in the flat block arrays.

    Parameters
    ----------
    capacity : int, maximum number of wake nodes the arrays are laid out for.
    leaf : int, nodes per leaf block.

    Returns
    -------
    offsets : (n_levels + 1,) int64; block (l, k) has flat index offsets[l] + k, level l has
        offsets[l+1] - offsets[l] = ceil(capacity / (leaf 2^l)) blocks.
    """
    top = root_level(capacity, leaf)
    counts = [-(-capacity // (leaf << l)) for l in range(top + 1)]
    return np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)


# ---------------------------------------------------------------------------- source tree
@njit(**_HOT)
def _leaf_geometry(wx, wz, s, e_incl, b, bbox, cen, rad):
    x0 = x1 = wx[s]
    z0 = z1 = wz[s]
    for j in range(s + 1, e_incl + 1):
        x = wx[j]
        z = wz[j]
        if x < x0:
            x0 = x
        if x > x1:
            x1 = x
        if z < z0:
            z0 = z
        if z > z1:
            z1 = z
    cx = 0.5 * (x0 + x1)
    cz = 0.5 * (z0 + z1)
    r2 = 0.0
    for j in range(s, e_incl + 1):
        d2 = (wx[j] - cx) ** 2 + (wz[j] - cz) ** 2
        if d2 > r2:
            r2 = d2
    bbox[b, 0] = x0
    bbox[b, 1] = x1
    bbox[b, 2] = z0
    bbox[b, 3] = z1
    cen[b] = complex(cx, cz)
    rad[b] = math.sqrt(r2)


@njit(**_HOT)
def _p2m_leaf(wx, wz, s, e_v, e_p, gamma, mu, zc, mom_v, mom_p):
    """Raw moments about zc of a leaf's two vortex sets (see :func:`refresh_source_tree`).

    Velocity set: gamma_j at nodes s..e_v-1. Potential set of panels s..e_p-1 (none if
    e_p <= s): -mu[s] at node s, mu[j-1] - mu[j] at nodes s < j < e_p, +mu[e_p-1] at node e_p.
    """
    n1 = mom_v.shape[0]
    for q in range(n1):
        mom_v[q] = 0.0
        mom_p[q] = 0.0
    last = max(e_v - 1, e_p)
    for j in range(s, last + 1):
        gv = gamma[j] if j < e_v else 0.0
        if e_p <= s:
            gp = 0.0
        elif j == s:
            gp = -mu[s]
        elif j < e_p:
            gp = mu[j - 1] - mu[j]
        elif j == e_p:
            gp = mu[e_p - 1]
        else:
            gp = 0.0
        w = complex(wx[j], wz[j]) - zc
        pw = 1.0 + 0j
        for q in range(n1):
            mom_v[q] += gv * pw
            mom_p[q] += gp * pw
            pw *= w


@njit(**_HOT)
def _m2m(child_v, child_p, shift, binom, epow, parent_v, parent_p):
    """Add child moments (about Z_child) translated to the parent's centre into the parent.

    a'_q = sum_{i<=q} C(q, i) a_i shift^(q-i), shift = Z_child - Z_parent; epow is scratch.
    """
    n = child_v.shape[0]
    epow[0] = 1.0
    for q in range(1, n):
        epow[q] = epow[q - 1] * shift
    for q in range(n):
        sv = 0j
        sp = 0j
        for i in range(q + 1):
            f = binom[q, i] * epow[q - i]
            sv += child_v[i] * f
            sp += child_p[i] * f
        parent_v[q] += sv
        parent_p[q] += sp


@njit(**_HOT)
def refresh_source_tree(wx, wz, mu, gamma, n_nodes, n_valid, leaf, offsets, binom,
                        bbox, cen, rad, mom_v, mom_p):
    """Recompute the geometry and moments of every source block not wholly in the frozen prefix.

    Parameters
    ----------
    wx, wz : (>= n_nodes,) wake nodes, m, oldest first.
    mu : (>= n_nodes - 1,) panel strengths, m^2/s (panel k: node k+1 -> node k).
    gamma : (>= n_nodes,) node circulations, m^2/s.
    n_nodes : number of nodes.
    n_valid : blocks (l, k) with (k+1) leaf 2^l + 1 <= n_valid are kept as they are (their nodes,
        and the node after them, are frozen and were frozen when they were last computed).
        0 recomputes everything.
    leaf : nodes per leaf block.
    offsets : (n_levels+1,) int64 from :func:`block_layout`.
    binom : binomial table of size >= p+1.
    bbox : (n_blocks, 4) x_min, x_max, z_min, z_max of nodes s..min(e, n_nodes-1) of block [s, e)
        (the node after the block is included: it closes the block's last panel).
    cen : (n_blocks,) complex128 centres (bbox centre); rad : (n_blocks,) radii of discs about cen
        holding those nodes.
    mom_v, mom_p : (n_blocks, p+1) complex128 raw moments of the velocity / potential vortex sets.

    Returns
    -------
    int, number of blocks recomputed.
    """
    n = n_nodes
    n_p = n - 1
    l_top = root_level(n, leaf)
    epow = np.empty(mom_v.shape[1], dtype=np.complex128)
    count = 0
    for l in range(l_top + 1):
        size = leaf << l
        k0 = (n_valid - 1) // size if n_valid >= 1 else 0
        k1 = (n - 1) // size
        for k in range(k0, k1 + 1):
            b = offsets[l] + k
            s = k * size
            e = s + size
            count += 1
            if l == 0:
                _leaf_geometry(wx, wz, s, min(e, n - 1), b, bbox, cen, rad)
                _p2m_leaf(wx, wz, s, min(e, n), min(e, n_p), gamma, mu, cen[b],
                          mom_v[b], mom_p[b])
            else:
                c0 = offsets[l - 1] + 2 * k
                has1 = s + (size >> 1) < n
                x0 = bbox[c0, 0]
                x1 = bbox[c0, 1]
                z0 = bbox[c0, 2]
                z1 = bbox[c0, 3]
                if has1:
                    x0 = min(x0, bbox[c0 + 1, 0])
                    x1 = max(x1, bbox[c0 + 1, 1])
                    z0 = min(z0, bbox[c0 + 1, 2])
                    z1 = max(z1, bbox[c0 + 1, 3])
                bbox[b, 0] = x0
                bbox[b, 1] = x1
                bbox[b, 2] = z0
                bbox[b, 3] = z1
                zc = complex(0.5 * (x0 + x1), 0.5 * (z0 + z1))
                cen[b] = zc
                r = abs(cen[c0] - zc) + rad[c0]
                if has1:
                    r = max(r, abs(cen[c0 + 1] - zc) + rad[c0 + 1])
                rad[b] = min(r, 0.5 * math.hypot(x1 - x0, z1 - z0))
                mom_v[b, :] = 0.0
                mom_p[b, :] = 0.0
                _m2m(mom_v[c0], mom_p[c0], cen[c0] - zc, binom, epow, mom_v[b], mom_p[b])
                if has1:
                    _m2m(mom_v[c0 + 1], mom_p[c0 + 1], cen[c0 + 1] - zc, binom, epow,
                         mom_v[b], mom_p[b])
    return count


# ---------------------------------------------------------------------------- target tree
@njit(cache=True)
def _spread_bits(v):
    v &= 0x1FFFFF
    v = (v | (v << 32)) & 0x1F00000000FFFF
    v = (v | (v << 16)) & 0x1F0000FF0000FF
    v = (v | (v << 8)) & 0x100F00F00F00F00F
    v = (v | (v << 4)) & 0x10C30C30C30C30C3
    v = (v | (v << 2)) & 0x1249249249249249
    return v


@njit(cache=True)
def morton_order(tx, tz):
    """(M,) int64 permutation sorting the targets along a Morton (Z-order) curve."""
    M = tx.shape[0]
    if M == 0:
        return np.empty(0, dtype=np.int64)
    x0 = tx.min()
    z0 = tz.min()
    span = max(tx.max() - x0, tz.max() - z0)
    scale = (2.0 ** 21 - 1.0) / span if span > 0.0 else 0.0
    keys = np.empty(M, dtype=np.int64)
    for i in range(M):
        ix = np.int64((tx[i] - x0) * scale)
        iz = np.int64((tz[i] - z0) * scale)
        keys[i] = _spread_bits(ix) | (_spread_bits(iz) << 1)
    return np.argsort(keys)


@njit(cache=True)
def build_target_tree(px, pz, leaf):
    """Binary tree over targets by halving index ranges of the given order.

    Parameters
    ----------
    px, pz : (M,) targets, m, already in tree order (spatially coherent).
    leaf : maximum targets per leaf cell.

    Returns
    -------
    start, end : (n_cells,) int64 target index range of each cell.
    child : (n_cells,) int64 index of the first child (the second is child+1), -1 for a leaf.
    cen : (n_cells,) complex128 bbox centres; rad : (n_cells,) radii of discs holding the cell.
    Cell 0 is the root; children always follow their parent.
    """
    M = px.shape[0]
    cap = 4 * (M // max(leaf, 1) + 1) + 1
    start = np.empty(cap, dtype=np.int64)
    end = np.empty(cap, dtype=np.int64)
    child = np.full(cap, -1, dtype=np.int64)
    start[0] = 0
    end[0] = M
    n_cells = 1
    i = 0
    while i < n_cells:
        s = start[i]
        e = end[i]
        if e - s > leaf:
            m = (s + e) // 2
            c = n_cells
            start[c] = s
            end[c] = m
            start[c + 1] = m
            end[c + 1] = e
            child[i] = c
            n_cells += 2
        i += 1
    cen = np.empty(n_cells, dtype=np.complex128)
    rad = np.empty(n_cells)
    for i in range(n_cells):
        s = start[i]
        e = end[i]
        if e <= s:
            cen[i] = 0j
            rad[i] = 0.0
            continue
        x0 = x1 = px[s]
        z0 = z1 = pz[s]
        for j in range(s + 1, e):
            x0 = min(x0, px[j])
            x1 = max(x1, px[j])
            z0 = min(z0, pz[j])
            z1 = max(z1, pz[j])
        cx = 0.5 * (x0 + x1)
        cz = 0.5 * (z0 + z1)
        r2 = 0.0
        for j in range(s, e):
            r2 = max(r2, (px[j] - cx) ** 2 + (pz[j] - cz) ** 2)
        cen[i] = complex(cx, cz)
        rad[i] = math.sqrt(r2)
    return start[:n_cells], end[:n_cells], child[:n_cells], cen, rad


@njit(cache=True)
def target_subroots(child, n_min):
    """Cells of a target tree partitioning it into >= n_min subtrees (fewer if it is small)."""
    front = np.zeros(1, dtype=np.int64)
    while front.shape[0] < n_min:
        n_new = 0
        for c in front:
            n_new += 2 if child[c] >= 0 else 1
        if n_new == front.shape[0]:
            break
        new = np.empty(n_new, dtype=np.int64)
        i = 0
        for c in front:
            if child[c] >= 0:
                new[i] = child[c]
                new[i + 1] = child[c] + 1
                i += 2
            else:
                new[i] = c
                i += 1
        front = new
    return front


# ---------------------------------------------------------------------------- expansions
@njit(**_HOT)
def _m2l(mom, potential, dz, p, binom, cs, loc):
    """Add to loc (p,) the local expansion about Z_T of a block's far field; dz = Z_T - Z_S.

    The far field is the Laurent series F(Z) = sum_{m=1..p} c_m (Z - Z_S)^-m with c_m = a_{m-1}
    (velocity: F = G) or c_m = -a_m/m (potential: F = H); loc gets
    L_l = (-1)^l dz^-l sum_m C(m+l-1, l) c_m dz^-m, l = 0..p-1.
    """
    inv = 1.0 / dz
    f = inv
    if potential:
        for m in range(p):
            cs[m] = mom[m + 1] * (-f / (m + 1))
            f *= inv
    else:
        for m in range(p):
            cs[m] = mom[m] * f
            f *= inv
    g = 1.0 + 0j
    for l in range(p):
        s = 0j
        for m in range(p):
            s += binom[m + l, l] * cs[m]
        loc[l] += g * s
        g *= -inv


@njit(**_HOT)
def _l2l(loc_parent, shift, tmp, loc_child):
    """Add the parent's local expansion re-centred at Z_child (shift = Z_child - Z_parent)."""
    n = loc_parent.shape[0] - 1
    for q in range(n + 1):
        tmp[q] = loc_parent[q]
    for i in range(n):
        for j in range(n - 1, i - 1, -1):
            tmp[j] += shift * tmp[j + 1]
    for q in range(n + 1):
        loc_child[q] += tmp[q]


@njit(**_HOT)
def _horner(loc, t):
    n = loc.shape[0]
    v = loc[n - 1]
    for l in range(n - 2, -1, -1):
        v = v * t + loc[l]
    return v


# ---------------------------------------------------------------------------- evaluation
@njit(**_HOT)
def _evaluate_subtree(root, px, pz, t_start, t_end, t_child, t_cen, t_rad,
                      wx, wz, mu, gamma, n_nodes, leaf, offsets, s_cen, s_rad, mom,
                      potential, p, theta, cutoff, delta, binom, loc, has_loc, out_a, out_b):
    """Dual-tree traversal of one target subtree against the whole source tree, then the
    downward pass (L2L, L2P) inside the subtree. Touches only cells and targets of the subtree."""
    n = n_nodes
    n_src = n - 1 if potential else n  # panels or nodes
    d2 = delta * delta
    cs = np.empty(p, dtype=np.complex128)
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
        if s0 >= n_src or t_end[T] <= t_start[T]:
            continue
        b = offsets[l] + k
        dz = t_cen[T] - s_cen[b]
        d = abs(dz)
        rr = t_rad[T] + s_rad[b]
        if rr < theta * d and d - rr >= cutoff:
            _m2l(mom[b], potential, dz, p, binom, cs, loc[T])
            has_loc[T] = True
            continue
        t_leaf = t_child[T] < 0
        if l == 0:
            if t_leaf:
                s1 = min(s0 + leaf, n_src)
                if potential:
                    _p2p_potential(px, pz, t_start[T], t_end[T], wx, wz, mu, s0, s1, out_a)
                else:
                    _p2p_velocity(px, pz, t_start[T], t_end[T], wx, wz, gamma, s0, s1, d2,
                                  out_a, out_b)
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
    # downward pass: shift local expansions to the leaves and evaluate them there
    stT[0] = root
    top = 1
    while top > 0:
        top -= 1
        T = stT[top]
        c = t_child[T]
        if c >= 0:
            if has_loc[T]:
                for cc in range(c, c + 2):
                    _l2l(loc[T], t_cen[cc] - t_cen[T], cs, loc[cc])
                    has_loc[cc] = True
            stT[top] = c
            stT[top + 1] = c + 1
            top += 2
        elif has_loc[T]:
            zT = t_cen[T]
            for i in range(t_start[T], t_end[T]):
                v = _horner(loc[T], complex(px[i], pz[i]) - zT)
                out_a[i] += v.imag / TWO_PI
                if not potential:
                    out_b[i] += v.real / TWO_PI


@njit(**_HOT)
def _p2p_velocity(px, pz, i0, i1, wx, wz, gamma, s0, s1, d2, out_u, out_w):
    """Add the exact Krasny-blob velocity of nodes s0..s1-1 at targets i0..i1-1."""
    sx = wx[s0:s1]
    sz = wz[s0:s1]
    sg = gamma[s0:s1]
    m = sx.shape[0]
    for i in range(i0, i1):
        xi = px[i]
        zi = pz[i]
        u = 0.0
        w = 0.0
        for j in range(m):
            dx = xi - sx[j]
            dz = zi - sz[j]
            c = sg[j] / (dx * dx + dz * dz + d2)
            u -= c * dz
            w += c * dx
        out_u[i] += u / TWO_PI
        out_w[i] += w / TWO_PI


@njit(**_HOT)
def _p2p_potential(px, pz, i0, i1, wx, wz, mu, s0, s1, out_phi):
    """Add the exact potential of panels s0..s1-1 (node k+1 -> node k) at targets i0..i1-1."""
    sx = wx[s0:s1 + 1]
    sz = wz[s0:s1 + 1]
    sm = mu[s0:s1]
    m = sm.shape[0]
    for i in range(i0, i1):
        xi = px[i]
        zi = pz[i]
        acc = 0.0
        for k in range(m):
            ax = xi - sx[k + 1]
            az = zi - sz[k + 1]
            bx = xi - sx[k]
            bz = zi - sz[k]
            acc += sm[k] * math.atan2(ax * bz - az * bx, ax * bx + az * bz)
        out_phi[i] -= acc / TWO_PI


@njit(cache=True, parallel=True)
def tree_evaluate(px, pz, t_start, t_end, t_child, t_cen, t_rad, subroots,
                  wx, wz, mu, gamma, n_nodes, leaf, offsets, s_cen, s_rad, mom,
                  potential, p, theta, cutoff, delta, binom, out_a, out_b):
    """Dual-tree evaluation of the wake at targets (the core of :class:`FastWake`).

    Parameters
    ----------
    px, pz : (M,) targets in tree order, m; t_start, t_end, t_child, t_cen, t_rad : target tree
        from :func:`build_target_tree`; subroots : target cells processed in parallel
        (:func:`target_subroots`), a partition of the tree.
    wx, wz, mu, gamma, n_nodes : the wake (see :func:`refresh_source_tree`).
    leaf, offsets, s_cen, s_rad : source tree; mom : (n_blocks, >= p+1) complex128 moments of
        the vortex set of this evaluation (mom_v for the velocity, mom_p for the potential).
    potential : False -> ADD the Krasny-blob velocity (m/s) of nodes 0..n_nodes-1 to
        (out_a, out_b) = (u, w); True -> ADD the exact potential (m^2/s) of panels 0..n_nodes-2
        to out_a (out_b untouched).
    p : expansion order (number of Laurent / Taylor terms), <= mom.shape[1] - 1.
    theta : opening criterion (r_T + r_S) < theta d.
    cutoff : m; every source-target pair closer than this is summed exactly.
    delta : Krasny core, m.
    binom : binomial table of size >= 2p.
    out_a, out_b : (M,) float64 outputs in tree order.
    """
    n_cells = t_start.shape[0]
    loc = np.zeros((n_cells, p), dtype=np.complex128)
    has_loc = np.zeros(n_cells, dtype=np.bool_)
    for si in prange(subroots.shape[0]):
        _evaluate_subtree(subroots[si], px, pz, t_start, t_end, t_child, t_cen, t_rad,
                          wx, wz, mu, gamma, n_nodes, leaf, offsets, s_cen, s_rad, mom,
                          potential, p, theta, cutoff, delta, binom, loc, has_loc, out_a, out_b)


@njit(cache=True)
def tree_evaluate_serial(px, pz, t_start, t_end, t_child, t_cen, t_rad, subroots,
                         wx, wz, mu, gamma, n_nodes, leaf, offsets, s_cen, s_rad, mom,
                         potential, p, theta, cutoff, delta, binom, out_a, out_b):
    """:func:`tree_evaluate` on the calling thread only (small target sets, 1-thread runs)."""
    n_cells = t_start.shape[0]
    loc = np.zeros((n_cells, p), dtype=np.complex128)
    has_loc = np.zeros(n_cells, dtype=np.bool_)
    for si in range(subroots.shape[0]):
        _evaluate_subtree(subroots[si], px, pz, t_start, t_end, t_child, t_cen, t_rad,
                          wx, wz, mu, gamma, n_nodes, leaf, offsets, s_cen, s_rad, mom,
                          potential, p, theta, cutoff, delta, binom, loc, has_loc, out_a, out_b)


# ---------------------------------------------------------------------------- the edge class
class FastWake:
    """Fast wake influence with a cached frozen far wake (issue 4).

    Parameters
    ----------
    delta : float
        Krasny core size, m.
    theta : float
        Opening criterion: a (target cell, source block) pair uses expansions when
        (r_T + r_S) < theta * distance. In (0, 1).
    order : int
        Number of terms p of the multipole and local expansions (2..40).
    leaf_size : int
        Wake nodes per source leaf block (the tree is implicit over chain indices).
    target_leaf_size : int
        Targets per target leaf cell.
    near_cutoff : float
        In units of delta: for :meth:`velocity`, every wake node closer than this to a target
        is summed with the exact Krasny kernel (beyond, the point-vortex multipole is used; the
        two kernels differ by a relative delta^2/r^2). 12 gives ~2e-4 relative rms at wake
        nodes, where the local sheet dominates the velocity.
    body_cutoff : float
        In units of delta: the cutoff to pass (``velocity(..., cutoff=fw.body_cutoff)``) for
        targets off the wake, e.g. on the body, where the induced velocity is smaller and the
        far-field kernel error relatively larger: 30 gives ~1.5e-4 there (12 gives ~1e-3).
    potential_cutoff : float
        In units of delta: the same for :meth:`potential`. The far-field potential kernel is
        exact (no blob), so 0 is right; its error is the expansion's (theta, order) alone.
    method : {"tree", "direct"}
        "direct" evaluates the exact O(N M) sums of kernels.py (reference), no tree, no cache.
    n_direct : int
        Wakes of at most this many nodes are summed directly (a tree does not pay there).
    parallel_min : int
        Target sets at least this large are split over numba's threads; smaller ones are
        evaluated on the calling thread (a parallel region costs more than it saves there, and
        on a loaded 2-core machine it can stall for milliseconds).

    Notes
    -----
    Every time step::

        fw.update(wake)                       # or update(wx, wz, mu, gamma, n_nodes, n_frozen)
        phi = fw.potential(cx, cz)            # panels 0..n-2 at body collocation points
        fw.velocity(tx, tz, u, w, ordered=True)   # ADD blob velocity of nodes 0..n-1

    ``update`` must be called after any change of positions or strengths and before evaluating;
    the wake arrays are referenced, not copied. Contract of the cache: nodes with index
    < n_frozen never move again and their gamma, and the mu of the panels between them, never
    change; n_frozen never decreases. If n_frozen or n_nodes decreases (a new run), the whole
    tree is rebuilt; :meth:`reset` forces that.

    Cost per update: O(n_nodes - n_frozen + log n_nodes) blocks; per evaluation: about
    O(M log) cell work plus the near field (~200-300 pairs per target in a rolled-up wake).
    """

    def __init__(self, delta, theta=0.6, order=12, leaf_size=32, target_leaf_size=32,
                 near_cutoff=12.0, body_cutoff=30.0, potential_cutoff=0.0, method="tree",
                 n_direct=64, parallel_min=2048):
        if method not in ("tree", "direct"):
            raise ValueError(f"method must be 'tree' or 'direct', not {method!r}")
        if not (0.0 < theta < 1.0):
            raise ValueError(f"theta must lie in (0, 1), not {theta}")
        if int(order) != order or not (2 <= order <= 40):
            raise ValueError(f"order must be an integer in [2, 40], not {order}")
        if leaf_size < 1 or target_leaf_size < 1:
            raise ValueError("leaf sizes must be >= 1")
        if not (delta > 0.0):
            raise ValueError(f"delta must be > 0, not {delta}")
        if min(near_cutoff, body_cutoff, potential_cutoff) < 0.0:
            raise ValueError("cutoffs must be >= 0")
        self.delta = float(delta)
        self.theta = float(theta)
        self.order = int(order)
        self.leaf_size = int(leaf_size)
        self.target_leaf_size = int(target_leaf_size)
        self.near_cutoff = float(near_cutoff)
        self.body_cutoff = float(body_cutoff)
        self.potential_cutoff = float(potential_cutoff)
        self.method = method
        self.n_direct = int(n_direct)
        self.parallel_min = int(parallel_min)
        self._binom = binomial_table(2 * self.order + 2)
        self._capacity = 0
        self._n_valid = 0
        self._n_prev = 0
        self._nf_prev = 0
        self.n_nodes = 0
        self.n_frozen = 0
        self.last_refreshed = 0   # source blocks recomputed by the last update (diagnostic)
        self._wx = self._wz = self._mu = self._gamma = None

    # -- state -----------------------------------------------------------------------------
    def reset(self):
        """Forget every cached block (the next update rebuilds the whole tree)."""
        self._n_valid = 0
        self._n_prev = 0
        self._nf_prev = 0

    def _allocate(self, n):
        cap = max(1024, self._capacity)
        while cap < n:
            cap *= 2
        if cap != self._capacity:
            self._capacity = cap
            self._offsets = block_layout(cap, self.leaf_size)
            nb = int(self._offsets[-1])
            p1 = self.order + 1
            self._bbox = np.zeros((nb, 4))
            self._cen = np.zeros(nb, dtype=np.complex128)
            self._rad = np.zeros(nb)
            self._mom_v = np.zeros((nb, p1), dtype=np.complex128)
            self._mom_p = np.zeros((nb, p1), dtype=np.complex128)
            self._n_valid = 0

    def update(self, wake, wz=None, mu=None, gamma=None, n_nodes=None, n_frozen=None):
        """Refresh the tree for the current wake; blocks wholly in the frozen prefix are reused.

        Parameters
        ----------
        wake : WakeState or (capacity,) float64 array
            An object with arrays ``x, z, mu, gamma`` and ints ``n, n_frozen``
            (panelsim.wake.WakeState), or the node x array wx (m) with the rest given below.
        wz : (capacity,) float64, node z, m.
        mu : (capacity,) float64, panel strengths, m^2/s; mu[0:n_nodes-1] is used (panel k joins
            node k+1 to node k).
        gamma : (capacity,) float64, node circulations, m^2/s; gamma[0:n_nodes] is used.
        n_nodes : int, number of wake nodes.
        n_frozen : int, nodes 0..n_frozen-1 are frozen (default 0).
        """
        if wz is None:
            wx, wz, mu, gamma = wake.x, wake.z, wake.mu, wake.gamma
            n_nodes, n_frozen = wake.n, wake.n_frozen
        else:
            wx = wake
        n = int(n_nodes)
        nf = int(n_frozen) if n_frozen is not None else 0
        if n < self._n_prev or nf < self._nf_prev:
            self.reset()
        self._wx = np.ascontiguousarray(wx, dtype=np.float64)
        self._wz = np.ascontiguousarray(wz, dtype=np.float64)
        self._mu = np.ascontiguousarray(mu, dtype=np.float64)
        self._gamma = np.ascontiguousarray(gamma, dtype=np.float64)
        self.n_nodes = n
        self.n_frozen = nf
        self._n_prev = n
        self._nf_prev = nf
        self.last_refreshed = 0
        if self._direct():
            return
        self._allocate(n)
        self.last_refreshed = refresh_source_tree(
            self._wx, self._wz, self._mu, self._gamma, n, self._n_valid, self.leaf_size,
            self._offsets, self._binom, self._bbox, self._cen, self._rad, self._mom_v,
            self._mom_p)
        # reusable next time: blocks wholly frozen now (the newest node never counts as frozen)
        self._n_valid = max(0, min(nf, n - 1))

    def _direct(self):
        return self.method == "direct" or self.n_nodes <= self.n_direct

    def _evaluate(self, tx, tz, potential, cutoff, ordered):
        M = tx.shape[0]
        order = np.arange(M) if ordered else morton_order(tx, tz)
        px = tx[order]
        pz = tz[order]
        start, end, child, cen, rad = build_target_tree(px, pz, self.target_leaf_size)
        threads = get_num_threads()
        parallel = threads > 1 and M >= self.parallel_min
        subroots = target_subroots(child, 8 * threads if parallel else 1)
        a = np.zeros(M)
        b = np.zeros(M)
        (tree_evaluate if parallel else tree_evaluate_serial)(
            px, pz, start, end, child, cen, rad, subroots,
            self._wx, self._wz, self._mu, self._gamma, self.n_nodes,
            self.leaf_size, self._offsets, self._cen, self._rad,
            self._mom_p if potential else self._mom_v, potential, self.order,
            self.theta, cutoff * self.delta, self.delta, self._binom, a, b)
        return order, a, b

    # -- evaluation ------------------------------------------------------------------------
    def velocity(self, tx, tz, out_u, out_w, cutoff=None, ordered=False):
        """ADD to (out_u, out_w) the Krasny-blob velocity of wake nodes 0..n_nodes-1, m/s.

        The same sum as ``kernels.blob_velocity(tx, tz, wx, wz, gamma, n_nodes, delta, ...)``.

        Parameters
        ----------
        tx, tz : (M,) float64, targets, m.
        out_u, out_w : (M,) float64, modified in place.
        cutoff : float, optional
            Near-field cutoff in units of delta (default near_cutoff, right for wake nodes;
            pass ``body_cutoff`` for targets off the wake such as body points).
        ordered : bool
            True if consecutive targets are close to each other, e.g. the active wake nodes in
            chain order (plus the TE-panel tip at the end): the target tree then halves that
            order and the Morton sort is skipped. Either way is correct.
        """
        tx = np.ascontiguousarray(tx, dtype=np.float64)
        tz = np.ascontiguousarray(tz, dtype=np.float64)
        if self.n_nodes == 0 or tx.shape[0] == 0:
            return
        if self._direct():
            blob_velocity(tx, tz, self._wx, self._wz, self._gamma, self.n_nodes, self.delta,
                          out_u, out_w)
            return
        cut = self.near_cutoff if cutoff is None else float(cutoff)
        order, a, b = self._evaluate(tx, tz, False, cut, ordered)
        out_u[order] += a
        out_w[order] += b

    def potential(self, tx, tz, cutoff=None, ordered=False):
        """(M,) exact potential of wake panels 0..n_nodes-2 at targets, m^2/s.

        The same sum as ``kernels.chain_potential(tx, tz, wx, wz, mu, n_nodes - 1)``; the newest
        free panel (TE-panel tip -> node n_nodes-1) and the TE panel are not included.

        Parameters
        ----------
        tx, tz : (M,) float64, targets, m.
        cutoff : float, optional, near-field cutoff in units of delta (default
            potential_cutoff).
        ordered : bool, as for :meth:`velocity`.
        """
        tx = np.ascontiguousarray(tx, dtype=np.float64)
        tz = np.ascontiguousarray(tz, dtype=np.float64)
        M = tx.shape[0]
        if self.n_nodes < 2 or M == 0:
            return np.zeros(M)
        if self._direct():
            return chain_potential(tx, tz, self._wx, self._wz, self._mu, self.n_nodes - 1)
        cut = self.potential_cutoff if cutoff is None else float(cutoff)
        order, a, _ = self._evaluate(tx, tz, True, cut, ordered)
        phi = np.empty(M)
        phi[order] = a
        return phi


# ---------------------------------------------------------------------------- body far field
@njit(**_HOT)
def body_multipole(nx, nz, sigma, mu, mu_te, zc, mom_s, mom_g, mom_c):
    """Raw moments about zc of a body's source panels and doublet (vortex) nodes.

    The vortex set is that of ``kernels.body_induced_velocity``: node j = 1..N-1 carries
    mu[j] - mu[j-1], the TE node 0 carries mu[0] - mu[N-1] + mu_te, node N (= node 0) nothing.

    Parameters
    ----------
    nx, nz : (N+1,) body nodes, m; sigma, mu : (N,) source / doublet strengths (m/s, m^2/s).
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
        za = complex(nx[j], nz[j]) - zc
        zb = complex(nx[j + 1], nz[j + 1]) - zc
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
        w = complex(nx[j], nz[j]) - zc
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
def body_far_velocity(tx, tz, idx, zc, mom_s, mom_g, mom_c, delta, out_u, out_w):
    """ADD the body's far-field velocity at targets tx[idx], tz[idx] (multipole about zc).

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
        Z = complex(tx[i], tz[i]) - zc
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
def _split_far(tx, tz, zc, r_far):
    """Indices of the targets farther than r_far from zc, and of the others."""
    M = tx.shape[0]
    far = np.empty(M, dtype=np.int64)
    near = np.empty(M, dtype=np.int64)
    nf = 0
    nn = 0
    r2 = r_far * r_far
    for i in range(M):
        if (tx[i] - zc.real) ** 2 + (tz[i] - zc.imag) ** 2 > r2:
            far[nf] = i
            nf += 1
        else:
            near[nn] = i
            nn += 1
    return far[:nf], near[:nn]


KC = 6  # total degree of the bivariate Krasny-correction moments of the body far field


def body_induced_velocity_fast(tx, tz, nx, nz, sigma, mu, mu_te, delta, near_factor,
                               out_u, out_w, far_factor=3.0, order=18):
    """``kernels.body_induced_velocity`` with a multipole far field (same arguments, ADDs).

    Targets closer than ``far_factor`` body radii (max node distance from the bbox centre)
    to the body's centre go to ``kernels.body_induced_velocity`` unchanged; the others get the
    body's ``order``-term multipole (:func:`body_multipole`, :func:`body_far_velocity`): exact
    line-source moments, and the doublet nodes' vortices with Krasny corrections to
    O(delta^4/r^4). O(N + M order) instead of O(N M); ~1e-5 relative rms at far_factor=3.

    Parameters
    ----------
    tx, tz : (M,) targets, m; nx, nz : (N+1,) body nodes, m; sigma, mu : (N,) strengths.
    mu_te : TE-panel strength; delta : Krasny core, m; near_factor : as in kernels.
    out_u, out_w : (M,) float64, modified in place.
    far_factor : float, far-field radius / body radius (the series converges like
        far_factor^-order).
    order : int, number of multipole terms.
    """
    from .kernels import body_induced_velocity

    tx = np.ascontiguousarray(tx, dtype=np.float64)
    tz = np.ascontiguousarray(tz, dtype=np.float64)
    x0, x1, z0, z1 = nx.min(), nx.max(), nz.min(), nz.max()
    zc = complex(0.5 * (x0 + x1), 0.5 * (z0 + z1))
    r_body = float(np.sqrt(((nx - zc.real) ** 2 + (nz - zc.imag) ** 2).max()))
    far, near = _split_far(tx, tz, zc, far_factor * r_body)
    if near.shape[0]:
        un = np.zeros(near.shape[0])
        wn = np.zeros(near.shape[0])
        body_induced_velocity(tx[near], tz[near], nx, nz, sigma, mu, mu_te, delta,
                              near_factor, un, wn)
        out_u[near] += un
        out_w[near] += wn
    if far.shape[0]:
        mom_s = np.empty(order, dtype=np.complex128)
        mom_g = np.empty(order, dtype=np.complex128)
        mom_c = np.empty((KC + 1, KC + 1), dtype=np.complex128)
        body_multipole(nx, nz, sigma, mu, mu_te, zc, mom_s, mom_g, mom_c)
        body_far_velocity(tx, tz, far, zc, mom_s, mom_g, mom_c, delta, out_u, out_w)


# ---------------------------------------------------------------------------- test wakes
def synthetic_wake(n_nodes, chord=0.07, spacing=0.01, n_per_cycle=150, amplitude=0.5,
                   spiral_from=3.0, seed=0):
    """A realistic-looking wake chain for tests and benchmarks (not a flow solution).

    A reverse von Karman street shed from a trailing edge at the origin, body swimming toward -x:
    node j (0 = oldest) sits (n_nodes-1-j) * spacing * chord downstream (+x). Near the trailing
    edge the sheet is a sinusoid of peak-to-peak ``amplitude`` * chord; from ``spiral_from`` chords
    on, each half cycle of the sheet is wound into a spiral (3 turns) about alternating vortex
    centres at z = -/+ amplitude*chord/2 (reverse Karman arrangement). mu oscillates at the
    shedding period with a slow drift, so node circulations alternate in sign.

    Returns
    -------
    wx, wz, mu, gamma : (n_nodes,) float64; gamma[j] = mu[j-1] - mu[j] with mu[-1] = 0 and the
        last node taking gamma = mu[n-2] - mu[n-1].
    """
    rng = np.random.default_rng(seed)
    j = np.arange(n_nodes)
    age = (n_nodes - 1 - j).astype(float)       # steps since shedding
    x = age * spacing * chord
    phase = 2.0 * np.pi * age / n_per_cycle
    A = 0.5 * amplitude * chord
    z = A * np.sin(phase)
    # spiral winding of each half cycle beyond spiral_from chords
    half = n_per_cycle // 2
    h = (age // half).astype(int)
    s = (age % half) / half                      # 0..1 within a half cycle
    xc = (h + 0.5) * half * spacing * chord
    zc = np.where(h % 2 == 0, -A, A)
    r = 0.45 * half * spacing * chord * np.abs(1.0 - 2.0 * s) ** 0.7
    ang = 3.0 * 2.0 * np.pi * (1.0 - np.abs(1.0 - 2.0 * s)) + np.pi * (s < 0.5)
    sx = xc + r * np.cos(ang)
    sz = zc + r * np.sin(ang)
    w = np.clip((x / chord - spiral_from) / 2.0, 0.0, 1.0)
    wx = (1.0 - w) * x + w * sx + rng.normal(0.0, 1e-4 * chord, n_nodes)
    wz = (1.0 - w) * z + w * sz + rng.normal(0.0, 1e-4 * chord, n_nodes)
    mu = 0.01 * (np.cos(phase) + 0.3 * np.sin(0.37 * phase) + 0.05 * rng.normal(size=n_nodes))
    gamma = np.empty(n_nodes)
    gamma[0] = -mu[0]
    gamma[1:] = mu[:-1] - mu[1:]
    return wx, wz, mu, gamma
