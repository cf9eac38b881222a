"""Theodorsen's typical section with a pitch spring and a free heave (panelsim.theory.typical_section).

Every reference here is derived in the test from facts outside the module: the equations of motion
with the loads of the public :func:`panelsim.theory.theodorsen_loads` (a separate path from the
module's own load derivatives), quasi-steady thin-airfoil theory, the still-fluid added mass of a
flat plate (Newman, Marine Hydrodynamics, sect. 4.13: pi rho b^2 in heave, pi rho b^4 / 8 in
rotation about mid-chord, parallel-axis shift for any other pivot), and time-domain cycle means.
No solver runs; the whole file takes well under a second.
"""
import math

import numpy as np
import pytest

from panelsim.errors import ParameterError
from panelsim.theory import (
    added_heave_mass,
    added_pitch_inertia,
    divergence_stiffness,
    free_heave_response,
    garrick_coefficients,
    pitch_spring_response,
    section_power,
    section_response,
    theodorsen_loads,
)

# an arbitrary SI section, so that the nondimensionalisation is exercised too
RHO, U, C = 998.0, 0.37, 0.08


def _si(resp):
    """Dimensional structure of a response: K, I, D, m, K_h, D_h, omega."""
    q = RHO * U * U
    return dict(K=resp.K_star * q * C * C, I=resp.I_star * RHO * C**4,
                D=resp.D_star * RHO * U * C**3, m=resp.m_star * RHO * C * C,
                Kh=resp.Kh_star * q, Dh=resp.Dh_star * RHO * U * C,
                w=2.0 * math.pi * resp.k * U / C)


def _loads_si(resp):
    """Complex amplitudes (SI, drive's sine clock) of lift and moment of the realised motion, from
    the public theodorsen_loads (whose clock has the heave at phase 0: shift it back)."""
    h, th = resp.h, resp.theta
    shift = float(np.angle(h)) if abs(h) > 0 else 0.0
    cl, cm = theodorsen_loads(resp.k, abs(h), abs(th), float(np.angle(th)) - shift, resp.pivot)
    e = np.exp(1j * shift)
    return 0.5 * RHO * U * U * C * cl * e, 0.5 * RHO * U * U * C * C * cm * e


CASES = [  # (pivot, kwargs of section_response)
    (0.0, dict(k=1.0, K_star=2.0, theta_b0=0.05)),
    (0.0, dict(k=0.3, K_star=0.7, I_star=0.05, D_star=0.02, theta_b0=0.05)),
    (0.35, dict(k=0.8, K_star=3.0, I_star=0.01, D_star=0.1, theta_b0=0.03, h0=0.1,
                heave_phase=0.7)),
    (0.0, dict(k=1.2, K_star=1.5, theta_b0=0.0, h0=0.1)),                   # heave-driven
    (0.25, dict(k=0.6, theta_b0=0.05, free_heave=True, m_star=0.5, Kh_star=3.0, Dh_star=0.4)),
    (0.0, dict(k=0.9, theta_b0=0.05, free_heave=True, m_star=0.0)),       # zero-lift constraint
    (0.5, dict(k=0.4, K_star=4.0, I_star=0.02, D_star=0.05, theta_b0=0.05, free_heave=True,
               m_star=0.1, Kh_star=1.0, Dh_star=0.2)),                     # both free
]


@pytest.mark.parametrize("pivot,kw", CASES)
def test_equations_of_motion_hold_with_theodorsen_loads(pivot, kw):
    """The realised motion satisfies I th'' + D (th' - th_b') + K (th - th_b) = M and
    m z'' + D_h z' + K_h z = L in SI with Theodorsen's loads from theodorsen_loads.
    Tolerance 1e-9 of the largest term: both sides are a few complex products in double
    precision (roundoff ~1e-15), so this only allows for the conditioning of the 2x2 solve."""
    r = section_response(pivot=pivot, **kw)
    s = _si(r)
    w = s["w"]
    L, M = _loads_si(r)
    z = r.h * C
    if math.isfinite(r.K_star):
        terms = [-w * w * s["I"] * r.theta, 1j * w * s["D"] * (r.theta - r.theta_b),
                 s["K"] * (r.theta - r.theta_b), -M]
        assert abs(sum(terms)) <= 1e-9 * max(abs(t) for t in terms)
    else:
        assert r.theta == r.theta_b
    if r.free_heave:
        terms = [-w * w * s["m"] * z, 1j * w * s["Dh"] * z, s["Kh"] * z, -L]
        # scale: also the lift the pitch alone would give (the zero-lift case has L ~ 1e-15)
        l_pitch = 0.5 * RHO * U * U * C * abs(theodorsen_loads(r.k, 0.0, abs(r.theta), 0.0,
                                                                r.pivot)[0])
        assert abs(sum(terms)) <= 1e-9 * max([abs(t) for t in terms] + [l_pitch])
    else:
        assert abs(r.h - kw.get("h0", 0.0) * np.exp(1j * kw.get("heave_phase", 0.0))) < 1e-15


@pytest.mark.parametrize("pivot,kw", CASES)
def test_energy_balance_actuator_equals_fluid_plus_damper(pivot, kw):
    """Mean actuator power = mean fluid power + mean damper power.  The fluid and damper powers
    are time-domain means of -(L z' + M th') and D (th' - th_b')^2 + D_h z'^2 on 64 samples of
    one period, with the loads from theodorsen_loads; the actuator power is the module's (spring
    base moment x base rate, or the prescribed DOF's load x rate).  The uniform-sample mean of a
    degree-2 trigonometric polynomial over a period is exact for >= 3 samples, so the tolerance
    1e-9 of the actuator power is roundoff with margin.  Garrick's C_P must be the same fluid
    power (it comes from a separate formula), and the damper power is never negative."""
    r = section_response(pivot=pivot, **kw)
    s = _si(r)
    w = s["w"]
    L, M = _loads_si(r)
    t = np.arange(64) * (2.0 * math.pi / w) / 64
    ph = lambda X: np.imag(X * np.exp(1j * w * t))   # noqa: E731
    zd = ph(1j * w * r.h * C)
    thd, thbd = ph(1j * w * r.theta), ph(1j * w * r.theta_b)
    p_fluid = np.mean(-(ph(L) * zd + ph(M) * thd))
    p_damp = np.mean((s["D"] if math.isfinite(r.K_star) else 0.0) * (thd - thbd) ** 2
                     + (s["Dh"] if r.free_heave else 0.0) * zd**2)
    pw = section_power(r)
    norm = RHO * C * (w / (2 * math.pi)) ** 2 * (pw.A_star * C) ** 2 * U
    assert pw.C_P_actuator * norm == pytest.approx(p_fluid + p_damp, rel=1e-9,
                                                   abs=1e-9 * abs(pw.C_P_actuator * norm))
    assert pw.C_P * norm == pytest.approx(p_fluid, rel=1e-9)
    assert pw.C_P_damper * norm == pytest.approx(p_damp, rel=1e-9, abs=1e-300)
    assert pw.C_P_damper >= 0.0


@pytest.mark.parametrize("k", [0.1, 1.0, 3.0])
@pytest.mark.parametrize("pivot", [0.0, 0.5])
def test_stiff_spring_is_the_rigid_gait(k, pivot):
    """K* = 1e8: theta = theta_b.  The deflection is (|M_theta| + w^2 I)/K in any units, at most
    ~3e2 / 4e8 in the semichord units for these k and I* (w = pi k <= 9.4, |M_theta| < 2e2),
    so 1e-6 on the ratio and on the phase (rad) is a bound, not a fit.  Passive pitch driven by
    heave stays at theta ~ |M_z| 2 h0 / K: the heave's added-mass moment pi w^2 |a| 2 h0 < 6e2 per
    chord of heave at k = 3, so < 5e-6 rad per chord.  C_T, C_P equal Garrick's rigid gait
    (smooth in the amplitudes, so they move by the same relative order)."""
    r = pitch_spring_response(k, 1e8, I_star=0.05, D_star=0.01, pivot=pivot)
    assert abs(abs(r) - 1.0) < 1e-6 and abs(np.angle(r)) < 1e-6
    assert abs(pitch_spring_response(k, 1e8, pivot=pivot, theta_b0=0.0, h0=1.0)) < 5e-6
    resp = section_response(k, pivot, K_star=1e8, theta_b0=0.1, h0=0.2, heave_phase=-1.2)
    ct, cp = garrick_coefficients(k, 0.2, 0.1, 1.2, pivot)   # pitch leads heave by +1.2
    pw = section_power(resp)
    assert pw.C_T == pytest.approx(ct, rel=1e-5, abs=1e-6)
    assert pw.C_P == pytest.approx(cp, rel=1e-5, abs=1e-6)
    rigid = section_power(section_response(k, pivot, theta_b0=0.1, h0=0.2, heave_phase=-1.2))
    assert rigid.C_T == pytest.approx(ct, rel=1e-12) and rigid.C_P == pytest.approx(cp, rel=1e-12)
    # rigid link: the actuator supplies exactly the fluid power, nothing is damped
    assert rigid.C_P_actuator == pytest.approx(rigid.C_P, rel=1e-12) and rigid.C_P_damper == 0


@pytest.mark.parametrize("k", [0.2, 1.0, 4.0])
def test_heavy_or_stiff_heave_does_not_move(k):
    """m* = 1e8 or K_h* = 1e8 give zero heave.  |h| ~ |L_theta| theta / (w^2 m or K_h): the
    lift per radian is < 1e3 in semichord units here, so |h| / theta < 1e-5 is a bound."""
    for kw in (dict(m_star=1e8), dict(m_star=0.1, Kh_star=1e8)):
        assert abs(free_heave_response(k, theta0=1.0, pivot=0.0, **kw)) < 1e-5
    # the same heavy heave leaves Garrick's pitching-only coefficients
    r = section_response(k, 0.0, theta_b0=0.05, free_heave=True, m_star=1e10)
    ct, cp = garrick_coefficients(k, 0.0, 0.05, 0.0, 0.0)
    assert section_power(r).C_T == pytest.approx(ct, rel=1e-6)


K_QS = 1e-9  # quasi-steady: C(k) - 1 ~ k_T ln k_T ~ 6e-8, the rate terms ~ k_T ~ 3e-9


@pytest.mark.parametrize("pivot", [0.0, 0.1, 0.25, 0.5, 0.75])
@pytest.mark.parametrize("K_star", [0.3, 2.0, 10.0])
def test_static_limit_of_the_pitch_spring(pivot, K_star):
    """k -> 0: theta / theta_b = K / (K - dM/dtheta) with thin-airfoil theory: lift
    1/2 rho U^2 c 2 pi theta at the quarter chord, so the nose-up moment about x_p is
    L (x_p - c/4) and dM/dtheta / (rho U^2 c^2) = pi (pivot - 1/4).  The unsteady terms are
    O(k_T |ln k_T|) ~ 1e-7 at k = 1e-9, amplified by |K / (K - dM/dtheta)| <= 3 here; the
    tolerance 1e-5 (relative, times that amplification) bounds it.  Pivot 0.5 with K* = 0.3 is
    below K_div* = pi/4: the static branch is then negative (and statically unstable, see the
    divergence test), but the formula still holds."""
    dM = math.pi * (pivot - 0.25)
    expect = K_star / (K_star - dM)
    r = pitch_spring_response(K_QS, K_star, pivot=pivot)
    assert abs(r - expect) < 1e-5 * abs(expect) * max(1.0, abs(expect))
    assert divergence_stiffness(pivot) == pytest.approx(dM, rel=1e-15, abs=1e-15)


def test_divergence_pivot_aft_of_quarter_chord_and_none_at_the_le():
    """Pivot at mid-chord: K_div* = pi/4, and |theta/theta_b| = (1 + eps)/eps blows up as
    K* = K_div* (1 + eps) -> K_div*.  Tolerance 1e-3 relative: the unsteady perturbation of the
    denominator is ~1e-7, against eps K_div >= 8e-4 at eps = 1e-3.  Leading edge: the quasi-steady
    moment is restoring (dM/dtheta = -pi/4), K/(K + pi/4) lies in (0, 1) and increases
    monotonically with K*: no divergence for any K* >= 0 (K* -> 0 gives theta -> 0, the foil
    weathervanes at zero moment about its LE, where the quasi-steady moment is nonzero)."""
    kd = divergence_stiffness(0.5)
    assert kd == pytest.approx(math.pi / 4)
    for eps in (1e-1, 1e-2, 1e-3):
        r = pitch_spring_response(K_QS, kd * (1.0 + eps), pivot=0.5)
        assert abs(r) == pytest.approx((1.0 + eps) / eps, rel=1e-3)
        assert abs(np.angle(r)) < 1e-3
    assert divergence_stiffness(0.0) < 0
    Ks = np.geomspace(1e-3, 1e3, 40)
    le = np.array([pitch_spring_response(K_QS, K, pivot=0.0) for K in Ks])
    assert np.all(np.abs(le) < 1) and np.all(np.diff(np.abs(le)) > 0)
    np.testing.assert_allclose(le.real, Ks / (Ks + math.pi / 4), rtol=1e-6)


def _plate_added_inertia(pivot):
    """Newman: pi rho b^4 / 8 about mid-chord + pi rho b^2 (x_p - c/2)^2 (parallel axis), / rho c^4."""
    b = 0.5
    return math.pi * b**4 / 8 + math.pi * b * b * (pivot - 0.5) ** 2


@pytest.mark.parametrize("pivot", [0.0, 0.25, 0.5])
def test_still_fluid_added_inertia_and_resonance(pivot):
    """U -> 0 at fixed dimensional K, I and omega (so k -> inf, K* = K / (rho U^2 c^2) -> inf):
    theta / theta_b -> K / (K - omega^2 (I + I_a)) with the plate's added inertia I_a, an
    undamped resonance at omega_n = sqrt(K / (I + I_a)).  The remaining fluid terms are O(1/k_T)
    (the circulatory moment and the U-proportional added-mass damping), k_T ~ 1e4 here, so
    2e-3 relative is ~10x that.  LE: I_a = 9 pi / 128 rho c^4 = 0.221 rho c^4 (the issue)."""
    Ia = _plate_added_inertia(pivot)
    assert added_pitch_inertia(pivot) == pytest.approx(Ia, rel=1e-14)
    if pivot == 0.0:
        assert Ia == pytest.approx(0.2209, abs=1e-4)
    K, I, u = 1.0, 0.05, 1e-4            # rho = c = 1
    wn = math.sqrt(K / (I + Ia))
    for w in (0.3 * wn, 0.8 * wn, 1.5 * wn, 4.0 * wn):
        k = w / (2 * math.pi) / u
        r = pitch_spring_response(k, K / u**2, I_star=I, pivot=pivot)
        assert r.real == pytest.approx(K / (K - w * w * (I + Ia)), rel=2e-3)
        assert abs(r.imag) < 2e-3 * abs(r)
    # near resonance the response is only limited by the O(U) fluid damping: |r| ~ k_T
    k = wn / (2 * math.pi) / u
    assert abs(pitch_spring_response(k, K / u**2, I_star=I, pivot=pivot)) > 0.05 * math.pi * k


@pytest.mark.parametrize("pivot", [0.0, 0.25, 0.7])
def test_still_fluid_free_heave(pivot):
    """U -> 0: the fluid force is -m_a a_mid with m_a = pi rho b^2 and a_mid the acceleration of
    the mid-chord, z - (c/2 - x_p) theta, so (m + m_a) z'' + K_h z = m_a (c/2 - x_p) theta''.
    O(1/k_T) ~ 1e-4 corrections; 2e-3 relative."""
    ma = math.pi * 0.25
    assert added_heave_mass() == pytest.approx(ma, rel=1e-15)
    m, Kh, u = 0.3, 2.0, 1e-4              # rho = c = 1
    for w in (0.5, 1.0, 5.0):
        k = w / (2 * math.pi) / u
        h = free_heave_response(k, m, Kh_star=Kh / u**2, theta0=1.0, pivot=pivot)
        expect = -ma * (0.5 - pivot) * w * w / (Kh - w * w * (m + ma))
        assert h.real == pytest.approx(expect, rel=2e-3)
        assert abs(h.imag) < 2e-3 * abs(expect)


@pytest.mark.parametrize("pivot", [0.0, 0.5])
def test_static_free_heave_on_a_spring(pivot):
    """k -> 0: K_h z = quasi-steady lift pi rho U^2 c theta (the heave rate vanishes), so
    z / c = pi theta / K_h*, for any pivot; relative 1e-5 as in the pitch static test."""
    for Kh in (0.5, 5.0):
        h = free_heave_response(K_QS, 1.0, Kh_star=Kh, Dh_star=0.3, theta0=1.0, pivot=pivot)
        assert abs(h - math.pi / Kh) < 1e-5 * math.pi / Kh


def test_damper_only_dissipates_and_inputs_are_checked():
    """D* > 0 gives a positive damper power; negative, NaN and non-positive k are refused."""
    for D in (0.01, 0.3, 3.0):
        r = section_response(0.5, 0.0, K_star=1.0, D_star=D, theta_b0=0.05)
        assert section_power(r).C_P_damper > 0
    for bad in (dict(K_star=-1.0), dict(K_star=1.0, I_star=float("nan")),
                dict(free_heave=True, m_star=-0.1), dict(K_star=1.0, D_star=float("inf"))):
        with pytest.raises(ParameterError):
            section_response(0.5, 0.0, theta_b0=0.05, **bad)
    with pytest.raises(ParameterError):
        section_response(0.0, 0.0, K_star=1.0, theta_b0=0.05)
