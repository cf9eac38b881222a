"""The school's rollup right-hand side with the per-step work shared between pairs.

Every wake node of a school moves with the velocity of every body, TE panel and wake
(docs/method.md §7). For the pair (source body i, targets of wake j) this is exactly
``velocity.induced_velocity(px, pz, body_i, wake_i, model_i, ordered=(i == j))``, bit for bit;
what does not depend on the pair is computed once per step instead of once per pair:

* the body's multipole far field (fastwake.body_far_field) depends on the body only;
* the Morton order and target tree of a target set (fastwake.wake_evaluator) depend on the
  targets only (and the evaluator's target leaf size).

The same kernels then run on the same inputs in the same order, so the numbers are those of
induced_velocity (the direct wake model goes through induced_velocity itself).

With three or more bodies (:func:`school_rollup` with ``combine``), every target set's terms
go through compiled calls (panelsim.school_cross) instead of one evaluation per pair:
cross_body_velocity (every body's multipole series, vectorised over the targets beyond its
far-field radius, and its TE-panel tip; the nearer targets get kernels.body_induced_velocity as
before) and cross_wake_velocity (every OTHER fast wake's source tree against the set's one
Morton target tree, the local expansions of all of them shifted down once, the exact leaf pairs
two targets at a time). The same series, cell pairs and exact leaf pairs as per pair, so the
result differs from the per-pair sum by round-off only; the own wake is evaluated exactly as
before. When every wake is a fast wake with a source tree (the usual case) the whole step is
two calls, school_cross.body_multipoles and school_cross.cross_terms. Two bodies keep the
per-pair path bit for bit (one other body: nothing to combine).
Lengths in m, velocities in m/s.
"""
from __future__ import annotations

import numpy as np
from numba import get_num_threads

from .fastwake import build_target_tree, morton_order, target_subroots, tree_evaluate
from .fastwake import tree_evaluate_serial
from .fastwake.body_far_field import KC, BodyFarField
from .kernels import blob_velocity, body_induced_velocity
from .school_cross import (FAR_ORDER, body_multipoles, cross_body_velocity, cross_terms,
                           cross_wake_velocity)
from .velocity import SOURCE_NEAR_FACTOR, FastWakeModel, induced_velocity


class TargetTree:
    """Order and target tree of one target set, as FastWake._evaluate builds them: the Morton
    order, or the given order for ``ordered`` (chain) targets."""

    def __init__(self, px, pz, leaf, parallel_min, ordered):
        M = px.shape[0]
        self.order = np.arange(M) if ordered else morton_order(px, pz)
        self.qx = px[self.order]
        self.qz = pz[self.order]
        self.tree = build_target_tree(self.qx, self.qz, leaf)
        threads = get_num_threads()
        self.parallel = threads > 1 and M >= parallel_min
        self.subroots = target_subroots(self.tree[2], 8 * threads if self.parallel else 1)


def _wake_velocity(fw, px, pz, trees, ordered, out_u, out_w):
    """ADD the wake's velocity at targets (= FastWake.velocity(..., ordered=ordered))."""
    if fw.n_nodes == 0 or px.shape[0] == 0:
        return
    if fw._direct():
        blob_velocity(px, pz, fw._wx, fw._wz, fw._gamma, fw.n_nodes, fw.delta, out_u, out_w)
        return
    key = (fw.target_leaf_size, fw.parallel_min, ordered)
    if key not in trees:
        trees[key] = TargetTree(px, pz, *key)
    t = trees[key]
    start, end, child, cen, rad = t.tree
    M = px.shape[0]
    a = np.zeros(M)
    b = np.zeros(M)
    (tree_evaluate if t.parallel else tree_evaluate_serial)(
        t.qx, t.qz, start, end, child, cen, rad, t.subroots,
        fw._wx, fw._wz, fw._mu, fw._gamma, fw.n_nodes, fw.leaf_size, fw._offsets, fw._cen,
        fw._rad, fw._mom_v, False, fw.order, fw.theta, fw.near_cutoff * fw.delta, fw.delta,
        fw._binom, a, b)
    out_u[t.order] += a
    out_w[t.order] += b


class _SourceTrees:
    """Every fast wake's source tree of this step concatenated once, in the layout of
    cross_wake_velocity (a target set then selects the other wakes by index)."""

    def __init__(self, fws):
        n = [fw.n_nodes for fw in fws]
        nb = [int(fw._offsets[-1]) for fw in fws]
        cat = np.concatenate
        self.index = {id(fw): k for k, fw in enumerate(fws)}
        self.wx = cat([fw._wx[:k] for fw, k in zip(fws, n)])
        self.wz = cat([fw._wz[:k] for fw, k in zip(fws, n)])
        self.gamma = cat([fw._gamma[:k] for fw, k in zip(fws, n)])
        self.node_off = _offsets(n)
        self.n_nodes = np.array(n, dtype=np.int64)
        self.leaf = np.array([fw.leaf_size for fw in fws], dtype=np.int64)
        self.lvl_off = _offsets([fw._offsets.shape[0] for fw in fws])
        self.offsets = cat([fw._offsets for fw in fws])
        self.blk_off = _offsets(nb)
        self.cen = cat([fw._cen[:k] for fw, k in zip(fws, nb)])
        self.rad = cat([fw._rad[:k] for fw, k in zip(fws, nb)])
        self.mom = cat([fw._mom_v[:k] for fw, k in zip(fws, nb)])
        self.theta = np.array([fw.theta for fw in fws])
        self.cutoff = np.array([fw.near_cutoff * fw.delta for fw in fws])
        self.delta = np.array([fw.delta for fw in fws])


def _cross_wakes(src, fws, px, pz, trees, out_u, out_w):
    """ADD the velocity of the fast wakes ``fws`` (tree evaluators in ``src``, one order and
    target leaf size) at targets: the sum of FastWake.velocity(..., ordered=False) to round-off.
    (The own wake's chain-order tree would save the Morton tree, but its elongated cells gave
    a slightly larger error against the direct sums for the other wakes: 1.8e-3 against 1.5e-3
    relative rms on the synthetic school of tests/unit/test_school_cross_terms.py.)"""
    fw0 = fws[0]
    key = (fw0.target_leaf_size, fw0.parallel_min, False)
    if key not in trees:
        trees[key] = TargetTree(px, pz, *key)
    t = trees[key]
    start, end, child, cen, rad = t.tree
    a = np.zeros(px.shape[0])
    b = np.zeros(px.shape[0])
    cross_wake_velocity(
        t.qx, t.qz, start, end, child, cen, rad, t.subroots,
        np.array([src.index[id(fw)] for fw in fws], dtype=np.int64), src.wx, src.wz, src.gamma,
        src.node_off, src.n_nodes, src.leaf, src.lvl_off, src.offsets, src.blk_off, src.cen,
        src.rad, src.mom, src.theta, src.cutoff, src.delta, fw0.order, fw0._binom, a, b)
    out_u[t.order] += a
    out_w[t.order] += b


def _offsets(sizes):
    out = [0]
    for k in sizes:
        out.append(out[-1] + k)
    return np.array(out, dtype=np.int64)


def _school_rollup_combined(sims, targets):
    """:func:`school_rollup` for three or more bodies: per target set the own wake as
    induced_velocity, every body's far field and tip in one compiled call, the other wakes in
    one more (module docstring)."""
    out = _combined_compiled(sims, targets)
    if out is not None:
        return out
    M = len(sims)
    sings = [sim.last.singularities() for sim in sims]
    fast = [type(sim.wake_model) is FastWakeModel for sim in sims]
    far = [BodyFarField(s.body_x, s.body_z, s.sigma, s.mu, s.mu_te) if f else None
           for s, f in zip(sings, fast)]
    tip_gamma = [sim.wake.tip_circulation(s.mu_te) for sim, s in zip(sims, sings)]
    evs = [sim.wake_model.evaluator for sim, f in zip(sims, fast) if f]
    trees_fw = [fw for fw in evs if fw.n_nodes and not fw._direct()]
    src = _SourceTrees(trees_fw) if trees_fw else None
    # every fast body's multipole and tip, stacked once (cross_body_velocity selects by index)
    fb = [i for i in range(M) if fast[i]]
    if fb:
        stack = (np.array([far[i].zc for i in fb]), np.array([3.0 * far[i].r_body for i in fb]),
                 np.stack([far[i].mom_s for i in fb]), np.stack([far[i].mom_g for i in fb]),
                 np.stack([far[i].mom_c for i in fb]),
                 np.array([sims[i].wake_model.delta for i in fb]),
                 np.array([sings[i].tip_x for i in fb]), np.array([sings[i].tip_z for i in fb]),
                 np.array([tip_gamma[i] for i in fb]))
        row = {i: k for k, i in enumerate(fb)}
    out = []
    for j, (px, pz) in enumerate(targets):
        n_t = px.shape[0]
        u = np.zeros(n_t)
        w = np.zeros(n_t)
        trees = {}
        bodies, wakes = [], []
        for i, sim in enumerate(sims):
            sing, model = sings[i], sim.wake_model
            if not fast[i]:
                ui, wi = induced_velocity(px, pz, sing, sim.wake, model, ordered=(i == j))
                u += ui
                w += wi
                continue
            fw = model.evaluator
            bodies.append(i)
            if i == j:                 # the own wake exactly as induced_velocity
                _wake_velocity(fw, px, pz, trees, True, u, w)
            elif fw.n_nodes and not fw._direct():
                wakes.append(fw)
            else:
                _wake_velocity(fw, px, pz, trees, False, u, w)
        if bodies and n_t:
            near, n_near = cross_body_velocity(
                px, pz, np.array([row[i] for i in bodies], dtype=np.int64), *stack, u, w)
            for k, i in enumerate(bodies):
                if n_near[k]:     # targets near a body: its exact panel sums
                    idx = near[k, :n_near[k]]
                    s = sings[i]
                    un = np.zeros(idx.shape[0])
                    wn = np.zeros(idx.shape[0])
                    body_induced_velocity(px[idx], pz[idx], s.body_x, s.body_z, s.sigma, s.mu,
                                          s.mu_te, sims[i].wake_model.delta,
                                          SOURCE_NEAR_FACTOR, un, wn)
                    u[idx] += un
                    w[idx] += wn
        # one compiled call per group of wakes sharing the expansion order and target leaves
        groups = {}
        for fw in wakes:
            groups.setdefault((fw.order, fw.target_leaf_size, fw.parallel_min), []).append(fw)
        for fws in groups.values():
            _cross_wakes(src, fws, px, pz, trees, u, w)
        out.append((u, w))
    return out


def _compiled_ok(evs, trees_fw, targets):
    """Whether :func:`cross_terms` computes what the per-set loop would: every non-empty wake
    has a source tree (the direct ones are added in body order by the loop), the trees share
    the expansion order and target leaves, and every target set is evaluated serially."""
    if not trees_fw or any(fw.n_nodes and fw._direct() for fw in evs):
        return False
    fw0 = trees_fw[0]
    if any((fw.order, fw.target_leaf_size, fw.parallel_min)
           != (fw0.order, fw0.target_leaf_size, fw0.parallel_min) for fw in trees_fw):
        return False
    return get_num_threads() == 1 or all(px.shape[0] < fw0.parallel_min for px, _ in targets)


def _combined_compiled(sims, targets):
    """:func:`_school_rollup_combined` in two compiled calls (:func:`body_multipoles`,
    :func:`cross_terms`: the same operations in the same order), or None where they do not
    apply (:func:`_compiled_ok`)."""
    if not all(type(sim.wake_model) is FastWakeModel for sim in sims):
        return None
    evs = [sim.wake_model.evaluator for sim in sims]
    trees_fw = [fw for fw in evs if fw.n_nodes and not fw._direct()]
    if not _compiled_ok(evs, trees_fw, targets):
        return None
    M = len(sims)
    sings = [sim.last.singularities() for sim in sims]
    src = _SourceTrees(trees_fw)
    t_off = _offsets([px.shape[0] for px, _ in targets])
    u = np.zeros(int(t_off[-1]))
    w = np.zeros(int(t_off[-1]))
    cat = np.concatenate
    bx, bz = cat([s.body_x for s in sings]), cat([s.body_z for s in sings])
    n_off = _offsets([s.body_x.shape[0] for s in sings])
    sigma, mu = cat([s.sigma for s in sings]), cat([s.mu for s in sings])
    s_off = _offsets([s.mu.shape[0] for s in sings])
    mu_te = np.array([s.mu_te for s in sings])
    zc, r_body, mom_s, mom_g, mom_c = body_multipoles(bx, bz, n_off, sigma, mu, s_off, mu_te,
                                                      FAR_ORDER, KC)
    tip_gamma = np.array([sim.wake.tip_circulation(s.mu_te) for sim, s in zip(sims, sings)])
    wake_of = np.array([src.index.get(id(fw), -1) for fw in evs], dtype=np.int64)
    fw0 = trees_fw[0]
    cross_terms(cat([px for px, _ in targets]), cat([pz for _, pz in targets]), t_off,
                np.arange(M, dtype=np.int64), zc, 3.0 * r_body, mom_s, mom_g, mom_c,
                np.array([sim.wake_model.delta for sim in sims]),
                np.array([s.tip_x for s in sings]), np.array([s.tip_z for s in sings]),
                tip_gamma, bx, bz, n_off, sigma, mu, s_off, mu_te, SOURCE_NEAR_FACTOR, wake_of,
                fw0.target_leaf_size, src.wx, src.wz, src.gamma, src.node_off, src.n_nodes,
                src.leaf, src.lvl_off, src.offsets, src.blk_off, src.cen, src.rad, src.mom,
                src.theta, src.cutoff, src.delta, fw0.order, fw0._binom, u, w)
    return [(u[t_off[j]:t_off[j + 1]], w[t_off[j]:t_off[j + 1]]) for j in range(M)]


def school_rollup(sims, targets, combine=None):
    """Velocity of every target set induced by every body, TE panel and wake.

    Parameters
    ----------
    sims : list of Simulation with ``last`` (this step's solution) and the wake models updated.
    targets : list of (px, pz) per body: its active wake nodes and TE-panel tip (chain order).

    Returns
    -------
    list of (u, w) per target set: the sum over bodies i of induced_velocity at the set, with
    ``ordered=True`` for the body's own wake, in body order (bit for bit); with ``combine``
    (default: three or more bodies) the other bodies' terms combined per target set, equal to
    that sum to round-off (module docstring).
    """
    if combine is None:
        combine = len(sims) >= 3
    if combine:
        return _school_rollup_combined(sims, targets)
    far = [None] * len(sims)
    out = []
    for j, (px, pz) in enumerate(targets):
        u = np.zeros(px.shape[0])
        w = np.zeros(px.shape[0])
        trees = {}
        for i, sim in enumerate(sims):
            sing = sim.last.singularities()
            model = sim.wake_model
            if type(model) is not FastWakeModel:
                ui, wi = induced_velocity(px, pz, sing, sim.wake, model, ordered=(i == j))
            else:
                # induced_velocity(ordered=(i == j)), its steps in its order
                if far[i] is None:
                    far[i] = BodyFarField(sing.body_x, sing.body_z, sing.sigma, sing.mu,
                                          sing.mu_te)
                ui = np.zeros(px.shape[0])
                wi = np.zeros(px.shape[0])
                far[i].add_velocity(px, pz, sing.body_x, sing.body_z, sing.sigma, sing.mu,
                                    sing.mu_te, model.delta, SOURCE_NEAR_FACTOR, ui, wi)
                tip_gamma = np.array([sim.wake.tip_circulation(sing.mu_te)])
                blob_velocity(px, pz, np.array([sing.tip_x]), np.array([sing.tip_z]),
                              tip_gamma, 1, model.delta, ui, wi)
                _wake_velocity(model.evaluator, px, pz, trees, i == j, ui, wi)
            u += ui
            w += wi
        out.append((u, w))
    return out
