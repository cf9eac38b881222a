"""The time loop. Each step reads like the method (seed "Numerical Methods"):

kinematics -> place the body -> sources -> trailing-edge panel -> wake potential -> solve with
the Kutta condition -> surface velocity, d mu/dt, pressure, loads -> (swimmer update, caller) ->
roll up the wake and shed the trailing-edge panel.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .bem import BodyPose, BodySystem, solve_doublets, surface_velocity, trailing_edge_wake_panel
from .forces import Loads, bdf2_time_derivative, body_pressure, pressure_loads
from .geometry import Section
from .kernels import blob_velocity, body_induced_velocity
from .params import Numerics
from .wake import DirectWakeInfluence, WakeState, push_out_of_body

# Source panels closer than this many panel lengths use the exact formula in the rollup.
_SOURCE_NEAR_FACTOR = 4.0


def make_wake_influence(numerics: Numerics, chord: float):
    """The wake evaluator: direct summation, or the fast treecode (panelsim.fastwake)."""
    delta = numerics.delta * chord
    if numerics.wake_method == "direct":
        return DirectWakeInfluence(delta)
    from .fastwake import FastWake

    return FastWake(delta, theta=numerics.tree_theta, order=numerics.tree_order,
                    near_cutoff=numerics.tree_near_cutoff, body_cutoff=numerics.tree_body_cutoff)


@dataclass
class StepOutput:
    loads: Loads
    mu: np.ndarray        # (N,) body doublets
    mu_te: float          # TE wake-panel strength (= bound circulation, CCW positive)
    pose: BodyPose
    sigma: np.ndarray
    tip_x: float
    tip_z: float
    pressure: np.ndarray  # (N,) Pa


class Simulation:
    """A body in an unbounded fluid with its free wake; advanced one step at a time.

    The state is the wake, the last two doublet solutions (for d mu/dt) and the last step's
    output (for the rollup). Translation is toward -x with speed U (set by the caller each step).
    """

    def __init__(self, section: Section, numerics: Numerics, rho: float, dt: float):
        self.body = BodySystem.assemble(section)
        self.numerics = numerics
        self.rho = rho
        self.dt = dt
        self.chord = section.chord
        self.delta = numerics.delta * section.chord
        self.wake = WakeState()
        self.influence = make_wake_influence(numerics, section.chord)
        if numerics.wake_method == "direct":
            self._body_velocity = body_induced_velocity
        else:  # multipole of the body for far wake targets (fastwake.py)
            from .fastwake import body_induced_velocity_fast

            self._body_velocity = body_induced_velocity_fast
        self.mu_history = []       # up to two previous body solutions
        self.last: StepOutput | None = None
        self.pushed_out = 0        # wake nodes moved out of the body (diagnostic)

    def solve(self, x_le, theta, theta_dot, U) -> StepOutput:
        """Solve the flow at one instant: body at x_le with pitch theta, moving at -U along x."""
        body, dt = self.body, self.dt
        pose = BodyPose.place(body, x_le, 0.0, theta, theta_dot, -U)
        if self.numerics.rollup and self.wake.n:
            self.pushed_out += push_out_of_body(self.wake, pose.x, pose.z, self.wake.n_frozen)
        sigma = pose.source_strengths()
        tip_x, tip_z = trailing_edge_wake_panel(pose, self.numerics.te_panel_factor * abs(U) * dt)
        self.influence.update(self.wake)
        phi_wake = self.influence.potential(pose.cx, pose.cz)
        phi_wake += self.wake.last_panel_potential(pose.cx, pose.cz, tip_x, tip_z)
        mu, mu_te = solve_doublets(body, pose, sigma, phi_wake, tip_x, tip_z)
        ubx, ubz = surface_velocity(body, pose, mu, sigma)
        h = self.mu_history
        dmu_dt = bdf2_time_derivative(mu, h[-1] if h else None, h[-2] if len(h) > 1 else None,
                                      dt, len(h))
        p = body_pressure(self.rho, dmu_dt, pose.vx, pose.vz, ubx, ubz)
        loads = pressure_loads(p, body.section.length, pose.nx, pose.nz, pose.vpx, pose.vpz)
        self.mu_history = (h + [mu])[-2:]
        self.last = StepOutput(loads=loads, mu=mu, mu_te=mu_te, pose=pose, sigma=sigma,
                               tip_x=tip_x, tip_z=tip_z, pressure=p)
        return self.last

    def induced_velocity(self, tx, tz, ordered=False):
        """Velocity (u, w) at targets induced by body, TE panel and wake at the last solve.

        ``ordered=True`` tells the fast evaluator the targets follow the wake chain (faster)."""
        s = self.last
        u = np.zeros(tx.shape[0])
        w = np.zeros(tx.shape[0])
        self._body_velocity(tx, tz, s.pose.x, s.pose.z, s.sigma, s.mu, s.mu_te, self.delta,
                            _SOURCE_NEAR_FACTOR, u, w)
        tip_gamma = np.array([self.wake.tip_circulation(s.mu_te)])
        blob_velocity(tx, tz, np.array([s.tip_x]), np.array([s.tip_z]), tip_gamma, 1, self.delta,
                      u, w)
        self.influence.velocity(tx, tz, u, w, ordered=ordered)
        return u, w

    def advance_wake(self):
        """Roll up the free wake over dt (forward Euler) and shed the TE panel (Kelvin)."""
        s, wake, dt = self.last, self.wake, self.dt
        tip_x, tip_z = s.tip_x, s.tip_z
        if self.numerics.rollup:
            a = wake.n_frozen
            tx = np.concatenate([wake.x[a:wake.n], [tip_x]])
            tz = np.concatenate([wake.z[a:wake.n], [tip_z]])
            u, w = self.induced_velocity(tx, tz, ordered=True)
            wake.x[a:wake.n] += u[:-1] * dt
            wake.z[a:wake.n] += w[:-1] * dt
            tip_x += u[-1] * dt
            tip_z += w[-1] * dt
        wake.shed(tip_x, tip_z, s.mu_te)
        if self.numerics.wake_method != "direct":
            wake.freeze_far_wake(s.pose.te_x, s.pose.te_z,
                                 self.numerics.freeze_distance * self.chord)
