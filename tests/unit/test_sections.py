"""NACA 4-digit sections (panelsim.body.sections) and the section-name parser; steady verification of
the panel method on NACA 0012 (lift against an independent high-resolution reference) and NACA 2412
(zero-lift angle against thin-airfoil theory).  Tolerances are defended next to each check."""
from functools import partial
import math

import numpy as np
import pytest
from scipy import integrate

from panelsim.errors import ParameterError
from panelsim.body.geometry import points_inside, teardrop, vandevooren
from panelsim.runs.prescribed import steady_solve
from panelsim.body.sections import (
    NACA_THICKNESS_COEFFS,
    check_section_name,
    make_section,
    naca4,
    naca4_nodes,
    parse_naca,
)
from panelsim.theory import vandevooren_cl, vandevooren_nodes


# ------------------------------------------------------------------------------------------
# Geometry
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("code", ["naca0012", "naca2412", "NACA4415", "naca0006"])
@pytest.mark.parametrize("N", [8, 42, 200])
def test_naca_panelling(code, N):
    c = 0.07
    sec = naca4(N, code, chord=c)
    assert sec.x.shape == (N + 1,) and sec.n_panels == N
    # TE -> lower -> LE -> upper -> TE, with TE and LE exact
    assert (sec.x[0], sec.z[0]) == (c, 0.0) == (sec.x[-1], sec.z[-1])
    assert (sec.x[N // 2], sec.z[N // 2]) == (0.0, 0.0)
    assert np.all(sec.z[1:N // 2] < sec.z[N - 1:N // 2:-1])   # lower below upper, same station
    # clockwise node order (signed area < 0) -> outward normals, as the teardrop
    area = 0.5 * np.sum(sec.x[:-1] * sec.z[1:] - sec.x[1:] * sec.z[:-1])
    assert area < 0
    assert points_inside(sec.cx, sec.cz, sec.x, sec.z).all()
    te = sec.te_bisector()
    assert te[0] > 0.95                                         # downstream along the chord


def test_naca_shape():
    # closed trailing edge: the thickness polynomial vanishes at x = c (coefficients sum to 0)
    assert abs(sum(NACA_THICKNESS_COEFFS)) < 1e-15
    n = parse_naca("naca0012")
    assert (n.m, n.p, n.t) == (0.0, 0.0, 0.12) and n.code == "naca0012"
    # maximum thickness 12 % at x/c ~ 0.30 (Abbott & von Doenhoff; the closed-TE change moves
    # y_t by < 0.0006 t at x = 0.3): on a fine grid, thickness 0.12 to 1e-3 relative
    x = np.linspace(0, 1, 200001)
    yt = n.half_thickness(x)
    assert 2 * yt.max() == pytest.approx(0.12, rel=1e-3) and abs(x[yt.argmax()] - 0.30) < 0.01
    # cambered: mean of upper and lower z at the same station is the mean line only to O(t psi)
    # (surfaces are offset normal to it); the mean line itself peaks at m = 0.02 at p = 0.4
    m = parse_naca("naca2412")
    yc, dyc = m.camber(x)
    assert yc.max() == pytest.approx(0.02, rel=1e-12) and abs(x[yc.argmax()] - 0.4) < 1e-5
    assert abs(np.interp(0.4, x, dyc)) < 1e-4
    # the offset is normal to the mean line: |upper - lower| = 2 y_t at each station
    xu, zu = naca4_nodes(400, m)
    lo, up = np.c_[xu[200::-1], zu[200::-1]], np.c_[xu[200:], zu[200:]]
    _, _, xc = naca4_nodes(400, m, return_stations=True)
    np.testing.assert_allclose(np.hypot(*(up - lo).T), 2 * m.half_thickness(xc[200:]),
                               rtol=0, atol=1e-15)


def test_section_names_and_errors():
    c = 0.07
    # existing names give exactly the existing sections
    for name, ref in (("teardrop", teardrop(40, c, 0.1)), ("vandevooren", vandevooren(40, chord=c))):
        for make in (make_section, partial(make_section, param="airfoil")):
            s = make(name, 40, c)
            np.testing.assert_array_equal(s.x, ref.x)
            np.testing.assert_array_equal(s.cz, ref.cz)
    np.testing.assert_array_equal(make_section("naca2412", 40, c, param="airfoil").z,
                                  naca4(40, "naca2412", c).z)
    assert check_section_name(" NACA2412 ") == "naca2412"
    for bad in ("naca12", "naca00000", "naca2012", "naca0412", "naca0000", "naca0051",
                "nacaxx12", "joukowski", ""):
        with pytest.raises(ParameterError, match="section=") as e:
            make_section(bad, 40, c)
        assert "allowed" in str(e.value) and "\n" not in str(e.value)
        with pytest.raises(ParameterError, match="airfoil="):
            make_section(bad, 40, c, param="airfoil")
    with pytest.raises(ParameterError, match="N="):
        naca4(41, "naca0012")


# ------------------------------------------------------------------------------------------
# Independent reference: Hess-Smith panel method
# ------------------------------------------------------------------------------------------
def hess_smith_cl(x, z, alpha_deg, chord=1.0):
    """Lift coefficient by the Hess-Smith method (Hess & Smith 1967; Katz & Plotkin sect. 11.2):
    a constant source per panel and one uniform vortex density on all panels, no-penetration
    (Neumann) at the panel midpoints, Kutta: equal tangential speed on the two TE panels.  A
    different formulation from panelsim's (Dirichlet, doublets + sources, explicit Kutta), with
    its own analytic panel integrals (complex velocity of a straight uniform sheet:
    w = u - i v = (sigma - i gamma)/(2 pi) e^{-i theta} ln((z - z1)/(z - z2)))."""
    zn = x + 1j * z
    z1, z2 = zn[:-1], zn[1:]
    L = np.abs(z2 - z1)
    e = (z2 - z1) / L                                   # unit tangent
    n = 1j * e                                          # outward normal (clockwise nodes)
    zm = 0.5 * (z1 + z2)
    lg = np.log((zm[:, None] - z1[None, :]) / (zm[:, None] - z2[None, :]))
    N = L.size
    lg[np.arange(N), np.arange(N)] = -1j * np.pi        # own panel, limit from the fluid side
    ws = np.conj(e)[None, :] * lg / (2 * np.pi)         # per unit source density
    wv = -1j * ws                                       # per unit vortex density (CCW)
    a = math.radians(alpha_deg)
    winf = np.exp(-1j * a)                              # free stream U (cos a, sin a), U = 1
    M = np.empty((N + 1, N + 1))
    rhs = np.empty(N + 1)
    # V . d = Re(w d) for a complex unit direction d
    M[:N, :N] = np.real(ws * n[:, None])
    M[:N, N] = np.real(wv * n[:, None]).sum(1)
    rhs[:N] = -np.real(winf * n)
    At, Bt = np.real(ws * e[:, None]), np.real(wv * e[:, None]).sum(1)
    M[N, :N] = At[0] + At[-1]
    M[N, N] = Bt[0] + Bt[-1]
    rhs[N] = -np.real(winf * e[0]) - np.real(winf * e[-1])
    gamma = np.linalg.solve(M, rhs)[N]
    return -2.0 * gamma * L.sum() / chord               # L = -rho U Gamma_ccw


def _richardson_first_order(f, n):
    """f(2n) + (f(2n) - f(n)): both methods converge at first order (measured below)."""
    a, b = f(n), f(2 * n)
    return 2 * b - a, abs(b - a)


def test_hess_smith_reference_against_exact_van_de_vooren():
    # The reference method itself, on a section with an exact answer: first-order convergence
    # (error 6.6e-4, 3.4e-4, 1.7e-4 at N = 400, 800, 1600), and the Richardson value from
    # N = 640/1280 within 2e-5 of exact (measured 1e-5).
    exact = vandevooren_cl(0.05, 18.0, 4.0)
    ref, _ = _richardson_first_order(
        lambda N: hess_smith_cl(*vandevooren_nodes(N, 0.05, 18.0), 4.0), 640)
    assert ref == pytest.approx(exact, abs=2e-5)


def test_naca0012_lift_converges_to_independent_reference():
    # Reference: NACA 0012 (closed TE), alpha = 4 deg, exact potential flow estimated by
    # Hess-Smith at N = 640, 1280 with Richardson extrapolation: C_l = 0.48264 (the two
    # extrapolations 320/640 and 640/1280 agree to 4e-6; the method is validated on the Van de
    # Vooren airfoil above to 2e-5).  Thin-airfoil 2 pi alpha = 0.4386 is 9 % low: thickness.
    ref, _ = _richardson_first_order(lambda N: hess_smith_cl(*naca4_nodes(N, parse_naca(
        "naca0012")), 4.0), 640)
    assert ref == pytest.approx(0.48264, abs=2e-5)
    Ns = [50, 100, 200, 400, 800]
    cl = np.array([float(steady_solve("naca0012", 4.0, N).C_l) for N in Ns])
    err = np.abs(cl - ref)
    # measured: 8.8e-3, 4.7e-3, 2.3e-3, 1.2e-3, 5.9e-4 -> observed order 1.0 (log2 of ratios
    # 0.9, 1.0, 1.0, 1.0); assert the order and that N = 800 is within 1e-3
    order = np.log2(err[:-1] / err[1:])
    assert np.all((order > 0.8) & (order < 1.3)), order
    assert err[-1] < 1e-3
    # Richardson on panelsim's own N = 400/800 lands on the reference: 2e-5 measured, 1e-4 allowed
    assert 2 * cl[-1] - cl[-2] == pytest.approx(ref, abs=1e-4)
    # and the circulation (Kutta-Joukowski) lift agrees with the pressure lift to O(1/N)
    d = steady_solve("naca0012", 4.0, 800)
    assert float(d.C_l_kutta_joukowski) == pytest.approx(float(d.C_l), abs=1e-4)


def _thin_airfoil_zero_lift_deg(naca):
    """alpha_L0 = -(1/pi) int_0^pi (dy_c/dx)(cos t - 1) dt, x = (1 - cos t)/2 (thin-airfoil
    theory, Abbott & von Doenhoff sect. 4.3), by quadrature split at the kink x = p."""
    def f(t):
        return float(naca.camber(np.array([(1 - math.cos(t)) / 2]))[1][0]) * (math.cos(t) - 1)

    tp = math.acos(1 - 2 * naca.p)
    val = integrate.quad(f, 0, tp, epsabs=1e-14)[0] + integrate.quad(f, tp, math.pi,
                                                                     epsabs=1e-14)[0]
    return -math.degrees(val / math.pi)


def test_naca2412_zero_lift_angle():
    naca = parse_naca("naca2412")
    thin = _thin_airfoil_zero_lift_deg(naca)
    # the textbook value -2.077 deg (Anderson, Fundamentals of Aerodynamics, thin-airfoil theory
    # of the cambered airfoil, worked for the NACA 2412):
    # quadrature is exact to 1e-10, the textbook rounds to 1e-3
    assert thin == pytest.approx(-2.077, abs=6e-4)

    def alpha_L0(N):
        a0, a1 = -2.0, -2.2     # C_l is linear in alpha to O(alpha^2 t) here; secant root
        c0 = float(steady_solve("naca2412", a0, N).C_l)
        c1 = float(steady_solve("naca2412", a1, N).C_l)
        return a0 - c0 * (a1 - a0) / (c1 - c0)

    vals = [alpha_L0(N) for N in (100, 200, 400)]
    # measured -2.110, -2.134, -2.143 deg (converging at first order towards ~ -2.15): thickness
    # shifts the zero-lift angle by ~0.07 deg from thin-airfoil theory; the issue allows 0.2 deg
    assert abs(vals[-1] - thin) < 0.2
    assert abs(vals[-1] - vals[-2]) < 0.5 * abs(vals[-2] - vals[-3]) + 1e-3
