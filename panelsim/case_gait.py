"""The gait and section of a case (docs/method.md §6): from the case fields to a
:class:`panelsim.gaits.Gait` and a :class:`panelsim.geometry.Section`, the A* that normalises the
coefficients, and the id suffix that tells new cases apart.

How the amplitude fields combine (both case dataclasses, the CLI and a sweep block):

* ``pitch_deg = None``, ``heave = 0``, ``pivot = 0``, no gait file: the seed.  ``A_star`` is the
  input, theta0 = asin(A*/2), :class:`panelsim.kinematics.PitchKinematics` (bit for bit as before).
* ``pitch_deg = None`` otherwise (heave > 0 and/or pivot != 0): ``A_star`` is the target;
  theta0 is solved for (:func:`panelsim.gaits.theta0_for_a_star`) on the continuous motion.
* ``pitch_deg`` given: theta0 = pitch_deg; ``A_star`` is ignored (A* comes from the motion).
* ``gait_file`` given: the file's one period is the motion, played at the case's frequency f
  (its time column is rescaled to the period 1/f); ``A_star``, ``heave``, ``pitch_deg`` and
  ``phase_deg`` are not used.
* ``phase_deg``: the pitch leads the heave, h = h0 c sin(2 pi f t),
  theta = theta0 sin(2 pi f t + phase); without heave it is ignored (the pitch starts at zero, as
  the seed's).
* DC < 1: the seed's burst envelope on top (:class:`panelsim.gaits.Intermittent`,
  ``envelope_power``).

C_T and C_P are normalised by :func:`case_a_star` (the nominal A* of the un-enveloped motion;
exactly ``A_star`` for the seed), written to the output as ``A_star_actual``.
"""
from __future__ import annotations

import hashlib
import math
import os
from dataclasses import dataclass

from .errors import ParameterError
from .gaits import Gait, Intermittent, Motion, Pitch, TabulatedGait, build_gait, nominal_a_star
from .kinematics import PitchKinematics
from .sections import make_section


def is_seed_gait(case) -> bool:
    """True if the case's gait fields are the seed's: LE pitch from A_star, no heave, no file."""
    return (case.pitch_deg is None and case.heave == 0.0 and case.pivot == 0.0
            and case.gait_file is None and (case.envelope_power == 1 or case.DC == 1.0))


@dataclass(frozen=True)
class RescaledGait:
    """A periodic gait played with period ``T`` instead of its own: motion(t) = g(t0 + t r),
    r = T_g / T, so rates scale with r and accelerations with r^2."""

    gait: Gait
    T: float

    @property
    def pivot(self):
        return self.gait.pivot

    @property
    def T_burst(self):
        return self.T

    @property
    def T_cycle(self):
        return self.T

    def motion(self, t) -> Motion:
        r = self.gait.T_cycle / self.T
        m = self.gait.motion(self.gait._splines[0] + r * t if isinstance(self.gait, TabulatedGait)
                             else r * t)
        return Motion(m.h, r * m.h_dot, r * r * m.h_ddot, m.theta, r * m.theta_dot,
                      r * r * m.theta_ddot)


def case_gait(case) -> Gait:
    """The case's gait (see the module docstring for how the fields combine)."""
    cached = getattr(case, "_gait_cache", None)
    if cached is not None:
        return cached
    f, c = case.f, case.chord
    if case.gait_file is not None:
        base = RescaledGait(TabulatedGait.from_csv(case.gait_file, pivot=case.pivot,
                                                  chord=c), 1.0 / f)
        if case.DC == 1.0:
            return base
        return Intermittent(base, case.DC, case.envelope_m, case.envelope_power)
    if is_seed_gait(case):
        return PitchKinematics(case.A_star, f, case.DC, case.envelope_m)
    if (case.pitch_deg is None and case.heave == 0.0 and case.pivot == 0.0):
        # the seed's pitch with the other envelope power
        return Intermittent(Pitch(math.asin(0.5 * case.A_star), f), case.DC, case.envelope_m,
                            case.envelope_power)
    phase = case.phase_deg if case.heave > 0.0 else 0.0
    A_star = case.A_star if case.pitch_deg is None else None
    return build_gait(f, c, A_star=A_star, pitch_deg=case.pitch_deg, heave=case.heave,
                      phase_deg=phase, pivot=case.pivot, DC=case.DC, envelope_m=case.envelope_m,
                      envelope_power=case.envelope_power)


def case_a_star(case, gait=None) -> float:
    """A* normalising C_T and C_P: ``A_star`` for the seed gait, else the nominal A* of the
    actual (un-enveloped) motion, :func:`panelsim.gaits.nominal_a_star`."""
    gait = case_gait(case) if gait is None else gait
    return nominal_a_star(gait, case.chord)


#: below this peak-to-peak trailing-edge amplitude / chord a body counts as still: C_T and C_P
#: scale as 1 / A*^2, and the loads of a still body are the solver's round-off, so the
#: coefficients normalised by its own amplitude mean nothing (and A* = 0 divides by zero)
STILL_A_STAR = 1e-6


def is_still(case, gait=None) -> bool:
    """True if the case's motion leaves its trailing edge still (A* < :data:`STILL_A_STAR`):
    ``pitch_deg = 0`` without heave, a gait file of zeros, a pitch about the trailing edge."""
    return not case_a_star(case, gait) >= STILL_A_STAR


def check_moves(case, gait=None) -> None:
    """Raise ParameterError unless the body moves: a lone body (``run``, ``prescribed``, a sweep)
    that does not move has no amplitude-normalised coefficients. The error names what makes it
    still: the gait file, ``pitch_deg`` (zero without heave), ``pivot`` or ``heave``.  A still body
    in a school is allowed (panelsim.school): it is not refused there."""
    if not is_still(case, gait):
        return
    A = case_a_star(case, gait)
    if case.gait_file is not None:
        name, value = "gait_file", case.gait_file
    elif case.heave == 0.0 and case.pitch_deg is not None and case.pitch_deg == 0.0:
        name, value = "pitch_deg", case.pitch_deg
    elif case.heave == 0.0 and case.pivot != 0.0:
        name, value = "pivot", case.pivot
    else:
        name, value = "heave", case.heave
    raise ParameterError(name, value, f"a gait that moves the trailing edge (this one gives "
                         f"A* = {A:.3g} < {STILL_A_STAR:g}): a lone body that does not move has no "
                         "amplitude-normalised C_T, C_P (a still body may run in a school)")


def case_section(case):
    """The case's panelled section (``thickness`` is used by the teardrop only)."""
    return make_section(case.section, case.N, case.chord, case.thickness,
                        case.collocation_inset)


def gait_id_suffix(case) -> str:
    """Readable id piece telling a case's gait and section apart from the seed's: '' for the
    seed's fields, else e.g. ``_h0.200_ph90.0_th10.00_xp0.250_naca0012`` (heave h0/c, phase
    (only with heave), pitch amplitude in degrees (only when given), pivot, section,
    ``_ep2`` for envelope_power 2, ``_gait-<name>-<hash of the file's bytes>``)."""
    parts = []
    if case.gait_file is not None:
        with open(case.gait_file, "rb") as fh:
            digest = hashlib.sha1(fh.read()).hexdigest()[:8]
        stem = os.path.splitext(os.path.basename(case.gait_file))[0]
        parts.append(f"gait-{stem}-{digest}")
    if case.heave > 0.0:
        parts.append(f"h{case.heave:.3f}")
        parts.append(f"ph{case.phase_deg:.1f}")
    if case.pitch_deg is not None:
        parts.append(f"th{case.pitch_deg:.2f}")
    if case.pivot != 0.0:
        parts.append(f"xp{case.pivot:.3f}")
    if case.section != "teardrop":
        parts.append(case.section)
    if case.envelope_power != 1:
        parts.append(f"ep{case.envelope_power}")
    return "".join("_" + p for p in parts)
