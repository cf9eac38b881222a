"""Flow fields rebuilt from stored snapshots satisfy the body boundary condition and Kelvin."""
import numpy as np
import pytest

import panelsim
from panelsim.flowfield import snapshot_velocity, snapshot_vorticity
from panelsim.geometry import to_inertial

pytestmark = pytest.mark.physics


def _snapshot(N):
    case = panelsim.SwimmerCase(Li=0.4, A_star=0.7, DC=0.5, f=1.0, N=N, N_step=60, max_cycles=2,
                                wake_method="direct")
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
