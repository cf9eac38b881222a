"""The unsteady solver against results nobody here wrote: Wagner (1925) and Garrick (1936)."""
import math

import numpy as np
import pytest

import panelsim
from panelsim.body.geometry import teardrop
from panelsim.params import Numerics
from panelsim.flow.simulation import Simulation
from panelsim.theory import garrick_pitch_le_power, garrick_pitch_le_thrust, wagner_function

pytestmark = pytest.mark.physics


def _wagner_ratio(ds_step, N=150, alpha_deg=2.0, thickness=0.02, s_max=30.0):
    """Impulsively started thin section at fixed incidence, planar wake (linear theory's
    assumptions): L(s)/L(inf) with s = 2 U t / c, L(inf) from the steady solve at the same N."""
    c, U = 1.0, 1.0
    dt = ds_step * c / (2 * U)
    sim = Simulation(teardrop(N, c, thickness),
                     Numerics(N=N, rollup=False, wake_method="direct", merge_spacing=0.0,
                              tree_near_cutoff=12.0), 1.0, dt)
    l_inf = panelsim.steady_solve("teardrop", alpha_deg, N, thickness=thickness,
                                  chord=c).C_l.item() * 0.5 * U * U * c
    s, lift = [], []
    for n in range(int(round(s_max / ds_step)) + 1):
        out = sim.solve(-U * n * dt, math.radians(alpha_deg), 0.0, U)
        s.append(2 * U * n * dt / c)
        lift.append(out.loads.fz / l_inf)
        sim.advance_wake()
    return np.array(s), np.array(lift)


def test_wagner_indicial_lift():
    s_coarse, r_coarse = _wagner_ratio(0.04)
    s_fine, r_fine = _wagner_ratio(0.02)
    probe = np.array([0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 30.0])
    err_c = np.interp(probe, s_coarse, r_coarse) - wagner_function(probe)
    err_f = np.interp(probe, s_fine, r_fine) - wagner_function(probe)
    # Measured at ds = 0.02: +0.022 at s = 0.5, +0.016 at s = 1, +0.005 at s = 5, < 2e-4 from
    # s = 20. The early excess is the finite thickness (2 %) and the one-step start of the
    # discrete wake; it shrinks with ds (first order), so both a bound and the trend are tested.
    assert np.all(np.abs(err_f) < [0.03, 0.025, 0.015, 0.007, 0.003, 0.001, 0.001])
    assert np.all(np.abs(err_f[:4]) < np.abs(err_c[:4]))
    # the lift deficit is monotone recovery toward 1 as in Wagner's function
    after = r_fine[s_fine > 0.3]
    assert np.all(np.diff(after) > -1e-6)


# docs/method.md §11: against Garrick the scheme converges at first order in 1/N, slower for
# power; the TE-panel factor 0.4 (docs/method.md §4.2) leaves a ~+5 % power offset that does not vanish with N (0.2 -> -2 %,
# 1.0 -> +15 %). Amplitudes keep St = A* k = 0.05 so nonlinear terms stay below ~4 % and the
# numerical zero-incidence drag of the thick section (C_d0 ~ 6.6e-4 at N = 150, second order
# in 1/N) is < 5 % of the thrust. Measured errors (C_T, C_P) at N = 150:
#   k = 0.5: -3.7 %, +7.9 %; k = 1: -3.7 %, +8.1 %; k = 2: -4.2 %, +9.1 %; k = 4: -4.6 %, +11.0 %
# and at N = 300: +0.9/+6.7, +0.2/+6.4, -0.4/+6.7, -0.8/+7.6 %.
GARRICK_K = [0.5, 1.0, 2.0, 4.0]


def _garrick_errors(N, k):
    ds = panelsim.simulate_prescribed(panelsim.PrescribedCase(
        A_star=0.05 / k, k=k, N=N, N_step=150, n_cycles=3, rollup=False, thickness=0.02))
    return (ds.C_T.item() / garrick_pitch_le_thrust(k) - 1,
            ds.C_P.item() / garrick_pitch_le_power(k) - 1)


@pytest.mark.parametrize("k", GARRICK_K)
def test_garrick_pitching_about_leading_edge(k):
    ct150, cp150 = _garrick_errors(150, k)
    ct300, cp300 = _garrick_errors(300, k)
    assert abs(ct150) < 0.06 and abs(cp150) < 0.13
    assert abs(ct300) < 0.015 and abs(cp300) < 0.09
    # the error shrinks with refinement (the trend, not just a value)
    assert abs(ct300) < abs(ct150) and abs(cp300) < abs(cp150)
