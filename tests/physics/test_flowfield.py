"""Flow fields rebuilt from stored snapshots satisfy the body boundary condition and Kelvin."""
import numpy as np
import pytest

import panelsim
from panelsim.post.flowfield import snapshot_velocity, snapshot_vorticity
from panelsim.body.geometry import to_inertial

pytestmark = pytest.mark.physics

#: the plain path (the package's defaults are the study's numerics since issue 20 §7)
PLAIN = dict(u0=0.1, acceleration="none", merge_spacing=0.0, tree_near_cutoff=12.0)


def _snapshot(N):
    case = panelsim.SwimmerCase(Li=0.4, A_star=0.7, DC=0.5, f=1.0, N=N, N_step=60, max_cycles=2,
                                wake_method="direct", **PLAIN)
    return panelsim.simulate(case, snapshot_cycle_fractions=[0.25, 0.5])


@pytest.fixture(scope="module")
def snap():
    return _snapshot(60)


def test_rebuilt_field_vanishes_inside_the_body(snap):
    """Dirichlet formulation: the perturbation potential is zero inside the body, so the rebuilt
    velocity field vanishes there (up to discretisation). Measured on the chord line
    (0.1 <= x/c <= 0.8): max |u| / U = 0.11 at N = 60 and 0.024 at N = 120 (second order)."""
    errs = []
    for ds in (snap, _snapshot(120)):
        xb = np.linspace(0.1, 0.8, 15) * 0.07
        px, pz = to_inertial(xb, 0 * xb, float(ds.snapshot_x_le[0]), 0.0,
                             float(ds.snapshot_theta[0]))
        u, w = snapshot_velocity(ds, 0, px, pz)
        errs.append(np.hypot(u, w).max() / float(ds.snapshot_U[0]))
        # outside, the field is a real perturbation of order U
        uo, wo = snapshot_velocity(ds, 0, px, pz + 0.02)
        assert np.hypot(uo, wo).max() > 0.05 * float(ds.snapshot_U[0])
    assert errs[1] < 0.04 and errs[1] < 0.5 * errs[0]


def test_vorticity_integrates_to_wake_circulation(snap):
    ds = snap
    i = 0
    wx, wz, g = ds.wake_x.values[i], ds.wake_z.values[i], ds.wake_gamma.values[i]
    ok = np.isfinite(wx)
    # sum over the oldest 40 nodes (a compact group), integrated on a fine grid around them
    sel = np.nonzero(ok)[0][:40]
    x0, x1 = wx[sel].min() - 0.03, wx[sel].max() + 0.03
    z0, z1 = wz[sel].min() - 0.03, wz[sel].max() + 0.03
    gx, gz = np.meshgrid(np.linspace(x0, x1, 301), np.linspace(z0, z1, 301))
    om = snapshot_vorticity(ds.isel(wake_node=sel), i, gx, gz)
    integral = om.sum() * (gx[0, 1] - gx[0, 0]) * (gz[1, 0] - gz[0, 0])
    # a Krasny blob holds Gamma (1 - delta^2/(R^2 + delta^2)) within R; R ~ 0.03 m, delta 4.2 mm
    assert integral == pytest.approx(g[sel].sum(), rel=0.05, abs=0.05 * np.abs(g[sel]).sum())


def _heaving_naca_snapshot(N):
    # heave + pitch about the quarter chord of a NACA 0012: every part of the pose the rebuilt
    # field must use (section, heave h, pivot); at t/T = 0.25 the heave is at its maximum h0
    case = panelsim.SwimmerCase(Li=0.4, A_star=0.7, DC=1.0, f=1.0, N=N, N_step=60, max_cycles=2,
                                wake_method="direct", **PLAIN, section="naca0012", heave=0.1,
                                pitch_deg=5.0, phase_deg=90.0, pivot=0.25)
    return panelsim.simulate(case, snapshot_cycle_fractions=[0.25])


def _chord_line(ds, xc, h):
    """Points on the chord line x/c = xc of snapshot 0, pitched about the quarter chord and
    heaved by h (as panelsim.flow.bem.BodyPose.place)."""
    c = 0.07
    x_piv = float(ds.snapshot_x_le[0]) + 0.25 * c
    return to_inertial(xc * c - 0.25 * c, 0 * xc, x_piv, h, float(ds.snapshot_theta[0]))


def test_heaving_naca0012_field_vanishes_inside_the_body():
    """The same Dirichlet check for a heaving NACA 0012 pitched about x_p = c/4: the rebuilt field
    vanishes on the chord line of the body where the solver placed it (heave h, pivot,
    docs/method.md §3). Measured max |u| / U on 0.1 <= x/c <= 0.8: 0.0045 at N = 60 and 0.0014
    at N = 120 (falling with N, as the teardrop's); the bound 0.01 leaves a factor 7 for the
    discretisation error and must still fall with N. The chord line of the un-heaved body (where
    the old rebuild put a teardrop) is h = 0.1 c away, outside the body: 0.38 U there (bound
    0.2 U), so the check tells the two placements apart."""
    errs = []
    for N in (60, 120):
        ds = _heaving_naca_snapshot(N)
        h = float(ds.snapshot_h[0])
        assert h == pytest.approx(0.1 * 0.07, rel=1e-6)         # the snapshot is at peak heave
        U = float(ds.snapshot_U[0])
        xc = np.linspace(0.1, 0.8, 15)
        px, pz = _chord_line(ds, xc, h)
        u, w = snapshot_velocity(ds, 0, px, pz)
        errs.append(np.hypot(u, w).max() / U)
        # the same line without the heave lies outside the body: a real perturbation there
        qx, qz = _chord_line(ds, xc, 0.0)
        uo, wo = snapshot_velocity(ds, 0, qx, qz)
        assert np.hypot(uo, wo).max() > 0.2 * U
    assert errs[1] < 0.01 and errs[1] < 0.5 * errs[0], errs


def test_body_outline_follows_the_section_heave_and_pivot():
    """body_outline is the case's NACA 0012 at the snapshot's pose: its TE and LE are where the
    pitch about the quarter chord and the heave put them (to 1e-12 m: the same arithmetic)."""
    from panelsim.post.flowfield import body_outline
    ds = _heaving_naca_snapshot(60)
    xb, zb = body_outline(ds, 0)
    h, th, c = float(ds.snapshot_h[0]), float(ds.snapshot_theta[0]), 0.07
    x_piv = float(ds.snapshot_x_le[0]) + 0.25 * c
    te_x, te_z = to_inertial(np.array([0.75 * c]), np.array([0.0]), x_piv, h, th)
    assert xb[0] == pytest.approx(te_x[0], abs=1e-12) and zb[0] == pytest.approx(te_z[0], abs=1e-12)
    # the NACA 0012 is 12 % thick: the outline's extent normal to the chord is 0.12 c
    n = (np.sin(th), np.cos(th))
    thick = np.ptp((xb - x_piv) * n[0] + (zb - h) * n[1])
    assert thick == pytest.approx(0.12 * c, rel=0.02)
