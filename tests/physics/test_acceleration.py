"""Speed restarts toward the self-propelled steady state (panelsim.runs.steady_state)."""
import math

import numpy as np
import pytest

import panelsim
from panelsim.errors import ParameterError
from panelsim.runs.steady_state import NewtonSpeedRestart, PlainApproach


def _means(U, T, D):
    return {"U": U, "thrust": T, "drag": D}


def test_power_law_force_balance_is_solved_after_one_secant():
    """With T = c_T U^p and D = c_D U^2 exactly, the second estimate (secant exponent) is the
    root: only round-off may remain (1e-12 relative)."""
    c_T, c_D, p = 0.02, 1.5, -2.7
    root = (c_T / c_D) ** (1.0 / (2.0 - p))
    pol = NewtonSpeedRestart(mass=1.0, T_cycle=1.0, settle_cycles=1, max_restarts=5)
    U = 1.25 * root
    j = 2
    for _ in range(2):
        T, D = c_T * U ** p, c_D * U * U
        off = pol.after_cycle(j, _means(U, T, D))
        U = U + off + 0.5 * (T - D)       # the cycle mean after the restart (drift removed)
        j += 2
    assert abs(U / root - 1.0) < 1e-12
    # a third call at the root asks for nothing more
    assert pol.after_cycle(j, _means(U, c_T * U ** p, c_D * U * U)) == 0.0
    assert pol.n_restarts == 2 and pol.last_restart_cycle == 4


def test_cycles_after_a_restart_do_not_count_until_settled():
    pol = NewtonSpeedRestart(mass=1e6, T_cycle=1.0, settle_cycles=1)
    assert pol.after_cycle(1, _means(1.0, 2.0, 1.0)) == 0.0     # cycle 1: impulsive start
    assert pol.after_cycle(2, _means(1.0, 2.0, 1.0)) > 0.0
    assert not pol.counts(2) and not pol.counts(3) and pol.counts(4)
    assert pol.after_cycle(3, _means(1.2, 1.0, 1.0)) == 0.0     # settling cycle: not measured
    assert PlainApproach().counts(1) and PlainApproach().after_cycle(5, {}) == 0.0


def test_extrapolated_means_recover_a_one_over_j_transient():
    """q_j = a + b / j exactly over the ordinary cycles after the last restart: the limit a is
    recovered to round-off (1e-12), and the criterion waits for ``fit_cycles`` of them."""
    pol = NewtonSpeedRestart(mass=1.0, T_cycle=1.0, extrapolate=True, fit_cycles=3,
                             steady_cycles=2)
    pol.last_restart_cycle = 4          # ordinary from cycle 6 on (one settling cycle)
    keys = ("U", "thrust", "drag", "power", "lift", "TU")
    cycles = [{k: 9.0 for k in keys} for _ in range(5)]          # before: must be ignored
    cycles += [{k: 2.0 + i - 0.7 * (i + 1) / j for i, k in enumerate(keys)} for j in range(6, 10)]
    means = pol.report_means(cycles)
    for i, k in enumerate(keys):
        assert abs(means[k] - (2.0 + i)) < 1e-12
    # window of 2 starting at cycle 7 ends at 8 = the third ordinary cycle
    assert not pol.counts(6) and pol.counts(7)
    assert NewtonSpeedRestart(mass=1.0, T_cycle=1.0).report_means(cycles) is None


def test_unknown_acceleration_is_a_parameter_error():
    with pytest.raises(ParameterError, match="acceleration"):
        panelsim.SwimmerCase(acceleration="aitken")


@pytest.fixture(scope="module")
def runs():
    kw = dict(Li=0.08, A_star=0.5, DC=0.5, f=1.0, N=40, N_step=40, u0="scaling",
              freeze_distance=15.0, merge_spacing=0.0, tree_near_cutoff=12.0)   # no merging
    fast = panelsim.simulate(panelsim.SwimmerCase(acceleration="newton", **kw))
    tight = panelsim.simulate(panelsim.SwimmerCase(acceleration="none", tolerance=1e-6, **kw))
    return fast, tight


def test_restarted_run_meets_the_seed_criterion_on_ordinary_cycles(runs):
    fast, _ = runs
    n, last = int(fast.n_cycles), int(fast.last_restart_cycle)
    ct = fast.C_T_net_cycle.values
    assert int(fast.converged) == 1 and int(fast.n_speed_restarts) >= 1
    assert n >= 3                                   # min_cycles
    # the two averaged cycles come after the restart's settling cycle and meet the tolerance
    assert n - 2 + 1 > last + 1
    assert np.all(np.abs(ct[-2:]) < 1e-4)


def test_restarted_run_matches_the_tight_plain_steady_state(runs):
    """Ubar and CoT within 5e-4 relative of the plain run at tolerance 1e-6 (the accuracy
    target; at N = 50 every intermittent case of the subset in benchmarks/bench_acceleration.py
    had Ubar within 2.4e-4 and this one within 1e-4, so 5e-4 is a failure of the method)."""
    fast, tight = runs
    assert abs(float(fast.U_mean) / float(tight.U_mean) - 1.0) < 5e-4
    assert abs(float(fast.CoT) / float(tight.CoT) - 1.0) < 5e-4
    assert int(fast.n_cycles) <= 12 < int(tight.n_cycles)
    assert math.isfinite(float(fast.eta))


@pytest.fixture(scope="module")
def continuous_runs():
    kw = dict(Li=0.4, A_star=0.7, DC=1.0, f=1.0, N=50, N_step=50, u0="scaling",
              freeze_distance=15.0, merge_spacing=0.0, tree_near_cutoff=12.0)   # no merging
    fast = panelsim.simulate(panelsim.SwimmerCase(acceleration="newton", **kw))
    tight = panelsim.simulate(panelsim.SwimmerCase(acceleration="none", tolerance=1e-6,
                                                   max_cycles=300, **kw))
    return fast, tight


def test_continuous_gait_extrapolated_means_match_the_tight_steady_state(continuous_runs):
    """DC = 1: the start-up bias decays as 1/j, so the last two cycles' means miss the tight
    reference (measured here at N = 50: CoT -1.4e-3, Ubar +9.6e-4); the 1/j-extrapolated means
    must be within the 5e-4 target (measured 3.4e-4 / -1.3e-4 at N = 50)."""
    fast, tight = continuous_runs
    assert int(fast.converged) == 1 and int(tight.converged) == 1
    assert "cycle_means" in fast.attrs
    assert abs(float(fast.U_mean) / float(tight.U_mean) - 1.0) < 5e-4
    assert abs(float(fast.CoT) / float(tight.CoT) - 1.0) < 5e-4
    assert int(fast.n_cycles) <= 20 < int(tight.n_cycles)


def test_wake_merge_keeps_kelvin_first_moment_and_the_chain_consistent():
    """Merging dense same-sign runs (panelsim.flow.wake_merge) conserves total circulation and its
    first moment to round-off, keeps gamma_j = mu[j-1] - mu[j] along the chain, and changes the
    far potential only at second order: (extent / r)^2 = (2.5e-4 / 0.5)^2 ~ 2.5e-7 relative,
    asserted at 1e-5."""
    from panelsim.kernels import chain_potential
    from panelsim.flow.wake_merge import merge_runs

    rng = np.random.default_rng(3)
    n = 400
    s = np.arange(n) * 5e-5                      # spacing 5e-5 m (~0.01 delta at c = 0.07 m)
    x = s.copy()
    z = 2e-3 * np.sin(2 * np.pi * s / 5e-3)
    mu = np.cumsum(rng.normal(0.0, 1e-4, n)) + 1e-3 * np.sin(2 * np.pi * s / 2e-3)
    gamma = np.empty(n)
    gamma[0] = -mu[0]
    gamma[1:] = mu[:-1] - mu[1:]
    x0, z0, mu0, g0 = x.copy(), z.copy(), mu.copy(), gamma.copy()
    tx, tz = np.array([0.5, -0.3]), np.array([0.4, 0.6])
    phi0 = chain_potential(tx, tz, x0, z0, mu0, n - 1)
    new_n = merge_runs(x, z, mu, gamma, 10, n - 20, n, 2.5e-4)
    assert 10 + 20 < new_n < n
    assert abs(gamma[:new_n].sum() - g0.sum()) < 1e-15
    assert abs(np.dot(gamma[:new_n], x[:new_n]) - np.dot(g0, x0)) < 1e-15
    assert abs(np.dot(gamma[:new_n], z[:new_n]) - np.dot(g0, z0)) < 1e-15
    assert np.allclose(gamma[1:new_n], mu[: new_n - 1] - mu[1:new_n], rtol=0, atol=1e-15)
    assert mu[new_n - 1] == mu0[-1] and np.all(x[new_n - 20:new_n] == x0[-20:])
    phi1 = chain_potential(tx, tz, x, z, mu, new_n - 1)
    assert np.max(np.abs(phi1 - phi0)) < 1e-5 * np.max(np.abs(phi0))


def test_wake_merging_off_leaves_the_case_identity():
    """Merging is the study's default (1 delta); off (0) it is left out of the case identity."""
    from panelsim.params import Numerics
    from panelsim.flow.wake_merge import NoMerge, WakeMerger, wake_merger

    assert isinstance(wake_merger(Numerics(merge_spacing=0.0), 0.07), NoMerge)
    assert "merge_spacing" not in panelsim.SwimmerCase(merge_spacing=0.0).as_dict()
    assert panelsim.SwimmerCase().as_dict()["merge_spacing"] == 1.0
    on = panelsim.SwimmerCase(merge_spacing=0.5)
    assert on.as_dict()["merge_spacing"] == 0.5
    m = wake_merger(on.numerics(), on.chord)
    assert isinstance(m, WakeMerger) and abs(m.spacing - 0.5 * on.delta * on.chord) < 1e-15
    with pytest.raises(ParameterError, match="merge_spacing"):
        panelsim.SwimmerCase(merge_spacing=-0.1)


def test_merged_dense_wake_run_keeps_kelvin_and_the_speed():
    """Li 0.4 / A* 0.3 / DC 0.2 sheds at ~0.05 delta: merging at 0.5 delta must remove nodes,
    keep Kelvin (the free nodes' circulation equals minus the newest panel's doublet, i.e. the
    shed circulation, to round-off: 1e-12 of sum |gamma|) and
    move the cycle-mean speeds little. Measured at N = 50 over 12 cycles against the direct sums
    (benchmarks/bench_dense_wake.py): |dU/U| <= 1e-5; 1e-4 here is a failure of the merging,
    still far below the 3e-3 by which the cycle means move over these cycles."""
    kw = dict(Li=0.4, A_star=0.3, DC=0.2, N=40, N_step=40, u0="scaling", tolerance=1e-300,
              max_cycles=3, acceleration="none", tree_near_cutoff=12.0)
    counts = {}

    def run(spacing):
        import panelsim.flow.simulation as simmod

        orig = simmod.Simulation.advance_wake

        def adv(self):
            orig(self)
            counts[spacing] = (self.wake.n, self.wake.total_circulation(),
                               float(self.wake.mu[self.wake.n - 1]),
                               float(np.abs(self.wake.gamma[: self.wake.n]).sum()))
        simmod.Simulation.advance_wake = adv
        try:
            return panelsim.simulate(panelsim.SwimmerCase(merge_spacing=spacing, **kw))
        finally:
            simmod.Simulation.advance_wake = orig

    plain, merged = run(0.0), run(0.5)
    n0, n1 = counts[0.0][0], counts[0.5][0]
    assert n1 < 0.8 * n0
    _, free, mu_newest, scale = counts[0.5]
    assert abs(free + mu_newest) < 1e-12 * scale
    dU = np.abs(merged.U_cycle.values / plain.U_cycle.values - 1.0)
    assert np.max(dU) < 1e-4
