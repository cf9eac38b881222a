"""What a run records of a body with dynamics of its own (docs/method.md §5): the spring's and
dampers' loads, the powers, the coupling iterations per step, and the first harmonics of the
realised motion over the last cycle.

Powers per unit span (W/m), over a periodic cycle actuator = fluid + damper (the inertia terms
I θ̈ θ̇ and m z̈ ż and the spring energies average to zero):

* fluid: the existing ``power``, on the realised motion;
* damper: D (θ̇ − θ̇_b)² + D_h ż² ≥ 0;
* actuator: the drive through the spring's base, M_s θ̇_b with M_s = K (θ_b − θ) + D (θ̇_b − θ̇)
  the spring's moment on the body (a rigid pitch: −M θ̇), plus a prescribed heave's −L ḣ.
"""
from __future__ import annotations

import math

import numpy as np

from .recording import cycle_means

#: per-step records of a body with dynamics (io.VARIABLES says what each is)
DYNAMICS_SERIES = ("theta_base", "spring_deflection", "spring_moment", "damper_moment",
                   "heave_spring_force", "heave_damper_force", "coupling_iterations",
                   "power_damper", "power_actuator")


def step_records(body, motion, out):
    """The DYNAMICS_SERIES values of one step (``motion``: the step's RealisedMotion)."""
    th, thd = motion.theta, motion.theta_dot
    thb, thbd = motion.theta_base, motion.theta_base_dot
    if body.pitch is not None:
        spring = -body.pitch.stiffness * (th - thb)
        damper = -body.pitch.damping * (thd - thbd)
        actuator = (spring + damper) * thbd
        p_damp = body.pitch.damping * (thd - thbd) ** 2
    else:
        spring = damper = 0.0
        actuator = -out.moment * thd
        p_damp = 0.0
    if body.heave is not None:
        heave_spring = -body.heave.stiffness * motion.h
        heave_damper = -body.heave.damping * motion.h_dot
        p_damp += body.heave.damping * motion.h_dot ** 2
    else:
        heave_spring = heave_damper = 0.0
        actuator += -out.loads.fz * motion.h_dot
    return {"theta_base": thb, "spring_deflection": th - thb, "spring_moment": spring,
            "damper_moment": damper, "heave_spring_force": heave_spring,
            "heave_damper_force": heave_damper,
            "coupling_iterations": float(body.stats.iterations[-1]),
            "power_damper": p_damp, "power_actuator": actuator}


def first_harmonic(t, y, t0, t1):
    """Complex amplitude Y of the first harmonic of y over [t0, t1] (period T = t1 − t0):
    y ≈ mean + Im(Y e^{iωt'}), t' = t − t0, so |Y| is the amplitude and arg Y the phase of a
    sine starting at t0 (trapezoid sums of the records)."""
    inside = (t >= t0 - 1e-9 * (t1 - t0)) & (t <= t1 + 1e-9 * (t1 - t0))
    tt, yy = t[inside] - t0, y[inside]
    w = 2.0 * math.pi / (t1 - t0)
    # y = a sin + b cos: a = (2/T) ∫ y sin, b = (2/T) ∫ y cos; Im((a + i b) e^{iωt}) = a sin + b cos
    a = 2.0 / (t1 - t0) * _trapezoid(yy * np.sin(w * tt), tt)
    b = 2.0 / (t1 - t0) * _trapezoid(yy * np.cos(w * tt), tt)
    return complex(a, b)


def _trapezoid(y, t):
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(t)))


def realised_a_star(rec, t0, t1, chord, pivot):
    """Peak-to-peak trailing-edge excursion of the realised motion over [t0, t1] / chord:
    z_TE = h − (1 − pivot) c sin θ (panelsim.motion.gaits conventions). Each extreme is the
    vertex of the parabola through the three samples around it, so a stiff spring's A* is
    the gait's to ~1e-5 at 40 steps a cycle (the raw samples miss the peak by 3e-3)."""
    t = rec["time"]
    i0 = max(int(np.searchsorted(t, t0 - 1e-9 * t1)) - 1, 0)
    i1 = int(np.searchsorted(t, t1 * (1 + 1e-9))) + 1
    z_te = rec["h"][i0:i1] - (1.0 - pivot) * chord * np.sin(rec["theta"][i0:i1])
    return (_extreme(z_te, 1.0) - _extreme(z_te, -1.0)) / chord


def _extreme(y, sign):
    """sign * max(sign * y), refined by a parabola through the extreme sample and its neighbours."""
    i = int(np.argmax(sign * y))
    if 0 < i < len(y) - 1:
        a, b, c = sign * y[i - 1], sign * y[i], sign * y[i + 1]
        curvature = a - 2.0 * b + c
        if curvature < 0.0:
            return sign * (b - (a - c) ** 2 / (8.0 * curvature))
    return float(y[i])


def dynamics_scalars(body, rec, t0, t1, case, U_ref):
    """Scalars of a run with dynamics over its last cycle [t0, t1]: iterations, first
    harmonics (amplitude and phase of θ and of the heave relative to the drive θ_b), mean
    powers, and the nondimensional structural numbers (U_ref: the speed they are made with).
    The drive is the spring's base, or, when it stands still, the prescribed heave."""
    t = rec["time"]
    drive = first_harmonic(t, rec["theta_base"], t0, t1)
    theta = first_harmonic(t, rec["theta"], t0, t1)
    heave = first_harmonic(t, rec["h"], t0, t1)
    if abs(drive) < 1e-12 and body.heave is None:
        drive = heave        # a spring whose base stands still: the prescribed heave drives it

    def phase(x):
        return math.degrees(np.angle(x / drive)) if abs(drive) > 0 else math.nan

    means = cycle_means(rec, t0, t1, ("power_damper", "power_actuator"))
    rho, c = case.rho, case.chord
    out = {"coupling_iterations_mean": body.stats.mean,
           "coupling_iterations_max": body.stats.max,
           "theta_amplitude": abs(theta), "theta_phase_deg": phase(theta),
           "heave_amplitude": abs(heave), "heave_phase_deg": phase(heave),
           "power_damper_mean": means["power_damper"],
           "power_actuator_mean": means["power_actuator"], "U_dynamics": U_ref}
    if body.pitch is not None:
        out.update(K_star=body.pitch.stiffness / (rho * U_ref ** 2 * c ** 2),
                   I_star=body.pitch.inertia / (rho * c ** 4),
                   D_star=body.pitch.damping / (rho * U_ref * c ** 3))
    if body.heave is not None:
        out.update(heave_mass_star=body.heave.inertia / (rho * c ** 2),
                   heave_stiffness_star=body.heave.stiffness / (rho * U_ref ** 2),
                   heave_damping_star=body.heave.damping / (rho * U_ref * c))
    return out
