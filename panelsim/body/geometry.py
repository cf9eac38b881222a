"""Body sections, panelling and collocation points (body frame: LE at the origin, chord along +x).

Node order is TE -> lower surface -> LE -> upper surface -> TE (first and last nodes are the TE),
so the panel normal (tangent rotated +90 degrees, see kernels.py) points out of the body.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..params import check_panel_count, check_range


@dataclass(frozen=True)
class Section:
    """A panelled closed section in its body frame.

    Attributes
    ----------
    x, z : (N+1,) nodes, m.
    cx, cz : (N,) collocation points (panel midpoints moved inward along the normal), m.
    mx, mz : (N,) panel midpoints, m.
    tx, tz, nx, nz : (N,) unit tangents and outward normals.
    length : (N,) panel lengths, m.
    chord : m.
    """

    x: np.ndarray
    z: np.ndarray
    cx: np.ndarray
    cz: np.ndarray
    mx: np.ndarray
    mz: np.ndarray
    tx: np.ndarray
    tz: np.ndarray
    nx: np.ndarray
    nz: np.ndarray
    length: np.ndarray
    chord: float

    @property
    def n_panels(self) -> int:
        return self.length.shape[0]

    def te_bisector(self):
        """Unit vector along the bisector of the upper and lower TE surfaces, pointing downstream."""
        lower = np.array([self.x[0] - self.x[1], self.z[0] - self.z[1]])  # from lower node to TE
        upper = np.array([self.x[-1] - self.x[-2], self.z[-1] - self.z[-2]])
        b = lower / np.linalg.norm(lower) + upper / np.linalg.norm(upper)
        return b / np.linalg.norm(b)


def teardrop_half_thickness(x, chord, thickness):
    """Half-thickness of the teardrop (Marais et al. 2012; docs/method.md §2) at chordwise x, m.

    A semicircle of diameter b = thickness * chord centred at (b/2, 0), then straight lines from
    (b/2, +-b/2) to the sharp trailing edge (chord, 0).
    """
    b = thickness * chord
    r = 0.5 * b
    x = np.asarray(x, dtype=float)
    nose = np.sqrt(np.clip(r * r - (x - r) ** 2, 0.0, None))
    tail = r * (chord - x) / (chord - r)
    return np.where(x <= r, nose, np.clip(tail, 0.0, None))


def teardrop_nodes(N, chord=0.07, thickness=0.1):
    """Nodes of the teardrop, N/2 panels per surface, cosine-spaced in x (docs/method.md §2)."""
    check_panel_count(N)
    check_range("thickness", thickness)
    half = N // 2
    beta = np.linspace(0.0, np.pi, half + 1)
    xs = 0.5 * chord * (1.0 - np.cos(beta))           # LE -> TE
    zs = teardrop_half_thickness(xs, chord, thickness)
    zs[-1] = 0.0
    # TE -> lower -> LE -> upper -> TE
    x = np.concatenate([xs[::-1], xs[1:]])
    z = np.concatenate([-zs[::-1], zs[1:]])
    return x, z


def panel_section(x, z, chord, half_thickness_at=None, collocation_inset=0.15):
    """Build a :class:`Section` from nodes.

    ``half_thickness_at(x_mid) -> (N,)`` gives the local half-thickness for the collocation
    inset (seed: 15 % of the body half-thickness at the element centre); by default |z_mid|.
    """
    x = np.ascontiguousarray(x, dtype=float)
    z = np.ascontiguousarray(z, dtype=float)
    dx, dz = np.diff(x), np.diff(z)
    length = np.hypot(dx, dz)
    tx, tz = dx / length, dz / length
    nx, nz = -tz, tx
    mx, mz = 0.5 * (x[:-1] + x[1:]), 0.5 * (z[:-1] + z[1:])
    h = np.abs(mz) if half_thickness_at is None else half_thickness_at(mx)
    inset = collocation_inset * h
    return Section(x=x, z=z, cx=mx - inset * nx, cz=mz - inset * nz, mx=mx, mz=mz,
                   tx=tx, tz=tz, nx=nx, nz=nz, length=length, chord=float(chord))


def teardrop(N=150, chord=0.07, thickness=0.1, collocation_inset=0.15) -> Section:
    """The seed's teardrop hydrofoil, panelled."""
    x, z = teardrop_nodes(N, chord, thickness)
    return panel_section(x, z, chord, lambda xm: teardrop_half_thickness(xm, chord, thickness),
                         collocation_inset)


def vandevooren(N=150, epsilon=0.05, tau_deg=18.0, chord=1.0, collocation_inset=0.15) -> Section:
    """Van de Vooren airfoil with nodes on the exact conformal-map contour (verification)."""
    from ..theory.linear import vandevooren_nodes

    check_panel_count(N)
    check_range("epsilon", epsilon)
    check_range("tau_deg", tau_deg)
    x, z = vandevooren_nodes(N, epsilon, tau_deg, chord)
    return panel_section(x, z, chord, None, collocation_inset)


def to_inertial(xb, zb, x_le, z_le, theta):
    """Map body-frame points to the inertial frame: pitch theta (nose up positive) about the LE.

    (To pitch about another body point, pass body coordinates relative to it and its inertial
    position, as :meth:`panelsim.flow.bem.BodyPose.place` does for the pivot.)

    The body swims toward -x, so nose-up means the TE moves to -z:
    x = x_le + xb cos(theta) + zb sin(theta),  z = z_le - xb sin(theta) + zb cos(theta).
    """
    c, s = np.cos(theta), np.sin(theta)
    return x_le + xb * c + zb * s, z_le - xb * s + zb * c


def rotate(vx, vz, theta):
    """Rotate body-frame vectors into the inertial frame (same rotation as :func:`to_inertial`)."""
    c, s = np.cos(theta), np.sin(theta)
    return vx * c + vz * s, -vx * s + vz * c


def points_inside(px, pz, bx, bz):
    """Boolean mask of points inside the closed polygon (bx, bz) (even-odd rule)."""
    inside = np.zeros(px.shape, dtype=bool)
    n = bx.shape[0] - 1
    for j in range(n):
        x1, z1, x2, z2 = bx[j], bz[j], bx[j + 1], bz[j + 1]
        crosses = (z1 > pz) != (z2 > pz)
        with np.errstate(divide="ignore", invalid="ignore"):
            xint = x1 + (pz - z1) * (x2 - x1) / (z2 - z1)
        inside ^= crosses & (px < xint)
    return inside
