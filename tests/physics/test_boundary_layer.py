"""Verification of the boundary layer (panelsim.flow.boundary_layer, issue 23 §1).

Thwaites' method with lambda_sep = -0.09 has known errors that are the method's, not bugs
(docs/method.md §4): theta on a flat plate is 1 % thick (0.45 in place of Blasius' 0.441), so
with Cebeci & Bradshaw's l(0) = 0.220 (Blasius' own value) c_f sqrt(Re_x) = 2 (0.22)/sqrt(0.45)
= 0.656, 1.2 % below Blasius' 0.664; Howarth's flow separates at x/L = 1 - 2.2^(-1/6) = 0.1231
(exact 0.1198, +2.7 %); the cylinder at 103.1 deg (exact 104.5); Hiemenz' stagnation flow has
theta sqrt(a/nu) = sqrt(0.075) = 0.274 (exact 0.292, -6 %). Each test asserts the method's own
value tightly (a discretisation check) and the exact value within the method's error.
"""
import math

import numpy as np
import pytest

import panelsim
from panelsim import BoundaryLayerError, ParameterError
from panelsim.body.geometry import teardrop
from panelsim.body.sections import naca4
from panelsim.flow.bem import BodyPose, BodySystem, solve_doublets, surface_velocity
from panelsim.flow.boundary_layer import (
    LAMINAR, SEPARATED, TURBULENT, body_boundary_layer, march, michel_re_theta,
    relative_tangential_velocity, thwaites,
)

NU = 1.0e-6


def test_public_name():
    assert panelsim.thwaites is thwaites


# ------------------------------------------------------------------------------ canonical flows
def test_flat_plate_blasius():
    s = np.linspace(0.0, 1.0, 201)
    r = thwaites(s, np.ones_like(s), NU)
    re_x = s[1:] / NU
    cf_re = r.cf[1:] * np.sqrt(re_x)
    assert np.allclose(cf_re, 2 * 0.22 / math.sqrt(0.45), rtol=1e-9)     # the method: 0.6559
    assert np.allclose(cf_re, 0.664, rtol=0.015)                         # Blasius
    assert np.allclose(r.theta[1:] / (0.664 * s[1:] / np.sqrt(re_x)), 1.0, rtol=0.011)
    assert np.allclose(r.H, 2.61, atol=2e-4) and np.all(np.abs(r.lam) < 1e-12)  # fits meet at 0
    assert r.separation is None and r.theta[0] == 0.0


def test_howarth_retarded_flow():
    L = 1.0
    for n in (101, 1001):
        s = np.linspace(0.0, 0.2 * L, n)
        r = thwaites(s, 1.0 - s / L, NU)
        assert r.separation / L == pytest.approx(1.0 - 2.2 ** (-1.0 / 6.0), abs=2e-4)  # Thwaites
        assert r.separation / L == pytest.approx(0.1198, rel=0.03)                  # exact


def test_cylinder_laminar_separation():
    R = 0.05
    phi = np.linspace(0.0, 0.9 * math.pi, 271)
    r = thwaites(R * phi, 2.0 * 0.3 * np.sin(phi), NU)
    sep_deg = math.degrees(r.separation / R)
    assert sep_deg == pytest.approx(104.5, abs=2.0)
    assert 102.5 < sep_deg < 104.0          # Thwaites' own value, 103.1


def test_stagnation_flow_theta_constant():
    a = 4.0
    s = np.linspace(0.0, 0.5, 60)
    r = thwaites(s, a * s, NU)
    assert np.allclose(r.theta * math.sqrt(a / NU), math.sqrt(0.075), rtol=1e-12)
    assert np.allclose(r.lam, 0.075, rtol=1e-9)
    assert math.sqrt(0.075) == pytest.approx(0.292, rel=0.07)   # Hiemenz: Thwaites is 6 % low


def test_turbulent_flat_plate_forced_transition():
    L = 10.0                                     # Re_L = 1e7
    cf = {}
    for n in (201, 2001):
        s = np.linspace(0.0, L, n)
        bl = march(s, np.ones_like(s), NU, transition=0.05)
        assert bl.transition == 0.05 and bl.separation is None
        assert np.all(bl.regime[s > 0.05] == TURBULENT)
        cf[n] = bl
    s = np.linspace(0.0, L, 201)
    assert np.allclose(cf[201].cf[s > 0.05], np.interp(s, np.linspace(0, L, 2001),
                                                       cf[2001].cf)[s > 0.05], rtol=1e-6)
    bl = cf[201]
    sel = (s / NU >= 1e6)
    re_x = s[sel] / NU
    prandtl = 0.0592 * re_x ** -0.2
    schlichting = (2.0 * np.log10(re_x) - 0.65) ** -2.3
    assert np.allclose(bl.cf[sel], prandtl, rtol=0.10)
    assert np.allclose(bl.cf[sel], schlichting, rtol=0.10)
    # total drag of one side from the momentum thickness, against Prandtl's 0.074 Re_L^-1/5
    assert 2 * bl.theta[-1] / L == pytest.approx(0.074 * (L / NU) ** -0.2, rel=0.10)
    assert np.all((1.3 < bl.H[sel]) & (bl.H[sel] < 1.45))


def test_michel_transition_on_flat_plate():
    s = np.linspace(0.0, 3.0, 601)
    bl = march(s, np.ones_like(s), NU)
    # the root of Thwaites' Re_theta = 0.6708 sqrt(Re_x) = Michel's Re_theta(Re_x)
    x = np.geomspace(1e5, 1e7, 200001)
    root = x[np.argmax(math.sqrt(0.45) * np.sqrt(x) >= michel_re_theta(x))]
    assert bl.transition / NU == pytest.approx(root, rel=2e-3)
    assert root == pytest.approx(1.67e6, rel=0.01)
    assert np.all(bl.regime[s < bl.transition] == LAMINAR)
    assert np.all(bl.regime[s > bl.transition] == TURBULENT)


def test_laminar_separation_modes():
    s = np.linspace(0.0, 0.5, 201)
    ue = 1.0 - s                                       # Howarth, L = 1
    stop = march(s, ue, NU, laminar_separation="stop")
    assert stop.separation == stop.laminar_separation == pytest.approx(0.1231, abs=2e-4)
    assert stop.transition is None
    assert np.all(stop.regime[s > stop.separation] == SEPARATED)
    assert np.all(stop.cf[s > stop.separation] == 0.0)
    bubble = march(s, ue, NU)                          # transition at laminar separation
    assert bubble.transition == bubble.laminar_separation == stop.separation
    assert bubble.separation > bubble.transition       # a turbulent layer, then separation
    laminar = march(s, ue, NU, transition=None)
    assert laminar.separation == stop.separation


# --------------------------------------------------------------------------------- on a body
def _steady_tangential_velocity(section, U):
    """The steady panel solution at zero incidence (a long straight wake panel, as
    panelsim.runs.prescribed.steady_solve): the fluid's tangential velocity relative to the body."""
    body = BodySystem.assemble(section)
    pose = BodyPose.place(body, 0.0, 0.0, 0.0, 0.0, -U)
    sigma = pose.source_strengths()
    mu, _ = solve_doublets(body, pose, sigma, np.zeros(section.n_panels),
                           pose.te_x + 1e3 * section.chord, pose.te_z)
    ubx, ubz = surface_velocity(body, pose, mu, sigma)
    return pose, relative_tangential_velocity(pose, ubx, ubz)


def _assert_mirror(r, N):
    assert r.stagnation_index == N // 2 - 1               # between the two panels at the LE
    assert abs(r.stagnation_xc) < 1e-12
    lo, up = r.lower, r.upper
    for name in ("s", "ue", "theta", "H", "cf", "tau"):
        a, b = getattr(lo.bl, name), getattr(up.bl, name)
        assert np.allclose(a, b, rtol=1e-7, atol=1e-12, equal_nan=True), name
    for name in ("transition_xc", "separation_xc", "laminar_separation_xc"):
        a, b = getattr(lo, name), getattr(up, name)
        assert (a is None and b is None) or a == pytest.approx(b, abs=1e-9), name
    assert abs(r.fz) < 1e-9 * abs(r.fx)


@pytest.mark.physics
def test_teardrop_zero_incidence():
    """The seed's teardrop at its Re (c U/nu = 0.07 x 0.15/1e-6 = 10,500): the stagnation point
    at the LE, mirror symmetry, and laminar separation where the nose's velocity peak recovers,
    just upstream of the shoulder corner at x/c = 0.05, converged in N (not the corner's spike:
    it does not move with the panel size)."""
    chord, U = 0.07, 0.15
    sep = {}
    for N in (150, 600):
        pose, ut = _steady_tangential_velocity(teardrop(N, chord=chord), U)
        r = body_boundary_layer(pose.x, pose.z, ut, NU, rho=1000.0, laminar_separation="stop")
        _assert_mirror(r, N)
        sep[N] = r.upper.laminar_separation_xc
        assert 0.04 < sep[N] < 0.05
        assert r.upper.separation_xc == sep[N]
        # the default: transition at the laminar separation, turbulent separation soon after
        r2 = body_boundary_layer(pose.x, pose.z, ut, NU, rho=1000.0)
        _assert_mirror(r2, N)
        assert r2.upper.transition_xc == pytest.approx(sep[N])
        assert sep[N] < r2.upper.separation_xc < 0.1
        assert r2.fx > r.fx > 0.0                          # drag along +x (the flow direction)
    assert sep[150] == pytest.approx(sep[600], abs=0.003)


def _flat_plate_transition_cf(re_c, x_tr):
    """Two-sided friction drag of a flat plate, laminar (Blasius) to x_tr/c then turbulent
    (Prandtl's 1/7 law from a virtual origin matching the momentum thickness at x_tr)."""
    re_tr = re_c * x_tr
    theta_tr = 0.664 * x_tr / math.sqrt(re_tr)          # theta/c at transition
    # turbulent: theta/x = 0.036 Re_x^-0.2 from a virtual origin x0 with the same theta
    x_eff = (theta_tr / 0.036 * re_c ** 0.2) ** (1.0 / 0.8)
    x_te = x_eff + (1.0 - x_tr)
    theta_te = 0.036 * x_te ** 0.8 * re_c ** -0.2
    return 2.0 * 2.0 * theta_te                         # C_f = 2 theta_TE / c per side


@pytest.mark.physics
def test_naca0012_re1e6_michel():
    """NACA 0012, alpha 0, Re 1e6, free transition by Michel's criterion. Reference: a flat plate
    with the same transition point (Blasius, then Prandtl's 1/7 law from a virtual origin:
    C_f = 0.0066). Tolerance 15 %: the section's overspeed (u_e/U ~ 1.05-1.2, tau ~ u_e^1.8)
    raises friction by 5-20 %, and the 1/7 law is 5-9 % above Head/Ludwieg-Tillmann at Re_x ~ 1e6
    (test_turbulent_flat_plate_forced_transition); measured 0.98. For comparison XFOIL (N_crit 9,
    transition at x/c 0.69) gives C_d = 0.0054, ~0.0046 of it friction: Michel's criterion
    transitions earlier (x/c 0.46), hence C_f = 0.0065 here."""
    N, c, U = 200, 1.0, 1.0
    pose, ut = _steady_tangential_velocity(naca4(N, "naca0012", c), U)
    r = body_boundary_layer(pose.x, pose.z, ut, U * c / 1e6, rho=1.0)
    _assert_mirror(r, N)
    x_tr = r.upper.transition_xc
    assert 0.40 < x_tr < 0.52
    assert r.upper.laminar_separation_xc is None
    assert r.upper.separation_xc is None or r.upper.separation_xc > 0.99   # at the inviscid TE
    C_f = r.fx / (0.5 * 1.0 * U * U * c)
    ref = _flat_plate_transition_cf(1e6, x_tr)
    assert C_f / ref == pytest.approx(1.0, abs=0.15), (C_f, ref)


@pytest.mark.physics
def test_naca0012_against_neuralfoil():
    """Optional oracle (skips without the ``neuralfoil`` package): NeuralFoil, trained on XFOIL,
    gives C_d and the transition points at alpha 0, Re 1e6, N_crit 9. With transition forced at
    NeuralFoil's x_tr (Thwaites separates laminar just upstream of it, at 0.61, and transitions
    there), the friction drag is C_f; XFOIL's C_d adds a pressure (form) drag of ~10-15 % on a
    12 % section, so C_f/C_d must lie in [0.80, 1.05] (5 % for the method's own error)."""
    nf = pytest.importorskip("neuralfoil")
    asb = pytest.importorskip("aerosandbox")
    aero = nf.get_aero_from_airfoil(asb.Airfoil("naca0012"), alpha=0.0, Re=1e6,
                                    model_size="xxxlarge", n_crit=9.0)
    cd = float(np.ravel(aero["CD"])[0])
    x_tr = float(np.ravel(aero["Top_Xtr"])[0])
    N, c, U = 200, 1.0, 1.0
    pose, ut = _steady_tangential_velocity(naca4(N, "naca0012", c), U)
    r = body_boundary_layer(pose.x, pose.z, ut, U * c / 1e6, rho=1.0, transition=x_tr)
    C_f = r.fx / (0.5 * U * U * c)
    assert 0.80 < C_f / cd < 1.05, (C_f, cd, x_tr)


def test_stagnation_point_choice():
    """Of several - to + sign changes, the one nearest the LE is the stagnation point; a spike of
    |u_t| (no sign change) is never chosen; no - to + change raises BoundaryLayerError."""
    sec = naca4(60, "naca0012", 1.0)
    pose, ut = _steady_tangential_velocity(sec, 1.0)
    spiky = ut.copy()
    spiky[35] *= 3.0                                        # a spike on the upper surface
    spiky[3:5] = [-0.2, 0.3]                                # a spurious - to + change near the TE
    spiky[5] = -0.2
    r = body_boundary_layer(sec.x, sec.z, spiky, NU)
    assert r.stagnation_index == 29
    with pytest.raises(BoundaryLayerError, match="no stagnation point"):
        body_boundary_layer(sec.x, sec.z, np.abs(ut) + 0.1, NU)


# ---------------------------------------------------------------------------------- bad inputs
@pytest.mark.parametrize("s, ue, nu, name", [
    ([0.0, 0.2, 0.1, 0.3], [0.0, 1.0, 1.0, 1.0], NU, "s"),           # not monotonic
    ([0.0, 0.1, 0.2, 0.3], [0.0, 1.0, -1.0, 1.0], NU, "ue"),         # negative
    ([0.0, 0.1, 0.2, 0.3], [0.0, 1.0, 0.0, 1.0], NU, "ue"),          # zero inside
    ([0.0, 0.1, np.nan, 0.3], [0.0, 1.0, 1.0, 1.0], NU, "s"),        # NaN
    ([0.0, 0.1, 0.2, 0.3], [0.0, 1.0, np.nan, 1.0], NU, "ue"),
    ([0.0, 0.1, 0.2, 0.3], [0.0, 1.0, 1.0, 1.0], 0.0, "nu"),
    ([0.0, 0.1, 0.2, 0.3], [0.0, 1.0, 1.0, 1.0], float("nan"), "nu"),
    ([0.0, 0.1, 0.2], [0.0, 1.0], NU, "ue"),                          # shapes
])
def test_bad_inputs(s, ue, nu, name):
    with pytest.raises(ParameterError) as err:
        thwaites(np.array(s), np.array(ue), nu)
    assert err.value.name == name
    assert "\n" not in str(err.value)


def test_bad_body_inputs():
    sec = naca4(20, "naca0012", 1.0)
    with pytest.raises(ParameterError) as err:
        body_boundary_layer(sec.x, sec.z, np.ones(5), NU)
    assert err.value.name == "ue_tangential"
    with pytest.raises(ParameterError) as err:
        body_boundary_layer(sec.x, sec.z, np.ones(20), -1.0)
    assert err.value.name == "nu"
    with pytest.raises(ParameterError) as err:
        march(np.linspace(0, 1, 5), np.ones(5), NU, laminar_separation="maybe")
    assert err.value.name == "laminar_separation"
