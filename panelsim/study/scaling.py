"""Scaling laws of intermittent swimming (seed section "Scaling Laws of Intermittent Swimming").

Thrust (seed eqs. ``Ct_cont``, ``Ct_scale_int``)::

    C_T / DC = c1 - c2 w(k),       w(k): Garrick's wake function, Theodorsen F, G at k_T = pi k

Power (seed eq. ``CP_scale_int``)::

    C_P / DC = c3 + c4 phi1 + c5 phi2,  phi1 = (St^2/k) k*/(k*+1),  phi2 = St^2 k*,  k* = k/(1+4 St^2)

Speed (seed eq. ``U_scale``), solved self-consistently because k = f c / U depends on U::

    U = f A sqrt(2 DC C_T^cont(k) / Li)   <=>   k^2 C_T^cont(k) = Li / (2 DC A*^2)

(independent of f), solved for k with :func:`scipy.optimize.brentq`; then U = f c / k, St = A* k.

Cost of transport (seed eq. ``CoT_scale``)::

    CoT = rho S_p f^2 A^2 / m * DC * C_P^cont(k, St),   S_p = c (unit span), m = m* rho c^2

All coefficients are fitted by ordinary linear least squares, with standard errors from the
covariance s^2 (X^T X)^-1, s^2 = RSS / (n - p). Only converged cases (``status_code == 0``) at the
reference resolution (N, N_step) enter the fits.

The seed's printed coefficients (c1 = 0.536, c2 = 2.3, c3 = 4.551, c4 = 17.08, c5 = 16.86) are kept
beside the fitted ones. Note (docs/method.md §12.2): since w(k) >= 3/16 for every k, the
printed c1, c2 give C_T/DC <= 0.105, while the seed's own worked cases report C_T/DC between 0.67
and 2.22 -- the printed thrust coefficients cannot reproduce the seed's own data. Garrick's linear
theory for pitching about the leading edge gives C_T = (pi^3/8)(3/4 - w(k)), i.e.
c1 = 3 pi^3/32, c2 = pi^3/8, also stored for reference. Nothing here forces a match.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

from ..theory import linear as _theory

__all__ = [
    "SEED_COEFFICIENTS", "GARRICK_C1", "GARRICK_C2", "SEED_NOTE",
    "theodorsen", "wake_function", "k_star", "phi1", "phi2", "ct_cont", "cp_cont",
    "linear_fit", "fit_thrust", "fit_power", "predict_k", "predict_U", "cot_scale",
    "scaling_dataset", "reference_mask",
]

SEED_COEFFICIENTS = {"c1": 0.536, "c2": 2.3, "c3": 4.551, "c4": 17.08, "c5": 16.86}
GARRICK_C1 = 3.0 * math.pi ** 3 / 32.0
GARRICK_C2 = math.pi ** 3 / 8.0
SEED_NOTE = ("The seed's printed c1 = 0.536, c2 = 2.3 cannot reproduce the seed's own C_T/DC values: "
             "w(k) >= 3/16 for all k, so they give C_T/DC <= 0.105, while the seed's worked cases "
             "report C_T/DC = 0.67-2.22 (docs/method.md §12.2). Fitted coefficients are reported beside the "
             "printed ones; no match is forced. Garrick's theory gives c1 = 3 pi^3/32, c2 = pi^3/8.")


# --------------------------------------------------------------------------------------------
# Theodorsen / Garrick
# --------------------------------------------------------------------------------------------
# Theodorsen's C(k_T) and the seed's w(k) (eq. Ct_cont, k = f c / U; >= 3/16 for every k)
theodorsen = _theory.theodorsen
wake_function = _theory.garrick_wake_function


def k_star(k, St):
    return np.asarray(k, float) / (1.0 + 4.0 * np.asarray(St, float) ** 2)


def phi1(k, St):
    """Large-amplitude separating shear layer term (St^2/k) k*/(k*+1)."""
    ks = k_star(k, St)
    return np.asarray(St, float) ** 2 / np.asarray(k, float) * ks / (ks + 1.0)


def phi2(k, St):
    """Vortex proximity term St^2 k*."""
    return np.asarray(St, float) ** 2 * k_star(k, St)


def ct_cont(k, c1, c2):
    """C_T^cont(k) = c1 - c2 w(k) (seed eq. Ct_cont)."""
    return c1 - c2 * wake_function(k)


def cp_cont(k, St, c3, c4, c5):
    """C_P^cont(k, St) = c3 + c4 phi1 + c5 phi2 (seed eq. CP_scale)."""
    return c3 + c4 * phi1(k, St) + c5 * phi2(k, St)


# --------------------------------------------------------------------------------------------
# fits
# --------------------------------------------------------------------------------------------
def linear_fit(X, y):
    """Ordinary least squares y ~ X b.

    Returns dict: coef (p,), stderr (p,), cov (p, p), n, rms (residual rms), r2. With n <= p the
    covariance (and so the standard errors) is NaN; with n < p everything is NaN.
    """
    X = np.asarray(X, float)
    y = np.asarray(y, float)
    n, p = X.shape
    nan = np.full(p, np.nan)
    if n < p or n == 0:
        return {"coef": nan, "stderr": nan.copy(), "cov": np.full((p, p), np.nan), "n": n,
                "rms": np.nan, "r2": np.nan}
    coef, *_ = np.linalg.lstsq(X, y, rcond=None)
    res = y - X @ coef
    rss = float(res @ res)
    if n > p:
        s2 = rss / (n - p)
        try:
            cov = s2 * np.linalg.inv(X.T @ X)
        except np.linalg.LinAlgError:
            cov = np.full((p, p), np.nan)
    else:
        cov = np.full((p, p), np.nan)
    tss = float(((y - y.mean()) ** 2).sum())
    return {"coef": coef, "stderr": np.sqrt(np.diag(cov)), "cov": cov, "n": n,
            "rms": math.sqrt(rss / n), "r2": 1.0 - rss / tss if tss > 0 else np.nan}


def fit_thrust(k, CT_burst):
    """Fit C_T/DC = c1 - c2 w(k). Returns linear_fit's dict with coef = (c1, c2)."""
    k = np.asarray(k, float)
    X = np.column_stack([np.ones_like(k), -wake_function(k)])
    return linear_fit(X, CT_burst)


def fit_power(k, St, CP_burst):
    """Fit C_P/DC = c3 + c4 phi1 + c5 phi2. Returns linear_fit's dict with coef = (c3, c4, c5)."""
    k = np.asarray(k, float)
    X = np.column_stack([np.ones_like(k), phi1(k, St), phi2(k, St)])
    return linear_fit(X, CP_burst)


# --------------------------------------------------------------------------------------------
# predictions
# --------------------------------------------------------------------------------------------
_K_GRID = np.logspace(-3, 3, 241)


def predict_k(Li, DC, A_star, c1, c2):
    """Reduced frequency of the scaling-law swimmer: root of k^2 C_T^cont(k) = Li/(2 DC A*^2).

    Scalars in, scalar out; NaN when the relation has no root with C_T^cont > 0.
    """
    if not all(np.isfinite([Li, DC, A_star, c1, c2])) or DC <= 0 or A_star <= 0 or Li <= 0:
        return np.nan
    R = Li / (2.0 * DC * A_star ** 2)
    g_grid = _K_GRID ** 2 * ct_cont(_K_GRID, c1, c2) - R
    idx = np.nonzero((g_grid[:-1] < 0) & (g_grid[1:] >= 0))[0]
    if idx.size == 0:
        return np.nan
    i = idx[-1]

    def g(k):
        return k * k * float(ct_cont(k, c1, c2)) - R

    return brentq(g, _K_GRID[i], _K_GRID[i + 1], xtol=1e-14, rtol=1e-12)


def predict_U(Li, DC, A_star, f, c1, c2, chord=0.07):
    """Mean speed from seed eq. U_scale, solved self-consistently: U = f c / k (m/s)."""
    k = predict_k(Li, DC, A_star, c1, c2)
    return f * chord / k if np.isfinite(k) else np.nan


def cot_scale(f, A_star, DC, k, St, c3, c4, c5, chord=0.07, m_star=3.86, rho=1000.0):
    """Seed eq. CoT_scale: rho S_p f^2 A^2 / m * DC * C_P^cont(k, St)  [J/(kg m)].

    S_p = chord x unit span, A = A* chord, m = m* rho chord^2 (per unit span).
    """
    A = np.asarray(A_star, float) * chord
    m = m_star * rho * chord ** 2
    return rho * chord * np.asarray(f, float) ** 2 * A ** 2 / m * np.asarray(DC, float) \
        * cp_cont(k, St, c3, c4, c5)


# --------------------------------------------------------------------------------------------
# the study's scaling dataset
# --------------------------------------------------------------------------------------------
def reference_mask(sweep, N=None, N_step=None):
    """Cases that enter fits: converged (status_code == 0) at the reference resolution.

    The reference (N, N_step) defaults to the most common pair in the sweep.
    """
    Ns = np.asarray(sweep["N"].values)
    Ss = np.asarray(sweep["N_step"].values)
    if N is None or N_step is None:
        pairs, counts = np.unique(np.stack([Ns, Ss], axis=1), axis=0, return_counts=True)
        N, N_step = (int(v) for v in pairs[np.argmax(counts)])
    status = np.asarray(sweep["status_code"].values, dtype=float)
    return (status == 0) & (Ns == N) & (Ss == N_step), int(N), int(N_step)


def _var(sweep, name):
    return np.asarray(sweep[name].values, dtype=float)


def scaling_dataset(sweep, N=None, N_step=None):
    """Fits, predictions and ratios for a gathered sweep (see module docstring) -> xr.Dataset.

    Per-case variables on ``case`` (every case of ``sweep``; ``in_fit`` marks the fitted ones):
    w_k, phi1, phi2, k_star, C_T_burst, C_P_burst, C_T_burst_fit, C_P_burst_fit, k_scale, St_scale,
    U_scale, R_U, CoT_scale (at the simulated k, St), R_CoT, CoT_scale_pred (at the predicted k,
    St), R_CoT_pred, and the same predictions with the seed's printed coefficients (``*_seed``).
    Scalars: c1..c5 with ``*_stderr`` and ``*_seed``, fit diagnostics and the worst |R - 1|.
    """
    import xarray as xr

    in_fit, N, N_step = reference_mask(sweep, N, N_step)
    Li, A_star, DC, f = (_var(sweep, n) for n in ("Li", "A_star", "DC", "f"))
    k, St, U = _var(sweep, "k"), _var(sweep, "St"), _var(sweep, "U_mean")
    CT, CP, CoT = _var(sweep, "C_T"), _var(sweep, "C_P"), _var(sweep, "CoT")
    CTb = _var(sweep, "C_T_burst") if "C_T_burst" in sweep else CT / DC
    CPb = _var(sweep, "C_P_burst") if "C_P_burst" in sweep else CP / DC
    chord = _var(sweep, "chord") if "chord" in sweep.coords or "chord" in sweep else np.full_like(k, 0.07)
    m_star = _var(sweep, "m_star") if "m_star" in sweep.coords or "m_star" in sweep else np.full_like(k, 3.86)
    rho = _var(sweep, "rho") if "rho" in sweep.coords or "rho" in sweep else np.full_like(k, 1000.0)

    finite = np.isfinite(k) & np.isfinite(St) & (k > 0)
    use = in_fit & finite & np.isfinite(CTb) & np.isfinite(CPb)
    ft = fit_thrust(k[use], CTb[use])
    fp = fit_power(k[use], St[use], CPb[use])
    c1, c2 = ft["coef"]
    c3, c4, c5 = fp["coef"]

    with np.errstate(invalid="ignore", divide="ignore"):
        w = np.where(finite, wake_function(np.where(finite, k, 1.0)), np.nan)
        p1, p2, ks = phi1(k, St), phi2(k, St), k_star(k, St)

    def predictions(c1_, c2_, c3_, c4_, c5_):
        kp = np.array([predict_k(a, b, c, c1_, c2_) for a, b, c in zip(Li, DC, A_star)])
        Up = f * chord / kp
        Stp = A_star * kp
        with np.errstate(invalid="ignore", divide="ignore"):
            cot_sim = cot_scale(f, A_star, DC, k, St, c3_, c4_, c5_, chord, m_star, rho)
            cot_pred = cot_scale(f, A_star, DC, kp, Stp, c3_, c4_, c5_, chord, m_star, rho)
            return kp, Stp, Up, Up / U, cot_sim, cot_sim / CoT, cot_pred, cot_pred / CoT

    kp, Stp, Up, RU, cot_s, RC, cot_p, RCp = predictions(c1, c2, c3, c4, c5)
    s = SEED_COEFFICIENTS
    kp_s, Stp_s, Up_s, RU_s, cot_s_s, RC_s, cot_p_s, RCp_s = predictions(s["c1"], s["c2"], s["c3"],
                                                                         s["c4"], s["c5"])
    Up_g = np.array([predict_U(a, b, c, ff, GARRICK_C1, GARRICK_C2, ch)
                     for a, b, c, ff, ch in zip(Li, DC, A_star, f, chord)])

    def one(units, long_name, **extra):
        return {"units": units, "long_name": long_name, **extra}

    per_case = {
        "in_fit": (in_fit & use).astype(np.int8),
        "w_k": w, "phi1": p1, "phi2": p2, "k_star": ks,
        "C_T_burst": CTb, "C_P_burst": CPb,
        "C_T_burst_fit": c1 - c2 * w,
        "C_P_burst_fit": c3 + c4 * p1 + c5 * p2,
        "k_scale": kp, "St_scale": Stp, "U_scale": Up, "R_U": RU,
        "CoT_scale": cot_s, "R_CoT": RC, "CoT_scale_pred": cot_p, "R_CoT_pred": RCp,
        "U_scale_seed": Up_s, "R_U_seed": RU_s, "CoT_scale_seed": cot_s_s, "R_CoT_seed": RC_s,
        "U_scale_garrick": Up_g, "R_U_garrick": Up_g / U,
    }
    attrs = {
        "in_fit": one("1", "case entered the fits (converged, reference resolution)"),
        "w_k": one("1", "Garrick wake function w(k)", equation="Ct_cont"),
        "phi1": one("1", "large-amplitude separating shear layer term (St^2/k) k*/(k*+1)",
                    equation="CP_scale_int"),
        "phi2": one("1", "vortex proximity term St^2 k*", equation="CP_scale_int"),
        "k_star": one("1", "k* = k/(1+4 St^2)", equation="CP_scale"),
        "C_T_burst": one("1", "thrust coefficient over the burst C_T/DC", equation="CTscale"),
        "C_P_burst": one("1", "power coefficient over the burst C_P/DC", equation="CPscale"),
        "C_T_burst_fit": one("1", "fitted c1 - c2 w(k) at the simulated k", equation="Ct_scale_int"),
        "C_P_burst_fit": one("1", "fitted c3 + c4 phi1 + c5 phi2 at the simulated k, St",
                             equation="CP_scale_int"),
        "k_scale": one("1", "reduced frequency predicted by the scaling law (fitted c1, c2)"),
        "St_scale": one("1", "Strouhal number predicted by the scaling law (fitted c1, c2)"),
        "U_scale": one("m s-1", "mean speed predicted by the scaling law, fitted c1, c2, solved "
                       "self-consistently in k", equation="U_scale"),
        "R_U": one("1", "U_scale / U_sim"),
        "CoT_scale": one("J kg-1 m-1", "cost of transport from the scaling law with fitted c3..c5, "
                         "evaluated at the SIMULATED k and St", equation="CoT_scale"),
        "R_CoT": one("1", "CoT_scale / CoT_sim (at the simulated k, St)"),
        "CoT_scale_pred": one("J kg-1 m-1", "cost of transport from the scaling law with fitted "
                              "c3..c5, evaluated at the PREDICTED k_scale, St_scale (fully "
                              "predictive)", equation="CoT_scale"),
        "R_CoT_pred": one("1", "CoT_scale_pred / CoT_sim"),
        "U_scale_seed": one("m s-1", "U_scale with the seed's printed c1, c2", equation="U_scale"),
        "R_U_seed": one("1", "U_scale_seed / U_sim"),
        "CoT_scale_seed": one("J kg-1 m-1", "CoT_scale with the seed's printed c3..c5 at the "
                              "simulated k, St", equation="CoT_scale"),
        "R_CoT_seed": one("1", "CoT_scale_seed / CoT_sim"),
        "U_scale_garrick": one("m s-1", "U_scale with Garrick's c1 = 3 pi^3/32, c2 = pi^3/8"),
        "R_U_garrick": one("1", "U_scale_garrick / U_sim"),
    }
    coords = {name: sweep[name] for name in sweep.coords}
    data = {name: ("case", v, attrs[name]) for name, v in per_case.items()}

    fitted = {"c1": (c1, ft, 0), "c2": (c2, ft, 1), "c3": (c3, fp, 0), "c4": (c4, fp, 1),
              "c5": (c5, fp, 2)}
    eqs = {"c1": "Ct_scale_int", "c2": "Ct_scale_int", "c3": "CP_scale_int", "c4": "CP_scale_int",
           "c5": "CP_scale_int"}
    for name, (val, fit, i) in fitted.items():
        data[name] = ((), float(val), one("1", f"fitted coefficient {name}", equation=eqs[name]))
        data[f"{name}_stderr"] = ((), float(fit["stderr"][i]),
                                  one("1", f"standard error of {name} (least-squares covariance)"))
        data[f"{name}_seed"] = ((), SEED_COEFFICIENTS[name],
                                one("1", f"{name} as printed in the seed", note=SEED_NOTE))
    data["c1_garrick"] = ((), GARRICK_C1, one("1", "Garrick linear theory c1 = 3 pi^3/32"))
    data["c2_garrick"] = ((), GARRICK_C2, one("1", "Garrick linear theory c2 = pi^3/8"))
    data["cov_thrust"] = (("coef_T", "coef_T_"), ft["cov"], one("1", "covariance of (c1, c2)"))
    data["cov_power"] = (("coef_P", "coef_P_"), fp["cov"], one("1", "covariance of (c3, c4, c5)"))
    # the two axes of each covariance matrix carry the same coefficient names
    for dim, names, law in (("coef_T", ["c1", "c2"], "thrust"), ("coef_P", ["c3", "c4", "c5"], "power")):
        for suffix, axis in (("", "row"), ("_", "column")):
            coords[dim + suffix] = (dim + suffix, np.array(names, dtype=object),
                                    one("1", f"{law}-law coefficient name (covariance {axis})"))
    for label, fit in (("thrust", ft), ("power", fp)):
        data[f"{label}_fit_rms"] = ((), float(fit["rms"]), one("1", f"rms residual of the {label} fit"))
        data[f"{label}_fit_r2"] = ((), float(fit["r2"]), one("1", f"R^2 of the {label} fit"))
    data["n_fit"] = ((), int(np.sum(use)), one("1", "number of cases in the fits"))

    ids = np.asarray(sweep["case"].values)
    for name, R in (("R_U", RU), ("R_CoT", RC), ("R_CoT_pred", RCp), ("R_U_seed", RU_s),
                    ("R_CoT_seed", RC_s)):
        dev = np.where(use & np.isfinite(R), np.abs(R - 1.0), np.nan)
        if np.any(np.isfinite(dev)):
            j = int(np.nanargmax(dev))
            worst, wcase = float(dev[j]), str(ids[j])
        else:
            worst, wcase = np.nan, ""
        data[f"max_abs_{name}_minus_1"] = ((), worst, one("1", f"max |{name} - 1| over the fitted "
                                                          "cases", case=wcase))
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update({
        "Conventions": "CF-1.8",
        "title": "Scaling-law fits of the intermittent-swimming sweep (Akoz & Moored 2018)",
        "references": "Akoz, E. & Moored, K. W. 2018, J. Fluid Mech. 834, 149-172; "
                      "Moored & Quinn 2019 (AIAA J.); Garrick 1936",
        "fit_selection": f"status_code == 0 and N == {N} and N_step == {N_step}",
        "reference_N": N, "reference_N_step": N_step,
        "U_scale_method": "k^2 (c1 - c2 w(k)) = Li/(2 DC A*^2) solved with scipy brentq; U = f c/k",
        "CoT_scale_evaluation": "CoT_scale / R_CoT: at the simulated k and St; CoT_scale_pred / "
                                "R_CoT_pred: at the predicted k_scale, St_scale = A* k_scale",
        "seed_max_abs_R_U_minus_1": 0.03, "seed_max_abs_R_CoT_minus_1": 0.18,
        "seed_note": SEED_NOTE,
    })
    return ds
