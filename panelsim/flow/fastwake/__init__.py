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
    fw.velocity(px, pz, u, w, ordered=True)  # active nodes (+ TE tip), chain order; ADDs

plus :func:`body_induced_velocity_fast`, a drop-in for ``kernels.body_induced_velocity`` (body
sources and doublets at the active nodes) with a multipole far field.

Accuracy with the defaults (tests/unit/test_fastwake.py, benchmarks/bench_fastwake.py): relative
rms error ~2-4e-4 for wake-node velocities (the blob/point-vortex difference beyond the cutoff
dominates; near_cutoff=20 gives ~1e-4), ~1e-4 for velocities at body points with body_cutoff,
~2e-5 for body potentials (theta=0.5, order=16: ~3e-8). Cost: ~0.25 us per active node and
evaluation on one core, independent of the frozen wake's length.

All lengths in metres, circulations and doublet strengths in m^2/s, velocities in m/s,
potentials in m^2/s. Method notes: docs/method.md §4.6 (fast wake evaluator) and §4.7
(far-wake freezing).

Modules
-------
* :mod:`.tree` -- the implicit source tree over the chain (P2M, M2M), the target tree, and the
  expansion translations (M2L, L2L);
* :mod:`.wake_evaluator` -- the dual-tree traversal and :class:`FastWake`, the wake evaluator;
* :mod:`.body_far_field` -- the body's multipole for far targets,
  :func:`body_induced_velocity_fast`.
"""
from .body_far_field import KC, body_far_velocity, body_induced_velocity_fast, body_multipole
from .tree import (binomial_table, block_layout, build_target_tree, morton_order,
                   refresh_source_tree, root_level, target_subroots)
from .wake_evaluator import FastWake, tree_evaluate, tree_evaluate_serial

__all__ = ["FastWake", "KC", "binomial_table", "block_layout", "body_far_velocity",
           "body_induced_velocity_fast", "body_multipole", "build_target_tree", "morton_order",
           "refresh_source_tree", "root_level", "target_subroots", "tree_evaluate",
           "tree_evaluate_serial"]
