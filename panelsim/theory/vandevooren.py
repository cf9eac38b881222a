r"""Exact steady potential flow about a Van de Vooren airfoil (Van de Vooren & de Jong 1970; Katz &
Plotkin, *Low-Speed Aerodynamics*, 2nd ed., sect. 6.7), used to verify the panel method
(docs/method.md §11).  Re-exported by :mod:`panelsim.theory`.
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import ParameterError


def _scalar_or_array(x, like):
    """Return a 0-d result as a numpy scalar, otherwise the array."""
    return x[()] if np.ndim(like) == 0 else x


# --------------------------------------------------------------------------------------------
# Van de Vooren airfoil
# --------------------------------------------------------------------------------------------
def _vdv_check(epsilon, tau_deg, chord):
    if not (isinstance(epsilon, (int, float, np.floating, np.integer)) and 0.0 <= epsilon < 1.0):
        raise ParameterError("epsilon", epsilon, "[0, 1)")
    if not (isinstance(tau_deg, (int, float, np.floating, np.integer)) and 0.0 <= tau_deg < 180.0):
        raise ParameterError("tau_deg", tau_deg, "[0, 180) degrees")
    if not (isinstance(chord, (int, float, np.floating, np.integer))
            and math.isfinite(chord) and chord > 0):
        raise ParameterError("chord", chord, "(0, inf)")


def _vdv_params(epsilon, tau_deg, chord):
    """Map exponent kappa = 2 - tau/pi and circle radius a for chord c (Katz & Plotkin 6.7)."""
    kap = 2.0 - tau_deg / 180.0
    l = 0.5 * chord
    a = l * (1.0 + epsilon) ** (kap - 1.0) / 2.0 ** (kap - 1.0)
    return kap, a


def _vdv_check_count(name, n):
    if isinstance(n, bool) or int(n) != n or n < 4 or n % 2:
        raise ParameterError(name, n, "even integers >= 4")
    return int(n)


def _vdv_upper(theta, epsilon, kap, a):
    """Circle-plane polar pieces for theta in [0, pi] (upper surface; theta = 0 is the TE).

    zeta = a e^{i theta};  zeta - a = r1 e^{i t1},  zeta - eps a = r2 e^{i t2}, with the continuous
    branches t1 = (theta + pi)/2 and t2 in [0, pi].
    """
    r1 = 2.0 * a * np.sin(0.5 * theta)
    t1 = 0.5 * (theta + np.pi)
    r2 = a * np.sqrt(1.0 - 2.0 * epsilon * np.cos(theta) + epsilon**2)
    t2 = np.arctan2(np.sin(theta), np.cos(theta) - epsilon)
    return r1, t1, r2, t2


def _vdv_circle_angles(n):
    """Circle angles of the nodes, TE (2 pi) -> lower -> LE (pi) -> upper -> TE (0)."""
    j = np.arange(n + 1)
    return 2.0 * np.pi * (1.0 - j / n)


def vandevooren_nodes(N, epsilon, tau_deg, chord=1.0):
    r"""Nodes on the exact Van de Vooren airfoil contour.

    Conformal map (Van de Vooren & de Jong 1970; Katz & Plotkin sect. 6.7) of the circle
    :math:`\zeta = a e^{i\theta}`:

    .. math::

        z = \frac{(\zeta - a)^\kappa}{(\zeta - \epsilon a)^{\kappa - 1}} + c, \qquad
        \kappa = 2 - \tau/\pi, \qquad a = \frac{c}{2}\,\frac{(1+\epsilon)^{\kappa-1}}{2^{\kappa-1}},

    which puts the trailing edge (:math:`\zeta = a`) at (c, 0) and the leading edge
    (:math:`\zeta = -a`) at (0, 0) exactly (the map without the shift sends them to 0 and -c).
    Powers are taken on the branches continuous along the contour (see :func:`_vdv_upper`).
    The section is symmetric; the lower surface is the mirror image of the upper one.

    Parameters
    ----------
    N : int
        Number of panels (even); N/2 per surface.
    epsilon : float
        Thickness parameter, 0 <= epsilon < 1 (thickness/chord is 0.130 for epsilon = 0.1,
        tau = 0, and 0.144 for epsilon = 0.05, tau = 18 deg).
    tau_deg : float
        Trailing-edge angle in degrees, 0 <= tau < 180.
    chord : float, optional
        Chord c.

    Returns
    -------
    x, z : ndarray, shape (N+1,)
        Node coordinates in the body frame (LE at the origin, TE at (c, 0), upper surface
        z > 0), ordered TE -> lower surface -> LE -> upper surface -> TE; the first and last
        nodes are exactly (c, 0), node N/2 is exactly (0, 0).  Nodes are uniform in the circle
        angle :math:`\theta_j = 2\pi(1 - j/N)`, which clusters them at both edges.
    """
    N = _vdv_check_count("N", N)
    _vdv_check(epsilon, tau_deg, chord)
    kap, a = _vdv_params(epsilon, tau_deg, chord)
    theta = _vdv_circle_angles(N)
    half = N // 2
    th_up = theta[half:]                               # pi -> 0
    r1, t1, r2, t2 = _vdv_upper(th_up, epsilon, kap, a)
    mag = r1**kap / r2 ** (kap - 1.0)
    ph = kap * t1 - (kap - 1.0) * t2
    xu = mag * np.cos(ph) + chord
    zu = mag * np.sin(ph)
    xu[0], zu[0] = 0.0, 0.0                            # LE, exactly
    xu[-1], zu[-1] = float(chord), 0.0                 # TE, exactly
    x = np.concatenate([xu[::-1][:-1], xu])            # lower (mirror) then upper
    z = np.concatenate([-zu[::-1][:-1], zu])
    return x, z


def vandevooren_surface_cp(epsilon, tau_deg, alpha_deg, n_points=400, chord=1.0):
    r"""Exact surface velocity and pressure coefficient on a Van de Vooren airfoil.

    Steady potential flow, free stream :math:`U(\cos\alpha, \sin\alpha)` relative to the airfoil,
    Kutta condition at the trailing edge.  In the circle plane the complex potential is
    :math:`W = U(\zeta e^{-i\alpha} + a^2 e^{i\alpha}/\zeta) + i\Gamma\ln\zeta/(2\pi)` with the
    Kutta circulation :math:`\Gamma = 4\pi a U\sin\alpha` (clockwise), so on the circle
    :math:`-i\zeta\,dW/d\zeta = 2aU[\sin(\theta - \alpha) + \sin\alpha]`.  The physical velocity is
    :math:`(dW/d\zeta)/(dz/d\zeta)` with

    .. math::

        \frac{dz}{d\zeta} = (\zeta - a)^{\kappa-1}(\zeta - \epsilon a)^{-\kappa}
                            \left[\zeta + a(\kappa - 1 - \kappa\epsilon)\right]

    (Katz & Plotkin sect. 6.7).  Far from the body :math:`dz/d\zeta \to 1`, so U and alpha are the
    same in both planes.

    Parameters
    ----------
    epsilon, tau_deg : float
        Section parameters (see :func:`vandevooren_nodes`).
    alpha_deg : float
        Angle of attack in degrees (positive -> positive lift, +z).
    n_points : int, optional
        Even number of intervals; the solution is returned at the ``n_points + 1`` nodes of
        ``vandevooren_nodes(n_points, ...)`` (same ordering, TE at both ends).
    chord : float, optional
        Chord c.

    Returns
    -------
    dict
        ``x``, ``z``: node coordinates; ``theta``: circle-plane angles; ``speed``: surface speed
        q/U (>= 0); ``ut``: tangential velocity / U, positive in the direction of increasing
        index (TE -> lower -> LE -> upper -> TE); ``cp``: :math:`1 - (q/U)^2`.  At the TE the
        speed is 0 for tau > 0 and :math:`(1 - \epsilon)\cos\alpha` for the cusped tau = 0
        (the analytic limits).
    """
    n_points = _vdv_check_count("n_points", n_points)
    _vdv_check(epsilon, tau_deg, chord)
    if not (isinstance(alpha_deg, (int, float, np.floating, np.integer)) and math.isfinite(alpha_deg)):
        raise ParameterError("alpha_deg", alpha_deg, "a finite angle in degrees")
    x, z = vandevooren_nodes(n_points, epsilon, tau_deg, chord)
    kap, a = _vdv_params(epsilon, tau_deg, chord)
    alpha = math.radians(alpha_deg)
    theta = _vdv_circle_angles(n_points)
    # |dz/dzeta| from the polar pieces: symmetric in theta -> 2 pi - theta, use the upper branch
    th_u = np.where(theta > np.pi, 2.0 * np.pi - theta, theta)
    r1, t1, r2, t2 = _vdv_upper(th_u, epsilon, kap, a)
    zeta_u = a * np.exp(1j * th_u)
    with np.errstate(divide="ignore", invalid="ignore"):
        dzdzeta = np.abs(r1 ** (kap - 1.0) * r2 ** (-kap) * (zeta_u + a * (kap - 1.0 - kap * epsilon)))
        ut = 2.0 * (np.sin(theta - alpha) + np.sin(alpha)) / dzdzeta
    te_speed = (1.0 - epsilon) * math.cos(alpha) if tau_deg == 0 else 0.0
    ut[0], ut[-1] = -te_speed, te_speed
    speed = np.abs(ut)
    return {"x": x, "z": z, "theta": theta, "speed": speed, "ut": ut, "cp": 1.0 - speed**2}


def vandevooren_cl(epsilon, tau_deg, alpha_deg):
    r"""Exact lift coefficient of a Van de Vooren airfoil (chord-based).

    Kutta-Joukowski, :math:`L = \rho U\Gamma` with :math:`\Gamma = 4\pi a U\sin\alpha`:

    .. math::

        C_l = \frac{8\pi a}{c}\sin\alpha
            = 2\pi\sin\alpha\;2^{2-\kappa}(1+\epsilon)^{\kappa-1}, \qquad \kappa = 2 - \tau/\pi,

    which reduces to the flat-plate :math:`2\pi\sin\alpha` for epsilon = tau = 0.

    Parameters
    ----------
    epsilon, tau_deg : float
        Section parameters (see :func:`vandevooren_nodes`).
    alpha_deg : float or array_like
        Angle of attack in degrees.

    Returns
    -------
    float or ndarray
    """
    _vdv_check(epsilon, tau_deg, 1.0)
    kap, a = _vdv_params(epsilon, tau_deg, 1.0)
    al = np.radians(np.asarray(alpha_deg, dtype=float))
    return _scalar_or_array(np.asarray(8.0 * np.pi * a * np.sin(al)), alpha_deg)
