"""Friction drag, opt-in (issue 23 §1, "Friction drag"): the skin friction of the body's boundary
layer added to the force and the power of a run (``viscous_drag=True``; off by default, and then
nothing here is called and every number is the inviscid one, bit for bit).

At every time step, after the flow solve, the boundary layer is marched on the tangential velocity
of the fluid relative to the wall, u_t = (u_b - V_body) . t (u_b the solve's surface velocity,
:func:`panelsim.flow.boundary_layer.relative_tangential_velocity`), from the stagnation point
along each side: Thwaites (laminar), Michel's transition (a laminar separation upstream of it is a
short bubble: transition there), Head (turbulent), to the trailing edge or to separation
(:func:`panelsim.flow.boundary_layer.body_boundary_layer`). Beyond separation the wall shear is 0.

**Quasi-steady**, as in the lab's BEM-2D-Matlab: the boundary layer at each instant is the steady
one of that instant's edge velocity. Left out: the boundary layer's history (the unsteady terms
d(u_e theta)/dt of the momentum integral, which matter when the reduced frequency based on the
boundary-layer development time, f L / u_e, is not small; the motion of the stagnation point and
of transition and separation lags the flow); the displacement thickness's effect on the outer flow
(no viscous-inviscid coupling: the pressure, the circulation and the wake are the inviscid
ones); separated-flow pressure drag and leading-edge separation (issue 23 §2).

**Force.** The wall shear on panel j acts along its tangent, F_j = tau_j L_j t_j (tau signed
along the node order), summed to (fx, fz) and added to the pressure force: thrust = -(pressure fx
+ friction fx), lift = pressure fz + friction fz. ``friction_drag`` = friction fx (N/m): the
body swims (or is towed) toward -x, so it is positive when it opposes the motion. The moment stays
the pressure's (the shear's arm about the pivot is the local half-thickness, <= 5 % c).

**Power.** Yes, the shear's power on the moving surface enters the power, defined as the
pressure's (seed "Forces"): P_friction = -sum F_j . v_j with v_j the heave + pitch velocity of
panel j relative to the translating frame. The translation's share, friction fx U, is the drag's
work, already paid through the thrust balance (as the pressure's is). For the seed's pitch about
the LE, v_j is nearly normal to the surface, so P_friction is small (it is recorded as
``power_friction``; with it P = P_h + P_theta + P_friction).

**A swimmer (the combination rule).** The seed's drag law D = 1/2 rho C_D S_w U^2 (Li = C_D S_wp)
stands for the virtual body's drag; the panel body is the propulsor, whose drag the inviscid model
leaves out. With ``viscous_drag`` the law still acts on the virtual body, unchanged, and the
propulsor's friction is added, F_x,net = T_pressure - D_friction - D(U): the two are different
surfaces. Caveat: where S_w is meant to include the propulsor's own wetted area (2 c per span,
2/S_wp = 25 % of S_w at S_wp = 8), the propulsor's share is counted twice, once at the fitted C_D
and once by the boundary layer; lower Li by that share to avoid it. Off (the default) is the
seed's model.

So far for a body moving with its gait only (no torsion spring or free heave: the shear's moment
and lateral force are not in the strongly coupled step) and for a lone body (not in a school).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import BoundaryLayerError
from ..flow.boundary_layer import body_boundary_layer, relative_tangential_velocity

#: per-step records of a run with friction drag (io.VARIABLES says what each is)
FRICTION_SERIES = ("friction_drag", "power_friction", "transition_upper", "separation_upper",
                   "transition_lower", "separation_lower")


@dataclass(frozen=True)
class StepFriction:
    """The skin friction at one step: force (fx, fz, N/m, inertial), its power into the fluid
    (W/m), the per-step records (FRICTION_SERIES) and the per-panel local c_f and tau (Pa,
    signed along the panel tangent)."""

    fx: float
    fz: float
    power: float
    records: dict
    cf: np.ndarray
    tau: np.ndarray


def _xc(value):
    return np.nan if value is None else float(value)


def step_friction(out, length, nu, rho, when="") -> StepFriction:
    """March the quasi-steady boundary layer of one step's solution ``out`` (a StepOutput with
    its surface velocity) and integrate the wall shear (see the module docstring).

    ``length``: (N,) panel lengths; ``when``: the step, for the message. Raises
    BoundaryLayerError (CLI exit 3, one line) when it cannot be marched, e.g. no stagnation
    point: at large heave or pitch rates the relative flow can pass the whole surface one way."""
    pose = out.pose
    ut = relative_tangential_velocity(pose, out.ubx, out.ubz)
    try:
        bl = body_boundary_layer(pose.x, pose.z, ut, nu, rho=rho)
    except BoundaryLayerError as exc:
        raise BoundaryLayerError(f"{exc} {when}".strip()) from None
    fjx, fjz = bl.tau * length * pose.tx, bl.tau * length * pose.tz
    power = float(-(fjx * pose.vpx + fjz * pose.vpz).sum())
    records = {"friction_drag": bl.fx, "power_friction": power,
               "transition_upper": _xc(bl.upper.transition_xc),
               "separation_upper": _xc(bl.upper.separation_xc),
               "transition_lower": _xc(bl.lower.transition_xc),
               "separation_lower": _xc(bl.lower.separation_xc)}
    return StepFriction(fx=bl.fx, fz=bl.fz, power=power, records=records, cf=bl.cf, tau=bl.tau)


def friction_coefficient(friction_drag_mean, rho, U, chord):
    """C_f = mean friction drag / (rho U^2 c / 2) (U: the towing speed or a swimmer's mean)."""
    return friction_drag_mean / (0.5 * rho * U * U * chord)
