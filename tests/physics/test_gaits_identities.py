"""Other gaits (docs/method.md §3): the seed is unchanged through the new fields, the power splits
into heave and pitch parts, small motions superpose, and a heaving swimmer reaches the
thrust-drag balance."""
import math

import numpy as np
import pytest

import panelsim
from panelsim.motion.gaits import HeavePitch
from panelsim.body.geometry import teardrop
from panelsim.motion.kinematics import PitchKinematics
from panelsim.params import Numerics
from panelsim.flow.simulation import Simulation
from panelsim.theory import linear_a_star

pytestmark = pytest.mark.physics

SEED_FIELDS = dict(pitch_deg=None, heave=0.0, pivot=0.0, section="teardrop", phase_deg=90.0)
# the plain path these numbers were stored with (the defaults are the study's numerics now)
PLAIN = dict(u0=0.1, acceleration="none", merge_spacing=0.0, tree_near_cutoff=12.0)
# generated on main before the gait fields existed (wake_method="direct": the fast evaluator's
# compiled tree code can differ in the last bit between a cold numba compile and a cached one)
MAIN_SWIMMER = {"U_mean": 0.10944262885956044, "CoT": 0.03290453616169862,
                "C_T": 1.0408970799609585, "C_P": 3.7029594630949467, "eta": 0.2800245379032712}
MAIN_PRESCRIBED = {"C_T": 2.114443673679717, "C_P": 8.654645796446221,
                   "eta": 0.24431313810068944, "lift_mean": 0.031503223772315646}
# The stored numbers hold to the last bits only with the Numba caches they were made with. Measured
# (2ffb9a3 and after, 2 cores): a cold compile (empty NUMBA_CACHE_DIR), the warm load of it, 1 and
# 2 threads, and callers compiled against cached callees all give one set of numbers, which is off
# the stored one by at most 3.9e-13 relative (lift_mean; CoT 1.4e-13, C_T 2.8e-13, U_mean 2.6e-14).
# 100x that spread; a real change of the physics moves these numbers by far more than 1e-9.
STORED_REL = 4e-11


def test_seed_gait_through_the_new_fields_is_unchanged():
    """h0 = 0, pivot at the LE, theta0 from A*: today's numbers.  Against main's stored numbers
    to STORED_REL (the spread measured between cache states, above), and bit for bit against
    the seed's own loop (PitchKinematics, teardrop, the old four-argument solve) in this
    process."""
    ds = panelsim.simulate(panelsim.SwimmerCase(Li=0.4, A_star=0.7, DC=0.5, N=40, N_step=40,
                                                max_cycles=4, min_cycles=1,
                                                wake_method="direct", **PLAIN, **SEED_FIELDS))
    for k, v in MAIN_SWIMMER.items():
        assert ds[k].item() == pytest.approx(v, rel=STORED_REL, abs=0), k
    assert ds.A_star_actual.item() == 0.7
    case = panelsim.PrescribedCase(A_star=0.5, k=1, N=40, N_step=40, n_cycles=2, **SEED_FIELDS)
    assert case == panelsim.PrescribedCase(A_star=0.5, k=1, N=40, N_step=40, n_cycles=2)
    assert case.as_dict() == panelsim.PrescribedCase(A_star=0.5, k=1, N=40, N_step=40,
                                                     n_cycles=2).as_dict()
    assert "heave" not in case.as_dict()        # seed identity (case_json) as before
    dp = panelsim.simulate_prescribed(case)
    for k, v in MAIN_PRESCRIBED.items():
        assert dp[k].item() == pytest.approx(v, rel=STORED_REL, abs=0), k
    # the seed's loop, written out as before the gaits existed
    kin = PitchKinematics(case.A_star, case.f, case.DC, case.envelope_m)
    dt = kin.T_burst / case.N_step
    sim = Simulation(teardrop(case.N, case.chord, case.thickness, case.collocation_inset),
                     case.numerics(), case.rho, dt)
    thrust = []
    for n in range(dp.sizes["time"]):
        t = n * dt
        th, thd, _ = kin(t)
        thrust.append(-sim.solve(-case.U * t, float(th), float(thd), case.U).loads.fx)
        sim.advance_wake()
    assert np.array_equal(np.array(thrust), dp.thrust.values)
    assert np.array_equal(dp.h.values, np.zeros(dp.sizes["time"]))


def test_power_splits_into_heave_and_pitch_parts():
    """P = -sum F_j . v_j = -F_z h_dot - M theta_dot (bem.pitching_moment) at every step, to
    round-off, for combined heave and pitch about the quarter chord on a NACA 2412."""
    ds = panelsim.simulate_prescribed(panelsim.PrescribedCase(
        heave=0.1, pitch_deg=8.0, phase_deg=75.0, pivot=0.25, section="naca2412", k=1.0,
        N=40, N_step=40, n_cycles=2))
    P, s = ds.power.values, ds.power_heave.values + ds.power_pitch.values
    assert np.max(np.abs(P - s)) < 1e-12 * np.max(np.abs(P))
    assert ds.power_mean.item() == pytest.approx(
        ds.power_heave_mean.item() + ds.power_pitch_mean.item(), rel=1e-12)
    # both parts matter here (the test would not see a missing one)
    assert min(abs(ds.power_heave_mean.item()), abs(ds.power_pitch_mean.item())) > \
        0.1 * abs(ds.power_mean.item())
    # the heave is in the output and A* is that of the actual motion (linear theory:
    # 2 |h0 - 0.75 theta0 e^{i phi}|; the difference is O(theta0^3))
    assert np.max(ds.h.values) == pytest.approx(0.1 * ds.chord.item(), rel=1e-3)
    lin = linear_a_star(0.1, math.radians(8.0), math.radians(75.0), 0.25)
    assert ds.A_star_actual.item() == pytest.approx(lin, rel=0.01)


def _towed_lift(gait, N=80, n_step=80, cycles=2, chord=0.07, U=0.1):
    dt = gait.T_burst / n_step
    sim = Simulation(teardrop(N, chord, 0.02),
                     Numerics(N=N, N_step=n_step, rollup=False, wake_method="direct",
                              merge_spacing=0.0, tree_near_cutoff=12.0), 1000.0, dt)
    out = []
    for n in range(cycles * n_step + 1):
        t = n * dt
        out.append(sim.solve_motion(-U * t, gait.motion(t), U, gait.pivot).loads.fz)
        sim.advance_wake()
    return np.array(out)


def test_superposition_of_heave_and_pitch_at_small_amplitude():
    """Rollup off: lift(heave + pitch) - lift(heave) - lift(pitch), relative to the lift, falls
    as amplitude^2 (the scheme is linear to first order; the lift of a symmetric section is odd
    in the amplitude, so the absolute difference is third order).  Measured relative
    differences 8.7e-3, 2.2e-3, 5.5e-4 at St = 0.1, 0.05, 0.025: ratios 3.96 and 3.99 per
    halving; the band 3.6..4.4 allows the next order (a relative a^2 ~ 1 % correction) and
    rejects first order (2) and third order (8)."""
    k, U, c = 1.0, 0.1, 0.07
    f = k * U / c
    rel = []
    for St in (0.1, 0.05, 0.025):
        a = St / k / (2 * math.sqrt(2))           # h0/c = theta0, phase 90 deg: A* k = St
        both = _towed_lift(HeavePitch.from_amplitudes(a * c, a, f, math.pi / 2))
        heave = _towed_lift(HeavePitch.from_amplitudes(a * c, 0.0, f, math.pi / 2))
        pitch = _towed_lift(HeavePitch.from_amplitudes(0.0, a, f, math.pi / 2))
        rel.append(np.max(np.abs(both - heave - pitch)) / np.max(np.abs(both)))
    print("\nsuperposition: relative difference", rel, "ratios",
          [rel[i] / rel[i + 1] for i in range(2)])
    assert rel[0] < 0.02
    for i in range(2):
        assert 3.6 < rel[i] / rel[i + 1] < 4.4


def test_self_propelled_heaving_swimmer_balances_thrust_and_drag():
    """Pure heave, A* = 0.7 (h0/c = 0.35), Li = 0.4: converges (26 cycles at N = N_step = 40)
    with |C_T,net| < 1e-4, mean thrust = mean drag to the criterion's bound (as
    tests/physics/test_swimmer.py), and the heave power is all the power (no pitch)."""
    ds = panelsim.simulate(panelsim.SwimmerCase(Li=0.4, heave=0.35, pitch_deg=0.0, DC=1.0, f=1.0,
                                                N=40, N_step=40, wake_method="direct", **PLAIN))
    assert ds.converged.item() == 1 and abs(ds.C_T_net.item()) < 1e-4
    T, D = ds.thrust_mean.item(), ds.drag_mean.item()
    assert abs(T - D) / D < 1e-4 / (0.4 / 2) * 1.0001
    assert ds.A_star_actual.item() == pytest.approx(0.7, abs=1e-12)
    assert np.all(ds.theta.values == 0.0) and np.all(ds.power_pitch.values == 0.0)
    assert ds.power_heave_mean.item() == pytest.approx(ds.power_mean.item(), rel=1e-12)
    # C_T normalised by the motion's A* (seed eq. coeffs): T / (rho c f^2 (A* c)^2)
    assert ds.C_T.item() == pytest.approx(T / (1000 * 0.07 * (0.7 * 0.07) ** 2), rel=1e-12)
