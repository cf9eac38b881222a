"""Merging of densely shed wake nodes (slow swimmers shed at spacing U dt << delta).

The wake is a chain of constant-strength doublet panels (panelsim.flow.wake): panel k joins node k+1
to node k with strength mu[k], and node j carries gamma_j = mu[j-1] - mu[j]. A run of consecutive
nodes g0..g1 is replaced by one node M:

* the panels between them vanish; the panel on the older side (node g0 -> node g0-1) keeps
  mu[g0-1] and the panel on the newer side (node g1+1 -> M) keeps mu[g1], so M carries
  gamma_M = mu[g0-1] - mu[g1] = sum gamma_g0..g1 (circulation, hence Kelvin, exact), and the
  chain potential stays the potential of the same chain with fewer nodes (no dangling panel);
* M sits at the circulation-weighted centroid sum(gamma z) / sum(gamma), which keeps the first
  moment of circulation; runs are therefore limited to nodes of one sign of gamma (the centroid
  of a mixed-sign run can lie far outside it), and to an extent below ``spacing``.

The change of the far field is then of second order, (extent / r)^2, and the Krasny core delta
smooths the near field over delta >> extent (docs/method.md §4.4). Only active (not frozen) nodes
behind a kept near-trailing-edge segment are merged, so the frozen prefix that the fast evaluator
caches (panelsim.flow.fastwake) never changes.
"""
from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def merge_runs(x, z, mu, gamma, first, last, n, spacing):
    """Merge same-sign runs of nodes in [first, last) of extent < spacing; compact the arrays.

    Parameters
    ----------
    x, z, mu, gamma : (capacity,) float64, the wake arrays (modified in place), m, m^2/s.
    first, last : int, node range that may be merged (first >= n_frozen, last <= n).
    n : int, number of nodes.
    spacing : float, largest distance of a run's nodes from its first node, m.

    Returns
    -------
    int, the new number of nodes.
    """
    s2 = spacing * spacing
    out = first
    i = first
    while i < last:
        g0 = i
        sx = gamma[i] * x[i]
        sz = gamma[i] * z[i]
        sg = gamma[i]
        j = i + 1
        while (j < last and gamma[j] * gamma[g0] > 0.0
               and (x[j] - x[g0]) ** 2 + (z[j] - z[g0]) ** 2 < s2):
            sx += gamma[j] * x[j]
            sz += gamma[j] * z[j]
            sg += gamma[j]
            j += 1
        g1 = j - 1
        if g1 > g0:
            x[out] = sx / sg
            z[out] = sz / sg
        else:
            x[out] = x[g0]
            z[out] = z[g0]
        mu[out] = mu[g1]
        gamma[out] = sg
        out += 1
        i = j
    for k in range(last, n):   # the kept newest nodes move down
        x[out] = x[k]
        z[out] = z[k]
        mu[out] = mu[k]
        gamma[out] = gamma[k]
        out += 1
    return out


class WakeMerger:
    """Every ``every`` steps, merge dense runs of active nodes farther than ``keep`` from the TE.

    Parameters
    ----------
    spacing : float
        Run extent limit, m (e.g. 0.25 delta).
    keep : float
        Nodes within this distance of the trailing edge are never merged, m.
    every : int
        Steps between merges (the fast evaluator rebuilds its tree when the node count drops).
    """

    def __init__(self, spacing, keep, every=50):
        self.spacing = float(spacing)
        self.keep = float(keep)
        self.every = int(every)
        self.calls = 0
        self.removed = 0

    def __call__(self, wake, te_x, te_z):
        self.calls += 1
        if self.calls % self.every or wake.n < 3:
            return 0
        n, a = wake.n, wake.n_frozen
        d2 = self.keep * self.keep
        last = n
        while last > a and (wake.x[last - 1] - te_x) ** 2 + (wake.z[last - 1] - te_z) ** 2 < d2:
            last -= 1
        if last - a < 2:
            return 0
        new_n = merge_runs(wake.x, wake.z, wake.mu, wake.gamma, a, last, n, self.spacing)
        removed = n - new_n
        wake.n = new_n
        self.removed += removed
        return removed


class NoMerge:
    """Merging off (merge_spacing = 0, the plain path): the wake is left as shed."""

    removed = 0

    def __call__(self, wake, te_x, te_z):
        return 0


#: nodes nearer the trailing edge than this many chords are never merged, and merging runs
#: every this many steps (measured with benchmarks/bench_dense_wake.py, docs/method.md §4.6)
KEEP_CHORDS = 1.0
EVERY_STEPS = 50


def wake_merger(numerics, chord):
    """The merger ``numerics.merge_spacing`` (in delta; 0: :class:`NoMerge`) asks for."""
    if numerics.merge_spacing <= 0.0:
        return NoMerge()
    return WakeMerger(numerics.merge_spacing * numerics.delta * chord, KEEP_CHORDS * chord,
                      every=EVERY_STEPS)


def total_first_moment(wake):
    """sum gamma (x, z) over the free nodes, m^3/s (conserved by merging)."""
    g = wake.gamma[: wake.n]
    return float(np.dot(g, wake.x[: wake.n])), float(np.dot(g, wake.z[: wake.n]))
