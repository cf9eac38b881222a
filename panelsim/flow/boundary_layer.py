"""The boundary layer: Thwaites (laminar), Michel (transition), Head (turbulent), on a body.

Integral boundary-layer methods, quasi-steady: the boundary layer at an instant is the steady
boundary layer of that instant's edge velocity u_e(s) (as in the lab's BEM-2D-Matlab). History in
the boundary layer (the d/dt terms of the unsteady momentum integral, the motion of the stagnation
point) and its displacement effect on the outer flow (no viscous-inviscid coupling) are left out.

Laminar: Thwaites (1949), theta^2 = 0.45 nu u_e^-6 int_0^s u_e^5 ds, lambda = theta^2 u_e'/nu,
with Cebeci & Bradshaw's (1977, Momentum Transfer in Boundary Layers; also Moran 1984, An
Introduction to Theoretical and Computational Aerodynamics) fits to Thwaites' table for
l(lambda) = tau_w theta/(mu u_e) and H(lambda) (:func:`thwaites_l_h`), valid for
-0.1 <= lambda <= 0.25 (at 0.25 they give Thwaites' l = 0.500, H = 2.00). Laminar separation
where lambda reaches -0.09. u_e^5 is integrated exactly for u_e linear between points,
so a stagnation-point start u_e = a s gives theta^2 = 0.075 nu / a at every s (and at s = 0).

Transition: Michel (1951), as given by Cebeci & Bradshaw (1977):
Re_theta >= 1.174 (1 + 22400/Re_s) Re_s^0.46, Re_s = u_e s/nu. A laminar separation upstream of
it is taken as transition (a short separation bubble, as the lab's code does), or as the end of
the attached flow (``laminar_separation="stop"``).

Turbulent: Head's (1958) entrainment method,
    d theta/ds = c_f/2 - (H + 2) (theta/u_e) du_e/ds,   d(u_e theta H1)/ds = u_e F(H1),
    F = 0.0306 (H1 - 3)^-0.6169,  H1(H) as fitted by Cebeci & Bradshaw (1977),
with Ludwieg & Tillmann's (1949) c_f = 0.246 10^(-0.678 H) Re_theta^-0.268, started at the
transition point with theta continuous and H = 1.4, and ended at turbulent separation where H
reaches 2.4, the upper end of Cebeci & Bradshaw's 1.8-2.4 (Head's H grows fast there: in
u_e = 1 - s/2 tripped at s = 0.01, Re 1e6, separation moves 0.886 -> 0.917 from H 2.4 to 3.0, but
0.711 at 1.8; the friction force changes by < 0.5 % between 1.8 and 3.0, as c_f is small there).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import BoundaryLayerError, ParameterError

#: Thwaites' laminar separation criterion
LAMBDA_SEPARATION = -0.09
#: shape factor of the turbulent boundary layer at transition (Cebeci & Bradshaw 1977)
H_TRANSITION = 1.4
#: turbulent separation: Head's shape factor reaches this (Cebeci & Bradshaw's 1.8-2.4)
H_SEPARATION = 2.4

LAMINAR, TURBULENT, SEPARATED = 0, 1, 2


# ---------------------------------------------------------------------------------- correlations
def thwaites_l_h(lam):
    """Cebeci & Bradshaw's (1977) fits to Thwaites' table: shear l(lambda) and shape H(lambda).

    lambda >= 0: l = 0.22 + 1.57 lambda - 1.8 lambda^2,  H = 2.61 - 3.75 lambda + 5.24 lambda^2;
    lambda < 0:  l = 0.22 + 1.402 lambda + 0.018 lambda/(lambda + 0.107),
                 H = 2.088 + 0.0731/(lambda + 0.14).
    lambda is clipped to [-0.09, 0.25] (Thwaites' table), l to >= 0.
    """
    lam = np.clip(np.asarray(lam, dtype=float), LAMBDA_SEPARATION, 0.25)
    pos = lam >= 0.0
    l_pos = 0.22 + 1.57 * lam - 1.8 * lam * lam
    h_pos = 2.61 - 3.75 * lam + 5.24 * lam * lam
    l_neg = 0.22 + 1.402 * lam + 0.018 * lam / (lam + 0.107)
    h_neg = 2.088 + 0.0731 / (lam + 0.14)
    return np.maximum(np.where(pos, l_pos, l_neg), 0.0), np.where(pos, h_pos, h_neg)


def michel_re_theta(re_s):
    """Michel's (1951) transition Re_theta at Re_s (Cebeci & Bradshaw 1977); inf at Re_s = 0."""
    re_s = np.asarray(re_s, dtype=float)
    safe = np.where(re_s > 0.0, re_s, 1.0)
    return np.where(re_s > 0.0, 1.174 * (1.0 + 22400.0 / safe) * safe ** 0.46, np.inf)


def head_h1(H):
    """Head's entrainment shape factor H1(H) (Cebeci & Bradshaw's fit)."""
    if H <= 1.6:
        return 3.3 + 0.8234 * (H - 1.1) ** -1.287
    return 3.3 + 1.5501 * (H - 0.6778) ** -3.064


def head_h(H1):
    """Inverse of :func:`head_h1`; inf for H1 <= 3.3 (beyond separation)."""
    if H1 <= 3.3:
        return math.inf
    if H1 >= 5.3:
        return 1.1 + 0.86 * (H1 - 3.3) ** -0.777
    return 0.6778 + 1.1538 * (H1 - 3.3) ** -0.326


def ludwieg_tillmann_cf(H, re_theta):
    """Ludwieg & Tillmann's (1949) turbulent skin friction."""
    return 0.246 * 10.0 ** (-0.678 * H) * re_theta ** -0.268


# ------------------------------------------------------------------------------------ the inputs
def _check_inputs(s, ue, nu):
    s = np.asarray(s, dtype=float)
    ue = np.asarray(ue, dtype=float)
    if not (isinstance(nu, (int, float, np.floating, np.integer)) and math.isfinite(nu) and nu > 0):
        raise ParameterError("nu", nu, "a finite kinematic viscosity > 0, m^2/s")
    if s.ndim != 1 or s.shape[0] < 3:
        raise ParameterError("s", f"shape {s.shape}", "a 1-D array of at least 3 arc lengths")
    if ue.shape != s.shape:
        raise ParameterError("ue", f"shape {ue.shape}", f"the shape of s, {s.shape}")
    if not np.all(np.isfinite(s)):
        raise ParameterError("s", "NaN or inf", "finite arc lengths")
    if not np.all(np.isfinite(ue)):
        raise ParameterError("ue", "NaN or inf", "finite edge velocities")
    if s[0] < 0.0 or np.any(np.diff(s) <= 0.0):
        raise ParameterError("s", "not strictly increasing from >= 0",
                             "arc lengths from the stagnation point, strictly increasing, >= 0")
    if np.any(ue < 0.0):
        raise ParameterError("ue", f"min {ue.min():.4g}", "edge velocities >= 0")
    if np.any(ue[1:] == 0.0):
        raise ParameterError("ue", "0 after the first point",
                             "u_e > 0 except at the stagnation point s[0]")
    return s, ue, float(nu)


# ----------------------------------------------------------------------------------- laminar part
@dataclass(frozen=True)
class ThwaitesResult:
    """Thwaites' laminar boundary layer at the points s (arrays like s).

    theta, delta_star : m; H; lam: Thwaites' lambda; cf = tau_w/(rho u_e^2/2) (NaN where u_e = 0);
    tau = tau_w/rho, m^2/s^2; separation: s where lambda first reaches -0.09 (linear
    interpolation), None if it never does; i_separation: first index at or past it (None).
    Past ``separation`` the arrays carry Thwaites' formulas on (l, H clipped at lambda = -0.09):
    not a boundary layer any more.
    """

    s: np.ndarray
    ue: np.ndarray
    theta: np.ndarray
    delta_star: np.ndarray
    H: np.ndarray
    lam: np.ndarray
    cf: np.ndarray
    tau: np.ndarray
    separation: float | None
    i_separation: int | None


def _ue5_integral(s, ue):
    """Cumulative int_{s0}^{s_i} u_e^5 ds, exact for u_e linear between the points."""
    a, b = ue[:-1], ue[1:]
    seg = np.diff(s) * (b**5 + b**4 * a + b**3 * a**2 + b**2 * a**3 + b * a**4 + a**5) / 6.0
    return np.concatenate([[0.0], np.cumsum(seg)])


def _first_crossing(s, f, level):
    """(s*, i) of the first point i >= 1 with f[i] <= level, interpolated linearly; (None, None)."""
    idx = np.flatnonzero(f[1:] <= level)
    if idx.size == 0:
        return None, None
    i = int(idx[0]) + 1
    f0, f1 = f[i - 1], f[i]
    t = 1.0 if f0 == f1 else min(max((f0 - level) / (f0 - f1), 0.0), 1.0)
    return float(s[i - 1] + t * (s[i] - s[i - 1])), i


def thwaites(s, ue, nu) -> ThwaitesResult:
    """Thwaites' laminar boundary layer along arc length ``s`` (from the stagnation point) for the
    edge velocity ``ue`` (>= 0, zero only at s[0]) and kinematic viscosity ``nu`` (m^2/s).

    The boundary layer starts at s[0]: with u_e(s[0]) = 0 (a stagnation point) theta there is the
    limit sqrt(0.075 nu / a), a = du_e/ds at s[0]; with u_e(s[0]) > 0 (a sharp leading edge)
    theta(s[0]) = 0. Correlations: :func:`thwaites_l_h`. Bad inputs raise ParameterError.
    """
    s, ue, nu = _check_inputs(s, ue, nu)
    due = np.gradient(ue, s, edge_order=2)
    integral = _ue5_integral(s, ue)
    theta2 = np.empty_like(s)
    theta2[1:] = 0.45 * nu * integral[1:] / ue[1:] ** 6
    if ue[0] > 0.0:
        theta2[0] = 0.0
    else:
        a = due[0] if due[0] > 0.0 else ue[1] / (s[1] - s[0])
        due[0] = a
        theta2[0] = 0.075 * nu / a
    theta = np.sqrt(theta2)
    lam = theta2 * due / nu
    ell, H = thwaites_l_h(lam)
    with np.errstate(divide="ignore", invalid="ignore"):
        cf = np.where(ue > 0.0, 2.0 * nu * ell / (ue * theta), np.nan)
        tau = np.where(theta > 0.0, nu * ue * ell / theta, np.inf)
    sep, isep = _first_crossing(s, lam, LAMBDA_SEPARATION)
    return ThwaitesResult(s=s, ue=ue, theta=theta, delta_star=H * theta, H=H, lam=lam, cf=cf,
                          tau=tau, separation=sep, i_separation=isep)


# --------------------------------------------------------------------------------- turbulent part
def _head_rhs(s, theta, Y, ua, g, sa, nu):
    u = ua + g * (s - sa)
    H1 = max(Y / (u * theta), 3.3 + 1e-6)
    H = head_h(H1)
    cf = ludwieg_tillmann_cf(H, u * theta / nu)
    return 0.5 * cf - (H + 2.0) * theta * g / u, u * 0.0306 * (H1 - 3.0) ** -0.6169


def _head_segment(sa, sb, ua, ub, theta, Y, nu, h_sep):
    """RK4 across one segment (u_e linear in it) with sub-steps of at most ~2 theta.

    Returns (theta, Y, s_separation or None)."""
    h = sb - sa
    g = (ub - ua) / h
    n = int(min(max(math.ceil(h / (2.0 * theta)), 1), 4000))
    dh = h / n
    x = sa
    H_old = head_h(Y / (ua * theta))
    for _ in range(n):
        k1 = _head_rhs(x, theta, Y, ua, g, sa, nu)
        k2 = _head_rhs(x + dh / 2, theta + dh / 2 * k1[0], Y + dh / 2 * k1[1], ua, g, sa, nu)
        k3 = _head_rhs(x + dh / 2, theta + dh / 2 * k2[0], Y + dh / 2 * k2[1], ua, g, sa, nu)
        k4 = _head_rhs(x + dh, theta + dh * k3[0], Y + dh * k3[1], ua, g, sa, nu)
        theta_n = theta + dh / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        Y_n = Y + dh / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        u_n = ua + g * (x + dh - sa)
        H_new = head_h(Y_n / (u_n * theta_n)) if theta_n > 0 else math.inf
        if not math.isfinite(H_new) or H_new >= h_sep:
            t = 1.0
            if math.isfinite(H_new) and H_new > H_old:
                t = (h_sep - H_old) / (H_new - H_old)
            return theta, Y, x + min(max(t, 0.0), 1.0) * dh
        x, theta, Y, H_old = x + dh, theta_n, Y_n, H_new
    return theta, Y, None


# --------------------------------------------------------------------------------- the full march
@dataclass(frozen=True)
class BoundaryLayer:
    """One side's boundary layer at the points s (arrays like s).

    regime: LAMINAR (0), TURBULENT (1) or SEPARATED (2) per point. theta, delta_star, H are NaN
    where separated; cf = tau_w/(rho u_e^2/2) >= 0 along the flow (NaN where u_e = 0, 0 where
    separated); tau = tau_w/rho, m^2/s^2; lam: Thwaites' lambda (NaN where not laminar).
    transition: s of transition (None: laminar throughout or separated first);
    laminar_separation: s where lambda reached -0.09 upstream of transition (None if not);
    separation: s where the attached boundary layer ends (None: attached to the end).
    """

    s: np.ndarray
    ue: np.ndarray
    theta: np.ndarray
    delta_star: np.ndarray
    H: np.ndarray
    lam: np.ndarray
    cf: np.ndarray
    tau: np.ndarray
    regime: np.ndarray
    transition: float | None
    laminar_separation: float | None
    separation: float | None


def march(s, ue, nu, transition="michel", laminar_separation="transition",
          h_separation=H_SEPARATION, h_transition=H_TRANSITION) -> BoundaryLayer:
    """Laminar (Thwaites), transition, turbulent (Head) boundary layer along one side.

    transition : "michel" (free transition by Michel's criterion), None (laminar only), or a
        float: forced transition (a trip) at that arc length, m (Michel's criterion off).
    laminar_separation : "transition" (a laminar separation upstream of transition becomes the
        transition point) or "stop" (the attached flow ends there).
    """
    if not (transition is None or transition == "michel"
            or (isinstance(transition, (int, float)) and not math.isnan(transition))):
        raise ParameterError("transition", transition, '"michel", None or a trip arc length, m')
    if laminar_separation not in ("transition", "stop"):
        raise ParameterError("laminar_separation", laminar_separation, '"transition" or "stop"')
    if not (isinstance(h_separation, (int, float)) and 1.8 <= h_separation <= 4.0):
        raise ParameterError("h_separation", h_separation, "1.8 <= H_sep <= 4")
    lam_bl = thwaites(s, ue, nu)
    s, ue, nu = lam_bl.s, lam_bl.ue, float(nu)
    n = s.shape[0]
    # where the laminar part ends
    s_tr = None
    if transition is not None:
        if transition == "michel":
            re_theta = ue * lam_bl.theta / nu
            g = michel_re_theta(ue * s / nu) - re_theta    # <= 0 once transitional
            s_tr, _ = _first_crossing(s, g, 0.0)
        elif s[0] <= transition <= s[-1]:
            s_tr = float(transition)
    s_ls = lam_bl.separation
    lam_sep = None
    s_sep = None
    if s_ls is not None and (s_tr is None or s_ls < s_tr):
        lam_sep = s_ls
        if laminar_separation == "stop" or transition is None:
            s_tr, s_sep = None, s_ls
        else:
            s_tr = s_ls
    s_end_lam = s_tr if s_tr is not None else (s_sep if s_sep is not None else np.inf)

    regime = np.full(n, LAMINAR, dtype=np.int8)
    theta = lam_bl.theta.copy()
    H = lam_bl.H.copy()
    cf = lam_bl.cf.copy()
    tau = lam_bl.tau.copy()
    lam = lam_bl.lam.copy()
    lam_mask = s <= s_end_lam
    lam[~lam_mask] = np.nan
    if s_tr is not None:
        i = int(np.searchsorted(s, s_tr, side="right"))   # first point past transition
        i = max(i, 1)
        t = (s_tr - s[i - 1]) / (s[i] - s[i - 1]) if i < n else 1.0
        if i < n:
            th = lam_bl.theta[i - 1] + t * (lam_bl.theta[i] - lam_bl.theta[i - 1])
            ua = ue[i - 1] + t * (ue[i] - ue[i - 1])
            Y = ua * th * head_h1(h_transition)
            sa = s_tr
            for j in range(i, n):
                th, Y, sep = _head_segment(sa, s[j], ua, ue[j], th, Y, nu, h_separation)
                if sep is not None:
                    s_sep = sep
                    break
                regime[j] = TURBULENT
                theta[j] = th
                H[j] = head_h(Y / (ue[j] * th))
                cf[j] = ludwieg_tillmann_cf(H[j], ue[j] * th / nu)
                tau[j] = 0.5 * ue[j] ** 2 * cf[j]
                sa, ua = s[j], ue[j]
    if s_sep is not None:
        past = (s > s_sep) & (regime != TURBULENT)
        regime[past] = SEPARATED
        theta[past] = H[past] = np.nan
        cf[past] = tau[past] = 0.0
        lam[past] = np.nan
    return BoundaryLayer(s=s, ue=ue, theta=theta, delta_star=H * theta, H=H, lam=lam, cf=cf,
                         tau=tau, regime=regime, transition=s_tr, laminar_separation=lam_sep,
                         separation=s_sep)


# ---------------------------------------------------------------------------------- on a body
@dataclass(frozen=True)
class BodySide:
    """One side of the body: a :class:`BoundaryLayer` (its s starts at the stagnation point,
    point 0, then runs over ``panels``), where its points are (x, z), and its events as x/c."""

    name: str
    panels: np.ndarray          # panel indices in marching order
    x: np.ndarray               # (len(s),) points (the stagnation point, then panel midpoints)
    z: np.ndarray
    xc: np.ndarray              # chordwise position x/c of the points (along the chord line)
    bl: BoundaryLayer
    transition_xc: float | None
    separation_xc: float | None
    laminar_separation_xc: float | None


@dataclass(frozen=True)
class BodyBoundaryLayer:
    """The boundary layer on a panelled body at one instant.

    lower, upper: :class:`BodySide`; stagnation_index: the stagnation point lies between
    collocation points i and i + 1; stagnation_s (arc length from the TE along the node order),
    stagnation_xc; cf, tau: (N,) per panel, signed along the panel tangent (the direction of the
    wall shear on the body; tau in Pa); fx, fz: the skin-friction force on the body, N/m.
    """

    lower: BodySide
    upper: BodySide
    stagnation_index: int
    stagnation_s: float
    stagnation_xc: float
    cf: np.ndarray
    tau: np.ndarray
    fx: float
    fz: float


def relative_tangential_velocity(pose, ubx, ubz):
    """Tangential velocity of the fluid relative to the wall, (u_b - V_body) . t, at the panels of
    a :class:`panelsim.flow.bem.BodyPose` (u_b: :func:`panelsim.flow.bem.surface_velocity`)."""
    return (ubx - pose.vx) * pose.tx + (ubz - pose.vz) * pose.tz


def find_stagnation(s_mid, ut, s_le):
    """Index i of the stagnation point between points i and i + 1 of the tangential velocity ut
    (signed along the node order TE -> lower -> LE -> upper -> TE) and its arc length.

    Candidates are the sign changes from - to + along the node order (flow leaving the point
    both ways; the convergent + to - changes are the rear meeting points). Of those, the one
    nearest the leading edge in arc length is taken (ties: the smaller |ut| jump). A local peak
    of |ut| (the teardrop's shoulder spike) has no sign change and cannot be chosen.
    Raises BoundaryLayerError if there is no candidate.
    """
    cand = np.flatnonzero((ut[:-1] <= 0.0) & (ut[1:] > 0.0))
    if cand.size == 0:
        raise BoundaryLayerError(
            "boundary layer: no stagnation point (no - to + sign change of the tangential "
            f"surface velocity; min {ut.min():.3g}, max {ut.max():.3g} m/s)")
    d = np.abs(0.5 * (s_mid[cand] + s_mid[cand + 1]) - s_le)
    jump = ut[cand + 1] - ut[cand]
    i = int(cand[np.lexsort((jump, d))[0]])
    u0, u1 = ut[i], ut[i + 1]
    return i, float(s_mid[i] + (s_mid[i + 1] - s_mid[i]) * (-u0) / (u1 - u0))


def _check_body(x, z, ut, nu, rho):
    x = np.asarray(x, dtype=float)
    z = np.asarray(z, dtype=float)
    ut = np.asarray(ut, dtype=float)
    if x.ndim != 1 or x.shape != z.shape or x.shape[0] < 7:
        raise ParameterError("x", f"shape {x.shape}", "(N+1,) nodes of a closed section, N >= 6, "
                             "z of the same shape")
    if ut.shape != (x.shape[0] - 1,):
        raise ParameterError("ue_tangential", f"shape {ut.shape}", f"(N,) = ({x.shape[0] - 1},)")
    for name, a in (("x", x), ("z", z), ("ue_tangential", ut)):
        if not np.all(np.isfinite(a)):
            raise ParameterError(name, "NaN or inf", "finite values")
    if not (isinstance(nu, (int, float)) and math.isfinite(nu) and nu > 0):
        raise ParameterError("nu", nu, "a finite kinematic viscosity > 0, m^2/s")
    if not (isinstance(rho, (int, float)) and math.isfinite(rho) and rho > 0):
        raise ParameterError("rho", rho, "a finite density > 0, kg/m^3")
    return x, z, ut


def body_boundary_layer(x, z, ue_tangential, nu, rho=1000.0, transition="michel",
                        laminar_separation="transition", h_separation=H_SEPARATION
                        ) -> BodyBoundaryLayer:
    """The boundary layer on both sides of a closed panelled section at one instant.

    x, z : (N+1,) nodes, TE -> lower -> LE -> upper -> TE (:mod:`panelsim.body.geometry`), any
        frame; the leading edge is the node farthest from the TE node.
    ue_tangential : (N,) tangential velocity of the fluid relative to the wall at the panels
        (outside the boundary layer), m/s, signed along the panel tangent (the node order).
    nu : kinematic viscosity, m^2/s; rho : density, kg/m^3 (for tau and the force).
    transition : "michel", None (as :func:`march`) or a float: forced transition at that x/c.
    laminar_separation, h_separation : as :func:`march`, on both sides.

    The stagnation point is :func:`find_stagnation`'s. Each side runs from it (u_e = 0) over the
    panel midpoints to the TE; where u_e changes sign again on a side (flows meeting) the
    attached flow ends there. Skin friction acts on each panel along its tangent in the flow
    direction: F = sum rho tau_j L_j sign(u_t,j) t_j.
    """
    x, z, ut = _check_body(x, z, ue_tangential, nu, rho)
    N = ut.shape[0]
    dx, dz = np.diff(x), np.diff(z)
    length = np.hypot(dx, dz)
    tx, tz = dx / length, dz / length
    mx, mz = 0.5 * (x[:-1] + x[1:]), 0.5 * (z[:-1] + z[1:])
    s_mid = np.cumsum(length) - 0.5 * length
    le = int(np.argmax(np.hypot(x - x[0], z - z[0])))
    chord = float(np.hypot(x[le] - x[0], z[le] - z[0]))
    cx_dir, cz_dir = (x[0] - x[le]) / chord, (z[0] - z[le]) / chord

    def xc_of(px, pz):
        return ((px - x[le]) * cx_dir + (pz - z[le]) * cz_dir) / chord

    i0, s0 = find_stagnation(s_mid, ut, float(np.sum(length[:le])))
    s_node = np.concatenate([[0.0], np.cumsum(length)])
    x0, z0 = float(np.interp(s0, s_node, x)), float(np.interp(s0, s_node, z))

    cf_all = np.zeros(N)
    tau_all = np.zeros(N)
    sides = {}
    for name, panels, sign in (("lower", np.arange(i0, -1, -1), -1.0),
                               ("upper", np.arange(i0 + 1, N), 1.0)):
        ue = sign * ut[panels]
        s = np.abs(s_mid[panels] - s0)
        # the attached side ends where the flow reverses (meets a flow from downstream)
        bad = np.flatnonzero(ue <= 0.0)
        keep = panels.shape[0] if bad.size == 0 else int(bad[0])
        s_side = np.concatenate([[0.0], s[:keep]])
        ue_side = np.concatenate([[0.0], ue[:keep]])
        px = np.concatenate([[x0], mx[panels[:keep]]])
        pz = np.concatenate([[z0], mz[panels[:keep]]])
        if keep < 2:
            raise BoundaryLayerError(
                f"boundary layer: the {name} side has {keep} panel(s) of attached flow from the "
                "stagnation point; cannot march")
        xc = xc_of(px, pz)
        trip = transition
        if transition is not None and transition != "michel":
            past = np.flatnonzero(xc >= transition)
            trip = np.inf if past.size == 0 or past[0] == 0 else float(np.interp(
                transition, xc[past[0] - 1:past[0] + 1], s_side[past[0] - 1:past[0] + 1]))
        bl = march(s_side, ue_side, nu, trip, laminar_separation, h_separation)
        if keep < panels.shape[0]:
            # pad the reversed part as separated
            n_pad = panels.shape[0] - keep
            s_rev = s[keep - 1] + (s[keep] - s[keep - 1]) * ue[keep - 1] / (ue[keep - 1] - ue[keep])
            bl = _pad_separated(bl, s[keep:], ue[keep:],
                                bl.separation if bl.separation is not None else float(s_rev))
            px = np.concatenate([px, mx[panels[keep:]]])
            pz = np.concatenate([pz, mz[panels[keep:]]])
            assert bl.s.shape[0] == 1 + keep + n_pad
        xc = xc_of(px, pz)

        def at(sv, bl=bl, xc=xc):
            return None if sv is None else float(np.interp(sv, bl.s, xc))

        sides[name] = BodySide(name=name, panels=panels, x=px, z=pz, xc=xc, bl=bl,
                               transition_xc=at(bl.transition), separation_xc=at(bl.separation),
                               laminar_separation_xc=at(bl.laminar_separation))
        cf_all[panels] = sign * np.nan_to_num(bl.cf[1:], nan=0.0)
        tau_all[panels] = sign * rho * bl.tau[1:]
    fx = float(np.sum(tau_all * length * tx))
    fz = float(np.sum(tau_all * length * tz))
    return BodyBoundaryLayer(lower=sides["lower"], upper=sides["upper"], stagnation_index=i0,
                             stagnation_s=s0, stagnation_xc=float(xc_of(x0, z0)), cf=cf_all,
                             tau=tau_all, fx=fx, fz=fz)


def _pad_separated(bl: BoundaryLayer, s_more, ue_more, s_sep):
    """Append separated points (the flow reversed there) to a side's boundary layer."""
    k = s_more.shape[0]
    nan = np.full(k, np.nan)
    zero = np.zeros(k)

    def cat(a, b):
        return np.concatenate([a, b])

    return BoundaryLayer(s=cat(bl.s, s_more), ue=cat(bl.ue, ue_more), theta=cat(bl.theta, nan),
                         delta_star=cat(bl.delta_star, nan), H=cat(bl.H, nan),
                         lam=cat(bl.lam, nan), cf=cat(bl.cf, zero), tau=cat(bl.tau, zero),
                         regime=cat(bl.regime, np.full(k, SEPARATED, dtype=np.int8)),
                         transition=bl.transition, laminar_separation=bl.laminar_separation,
                         separation=s_sep)
