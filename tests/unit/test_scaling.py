"""panelsim.study.scaling and panelsim.study.normalise against synthetic data with known answers."""
import math

import numpy as np
import pytest
import xarray as xr

from panelsim.study import normalise, scaling
def test_wake_function_limits_and_garrick():
    k = np.logspace(-2, 3, 200)
    w = scaling.wake_function(k)
    assert np.all(w >= 3 / 16 - 1e-9)                    # w(k) >= 3/16 (docs/method.md §8.3)
    assert w[-1] == pytest.approx(3 / 16, rel=1e-4)
    # with the seed's printed c1, c2 the thrust law can never exceed 0.105 (docs/method.md §12.2)
    assert np.max(scaling.ct_cont(k, 0.536, 2.3)) < 0.106
    # Garrick's pitch-about-LE thrust in the seed's normalisation
    assert scaling.ct_cont(1e3, scaling.GARRICK_C1, scaling.GARRICK_C2) == \
        pytest.approx(math.pi ** 3 / 8 * (0.75 - 3 / 16), rel=1e-4)


def _synthetic(n, rng, noise=0.0):
    k = rng.uniform(0.3, 4.0, n)
    St = rng.uniform(0.1, 0.9, n)
    c = dict(c1=2.1, c2=2.9, c3=4.6, c4=17.0, c5=16.9)
    CT = scaling.ct_cont(k, c["c1"], c["c2"]) + noise * rng.standard_normal(n)
    CP = scaling.cp_cont(k, St, c["c3"], c["c4"], c["c5"]) + 5 * noise * rng.standard_normal(n)
    return k, St, CT, CP, c


def test_fits_recover_known_coefficients_exactly():
    k, St, CT, CP, c = _synthetic(40, np.random.default_rng(1))
    ft, fp = scaling.fit_thrust(k, CT), scaling.fit_power(k, St, CP)
    np.testing.assert_allclose(ft["coef"], [c["c1"], c["c2"]], rtol=1e-10)
    np.testing.assert_allclose(fp["coef"], [c["c3"], c["c4"], c["c5"]], rtol=1e-9)
    assert ft["r2"] == pytest.approx(1.0)


def test_fits_with_noise_and_standard_errors():
    rng = np.random.default_rng(7)
    k, St, CT, CP, c = _synthetic(200, rng, noise=0.02)
    ft, fp = scaling.fit_thrust(k, CT), scaling.fit_power(k, St, CP)
    for est, se, true in zip(list(ft["coef"]) + list(fp["coef"]), list(ft["stderr"]) + list(fp["stderr"]),
                             [c[n] for n in ("c1", "c2", "c3", "c4", "c5")]):
        assert 0 < se < 0.5 * abs(true)
        assert abs(est - true) < 4 * se
    assert ft["rms"] == pytest.approx(0.02, rel=0.2)
    # standard errors shrink like 1/sqrt(n)
    k2, St2, CT2, _, _ = _synthetic(3200, np.random.default_rng(8), noise=0.02)
    assert scaling.fit_thrust(k2, CT2)["stderr"][0] < 0.4 * ft["stderr"][0]


def test_fit_too_few_points_is_nan_not_crash():
    f = scaling.fit_power([1.0, 2.0], [0.3, 0.4], [5.0, 6.0])
    assert np.all(np.isnan(f["coef"]))
    f = scaling.fit_thrust([1.0, 2.0], [1.0, 1.5])
    assert np.all(np.isfinite(f["coef"])) and np.all(np.isnan(f["stderr"]))


@pytest.mark.parametrize("Li, DC, A_star, f", [(0.04, 1.0, 0.7, 1.0), (0.08, 0.5, 0.5, 1.0),
                                               (0.4, 0.2, 0.3, 1.0), (0.4, 1.0, 0.3, 0.2)])
def test_U_scale_round_trip(Li, DC, A_star, f):
    c1, c2, chord = 2.1, 2.9, 0.07
    U = scaling.predict_U(Li, DC, A_star, f, c1, c2, chord)
    assert U > 0
    k = f * chord / U
    # self-consistent: U = f A sqrt(2 DC C_T^cont(k) / Li) at k = f c / U (seed eq. U_scale)
    rhs = f * A_star * chord * math.sqrt(2 * DC * scaling.ct_cont(k, c1, c2) / Li)
    assert U == pytest.approx(rhs, rel=1e-10)
    # and the reverse: with C_T/DC from the law at that k, the drag balance gives back U
    CT = DC * scaling.ct_cont(k, c1, c2)
    assert math.sqrt(2 * CT / Li) * f * A_star * chord == pytest.approx(U, rel=1e-10)
    # U scales with f at fixed Li, DC, A* (k is independent of f)
    assert scaling.predict_U(Li, DC, A_star, 2 * f, c1, c2, chord) == pytest.approx(2 * U, rel=1e-10)


def test_cot_scale_is_the_cot_definition():
    # CoT = P/(m U) with P = C_P rho S_p f^2 A^2 U  ->  CoT_scale with C_P = DC C_P^cont
    f, A_star, DC, k, St, chord, m_star, rho = 1.0, 0.5, 0.5, 1.2, 0.35, 0.07, 3.86, 1000.0
    c3, c4, c5 = 4.5, 17.0, 16.9
    CP = DC * scaling.cp_cont(k, St, c3, c4, c5)
    P_over_U = CP * rho * chord * f ** 2 * (A_star * chord) ** 2
    cot = P_over_U / (m_star * rho * chord ** 2)
    assert scaling.cot_scale(f, A_star, DC, k, St, c3, c4, c5, chord, m_star, rho) == pytest.approx(cot)
    assert scaling.cot_scale(f, A_star, DC, k, St, c3, c4, c5, chord, m_star, 500.0) == pytest.approx(cot)


def _synthetic_sweep(c=dict(c1=2.1, c2=2.9, c3=4.6, c4=17.0, c5=16.9), status=None):
    rows = []
    for Li in (0.04, 0.4):
        for A in (0.3, 0.7):
            for f in (0.2, 0.6, 1.0):
                rows.append((Li, A, 1.0, f))
            for DC in (0.3, 0.6):
                rows.append((Li, A, DC, 1.0))
    Li, A, DC, f = (np.array(v) for v in zip(*rows))
    k = np.array([scaling.predict_k(*r, c["c1"], c["c2"]) for r in zip(Li, DC, A)])
    U = f * 0.07 / k
    St = A * k
    CTb = scaling.ct_cont(k, c["c1"], c["c2"])
    CPb = scaling.cp_cont(k, St, c["c3"], c["c4"], c["c5"])
    CoT = scaling.cot_scale(f, A, DC, k, St, c["c3"], c["c4"], c["c5"])
    n = len(rows)
    st = np.zeros(n, int) if status is None else status
    ids = [f"case{i}" for i in range(n)]
    return xr.Dataset(
        {"U_mean": ("case", U), "k": ("case", k), "St": ("case", St), "C_T": ("case", DC * CTb),
         "C_P": ("case", DC * CPb), "C_T_burst": ("case", CTb), "C_P_burst": ("case", CPb),
         "CoT": ("case", CoT), "eta": ("case", CTb / CPb), "status_code": ("case", st)},
        coords={"case": ids, "Li": ("case", Li), "A_star": ("case", A), "DC": ("case", DC),
                "f": ("case", f), "N": ("case", np.full(n, 150)), "N_step": ("case", np.full(n, 150)),
                "chord": ("case", np.full(n, 0.07)), "m_star": ("case", np.full(n, 3.86)),
                "rho": ("case", np.full(n, 1000.0))})


def test_scaling_dataset_on_exact_law():
    sw = _synthetic_sweep()
    status = np.zeros(sw.sizes["case"], int)
    status[3], status[5] = 1, 2            # an unconverged and a failed case: not fitted
    sw["status_code"] = ("case", status)
    sw["U_mean"][5] = np.nan
    ds = scaling.scaling_dataset(sw)
    for name, v in dict(c1=2.1, c2=2.9, c3=4.6, c4=17.0, c5=16.9).items():
        assert float(ds[name]) == pytest.approx(v, rel=1e-8)
        assert float(ds[f"{name}_seed"]) == scaling.SEED_COEFFICIENTS[name]
    assert int(ds["n_fit"]) == sw.sizes["case"] - 2
    assert ds["in_fit"].values[3] == 0 and ds["in_fit"].values[5] == 0
    fit = ds["in_fit"].values == 1
    np.testing.assert_allclose(ds["R_U"].values[fit], 1.0, rtol=1e-8)
    np.testing.assert_allclose(ds["R_CoT"].values[fit], 1.0, rtol=1e-8)
    np.testing.assert_allclose(ds["R_CoT_pred"].values[fit], 1.0, rtol=1e-7)
    assert float(ds["max_abs_R_U_minus_1"]) < 1e-7
    assert "SIMULATED" in ds["CoT_scale"].attrs["long_name"]
    assert "PREDICTED" in ds["CoT_scale_pred"].attrs["long_name"]
    assert "cannot reproduce" in ds.attrs["seed_note"]
    # the seed's thrust coefficients underpredict the speed badly (docs/method.md §12.2)
    assert np.nanmax(ds["R_U_seed"].values[fit]) < 0.6


def test_loglog_interp_exact_on_power_law_and_flags_extrapolation():
    U = np.array([0.05, 0.08, 0.12, 0.2])
    cot = 3.0 * U ** 2
    x = np.array([0.06, 0.1, 0.15, 0.2, 0.03, 0.3])
    y, ex = normalise.loglog_interp(x, U, cot)
    np.testing.assert_allclose(y, 3.0 * x ** 2, rtol=1e-12)   # exact, also when extrapolated
    assert list(ex) == [False, False, False, False, True, True]
    y, ex = normalise.loglog_interp([0.1], U[::-1], cot[::-1])   # order does not matter
    assert y[0] == pytest.approx(0.03)
    y, ex = normalise.loglog_interp([0.1], [0.1], [1.0])          # one point: undefined
    assert np.isnan(y[0])


def test_normalised_dataset():
    # continuous CoT = a U^2 exactly; an intermittent case at the same U is cheaper by a factor
    rows, Us, cots, etas = [], [], [], []
    for Li, A, a in ((0.04, 0.7, 2.0), (0.4, 0.3, 5.0)):
        for f in (0.2, 0.6, 1.0):
            U = 0.2 * f
            rows.append((Li, A, 1.0, f)); Us.append(U); cots.append(a * U ** 2); etas.append(0.2)
        for DC, U, fac in ((0.3, 0.1, 0.5), (0.6, 0.15, 0.8), (0.2, 0.02, 0.9)):   # last: extrapolated
            rows.append((Li, A, DC, 1.0)); Us.append(U); cots.append(fac * a * U ** 2); etas.append(0.2 / fac)
    Li, A, DC, f = (np.array(v) for v in zip(*rows))
    n = len(rows)
    sw = xr.Dataset({"U_mean": ("case", np.array(Us)), "CoT": ("case", np.array(cots)),
                     "eta": ("case", np.array(etas)), "status_code": ("case", np.zeros(n, int))},
                    coords={"case": [f"c{i}" for i in range(n)], "Li": ("case", Li), "A_star": ("case", A),
                            "DC": ("case", DC), "f": ("case", f), "N": ("case", np.full(n, 150)),
                            "N_step": ("case", np.full(n, 150))})
    ds = normalise.normalised_dataset(sw)
    assert ds.sizes["case"] == 6
    np.testing.assert_allclose(ds["CoT_hat"].values, [0.5, 0.8, 0.9] * 2, rtol=1e-12)
    np.testing.assert_allclose(ds["eta_hat"].values, [2.0, 1.25, 1 / 0.9] * 2, rtol=1e-12)
    assert list(ds["extrapolated"].values) == [0, 0, 1] * 2
    np.testing.assert_allclose(ds["DC_opt"].values, [[np.nan, 0.3], [0.3, np.nan]])   # A* grid (0.3, 0.7)
    assert float(ds["max_saving"]) == pytest.approx(0.5)
    assert ds["max_saving"].attrs["DC"] == 0.3 and ds["max_saving"].attrs["extrapolated"] == 0
    assert float(ds["max_saving_interpolated"]) == pytest.approx(0.5)
    assert ds.attrs["n_extrapolated"] == 2
