"""The rollup of a school of three or more bodies (panelsim.school.rollup with ``combine``,
docs/method.md §7) against the per-pair evaluations and direct sums.

school_wakes.school_wake_velocity traverses every pair of wakes once for both directions:
without expansions it is the direct Krasny sum to round-off (every node pair exactly once, the
frozen nodes sources only, each source's own core), with the fast wake's settings it has the
fast wake's accuracy. school_cross.cross_body_velocity sums body_far_velocity's series for
several bodies with the terms vectorised over targets: equal to it to round-off, and it hands
back the targets inside a body's far-field radius. A whole step (school_rollup) agrees with the
per-pair path to the fast wake's accuracy, also its bodies' terms alone (their far fields go
into the wake cells that accept them: the fast wake's rule); with theta = 0 to round-off.
"""
import numpy as np

from panelsim.flow.fastwake import FastWake
from panelsim.flow.fastwake.body_far_field import BodyFarField, _split_far
from panelsim.kernels import blob_velocity, chain_node_circulation
from panelsim.school.rollup import _SourceTrees, cross_body_velocity, rollup_targets
from panelsim.school.wakes import _p2p_mutual, school_wake_velocity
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


def _direct(wakes, deltas, px, pz):
    """The exact Krasny-blob velocity of every wake's nodes at targets (kernels.blob_velocity)."""
    u = np.zeros(px.shape[0])
    w = np.zeros(px.shape[0])
    for (wx, wz, _, gamma), d in zip(wakes, deltas):
        blob_velocity(px, pz, wx, wz, gamma, wx.shape[0], d, u, w)
    return u, w


def _no_bodies(n):
    """school_wake_velocity's body arguments for no bodies (n wake nodes)."""
    from panelsim.school.cross import FAR_ORDER
    return (np.zeros(0, dtype=np.complex128), np.zeros(0),
            np.zeros((0, FAR_ORDER), dtype=np.complex128), np.zeros(0), np.zeros((1, 1)),
            np.zeros((0, n), dtype=np.bool_))


def _mutual(fws, first, theta=None):
    """school_wake_velocity of the evaluators' trees: (u, w) at each wake's nodes first.. and
    at two off-wake targets."""
    src = _SourceTrees(fws)
    th = src.theta if theta is None else np.full(len(fws), theta)
    u = np.zeros(src.wx.shape[0])
    w = np.zeros(src.wx.shape[0])
    tips = (np.array([0.1 * CHORD, 0.3 * CHORD]), np.array([0.02 * CHORD, 2.1 * CHORD]))
    tu = np.zeros(2)
    tw = np.zeros(2)
    school_wake_velocity(src.wx, src.wz, src.gamma, src.node_off, src.n_nodes,
                         np.array(first, dtype=np.int64), src.leaf, src.lvl_off, src.offsets,
                         src.blk_off, src.cen, src.rad, src.mom, th, src.cutoff, src.delta,
                         fws[0].order, fws[0]._binom, *tips, *_no_bodies(src.wx.shape[0]), u, w,
                         tu, tw)
    sets = [(u[a + f:b], w[a + f:b]) for a, b, f in zip(src.node_off[:-1], src.node_off[1:],
                                                          first)]
    return sets, tips, (tu, tw)


def test_mutual_traversal_without_expansions_is_the_direct_sum():
    """theta = 0 (no cell pair expanded): every node pair is summed exactly once, so each
    active node gets the direct sum over all wakes' nodes to 1e-13 of the largest velocity
    (~1e3 terms per node, each bounded by ~10x that scale). Wake 1 has a larger core (its pairs
    take the one-way kernels, each side with its own core) and 300 frozen nodes (sources, not
    targets); the two off-wake targets are exact sums."""
    wakes = _wakes()
    deltas = [DELTA, 1.3 * DELTA, DELTA]
    fws = []
    for (wx, wz, mu, gamma), d in zip(wakes, deltas):
        fw = FastWake(d)
        fw.update(wx, wz, mu, gamma, wx.shape[0], 0)
        fws.append(fw)
    first = [0, 300, 5]
    sets, tips, (tu, tw) = _mutual(fws, first, theta=0.0)
    for (wx, wz, _, _), f, (u, w) in zip(wakes, first, sets):
        ud, wd = _direct(wakes, deltas, wx[f:], wz[f:])
        scale = np.abs(np.r_[ud, wd]).max()
        assert np.abs(u - ud).max() < 1e-13 * scale
        assert np.abs(w - wd).max() < 1e-13 * scale
    ud, wd = _direct(wakes, deltas, *tips)
    assert np.abs(tu - ud).max() < 1e-13 * np.abs(ud).max()
    assert np.abs(tw - wd).max() < 1e-13 * np.abs(wd).max()


def test_mutual_traversal_has_the_fast_wake_accuracy():
    """The fast wake's settings (theta 0.6, 12 terms, near cutoff 12 delta): relative rms error
    against the direct sum at each wake's nodes below 1e-3, and within 1.5x the per-pair fast
    wake's own (FastWake.velocity of each wake, the lone body's evaluation) at the same nodes:
    the same expansions and acceptance rule on other cells. Measured 2.6-2.7e-4 against
    3.2-4.0e-4 per pair."""
    wakes = _wakes()
    fws = _evaluators(wakes)
    sets, _, _ = _mutual(fws, [0, 0, 0])
    for k, (wx, wz, _, _) in enumerate(wakes):
        ud, wd = _direct(wakes, [DELTA] * 3, wx, wz)
        up = np.zeros(wx.shape[0])
        wp = np.zeros(wx.shape[0])
        for i, fw in enumerate(fws):
            fw.velocity(wx, wz, up, wp, ordered=i == k)
        rms = np.sqrt(np.mean(ud ** 2 + wd ** 2))
        err = np.sqrt(np.mean((sets[k][0] - ud) ** 2 + (sets[k][1] - wd) ** 2)) / rms
        err_pairs = np.sqrt(np.mean((up - ud) ** 2 + (wp - wd) ** 2)) / rms
        assert err < 1e-3 and err < 1.5 * err_pairs, (k, err, err_pairs)


def test_mutual_traversal_is_mirror_symmetric():
    """Two wakes and their exact mirror images (z -> -z, circulations reversed): the images get
    the mirrored velocities to 1e-14 of the largest (round-off). The traversal's choices do not
    depend on which wake of a pair comes first: cells whose radii agree to round-off are split
    together (the larger-cell rule alone split the first wake's, and the images differed by
    1.5e-8, the expansions' error on other cell pairs)."""
    wakes = []
    for k, n in enumerate((300, 400)):
        wx, wz, mu, _ = synthetic_wake(n, chord=CHORD, seed=k)
        gamma = chain_node_circulation(mu, n - 1, np.empty(n))
        wakes.append((wx, wz + CHORD * (k + 0.5), mu, gamma))
    wakes += [(wx, -wz, -mu, -gamma) for wx, wz, mu, gamma in wakes]
    sets, _, _ = _mutual(_evaluators(wakes), [0, 0, 0, 0])
    for k in range(2):
        (u, w), (um, wm) = sets[k], sets[k + 2]
        scale = np.abs(np.r_[u, w]).max()
        assert np.abs(u - um).max() < 1e-14 * scale
        assert np.abs(w + wm).max() < 1e-14 * scale


def test_mutual_leaf_sum_is_two_one_way_sums():
    """The mutual exact leaf pair (both directions, one denominator per pair, one division for
    two rows) against fastwake's _p2p_velocity each way, odd and even row counts: 1e-14 of the
    largest velocity (the shared division adds ~1 ulp per pair)."""
    from panelsim.flow.fastwake.wake_evaluator import _p2p_velocity

    wx, wz, mu, _ = synthetic_wake(96, chord=CHORD, seed=3)
    gamma = chain_node_circulation(mu, 95, np.empty(96))
    for a0, a1, b0, b1 in ((0, 32, 40, 72), (3, 22, 60, 96), (0, 45, 50, 51)):
        ref = np.zeros((2, 96))
        _p2p_velocity(wx, wz, a0, a1, wx, wz, gamma, b0, b1, DELTA ** 2, ref[0], ref[1])
        _p2p_velocity(wx, wz, b0, b1, wx, wz, gamma, a0, a1, DELTA ** 2, ref[0], ref[1])
        got = np.zeros((2, 96))
        _p2p_mutual(wx[a0:a1], wz[a0:a1], gamma[a0:a1], wx[b0:b1], wz[b0:b1], gamma[b0:b1],
                    DELTA ** 2, got[0, a0:a1], got[1, a0:a1], got[0, b0:b1], got[1, b0:b1])
        assert np.abs(got - ref).max() < 1e-14 * np.abs(ref).max()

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
        np.array([t[1] for t in tips]), np.array([t[2] for t in tips]),
        np.zeros((2, 0), dtype=np.bool_), u, w)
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
    (school_wakes._p2p_velocity_paired) against fastwake's _p2p_velocity, odd and even target
    counts: 1e-14 of the largest velocity (the shared division adds ~1 ulp per pair; 32
    sources per leaf, so the sums move by ~1e-15 of their terms' scale)."""
    from panelsim.flow.fastwake.wake_evaluator import _p2p_velocity
    from panelsim.school.wakes import _p2p_velocity_paired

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
    from panelsim.motion.case_gait import case_gait, case_section
    from panelsim.school.multibody import BodyState, SchoolSimulation
    from panelsim.flow.simulation import Simulation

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
    targets = rollup_targets(sims)
    return sims, [t[:2] for t in targets], [t[2] for t in targets]


def test_one_call_per_step_is_the_per_pair_path(monkeypatch):
    """Three bodies with trees, a whole step of the rollup:
    * the compiled path (body_multipoles, school_body_velocity, school_wake_velocity) against
      the per-pair sum of induced_velocity: relative rms difference < 1e-3 at every target set
      (each has the fast wake's 2-4e-4 error, on other cells; measured 6-9e-5);
    * with the wakes' circulations zeroed (the bodies and TE-panel tips alone): the bodies'
      far fields go into the wake cells that accept them (school_wakes), relative rms
      difference < 1e-3 (the expansion and the dropped Krasny correction, at most
      (delta / cutoff)^2 = 1/144 of a body's vortex term; measured 2.2-2.8e-4), and with
      theta = 0 (no cell accepted) 1e-13 of the largest velocity (the same series and kernels
      in another order: the covered nodes are exactly those left out of the series);
    * the per-set loop it falls back to: the per-pair numbers to 1e-13 (the same evaluations
      added in another order)."""
    import panelsim.school.rollup as sr

    sims, targets, first = _school(3)
    evs = [s.wake_model.evaluator for s in sims]
    assert all(not fw._direct() for fw in evs) and sr._compiled_ok(evs, evs, targets)
    one = sr.school_rollup(sims, targets, first=first)
    pairs = sr.school_rollup(sims, targets, combine=False)
    for a, c in zip(one, pairs):
        rms = np.sqrt(np.mean(c[0] ** 2 + c[1] ** 2))
        assert np.sqrt(np.mean((a[0] - c[0]) ** 2 + (a[1] - c[1]) ** 2)) < 1e-3 * rms
    with monkeypatch.context() as m:
        m.setattr(sr, "_compiled_ok", lambda *a: False)
        loop = sr.school_rollup(sims, targets, first=first)
    for a, c in zip(loop, pairs):
        scale = np.abs(np.r_[c[0], c[1]]).max()
        assert np.abs(a[0] - c[0]).max() < 1e-13 * scale
        assert np.abs(a[1] - c[1]).max() < 1e-13 * scale
    for s in sims:
        s.wake.gamma[:] = 0.0
        s.wake_model.update(s.wake)
    pairs = sr.school_rollup(sims, targets, combine=False)
    one = sr.school_rollup(sims, targets, first=first)
    for a, c in zip(one, pairs):
        rms = np.sqrt(np.mean(c[0] ** 2 + c[1] ** 2))
        diff = np.sqrt(np.mean((a[0] - c[0]) ** 2 + (a[1] - c[1]) ** 2))
        assert 1e-8 * rms < diff < 1e-3 * rms     # expanded (not summed) at the far cells
    for fw in evs:
        fw.theta = 0.0
    one = sr.school_rollup(sims, targets, first=first)
    for a, c in zip(one, pairs):
        scale = np.abs(np.r_[c[0], c[1]]).max()
        assert scale > 0.0
        assert np.abs(a[0] - c[0]).max() < 1e-13 * scale
        assert np.abs(a[1] - c[1]).max() < 1e-13 * scale


def test_body_multipoles_are_body_far_fields():
    """Every body's centre, radius and moments in one call (school_cross.body_multipoles) as
    BodyFarField builds them one by one: 1e-15 of each array's largest value (the same
    operations; a fresh compile may round the inlined fastmath kernel by 1 ulp)."""
    from panelsim.flow.fastwake.body_far_field import KC
    from panelsim.school.cross import FAR_ORDER, body_multipoles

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
