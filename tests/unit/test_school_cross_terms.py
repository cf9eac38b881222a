"""The rollup's cross terms of a school of three or more bodies (panelsim.school_rollup with
``combine``, docs/method.md §7) against the per-pair evaluations and direct sums.

school_rollup.cross_wake_velocity runs fastwake's traversal for several source trees into one
set of local expansions: with one source it is tree_evaluate_serial (to round-off: its exact
leaf pairs share one division between two targets), with several it equals the sum of separate
evaluations to round-off. school_cross.cross_terms does a whole step's combined rollup in one
call: the per-target-set loop's numbers.
school_rollup.cross_body_velocity sums body_far_velocity's series for several bodies with the
terms vectorised over targets: equal to it to round-off, and it hands back the targets inside a
body's far-field radius.
"""
import numpy as np

from panelsim.fastwake import FastWake
from panelsim.fastwake.body_far_field import BodyFarField, _split_far
from panelsim.kernels import blob_velocity, chain_node_circulation
from panelsim.school_rollup import TargetTree, _cross_wakes, _SourceTrees, cross_body_velocity
from synthetic_wake import synthetic_wake

CHORD = 0.07
DELTA = 0.06 * CHORD


def _wakes():
    """Three realistic wakes 2 c apart side by side (the benchmark's school), 700-900 nodes."""
    out = []
    for k, n in enumerate((700, 900, 800)):
        wx, wz, mu, _ = synthetic_wake(n, chord=CHORD, seed=k)
        gamma = chain_node_circulation(mu, n - 1, np.empty(n))
        out.append((wx, wz + 2.0 * CHORD * k, mu, gamma))
    return out


def _evaluators(wakes):
    fws = []
    for wx, wz, mu, gamma in wakes:
        fw = FastWake(DELTA)
        fw.update(wx, wz, mu, gamma, wx.shape[0], 0)
        fws.append(fw)
    return fws


def _per_pair(fws, px, pz):
    u = np.zeros(px.shape[0])
    w = np.zeros(px.shape[0])
    for fw in fws:
        fw.velocity(px, pz, u, w)
    return u, w


def test_one_source_is_tree_evaluate_serial():
    """One other wake: the same traversal and downward pass as FastWake.velocity, so the same
    numbers to round-off: 1e-14 of the largest velocity (the exact leaf pairs share a division
    between two targets, ~1 ulp per pair, and a fresh compile of the fastmath kernels inlined
    here can round differently from the cached one; a different expansion or near-field
    decision would differ by ~1e-4)."""
    wakes = _wakes()
    fws = _evaluators(wakes)
    px, pz = wakes[0][0], wakes[0][1]
    for k in (1, 2):
        ref = _per_pair([fws[k]], px, pz)
        u = np.zeros(px.shape[0])
        w = np.zeros(px.shape[0])
        _cross_wakes(_SourceTrees(fws), [fws[k]], px, pz, {}, u, w)
        scale = np.abs(np.r_[ref[0], ref[1]]).max()
        assert np.abs(u - ref[0]).max() < 1e-14 * scale
        assert np.abs(w - ref[1]).max() < 1e-14 * scale


def test_several_sources_are_the_sum_of_separate_evaluations():
    """Two wakes at a third's nodes: the sum of the two evaluations to 1e-13 of the largest
    velocity (only the order of additions differs; every term is bounded by that velocity's
    scale times ~10 and there are ~1e3 of them, so round-off is ~1e-14), and the direct sum
    to the fast wake's accuracy at another wake's nodes: relative rms < 3e-3 (measured 1.5e-3:
    the other wakes' velocity there is small and smooth, so the blob/point-vortex difference
    beyond the near cutoff weighs more than at a wake's own nodes, ~2e-4)."""
    wakes = _wakes()
    fws = _evaluators(wakes)
    px, pz = wakes[0][0], wakes[0][1]
    ref = _per_pair(fws[1:], px, pz)
    trees = {}
    u = np.zeros(px.shape[0])
    w = np.zeros(px.shape[0])
    _cross_wakes(_SourceTrees(fws), fws[1:], px, pz, trees, u, w)
    assert list(trees) == [(32, 2048, False)]      # one Morton tree for all the other wakes
    assert isinstance(trees[(32, 2048, False)], TargetTree)
    scale = np.abs(np.r_[ref[0], ref[1]]).max()
    assert np.abs(u - ref[0]).max() < 1e-13 * scale
    assert np.abs(w - ref[1]).max() < 1e-13 * scale
    ud = np.zeros(px.shape[0])
    wd = np.zeros(px.shape[0])
    for wx, wz, _, gamma in wakes[1:]:
        blob_velocity(px, pz, wx, wz, gamma, wx.shape[0], DELTA, ud, wd)
    err = np.sqrt(np.mean((u - ud) ** 2 + (w - wd) ** 2) / np.mean(ud ** 2 + wd ** 2))
    assert err < 3e-3


def _bodies():
    """Three foils (150 panels) with random strengths, 2 c apart in z, one rotated."""
    rng = np.random.default_rng(5)
    N = 150
    th = np.linspace(0.0, 2.0 * np.pi, N + 1)
    out = []
    for k, angle in enumerate((0.0, 0.3, -0.2)):
        x = -0.5 * CHORD * (1.0 + np.cos(th))
        z = -0.05 * CHORD * np.sin(th)
        c, s = np.cos(angle), np.sin(angle)
        bx, bz = c * x - s * z, s * x + c * z + 2.0 * CHORD * k
        bx[-1], bz[-1] = bx[0], bz[0]
        out.append((bx, bz, rng.normal(0.0, 0.01, N), np.cumsum(rng.normal(0.0, 1e-3, N)),
                    2e-3 * (k + 1)))
    return out


def test_cross_body_velocity_is_body_far_velocity():
    """Far targets: the bodies' multipole series and tip vortices as BodyFarField.add_velocity's
    far part plus kernels.blob_velocity, to 1e-13 of the largest velocity (the same series
    evaluated in another order); near targets are handed back, exactly those of _split_far."""
    bodies = _bodies()
    fars = [BodyFarField(*b) for b in bodies]
    rng = np.random.default_rng(2)
    px = rng.uniform(-3.0 * CHORD, 2.0 * CHORD, 2000)
    pz = rng.uniform(-1.0 * CHORD, 5.0 * CHORD, 2000)
    tips = [(0.1 * CHORD, 2.0 * CHORD * k + 0.01 * CHORD, 1e-3 * (k - 1)) for k in range(3)]
    sel = np.array([2, 0], dtype=np.int64)
    u = np.zeros(px.shape[0])
    w = np.zeros(px.shape[0])
    near, n_near = cross_body_velocity(
        px, pz, sel, np.array([f.zc for f in fars]), np.array([3.0 * f.r_body for f in fars]),
        np.stack([f.mom_s for f in fars]), np.stack([f.mom_g for f in fars]),
        np.stack([f.mom_c for f in fars]), np.full(3, DELTA), np.array([t[0] for t in tips]),
        np.array([t[1] for t in tips]), np.array([t[2] for t in tips]), u, w)
    ur = np.zeros(px.shape[0])
    wr = np.zeros(px.shape[0])
    for k, b in enumerate(sel):
        f = fars[b]
        far_idx, near_idx = _split_far(px, pz, f.zc, 3.0 * f.r_body)
        np.testing.assert_array_equal(near[k, :n_near[k]], near_idx)
        assert near_idx.shape[0] > 50 and far_idx.shape[0] > 500
        # the far part alone: add_velocity with no near targets (they are checked above)
        sub_u = np.zeros(far_idx.shape[0])
        sub_w = np.zeros(far_idx.shape[0])
        f.add_velocity(px[far_idx], pz[far_idx], *bodies[b][:5], DELTA, 4.0, sub_u, sub_w)
        ur[far_idx] += sub_u
        wr[far_idx] += sub_w
        blob_velocity(px, pz, np.array([tips[b][0]]), np.array([tips[b][1]]),
                      np.array([tips[b][2]]), 1, DELTA, ur, wr)
    scale = np.abs(np.r_[ur, wr]).max()
    assert np.abs(u - ur).max() < 1e-13 * scale
    assert np.abs(w - wr).max() < 1e-13 * scale


def test_paired_leaf_sum_is_the_exact_leaf_sum():
    """The other wakes' exact leaf pairs two targets at a time with one division for both
    (school_cross._p2p_velocity_paired) against fastwake's _p2p_velocity, odd and even target
    counts: 1e-14 of the largest velocity (the shared division adds ~1 ulp per pair; 32
    sources per leaf, so the sums move by ~1e-15 of their terms' scale)."""
    from panelsim.fastwake.wake_evaluator import _p2p_velocity
    from panelsim.school_cross import _p2p_velocity_paired

    wx, wz, mu, _ = synthetic_wake(64, chord=CHORD, seed=3)
    gamma = chain_node_circulation(mu, 63, np.empty(64))
    rng = np.random.default_rng(4)
    px = wx.min() + rng.random(45) * np.ptp(wx)
    pz = wz.min() + rng.random(45) * np.ptp(wz)
    for i0, i1 in ((0, 32), (3, 22), (0, 45)):
        out = np.zeros((2, 2, 45))
        _p2p_velocity(px, pz, i0, i1, wx, wz, gamma, 10, 42, DELTA ** 2, out[0, 0], out[0, 1])
        _p2p_velocity_paired(px, pz, i0, i1, wx, wz, gamma, 10, 42, DELTA ** 2, out[1, 0],
                             out[1, 1])
        assert np.abs(out[1] - out[0]).max() < 1e-14 * np.abs(out[0]).max()
        assert np.all(out[1][:, :i0] == 0.0) and np.all(out[1][:, i1:] == 0.0)


def _school(M, steps=90):
    """M towed foils side by side 2 c apart after ``steps`` steps (N = 40, fast wake: trees)."""
    from panelsim import PrescribedCase
    from panelsim.case_gait import case_gait, case_section
    from panelsim.multibody import BodyState, SchoolSimulation
    from panelsim.simulation import Simulation

    case = PrescribedCase(A_star=0.5, k=1.0, N=40, N_step=40, wake_method="fast")
    gait = case_gait(case)
    dt = gait.T_burst / case.N_step
    sims = [Simulation(case_section(case), case.numerics(), case.rho, dt) for _ in range(M)]
    school = SchoolSimulation(sims)
    for n in range(steps):
        mo = gait.motion(n * dt)
        school.solve([BodyState(-case.U * n * dt, 2.0 * case.chord * k, case.U, mo)
                      for k in range(M)])
        school.advance_wakes()
    for s in sims:
        s.wake_model.update(s.wake)
    targets = [(np.append(s.wake.x[s.wake.n_frozen:s.wake.n], s.last.tip_x),
                np.append(s.wake.z[s.wake.n_frozen:s.wake.n], s.last.tip_z)) for s in sims]
    return sims, targets


def test_one_call_per_step_is_the_per_set_loop(monkeypatch):
    """Three bodies with trees: school_cross.body_multipoles + cross_terms (one call per step)
    give what the per-target-set loop of _school_rollup_combined gives (the same kernels in
    the same order; 1e-14 of the largest velocity, for a fresh compile's 1-ulp roundings), and
    the per-pair sum of induced_velocity to round-off (1e-13)."""
    import panelsim.school_rollup as sr

    sims, targets = _school(3)
    evs = [s.wake_model.evaluator for s in sims]
    assert all(not fw._direct() for fw in evs) and sr._compiled_ok(evs, evs, targets)
    one = sr.school_rollup(sims, targets)
    monkeypatch.setattr(sr, "_compiled_ok", lambda *a: False)
    loop = sr.school_rollup(sims, targets)
    pairs = sr.school_rollup(sims, targets, combine=False)
    for a, b, c in zip(one, loop, pairs):
        scale = np.abs(np.r_[c[0], c[1]]).max()
        for k in range(2):
            assert np.abs(a[k] - b[k]).max() < 1e-14 * scale
            assert np.abs(a[k] - c[k]).max() < 1e-13 * scale


def test_body_multipoles_are_body_far_fields():
    """Every body's centre, radius and moments in one call (school_cross.body_multipoles) as
    BodyFarField builds them one by one: 1e-15 of each array's largest value (the same
    operations; a fresh compile may round the inlined fastmath kernel by 1 ulp)."""
    from panelsim.fastwake.body_far_field import KC
    from panelsim.school_cross import FAR_ORDER, body_multipoles

    bodies = _bodies()
    off = lambda sizes: np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)  # noqa: E731
    got = body_multipoles(np.concatenate([b[0] for b in bodies]),
                          np.concatenate([b[1] for b in bodies]), off([151] * 3),
                          np.concatenate([b[2] for b in bodies]),
                          np.concatenate([b[3] for b in bodies]), off([150] * 3),
                          np.array([b[4] for b in bodies]), FAR_ORDER, KC)
    for i, b in enumerate(bodies):
        f = BodyFarField(*b)
        for x, y in zip((g[i] for g in got), (f.zc, f.r_body, f.mom_s, f.mom_g, f.mom_c)):
            assert np.abs(x - y).max() <= 1e-15 * np.abs(y).max()
