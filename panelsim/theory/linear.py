r"""Closed-form and exact reference solutions used to verify the panel method.

Nothing in this module uses the boundary-element solver; everything is computed from classical
analytical results with :mod:`numpy` and :mod:`scipy.special`:

* :func:`theodorsen` -- Theodorsen's lift-deficiency function C(k) (Theodorsen 1935, NACA 496).
* :func:`garrick_wake_function` -- the wake function w(k) of the seed's eq. ``Ct_cont``.
* :func:`garrick_pitch_le_thrust`, :func:`garrick_pitch_le_power` -- Garrick's (1936, NACA 567)
  linear-theory mean thrust and power of a flat plate pitching about its leading edge, in the
  seed's normalisation (eq. ``coeffs``).
* :func:`garrick_coefficients`, :func:`garrick_efficiency`, :func:`theodorsen_loads`,
  :func:`theodorsen_lift` -- the same linear theory for any heave + pitch about any pivot with a
  phase (docs/method.md §11 and §3).
* :func:`wagner_function` (exact) and :func:`wagner_jones` (R.T. Jones 1938 approximation) --
  Wagner's (1925) indicial lift function.
* :func:`vandevooren_nodes`, :func:`vandevooren_surface_cp`, :func:`vandevooren_cl` -- the exact
  steady potential flow about a Van de Vooren airfoil (Van de Vooren & de Jong 1970; Katz & Plotkin,
  *Low-Speed Aerodynamics*, 2nd ed., sect. 6.7); implemented in :mod:`panelsim.theory.vandevooren`.

Conventions of the unsteady thin-airfoil results (Theodorsen 1935): semichord b, free stream U,
reduced frequency ``k_T = omega b / U``.  The seed (Akoz & Moored 2018) uses ``k = f c / U`` with
c = 2b, so ``k_T = pi k``.
"""
from __future__ import annotations

import math

import numpy as np
from scipy import integrate, special

from ..errors import ParameterError
from .vandevooren import vandevooren_cl, vandevooren_nodes, vandevooren_surface_cp  # noqa: F401

__all__ = [
    "theodorsen",
    "garrick_wake_function",
    "garrick_pitch_le_thrust",
    "garrick_pitch_le_power",
    "garrick_coefficients",
    "garrick_efficiency",
    "linear_a_star",
    "theodorsen_loads",
    "theodorsen_lift",
    "wagner_function",
    "wagner_jones",
    "vandevooren_nodes",
    "vandevooren_surface_cp",
    "vandevooren_cl",
]

_SMALL_KT = 1e-10   # below: small-argument expansion of C(k) (error ~ k^2 ln^2 k < 1e-18)
_LARGE_KT = 1e4     # above: large-argument expansion of C(k) (error ~ 0.07/k^4 < 1e-17)


def _scalar_or_array(x, like):
    """Return a 0-d result as a numpy scalar, otherwise the array."""
    return x[()] if np.ndim(like) == 0 else x


# --------------------------------------------------------------------------------------------
# Theodorsen's function
# --------------------------------------------------------------------------------------------
def theodorsen(k_T):
    r"""Theodorsen's lift-deficiency function :math:`C(k) = F(k) + i G(k)`.

    .. math::

        C(k) = \frac{H_1^{(2)}(k)}{H_1^{(2)}(k) + i H_0^{(2)}(k)}

    (Theodorsen 1935, NACA Report 496, eq. for C(k) with Hankel functions of the second kind),
    for harmonic motion :math:`e^{i\omega t}` and reduced frequency
    :math:`k_T = \omega b / U` (b = semichord).

    Parameters
    ----------
    k_T : float or array_like
        Reduced frequency based on the semichord.  Negative values return the complex conjugate
        (F is even, G odd in k, which is what :math:`e^{-i\omega t}` motion gives).

    Returns
    -------
    complex or ndarray of complex
        ``C = F + iG``; same shape as ``k_T``.

    Notes
    -----
    * The exponentially scaled Hankel functions ``scipy.special.hankel2e`` are used (the scaling
      factor cancels in the ratio).
    * ``|k_T| < 1e-10``: the small-argument expansion
      :math:`C \approx 1 - \pi k/2 + i k(\ln(k/2) + \gamma)` (from :math:`J_0 \approx 1`,
      :math:`Y_0 \approx (2/\pi)(\ln(k/2)+\gamma)`, :math:`Y_1 \approx -2/(\pi k)`), so
      ``theodorsen(0) == 1`` exactly (quasi-steady limit).
    * ``|k_T| > 1e4``: the large-argument expansion (Hankel asymptotics)
      :math:`C \approx 1/2 + 1/(16k^2) - i/(8k) + 7i/(128k^3)`, where the Hankel routines lose
      relative accuracy; :math:`C(\infty) = 1/2`.
    """
    kt = np.asarray(k_T, dtype=float)
    ka = np.abs(kt)
    out = np.empty(kt.shape, dtype=complex)
    mid = (ka >= _SMALL_KT) & (ka <= _LARGE_KT)
    small = ka < _SMALL_KT
    large = ka > _LARGE_KT
    if np.any(mid):
        x = ka[mid]
        h1 = special.hankel2e(1, x)
        h0 = special.hankel2e(0, x)
        out[mid] = h1 / (h1 + 1j * h0)
    if np.any(small):
        x = ka[small]
        with np.errstate(divide="ignore", invalid="ignore"):
            g = np.where(x > 0, x * (np.log(x / 2.0) + np.euler_gamma), 0.0)
        out[small] = 1.0 - 0.5 * np.pi * x + 1j * g
    if np.any(large):
        x = ka[large]
        with np.errstate(divide="ignore", invalid="ignore"):
            out[large] = 0.5 + 1.0 / (16.0 * x**2) - 1j / (8.0 * x) + 7j / (128.0 * x**3)
    out[np.isnan(kt)] = np.nan
    neg = kt < 0
    out[neg] = np.conj(out[neg])
    return _scalar_or_array(out, k_T)


# --------------------------------------------------------------------------------------------
# Garrick: thrust and power of an oscillating flat plate
# --------------------------------------------------------------------------------------------
def garrick_wake_function(k):
    r"""Wake function w(k) of the seed's thrust scaling law (eq. ``Ct_cont``).

    .. math::

        w(k) = \frac{3F}{2} + \frac{F}{\pi^2 k^2} - \frac{G}{2\pi k}
               - (F^2 + G^2)\left(\frac{1}{\pi^2 k^2} + \frac{9}{4}\right),

    with :math:`F + iG = C(\pi k)` (:func:`theodorsen`) and k = f c / U.  It is the circulatory
    (wake-dependent) part of Garrick's (1936) mean thrust for pitching about the leading edge:
    :math:`C_T = (\pi^3/8)(3/4 - w(k))`, see :func:`garrick_pitch_le_thrust`.

    Parameters
    ----------
    k : float or array_like
        Reduced frequency ``f c / U`` (> 0; ``k = 0`` returns ``+inf``).

    Returns
    -------
    float or ndarray
        w(k).  Limits: :math:`w \to 3/16` as :math:`k \to \infty` (C -> 1/2) and
        :math:`w \sim (F - |C|^2)/(\pi k)^2 \sim 1/(2k)` (+inf) as :math:`k \to 0`.
    """
    kk = np.asarray(k, dtype=float)
    c = np.asarray(theodorsen(np.pi * kk))
    F, G = c.real, c.imag
    with np.errstate(divide="ignore", invalid="ignore"):
        pk = np.pi * kk
        w = 1.5 * F + F / pk**2 - G / (2.0 * pk) - (F**2 + G**2) * (1.0 / pk**2 + 2.25)
        # k -> 0: the 1/k^2 terms cancel to leading order, w ~ (F - |C|^2)/(pi k)^2 ~ 1/(2 k)
        w = np.where(kk == 0, np.inf, w)
        w = np.where(np.isinf(kk), 3.0 / 16.0, w)
    return _scalar_or_array(np.asarray(w, dtype=float), k)


def _garrick_mean_loads(k_T, a, h0=0.0, alpha0=0.0, phase=0.0):
    r"""Garrick's (1936) mean thrust and mean power of a heaving and pitching flat plate.

    Motion (Theodorsen's conventions): plate from x = -b to x = b, pitch axis at x = a b,
    heave :math:`h = \mathrm{Re}(h_0 e^{i\omega t})` positive *downward*, pitch
    :math:`\alpha = \mathrm{Re}(\alpha_0 e^{i(\omega t + \phi)})` positive nose-up, flow U toward
    +x.  Units: :math:`\rho = U = b = 1` (so :math:`\omega = k_T`, h0 is in semichords); multiply
    the thrust by :math:`\rho U^2 b` and the power by :math:`\rho U^3 b`.

    Ingredients, all first-order complex amplitudes (NACA 496 / NACA 567):

    * 3/4-chord upwash :math:`Q = U\alpha + \dot h + b(1/2 - a)\dot\alpha`;
    * force, positive downward (Theodorsen):
      :math:`P = -\rho b^2(U\pi\dot\alpha + \pi\ddot h - \pi b a\ddot\alpha) - 2\pi\rho U b C Q`;
    * moment about the axis, nose-up (Theodorsen):
      :math:`M = -\rho b^2[\pi(1/2 - a)U b\dot\alpha + \pi b^2(1/8 + a^2)\ddot\alpha
      - a\pi b\ddot h] + 2\pi\rho U b^2(a + 1/2) C Q`;
    * leading-edge suction (Garrick): the bound vorticity behaves as
      :math:`\gamma \approx 2\sqrt{2b/(x+b)}\,(CQ - b\dot\alpha/2)` near the edge, hence
      :math:`S = 2\pi\rho b\,[\mathrm{Re}\{(CQ - b\dot\alpha/2)e^{i\omega t}\}]^2`.

    Thrust (force toward -x) :math:`T = S + P\alpha` (the pressure force is normal to the plate,
    tilted by alpha), power input to the fluid :math:`\mathcal{P} = -(P\dot h + M\dot\alpha)`.
    Averages of products of harmonic quantities: :math:`\overline{\mathrm{Re}(X e^{i\omega t})
    \mathrm{Re}(Y e^{i\omega t})} = \mathrm{Re}(X\bar Y)/2`.

    Returns
    -------
    (T_mean, P_mean) : tuple of ndarray
    """
    _, al, hd, ad, C, Q, P, M = _theodorsen_amplitudes(k_T, a, h0, alpha0, phase)
    s = C * Q - 0.5 * ad
    T_mean = np.pi * np.abs(s) ** 2 + 0.5 * np.real(P * np.conj(al))
    P_mean = -0.5 * np.real(P * np.conj(hd) + M * np.conj(ad))
    return T_mean, P_mean


def _theodorsen_amplitudes(k_T, a, h0=0.0, alpha0=0.0, phase=0.0):
    """Complex first-order amplitudes (rho = U = b = 1) of Theodorsen's force P (down) and moment
    M (nose up, about the axis a) with the motion's h, alpha and their rates; see
    :func:`_garrick_mean_loads` for the conventions.  h0 and alpha0 may be complex."""
    kt = np.asarray(k_T, dtype=float)
    w = kt                                     # omega = k_T U / b with U = b = 1
    C = np.asarray(theodorsen(kt))
    h = h0 + 0j
    al = alpha0 * np.exp(1j * phase)
    hd, hdd = 1j * w * h, -w**2 * h
    ad, add = 1j * w * al, -w**2 * al
    Q = al + hd + (0.5 - a) * ad
    P = -(np.pi * ad + np.pi * hdd - np.pi * a * add) - 2.0 * np.pi * C * Q
    M = (-(np.pi * (0.5 - a) * ad + np.pi * (0.125 + a * a) * add - a * np.pi * hdd)
         + 2.0 * np.pi * (a + 0.5) * C * Q)
    return h, al, hd, ad, C, Q, P, M


def _check_k_nonneg(k):
    kk = np.asarray(k, dtype=float)
    if np.any(kk < 0):
        raise ParameterError("k", k, "k >= 0 (reduced frequency f c / U)")
    return kk


def _garrick_pitch_le_coefficients(k):
    """(C_T, C_P) of :func:`garrick_pitch_le_thrust` / :func:`garrick_pitch_le_power`."""
    kk = _check_k_nonneg(k)
    kt = np.pi * kk
    with np.errstate(divide="ignore", invalid="ignore"):
        T, P = _garrick_mean_loads(kt, a=-1.0, h0=0.0, alpha0=1.0)
        # rho S_p f^2 A^2 with rho = U = b = 1, S_p = 2b, f = omega/(2 pi), A = 2 c theta0 = 4:
        norm = 2.0 * (kt / (2.0 * np.pi)) ** 2 * 16.0
        ct = np.where(kk == 0, -np.inf, T / norm)
        cp = np.where(kk == 0, -np.inf, P / norm)
        ct = np.where(np.isinf(kk), 9.0 * np.pi**3 / 128.0, ct)
        cp = np.where(np.isinf(kk), 9.0 * np.pi**3 / 64.0, cp)
    return ct, cp


def garrick_pitch_le_thrust(k):
    r"""Garrick's linear-theory mean thrust coefficient for pitching about the leading edge.

    Thin flat plate, chord c = 2b, pitching :math:`\theta = \theta_0\cos\omega t` with
    :math:`\theta_0 \to 0` about its leading edge (Theodorsen axis a = -1), planar wake,
    leading-edge suction included (Garrick 1936, NACA Report 567).  Normalised as in the seed's
    eq. ``coeffs``: :math:`C_T = \bar T/(\rho S_p f^2 A^2)`, :math:`S_p = c` per unit span,
    :math:`A = 2c\sin\theta_0 \approx 2c\theta_0` (peak-to-peak trailing-edge amplitude),
    k = f c / U.

    Derivation (implemented by :func:`_garrick_mean_loads`): Garrick's mean propulsive force is
    :math:`\bar T = \bar S + \overline{P\alpha}` with Theodorsen's normal force P (NACA 496) and
    the leading-edge suction :math:`S = 2\pi\rho b(CQ - b\dot\alpha/2)^2` (NACA 567).  Substitute
    h = 0, a = -1, :math:`\alpha = \theta_0 e^{i\omega t}`, so that
    :math:`Q = U\theta_0(1 + \tfrac32 i k_T)` and :math:`\dot\alpha = i\omega\theta_0`.  With
    :math:`k_T = \omega b/U = \pi k`:

    .. math::

        \bar T = \pi\rho b U^2\theta_0^2 k_T^2\Big[\tfrac34 - \tfrac32F - \tfrac{F}{k_T^2}
                 + \tfrac{G}{2k_T} + (F^2+G^2)\big(\tfrac{1}{k_T^2} + \tfrac94\big)\Big],

    and dividing by :math:`\rho S_p f^2 A^2 = 8\rho b U^2\theta_0^2 k_T^2/\pi^2`,

    .. math::

        C_T = \frac{\pi^3}{8}\left(\frac34 - w(k)\right),

    with w(k) the seed's wake function (:func:`garrick_wake_function`).  The first term is the
    added-mass (non-circulatory) thrust, the second the circulatory part (always drag, w > 0).

    Parameters
    ----------
    k : float or array_like
        Reduced frequency ``f c / U`` (>= 0).

    Returns
    -------
    float or ndarray
        C_T.  Limits: :math:`9\pi^3/128 \approx 2.180` as k -> inf; -> -inf (drag) as k -> 0.
        It changes sign (drag -> thrust) at k = 0.2017 (k_T = 0.634).
    """
    ct, _ = _garrick_pitch_le_coefficients(k)
    return _scalar_or_array(np.asarray(ct, dtype=float), k)


def garrick_pitch_le_power(k):
    r"""Garrick's linear-theory mean power coefficient for pitching about the leading edge.

    Same configuration and normalisation as :func:`garrick_pitch_le_thrust`:
    :math:`C_P = \bar{\mathcal P}/(\rho S_p f^2 A^2 U)`.

    Derivation: the mean power input to the fluid is
    :math:`\bar{\mathcal P} = -\overline{(P\dot h + M_\alpha\dot\alpha)}` (Garrick 1936, NACA 567)
    with Theodorsen's moment :math:`M_\alpha` about the pitch axis (NACA 496).  With h = 0,
    a = -1, :math:`\alpha = \theta_0 e^{i\omega t}`:
    :math:`M_\alpha = -\pi\rho b^2[\tfrac32 U b\dot\alpha + \tfrac98 b^2\ddot\alpha] - \pi\rho U b^2 C Q`,
    whose part in phase with :math:`\dot\alpha` gives

    .. math::

        \bar{\mathcal P} = \frac{\pi}{2}\rho b U^3\theta_0^2\left[\tfrac32 k_T^2(1 + F) + k_T G\right],
        \qquad
        C_P = \frac{\pi^3}{16}\left[\frac32(1 + F) + \frac{G}{\pi k}\right].

    Parameters
    ----------
    k : float or array_like
        Reduced frequency ``f c / U`` (>= 0).

    Returns
    -------
    float or ndarray
        C_P.  Limits: as k -> inf, :math:`C_P \to 9\pi^3/64 \approx 4.36` (added-mass
        term :math:`3\pi^3/32` plus circulatory :math:`3\pi^3/64` with C -> 1/2).  As k -> 0 the
        dimensional power vanishes (quasi-steady: lift in phase with alpha does no mean work), but
        :math:`C_P \approx (\pi^3/16)(3 + \gamma + \ln(\pi k/2)) \to -\infty` because of the
        normalisation by :math:`f^2`: below k = 0.0128 the mean power is *negative* (the known
        negative pitch damping for axes ahead of the quarter chord at very low frequency).
    """
    _, cp = _garrick_pitch_le_coefficients(k)
    return _scalar_or_array(np.asarray(cp, dtype=float), k)


# --------------------------------------------------------------------------------------------
# Any heave + pitch about any pivot (Garrick 1936 for the means, Theodorsen 1935 for the loads)
# --------------------------------------------------------------------------------------------
def _general_motion(k, h0, theta0, phase, pivot):
    r"""Check inputs; map the motion h = h0 c sin(wt), theta = theta0 sin(wt + phase) about
    x_p = pivot c (panelsim conventions: h up, theta nose up) to Theodorsen's (b = 1, h down, in
    semichords; axis a = 2 pivot - 1), with the sine motion written as Im(X e^{iwt}).  Products of
    means are the same as with the Re convention (:func:`_garrick_mean_loads`)."""
    kk = np.asarray(k, dtype=float)
    if np.any(~np.isfinite(kk)) or np.any(kk <= 0):
        raise ParameterError("k", k, "k > 0, finite (reduced frequency f c / U)")
    for name, v in (("h0", h0), ("theta0", theta0), ("phase", phase), ("pivot", pivot)):
        if not (isinstance(v, (int, float, np.floating, np.integer)) and math.isfinite(v)):
            raise ParameterError(name, v, "a finite number")
    if h0 < 0:
        raise ParameterError("h0", h0, "[0, inf) (heave amplitude / chord)")
    A_star = linear_a_star(h0, theta0, phase, pivot)
    if A_star == 0:
        raise ParameterError("h0, theta0", (h0, theta0),
                             "a motion with a trailing-edge excursion (A* > 0)")
    return kk, np.pi * kk, 2.0 * pivot - 1.0, -2.0 * h0, A_star


def linear_a_star(h0=0.0, theta0=0.0, phase=0.0, pivot=0.0):
    r"""Linear-theory A*: peak-to-peak trailing-edge excursion / c of
    h = h0 c sin(wt), theta = theta0 sin(wt + phase) about x_p = pivot c,
    :math:`A^* = 2|h_0 - (1 - x_p/c)\,\theta_0 e^{i\phi}|` (z_TE = h - (c - x_p) theta, small theta).
    For LE pitch alone it is 2 theta0, the seed's 2 sin(theta0) linearised."""
    return float(2.0 * abs(h0 - (1.0 - pivot) * theta0 * np.exp(1j * phase)))


def garrick_coefficients(k, h0=0.0, theta0=0.0, phase=0.0, pivot=0.0):
    r"""Garrick's (1936, NACA Report 567) linear-theory mean thrust and power coefficients of a
    flat plate heaving and pitching about any pivot, in the seed's normalisation (eq. ``coeffs``).

    Motion (panelsim conventions, :mod:`panelsim.motion.gaits`): heave :math:`h = h_0 c\sin(2\pi ft)`
    (up), pitch :math:`\theta = \theta_0\sin(2\pi ft + \phi)` (nose up) about
    :math:`x_p = \mathrm{pivot}\cdot c` from the LE (Theodorsen's axis a = 2 x_p/c - 1: -1 at
    the LE, 0 at mid-chord); the pitch leads the heave by :math:`\phi`.  Small amplitude
    (the results are quadratic in it, so only the ratios h0 : theta0 and the phase matter), planar
    wake, leading-edge suction included: :math:`\bar T = \bar S + \overline{P\alpha}`,
    :math:`\bar{\mathcal P} = -\overline{P\dot h + M\dot\alpha}` (:func:`_garrick_mean_loads`).

    Normalised as :func:`garrick_pitch_le_thrust`: :math:`C_T = \bar T/(\rho S_p f^2 A^2)`,
    :math:`C_P = \bar{\mathcal P}/(\rho S_p f^2 A^2 U)`, S_p = c, A = A* c the peak-to-peak TE
    amplitude of the linearised motion (:func:`linear_a_star`).

    Special cases: pitch about the LE (pivot 0, h0 = 0) gives :func:`garrick_pitch_le_thrust`
    and :func:`garrick_pitch_le_power`; pure heave gives :math:`C_T = (\pi^3/2)(F^2 + G^2)`,
    :math:`C_P = (\pi^3/2)F` (Garrick 1936: :math:`\bar T = \pi\rho b\omega^2h_0^2(F^2+G^2)`,
    :math:`\bar{\mathcal P} = \pi\rho bU\omega^2h_0^2F`), with C = F + iG = C(pi k).

    Parameters
    ----------
    k : float or array_like
        Reduced frequency f c / U (> 0).
    h0 : float
        Heave amplitude / chord (>= 0).
    theta0 : float
        Pitch amplitude, rad (its scale is irrelevant in linear theory, its sign is a phase of pi).
    phase : float
        Phase by which the pitch leads the heave, rad.
    pivot : float
        x_p / c of the pitch axis.

    Returns
    -------
    (C_T, C_P) : floats or ndarrays shaped like k.
    """
    kk, kt, a, hT, A_star = _general_motion(k, h0, theta0, phase, pivot)
    T, P = _garrick_mean_loads(kt, a=a, h0=hT, alpha0=theta0, phase=phase)
    # rho S_p f^2 A^2 with rho = U = b = 1: S_p = 2, f = k_T/(2 pi), A = 2 A*
    norm = 2.0 * (kt / (2.0 * np.pi)) ** 2 * (2.0 * A_star) ** 2
    return (_scalar_or_array(np.asarray(T / norm, dtype=float), k),
            _scalar_or_array(np.asarray(P / norm, dtype=float), k))


def garrick_efficiency(k, h0=0.0, theta0=0.0, phase=0.0, pivot=0.0):
    r"""Froude efficiency :math:`\eta = \bar T U / \bar{\mathcal P} = C_T / C_P` of
    :func:`garrick_coefficients` (pure heave: :math:`(F^2+G^2)/F`, 1 as k -> 0, 1/2 as
    k -> inf, Garrick 1936)."""
    ct, cp = garrick_coefficients(k, h0, theta0, phase, pivot)
    return ct / cp


def theodorsen_loads(k, h0=0.0, theta0=0.0, phase=0.0, pivot=0.0):
    r"""Theodorsen's (1935, NACA Report 496) unsteady lift and pitching moment of a flat plate,
    as complex amplitudes of their coefficients.

    Same motion and parameters as :func:`garrick_coefficients`, here with their actual size
    (h0 / c and theta0 in rad).  Returns :math:`\hat C_L, \hat C_M` such that

    .. math::

        C_L(t) = \frac{L}{\tfrac12\rho U^2 c} = \mathrm{Im}(\hat C_L e^{2\pi i f t}), \qquad
        C_M(t) = \frac{M}{\tfrac12\rho U^2 c^2} = \mathrm{Im}(\hat C_M e^{2\pi i f t}),

    i.e. :math:`C_L = |\hat C_L|\sin(2\pi ft + \arg\hat C_L)` on the motion's sine clock.  L is
    the lift, positive up (+z, panelsim's ``lift``); M the moment about the pivot, nose up
    (:func:`panelsim.flow.bem.pitching_moment`).  Theodorsen's force (down) and moment with
    :math:`Q = U\alpha + \dot h_T + b(\tfrac12 - a)\dot\alpha` are in
    :func:`_garrick_mean_loads`; pure heave gives
    :math:`L = -\pi\rho b^2\ddot h - 2\pi\rho U b C(k)\dot h`.
    """
    kk, kt, a, hT, _ = _general_motion(k, h0, theta0, phase, pivot)
    *_, P, M = _theodorsen_amplitudes(kt, a, hT, theta0, phase)
    # rho = U = b = 1: 1/2 rho U^2 c = 1, 1/2 rho U^2 c^2 = 2
    return _scalar_or_array(np.asarray(-P), k), _scalar_or_array(np.asarray(0.5 * M), k)


def theodorsen_lift(k, h0=0.0, theta0=0.0, phase=0.0, pivot=0.0):
    r"""Lift-coefficient amplitude and phase: :math:`C_L(t) = |C_L|\sin(2\pi ft + \psi)`
    (:func:`theodorsen_loads`); returns (|C_L|, psi in rad, in (-pi, pi])."""
    cl, _ = theodorsen_loads(k, h0, theta0, phase, pivot)
    return np.abs(cl), np.angle(cl)


# --------------------------------------------------------------------------------------------
# Wagner function
# --------------------------------------------------------------------------------------------
def _wagner_integrand(x, s):
    """exp(-x s) / (x^2 [(K0-K1)^2 + pi^2 (I0+I1)^2]) with exponentially scaled Bessels."""
    i0, i1 = special.i0e(x), special.i1e(x)
    k0, k1 = special.k0e(x), special.k1e(x)
    return np.exp(-x * (s + 2.0)) / (x * x * ((k0 - k1) ** 2 * np.exp(-4.0 * x)
                                               + np.pi**2 * (i0 + i1) ** 2))


def _wagner_scalar(s):
    if np.isnan(s):
        return np.nan
    if s < 0:
        return 0.0
    if np.isinf(s):
        return 1.0
    scale = 1.0 + s     # the integrand lives on x ~ 1/(1+s): integrate in u = x (1+s)
    val, _ = integrate.quad(lambda u: _wagner_integrand(u / scale, s) / scale, 0.0, np.inf,
                            epsabs=1e-13, epsrel=1e-11, limit=200)
    return 1.0 - val


def wagner_function(s):
    r"""Exact Wagner function :math:`\Phi(s)` (Wagner 1925): circulatory lift after a step change
    of angle of attack, divided by its final value, at s = U t / b semichords travelled.

    Computed by inverting the Laplace transform :math:`\bar\Phi(p) = C(p)/p`, where
    :math:`C(p) = K_1(p)/(K_0(p) + K_1(p))` is Theodorsen's function continued to the Laplace
    variable (:math:`C(k) = C(p = ik)`, since :math:`K_n(ik) \propto (-i)^{n+1}H_n^{(2)}(k)`).
    Closing the Bromwich contour around the branch cut on the negative real axis (pole at p = 0
    with residue C(0) = 1; on the cut, :math:`K_n(xe^{i\pi}) = (-1)^nK_n(x) - i\pi I_n(x)` and the
    Wronskian :math:`I_0K_1 + I_1K_0 = 1/x` simplify the jump) gives

    .. math::

        \Phi(s) = 1 - \int_0^\infty \frac{e^{-xs}\,dx}
                  {x^2\left[(K_0(x) - K_1(x))^2 + \pi^2 (I_0(x) + I_1(x))^2\right]},

    a positive, exponentially decaying, non-oscillatory integrand (evaluated with scaled Bessel
    functions and adaptive quadrature, absolute error < 1e-10).  The test suite checks it against
    the independent Fourier representation
    :math:`\Phi(s) = \tfrac12 + \tfrac2\pi\int_0^\infty \frac{F(k) - 1/2}{k}\sin(ks)\,dk`
    (Bisplinghoff, Ashley & Halfman, Aeroelasticity, sect. 5-6) built on :func:`theodorsen`.

    Parameters
    ----------
    s : float or array_like
        Distance travelled in semichords, U t / b.  ``s < 0`` gives 0 (before the step).

    Returns
    -------
    float or ndarray
        :math:`\Phi(s)`: :math:`\Phi(0) = 1/2`, :math:`\Phi(\infty) = 1`,
        :math:`\Phi(s) \approx 1 - 1/s` for large s (from :math:`C(p) \approx 1 + p\ln p`).
        Cost: one adaptive quadrature per distinct value of s (about 1 ms each).
    """
    ss = np.asarray(s, dtype=float)
    uniq, inv = np.unique(ss.ravel(), return_inverse=True)
    vals = np.array([_wagner_scalar(v) for v in uniq], dtype=float)
    out = vals[inv].reshape(ss.shape)
    return _scalar_or_array(out, s)


def wagner_jones(s):
    r"""R.T. Jones' (1938, NACA Report 681) two-exponential approximation of Wagner's function,

    .. math::

        \Phi(s) \approx 1 - 0.165\,e^{-0.0455 s} - 0.335\,e^{-0.3 s},

    s = U t / b.  It reproduces :math:`\Phi(0) = 1/2` and :math:`\Phi(\infty) = 1`; it differs from
    the exact function by at most about 0.0066 for 0 <= s <= 50 (and its exponential tail misses
    the exact algebraic approach :math:`1 - 1/s`).  ``s < 0`` gives 0.
    """
    ss = np.asarray(s, dtype=float)
    with np.errstate(over="ignore"):
        out = np.where(ss < 0, 0.0, 1.0 - 0.165 * np.exp(-0.0455 * ss) - 0.335 * np.exp(-0.3 * ss))
    return _scalar_or_array(np.asarray(out, dtype=float), s)
