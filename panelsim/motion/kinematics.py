"""Pitching kinematics about the leading edge: continuous and burst-and-coast (seed eqs. signal,
smoothing; docs/method.md §3.1).  This is the seed's gait; other gaits (heave, any pivot, combined
heave-pitch, user-defined) are in :mod:`panelsim.motion.gaits`, and PitchKinematics is one of them
(``PitchKinematics(...).motion(t)``; equal to ``Intermittent(Pitch(theta0, f), DC, m)`` to
round-off, see :meth:`PitchKinematics.as_gait`).

Within each cycle, t_hat = (t mod T_cycle) / T_burst; burst for 0 <= t_hat <= 1, coast after.
theta = y_s(t_hat) * theta_0 * sin(2 pi t_hat), with y_s = -tanh(m t_hat) tanh(m (t_hat - 1))
for DC < 1 and y_s = 1 for DC = 1. theta_0 = asin(A*/2). theta is nose-up positive.

With the seed's envelope theta and theta_dot are continuous at the junctions; theta_ddot has a
finite jump there (4 pi m tanh(m) theta_0 / T_burst^2 at the start of a burst).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..params import check_range
from .gaits import Intermittent, Motion, Pitch, burst_envelope


@dataclass(frozen=True)
class PitchKinematics:
    """theta(t) = y_s theta_0 sin(2 pi f t) over the burst, 0 over the coast."""

    A_star: float
    f: float
    DC: float = 1.0
    envelope_m: float = 9.0

    def __post_init__(self):
        for name in ("A_star", "f", "DC", "envelope_m"):
            check_range(name, getattr(self, name))

    @property
    def theta0(self) -> float:
        return math.asin(0.5 * self.A_star)

    @property
    def T_burst(self) -> float:
        return 1.0 / self.f

    @property
    def T_cycle(self) -> float:
        return self.T_burst / self.DC

    pivot = 0.0      # pitches about the leading edge (gaits.Gait protocol)

    def as_gait(self):
        """The same motion built from the composable parts of :mod:`panelsim.motion.gaits`."""
        return Intermittent(Pitch(self.theta0, self.f), self.DC, self.envelope_m)

    def motion(self, t):
        """The :class:`panelsim.motion.gaits.Motion` at t: this pitch (bit-identical to ``self(t)``)
        and no heave."""
        th, thd, thdd = self(t)
        z = np.zeros(np.shape(th))
        return Motion(z, z, z, th, thd, thdd)

    def __call__(self, t):
        """Return (theta, theta_dot, theta_ddot) at time(s) t (s): rad, rad/s, rad/s^2."""
        t = np.asarray(t, dtype=float)
        Tb = self.T_burst
        w = 2.0 * math.pi
        if self.DC == 1.0:
            ph = w * t / Tb
            th0 = self.theta0
            return (th0 * np.sin(ph), th0 * w / Tb * np.cos(ph), -th0 * (w / Tb) ** 2 * np.sin(ph))
        th = np.mod(t, self.T_cycle) / Tb
        y, y1, y2 = burst_envelope(th, self.envelope_m)
        s, c = np.sin(w * th), np.cos(w * th)
        g = y * s
        g1 = y1 * s + y * w * c
        g2 = y2 * s + 2.0 * y1 * w * c - y * w * w * s
        burst = th <= 1.0
        th0 = self.theta0
        return (np.where(burst, th0 * g, 0.0), np.where(burst, th0 * g1 / Tb, 0.0),
                np.where(burst, th0 * g2 / Tb ** 2, 0.0))
