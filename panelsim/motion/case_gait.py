"""The gait and section of a case (docs/method.md §3): from the case fields to a
:class:`panelsim.motion.gaits.Gait` and a :class:`panelsim.body.geometry.Section`, the A* that normalises the
coefficients, and the id suffix that tells new cases apart.

How the amplitude fields combine (both case dataclasses, the CLI and a sweep block):

* ``pitch_deg = None``, ``heave = 0``, ``pivot = 0``, no gait file: the seed.  ``A_star`` is the
  input, theta0 = asin(A*/2), :class:`panelsim.motion.kinematics.PitchKinematics` (bit for bit as before).
* ``pitch_deg = None`` otherwise (heave > 0 and/or pivot != 0): ``A_star`` is the target;
  theta0 is solved for (:func:`panelsim.motion.gaits.theta0_for_a_star`) on the continuous motion.
* ``pitch_deg`` given: theta0 = pitch_deg; ``A_star`` is ignored (A* comes from the motion).
* ``gait_file`` given: the file's one period is the motion, played at the case's frequency f
  (its time column is rescaled to the period 1/f); ``A_star``, ``heave``, ``pitch_deg`` and
  ``phase_deg`` are not used.
* ``phase_deg``: the pitch leads the heave, h = h0 c sin(2 pi f t),
  theta = theta0 sin(2 pi f t + phase); without heave it is ignored (the pitch starts at zero, as
  the seed's).
* DC < 1: the seed's burst envelope on top (:class:`panelsim.motion.gaits.Intermittent`,
  ``envelope_power``).

C_T and C_P are normalised by :func:`case_a_star` (the nominal A* of the un-enveloped motion;
exactly ``A_star`` for the seed), written to the output as ``A_star_actual``.
"""
from __future__ import annotations

import hashlib
import math
import os
from dataclasses import dataclass

from .gaits import (Gait, HeavePitch, Intermittent, Motion, Pitch, TabulatedGait, _check_finite,
                    _is_real, a_star_of_gait, check_pivot, theta0_for_a_star)
from ..errors import ParameterError
from .kinematics import PitchKinematics
from ..body.sections import make_section


def nominal_a_star(gait: Gait, chord):
    """A* used to normalise C_T and C_P: that of the un-enveloped motion (the seed normalises a
    burst-and-coast swimmer by its nominal A*, not the enveloped 0.98 of it; docs/method.md §3.1).
    The seed's PitchKinematics returns its A_star exactly."""
    if isinstance(gait, PitchKinematics):
        return float(gait.A_star)
    if isinstance(gait, Intermittent):
        return a_star_of_gait(gait.gait, chord)
    return a_star_of_gait(gait, chord)


def build_gait(f, chord, *, A_star=None, pitch_deg=None, heave=0.0, phase_deg=0.0, pivot=0.0,
               DC=1.0, envelope_m=9.0, envelope_power=1, gait_file=None) -> Gait:
    """The gait of a case, from the fields a user sets (CLI / dataclasses / workflow).

    f : Hz.  chord : m.  A_star : target peak-to-peak TE amplitude / c (theta0 solved for with
    :func:`theta0_for_a_star` on the continuous motion), or pitch_deg : theta0 in degrees; not
    both.  heave : h0 / c.  phase_deg : pitch leads heave, degrees.  pivot : x_p / c.
    DC, envelope_m, envelope_power : burst-and-coast (:class:`Intermittent`).  gait_file : a CSV
    of one period (:meth:`TabulatedGait.from_csv`; then f, A_star, pitch_deg, heave, phase_deg
    must be left unset / at their defaults: the file defines the motion).

    The seed's gait (A_star given, no heave, pivot 0, phase 0) returns
    :class:`panelsim.motion.kinematics.PitchKinematics` itself, so its numbers do not move.
    """
    if not _is_real(heave) or heave < 0:
        raise ParameterError("heave", heave, "[0, inf) (h0/c)")
    _check_finite("phase_deg", phase_deg, "a finite angle in degrees")
    check_pivot(pivot)
    if gait_file is not None:
        if A_star is not None or pitch_deg is not None or heave or phase_deg:
            raise ParameterError("gait_file", gait_file,
                                 "alone: A_star, pitch_deg, heave, phase_deg come from the file")
        base = TabulatedGait.from_csv(gait_file, pivot=pivot, chord=chord)
    else:
        if (A_star is None) == (pitch_deg is None):
            raise ParameterError("A_star", A_star, "exactly one of A_star and pitch_deg")
        if A_star is not None and heave == 0 and pivot == 0 and phase_deg == 0:
            return PitchKinematics(A_star, f, DC, envelope_m)
        phase = math.radians(phase_deg)
        if A_star is not None:
            theta0 = theta0_for_a_star(A_star, heave * chord, f, phase, pivot, chord)
        else:
            _check_finite("pitch_deg", pitch_deg, "a finite angle in degrees")
            theta0 = math.radians(pitch_deg)
        base = HeavePitch.from_amplitudes(heave * chord, theta0, f, phase, pivot)
    return base if DC == 1.0 else Intermittent(base, DC, envelope_m, envelope_power)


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
    actual (un-enveloped) motion, :func:`panelsim.motion.gaits.nominal_a_star`."""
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
