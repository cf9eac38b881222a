"""Fast wake evaluation (panelsim.flow.fastwake) against the direct sums of panelsim.kernels
(docs/method.md §4.6).

Accuracy: relative rms error of wake velocities <= 1e-3 and of body potentials <= 1e-4, on random
clustered point sets and on a realistic (reverse Karman street, rolled-up) wake; frozen-prefix
caching gives bit-identical results to a full rebuild; results do not depend on n_frozen.
"""
import numpy as np
import pytest

from panelsim.flow.fastwake import FastWake
from panelsim.kernels import blob_velocity, chain_node_circulation, chain_potential
from synthetic_wake import synthetic_wake

CHORD = 0.07
DELTA = 0.06 * CHORD
# the class defaults, and the settings the solver passes by default (Numerics.tree_*)
SETTINGS = [dict(), dict(theta=0.5, order=16)]


def rel_rms(a, b):
    return float(np.sqrt(np.mean((a - b) ** 2) / np.mean(b ** 2)))


def vel_err(u, w, ud, wd):
    return float(np.sqrt(np.mean((u - ud) ** 2 + (w - wd) ** 2) / np.mean(ud ** 2 + wd ** 2)))


def foil_targets(n=150, chord=CHORD, x_te=0.0):
    """Collocation-like points on a 10 %-thick teardrop-ish foil with its TE at (x_te, 0)."""
    s = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False) + np.pi / n
    xl = 0.5 * (1.0 - np.cos(s))                  # 0 at the TE ... 1 at the LE ... 0
    half = 0.05 * chord * np.sqrt(np.clip(xl, 0, 1)) * (1.0 - 0.4 * xl) * 1.5
    x = x_te - xl * chord
    z = np.sign(np.sin(s)) * 0.85 * half
    return x, z


def direct_velocity(px, pz, wx, wz, gamma, n):
    u = np.zeros(px.shape[0])
    w = np.zeros(px.shape[0])
    blob_velocity(px, pz, wx, wz, gamma, n, DELTA, u, w)
    return u, w


def clustered_chain(n, seed):
    """Random Gaussian clusters (core 1..30 delta) visited cluster by cluster as a chain."""
    rng = np.random.default_rng(seed)
    n_cl = 12
    centres = rng.uniform(-40 * DELTA, 40 * DELTA, (n_cl, 2))
    sizes = DELTA * rng.uniform(1.0, 30.0, n_cl)
    lab = np.sort(rng.integers(0, n_cl, n))
    wx = centres[lab, 0] + sizes[lab] * rng.normal(size=n)
    wz = centres[lab, 1] + sizes[lab] * rng.normal(size=n)
    mu = rng.normal(0.0, 0.01, n)
    gamma = chain_node_circulation(mu, n - 1, np.empty(n))
    return wx, wz, mu, gamma


@pytest.mark.parametrize("kw", SETTINGS)
def test_random_clustered_points(kw):
    n = 4000
    wx, wz, mu, gamma = clustered_chain(n, seed=1)
    fw = FastWake(DELTA, **kw)
    fw.update(wx, wz, mu, gamma, n, 0)
    u = np.zeros(n)
    w = np.zeros(n)
    fw.velocity(wx, wz, u, w)
    ud, wd = direct_velocity(wx, wz, wx, wz, gamma, n)
    assert vel_err(u, w, ud, wd) <= 1e-3
    # potential at random points in and around the clusters and at a foil-shaped curve
    rng = np.random.default_rng(2)
    fx, fz = foil_targets(150, chord=20 * DELTA, x_te=-45 * DELTA)
    px = np.concatenate([rng.uniform(-50 * DELTA, 50 * DELTA, 300), fx])
    pz = np.concatenate([rng.uniform(-50 * DELTA, 50 * DELTA, 300), fz])
    phi = fw.potential(px, pz)
    assert rel_rms(phi, chain_potential(px, pz, wx, wz, mu, n - 1)) <= 1e-4


@pytest.fixture(scope="module")
def realistic():
    n = 12000
    wx, wz, mu, gamma = synthetic_wake(n, chord=CHORD)
    bx, bz = foil_targets()
    return n, wx, wz, mu, gamma, bx, bz


@pytest.mark.parametrize("kw", SETTINGS)
def test_realistic_wake(realistic, kw):
    n, wx, wz, mu, gamma, bx, bz = realistic
    nf = 8000
    fw = FastWake(DELTA, **kw)
    fw.update(wx, wz, mu, gamma, n, nf)
    # (a) velocity at the active nodes (chain order) plus a TE-panel-tip-like point
    px = np.concatenate([wx[nf:], [-0.002 * CHORD]])
    pz = np.concatenate([wz[nf:], [0.0]])
    u = np.zeros(px.shape[0])
    w = np.zeros(px.shape[0])
    fw.velocity(px, pz, u, w, ordered=True)
    ud, wd = direct_velocity(px, pz, wx, wz, gamma, n)
    err_v = vel_err(u, w, ud, wd)
    assert err_v <= 1e-3
    # the Morton-ordered target tree gives the same accuracy
    u2 = np.zeros(px.shape[0])
    w2 = np.zeros(px.shape[0])
    fw.velocity(px, pz, u2, w2)
    assert vel_err(u2, w2, ud, wd) <= 1e-3
    # velocity at the body targets too
    # velocity at the body targets: smaller there, so the larger body cutoff
    ub = np.zeros(bx.shape[0])
    wb = np.zeros(bx.shape[0])
    fw.velocity(bx, bz, ub, wb, cutoff=fw.body_cutoff)
    assert vel_err(ub, wb, *direct_velocity(bx, bz, wx, wz, gamma, n)) <= 3e-4
    # (b) potential at body collocation points: panels 0..n-2
    phi = fw.potential(bx, bz)
    assert rel_rms(phi, chain_potential(bx, bz, wx, wz, mu, n - 1)) <= 1e-4


def test_velocity_adds_into_outputs(realistic):
    n, wx, wz, mu, gamma, bx, bz = realistic
    fw = FastWake(DELTA)
    fw.update(wx, wz, mu, gamma, n, 0)
    u = np.zeros(bx.shape[0])
    w = np.zeros(bx.shape[0])
    fw.velocity(bx, bz, u, w)
    u1 = np.full(bx.shape[0], 1.0)
    w1 = np.full(bx.shape[0], -2.0)
    fw.velocity(bx, bz, u1, w1)
    np.testing.assert_allclose(u1 - 1.0, u, rtol=0, atol=1e-15)
    np.testing.assert_allclose(w1 + 2.0, w, rtol=0, atol=1e-15)


def _evaluate(fw, wx, wz, n, nf, bx, bz):
    px, pz = wx[nf:n].copy(), wz[nf:n].copy()
    u = np.zeros(px.shape[0])
    w = np.zeros(px.shape[0])
    fw.velocity(px, pz, u, w, ordered=True)
    ub = np.zeros(bx.shape[0])
    wb = np.zeros(bx.shape[0])
    fw.velocity(bx, bz, ub, wb)
    return u, w, ub, wb, fw.potential(bx, bz)


def test_frozen_cache_identical_to_full_rebuild():
    """A growing, moving wake: cached updates == a fresh tree every step, bit for bit."""
    n_max = 1400
    wx0, wz0, mu, gamma = synthetic_wake(n_max, chord=CHORD)
    bx, bz = foil_targets()
    wx = wx0.copy()
    wz = wz0.copy()
    cached = FastWake(DELTA, leaf_size=16)
    n, nf = 900, 0
    refreshed = []
    for step in range(60):
        # active nodes move (in place, like the solver's Euler step); frozen ones never again
        j = np.arange(nf, n)
        wx[nf:n] += 1e-5 * np.sin(0.3 * step + 0.01 * j)
        wz[nf:n] += 1e-5 * np.cos(0.2 * step + 0.02 * j)
        # the solver's mu/gamma: the newest node's gamma changes with the TE panel strength
        g = gamma.copy()
        g[n - 1] += 1e-3 * np.sin(step)
        cached.update(wx, wz, mu, g, n, nf)
        refreshed.append(cached.last_refreshed)
        fresh = FastWake(DELTA, leaf_size=16)
        fresh.update(wx, wz, mu, g, n, nf)
        for a, b in zip(_evaluate(cached, wx, wz, n, nf, bx, bz),
                        _evaluate(fresh, wx, wz, n, nf, bx, bz)):
            assert np.array_equal(a, b)
        nf_last = nf
        n += 8                                   # crosses the initial capacity (1024)
        nf = min(n - 200, nf + 25 + step % 5)    # the frozen prefix only grows
    # the refresh work follows the active part, not the whole wake: per level, the blocks
    # from the first not wholly frozen one to the last one
    n, nf = n - 8, nf_last
    bound = sum((n - 1) // (16 << l) - (nf - 1) // (16 << l) + 2 for l in range(8))
    assert refreshed[0] > 100
    assert refreshed[-1] <= bound < 0.5 * refreshed[0]


def test_results_independent_of_n_frozen(realistic):
    n, wx, wz, mu, gamma, bx, bz = realistic
    px = wx[6000:n].copy()
    pz = wz[6000:n].copy()
    ref = None
    for nf in (0, 3000, 6000, 6001, n - 1):
        fw = FastWake(DELTA)
        fw.update(wx, wz, mu, gamma, n, nf)
        u = np.zeros(px.shape[0])
        w = np.zeros(px.shape[0])
        fw.velocity(px, pz, u, w, ordered=True)
        out = (u, w, fw.potential(bx, bz))
        if ref is None:
            ref = out
        for a, b in zip(out, ref):
            assert np.array_equal(a, b)


def test_direct_method_and_tiny_wakes(realistic):
    """method="direct" is the kernels.py sum; a tree with an infinite cutoff sums exactly."""
    n, wx, wz, mu, gamma, bx, bz = realistic
    for m in (0, 1, 2, 5, 200):
        for method, kw, tol in (("direct", {}, 0.0),
                                ("tree", dict(near_cutoff=1e9, potential_cutoff=1e9), 1e-12),
                                ("tree", {}, 1e-5)):
            fw = FastWake(DELTA, method=method, n_direct=0, **kw)
            fw.update(wx, wz, mu, gamma, m, 0)
            u = np.zeros(bx.shape[0])
            w = np.zeros(bx.shape[0])
            fw.velocity(bx, bz, u, w)
            phi = fw.potential(bx, bz)
            ud, wd = direct_velocity(bx, bz, wx, wz, gamma, m)
            phid = chain_potential(bx, bz, wx, wz, mu, max(m - 1, 0))
            if tol == 0.0 or m == 0:
                assert np.array_equal(u, ud) and np.array_equal(w, wd)
                assert np.array_equal(phi, phid)
                continue
            np.testing.assert_allclose(u, ud, rtol=0, atol=tol * np.abs(ud).max())
            np.testing.assert_allclose(w, wd, rtol=0, atol=tol * np.abs(wd).max())
            if m >= 2:
                np.testing.assert_allclose(phi, phid, rtol=0, atol=tol * np.abs(phid).max())
            else:
                assert np.array_equal(phi, phid)


def test_update_from_wake_state_object(realistic):
    n, wx, wz, mu, gamma, bx, bz = realistic

    class Wake:
        pass

    wk = Wake()
    wk.x, wk.z, wk.mu, wk.gamma, wk.n, wk.n_frozen = wx, wz, mu, gamma, 3000, 1000
    a = FastWake(DELTA)
    a.update(wk)
    b = FastWake(DELTA)
    b.update(wx, wz, mu, gamma, 3000, 1000)
    assert np.array_equal(a.potential(bx, bz), b.potential(bx, bz))


def test_bad_parameters():
    with pytest.raises(ValueError):
        FastWake(DELTA, theta=1.2)
    with pytest.raises(ValueError):
        FastWake(DELTA, order=1)
    with pytest.raises(ValueError):
        FastWake(DELTA, method="fmm")
    with pytest.raises(ValueError):
        FastWake(0.0)


def test_body_far_field_matches_kernel():
    """body_induced_velocity_fast == kernels.body_induced_velocity (multipole beyond 1.5 c)."""
    from panelsim.flow.fastwake import body_induced_velocity_fast
    from panelsim.kernels import body_induced_velocity

    N = 150
    th = np.linspace(0.0, 2.0 * np.pi, N + 1)
    body_x = -0.5 * CHORD * (1.0 + np.cos(th))
    body_z = -0.05 * CHORD * np.sin(th)
    body_x[-1], body_z[-1] = body_x[0], body_z[0]
    rng = np.random.default_rng(3)
    sigma = rng.normal(0.0, 0.01, N)
    mu = np.cumsum(rng.normal(0.0, 1e-3, N))
    mu_te = 2e-3
    wx, wz, _, _ = synthetic_wake(3000, chord=CHORD)
    px = np.concatenate([wx, rng.uniform(-3 * CHORD, 2 * CHORD, 500)])
    pz = np.concatenate([wz, rng.uniform(-CHORD, CHORD, 500)])
    ud = np.zeros(px.shape[0])
    wd = np.zeros(px.shape[0])
    body_induced_velocity(px, pz, body_x, body_z, sigma, mu, mu_te, DELTA, 4.0, ud, wd)
    uf = np.full(px.shape[0], 0.5)
    wf = np.full(px.shape[0], 0.5)
    body_induced_velocity_fast(px, pz, body_x, body_z, sigma, mu, mu_te, DELTA, 4.0, uf, wf)
    assert vel_err(uf - 0.5, wf - 0.5, ud, wd) <= 1e-5
    far = np.hypot(px + 0.5 * CHORD, pz) > 1.6 * CHORD
    assert far.sum() > 2000 and (~far).sum() > 100
