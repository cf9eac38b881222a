import math

import numpy as np
import pytest

from panelsim.geometry import teardrop, teardrop_half_thickness, points_inside, to_inertial
from panelsim.kinematics import PitchKinematics
from panelsim.errors import ParameterError


def test_teardrop_shape():
    c, b = 0.07, 0.1
    sec = teardrop(150, c, b)
    assert sec.x.shape == (151,) and sec.n_panels == 150
    assert (sec.x[0], sec.z[0]) == (c, 0.0) and (sec.x[-1], sec.z[-1]) == (c, 0.0)
    assert sec.x.min() == 0.0
    # max thickness b/2 at x = b/2; the nearest node is within one panel of it (< 1 % lower)
    assert sec.z.max() == pytest.approx(b * c / 2, rel=1e-2) and sec.z.max() <= b * c / 2
    # outward normals: the polygon's signed area is negative (clockwise node order)
    area = 0.5 * np.sum(sec.x[:-1] * sec.z[1:] - sec.x[1:] * sec.z[:-1])
    exact = math.pi * (b * c / 2) ** 2 / 2 + (c - b * c / 2) * b * c / 2
    assert -area == pytest.approx(exact, rel=2e-3)  # polygon vs exact: O(1/N^2) on the nose
    # collocation points inside, inset 15 % of the half-thickness
    assert points_inside(sec.cx, sec.cz, sec.x, sec.z).all()
    h = teardrop_half_thickness(sec.mx, c, b)
    np.testing.assert_allclose(np.hypot(sec.cx - sec.mx, sec.cz - sec.mz), 0.15 * h, rtol=1e-9)


def test_teardrop_rejects_bad_N():
    for N in (7, 9, 4, 151):
        with pytest.raises(ParameterError, match="N="):
            teardrop(N)


def test_pitch_nose_up_moves_te_down():
    x, z = to_inertial(np.array([1.0]), np.array([0.0]), 0.0, 0.0, 0.1)
    assert x[0] == pytest.approx(math.cos(0.1)) and z[0] == pytest.approx(-math.sin(0.1))


def test_continuous_signal_and_derivatives():
    kin = PitchKinematics(A_star=0.5, f=2.0, DC=1.0)
    t = np.linspace(0, 1, 2001)
    th, thd, thdd = kin(t)
    assert kin.theta0 == pytest.approx(math.asin(0.25))
    np.testing.assert_allclose(th, kin.theta0 * np.sin(4 * np.pi * t), atol=1e-15)
    np.testing.assert_allclose(np.gradient(th, t)[5:-5], thd[5:-5], rtol=0, atol=2e-4 * thd.max())


@pytest.mark.parametrize("DC", [0.2, 0.5, 0.9])
def test_intermittent_signal(DC):
    kin = PitchKinematics(A_star=0.7, f=1.0, DC=DC, envelope_m=9.0)
    t = np.linspace(0, 3 * kin.T_cycle, 60001)
    th, thd, thdd = kin(t)
    dt = t[1] - t[0]
    that = np.mod(t, kin.T_cycle) / kin.T_burst
    # analytic derivatives agree with central differences (O(dt^2) ~ 1e-6 relative), except at
    # the samples straddling a junction, where theta'' jumps and the difference errs by O(dt)
    away = (np.abs(that - 1.0) > 3 * dt / kin.T_burst) & (that > 3 * dt / kin.T_burst)
    away[:2] = away[-2:] = False
    np.testing.assert_allclose(np.gradient(th, dt)[away], thd[away], atol=1e-4 * abs(thd).max())
    # coast: theta = 0 exactly
    assert np.all(th[that > 1.0] == 0.0)
    # smooth junctions: theta and theta_dot continuous (-> 0 at t_hat = 0, 1)
    for tj in (kin.T_cycle, kin.T_cycle + kin.T_burst):
        a, b = kin(tj - 1e-7), kin(tj + 1e-7)
        assert abs(a[0] - b[0]) < 1e-9 and abs(a[1] - b[1]) < 1e-5
    # peak pitch of the enveloped signal ~0.98 theta_0 (NOTES.md)
    assert th.max() / kin.theta0 == pytest.approx(0.98, abs=0.01)


def test_dc_one_equals_continuous_signal():
    a = PitchKinematics(0.5, 1.0, 1.0)
    t = np.linspace(0, 3, 301)
    np.testing.assert_array_equal(a(t)[0], a.theta0 * np.sin(2 * np.pi * t))
