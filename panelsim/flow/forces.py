"""Unsteady Bernoulli pressure, pressure force, power into the fluid, the drag law."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def bdf2_time_derivative(mu_now, mu_prev, mu_prev2, dt, n_history):
    """d mu/dt following the body point: second-order backward difference (first order on the
    second step, zero on the first, where no history exists)."""
    if n_history >= 2:
        return (3.0 * mu_now - 4.0 * mu_prev + mu_prev2) / (2.0 * dt)
    if n_history == 1:
        return (mu_now - mu_prev) / dt
    return np.zeros_like(mu_now)


def body_pressure(rho, dmu_dt, vx, vz, ubx, ubz):
    """Seed eq. BernBody: P_b = rho dmu/dt + rho (u_rel + U) . u_b - rho |u_b|^2 / 2, Pa."""
    return rho * (dmu_dt + vx * ubx + vz * ubz - 0.5 * (ubx * ubx + ubz * ubz))


@dataclass(frozen=True)
class Loads:
    """Loads at one instant, per unit span."""

    fx: float      # pressure force, N/m (inertial x)
    fz: float      # pressure force, N/m (inertial z): the lift
    power: float   # power into the fluid P = -sum F_j . v_j, W/m


def pressure_loads(pressure, length, nx, nz, vpx, vpz):
    """Seed eq. Forces (pressure part): F = -sum p_j n_j L_j; power P = -sum F_j . v_j with v_j
    the pitching velocity of panel j (relative to the translating frame)."""
    pl = pressure * length
    fjx, fjz = -pl * nx, -pl * nz
    return Loads(fx=float(fjx.sum()), fz=float(fjz.sum()),
                 power=float(-(fjx * vpx + fjz * vpz).sum()))
