"""Sections by name: the teardrop (default), Van de Vooren and NACA 4-digit (docs/method.md §2, §3).

NACA 4-digit 'MPTT' (Abbott & von Doenhoff, *Theory of Wing Sections*, 1959, sect. 6.4): maximum
camber M % of the chord at P tenths of the chord from the leading edge, thickness TT % of the
chord.  Half-thickness

    y_t = 5 t c [0.2969 sqrt(x/c) - 0.1260 (x/c) - 0.3516 (x/c)^2 + 0.2843 (x/c)^3 - 0.1036 (x/c)^4]

with the **closed-trailing-edge variant** of the last coefficient (-0.1036 instead of the
original -0.1015, which leaves a blunt TE of 0.21 % of t c): the coefficients then sum to zero, so
the TE is sharp, as the Kutta condition and the teardrop expect.  Mean line
y_c = (m/p^2)(2 p x - x^2) for x < p c, (m/(1-p)^2)((1 - 2p) + 2 p x - x^2) behind it
(x in chords); the surfaces are offset normal to it, x_u,l = x_c -+ y_t sin(psi),
z_u,l = y_c +- y_t cos(psi), tan(psi) = dy_c/dx.

Nodes are cosine-spaced in the mean-line x, x = (c/2)(1 - cos beta), beta uniform, N/2 panels per
surface; node order and normals are those of :func:`panelsim.body.geometry.teardrop`
(TE -> lower -> LE -> upper -> TE, first and last node exactly (c, 0), node N/2 exactly (0, 0)).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError
from .geometry import Section, panel_section, teardrop, vandevooren
from ..params import SECTION_NAMES, check_panel_count, check_section_name, naca_digits  # noqa: F401

NACA_THICKNESS_COEFFS = (0.2969, -0.1260, -0.3516, 0.2843, -0.1036)   # closed trailing edge


@dataclass(frozen=True)
class Naca4:
    """A NACA 4-digit section: max camber m and its position p (fractions of the chord), thickness
    t (fraction of the chord)."""

    m: float
    p: float
    t: float

    @property
    def code(self):
        return f"naca{round(100 * self.m):d}{round(10 * self.p):d}{round(100 * self.t):02d}"

    def half_thickness(self, x, chord=1.0):
        """y_t at chordwise x (m), m (closed-TE coefficients)."""
        xc = np.clip(np.asarray(x, dtype=float) / chord, 0.0, 1.0)
        a0, a1, a2, a3, a4 = NACA_THICKNESS_COEFFS
        return 5.0 * self.t * chord * (a0 * np.sqrt(xc) + xc * (a1 + xc * (a2 + xc * (a3 + xc * a4))))

    def camber(self, x, chord=1.0):
        """Mean line y_c (m) and its slope dy_c/dx at chordwise x (m)."""
        xc = np.asarray(x, dtype=float) / chord
        m, p = self.m, self.p
        if m == 0.0:
            z = np.zeros_like(xc)
            return z, z.copy()
        front = xc < p
        yc = np.where(front, m / p**2 * (2 * p * xc - xc**2),
                      m / (1 - p) ** 2 * ((1 - 2 * p) + 2 * p * xc - xc**2))
        dyc = np.where(front, 2 * m / p**2 * (p - xc), 2 * m / (1 - p) ** 2 * (p - xc))
        return chord * yc, dyc


def parse_naca(name, param="section"):
    """'nacaMPTT' (case-insensitive) -> :class:`Naca4`; ParameterError (naming ``param``) if
    malformed (the name's grammar: :func:`panelsim.params.naca_digits`)."""
    M, P, TT = naca_digits(name, param)
    return Naca4(m=M / 100.0, p=P / 10.0, t=TT / 100.0)


def naca4_nodes(N, naca: Naca4, chord=1.0, return_stations=False):
    """Nodes (x, z), shape (N+1,), of a NACA 4-digit section (order as the teardrop).

    ``return_stations=True`` also returns the mean-line x of every node (same order)."""
    check_panel_count(N)
    half = N // 2
    beta = np.linspace(0.0, np.pi, half + 1)
    xc = 0.5 * chord * (1.0 - np.cos(beta))            # LE -> TE
    xc[-1] = chord
    yt = naca.half_thickness(xc, chord)
    yt[0] = yt[-1] = 0.0                                # exact LE point and sharp TE
    yc, dyc = naca.camber(xc, chord)
    yc[0] = yc[-1] = 0.0
    psi = np.arctan(dyc)
    xu, zu = xc - yt * np.sin(psi), yc + yt * np.cos(psi)
    xl, zl = xc + yt * np.sin(psi), yc - yt * np.cos(psi)
    x = np.concatenate([xl[::-1], xu[1:]])
    z = np.concatenate([zl[::-1], zu[1:]])
    if return_stations:
        return x, z, np.concatenate([xc[::-1], xc[1:]])
    return x, z


def naca4(N, code="naca0012", chord=1.0, collocation_inset=0.15) -> Section:
    """A panelled NACA 4-digit section; collocation points inset by ``collocation_inset`` of the
    local half-thickness along the inward normal (docs/method.md §2).

    The local half-thickness is y_t at the mean-line station midway between the panel's two
    nodes: on a cambered section the surface x near the LE differs from the mean-line x (it can
    be < 0), and y_t(surface x) would put the collocation point on the surface there.
    """
    naca = code if isinstance(code, Naca4) else parse_naca(code)
    x, z, xc = naca4_nodes(N, naca, chord, return_stations=True)
    h_mid = naca.half_thickness(0.5 * (xc[:-1] + xc[1:]), chord)
    return panel_section(x, z, chord, lambda xm: h_mid, collocation_inset)


def make_section(name, N, chord, thickness=0.1, collocation_inset=0.15, epsilon=0.05,
                 tau_deg=18.0, param="section") -> Section:
    """A section by name: 'teardrop' (thickness b/c), 'vandevooren' (epsilon, tau_deg) or
    'nacaMPTT' (thickness from the code; ``thickness`` is ignored).  Errors name ``param``."""
    key = str(name).strip().lower()
    if key == "teardrop":
        return teardrop(N, chord, thickness, collocation_inset)
    if key == "vandevooren":
        return vandevooren(N, epsilon, tau_deg, chord, collocation_inset)
    if key.startswith("naca"):
        return naca4(N, parse_naca(key, param), chord, collocation_inset)
    raise ParameterError(param, name, SECTION_NAMES)
