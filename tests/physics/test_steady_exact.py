"""Steady flow past the Van de Vooren airfoil: exact conformal-map solution (Katz & Plotkin 6.7)."""
import numpy as np
import pytest

import panelsim
from panelsim.theory import vandevooren_cl, vandevooren_surface_cp

pytestmark = pytest.mark.physics

EPS, TAU, ALPHA = 0.05, 18.0, 5.0


def _cp_error(ds, ref):
    """rms difference of the panel-midpoint Cp from the exact Cp interpolated in x per surface."""
    N = ds.sizes["panel"]
    x, cp = ds.x.values, ds.Cp.values
    xr_, cpr = ref["x"], ref["cp"]
    h = len(xr_) // 2
    lower = np.interp(x[: N // 2], xr_[: h + 1][::-1], cpr[: h + 1][::-1])
    upper = np.interp(x[N // 2:], xr_[h:], cpr[h:])
    return float(np.sqrt(np.mean((np.concatenate([lower, upper]) - cp) ** 2)))


def test_vandevooren_lift_and_pressure_converge_first_order():
    exact = vandevooren_cl(EPS, TAU, ALPHA)
    ref = vandevooren_surface_cp(EPS, TAU, ALPHA, n_points=4000)
    errs, cp_errs = [], []
    for N in (50, 100, 200, 400):
        ds = panelsim.steady_solve("vandevooren", ALPHA, N, EPS, TAU)
        errs.append(abs(ds.C_l.item() / exact - 1))
        cp_errs.append(_cp_error(ds, ref))
        # the pressure integral and Kutta-Joukowski agree to the same order
        assert ds.C_l_kutta_joukowski.item() == pytest.approx(ds.C_l.item(), rel=3 * errs[-1])
    # measured: 2.2 %, 1.2 %, 0.60 %, 0.31 % (docs/method.md §11: ~1 % at N = 100, first order)
    assert errs[1] < 0.015 and errs[3] < 0.004
    order = np.polyfit(np.log([50, 100, 200, 400]), np.log(errs), 1)[0]
    assert -1.3 < order < -0.8
    # surface Cp: rms 0.026 at N = 100 down to 0.0046 at N = 400
    assert cp_errs[1] < 0.04 and cp_errs[3] < 0.007
    assert all(b < a for a, b in zip(cp_errs, cp_errs[1:]))


def test_symmetric_section_no_lift_at_zero_incidence():
    ds = panelsim.steady_solve("vandevooren", 0.0, 100, EPS, TAU)
    assert abs(ds.C_l.item()) < 1e-10
