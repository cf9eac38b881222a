"""The forward swimming equation of the seed's virtual body: m dU/dt = T - D(U), with the drag
law D = ½ ρ C_D S_w U² (seed eq:draglaw), coupled loosely to the flow (Borazjani et al. 2009, as
in the seed's "Numerical Methods"): the flow's thrust at step n advances the speed to step n+1.

U^{n+1} = U^n + (T^n - D(U^n)) dt / m  (forward Euler);
x^{n+1} = x^n - (U^{n+1} + U^n) dt / 2  (trapezoid; the body swims toward -x).
"""
from __future__ import annotations

import math

#: a speed above this many times max(starting speed, f c) is a diverged run
SPEED_LIMIT_FACTOR = 100.0


def drag_law(rho, C_D, S_w, U):
    """Seed eq:draglaw, D = ½ ρ C_D S_w U|U| (N/m): the virtual body's drag, always opposing U."""
    return 0.5 * rho * C_D * S_w * U * abs(U)


def forward_step(U, x_le, thrust, drag, mass, dt):
    """One step of the forward swimming equation: (U^{n+1}, x^{n+1}) from the step's forces."""
    U_next = U + (thrust - drag) / mass * dt
    return U_next, x_le - 0.5 * (U_next + U) * dt


def forward_step_failure(U_next, thrust, u0, f, chord):
    """Why the step diverged (a short phrase), or None: a non-finite speed or thrust, a speed
    that reversed, or one beyond SPEED_LIMIT_FACTOR max(u0, f c)."""
    if not (math.isfinite(U_next) and math.isfinite(thrust)):
        return "non-finite speed or thrust"
    if U_next <= 0.0 or U_next > SPEED_LIMIT_FACTOR * max(u0, f * chord):
        return f"swimming speed diverged: U={U_next:.4g} m/s"
    return None
