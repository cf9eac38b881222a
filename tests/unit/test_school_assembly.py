"""The school's per-step compiled kernels (docs/method.md §7) against the per-body and per-pair
code they replaced: the coupled system's assembly (school_kernels.assemble_school,
school_placement), the onset flow's shared plan (onset_plan, onset_apply) and the shedding
panel's potential rate (shed_panel_rates)."""
import math

import numpy as np
import pytest
from synthetic_wake import school_clouds as _clouds

from panelsim import PrescribedCase
from panelsim.flow.bem import BodyPose, BodySystem
from panelsim.motion.case_gait import case_section
from panelsim.school.coupled_solve import (FAR_FIELD_RATIO, BodyExpansion, CoupledSystem, _terms,
                                    cross_influence)
from panelsim.kernels import doublet_panel_potentials
from panelsim.school.kernels import (ONSET_TERMS, ONSET_TOLERANCE, onset_apply, onset_plan,
                                     onset_sums, shed_panel_rates)

DELTA = 0.06   # the seed's core, chord 1


N = 150
CASE = PrescribedCase(N=N)
BODY = BodySystem.assemble(case_section(CASE))
D_INV = np.linalg.inv(BODY.D)
# side by side (all pairs expanded), a tandem 0.5 c with a rotated body, and a pair closer
# than the expansion's radius (exact kernels for it)
PLACEMENTS = [[(0.0, 0.0, 0.1), (0.0, 2.0, -0.3), (0.0, 4.0, 0.2), (0.0, 6.0, 0.0)],
              [(0.0, 0.0, 0.3), (1.5, 0.0, -0.2), (3.0, 2.0, 0.0)],
              [(0.0, 0.0, 0.0), (1.1, 0.3, 0.2)]]


def _inputs(placements, shift=0.0):
    c = CASE.chord
    poses = [BodyPose.place(BODY, x * c, (z + shift) * c, th, 0.0, -0.1)
             for x, z, th in placements]
    sigma = [np.sin(np.arange(N) + k + shift) for k in range(len(poses))]
    te = [(p.te_x, p.te_z, p.te_x + 0.01, p.te_z - 0.002 * k) for k, p in enumerate(poses)]
    return poses, sigma, te


def _system(exps, poses, sigma, te, cache=None):
    return CoupledSystem([BODY.D] * len(poses), exps, [p.cx for p in poses],
                         [p.cz for p in poses], [p.x for p in poses], [p.z for p in poses],
                         sigma, te, cache)


@pytest.mark.parametrize("placements", PLACEMENTS)
def test_assembly_matches_the_per_pair_code(placements):
    """phi_sources against the per-pair potentials (cross_influence, the expansion of each
    pair with its own number of terms, or exact kernels), the TE panels' potentials,
    q_i = D_i^-1 d_ii, the rotations w^n and the Sherman-Morrison coefficients A_n^T q / den as
    the per-body numpy code computed them. phi: 1e-12 of its largest value (the assembly
    expands every pair of body j with the most terms any pair needs, the per-pair code with
    the pair's own, both truncated below 1e-13); the rest: 1e-13 relative (the same formulas,
    summed in another order: round-off of sums of <= 150 terms, and w^23 by repeated products)."""
    exps = [BodyExpansion(BODY.section.x, BODY.section.z, D_INV) for _ in placements]
    poses, sigma, te = _inputs(placements)
    s = _system(exps, poses, sigma, te)
    M, off = len(poses), s.off
    phi = np.zeros(off[-1])
    for i in range(M):
        for j in range(M):
            if i != j:
                phi[off[i]:off[i + 1]] += cross_influence(poses[i].cx, poses[i].cz, poses[j].x,
                                                          poses[j].z, sigma[j])[1]
    assert np.abs(s.phi_sources - phi).max() < 1e-12 * np.abs(phi).max()
    for i, p in enumerate(poses):
        d = doublet_panel_potentials(p.cx, p.cz, *te[i])
        np.testing.assert_allclose(s.d_self[i], d, rtol=0, atol=1e-13 * np.abs(d).max())
        q = D_INV @ d
        np.testing.assert_allclose(s.q[i], q, rtol=0, atol=1e-13 * np.abs(q).max())
        den = 1.0 + q[-1] - q[0]
        assert s.den[i] == pytest.approx(den, rel=1e-13)
        # G holds the other bodies' TE panels only (the own one is in the preconditioner)
        assert np.all(s.G[off[i]:off[i + 1], s.k0 + i] == 0.0)
        for j in range(M):
            if j != i:
                np.testing.assert_array_equal(
                    s.G[off[i]:off[i + 1], s.k0 + j],
                    doublet_panel_potentials(p.cx, p.cz, *te[j]))
        e, omega = s._exp[i]
        pi = s.p[i]
        _, _, w = e.rotation(p.x, p.z)
        np.testing.assert_allclose(omega, w ** np.arange(1, pi + 1), rtol=1e-13, atol=0)
        coef = s._b[s.col[i] // 2:s.col[i] // 2 + pi]
        ref = (e.A[:, :pi].T @ q) / den
        np.testing.assert_allclose(coef, ref, rtol=0, atol=1e-13 * np.abs(ref).max(initial=0))
    # the pairs by exact kernels are those the expansion would not converge fast enough for
    for (i, j) in s.dense:
        xc, zc = exps[j].rotation(poses[j].x, poses[j].z)[:2]
        d = np.hypot(poses[i].cx - xc, poses[i].cz - zc).min()
        assert exps[j].R / d >= FAR_FIELD_RATIO
    for j in range(M):
        assert s.p[j] <= _terms(FAR_FIELD_RATIO)


def test_reused_buffers_give_the_fresh_system():
    """The caller's cache (per-case arrays and per-step buffers) carried over a step with
    other placements and sources: the same system as with no cache, bit for bit."""
    placements = PLACEMENTS[0]
    exps = [BodyExpansion(BODY.section.x, BODY.section.z, D_INV) for _ in placements]
    cache = {}
    _system(exps, *_inputs(placements), cache)
    inputs = _inputs(placements, shift=0.05)
    a = _system(exps, *inputs, cache)
    b = _system(exps, *inputs)
    assert a.p == b.p
    for name in ("G", "phi_sources", "_omega", "_b", "_den", "_H", "_kutta"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
    rhs = [np.cos(np.arange(N) * (k + 1)) for k in range(len(placements))]
    for x, y in zip(a.solve(rhs), b.solve(rhs)):
        np.testing.assert_array_equal(x, y)


def test_one_plan_serves_two_weight_sets():
    """onset_plan once, onset_apply per weight set: bit for bit onset_sums of each (the same
    arithmetic); the far sources' numbers of terms are ceil(2 ln tol / ln(R^2 / r^2)) (the
    plan walks them over a threshold table instead of a log per source)."""
    tx, tz, t_off, sx, sz, w, s_off = _clouds()
    delta = np.full(3, DELTA)
    plan = onset_plan(tx, tz, t_off, sx, sz, s_off, delta)
    for wr, wi in ((w, np.zeros_like(w)), (np.cos(w), w * w)):
        a = np.zeros((2, tx.shape[0]))
        b = np.zeros((2, tx.shape[0]))
        onset_apply(tx, tz, t_off, sx, sz, wr, wi, plan, a[0], a[1])
        onset_sums(tx, tz, t_off, sx, sz, wr, wi, s_off, delta, b[0], b[1])
        np.testing.assert_array_equal(a, b)
    centre, radius, n_near, near, _, _, _, count = plan
    for i in range(3):
        others = np.concatenate([np.arange(s_off[j], s_off[j + 1]) for j in range(3) if j != i])
        far = np.setdiff1d(others, near[i, :n_near[i]])
        r2 = (sx[far] - centre[i, 0]) ** 2 + (sz[far] - centre[i, 1]) ** 2
        nk = np.minimum(ONSET_TERMS, np.ceil(2.0 * math.log(ONSET_TOLERANCE)
                                             / np.log(radius[i] ** 2 / r2))).astype(int)
        np.testing.assert_array_equal(count[i], np.bincount(nk, minlength=ONSET_TERMS + 1))


def test_shed_panel_rates_is_the_per_body_sum():
    """mu_te,j phi_j / dt of body j's new panel added at every other body's targets, bodies in
    order, as the per-body numpy loop did (bit for bit); a zero-length panel adds nothing."""
    tx, tz, t_off, *_ = _clouds()
    panels = np.array([[1.0, 0.1, 1.02, 0.12], [2.5, 0.0, 2.5, 0.0], [1.2, 0.5, 1.25, 0.47]])
    mu_te, dt = np.array([0.3, -0.2, 0.05]), 0.01
    out = np.full(tx.shape[0], 0.5)
    ref = out.copy()
    shed_panel_rates(tx, tz, t_off, panels, mu_te, dt, out)
    for j in range(3):
        x1, z1, x2, z2 = panels[j]
        if (x1 - x2) ** 2 + (z1 - z2) ** 2 > 0.0:
            phi = mu_te[j] * doublet_panel_potentials(tx, tz, x1, z1, x2, z2) / dt
            for i in range(3):
                if i != j:
                    ref[t_off[i]:t_off[i + 1]] += phi[t_off[i]:t_off[i + 1]]
    np.testing.assert_array_equal(out, ref)


@pytest.mark.parametrize("n_history", [0, 1, 2])
def test_body_loads_is_the_per_body_numpy_code(n_history):
    """multibody.body_loads against forces/bem's numpy functions with the onset flow, as
    SchoolSimulation._loads called them: the pressure bit for bit (the same formulas in the
    same order), the loads to 1e-13 of their scale (sums of 150 terms in another order)."""
    from panelsim.flow.bem import pitching_moment, surface_velocity
    from panelsim.flow.forces import bdf2_time_derivative, body_pressure, pressure_loads
    from panelsim.school.multibody import body_loads
    pose = BodyPose.place(BODY, 0.1, 0.02, 0.2, 0.5, -0.3, 0.0, 0.25, 0.05)
    k = np.arange(N)
    mu, mu1, mu2 = np.sin(k / 9.0), np.sin(k / 9.0 + 0.1), np.sin(k / 9.0 + 0.2)
    sigma, uex, uez, dphi = np.cos(k / 7.0), 0.1 * np.sin(k), 0.05 * np.cos(k), 0.2 * np.sin(k / 3)
    rho, dt = 1000.0, 0.01
    h = [mu2, mu1][2 - n_history:]
    ubx, ubz = surface_velocity(BODY, pose, mu, sigma)
    dmu = bdf2_time_derivative(mu, h[-1] if h else None, h[-2] if len(h) > 1 else None, dt,
                               len(h))
    ux, uz = ubx + uex, ubz + uez
    p_ref = body_pressure(rho, dmu - dphi - (pose.vx * uex + pose.vz * uez), pose.vx, pose.vz,
                          ux, uz)
    L = BODY.section.length
    ref = pressure_loads(p_ref, L, pose.nx, pose.nz, pose.vpx, pose.vpz)
    p = np.empty(N)
    fx, fz, power, moment = body_loads(
        rho, dt, BODY.ds_weights, mu, h[-1] if h else mu, h[-2] if len(h) > 1 else mu, len(h),
        sigma, uex, uez, dphi, pose.vx, pose.vz, pose.tx, pose.tz, pose.nx, pose.nz, L,
        pose.vpx, pose.vpz, pose.mx, pose.mz, pose.pivot_x, pose.pivot_z, p)
    np.testing.assert_array_equal(p, p_ref)
    scale = np.abs(p_ref * L).sum()
    assert abs(fx - ref.fx) < 1e-13 * scale
    assert abs(fz - ref.fz) < 1e-13 * scale
    assert abs(power - ref.power) < 1e-13 * scale * np.hypot(pose.vpx, pose.vpz).max()
    assert abs(moment - pitching_moment(pose, p_ref, L)) < 1e-13 * scale * CASE.chord * 2


def test_a_body_not_rigidly_placed_is_expanded_as_placed():
    """A body whose placed nodes are not its body-frame nodes rigidly moved (here thickened
    by 20 %) is expanded as placed for the step: the cross blocks and the other bodies' source
    potentials against the exact panel kernels of the deformed body, 1e-12 of their largest
    (the expansion's truncation is below 1e-13; the rest round-off), the potentials of the
    sum |S| |sigma| (they cancel)."""
    from panelsim.kernels import influence_matrices
    placements = PLACEMENTS[1]
    exps = [BodyExpansion(BODY.section.x, BODY.section.z, D_INV) for _ in placements]
    poses, sigma, te = _inputs(placements)
    bx = [p.x for p in poses]
    bz = [p.z for p in poses]
    zc = bz[1][:-1].mean()
    bz[1] = zc + 1.2 * (bz[1] - zc)
    cx = [0.5 * (x[1:] + x[:-1]) for x in bx]
    cz = [0.5 * (z[1:] + z[:-1]) for z in bz]
    s = CoupledSystem([BODY.D] * 3, exps, cx, cz, bx, bz, sigma, te, {})
    A = s.matrix()
    off = s.off
    for i in range(3):
        phi = np.zeros(N)
        size = np.zeros(N)
        for j in range(3):
            if j == i:
                continue
            S, D = influence_matrices(cx[i], cz[i], bx[j], bz[j])
            d = doublet_panel_potentials(cx[i], cz[i], *te[j])
            D[:, -1] += d
            D[:, 0] -= d
            blk = A[off[i]:off[i + 1], off[j]:off[j + 1]]
            assert np.abs(blk - D).max() < 1e-12 * np.abs(D).max(), (i, j)
            phi += S @ sigma[j]
            size += np.abs(S) @ np.abs(sigma[j])
        assert np.abs(s.phi_sources[off[i]:off[i + 1]] - phi).max() < 1e-12 * size.max()


@pytest.mark.parametrize("placements", PLACEMENTS)
def test_preconditioner_is_each_bodys_own_solve(placements):
    """CoupledSystem.precondition (coupled_solve.block_precondition, one call) as the per-body
    numpy code: y_i = D_i^-1 r_i, then y_i - q_i (y_N - y_1) / den_i. 1e-14 of the largest
    entry (the same products; the BLAS may sum the 150 terms in another order)."""
    exps = [BodyExpansion(BODY.section.x, BODY.section.z, D_INV) for _ in placements]
    poses, sigma, te = _inputs(placements)
    s = _system(exps, poses, sigma, te)
    r = np.cos(np.arange(s.off[-1]) * 0.37)
    got = s.precondition(r)
    for i in range(s.M):
        y = D_INV @ r[s.off[i]:s.off[i + 1]]
        ref = y - s.q[i] * ((y[-1] - y[0]) / s.den[i])
        assert np.abs(got[s.off[i]:s.off[i + 1]] - ref).max() < 1e-14 * np.abs(ref).max()
