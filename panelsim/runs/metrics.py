"""Cycle averages and the seed's performance metrics (seed "Output Parameters")."""
from __future__ import annotations

import numpy as np


def cumulative_trapezoid(t, y):
    """Running trapezoid integral of y(t), same length as t (0 at t[0])."""
    out = np.zeros_like(y, dtype=float)
    if len(t) > 1:
        out[1:] = np.cumsum(0.5 * (y[1:] + y[:-1]) * np.diff(t))
    return out


def window_mean(t, y, t0, t1):
    """Mean of the piecewise-linear y(t) over [t0, t1] (fractional end steps interpolated), so that
    cycles that are not a whole number of steps (e.g. DC = 0.7) are averaged exactly."""
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    inner = (t > t0) & (t < t1)
    tt = np.concatenate([[t0], t[inner], [t1]])
    yy = np.concatenate([[np.interp(t0, t, y)], y[inner], [np.interp(t1, t, y)]])
    return float(np.trapezoid(yy, tt) / (t1 - t0))


def coefficients(rho, S_p, f, A, U_mean, thrust_mean, power_mean, thrust_speed_mean, mass):
    """Seed eqs. coeffs and eff_cot from cycle means.

    C_T = T/(rho S_p f^2 A^2), C_P = P/(rho S_p f^2 A^2 U), eta = mean(T U)/P, CoT = P/(m U),
    St = f A / U, k = f c / U is left to the caller (needs c).
    """
    q = rho * S_p * f * f * A * A
    return {
        "C_T": thrust_mean / q,
        "C_P": power_mean / (q * U_mean),
        "eta": thrust_speed_mean / power_mean if power_mean != 0 else np.nan,
        "CoT": power_mean / (mass * U_mean) if mass else np.nan,
        "St": f * A / U_mean,
    }
