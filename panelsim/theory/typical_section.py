r"""Theodorsen's typical section with a torsional spring at the pivot and a free heave (issue 22).

Linear, small-amplitude, harmonic reference for the coupled body dynamics; nothing here uses the
boundary-element solver.  Per unit span, SI, panelsim's conventions (:mod:`panelsim.motion.gaits`,
:mod:`panelsim.theory.linear`): z up; heave h (= z) of the pivot positive up; pitch theta nose-up
about the pivot at x_p = pivot * c from the LE; lift L is +z; the fluid moment M about the pivot is
nose-up positive.  The body's centre of mass is at the pivot, so heave and pitch have no inertial
coupling (they couple only through the fluid).

Structural models:

* pitch spring: :math:`I\ddot\theta + D(\dot\theta - \dot\theta_b) + K(\theta - \theta_b) = M`,
  with the base pitch :math:`\theta_b(t)` prescribed (``K_star = inf``: a rigid link,
  :math:`\theta = \theta_b`, the prescribed pitch);
* free heave: :math:`m\ddot z + D_h\dot z + K_h z = L` (otherwise the heave is prescribed).

Nondimensional numbers (rho the fluid density, U the free stream, c the chord):
:math:`K^* = K/(\rho U^2c^2)`, :math:`I^* = I/(\rho c^4)`, :math:`D^* = D/(\rho Uc^3)`,
:math:`m^* = m/(\rho c^2)`, :math:`K_h^* = K_h/(\rho U^2)`, :math:`D_h^* = D_h/(\rho Uc)`,
reduced frequency k = f c / U (Theodorsen's :math:`k_T = \omega b/U = \pi k`).

Harmonic clock: every quantity is :math:`q(t) = \mathrm{Im}(\hat q\,e^{i\omega t})`, i.e.
:math:`|\hat q|\sin(\omega t + \arg\hat q)`, on the *drive's* sine clock: the base pitch
:math:`\theta_b = \theta_{b0}\sin(\omega t + \phi_b)` and the prescribed heave
:math:`h = h_0 c\sin(\omega t + \phi_h)`.  A positive ``arg`` is a phase *lead*.  Heave amplitudes
are in chords.  The fluid loads are Theodorsen's (1935, NACA 496) complex lift and moment, added
mass and circulatory part with C(k) (:func:`panelsim.theory.linear._theodorsen_amplitudes`);
the harmonic balance is a 2x2 complex linear system.  It gives the forced periodic response; it
is physical only where the free section is stable (no divergence, no flutter), which this module
does not check except for static divergence (:func:`divergence_stiffness`).
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ..errors import ParameterError
from .linear import _theodorsen_amplitudes, garrick_coefficients, linear_a_star

__all__ = [
    "SectionResponse",
    "SectionPower",
    "section_response",
    "pitch_spring_response",
    "free_heave_response",
    "section_power",
    "added_pitch_inertia",
    "added_heave_mass",
    "divergence_stiffness",
]


class SectionResponse(NamedTuple):
    """The realised harmonic motion of the typical section (complex amplitudes on the drive's
    sine clock, q(t) = Im(q_hat e^{i omega t})) and the structure that produced it."""

    k: float              # f c / U
    pivot: float          # x_p / c
    theta: complex        # realised pitch, rad
    theta_b: complex      # base pitch of the spring (= theta for a rigid link), rad
    h: complex            # realised heave of the pivot / c (up)
    K_star: float         # inf: rigid pitch link
    I_star: float
    D_star: float
    free_heave: bool
    m_star: float
    Kh_star: float
    Dh_star: float


class SectionPower(NamedTuple):
    """Mean thrust and powers of a :class:`SectionResponse`, all in the seed's normalisation
    C_T = T/(rho S_p f^2 A^2), C_P = P/(rho S_p f^2 A^2 U), S_p = c, A = A_star c the realised
    peak-to-peak TE excursion (:func:`panelsim.theory.linear_a_star`)."""

    C_T: float            # mean thrust (Garrick)
    C_P: float            # mean power the body delivers to the fluid (Garrick)
    C_P_actuator: float   # mean power the drive delivers (spring base, prescribed pitch/heave)
    C_P_damper: float     # mean power dissipated in D and D_h (>= 0)
    A_star: float         # realised peak-to-peak TE excursion / c


def _finite_nonneg(name, v, allow_inf=False):
    ok = isinstance(v, (int, float, np.floating, np.integer)) and not math.isnan(v) and v >= 0
    if ok and not allow_inf and math.isinf(v):
        ok = False
    if not ok:
        raise ParameterError(name, v, "[0, inf]" if allow_inf else "[0, inf), finite")
    return float(v)


def _finite(name, v):
    if not (isinstance(v, (int, float, np.floating, np.integer)) and math.isfinite(v)):
        raise ParameterError(name, v, "a finite number")
    return float(v)


def _load_derivatives(k, pivot):
    r"""Theodorsen's lift and moment per unit pitch and per unit heave, in units rho = U = b = 1
    (b = c/2, omega = k_T): returns (L_th, L_z, M_th, M_z) with
    :math:`\hat L = L_\theta\hat\theta + L_z\hat z/b`, :math:`\hat M = M_\theta\hat\theta +
    M_z\hat z/b` (L up in rho U^2 b, M nose up about the pivot in rho U^2 b^2)."""
    kt = math.pi * k
    a = 2.0 * pivot - 1.0
    *_, P_th, M_th = _theodorsen_amplitudes(kt, a, 0.0, 1.0, 0.0)   # unit pitch
    *_, P_h, M_h = _theodorsen_amplitudes(kt, a, 1.0, 0.0, 0.0)     # unit heave, Theodorsen's (down)
    # L = -P; z = -h_T: L_z = -(-P_h) = P_h, M_z = -M_h
    return complex(-P_th), complex(P_h), complex(M_th), complex(-M_h)


def section_response(k, pivot=0.0, *, K_star=math.inf, I_star=0.0, D_star=0.0,
                     theta_b0=0.0, theta_b_phase=0.0,
                     free_heave=False, m_star=0.0, Kh_star=0.0, Dh_star=0.0,
                     h0=0.0, heave_phase=0.0):
    r"""Solve the harmonic balance of the typical section (pitch spring and/or free heave).

    Pitch: ``K_star = inf`` is a rigid link (:math:`\theta = \theta_b`, the prescribed pitch);
    a finite ``K_star`` is the spring :math:`I\ddot\theta + D(\dot\theta - \dot\theta_b) +
    K(\theta - \theta_b) = M` with :math:`\theta_b = \theta_{b0}\sin(\omega t + \phi_b)`.
    Heave: ``free_heave=False`` prescribes :math:`h = h_0c\sin(\omega t + \phi_h)`;
    ``free_heave=True`` solves :math:`m\ddot z + D_h\dot z + K_h z = L` (h0 ignored).  With
    :math:`m^* = K_h^* = D_h^* = 0` the free heave is the zero-lift constraint (well posed for
    k > 0: Theodorsen's heave lift does not vanish).

    In units rho = U = b = 1 (omega = pi k), with :math:`L = L_\theta\theta + L_z z`,
    :math:`M = M_\theta\theta + M_z z` (:func:`_load_derivatives`):

    .. math::

        \begin{pmatrix} Z_\theta - M_\theta & -M_z \\ -L_\theta & Z_h - L_z \end{pmatrix}
        \begin{pmatrix}\hat\theta \\ \hat z\end{pmatrix}
        = \begin{pmatrix}(K + i\omega D)\hat\theta_b \\ 0\end{pmatrix},\quad
        Z_\theta = K + i\omega D - \omega^2 I,\; Z_h = K_h + i\omega D_h - \omega^2 m,

    with K = 4K*, I = 16I*, D = 8D*, m = 4m*, K_h = K_h*, D_h = 2D_h* in these units; a
    prescribed DOF replaces its row by the identity.

    Returns
    -------
    SectionResponse
        complex amplitudes on the drive's clock (``theta``, ``theta_b`` in rad, ``h`` in chords).
    """
    k = float(k)
    if not (math.isfinite(k) and k > 0):
        raise ParameterError("k", k, "k > 0, finite (reduced frequency f c / U)")
    pivot = _finite("pivot", pivot)
    K_star = _finite_nonneg("K_star", K_star, allow_inf=True)
    I_star = _finite_nonneg("I_star", I_star)
    D_star = _finite_nonneg("D_star", D_star)
    m_star = _finite_nonneg("m_star", m_star)
    Kh_star = _finite_nonneg("Kh_star", Kh_star)
    Dh_star = _finite_nonneg("Dh_star", Dh_star)
    for name, v in (("theta_b0", theta_b0), ("theta_b_phase", theta_b_phase), ("h0", h0),
                    ("heave_phase", heave_phase)):
        _finite(name, v)
    w = math.pi * k
    L_th, L_z, M_th, M_z = _load_derivatives(k, pivot)
    th_b = theta_b0 * np.exp(1j * theta_b_phase)
    A = np.zeros((2, 2), dtype=complex)
    rhs = np.zeros(2, dtype=complex)
    if math.isinf(K_star):                      # rigid pitch: theta = theta_b
        A[0, 0], rhs[0] = 1.0, th_b
    else:
        drive = 4.0 * K_star + 1j * w * 8.0 * D_star
        A[0, 0] = drive - w * w * 16.0 * I_star - M_th
        A[0, 1] = -M_z
        rhs[0] = drive * th_b
    if free_heave:
        A[1, 0] = -L_th
        A[1, 1] = Kh_star + 1j * w * 2.0 * Dh_star - w * w * 4.0 * m_star - L_z
    else:                                       # prescribed heave, z / b = 2 h0 e^{i phi_h}
        A[1, 1], rhs[1] = 1.0, 2.0 * h0 * np.exp(1j * heave_phase)
    theta, zb = np.linalg.solve(A, rhs)
    th_b_out = theta if math.isinf(K_star) else th_b
    return SectionResponse(k, pivot, complex(theta), complex(th_b_out), complex(zb) / 2.0,
                           K_star, I_star, D_star, bool(free_heave), m_star, Kh_star, Dh_star)


def pitch_spring_response(k, K_star, I_star=0.0, D_star=0.0, pivot=0.0, theta_b0=1.0,
                          h0=0.0, heave_phase=0.0):
    r"""Realised pitch amplitude of the spring at the pivot, with prescribed heave.

    Drive: :math:`\theta_b = \theta_{b0}\sin\omega t` and :math:`h = h_0c\sin(\omega t +
    \phi_h)`.  Returns the complex :math:`\hat\theta` (rad) with
    :math:`\theta(t) = |\hat\theta|\sin(\omega t + \arg\hat\theta)`.

    * Base-driven spring (defaults theta_b0 = 1, h0 = 0): the transfer ratio
      :math:`\theta/\theta_b`; ``angle`` > 0 means theta leads the base.
    * Passive pitch driven by heave (theta_b0 = 0, h0 > 0, heave_phase = 0): ``angle`` is the
      phase by which the pitch leads the heave -- the ``phase`` of
      :func:`panelsim.theory.garrick_coefficients`; ``abs / h0`` is rad per chord of heave.
    """
    return section_response(k, pivot, K_star=K_star, I_star=I_star, D_star=D_star,
                            theta_b0=theta_b0, h0=h0, heave_phase=heave_phase).theta


def free_heave_response(k, m_star, Kh_star=0.0, Dh_star=0.0, theta0=1.0, pivot=0.0):
    r"""Realised heave of the pivot (in chords) under the prescribed pitch
    :math:`\theta = \theta_0\sin\omega t`: the complex :math:`\hat h` with
    :math:`h(t) = c|\hat h|\sin(\omega t + \arg\hat h)` (``angle`` > 0: the heave leads the pitch;
    Garrick's pitch-leads-heave ``phase`` is :math:`-\arg\hat h`)."""
    return section_response(k, pivot, theta_b0=theta0, free_heave=True, m_star=m_star,
                            Kh_star=Kh_star, Dh_star=Dh_star).h


def section_power(resp):
    r"""Mean thrust, fluid, actuator and damper power of a :class:`SectionResponse`.

    * C_T, C_P: :func:`panelsim.theory.garrick_coefficients` on the realised motion
      (h0 = |h|, theta0 = |theta|, phase = arg theta - arg h), normalised with the realised A*.
    * Damper: :math:`\tfrac12\omega^2 D|\hat\theta - \hat\theta_b|^2 +
      \tfrac12\omega^2 D_h|\hat z|^2`.
    * Actuator: the spring base's moment :math:`M_b = K(\theta_b-\theta) + D(\dot\theta_b -
      \dot\theta)` times :math:`\dot\theta_b` (or, for a rigid link, the prescribed pitch's
      :math:`-M\dot\theta`), plus a prescribed heave's :math:`-L\dot z` (the inertia terms do no
      mean work).  Over a cycle actuator = fluid + damper (an identity of the exact balance).
    """
    r = resp
    w = math.pi * r.k
    th, thb, zb = r.theta, r.theta_b, 2.0 * r.h            # rho = U = b = 1
    A_star = linear_a_star(abs(r.h), abs(th), float(np.angle(th) - np.angle(r.h)), r.pivot)
    if A_star == 0:
        raise ParameterError("motion", (th, r.h), "a motion with a TE excursion (A* > 0)")
    ct, cp = garrick_coefficients(r.k, abs(r.h), abs(th), float(np.angle(th) - np.angle(r.h)),
                                  r.pivot)
    L_th, L_z, M_th, M_z = _load_derivatives(r.k, r.pivot)
    L = L_th * th + L_z * zb
    M = M_th * th + M_z * zb
    mean = lambda X, Y: 0.5 * float(np.real(X * np.conj(Y)))  # noqa: E731  <Im X e.Im Y e>
    damper = 0.0
    if math.isinf(r.K_star):
        act = -mean(M, 1j * w * th)
    else:
        D = 8.0 * r.D_star
        Mb = (4.0 * r.K_star + 1j * w * D) * (thb - th)
        act = mean(Mb, 1j * w * thb)
        damper += 0.5 * w * w * D * abs(th - thb) ** 2
    if r.free_heave:
        damper += 0.5 * w * w * 2.0 * r.Dh_star * abs(zb) ** 2
    else:
        act += -mean(L, 1j * w * zb)
    norm = 2.0 * (w / (2.0 * math.pi)) ** 2 * (2.0 * A_star) ** 2   # rho S_p f^2 A^2 U, b = 1
    return SectionPower(float(ct), float(cp), act / norm, damper / norm, A_star)


def added_pitch_inertia(pivot=0.0):
    r"""Still-fluid added moment of inertia of a flat plate about its pivot, / (rho c^4):
    :math:`\pi\rho b^4(1/8 + a^2)` with b = c/2, a = 2 pivot - 1 (Theodorsen's
    :math:`\ddot\alpha` term); 9 pi / 128 = 0.2209 at the LE, pi / 128 = 0.0245 at mid-chord."""
    a = 2.0 * pivot - 1.0
    return math.pi / 16.0 * (0.125 + a * a)


def added_heave_mass():
    r"""Still-fluid added mass of a flat plate in heave, / (rho c^2): :math:`\pi\rho b^2 = \pi/4`."""
    return math.pi / 4.0


def divergence_stiffness(pivot=0.0):
    r"""Static divergence stiffness :math:`K_{div}^* = (dM/d\theta)/(\rho U^2c^2) =
    \pi(x_p/c - 1/4)` of the quasi-steady thin airfoil (lift slope 2 pi at the quarter chord).

    Positive only for a pivot aft of the quarter chord: then the aerodynamic moment is
    destabilising and a spring :math:`K^* \le K_{div}^*` diverges (the static response
    :math:`K/(K - dM/d\theta)` blows up as :math:`K^* \to K_{div}^*`).  For a pivot at or ahead of
    the quarter chord (the LE: :math:`-\pi/4`) the moment is restoring, there is no divergence,
    and the value returned is negative (it is the aerodynamic stiffness the spring gains)."""
    return math.pi * (_finite("pivot", pivot) - 0.25)
