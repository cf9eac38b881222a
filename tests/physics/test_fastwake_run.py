"""Whole-run accuracy of the fast wake path with the default far-wake policy.

The fast path (dual-tree multipole, panelsim.flow.fastwake) plus the default far-wake policy (nodes
farther than ``freeze_distance`` chords from the trailing edge stop rolling up but keep inducing,
panelsim.flow.wake.WakeState.freeze_far_wake) must reproduce the exact direct computation
(wake_method="direct": no tree, no freezing) within 0.1 % in what a user sees:
* the self-propelled swimmer Li = 0.08, A* = 0.5, DC = 0.5, f = 1 Hz run to its steady state
  (~49 cycles, a wake of ~200 chords, most of it frozen): Ubar and CoT;
* a prescribed-motion case A* = 0.5, k = 1 over 60 cycles (a wake of 60 chords): C_T, C_P.
Reduced resolution N = N_step = 40 so that the direct reference fits in CI (~50 s on 2 cores;
~3 min under load with numba's default OpenMP layer unless OMP_WAIT_POLICY=passive). The
errors measured for freeze_distance = 5 ... 40 c at N = 40 and N = 150 are tabulated in
docs/method.md §4.7: at N = 40 the default (15 c) is within ~5e-5, with margin; the prescribed
case is the sensitive one at N = 150, where 30 c is the shortest distance found within 2e-4.
"""
import numpy as np
import pytest

import panelsim
from panelsim.body.geometry import teardrop
from panelsim.motion.kinematics import PitchKinematics
from panelsim.params import Numerics
from panelsim.flow.simulation import Simulation

pytestmark = pytest.mark.physics

CHORD = 0.07
LOW = dict(N=40, N_step=40)
# the plain path explicitly (the package's defaults are the study's numerics)
SWIMMER = dict(Li=0.08, A_star=0.5, DC=0.5, f=1.0, u0=0.1, acceleration="none",
               merge_spacing=0.0, tree_near_cutoff=12.0, **LOW)
PRESCRIBED = dict(A_star=0.5, k=1.0, n_cycles=60, **LOW)
REL = 1e-3


@pytest.fixture(scope="module")
def swimmer_runs():
    fast = panelsim.simulate(panelsim.SwimmerCase(**SWIMMER))   # defaults: fast + freezing
    direct = panelsim.simulate(panelsim.SwimmerCase(wake_method="direct", **SWIMMER))
    return fast, direct


@pytest.fixture(scope="module")
def prescribed_runs():
    fast = panelsim.simulate_prescribed(panelsim.PrescribedCase(wake_method="fast", **PRESCRIBED))
    direct = panelsim.simulate_prescribed(panelsim.PrescribedCase(wake_method="direct",
                                                                  **PRESCRIBED))
    return fast, direct


def test_defaults_are_the_policy_under_test():
    assert panelsim.SwimmerCase().wake_method == "fast"
    fd = Numerics().freeze_distance
    assert panelsim.SwimmerCase().freeze_distance == fd
    assert panelsim.PrescribedCase().freeze_distance == fd


def test_swimmer_ubar_cot_match_direct(swimmer_runs):
    fast, direct = swimmer_runs
    assert fast.converged.item() == 1 and direct.converged.item() == 1
    # long enough to matter: the body swam several freeze distances, so most of the wake froze
    swum = abs(fast.x_le.values[-1]) / CHORD
    assert swum > 4 * panelsim.SwimmerCase().freeze_distance
    assert fast.U_mean.item() == pytest.approx(direct.U_mean.item(), rel=REL)
    assert fast.CoT.item() == pytest.approx(direct.CoT.item(), rel=REL)


def test_prescribed_ct_cp_match_direct(prescribed_runs):
    fast, direct = prescribed_runs
    # the wake (one chord per cycle at k = 1) is longer than the freeze distance
    fd = panelsim.PrescribedCase().freeze_distance
    assert PRESCRIBED["n_cycles"] / PRESCRIBED["k"] > 1.5 * fd
    assert fast.C_T.item() == pytest.approx(direct.C_T.item(), rel=REL)
    assert fast.C_P.item() == pytest.approx(direct.C_P.item(), rel=REL)
    # Kelvin on the fast path too: freezing never changes a circulation
    bound = fast.circulation_bound.values
    assert np.abs(bound + fast.circulation_wake.values).max() < 1e-9 * np.abs(bound).max()


def test_freezing_is_a_prefix_that_never_moves_or_changes_circulation():
    """Run a prescribed case on the fast path with a short freeze distance: n_frozen only grows,
    frozen nodes keep their positions exactly, and no node circulation ever changes."""
    N, N_step, U, k, fd = 40, 40, 0.1, 1.0, 2.0
    kin = PitchKinematics(0.5, k * U / CHORD)
    dt = kin.T_burst / N_step
    num = Numerics(N=N, N_step=N_step, wake_method="fast", freeze_distance=fd,
                   merge_spacing=0.0, tree_near_cutoff=12.0)   # no merging: circulations kept
    sim = Simulation(teardrop(N, CHORD), num, 1000.0, dt)
    nf_prev, x_prev, z_prev, g_prev = 0, np.empty(0), np.empty(0), np.empty(0)
    for n in range(6 * N_step):
        th, thd, _ = kin(n * dt)
        sim.solve(-U * n * dt, float(th), float(thd), U)
        sim.advance_wake()
        w = sim.wake
        assert w.n_frozen >= nf_prev and w.n_frozen < w.n
        np.testing.assert_array_equal(w.x[:nf_prev], x_prev[:nf_prev])
        np.testing.assert_array_equal(w.z[:nf_prev], z_prev[:nf_prev])
        np.testing.assert_array_equal(w.gamma[: g_prev.size], g_prev)
        # every frozen node lies beyond the freeze distance when it froze: check the newest one
        if w.n_frozen > nf_prev:
            te_x, te_z = sim.last.pose.te_x, sim.last.pose.te_z
            j = w.n_frozen - 1
            assert np.hypot(w.x[j] - te_x, w.z[j] - te_z) > fd * CHORD
        nf_prev = w.n_frozen
        x_prev, z_prev, g_prev = w.x[: w.n].copy(), w.z[: w.n].copy(), w.gamma[: w.n].copy()
    assert nf_prev > 2 * N_step        # the policy did act
