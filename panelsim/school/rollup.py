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

With three or more bodies (:func:`school_rollup` with ``combine``) the step goes through
three compiled calls instead of one evaluation per pair, when every wake is a fast wake with a
source tree (the usual case; else the per-set loop of :func:`_school_rollup_combined`):
* school_cross.body_multipoles: every body's multipole;
* school_wakes.school_wake_velocity: every wake on every wake (its own included) in one mutual
  dual-tree traversal over the wakes' chain trees. One traversal serves both directions of a
  pair, so each exact leaf pair's distances are computed once for the two wakes; its error is
  the fast wake's (the same expansions, acceptance rule and exact kernel), only the cells
  differ, so it differs from the per-pair sum at that level (~1e-4), not by round-off. The
  bodies' multipoles go into the local expansions of the wake cells they accept by the same
  rule (multipole to local, the series' Krasny correction dropped as for a wake cell), whose
  nodes are marked covered;
* school_cross.school_body_velocity: at the nodes not covered, every body's multipole series
  (vectorised over the targets beyond its far-field radius) and its exact panel sums at the
  nearer targets, and every TE-panel tip at all targets: there the per-pair numbers to
  round-off.
Two bodies keep the per-pair path bit for bit (the lone body's own-wake terms).
Lengths in m, velocities in m/s.
"""
from __future__ import annotations

import functools

import numpy as np
from numba import get_num_threads

from ..flow.fastwake import build_target_tree, morton_order, target_subroots, tree_evaluate
from ..flow.fastwake import tree_evaluate_serial
from ..flow.fastwake.tree import binomial_table
from ..flow.fastwake.body_far_field import KC, BodyFarField
from ..flow.kernels import blob_velocity, body_induced_velocity
from .cross import FAR_ORDER, body_multipoles, cross_body_velocity, school_body_velocity
from .wakes import school_wake_velocity
from ..flow.velocity import SOURCE_NEAR_FACTOR, FastWakeModel, induced_velocity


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
    school_wakes.school_wake_velocity."""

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


@functools.lru_cache(maxsize=4)
def _body_binomial(n):
    """The binomial table of the bodies' multipole-to-local translations (school_wakes)."""
    return binomial_table(n)


def _offsets(sizes):
    out = [0]
    for k in sizes:
        out.append(out[-1] + k)
    return np.array(out, dtype=np.int64)


def rollup_targets(sims):
    """Every body's rollup targets: its active wake nodes (from the first unfrozen one; none
    without rollup) and its TE-panel tip, in chain order. Returns a list of (px, pz, first)."""
    out = []
    for sim in sims:
        w, s = sim.wake, sim.last
        a = w.n_frozen if sim.numerics.rollup else w.n
        out.append((np.append(w.x[a:w.n], s.tip_x), np.append(w.z[a:w.n], s.tip_z), a))
    return out


def _school_rollup_combined(sims, targets, first):
    """:func:`school_rollup` for three or more bodies: every body's far field and tip at a
    target set in one compiled call; the wakes in one mutual traversal where it applies
    (:func:`_combined_compiled`), else each wake as induced_velocity evaluates it."""
    out = _combined_compiled(sims, targets, first)
    if out is not None:
        return out
    M = len(sims)
    sings = [sim.last.singularities() for sim in sims]
    fast = [type(sim.wake_model) is FastWakeModel for sim in sims]
    far = [BodyFarField(s.body_x, s.body_z, s.sigma, s.mu, s.mu_te) if f else None
           for s, f in zip(sings, fast)]
    tip_gamma = [sim.wake.tip_circulation(s.mu_te) for sim, s in zip(sims, sings)]
    # every fast body's multipole and tip, stacked once (cross_body_velocity selects by index)
    fb = [i for i in range(M) if fast[i]]
    if fb:
        stack = (np.array([far[i].zc for i in fb]), np.array([3.0 * far[i].r_body for i in fb]),
                 np.stack([far[i].mom_s for i in fb]), np.stack([far[i].mom_g for i in fb]),
                 np.stack([far[i].mom_c for i in fb]),
                 np.array([sims[i].wake_model.delta for i in fb]),
                 np.array([sings[i].tip_x for i in fb]), np.array([sings[i].tip_z for i in fb]),
                 np.array([tip_gamma[i] for i in fb]))
    out = []
    for j, (px, pz) in enumerate(targets):
        n_t = px.shape[0]
        u = np.zeros(n_t)
        w = np.zeros(n_t)
        trees = {}
        for i, sim in enumerate(sims):
            sing, model = sings[i], sim.wake_model
            if not fast[i]:
                ui, wi = induced_velocity(px, pz, sing, sim.wake, model, ordered=(i == j))
                u += ui
                w += wi
            else:          # the wake as induced_velocity evaluates it (one Morton tree per set)
                _wake_velocity(model.evaluator, px, pz, trees, i == j, u, w)
        if fb and n_t:
            near, n_near = cross_body_velocity(
                px, pz, np.arange(len(fb), dtype=np.int64), *stack,
                np.zeros((len(fb), 0), dtype=np.bool_), u, w)
            for k, i in enumerate(fb):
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
        out.append((u, w))
    return out


def _compiled_ok(evs, trees_fw, targets):
    """Whether the compiled path applies: every non-empty wake has a source tree (a direct one
    is summed by the per-set loop), the trees share the expansion order, and every target set
    is small enough for one thread (larger ones go to the threads, per wake)."""
    if not trees_fw or any(fw.n_nodes and fw._direct() for fw in evs):
        return False
    if any(fw.order != trees_fw[0].order for fw in trees_fw):
        return False
    return (get_num_threads() == 1
            or all(px.shape[0] < trees_fw[0].parallel_min for px, _ in targets))


def _combined_compiled(sims, targets, first):
    """:func:`_school_rollup_combined` in three compiled calls, or None where they do not apply
    (:func:`_compiled_ok`, or ``first`` not given): body_multipoles and school_body_velocity
    (the bodies, as the per-set loop, to round-off) and school_wake_velocity (every wake on
    every wake in one mutual traversal: the fast wake's accuracy, other cells)."""
    if first is None or not all(type(sim.wake_model) is FastWakeModel for sim in sims):
        return None
    evs = [sim.wake_model.evaluator for sim in sims]
    trees_fw = [fw for fw in evs if fw.n_nodes and not fw._direct()]
    if not _compiled_ok(evs, trees_fw, targets):
        return None
    M = len(sims)
    sings = [sim.last.singularities() for sim in sims]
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
    tip_x = np.array([s.tip_x for s in sings])
    tip_z = np.array([s.tip_z for s in sings])
    tip_gamma = np.array([sim.wake.tip_circulation(s.mu_te) for sim, s in zip(sims, sings)])
    # the wakes, and the bodies' far fields at the wake cells that accept them (the other
    # nodes then get the bodies' series and near sums): set j is wake j's nodes
    # first[j]..n-1, then its tip
    src = _SourceTrees(trees_fw)
    wake_of = [src.index.get(id(fw), -1) for fw in evs]
    first_src = np.zeros(len(trees_fw), dtype=np.int64)
    target_node = np.full(M, -1, dtype=np.int64)
    for j, s in enumerate(wake_of):
        if s >= 0:
            if targets[j][0].shape[0] != src.n_nodes[s] - first[j] + 1:
                raise ValueError(f"body {j}: {targets[j][0].shape[0]} targets, not its "
                                 f"{src.n_nodes[s] - first[j]} active nodes and the tip")
            first_src[s] = first[j]
            target_node[j] = src.node_off[s] + first[j]
    un = np.zeros(src.wx.shape[0])
    wn = np.zeros(src.wx.shape[0])
    tip_u = np.zeros(M)
    tip_w = np.zeros(M)
    covered = np.zeros((M, src.wx.shape[0]), dtype=np.bool_)
    p = trees_fw[0].order
    school_wake_velocity(src.wx, src.wz, src.gamma, src.node_off, src.n_nodes, first_src,
                         src.leaf, src.lvl_off, src.offsets, src.blk_off, src.cen, src.rad,
                         src.mom, src.theta, src.cutoff, src.delta, p, trees_fw[0]._binom,
                         tip_x, tip_z, zc, r_body, 1j * mom_s + mom_g,
                         np.array([fw.near_cutoff * fw.delta for fw in evs]),
                         _body_binomial(FAR_ORDER + p), covered, un, wn, tip_u, tip_w)
    school_body_velocity(cat([px for px, _ in targets]), cat([pz for _, pz in targets]), t_off,
                         np.arange(M, dtype=np.int64), zc, 3.0 * r_body, mom_s, mom_g, mom_c,
                         np.array([sim.wake_model.delta for sim in sims]), tip_x, tip_z,
                         tip_gamma, bx, bz, n_off, sigma, mu, s_off, mu_te, SOURCE_NEAR_FACTOR,
                         covered, target_node, u, w)
    out = []
    for j, s in enumerate(wake_of):
        uj, wj = u[t_off[j]:t_off[j + 1]], w[t_off[j]:t_off[j + 1]]
        if s >= 0:
            a, b = src.node_off[s] + first[j], src.node_off[s + 1]
            uj[:-1] += un[a:b]
            wj[:-1] += wn[a:b]
        uj[-1] += tip_u[j]
        wj[-1] += tip_w[j]
        out.append((uj, wj))
    return out


def school_rollup(sims, targets, combine=None, first=None):
    """Velocity of every target set induced by every body, TE panel and wake.

    Parameters
    ----------
    sims : list of Simulation with ``last`` (this step's solution) and the wake models updated.
    targets : list of (px, pz) per body: its active wake nodes and TE-panel tip (chain order,
        :func:`rollup_targets`).
    combine : default three or more bodies (module docstring).
    first : list of each body's first active node (:func:`rollup_targets`); the compiled
        combined path needs it.

    Returns
    -------
    list of (u, w) per target set: the sum over bodies i of induced_velocity at the set, with
    ``ordered=True`` for the body's own wake, in body order (bit for bit); with ``combine``
    the bodies' terms equal to that sum to round-off and the wakes' to the fast wake's
    accuracy (module docstring).
    """
    if combine is None:
        combine = len(sims) >= 3
    if combine:
        return _school_rollup_combined(sims, targets, first)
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
