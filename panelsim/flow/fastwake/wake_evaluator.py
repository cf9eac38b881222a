"""The wake evaluator: dual-tree traversal of target and source trees, and :class:`FastWake`.

See the package docstring for what is computed and the method; docs/method.md §4.6.
"""
from __future__ import annotations

import math

import numpy as np
from numba import get_num_threads, njit, prange

from ..kernels import blob_velocity, chain_potential
from .tree import (TWO_PI, _HOT, _horner, _l2l, _m2l, binomial_table, block_layout,
                   build_target_tree, morton_order, refresh_source_tree, root_level,
                   target_subroots)

# traversal stack size: each split leaves at most one more pending pair, so the depth needed is
# about the target tree's plus the source tree's depth (~20 + ~20 levels for 1e6 nodes)
_STACK = 512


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


# ---------------------------------------------------------------------------- the evaluator
class FastWake:
    """Fast wake influence with a cached frozen far wake (docs/method.md §4.6).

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
        fw.velocity(px, pz, u, w, ordered=True)   # ADD blob velocity of nodes 0..n-1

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
        # the user-facing tree settings are checked against the one range table (params.RANGES)
        from ...params import check_range

        check_range("tree_theta", theta)
        check_range("tree_order", order)
        if leaf_size < 1 or target_leaf_size < 1:
            raise ValueError("leaf sizes must be >= 1")
        if not (delta > 0.0):
            raise ValueError(f"delta must be > 0, not {delta}")
        check_range("tree_near_cutoff", near_cutoff)
        check_range("tree_body_cutoff", body_cutoff)
        if potential_cutoff < 0.0:
            raise ValueError("potential_cutoff must be >= 0")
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
            (panelsim.flow.wake.WakeState), or the node x array wx (m) with the rest given below.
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

    def _evaluate(self, px, pz, potential, cutoff, ordered):
        M = px.shape[0]
        order = np.arange(M) if ordered else morton_order(px, pz)
        qx = px[order]   # targets in tree order
        qz = pz[order]
        start, end, child, cen, rad = build_target_tree(qx, qz, self.target_leaf_size)
        threads = get_num_threads()
        parallel = threads > 1 and M >= self.parallel_min
        subroots = target_subroots(child, 8 * threads if parallel else 1)
        a = np.zeros(M)
        b = np.zeros(M)
        (tree_evaluate if parallel else tree_evaluate_serial)(
            qx, qz, start, end, child, cen, rad, subroots,
            self._wx, self._wz, self._mu, self._gamma, self.n_nodes,
            self.leaf_size, self._offsets, self._cen, self._rad,
            self._mom_p if potential else self._mom_v, potential, self.order,
            self.theta, cutoff * self.delta, self.delta, self._binom, a, b)
        return order, a, b

    # -- evaluation ------------------------------------------------------------------------
    def velocity(self, px, pz, out_u, out_w, cutoff=None, ordered=False):
        """ADD to (out_u, out_w) the Krasny-blob velocity of wake nodes 0..n_nodes-1, m/s.

        The same sum as ``kernels.blob_velocity(px, pz, wx, wz, gamma, n_nodes, delta, ...)``.

        Parameters
        ----------
        px, pz : (M,) float64, targets, m.
        out_u, out_w : (M,) float64, modified in place.
        cutoff : float, optional
            Near-field cutoff in units of delta (default near_cutoff, right for wake nodes;
            pass ``body_cutoff`` for targets off the wake such as body points).
        ordered : bool
            True if consecutive targets are close to each other, e.g. the active wake nodes in
            chain order (plus the TE-panel tip at the end): the target tree then halves that
            order and the Morton sort is skipped. Either way is correct.
        """
        px = np.ascontiguousarray(px, dtype=np.float64)
        pz = np.ascontiguousarray(pz, dtype=np.float64)
        if self.n_nodes == 0 or px.shape[0] == 0:
            return
        if self._direct():
            blob_velocity(px, pz, self._wx, self._wz, self._gamma, self.n_nodes, self.delta,
                          out_u, out_w)
            return
        cut = self.near_cutoff if cutoff is None else float(cutoff)
        order, a, b = self._evaluate(px, pz, False, cut, ordered)
        out_u[order] += a
        out_w[order] += b

    def potential(self, px, pz, cutoff=None, ordered=False):
        """(M,) exact potential of wake panels 0..n_nodes-2 at targets, m^2/s.

        The same sum as ``kernels.chain_potential(px, pz, wx, wz, mu, n_nodes - 1)``; the newest
        free panel (TE-panel tip -> node n_nodes-1) and the TE panel are not included.

        Parameters
        ----------
        px, pz : (M,) float64, targets, m.
        cutoff : float, optional, near-field cutoff in units of delta (default
            potential_cutoff).
        ordered : bool, as for :meth:`velocity`.
        """
        px = np.ascontiguousarray(px, dtype=np.float64)
        pz = np.ascontiguousarray(pz, dtype=np.float64)
        M = px.shape[0]
        if self.n_nodes < 2 or M == 0:
            return np.zeros(M)
        if self._direct():
            return chain_potential(px, pz, self._wx, self._wz, self._mu, self.n_nodes - 1)
        cut = self.potential_cutoff if cutoff is None else float(cutoff)
        order, a, _ = self._evaluate(px, pz, True, cut, ordered)
        phi = np.empty(M)
        phi[order] = a
        return phi


