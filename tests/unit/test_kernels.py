"""Panel influence coefficients against adaptive quadrature of their defining integrals."""
import math

import numpy as np
import pytest
from scipy.integrate import quad

from panelsim.flow import kernels as K
rng = np.random.default_rng(20261212)


def _panel(rng):
    x1, z1 = rng.uniform(-1, 1, 2)
    ang = rng.uniform(0, 2 * np.pi)
    L = rng.uniform(0.05, 0.5)
    return x1, z1, x1 + L * np.cos(ang), z1 + L * np.sin(ang)


def _quad_potentials(px, pz, x1, z1, x2, z2):
    """Source: int G ds with G = ln r / 2pi. Doublet: int -n . grad_r G ds (seed eq. IntPertPot
    with -mu = phi_out - phi_in), n = tangent rotated +90 deg."""
    L = math.hypot(x2 - x1, z2 - z1)
    tx, tz = (x2 - x1) / L, (z2 - z1) / L
    nx, nz = -tz, tx

    def r(s):
        return px - (x1 + s * tx), pz - (z1 + s * tz)

    def src(s):
        dx, dz = r(s)
        return math.log(math.hypot(dx, dz)) / (2 * math.pi)

    def dbl(s):
        dx, dz = r(s)
        return -(nx * dx + nz * dz) / (dx * dx + dz * dz) / (2 * math.pi)

    # split at the foot of the perpendicular so near-panel targets integrate accurately
    foot = min(max((px - x1) * tx + (pz - z1) * tz, 0.0), L)
    pts = [0.0, foot, L] if 0.0 < foot < L else [0.0, L]
    S = sum(quad(src, a, b, limit=400, epsabs=1e-13, epsrel=1e-12)[0] for a, b in zip(pts, pts[1:]))
    D = sum(quad(dbl, a, b, limit=400, epsabs=1e-13, epsrel=1e-12)[0] for a, b in zip(pts, pts[1:]))
    return S, D


@pytest.mark.parametrize("trial", range(30))
def test_potentials_match_quadrature_random(trial):
    r = np.random.default_rng(trial)
    x1, z1, x2, z2 = _panel(r)
    L = math.hypot(x2 - x1, z2 - z1)
    # targets: far, near (distance 1e-3 L off the panel), near an end point
    t = r.uniform(0.1, 0.9)
    nx, nz = -(z2 - z1) / L, (x2 - x1) / L
    targets = [tuple(r.uniform(-2, 2, 2)),
               (x1 + t * (x2 - x1) + 1e-3 * L * nx, z1 + t * (z2 - z1) + 1e-3 * L * nz),
               (x1 + t * (x2 - x1) - 1e-2 * L * nx, z1 + t * (z2 - z1) - 1e-2 * L * nz),
               (x2 + 0.05 * L * (x2 - x1) / L, z2 + 0.05 * L * (z2 - z1) / L)]
    for px, pz in targets:
        S, D = _quad_potentials(px, pz, x1, z1, x2, z2)
        # closed forms are exact; the quadrature is converged to ~1e-11 absolute
        assert K.source_panel_potential(px, pz, x1, z1, x2, z2) == pytest.approx(S, abs=1e-9)
        assert K.doublet_panel_potential(px, pz, x1, z1, x2, z2) == pytest.approx(D, abs=1e-9)


def test_self_influence_limits():
    """Doublet: inside (-n side) limit +1/2, outside -1/2 (jump -mu); source: continuous."""
    x1, z1, x2, z2 = 0.0, 0.0, 0.3, 0.0
    for eps in (1e-6, 1e-9):
        assert K.doublet_panel_potential(0.1, -eps, x1, z1, x2, z2) == pytest.approx(0.5, abs=1e-5)
        assert K.doublet_panel_potential(0.1, +eps, x1, z1, x2, z2) == pytest.approx(-0.5, abs=1e-5)
    # the source potential on the panel: (1/2pi)[x ln x + (L-x) ln(L-x) - L]
    x, L = 0.1, 0.3
    exact = (x * math.log(x) + (L - x) * math.log(L - x) - L) / (2 * math.pi)
    assert K.source_panel_potential(x, 1e-12, x1, z1, x2, z2) == pytest.approx(exact, rel=1e-9)
    # the normal velocity just off a source panel is +-1/2 (a unit source sheet)
    assert K.source_panel_velocity(0.1, 1e-9, x1, z1, x2, z2)[1] == pytest.approx(0.5, abs=1e-6)
    assert K.source_panel_velocity(0.1, -1e-9, x1, z1, x2, z2)[1] == pytest.approx(-0.5, abs=1e-6)


@pytest.mark.parametrize("trial", range(10))
def test_velocities_are_potential_gradients(trial):
    r = np.random.default_rng(100 + trial)
    x1, z1, x2, z2 = _panel(r)
    px, pz = r.uniform(-2, 2, 2)
    h = 1e-6
    for pot, vel in ((K.source_panel_potential, K.source_panel_velocity),
                     (K.doublet_panel_potential,
                      lambda *a: K.doublet_panel_velocity(*a, 0.0))):
        u = (pot(px + h, pz, x1, z1, x2, z2) - pot(px - h, pz, x1, z1, x2, z2)) / (2 * h)
        w = (pot(px, pz + h, x1, z1, x2, z2) - pot(px, pz - h, x1, z1, x2, z2)) / (2 * h)
        uv, wv = vel(px, pz, x1, z1, x2, z2)
        # central differences: O(h^2) truncation + 1e-16/h round-off ~ 1e-9 relative
        assert uv == pytest.approx(u, rel=1e-6, abs=1e-8)
        assert wv == pytest.approx(w, rel=1e-6, abs=1e-8)


def test_krasny_kernel():
    """Krasny (1986): u = Gamma/2pi * (-dz, dx)/(r^2 + delta^2); singular law when delta = 0."""
    u, w = K.vortex_velocity(1.0, 0.0, 0.0, 0.0, 2 * math.pi, 0.0)
    assert (u, w) == pytest.approx((0.0, 1.0))
    u, w = K.vortex_velocity(0.0, 0.5, 0.0, 0.0, 2 * math.pi, 0.5)
    assert (u, w) == pytest.approx((-0.5 / 0.5, 0.0))
    assert K.vortex_velocity(0.3, 0.3, 0.3, 0.3, 1.0, 0.06) == (0.0, 0.0)


def test_chain_potential_equals_sum_of_panels():
    n = 40
    wx = np.cumsum(rng.uniform(0.01, 0.05, n + 1))
    wz = 0.1 * np.sin(5 * wx)
    mu = rng.normal(size=n)
    px, pz = rng.uniform(-0.5, 0.0, 7), rng.uniform(-0.2, 0.2, 7)
    direct = np.zeros(7)
    for k in range(n):
        direct += mu[k] * K.doublet_panel_potentials(px, pz, wx[k + 1], wz[k + 1], wx[k], wz[k])
    np.testing.assert_allclose(K.chain_potential(px, pz, wx, wz, mu, n), direct, rtol=1e-12,
                               atol=1e-14)


def test_influence_matrix_uniform_doublet_closed_body():
    """A uniform doublet on a closed contour gives potential +1 inside (Gauss), so D @ 1 = 1."""
    th = np.linspace(0, -2 * np.pi, 41)  # clockwise -> outward normals with n = rot90(t)
    body_x, body_z = np.cos(th), np.sin(th)
    cx = 0.3 * np.cos(np.linspace(0, 6, 40))
    cz = 0.3 * np.sin(np.linspace(0, 6, 40))
    S, D = K.influence_matrices(cx, cz, body_x, body_z)
    np.testing.assert_allclose(D.sum(axis=1), 1.0, atol=1e-12)
