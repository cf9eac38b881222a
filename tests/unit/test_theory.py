"""Checks of panelsim.theory against facts that do not come from the code under test.

Each tolerance is justified next to it: either the size of a known truncation term, the rounding
of a published table, or a measured discretisation error of the check itself (with margin).
"""
import math
import warnings

import numpy as np
import pytest
from scipy import integrate, optimize, special

from panelsim.theory import linear as th
from panelsim.errors import ParameterError
from panelsim.theory import (
    garrick_coefficients,
    garrick_efficiency,
    linear_a_star,
    theodorsen_lift,
    theodorsen_loads,
    garrick_pitch_le_power,
    garrick_pitch_le_thrust,
    garrick_wake_function,
    theodorsen,
    vandevooren_cl,
    vandevooren_nodes,
    vandevooren_surface_cp,
    wagner_function,
    wagner_jones,
)


# ------------------------------------------------------------------------------------------
# Theodorsen
# ------------------------------------------------------------------------------------------
def test_theodorsen_zero_and_shape():
    assert theodorsen(0.0) == 1.0 + 0.0j
    ks = np.array([[0.0, 0.1], [1.0, 10.0]])
    c = theodorsen(ks)
    assert c.shape == ks.shape and np.iscomplexobj(c)
    # F even, G odd in k
    np.testing.assert_allclose(theodorsen(-ks), np.conj(c), rtol=0, atol=1e-15)


def test_theodorsen_published_table():
    # Theodorsen's tabulated F, G (NACA 496; reproduced in Bisplinghoff, Ashley & Halfman,
    # Table 5-1), 4 decimals -> rounding error <= 5e-5; tolerance 1e-4.
    table = {0.1: (0.8319, -0.1723), 0.5: (0.5979, -0.1507), 1.0: (0.5394, -0.1003),
             2.0: (0.5129, -0.0577)}
    for k, (F, G) in table.items():
        c = theodorsen(k)
        assert abs(c.real - F) < 1e-4 and abs(c.imag - G) < 1e-4, (k, c)


def test_theodorsen_against_modified_bessel_form():
    # Independent evaluation: C(k) = K1(ik) / (K0(ik) + K1(ik)) (Laplace-variable form; scipy's
    # complex kv is a different AMOS path from hankel2e).  Both are double-precision special
    # functions of moderate argument: agreement to 1e-11 absolute is expected.
    ks = np.logspace(-6, 3, 60)
    p = 1j * ks
    ref = special.kv(1, p) / (special.kv(0, p) + special.kv(1, p))
    np.testing.assert_allclose(theodorsen(ks), ref, rtol=0, atol=1e-11)


def test_theodorsen_asymptotes():
    # small k: C = 1 - pi k/2 + i k (ln(k/2) + gamma) + O(k^2 ln^2 k)
    for k in (1e-7, 1e-5, 1e-3):
        approx = 1 - np.pi * k / 2 + 1j * k * (np.log(k / 2) + np.euler_gamma)
        assert abs(theodorsen(k) - approx) < 5 * (k * np.log(k)) ** 2
    # large k: C = 1/2 - i/(8k) + O(1/k^2) (Hankel asymptotics); C(inf) = 1/2
    for k in (1e2, 1e3, 1e5, 1e12):
        assert abs(theodorsen(k) - (0.5 - 1j / (8 * k))) < 0.1 / k**2
    assert theodorsen(np.inf) == 0.5
    # the switch-over points of the implementation are seamless (asymptotic error < 1e-13 there)
    for k0 in (th._SMALL_KT, th._LARGE_KT):
        below, above = theodorsen(k0 * (1 - 1e-9)), theodorsen(k0 * (1 + 1e-9))
        assert abs(below - above) < 1e-13


# ------------------------------------------------------------------------------------------
# Garrick
# ------------------------------------------------------------------------------------------
def test_wake_function_limits():
    assert garrick_wake_function(np.inf) == 3 / 16
    # w(k) - 3/16 ~ O(1/k^2): 1e-5 at k = 1e3 is generous
    assert abs(garrick_wake_function(1e3) - 3 / 16) < 1e-5
    ks = np.logspace(-3, 3, 200)
    w = garrick_wake_function(ks)
    # docs/method.md §11 claim: w(k) >= 3/16 for every k (so c1 - c2 w <= c1 - 3 c2/16)
    assert np.all(w > 3 / 16)
    # k -> 0: w ~ (F - |C|^2)/(pi k)^2 ~ 1/(2 k)  (F - |C|^2 ~ pi k_T/2 with k_T = pi k);
    # relative correction O(k ln^2 k), measured 3.4e-4 at k = 1e-4: tolerance 2e-3
    assert abs(garrick_wake_function(1e-4) * 2 * 1e-4 - 1) < 2e-3


def test_garrick_pure_heave_matches_garrick_heave_results():
    # Garrick (1936): for pure heave h = h0 cos(wt), mean thrust = pi rho b w^2 h0^2 (F^2+G^2),
    # mean power = pi rho b U w^2 h0^2 F, whatever the (unused) pitch axis.  Same algebra,
    # round-off only: rtol 1e-12.
    ks = np.array([0.05, 0.3, 1.0, 3.0, 20.0])
    C = theodorsen(ks)
    for a in (-1.0, 0.0, 0.7):
        T, P = th._garrick_mean_loads(ks, a=a, h0=0.3, alpha0=0.0)
        np.testing.assert_allclose(T, np.pi * ks**2 * 0.09 * np.abs(C) ** 2, rtol=1e-12)
        np.testing.assert_allclose(P, np.pi * ks**2 * 0.09 * C.real, rtol=1e-12)


def test_garrick_energy_balance_any_motion():
    # Wake energy flux E = P - T U must depend only on the 3/4-chord upwash Q (the wake is
    # driven only by Q): E = pi rho b U (F - |C|^2) |Q|^2 >= 0.  The thrust (suction + tilted normal
    # force) and the power (force x heave rate + moment x pitch rate) are computed from different
    # Theodorsen/Garrick expressions, so a sign or factor error in any of them breaks this.
    rng = np.random.default_rng(1)
    for _ in range(25):
        kt = 10 ** rng.uniform(-2, 1.5)
        a = rng.uniform(-1.5, 1.5)
        h0, al0, ph = rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(0, 2 * np.pi)
        T, P = th._garrick_mean_loads(kt, a=a, h0=h0, alpha0=al0, phase=ph)
        C = theodorsen(kt)
        al = al0 * np.exp(1j * ph)
        Q = al + 1j * kt * h0 + (0.5 - a) * 1j * kt * al
        E = np.pi * (C.real - abs(C) ** 2) * abs(Q) ** 2
        assert C.real - abs(C) ** 2 > 0
        assert abs((P - T) - E) < 1e-12 * (abs(P) + abs(T) + 1)


def test_garrick_quasi_steady_limit_no_thrust():
    # A plate at a steady angle feels no streamwise force (d'Alembert): the suction cancels the
    # tilted normal force.  Dimensional mean thrust / (rho U^2 b theta0^2) -> 0 as k -> 0,
    # at the rate O(k) (circulatory F - |C|^2 ~ pi k/2): 1e-5 at k_T = 1e-6.
    for a in (-1.0, -0.5, 0.0, 0.5):
        T, P = th._garrick_mean_loads(1e-6, a=a, h0=0.0, alpha0=1.0)
        assert abs(T) < 1e-5 and abs(P) < 1e-5


def test_garrick_le_thrust_equals_notes_closed_form():
    # docs/method.md §8.3: C_T = (pi^3/8)(3/4 - w(k)).  garrick_pitch_le_thrust goes through the general
    # heave+pitch expressions at a = -1; garrick_wake_function is the seed's formula.  Agreement to
    # round-off (1e-11 relative; the 1/k^2 terms cancel, costing a few digits at k = 0.01).
    ks = np.logspace(-2, 2, 81)
    ref = np.pi**3 / 8 * (0.75 - garrick_wake_function(ks))
    np.testing.assert_allclose(garrick_pitch_le_thrust(ks), ref, rtol=1e-11, atol=1e-11)


def test_garrick_le_power_closed_form():
    # Hand derivation (a = -1, h = 0): C_P = (pi^3/16)[3(1+F)/2 + G/(pi k)].  Round-off only.
    ks = np.logspace(-2, 2, 81)
    c = theodorsen(np.pi * ks)
    ref = np.pi**3 / 16 * (1.5 * (1 + c.real) + c.imag / (np.pi * ks))
    np.testing.assert_allclose(garrick_pitch_le_power(ks), ref, rtol=1e-12, atol=1e-12)


def test_garrick_le_scaling_with_axis_helper():
    # The public coefficients are the helper's dimensional means over rho S_p f^2 A^2 (U):
    # with rho = U = b = theta0 = 1, S_p = 2, A = 4, f = k_T/(2 pi).
    k = 0.7
    kt = np.pi * k
    T, P = th._garrick_mean_loads(kt, a=-1.0, alpha0=1.0)
    norm = 2 * (kt / (2 * np.pi)) ** 2 * 16
    assert garrick_pitch_le_thrust(k) == pytest.approx(T / norm, rel=1e-14)
    assert garrick_pitch_le_power(k) == pytest.approx(P / norm, rel=1e-14)


def test_garrick_le_high_k_added_mass_limit():
    # k -> inf: C -> 1/2, w -> 3/16: C_T -> 9 pi^3/128; C_P -> added mass 3 pi^3/32 plus the
    # circulatory 3 pi^3/64 = 9 pi^3/64; efficiency -> 1/2.  Corrections are O(1/k^2) in C_T
    # and O(1/k^2) in C_P (G/(pi k) ~ -1/(8 pi^2 k^2)): rel 1e-6 at k = 1e3.
    assert garrick_pitch_le_thrust(1e3) == pytest.approx(9 * np.pi**3 / 128, rel=1e-6)
    assert garrick_pitch_le_power(1e3) == pytest.approx(9 * np.pi**3 / 64, rel=1e-6)
    assert garrick_pitch_le_thrust(np.inf) == pytest.approx(9 * np.pi**3 / 128, rel=1e-15)
    assert garrick_pitch_le_power(np.inf) == pytest.approx(9 * np.pi**3 / 64, rel=1e-15)


def test_garrick_le_low_k_power():
    # Quasi-steady limit: dimensional power/(rho U^3 b theta0^2) = C_P * 8 k_T^2/pi^2 -> 0.
    # It behaves like (pi/2) k_T^2 (3 + gamma + ln(k_T/2)): faster than O(k), so < 0.1 k here.
    for k in (1e-3, 1e-5):
        assert abs(garrick_pitch_le_power(k) * 8 * (np.pi * k) ** 2 / np.pi**2) < 0.1 * k
    # With the small-k expansion of C (F = 1 - pi k_T/2, G/k_T = ln(k_T/2) + gamma):
    # C_P -> (pi^3/16)(3 + gamma + ln(pi k/2)) -> -inf, error O(k ln^2 k) (measured 1.2 k ln^2 k;
    # tolerance 3 k ln^2 k).
    for k in (1e-6, 1e-5, 1e-4):
        asym = np.pi**3 / 16 * (3 + np.euler_gamma + np.log(np.pi * k / 2))
        assert abs(garrick_pitch_le_power(k) - asym) < 3 * k * np.log(k) ** 2
    assert garrick_pitch_le_power(0.0) == -np.inf
    assert garrick_pitch_le_thrust(0.0) == -np.inf


def test_garrick_le_thrust_sign_change_and_efficiency():
    ks = np.logspace(-3, 3, 300)
    ct, cp = garrick_pitch_le_thrust(ks), garrick_pitch_le_power(ks)
    # drag at low k (circulatory drag ~ 1/k dominates), thrust at high k, one crossing
    assert garrick_pitch_le_thrust(0.05) < 0 < garrick_pitch_le_thrust(1.0)
    assert np.all(np.diff(ct) > 0)
    k0 = optimize.brentq(garrick_pitch_le_thrust, 0.05, 1.0, xtol=1e-12)
    # the root is where the closed form 3/4 = w(k): independent function, round-off tolerance
    assert garrick_wake_function(k0) == pytest.approx(0.75, abs=1e-10)
    assert 0.15 < k0 < 0.25
    # where thrust > 0, the power is positive and 0 < eta < 1 (eta = 1 - E/P with wake energy E>0)
    m = ct > 0
    assert m.sum() > 100
    assert np.all(cp[m] > 0)
    eta = ct[m] / cp[m]
    assert np.all((eta > 0) & (eta < 1))
    assert eta[-1] == pytest.approx(0.5, abs=1e-6)   # k = 1e3, O(1/k^2)


def test_garrick_rejects_negative_k():
    with pytest.raises(ParameterError):
        garrick_pitch_le_thrust(-0.1)
    with pytest.raises(ParameterError):
        garrick_pitch_le_power([0.1, -1.0])


# ------------------------------------------------------------------------------------------
# Wagner
# ------------------------------------------------------------------------------------------
def _wagner_fourier(s):
    """Independent route: Phi(s) = (2/pi) int_0^inf F(k)/k sin(ks) dk
    = 1 + (2/pi) int_0^inf (F(k) - 1)/k sin(ks) dk   (s > 0; int sin(ks)/k = pi/2),
    Fourier (QAWF) integral of Theodorsen's F from the Hankel form."""
    def f(k):
        return (np.real(theodorsen(k)) - 1.0) / k if k > 0 else -np.pi / 2
    val, _ = integrate.quad(f, 0, np.inf, weight="sin", wvar=s, limlst=100)
    return 1.0 + 2.0 / np.pi * val


def test_wagner_endpoints():
    # Phi(0) = 1/2 is not built in: it is the integral identity int = 1/2 of the branch-cut
    # representation; quadrature tolerance 1e-11 -> assert 1e-9.
    assert wagner_function(0.0) == pytest.approx(0.5, abs=1e-9)
    assert wagner_function(np.inf) == 1.0
    assert wagner_function(-1.0) == 0.0
    assert wagner_jones(0.0) == pytest.approx(0.5, abs=1e-15)
    assert wagner_jones(1e4) == pytest.approx(1.0, abs=1e-15)
    # the published coefficients (R.T. Jones 1938), evaluated by hand at s = 10
    assert wagner_jones(10.0) == pytest.approx(1 - 0.165 * math.exp(-0.455) - 0.335 * math.exp(-3.0),
                                               rel=1e-15)
    np.testing.assert_allclose(wagner_jones(np.array([-2.0, 0.0])), [0.0, 0.5], rtol=0, atol=1e-15)


def test_wagner_against_fourier_representation():
    # Two different integrals of two different special-function forms; measured agreement 3e-11,
    # QAWF error estimate ~1e-8: tolerance 1e-7 (1000x better than the required 1e-4).
    s = np.array([0.2, 1.0, 5.0, 20.0, 50.0])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", integrate.IntegrationWarning)
        ref = np.array([_wagner_fourier(v) for v in s])
    np.testing.assert_allclose(wagner_function(s), ref, rtol=0, atol=1e-7)


def test_wagner_large_s_asymptote():
    # C(p) = 1 + p ln p + O(p) near p = 0  =>  Phi(s) = 1 - 1/s + O(ln s / s^2)
    for s in (1e2, 1e3, 1e5):
        assert abs(wagner_function(s) - (1 - 1 / s)) < 10 * np.log(s) / s**2


def test_wagner_monotone_and_jones():
    s = np.linspace(0, 50, 401)
    phi = wagner_function(s)
    assert phi.shape == s.shape
    assert np.all(np.diff(phi) > 0)
    # Jones' two-exponential fit: measured max |exact - Jones| = 0.0066 (s ~ 6.5) on [0, 50]
    # (0.0064 at s = 1, 0.0063 at s = 50).  Bound 0.007; and it must be a good fit (> 0.005
    # somewhere would be fine, < 0.001 everywhere would mean the "exact" is just Jones).
    d = np.abs(phi - wagner_jones(s))
    assert d.max() < 0.007
    assert d.max() > 0.001


# ------------------------------------------------------------------------------------------
# Van de Vooren
# ------------------------------------------------------------------------------------------
def _vdv_independent(theta, eps, tau_deg, c):
    """Map via principal-branch complex powers: (zeta-a)^k (zeta-eps a)^(1-k)
    = -(a - zeta)^k (eps a - zeta)^(1-k), valid on the open contour 0 < theta < 2 pi."""
    kap = 2 - tau_deg / 180
    a = c / 2 * (1 + eps) ** (kap - 1) / 2 ** (kap - 1)
    zeta = a * np.exp(1j * theta)
    return -((a - zeta) ** kap) * (eps * a - zeta) ** (1 - kap) + c


@pytest.mark.parametrize("eps,tau,c", [(0.05, 18.0, 1.0), (0.1, 0.0, 0.07), (0.2, 40.0, 2.0)])
def test_vdv_nodes_geometry(eps, tau, c):
    N = 200
    x, z = vandevooren_nodes(N, eps, tau, chord=c)
    assert x.shape == z.shape == (N + 1,)
    assert (x[0], z[0]) == (c, 0.0) and (x[-1], z[-1]) == (c, 0.0)      # closes, TE exact
    assert (x[N // 2], z[N // 2]) == (0.0, 0.0)                        # LE exact
    assert x.min() >= 0.0 and x.max() <= c                              # LE/TE are the extremes
    assert np.all(z[1:N // 2] < 0) and np.all(z[N // 2 + 1:-1] > 0)      # lower then upper
    np.testing.assert_allclose(x, x[::-1], rtol=0, atol=1e-15 * c)       # symmetric section
    np.testing.assert_allclose(z, -z[::-1], rtol=0, atol=1e-15 * c)
    # on the exact contour: independent evaluation of the map (round-off 1e-13 c)
    theta = 2 * np.pi * (1 - np.arange(N + 1) / N)
    zi = _vdv_independent(theta[1:-1], eps, tau, c)
    np.testing.assert_allclose(x[1:-1] + 1j * z[1:-1], zi, rtol=0, atol=1e-13 * c)
    # uniform circle-angle spacing clusters nodes at both edges
    ds = np.hypot(np.diff(x), np.diff(z))
    assert ds[0] < 0.2 * ds[N // 4] and ds[N // 2] < ds[N // 4]


@pytest.mark.parametrize("tau", [5.0, 18.0, 40.0])
def test_vdv_trailing_edge_angle(tau):
    # Secant angle from the TE to node j: tau + O(theta_j); Richardson from j = 1, 2 removes the
    # O(theta) term: measured error 6e-8 deg at N = 4000; tolerance 1e-5 deg.
    x, z = vandevooren_nodes(4000, 0.1, tau)

    def angle(j):
        up = np.arctan2(z[-1 - j], x[-1 - j] - 1.0)
        lo = np.arctan2(z[j], x[j] - 1.0)
        return 360.0 - math.degrees(up - lo)

    assert 2 * angle(1) - angle(2) == pytest.approx(tau, abs=1e-5)


def test_vdv_thickness_grows_with_epsilon():
    t = [2 * vandevooren_nodes(400, e, 10.0)[1].max() for e in (0.0, 0.05, 0.1, 0.2)]
    assert np.all(np.diff(t) > 0)
    assert t[0] > 0  # tau > 0 alone gives a finite thickness


def test_vdv_te_speed_vanishes():
    # tau > 0: q ~ |zeta - a|^(2 - kappa) = theta^(tau/pi) near the TE.  Check the value 0 at the
    # TE nodes and the power law on the nodes next to it (ratio of q/theta^(tau/pi) at theta and
    # theta/2 -> 1; O(theta) corrections, 1e-3 at theta = 2 pi / 2e4).
    for tau in (18.0, 60.0):
        ex = tau / 180.0
        d = vandevooren_surface_cp(0.1, tau, 4.0, n_points=20000)
        d2 = vandevooren_surface_cp(0.1, tau, 4.0, n_points=40000)
        assert d["speed"][0] == 0.0 and d["speed"][-1] == 0.0
        for j_end in (1, -2):
            th1 = 2 * np.pi / 20000
            r = (d["speed"][j_end] / th1**ex) / (d2["speed"][j_end] / (th1 / 2) ** ex)
            assert abs(r - 1) < 1e-3
        assert d["speed"][1] < 0.5 * d["speed"][5000]
    # cusped tau = 0: finite TE speed (1 - eps) cos(alpha); neighbour node within O(theta)
    d = vandevooren_surface_cp(0.1, 0.0, 4.0, n_points=20000)
    q_te = 0.9 * math.cos(math.radians(4.0))
    assert d["speed"][-1] == pytest.approx(q_te, rel=1e-15)
    assert d["speed"][-2] == pytest.approx(q_te, rel=2e-3)
    assert d["speed"][1] == pytest.approx(q_te, rel=2e-3)


def test_vdv_speed_from_potential_differences():
    # Independent of dz/dzeta: the surface potential is phi = 2aU[cos(theta - alpha)
    # - theta sin(alpha)]; u_t = dphi/ds by central differences over the node polyline.
    # Both errors are O(h^2) (measured 2.8e-6 at n = 8000, 4x smaller per doubling); tolerance
    # 2e-5 away from the non-smooth TE (theta within 0.05 rad of it excluded).
    eps, tau, al = 0.1, 18.0, 5.0
    d = vandevooren_surface_cp(eps, tau, al, n_points=8000)
    kap = 2 - tau / 180
    a = 0.5 * (1 + eps) ** (kap - 1) / 2 ** (kap - 1)
    A = math.radians(al)
    th_ = d["theta"]
    phi = 2 * a * (np.cos(th_ - A) - th_ * np.sin(A))
    s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(d["x"]), np.diff(d["z"])))])
    ut_fd = (phi[2:] - phi[:-2]) / (s[2:] - s[:-2])
    m = (th_[1:-1] > 0.05) & (th_[1:-1] < 2 * np.pi - 0.05)
    assert np.max(np.abs(ut_fd - d["ut"][1:-1])[m]) < 2e-5
    np.testing.assert_allclose(d["cp"], 1 - d["speed"] ** 2, rtol=0, atol=1e-15)


def _integrate_cp(d, alpha_deg, chord=1.0):
    """Pressure force from Cp on the clockwise node polygon (trapezoid per segment)."""
    cm = 0.5 * (d["cp"][1:] + d["cp"][:-1])
    cn = -np.sum(cm * np.diff(d["x"])) / chord
    cx = np.sum(cm * np.diff(d["z"])) / chord
    A = math.radians(alpha_deg)
    return cn * math.cos(A) - cx * math.sin(A), cn * math.sin(A) + cx * math.cos(A)


@pytest.mark.parametrize("eps,tau,al", [(0.05, 18.0, 5.0), (0.1, 0.0, 8.0), (0.2, 30.0, -4.0)])
def test_vdv_cl_from_pressure_integral(eps, tau, al):
    # Integrating the exact Cp (second order in the node spacing: measured rel. error 3.4e-5 at
    # n = 400, 3.4e-7 at n = 4000) must give the Kutta-Joukowski Cl; 2000 points -> ~1.4e-6,
    # tolerance 1e-5 relative.  Drag must vanish (d'Alembert) to the same accuracy.
    d = vandevooren_surface_cp(eps, tau, al, n_points=2000)
    cl, cd = _integrate_cp(d, al)
    cl_exact = vandevooren_cl(eps, tau, al)
    assert cl == pytest.approx(cl_exact, rel=1e-5)
    assert abs(cd) < 1e-5 * abs(cl_exact)


def test_vdv_symmetric_zero_lift_and_stagnation():
    assert vandevooren_cl(0.1, 18.0, 0.0) == 0.0
    d = vandevooren_surface_cp(0.1, 18.0, 0.0, n_points=1000)
    cl, cd = _integrate_cp(d, 0.0)
    assert abs(cl) < 1e-12 and abs(cd) < 1e-5          # round-off; trapezoid drag as above
    assert d["speed"][500] < 1e-14                        # LE stagnation point at alpha = 0
    assert d["cp"][500] == pytest.approx(1.0, abs=1e-14)
    # lift-curve antisymmetry
    assert vandevooren_cl(0.1, 18.0, -3.0) == -vandevooren_cl(0.1, 18.0, 3.0)


def test_vdv_thin_flat_plate_limit():
    # epsilon, tau -> 0: Joukowski flat plate, Cl = 2 pi sin(alpha).  Correction ~ eps + tau/pi.
    for al in (2.0, 5.0, 10.0):
        flat = 2 * np.pi * math.sin(math.radians(al))
        assert vandevooren_cl(0.0, 0.0, al) == pytest.approx(flat, rel=1e-15)
        assert vandevooren_cl(1e-8, 1e-6, al) == pytest.approx(flat, rel=1e-7)
        assert vandevooren_cl(0.01, 0.5, al) == pytest.approx(flat, rel=0.02)
    # integrated Cp of a very thin section also approaches 2 pi sin(alpha): O(eps) = 1 %
    d = vandevooren_surface_cp(0.005, 0.5, 5.0, n_points=8000)
    cl, _ = _integrate_cp(d, 5.0)
    assert cl == pytest.approx(2 * np.pi * math.sin(math.radians(5.0)), rel=0.01)


def test_vdv_chord_scaling_and_conventions():
    x1, z1 = vandevooren_nodes(100, 0.1, 15.0, chord=1.0)
    x2, z2 = vandevooren_nodes(100, 0.1, 15.0, chord=0.07)
    np.testing.assert_allclose(x2, 0.07 * x1, rtol=0, atol=1e-15)
    np.testing.assert_allclose(z2, 0.07 * z1, rtol=0, atol=1e-15)
    d1 = vandevooren_surface_cp(0.1, 15.0, 5.0, n_points=100, chord=1.0)
    d2 = vandevooren_surface_cp(0.1, 15.0, 5.0, n_points=100, chord=0.07)
    np.testing.assert_allclose(d1["cp"], d2["cp"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(d1["x"], x1, rtol=0, atol=0)
    # positive alpha -> suction (higher speed) on the upper surface near the LE, positive lift
    assert vandevooren_cl(0.1, 15.0, 5.0) > 0
    up, lo = d1["speed"][55], d1["speed"][45]
    assert up > lo
    # flow leaves over both surfaces toward the TE: ut > 0 on the upper, < 0 on the lower
    assert np.all(d1["ut"][60:-1] > 0) and np.all(d1["ut"][1:40] < 0)


def test_vdv_rejects_bad_parameters():
    with pytest.raises(ParameterError):
        vandevooren_nodes(101, 0.1, 10.0)
    with pytest.raises(ParameterError):
        vandevooren_nodes(100, 1.0, 10.0)
    with pytest.raises(ParameterError):
        vandevooren_nodes(100, 0.1, -1.0)
    with pytest.raises(ParameterError):
        vandevooren_surface_cp(0.1, 10.0, 5.0, n_points=7)


# ------------------------------------------------------------------------------------------
# Garrick / Theodorsen for any heave + pitch about any pivot
# ------------------------------------------------------------------------------------------
KS = np.array([0.05, 0.5, 1.0, 2.0, 4.0, 20.0])


def test_general_reduces_to_le_pitch():
    # pivot 0, no heave: the same Garrick algebra in the seed normalisation (A = 2 c theta0);
    # only round-off differs (the amplitude scale cancels): 1e-12
    for th0 in (1e-3, 0.1, 1.0):
        ct, cp = garrick_coefficients(KS, 0.0, th0, 0.0, 0.0)
        np.testing.assert_allclose(ct, garrick_pitch_le_thrust(KS), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(cp, garrick_pitch_le_power(KS), rtol=1e-12, atol=1e-12)
    # a pitch phase alone is a time shift: nothing changes (round-off)
    ct2, cp2 = garrick_coefficients(KS, 0.0, 0.2, 1.3, 0.0)
    np.testing.assert_allclose(ct2, garrick_pitch_le_thrust(KS), rtol=1e-12, atol=1e-12)


def test_pure_heave_closed_form_and_efficiency_limits():
    # Garrick (1936): T = pi rho b w^2 h0^2 (F^2+G^2), P = pi rho b U w^2 h0^2 F; over
    # rho c f^2 (2 h0)^2 (U): C_T = (pi^3/2)|C|^2, C_P = (pi^3/2) F.  Round-off: 1e-12.
    C = theodorsen(np.pi * KS)
    for h0 in (0.01, 0.3):
        for pivot in (0.0, 0.5, 1.3):        # the axis is irrelevant without pitch
            ct, cp = garrick_coefficients(KS, h0, 0.0, 0.0, pivot)
            np.testing.assert_allclose(ct, np.pi**3 / 2 * np.abs(C) ** 2, rtol=1e-12)
            np.testing.assert_allclose(cp, np.pi**3 / 2 * C.real, rtol=1e-12)
    # Froude efficiency |C|^2/F: -> 1 as k -> 0 and -> 1/2 as k -> inf (Garrick 1936; F -> 1/2,
    # G -> 0).  Corrections: 1 - eta ~ pi k_T/2 at small k (1.6e-4 at k = 1e-4: tolerance
    # 5e-4); eta - 1/2 = O(1/k^2) (3e-8 at k = 1e3: tolerance 1e-6).
    assert garrick_efficiency(1e-4, 0.1) == pytest.approx(1.0, abs=5e-4)
    assert garrick_efficiency(1e3, 0.1) == pytest.approx(0.5, abs=1e-6)
    eta = garrick_efficiency(np.logspace(-3, 3, 100), 0.1)
    assert np.all(np.diff(eta) < 0) and np.all((eta > 0.5) & (eta < 1))


def test_quarter_chord_pitch_power_is_pure_added_mass():
    # About the quarter chord (a = -1/2) Theodorsen's circulatory moment vanishes (arm a + 1/2 = 0):
    # the mean power is the added-mass term (pi/2) rho b^4 w^2 theta0^2 ... over
    # rho c f^2 A^2 U with A = 2 (3c/4) theta0: C_P = pi^3/9 at every k.  Round-off: 1e-12.
    _, cp = garrick_coefficients(KS, 0.0, 0.1, 0.0, 0.25)
    np.testing.assert_allclose(cp, np.pi**3 / 9, rtol=1e-12)
    # positive, bounded efficiency where it makes thrust (energy balance, E >= 0)
    for pivot in (0.25, 0.5):
        ct, cp = garrick_coefficients(KS[1:], 0.0, 0.1, 0.0, pivot)
        m = ct > 0
        assert m.any() and np.all(ct[m] / cp[m] < 1)


def test_linear_a_star_matches_the_actual_motion_at_small_amplitude():
    # linear_a_star uses z_TE = h - (c - x_p) theta; gaits.a_star_of_gait uses sin(theta).
    # Their ratio -> 1 as theta0 -> 0 with error O(theta0^2) (theta0 = 1e-3: ~1e-7; tol 1e-6)
    from panelsim.motion.gaits import HeavePitch, a_star_of_gait

    for h0, th0, ph, piv in ((0.1, 0.0, 0.0, 0.0), (0.0, 1e-3, 0.0, 0.25),
                             (1e-3, 2e-3, np.pi / 2, 0.0), (2e-3, 1e-3, 2.0, 0.5)):
        g = HeavePitch.from_amplitudes(h0, th0, 1.0, ph, piv)
        assert a_star_of_gait(g, 1.0) == pytest.approx(linear_a_star(h0, th0, ph, piv), rel=1e-6)
    assert linear_a_star(0, 0.2, 0, 0) == pytest.approx(0.4, rel=1e-15)


def test_theodorsen_lift_pure_heave_independent():
    # L = -pi rho b^2 h'' - 2 pi rho U b C(k) h' (h up), evaluated here from its definition with
    # rho = U = 1, c = 1 (b = 1/2), h = h0 sin(wt) = Im(h0 e^{iwt}), w = 2 pi k.
    # The same complex algebra by another route: round-off, 1e-12.
    for k in (0.1, 0.7, 3.0):
        h0 = 0.05
        w, b = 2 * np.pi * k, 0.5
        C = theodorsen(np.pi * k)
        L = -np.pi * b**2 * (-(w**2) * h0) - 2 * np.pi * b * C * (1j * w * h0)
        amp, ph = theodorsen_lift(k, h0)
        assert amp == pytest.approx(abs(L) / 0.5, rel=1e-12)
        assert ph == pytest.approx(np.angle(L), abs=1e-12)


def test_theodorsen_lift_mid_chord_pitch_independent():
    # Pitch about mid-chord (a = 0), alpha = theta0 sin(wt): Theodorsen's lift (up)
    # L = pi rho b^2 U alpha' + 2 pi rho U b C (U alpha + b alpha'/2); rho = U = c = 1.
    for k in (0.2, 1.0, 4.0):
        th0, w, b = 0.02, 2 * np.pi * k, 0.5
        C = theodorsen(np.pi * k)
        ad = 1j * w * th0
        L = np.pi * b**2 * ad + 2 * np.pi * b * C * (th0 + b * ad / 2)
        cl, cm = theodorsen_loads(k, 0.0, th0, 0.0, 0.5)
        assert cl == pytest.approx(L / 0.5, rel=1e-12)
        # moment about mid-chord (nose up): -pi rho b^3 [U alpha'/2 + b alpha''/8] + pi rho U b^2 C Q
        M = -np.pi * b**3 * (ad / 2 - b * w**2 * th0 / 8) + np.pi * b**2 * C * (th0 + b * ad / 2)
        assert cm == pytest.approx(M / 0.5, rel=1e-12)


def test_theodorsen_quasi_steady_signs():
    # Conventions pinned by physics, not by the code: as k -> 0 the lift is quasi-steady,
    # C_L -> 2 pi (theta - h'/U) (nose up -> lift up; heaving up -> relative flow from above ->
    # lift down).  Corrections O(k ln k) (C - 1 ~ k_T ln k_T): 1e-3 relative at k = 1e-5.
    k = 1e-5
    cl, _ = theodorsen_loads(k, 0.0, 0.01, 0.0, 0.25)
    assert cl == pytest.approx(2 * np.pi * 0.01, rel=1e-3)
    cl, _ = theodorsen_loads(k, 0.01)
    # h = h0 sin(wt): -h'/U = -w h0 cos(wt) = Im(-i w h0 e^{iwt})
    assert cl == pytest.approx(2 * np.pi * (-1j * 2 * np.pi * k * 0.01), rel=1e-3)


def test_combined_energy_balance_and_superposition():
    # Garrick's wake energy E = P - T U >= 0 for any motion (checked on the helper above); here
    # on the public coefficients: C_P >= C_T, and the lift of combined heave + pitch is the sum
    # of the two parts (linear theory; round-off 1e-12).
    rng = np.random.default_rng(3)
    for _ in range(20):
        k = 10 ** rng.uniform(-1, 0.7)
        h0, th0 = rng.uniform(0, 0.3), rng.uniform(-0.3, 0.3)
        ph, piv = rng.uniform(-np.pi, np.pi), rng.uniform(-0.5, 1.5)
        if linear_a_star(h0, th0, ph, piv) < 1e-3:
            continue
        ct, cp = garrick_coefficients(k, h0, th0, ph, piv)
        assert cp >= ct - 1e-12
        both = theodorsen_loads(k, h0, th0, ph, piv)
        heave = theodorsen_loads(k, h0, 0.0, 0.0, piv)
        pitch = theodorsen_loads(k, 0.0, th0, ph, piv)
        for j in range(2):
            assert abs(both[j] - heave[j] - pitch[j]) < 1e-12 * (abs(both[j]) + 1)


def test_general_rejects_bad_input():
    for kw, name in ((dict(k=0.0, h0=0.1), "k="), (dict(k=-1.0, h0=0.1), "k="),
                     (dict(k=1.0, h0=-0.1), "h0="), (dict(k=1.0, h0=0.0, theta0=0.0), "h0"),
                     (dict(k=1.0, h0=0.1, phase=np.nan), "phase="),
                     (dict(k=1.0, theta0=0.1, pivot=1.0), "h0")):    # TE pivot: no TE motion
        with pytest.raises(ParameterError, match=name):
            garrick_coefficients(**kw)
