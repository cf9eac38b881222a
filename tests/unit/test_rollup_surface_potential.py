"""The onset flow's potential along a body's surface (multibody.onset_surface_potential), which
the school's rollup moves into a body's doublets (docs/method.md §7, The rollup), against the
exact potential of a point vortex outside the contour."""
import numpy as np
import pytest

from panelsim.school.multibody import onset_surface_potential


def _vortex_on_ellipse(n, gamma=0.3, vortex=(0.9, 0.35)):
    """Midpoints of an ellipse (semi-axes 0.5, 0.06, like a thin section) in contour order
    from its rear end, and a point vortex outside it: velocity there and the exact potential
    gamma/(2 pi) arg(z - z_v) with the branch cut on the ray from the vortex away from the
    ellipse's centre (it never meets the contour)."""
    t = 2 * np.pi * (np.arange(n) + 0.5) / n
    mx, mz = 0.5 * np.cos(t), -0.06 * np.sin(t)
    zv = complex(*vortex)
    d = (mx + 1j * mz) - zv
    u_minus_iw = -1j * gamma / (2 * np.pi * d)
    exact = gamma / (2 * np.pi) * np.angle(d / (zv - 0.0) * -1.0)   # cut along z_v + t z_v
    return mx, mz, u_minus_iw.real, -u_minus_iw.imag, exact


@pytest.mark.parametrize("n", [80, 160])
def test_surface_potential_is_the_vortex_potential(n):
    """The trapezoidal line integral is second order: at n midpoints the error against the
    exact potential (same gauge and ramp) is below 1e-3 / 2.5e-4 of the potential's range
    (measured 4.7e-4 / 1.2e-4; 1.9e-3 at 40, 2.9e-5 at 320: 4x per doubling)."""
    mx, mz, ux, uz, exact = _vortex_on_ellipse(n)
    phi = np.empty(n)
    onset_surface_potential(mx, mz, ux, uz, phi)
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(mx), np.diff(mz)))])
    ref = exact - exact[0]
    ref -= ref[-1] * arc / arc[-1]
    assert phi[0] == 0.0 and abs(phi[-1]) < 1e-15
    err = np.abs(phi - ref).max() / np.ptp(ref)
    assert err < {80: 1e-3, 160: 2.5e-4}[n], err


def test_surface_potential_closure_goes_to_the_ramp():
    """A uniform stream has potential u x + w z: reproduced exactly up to the ramp, which here
    carries only the potential difference between the two rear panels."""
    n = 64
    t = 2 * np.pi * (np.arange(n) + 0.5) / n
    mx, mz = 0.5 * np.cos(t), -0.06 * np.sin(t)
    phi = np.empty(n)
    onset_surface_potential(mx, mz, np.full(n, 0.2), np.full(n, -0.1), phi)
    exact = 0.2 * mx - 0.1 * mz
    ref = exact - exact[0]
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(mx), np.diff(mz)))])
    ref -= ref[-1] * arc / arc[-1]
    np.testing.assert_allclose(phi, ref, atol=1e-15)
