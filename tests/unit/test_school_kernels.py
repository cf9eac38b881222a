"""The school's compiled pair terms (docs/method.md §7) against direct sums.

panelsim.school.kernels: the onset-flow Cauchy sums with local expansions, the body panels'
far-field expansion as the coupled system uses it (panelsim.school.coupled_solve), and the rollup with
shared per-body work (panelsim.school.rollup), which must equal velocity.induced_velocity bit for
bit.
"""
import math

import numpy as np
import pytest
from synthetic_wake import school_clouds as _clouds

from panelsim import PrescribedCase
from panelsim.flow.bem import BodyPose, BodySystem
from panelsim.motion.case_gait import case_section
from panelsim.school.coupled_solve import BodyExpansion, CoupledSystem
from panelsim.kernels import doublet_panel_potentials, influence_matrices
from panelsim.school.kernels import onset_sums, onset_sums_direct

DELTA = 0.06   # the seed's core, chord 1


def _gaussian_vortex_velocity(px, pz, sx, sz, gamma, delta):
    """Independent numpy reference: Gaussian-core vortices, u = Gamma/(2 pi) f (-dz, dx)/r^2."""
    dx = px[:, None] - sx[None, :]
    dz = pz[:, None] - sz[None, :]
    r2 = dx * dx + dz * dz
    f = -np.expm1(-r2 / delta ** 2) / r2
    return (-(gamma * f * dz).sum(1) / (2 * math.pi), (gamma * f * dx).sum(1) / (2 * math.pi))


@pytest.mark.parametrize("complex_weights", [False, True])
def test_onset_sums_match_the_direct_sum(complex_weights):
    """Expansion + near field against the direct O(N_t N_s) sum, including targets inside a
    wake (set 1) and next to one (set 2): 1e-12 of the largest value (each far source is
    truncated at 1e-16 of its first term and the Gaussian core at exp(-36) = 2e-16; the rest
    is the round-off of sums of ~1000 terms)."""
    tx, tz, t_off, sx, sz, w, s_off = _clouds()
    wi = np.cos(np.arange(sx.shape[0])) if complex_weights else np.zeros(sx.shape[0])
    delta = np.full(3, DELTA)
    a = np.zeros((2, tx.shape[0]))
    b = np.zeros((2, tx.shape[0]))
    onset_sums(tx, tz, t_off, sx, sz, w, wi, s_off, delta, a[0], a[1])
    onset_sums_direct(tx, tz, t_off, sx, sz, w, wi, s_off, delta, b[0], b[1])
    scale = np.abs(b).max()
    assert np.abs(a - b).max() < 1e-12 * scale


def test_onset_sums_are_the_gaussian_core_velocity():
    """With weights gamma, S = 2 pi (w + i u) of Gaussian-core vortices (the onset flow of
    docs/method.md §7), against an independent numpy sum; 1e-13 of the largest (round-off)."""
    tx, tz, t_off, sx, sz, w, s_off = _clouds()
    sr = np.zeros(tx.shape[0])
    si = np.zeros(tx.shape[0])
    onset_sums(tx, tz, t_off, sx, sz, w, np.zeros_like(w), s_off, np.full(3, DELTA), sr, si)
    for i in range(3):
        t = slice(t_off[i], t_off[i + 1])
        others = np.concatenate([np.arange(s_off[j], s_off[j + 1]) for j in range(3) if j != i])
        u, wv = _gaussian_vortex_velocity(tx[t], tz[t], sx[others], sz[others], w[others],
                                          DELTA)
        scale = max(np.abs(u).max(), np.abs(wv).max())
        assert np.abs(si[t] / (2 * math.pi) - u).max() < 1e-13 * scale
        assert np.abs(sr[t] / (2 * math.pi) - wv).max() < 1e-13 * scale


def _school(placements, N=150):
    case = PrescribedCase(N=N)
    body = BodySystem.assemble(case_section(case))
    poses = [BodyPose.place(body, x * case.chord, z * case.chord, th, 0.0, -0.1)
             for x, z, th in placements]
    D_inv = np.linalg.inv(body.D)
    exps = [BodyExpansion(body.section.x, body.section.z, D_inv) for _ in poses]
    sigma = [np.sin(np.arange(N) + k) for k in range(len(poses))]
    te = [(p.te_x, p.te_z, p.te_x + 0.01, p.te_z - 0.002 * k) for k, p in enumerate(poses)]
    system = CoupledSystem([body.D] * len(poses), exps, [p.cx for p in poses],
                           [p.cz for p in poses], [p.x for p in poses], [p.z for p in poses],
                           sigma, te)
    return body, poses, sigma, te, system


def _exact_matrix(body, poses, te):
    """The school's operator from the exact panel kernels (docs/method.md §7, block row i:
    D_ij + d_ij v_j^T)."""
    n = [p.cx.shape[0] for p in poses]
    off = np.concatenate([[0], np.cumsum(n)])
    A = np.zeros((off[-1], off[-1]))
    for i, pi in enumerate(poses):
        for j, pj in enumerate(poses):
            D = body.D if i == j else influence_matrices(pi.cx, pi.cz, pj.x, pj.z)[1]
            d = doublet_panel_potentials(pi.cx, pi.cz, *te[j])
            A[off[i]:off[i + 1], off[j]:off[j + 1]] = D
            A[off[i]:off[i + 1], off[j + 1] - 1] += d
            A[off[i]:off[i + 1], off[j]] -= d
    return A, off


# tandem 0.5 c (expansion, q ~ 0.5), side by side with a rotated body, and two bodies closer
# than the expansion's radius (exact kernels for that pair)
PLACEMENTS = [[(0.0, 0.0, 0.3), (1.5, 0.0, -0.2)],
              [(0.0, 0.0, 0.1), (0.0, -1.0, -0.35), (3.0, 2.0, 0.0)],
              [(0.0, 0.0, 0.0), (1.1, 0.3, 0.2)]]


@pytest.mark.parametrize("placements", PLACEMENTS)
def test_coupled_system_matches_the_exact_operator(placements):
    """The low-rank cross blocks (rotated per-case expansions) against the exact kernels: the
    operator to 1e-12 of its largest entry (expansion truncated at 1e-13), the preconditioned
    products against P then the dense operator, and the solve against a dense LU of the exact
    system to 1e-10 relative (GMRES to 1e-14 times the condition number ~1e3)."""
    body, poses, sigma, te, system = _school(placements)
    A, off = _exact_matrix(body, poses, te)
    assert np.abs(system.matrix() - A).max() < 1e-12 * np.abs(A).max()
    v = np.cos(np.arange(off[-1]) * 0.7)
    Av = A @ system.precondition(v)
    assert np.abs(system.preconditioned(v) - Av).max() < 1e-11 * np.abs(Av).max()
    rhs = [np.sin(np.arange(off[i], off[i + 1]) * 0.3) for i in range(len(poses))]
    x = np.concatenate(system.solve(rhs))
    ref = np.linalg.solve(A, np.concatenate(rhs))
    assert np.abs(x - ref).max() < 1e-10 * np.abs(ref).max()
    # the other bodies' source potentials
    for i, pi in enumerate(poses):
        S = [influence_matrices(pi.cx, pi.cz, pj.x, pj.z)[0] for pj in poses]
        phi = sum(S[j] @ sigma[j] for j in range(len(poses)) if j != i)
        size = sum(np.abs(S[j]) @ np.abs(sigma[j]) for j in range(len(poses)) if j != i)
        assert np.abs(system.phi_sources[off[i]:off[i + 1]] - phi).max() < 1e-12 * size.max()


def test_school_rollup_is_induced_velocity_bit_for_bit():
    """The shared multipoles and target trees change nothing: every wake's rollup velocity
    equals the sum over bodies of velocity.induced_velocity exactly (fast wake with a tree,
    two bodies in tandem 0.5 c so the leader's wake reaches the follower)."""
    from panelsim.motion.case_gait import case_gait
    from panelsim.school.multibody import BodyState, SchoolSimulation
    from panelsim.school.rollup import school_rollup
    from panelsim.flow.simulation import Simulation
    from panelsim.flow.velocity import induced_velocity

    case = PrescribedCase(A_star=0.5, k=1.0, N=40, N_step=40, wake_method="fast")
    gait = case_gait(case)
    dt = gait.T_burst / case.N_step
    sims = [Simulation(case_section(case), case.numerics(), case.rho, dt) for _ in range(2)]
    school = SchoolSimulation(sims)
    for n in range(100):          # 100 nodes per wake: beyond FastWake.n_direct, a tree
        mo = gait.motion(n * dt)
        school.solve([BodyState(-case.U * n * dt + 1.5 * case.chord * k, 0.0, case.U, mo)
                      for k in range(2)])
        school.advance_wakes()
    for s in sims:
        s.wake_model.update(s.wake)
    assert all(not s.wake_model.evaluator._direct() for s in sims)
    targets = [(np.append(s.wake.x[s.wake.n_frozen:s.wake.n], s.last.tip_x),
                np.append(s.wake.z[s.wake.n_frozen:s.wake.n], s.last.tip_z)) for s in sims]
    got = school_rollup(sims, targets)
    for j, (px, pz) in enumerate(targets):
        u = np.zeros(px.shape[0])
        w = np.zeros(px.shape[0])
        for i, s in enumerate(sims):
            ui, wi = induced_velocity(px, pz, s.last.singularities(), s.wake, s.wake_model,
                                      ordered=(i == j))
            u += ui
            w += wi
        np.testing.assert_array_equal(got[j][0], u)
        np.testing.assert_array_equal(got[j][1], w)
