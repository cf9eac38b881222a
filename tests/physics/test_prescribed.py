"""Prescribed-motion physics: Kelvin's theorem and convergence under refinement
(docs/method.md §4.4, §11)."""
import math

import numpy as np
import pytest

import panelsim
from panelsim.flow.bem import BodyPose
from panelsim.body.geometry import teardrop
from panelsim.motion.kinematics import PitchKinematics
from panelsim.flow.simulation import Simulation

pytestmark = pytest.mark.physics


def _run_steps(n_steps, N=60, N_step=60, A_star=0.5, k=1.0, U=0.1, chord=0.07):
    case = panelsim.PrescribedCase(A_star=A_star, k=k, U=U, N=N, N_step=N_step)
    kin = PitchKinematics(A_star, case.f)
    dt = kin.T_burst / N_step
    sim = Simulation(teardrop(N, chord), case.numerics(), 1000.0, dt)
    for n in range(n_steps):
        th, thd, _ = kin(n * dt)
        sim.solve(-U * n * dt, float(th), float(thd), U)
        if n < n_steps - 1:
            sim.advance_wake()
    return sim


def test_kelvin_total_circulation_zero_every_step():
    """Bound (mu_top - mu_bottom at the TE) plus wake circulation is zero to round-off."""
    ds = panelsim.simulate_prescribed(panelsim.PrescribedCase(A_star=0.5, k=1.0, N=40, N_step=40,
                                                              n_cycles=2))
    bound = ds.circulation_bound.values
    total = bound + ds.circulation_wake.values
    assert np.abs(bound).max() > 1e-4           # a real, oscillating bound circulation
    assert np.abs(total).max() < 1e-12 * np.abs(bound).max() * 1e3


def test_kelvin_contour_integral_of_velocity_field():
    """The circulation of the computed velocity field around a circle enclosing body and wake
    vanishes (Kelvin), while the bound circulation itself is O(1) of U c. Trapezoid rule on a
    circle of radius R >> extent is spectrally accurate; the blob cores add O(delta^2/R^2)."""
    sim = _run_steps(90)
    wx, wz = sim.wake.x[: sim.wake.n], sim.wake.z[: sim.wake.n]
    xc, zc = 0.5 * (wx.min() + sim.last.pose.x.min()), 0.0
    R = 10.0 * (wx.max() - sim.last.pose.x.min()) + 0.1
    phi = np.linspace(0, 2 * np.pi, 4001)[:-1]
    px, pz = xc + R * np.cos(phi), zc + R * np.sin(phi)
    u, w = sim.induced_velocity(px, pz)
    circ = np.mean(-u * np.sin(phi) + w * np.cos(phi)) * 2 * np.pi * R
    gamma_b = abs(sim.last.mu_te)
    assert gamma_b > 1e-4
    # a Krasny blob holds Gamma R^2/(R^2 + delta^2) inside radius R: the residual is bounded by
    # sum|Gamma| (delta/R)^2 (R measured from the farthest vortex is >= 2/3 R)
    abs_gamma = np.abs(sim.wake.gamma[: sim.wake.n]).sum() + np.abs(np.diff(sim.last.mu)).sum()
    bound = abs_gamma * (sim.delta / (2 * R / 3)) ** 2
    assert abs(circ) < bound + 1e-12
    assert bound < 1e-3 * gamma_b   # ... and that bound is small: the test has teeth
    # a circle around the wake only (not the body) sees minus the bound circulation
    # (the wake's own circulation): check on the oldest half of the wake, far from the body
    half = sim.wake.n // 2
    old_circ = sim.wake.gamma[:half].sum()
    xo, zo = wx[:half].mean(), wz[:half].mean()
    Ro = 0.6 * (wx[:half].max() - wx[:half].min()) + 0.02
    if xo - Ro > sim.last.pose.x.max() and np.all(np.hypot(wx[half:] - xo, wz[half:] - zo) > Ro):
        u, w = sim.induced_velocity(xo + Ro * np.cos(phi), zo + Ro * np.sin(phi))
        c2 = np.mean(-u * np.sin(phi) + w * np.cos(phi)) * 2 * np.pi * Ro
        assert c2 == pytest.approx(old_circ, rel=1e-2, abs=1e-3 * gamma_b)


def test_refinement_doubling_changes_ct_cp_less_than_two_percent():
    """Refinement (the seed's discretisation criterion, docs/method.md §11): A* = 0.5, k = 1,
    N = N_step = 150 vs 300 over 4 cycles (last-cycle means)."""
    out = {}
    for n in (150, 300):
        ds = panelsim.simulate_prescribed(panelsim.PrescribedCase(A_star=0.5, k=1.0, N=n,
                                                                  N_step=n, n_cycles=4))
        out[n] = (ds.C_T.item(), ds.C_P.item())
    for i in range(2):
        assert abs(out[300][i] / out[150][i] - 1) < 0.02, out


def test_density_and_speed_independence_of_coefficients():
    """C_T, C_P and eta depend only on A*, k (and shape): change rho and U at fixed k."""
    a = panelsim.simulate_prescribed(panelsim.PrescribedCase(A_star=0.4, k=1.5, N=40, N_step=40,
                                                             n_cycles=2, rho=1000.0, U=0.1))
    b = panelsim.simulate_prescribed(panelsim.PrescribedCase(A_star=0.4, k=1.5, N=40, N_step=40,
                                                             n_cycles=2, rho=500.0, U=0.3))
    for name in ("C_T", "C_P", "eta"):
        assert b[name].item() == pytest.approx(a[name].item(), rel=1e-9)
