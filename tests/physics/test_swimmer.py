"""Self-propelled swimmer (docs/method.md §6.1): balance at steady state, similarity, start
independence, and the stored flow snapshots."""
import numpy as np
import pytest

import panelsim
from panelsim.dynamics.forward import drag_law

pytestmark = pytest.mark.physics

# the plain path explicitly (the package's defaults are the study's numerics; u0 0.1 below)
LOW = dict(N=40, N_step=40, wake_method="direct", acceleration="none", merge_spacing=0.0,
           tree_near_cutoff=12.0)


@pytest.fixture(scope="module")
def converged_li04():
    """Li = 0.4, A* = 0.7, DC = 1, f = 1 Hz at low resolution converges in ~27 cycles."""
    return panelsim.simulate(panelsim.SwimmerCase(Li=0.4, A_star=0.7, DC=1.0, f=1.0, u0=0.1,
                                                  **LOW))


def test_steady_state_balance(converged_li04):
    ds = converged_li04
    assert ds.converged.item() == 1 and ds.status_code.item() == 0
    case_tol = 1e-4
    assert abs(ds.C_T_net.item()) < case_tol
    # mean thrust equals mean drag: |T - D| / D = |C_T,net| / (Li / 2) (drag coeff. on S_p)
    T, D = ds.thrust_mean.item(), ds.drag_mean.item()
    assert abs(T - D) / D < case_tol / (0.4 / 2) * 1.0001
    # the mean drag is the drag law at the cycle's speeds (mean of U^2, not of U)
    assert D == pytest.approx(drag_law(1000.0, 0.4 / 8, 8 * 0.07, ds.U_mean.item()), rel=0.02)
    # CoT m U = P (seed eq. eff_cot) and eta = mean(T U)/P ~ T U / P at small surge
    m = 3.86 * 1000.0 * 0.07 ** 2
    assert ds.CoT.item() * m * ds.U_mean.item() == pytest.approx(ds.power_mean.item(), rel=1e-12)
    assert ds.eta.item() == pytest.approx(T * ds.U_mean.item() / ds.power_mean.item(), rel=5e-3)
    # the per-cycle record ends with the converged cycle
    assert ds.C_T_net_cycle.values[-1] == pytest.approx(ds.C_T_net.item())
    assert ds.n_cycles.item() == ds.sizes["cycle"]


def test_start_independence(converged_li04):
    """The steady state does not depend on the initial speed (0.1 m/s vs the Garrick-based
    estimate): Ubar and CoT agree within 0.2 % (docs/method.md §6.2). At Li = 0.4 the 1e-4
    criterion bounds the remaining speed error to ~|C_T,net|/Li ~ 2.5e-4 of Ubar."""
    b = panelsim.simulate(panelsim.SwimmerCase(Li=0.4, A_star=0.7, DC=1.0, f=1.0, u0="scaling",
                                               **LOW))
    a = converged_li04
    assert b.converged.item() == 1
    assert b.attrs["input_u0_used"] != a.attrs["input_u0_used"]
    assert b.U_mean.item() == pytest.approx(a.U_mean.item(), rel=2e-3)
    assert b.CoT.item() == pytest.approx(a.CoT.item(), rel=2e-3)
    assert b.n_cycles.item() < a.n_cycles.item()   # the point of the option


def test_density_independence():
    """rho = 1000 vs 500: the mass (m* rho c^2) and every force scale with rho, so the motion
    and all coefficients are identical to round-off."""
    out = []
    for rho in (1000.0, 500.0):
        out.append(panelsim.simulate(panelsim.SwimmerCase(Li=0.08, A_star=0.5, DC=0.5, f=1.0,
                                                          rho=rho, max_cycles=3, u0=0.1,
                                                          **LOW)))
    a, b = out
    np.testing.assert_allclose(b.U.values, a.U.values, rtol=1e-9)
    for name in ("U_mean", "C_T", "C_P", "CoT", "eta", "St", "k"):
        assert b[name].item() == pytest.approx(a[name].item(), rel=1e-9)
    assert b.thrust_mean.item() == pytest.approx(0.5 * a.thrust_mean.item(), rel=1e-9)


def test_cycle_limit_is_reported_not_converged():
    ds = panelsim.simulate(panelsim.SwimmerCase(Li=0.08, A_star=0.5, DC=0.5, f=1.0, max_cycles=2,
                                                u0=0.1, **LOW))
    assert ds.converged.item() == 0 and ds.status_code.item() == 1
    assert abs(ds.C_T_net.item()) > 1e-4 and ds.n_cycles.item() == 2
    assert "cycle limit" in ds.attrs["status"]


def test_intermittent_coast_is_unforced_deceleration():
    """During the coast the foil is at theta = 0: thrust ~ 0 up to the decaying wake's effect, and
    the speed decays under the U^2 drag law."""
    ds = panelsim.simulate(panelsim.SwimmerCase(Li=0.08, A_star=0.5, DC=0.5, f=1.0, max_cycles=3,
                                                u0=0.1, **LOW))
    t = ds.time.values
    coast = (t > 2.0 + 1.3) & (t < 2.0 + 1.95)   # inside the second cycle's coast
    assert np.all(ds.theta.values[coast] == 0.0)
    assert np.all(np.diff(ds.U.values[coast]) < 0)
    peak = np.abs(ds.thrust.values).max()
    assert np.abs(ds.thrust.values[coast]).max() < 0.1 * peak


def test_discretisation_case_doubling_resolution():
    """Seed discretisation case (Li = 0.08, A* = 0.5, DC = 0.5, f = 1 Hz) at reduced resolution:
    doubling N or N_step changes Ubar and CoT by < 3 % at N = N_step = 48 (measured: N x2:
    +1.5 %, -2.3 %; N_step x2: -1.0 %, -1.6 %). At the paper's 150 the full sweep measured
    N x2: -0.21 %, -1.26 % and N_step x2: -0.35 %, -0.18 % (< 2 %, as the seed)."""
    base = dict(Li=0.08, A_star=0.5, DC=0.5, f=1.0, u0="scaling", acceleration="none",
                merge_spacing=0.0, tree_near_cutoff=12.0)
    ref = panelsim.simulate(panelsim.SwimmerCase(N=48, N_step=48, **base))
    for N, S in ((96, 48), (48, 96)):
        ds = panelsim.simulate(panelsim.SwimmerCase(N=N, N_step=S, **base))
        assert ds.converged.item() == 1
        assert abs(ds.U_mean.item() / ref.U_mean.item() - 1) < 0.03
        assert abs(ds.CoT.item() / ref.CoT.item() - 1) < 0.03


def test_snapshots_hold_the_state_at_their_times():
    """Each stored snapshot (swimmer.Snapshot -> snapshot_* variables) is the state at its time:
    pitch, speed and position equal the time series there, the pitch rate the kinematics', the
    wake has one node per step already taken (one is shed per step), and the TE-panel tip lies
    te_panel_factor U dt behind the trailing edge (body node 0). All exact or to round-off."""
    from panelsim.post.flowfield import body_outline
    from panelsim.motion.kinematics import PitchKinematics

    case = panelsim.SwimmerCase(Li=0.4, A_star=0.7, DC=1.0, f=1.0, max_cycles=1, u0=0.1, **LOW)
    ds = panelsim.simulate(case, snapshot_cycle_fractions=[0.3, 0.8])
    kin = PitchKinematics(case.A_star, case.f, case.DC, case.envelope_m)
    dt = kin.T_burst / case.N_step
    t = ds.time.values
    assert ds.sizes["snapshot"] == 2
    for i in range(2):
        j = int(np.argmin(np.abs(t - ds.snapshot_time.values[i])))
        assert t[j] == ds.snapshot_time.values[i]
        assert j > case.N_step           # in the extra cycle after the last one
        for name in ("theta", "U", "x_le"):
            assert ds[f"snapshot_{name}"].values[i] == ds[name].values[j]
        assert ds.snapshot_theta_dot.values[i] == float(kin(t[j])[1]) != 0.0
        assert np.isfinite(ds.wake_x.values[i]).sum() == j
        assert np.isfinite(ds.wake_gamma.values[i]).sum() == j
        xb, zb = body_outline(ds, i)
        tip = np.hypot(ds.snapshot_tip_x.values[i] - xb[0], ds.snapshot_tip_z.values[i] - zb[0])
        U = ds.snapshot_U.values[i]
        assert tip == pytest.approx(case.te_panel_factor * U * dt, rel=1e-9)
        assert ds.snapshot_tip_z.values[i] != 0.0
        # sources of a rigid motion carry no net flux (sum sigma_j L_j = 0; the doublets do not)
        L = np.hypot(np.diff(xb), np.diff(zb))
        for name, zero in (("snapshot_sigma", True), ("snapshot_mu", False)):
            v = ds[name].values[i]
            assert (abs(np.sum(v * L)) < 1e-12 * np.sum(np.abs(v) * L)) == zero
