"""The trees and expansions of the fast wake evaluator (see the package docstring).

* Source tree: implicit binary tree of aligned index blocks of the wake chain; block (l, k) holds
  nodes [k L 2^l, (k+1) L 2^l). Leaves get raw moments by P2M (:func:`_p2m_leaf`), parents by
  M2M (:func:`_m2m`); :func:`refresh_source_tree` recomputes only blocks not wholly frozen.
* Target tree: halving an ordering of the targets (:func:`morton_order`,
  :func:`build_target_tree`), split into subtrees for the threads (:func:`target_subroots`).
* Expansions: multipole-to-local (:func:`_m2l`), local-to-local (:func:`_l2l`) and the Horner
  evaluation of a local expansion (:func:`_horner`), complex coordinate Z = x + i z.

Method notes: docs/method.md §4.6. Lengths in metres, strengths in m^2/s.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

TWO_PI = 2.0 * math.pi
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
def morton_order(px, pz):
    """(M,) int64 permutation sorting the targets along a Morton (Z-order) curve."""
    M = px.shape[0]
    if M == 0:
        return np.empty(0, dtype=np.int64)
    x0 = px.min()
    z0 = pz.min()
    span = max(px.max() - x0, pz.max() - z0)
    scale = (2.0 ** 21 - 1.0) / span if span > 0.0 else 0.0
    keys = np.empty(M, dtype=np.int64)
    for i in range(M):
        ix = np.int64((px[i] - x0) * scale)
        iz = np.int64((pz[i] - z0) * scale)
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


