"""The body's passive degrees of freedom and their strong coupling to the flow (issue 22).

Per unit span, SI, z up, pitch nose-up positive about the pivot; the centre of mass sits at the
pivot, so heave and pitch have no inertial coupling (they couple only through the fluid):

* torsional spring at the pivot, its base driven by the pitch gait theta_b(t):
  I θ̈ + D (θ̇ − θ̇_b) + K (θ − θ_b) = M_fluid;
* free heave of the pivot: m z̈ + D_h ż + K_h z = L_fluid.

Time integration: Newmark's average-acceleration rule (β = 1/4, γ = 1/2; Newmark 1959),
unconditionally stable and second order, with the step's accelerations as the unknowns:

    q_n = q_{n-1} + dt q̇_{n-1} + dt² ((1/2 − β) q̈_{n-1} + β q̈_n),
    q̇_n = q̇_{n-1} + dt ((1 − γ) q̈_{n-1} + γ q̈_n).

Coupling: at every step the accelerations a = (θ̈_n, z̈_n) solve R(a) = 0,

    R_θ(a) = I θ̈ + D (θ̇ − θ̇_b) + K (θ − θ_b) − M_fluid(θ, θ̇, z, ż),
    R_z(a) = m z̈ + D_h ż + K_h z − L_fluid(θ, θ̇, z, ż),

each evaluation of M_fluid and L_fluid being one flow solve at the body's trial state (the
factored body matrix, the step's wake). The root is found by Broyden's ("good") method
(Broyden 1965), started from the Jacobian of the structure plus the thin plate's added inertia
(Theodorsen: pitch πρb⁴(1/8 + a²) about the pivot, heave πρb², b = c/2), so that a massless
spring or a light heave, lighter than the fluid it moves, converges in a few iterations where a
loosely coupled step diverges.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import SolverDivergenceError
from ..theory.typical_section import added_heave_mass, added_pitch_inertia

NEWMARK_BETA = 0.25
NEWMARK_GAMMA = 0.5


@dataclass(frozen=True)
class Oscillator:
    """One passive degree of freedom: inertia (I or m), damping, stiffness (SI per metre span)."""

    inertia: float
    damping: float
    stiffness: float
    added_inertia: float     # the fluid's, for the first Jacobian only (not in the equation)


@dataclass
class DofState:
    """Position, rate and acceleration of one degree of freedom."""

    q: float = 0.0
    v: float = 0.0
    a: float = 0.0

    def newmark(self, a_next, dt):
        """The state at the end of the step if its acceleration is ``a_next`` (Newmark)."""
        q = self.q + dt * self.v + dt * dt * ((0.5 - NEWMARK_BETA) * self.a + NEWMARK_BETA * a_next)
        v = self.v + dt * ((1.0 - NEWMARK_GAMMA) * self.a + NEWMARK_GAMMA * a_next)
        return DofState(q, v, a_next)


def residual(osc: Oscillator, state: DofState, base_q, base_v, load):
    """Equation of motion's residual I a + D (v − v_b) + K (q − q_b) − load (N or N m per m)."""
    return (osc.inertia * state.a + osc.damping * (state.v - base_v)
            + osc.stiffness * (state.q - base_q) - load)


def jacobian_estimate(osc: Oscillator, dt):
    """dR/da of the structure under Newmark plus the fluid's added inertia (Broyden's start)."""
    return (osc.inertia + osc.added_inertia + NEWMARK_GAMMA * dt * osc.damping
            + NEWMARK_BETA * dt * dt * osc.stiffness)


@dataclass
class CouplingStats:
    """Iterations per step of the strong coupling."""

    iterations: list = field(default_factory=list)

    @property
    def mean(self):
        return float(np.mean(self.iterations)) if self.iterations else 0.0

    @property
    def max(self):
        return int(max(self.iterations)) if self.iterations else 0


def solve_coupled_step(evaluate, a0, J0, tolerance, max_iterations, scale):
    """Broyden's method on R(a) = 0 for the step's accelerations.

    evaluate(a) -> (R, payload): the residuals (array, SI) of the trial accelerations ``a`` and
    whatever the caller keeps of that trial (the flow solution). J0: the first Jacobian (array
    (n, n)). Converged when every |R_i| <= tolerance * scale_i (scale: the size of each
    equation's terms, so the test is relative). Returns (a, payload, iterations), the payload
    of the converged trial; raises SolverDivergenceError when it does not converge.
    """
    a = np.array(a0, dtype=float)
    J = np.array(J0, dtype=float)
    R, payload = evaluate(a)
    n_eval = 1
    while not np.all(np.abs(R) <= tolerance * scale):
        if n_eval >= max_iterations or not np.all(np.isfinite(R)):
            raise SolverDivergenceError(
                f"strong coupling did not converge in {n_eval} iterations (residual "
                f"{np.max(np.abs(R) / scale):.3g} of the equations' scale)")
        step = -np.linalg.solve(J, R)
        a_new = a + step
        R_new, payload = evaluate(a_new)
        n_eval += 1
        dR = R_new - R
        # Broyden's rank-one update: J += (dR - J s) s^T / (s^T s)
        J += np.outer(dR - J @ step, step) / float(step @ step)
        a, R = a_new, R_new
    return a, payload, n_eval


def _prescribed(q, v, a):
    return DofState(float(q), float(v), float(a))


@dataclass(frozen=True)
class RealisedMotion:
    """The body's motion at one step as the flow saw it (the Motion fields) and its drive."""

    h: float
    h_dot: float
    h_ddot: float
    theta: float
    theta_dot: float
    theta_ddot: float
    theta_base: float
    theta_base_dot: float


class PassiveBody:
    """A body whose pitch (torsional spring at the pivot) and/or heave (free, on a spring) are
    its own, advanced together with the flow in one strongly coupled step.

    pitch, heave : :class:`Oscillator` or None (None: that motion is the gait's, prescribed).
    The gait's pitch drives the spring's base; with a free heave the gait's heave must be zero.
    """

    def __init__(self, pitch: Oscillator | None, heave: Oscillator | None, dt, *, rho, chord,
                 speed_scale, tolerance=1e-10, max_iterations=50, z0=0.0):
        self.pitch, self.heave, self.dt = pitch, heave, dt
        self.tolerance, self.max_iterations = tolerance, max_iterations
        # the equations' scales: moment rho U^2 c^2, force rho U^2 c (U: the larger of the
        # speed and f c), so the convergence test is relative to the fluid's loads
        q = rho * speed_scale ** 2
        self.scale = np.array([q * chord * chord] * (pitch is not None) + [q * chord] * (heave is not None))
        self.theta = DofState()
        self.z = DofState(q=z0)
        self.stats = CouplingStats()
        self._started = False
        self._a_prev = None

    def _motion(self, theta: DofState, z: DofState, base):
        return RealisedMotion(z.q, z.v, z.a, theta.q, theta.v, theta.a, float(base.theta),
                              float(base.theta_dot))

    def _trial_states(self, a, base):
        i = 0
        if self.pitch is not None:
            theta = self.theta.newmark(a[i], self.dt)
            i += 1
        else:
            theta = _prescribed(base.theta, base.theta_dot, base.theta_ddot)
        if self.heave is not None:
            z = self.z.newmark(a[i], self.dt)
        else:
            z = _prescribed(base.h, base.h_dot, base.h_ddot)
        return theta, z

    def step(self, solve, base):
        """One coupled step. solve(motion, commit, push_out) -> StepOutput solves the flow for a
        trial :class:`RealisedMotion` (always called with commit=False: the caller keeps the
        returned solution, e.g. Simulation.accept); base: the gait's Motion at this step (the
        spring's base, the prescribed parts). Returns (StepOutput, RealisedMotion) of the
        converged state."""
        if not self._started:
            # the first step starts on the drive: theta = theta_b, and the heave at z0, at rest
            self._started = True
            self.theta = _prescribed(base.theta, base.theta_dot, base.theta_ddot)
            self.z = DofState(self.z.q, 0.0, 0.0)
            theta = self.theta
            z = self.z if self.heave is not None else _prescribed(base.h, base.h_dot, base.h_ddot)
            motion = self._motion(theta, z, base)
            self.stats.iterations.append(1)
            return solve(motion, False, True), motion
        first = [True]

        def evaluate(a):
            theta, z = self._trial_states(a, base)
            motion = self._motion(theta, z, base)
            out = solve(motion, False, first[0])
            first[0] = False
            R = []
            if self.pitch is not None:
                R.append(residual(self.pitch, theta, float(base.theta), float(base.theta_dot),
                                  out.moment))
            if self.heave is not None:
                R.append(residual(self.heave, z, 0.0, 0.0, out.loads.fz))
            return np.array(R), (out, motion, theta, z)

        J0 = np.diag([jacobian_estimate(o, self.dt) for o in (self.pitch, self.heave)
                      if o is not None])
        a, (out, motion, theta, z), n = solve_coupled_step(
            evaluate, self._initial_guess(), J0, self.tolerance, self.max_iterations, self.scale)
        self.theta, self.z = theta, z
        self.stats.iterations.append(n)
        return out, motion

    def _initial_guess(self):
        """The last step's accelerations (a smooth motion changes little over dt)."""
        a = []
        if self.pitch is not None:
            a.append(self.theta.a)
        if self.heave is not None:
            a.append(self.z.a)
        return np.array(a)


def dynamics_on(case):
    """True if the case has a body dynamics of its own (a torsional spring or a free heave)."""
    return case.torsion_stiffness is not None or case.free_heave


def passive_body(case, dt, pivot, body_mass=None):
    """The :class:`PassiveBody` of a case's dynamics fields, or None when they are all off.
    body_mass: a swimmer's mass, the default heave mass (kg/m)."""
    if not dynamics_on(case):
        return None
    rho, c = case.rho, case.chord
    pitch = heave = None
    if case.torsion_stiffness is not None:
        pitch = Oscillator(case.pitch_inertia, case.torsion_damping, case.torsion_stiffness,
                           added_pitch_inertia(pivot) * rho * c ** 4)
    if case.free_heave:
        m = body_mass if case.heave_mass is None else case.heave_mass
        heave = Oscillator(m, case.heave_damping, case.heave_stiffness,
                           added_heave_mass() * rho * c ** 2)
    speed = max(getattr(case, "U", 0.0), case.f * c)
    return PassiveBody(pitch, heave, dt, rho=rho, chord=c, speed_scale=speed,
                       tolerance=case.coupling_tolerance)


def coupled_step(sim, body: PassiveBody, x_le, U, base, pivot):
    """One strongly coupled step of a lone body (a flow.simulation.Simulation ``sim``): the
    converged StepOutput, kept by the simulation, and the realised motion."""
    def solve(motion, commit, push_out):
        return sim.solve(x_le, motion.theta, motion.theta_dot, U, motion.h, motion.h_dot, pivot,
                         commit=commit, push_out=push_out)

    out, motion = body.step(solve, base)
    sim.accept(out)
    return out, motion
