"""Case parameters (frozen dataclasses) and the one table of allowed ranges.

* :data:`RANGES` holds every numeric range a user can hit, :data:`CHOICES` every string set.
* :class:`Numerics` holds the numerical settings: each field's type, default and help text are
  defined there once. The numerical fields every case carries (:data:`CASE_NUMERICS`) are derived
  from it (``_CaseNumerics``), and so are the CLI's numerics flags (``panelsim.cli``).
* Every field of every case dataclass is checked at construction, for type and range
  (:func:`check_value`): integers are integers (``numpy`` integers too, not ``24.5``, ``True`` or
  NaN), booleans are booleans, strings come from their allowed set, reals are real and finite
  (not ``'0.4'``, not ``True``). Values are normalised to ``int``/``float``/``bool`` so that
  :meth:`as_dict` (the case identity written to every output) does not depend on how a value was
  spelled. Cross-field checks reject settings with which no run can succeed
  (:func:`check_can_converge` for settings that cannot reach steady state). Every failure is a
  :class:`~panelsim.errors.ParameterError` naming the field and its allowed values.

The bounds are what is physically and numerically meaningful, generous around every value the
seed study and the tests use (docs/method.md §2.7, §2.11).
"""
from __future__ import annotations

import dataclasses
import math
import os
import numbers
from dataclasses import dataclass, field

import numpy as np

from .errors import ParameterError

# name -> (low, high, low_inclusive, high_inclusive, description)
RANGES = {
    "A_star": (0.0, 2.0, False, False, "peak-to-peak trailing-edge amplitude / chord"),
    "k": (0.0, 100.0, False, True, "reduced frequency f c / U"),
    "U": (1e-6, 1e4, True, True, "free-stream (towing) speed, m/s"),
    "DC": (0.0, 1.0, False, True, "duty cycle T_burst / T_cycle"),
    "f": (1e-6, 1e4, True, True, "pitching frequency in the burst, Hz"),
    "Li": (0.0, 100.0, False, True, "Lighthill number C_D S_wp"),
    "thickness": (0.0, 0.5, False, True, "thickness-to-chord ratio b/c"),
    "delta": (1e-4, 1.0, True, True, "Krasny core size / chord"),
    "chord": (1e-4, 1e3, True, True, "chord, m"),
    "rho": (1e-3, 1e5, True, True, "fluid density, kg/m^3"),
    "m_star": (1e-3, 1e4, True, True, "mass ratio m / (rho S_p c)"),
    "S_wp": (0.0, 1e3, False, True, "wetted-area ratio S_w / S_p"),
    "u0": (0.0, 1e4, False, True, "initial swimming speed, m/s"),
    "N": (8, 4000, True, True, "body panels (even)"),
    "n_cycles": (1, 100000, True, True, "number of cycles"),
    "max_cycles": (1, 100000, True, True, "cycle limit"),
    "steady_cycles": (1, 100, True, True, "consecutive cycles that must meet the tolerance"),
    "min_cycles": (1, 100000, True, True, "cycles before steady state may be declared"),
    "N_step": (8, 100000, True, True, "time steps per burst period"),
    "te_panel_factor": (0.0, 10.0, False, True, "trailing-edge panel length / (U dt)"),
    "collocation_inset": (0.0, 1.0, True, False, "collocation inset / local half-thickness"),
    "envelope_m": (0.0, 1e3, False, True, "tanh envelope sharpness m"),
    "tolerance": (0.0, 1.0, False, False, "steady-state tolerance on |C_T,net|"),
    "alpha_deg": (-30.0, 30.0, True, True, "angle of attack, degrees"),
    "epsilon": (0.0, 0.5, False, False, "Van de Vooren thickness parameter"),
    "tau_deg": (0.0, 90.0, False, False, "Van de Vooren trailing-edge angle, degrees"),
    "freeze_distance": (0.0, math.inf, False, False, "far-wake freeze distance / chord"),
    "tree_theta": (0.0, 1.0, False, False, "treecode opening criterion"),
    "tree_order": (2, 40, True, True, "multipole / local expansion terms"),
    "tree_near_cutoff": (0.0, math.inf, True, False, "exact-kernel radius / delta, wake targets"),
    "tree_body_cutoff": (0.0, math.inf, True, False, "exact-kernel radius / delta, body targets"),
    "merge_spacing": (0.0, 2.0, True, True, "wake-merge run extent / delta (0: off)"),
    # other gaits (docs/method.md §6)
    "heave": (0.0, 2.0, True, True, "heave amplitude h0 / chord"),
    "phase_deg": (-360.0, 360.0, True, True, "phase by which the pitch leads the heave, degrees"),
    "pivot": (-0.5, 1.5, True, True, "pitch axis x_p / chord from the leading edge"),
    "envelope_power": (1, 2, True, True, "power of the burst envelope (1: the seed's)"),
}

#: ranges of the optional reals (None allowed: "not given"), same layout as RANGES
OPTIONAL_RANGES = {
    "pitch_deg": (-89.0, 89.0, True, True, "pitch amplitude theta0, degrees (None: from A_star)"),
}

#: names whose values must be integers (the dataclass fields say so too; check_range needs it)
INTEGERS = frozenset({"N", "N_step", "n_cycles", "max_cycles", "steady_cycles", "min_cycles",
                      "tree_order", "envelope_power"})
#: names whose values must be even
EVEN = frozenset({"N"})
#: string-valued settings -> allowed values
CHOICES = {
    "wake_method": ("fast", "direct"),
    "acceleration": ("none", "newton"),
    # open-ended: any NACA 4-digit code (checked by panelsim.sections.check_section_name)
    "section": ("teardrop", "vandevooren", "nacaMPTT"),
}
#: u0 may also be this word (Garrick-based starting speed, panelsim.swimmer.scaling_initial_speed)
U0_WORDS = ("scaling",)

#: the Numerics fields every case carries (tree_near_cutoff too; the other tree settings stay at
#: their Numerics defaults)
CASE_NUMERICS = ("N", "N_step", "delta", "te_panel_factor", "collocation_inset", "rollup",
                 "wake_method", "freeze_distance", "merge_spacing", "tree_near_cutoff")


def describe_range(name):
    """The allowed values of ``name``, e.g. ``(0, 1]`` or ``even integers in [8, 4000]``."""
    lo, hi, lo_inc, hi_inc, _ = RANGES[name] if name in RANGES else OPTIONAL_RANGES[name]
    left = "[" if lo_inc else "("
    right = "]" if hi_inc else ")"
    interval = f"{left}{lo:g}, {hi:g}{right}"
    if name in EVEN:
        return f"even integers in {interval}"
    if name in INTEGERS:
        return f"integers in {interval}"
    return interval


def describe(name):
    """Allowed values of any checked name (range, choice set, u0 words, booleans)."""
    if name == "u0":
        return f"a speed in {describe_range('u0')} m/s or " + " or ".join(map(repr, U0_WORDS))
    if name == "gait_file":
        return "a CSV file with columns t (s), theta (deg), h (m) over one period"
    if name in CHOICES:
        return " or ".join(map(repr, CHOICES[name]))
    if name in RANGES:
        return describe_range(name)
    if name in OPTIONAL_RANGES:
        return f"{describe_range(name)} or None"
    return "True or False"


def _is_bool(value):
    return isinstance(value, (bool, np.bool_))


def check_range(name, value):
    """Raise ParameterError unless ``value`` is a real number (an integer for :data:`INTEGERS`)
    in RANGES[name] (or OPTIONAL_RANGES[name]). Return it as ``int`` or ``float``."""
    lo, hi, lo_inc, hi_inc, _ = RANGES[name] if name in RANGES else OPTIONAL_RANGES[name]
    if name in INTEGERS:
        ok = isinstance(value, numbers.Integral) and not _is_bool(value)
        v = int(value) if ok else None
        ok = ok and (name not in EVEN or v % 2 == 0)
    else:
        ok = isinstance(value, numbers.Real) and not _is_bool(value)
        try:
            v = float(value) if ok else None
        except OverflowError:          # an integer beyond any float, e.g. 10**400
            ok, v = False, None
        ok = ok and math.isfinite(v)
    ok = ok and (v >= lo if lo_inc else v > lo) and (v <= hi if hi_inc else v < hi)
    if not ok:
        raise ParameterError(name, value, describe_range(name))
    return v


def check_panel_count(N):
    """Body panel count: an even integer in RANGES['N']."""
    return check_range("N", N)


def check_choice(name, value):
    if not isinstance(value, str) or value not in CHOICES[name]:
        raise ParameterError(name, value, describe(name))
    return value


def check_value(name, value, kind):
    """Check ``value`` of field ``name`` declared with type ``kind`` (the annotation string:
    ``int``, ``float``, ``bool``, ``str`` or ``float | str``); return it normalised."""
    if kind == "bool":
        if not _is_bool(value):
            raise ParameterError(name, value, "True or False")
        return bool(value)
    if kind == "str":
        if name == "section":          # any NACA 4-digit code: canonical name, e.g. 'naca0012'
            from .sections import check_section_name

            return check_section_name(value, "section")
        return check_choice(name, value)
    if kind == "float | None":        # pitch_deg: None means "theta0 from A_star"
        if value is None:
            return None
        return check_range(name, value)
    if kind == "str | None":          # gait_file: a path (checked by the case, cheaply)
        if value is None:
            return None
        if not isinstance(value, (str, os.PathLike)) or not os.fspath(value):
            raise ParameterError(name, value, "a path to a CSV gait file, or None")
        return os.fspath(value)
    if kind == "float | str":         # u0: a speed or one of U0_WORDS
        if isinstance(value, str):
            if value not in U0_WORDS:
                raise ParameterError(name, value, describe(name))
            return value
        try:
            return check_range(name, value)
        except ParameterError:
            raise ParameterError(name, value, describe(name)) from None
    if kind in ("int", "float"):
        if name not in RANGES:
            raise TypeError(f"field {name} has no entry in panelsim.params.RANGES")
        if (kind == "int") != (name in INTEGERS):
            raise TypeError(f"field {name}: annotation {kind} disagrees with params.INTEGERS")
        return check_range(name, value)
    raise TypeError(f"field {name}: annotation {kind!r} has no check in panelsim.params")


def _check_fields(obj):
    """Check and normalise every dataclass field of ``obj`` (a frozen dataclass)."""
    for f in dataclasses.fields(obj):
        value = check_value(f.name, getattr(obj, f.name), str(f.type))
        object.__setattr__(obj, f.name, value)


def require(obj, cls, where):
    """Raise TypeError unless ``obj`` is a ``cls`` (used by simulate and friends)."""
    if not isinstance(obj, cls):
        raise TypeError(f"{where}() expects a panelsim.{cls.__name__}, got "
                        f"{type(obj).__name__}")


@dataclass(frozen=True)
class Numerics:
    """Discretisation and wake-treatment settings shared by every case.

    Each field's default and help text (``metadata['help']``) are defined here only; cases and
    the CLI derive theirs from these fields.
    """

    N: int = field(default=150, metadata={"help": "body panels (even)", "flag": "--N"})
    N_step: int = field(default=150, metadata={"help": "time steps per burst period",
                                               "flag": "--N-step"})
    delta: float = field(default=0.06, metadata={"help": "Krasny core size / chord (seed)",
                                                 "flag": "--delta"})
    te_panel_factor: float = field(default=0.4, metadata={
        "help": "trailing-edge panel length / (|U| dt) (seed)", "flag": "--te-factor"})
    collocation_inset: float = field(default=0.15, metadata={
        "help": "collocation inset / local half-thickness (seed)", "flag": "--collocation-inset"})
    rollup: bool = field(default=True, metadata={
        "help": "free wake rollup; --no-rollup: planar wake, nodes stay where shed",
        "flag": "--no-rollup"})
    wake_method: str = field(default="fast", metadata={
        "help": "wake evaluation: fast (treecode + frozen far wake) or direct",
        "flag": "--wake-method"})
    # One default for every case and the workflow (docs/method.md §2.11): swimmer Ubar and CoT
    # at 15 c are within 2e-5 of 30 c and the seed study ran at 15 c; strong-wake prescribed
    # loads differ by ~1e-3 at 15 c, which is why PrescribedCase defaults to wake_method="direct".
    freeze_distance: float = field(default=15.0, metadata={
        "help": "far wake frozen beyond this many chords from the TE (fast method)",
        "flag": "--freeze-distance"})
    # opt-in (docs/method.md §2.10): same-sign runs of free nodes shorter than this many delta,
    # older than 1 chord behind the TE, merged every 50 steps (panelsim.wake_merge); 0 = off
    merge_spacing: float = field(default=0.0, metadata={
        "help": "merge dense wake nodes: run extent / delta (0: off)", "flag": "--merge-spacing"})
    tree_theta: float = field(default=0.6, metadata={
        "help": "opening criterion (r_target + r_source) / distance"})
    tree_order: int = field(default=12, metadata={"help": "multipole / local expansion terms"})
    tree_near_cutoff: float = field(default=12.0, metadata={
        "help": "exact Krasny kernel within this many delta (wake targets; fast method)",
        "flag": "--near-cutoff"})
    tree_body_cutoff: float = field(default=30.0, metadata={
        "help": "exact Krasny kernel within this many delta (targets off the wake: body points)"})

    def __post_init__(self):
        _check_fields(self)


NUMERICS_FIELDS = {f.name: f for f in dataclasses.fields(Numerics)}


def _numerics(self) -> Numerics:
    """The case's :class:`Numerics` (tree settings at their defaults)."""
    return Numerics(**{name: getattr(self, name) for name in CASE_NUMERICS})


@dataclass(frozen=True)
class _GaitFields:
    """The gait and section fields of both cases (docs/method.md §6); defaults: the seed's gait."""

    section: str = "teardrop"        # 'teardrop' (b/c = thickness), 'vandevooren', 'nacaMPTT'
    heave: float = 0.0               # h0 / c
    pitch_deg: float | None = None   # theta0, degrees; None: from A_star (seed)
    phase_deg: float = 90.0          # pitch leads heave (ignored without heave)
    pivot: float = 0.0               # x_p / c (0: leading edge, the seed)
    gait_file: str | None = None     # CSV of one period (t, theta deg, h m), played at f
    envelope_power: int = 1          # burst envelope y_s**power (1: the seed's)


#: the gait and section fields and their seed defaults
GAIT_FIELDS = {f.name: f.default for f in dataclasses.fields(_GaitFields)}
#: fields added after the seed study ran, left out of a case's identity at these defaults
LATER_FIELDS = {**GAIT_FIELDS, "acceleration": "none", "merge_spacing": 0.0,
                "tree_near_cutoff": 12.0}


def _as_dict(self):
    """The case identity: every field, except the later fields (gait, section, acceleration) at
    their seed defaults (so a seed case's identity, case_json, is what it was before these fields
    existed)."""
    d = dataclasses.asdict(self)
    for name, default in LATER_FIELDS.items():
        if name in d and d[name] == default and type(d[name]) is type(default):
            del d[name]
    return d


def _check_gait(case):
    """Cross-field checks of the gait (docs/method.md §6), cheap enough for construction: a gait
    file is read and splined (bad file -> ParameterError naming gait_file), the other gaits are
    built (an unreachable A_star target -> ParameterError naming A_star).  The gait is cached on
    the case (not a field: identity and equality are unaffected)."""
    if case.gait_file is not None and (case.heave != 0.0 or case.pitch_deg is not None):
        raise ParameterError("gait_file", case.gait_file,
                             "alone: leave heave = 0 and pitch_deg = None (the file defines the "
                             "motion)")
    from .case_gait import case_gait, is_seed_gait

    if not is_seed_gait(case):
        object.__setattr__(case, "_gait_cache", case_gait(case))


#: the numerical settings every case carries, derived from Numerics (same names, types, defaults)
_CaseNumerics = dataclasses.make_dataclass(
    "_CaseNumerics",
    [(name, NUMERICS_FIELDS[name].type,
      field(default=NUMERICS_FIELDS[name].default, metadata=NUMERICS_FIELDS[name].metadata))
     for name in CASE_NUMERICS],
    frozen=True,
    namespace={"numerics": _numerics, "as_dict": _as_dict,
               "__doc__": "The numerical settings every case carries (from Numerics).",
               "__module__": __name__})


@dataclass(frozen=True)
class PrescribedCase(_GaitFields, _CaseNumerics):
    """A foil towed at constant speed U, pitching about its leading edge (the seed's gait) or
    moving with any gait and section of the gait fields (docs/method.md §6;
    :mod:`panelsim.case_gait` says how A_star, heave, pitch_deg and gait_file combine).

    ``f = k U / chord`` must lie in RANGES['f'] (checked, naming k).
    """

    A_star: float = 0.5
    k: float = 1.0                   # reduced frequency f c / U
    U: float = 0.1                   # towing speed, m/s
    DC: float = 1.0
    n_cycles: int = 8
    thickness: float = 0.1
    chord: float = 0.07
    rho: float = 1000.0
    envelope_m: float = 9.0
    # the exact reference by default for towed foils: strong-wake loads move ~1e-3 with the far
    # wake frozen at 15 c (docs/method.md §2.11)
    wake_method: str = "direct"

    def __post_init__(self):
        _check_fields(self)
        f = self.k * self.U / self.chord
        try:
            check_range("f", f)
        except ParameterError:
            raise ParameterError("k", self.k, f"such that f = k U / chord = {f:.3g} Hz lies in "
                                 f"{describe_range('f')} Hz (U={self.U}, chord={self.chord})"
                                 ) from None
        _check_steps_per_cycle(self)
        _check_gait(self)

    @property
    def f(self) -> float:
        return self.k * self.U / self.chord


def _check_steps_per_cycle(case):
    # time steps per cycle N_step / DC: beyond this a run cannot fit in memory or time
    max_steps = 1e7
    if case.N_step / case.DC > max_steps:
        raise ParameterError("DC", case.DC, f">= N_step / {max_steps:.0e} = "
                             f"{case.N_step / max_steps:.3g} (time steps per cycle N_step / DC "
                             f"<= {max_steps:.0e})")


def check_can_converge(case, max_cycles=None):
    """Raise ParameterError if ``case`` (a SwimmerCase) can never reach steady state
    (within ``max_cycles``, default the case's own: a school's limit may replace it).

    Steady state needs ``steady_cycles`` consecutive cycles and at least ``min_cycles`` cycles
    (docs/method.md §2.7), so ``max_cycles`` below either can never converge. Such a case is
    still a valid fixed-length run (it stops at ``max_cycles`` with converged = 0; the tests and
    the workflow's warm-up use that), so SwimmerCase accepts it; the CLI's ``run`` and the
    workflow config, whose purpose is the steady state, reject it with this check.
    """
    limit = case.max_cycles if max_cycles is None else max_cycles
    for name in ("min_cycles", "steady_cycles"):
        if getattr(case, name) > limit:
            raise ParameterError(name, getattr(case, name),
                                 f"integers <= max_cycles = {limit} (steady state "
                                 "needs max_cycles >= min_cycles, steady_cycles)")


@dataclass(frozen=True)
class SwimmerCase(_GaitFields, _CaseNumerics):
    """The seed's self-propelled swimmer: virtual body with drag law + pitching teardrop, or
    any gait and section of the gait fields (docs/method.md §6; see :mod:`panelsim.case_gait`)."""

    Li: float = 0.08
    A_star: float = 0.5
    DC: float = 0.5
    f: float = 1.0
    m_star: float = 3.86
    S_wp: float = 8.0
    chord: float = 0.07
    thickness: float = 0.1
    rho: float = 1000.0
    envelope_m: float = 9.0
    u0: float | str = 0.1            # m/s, or "scaling" (Garrick-based estimate of the final speed)
    tolerance: float = 1e-4          # steady state when |C_T,net| < tolerance (seed) ...
    steady_cycles: int = 2           # ... in this many consecutive cycles (means over them) ...
    min_cycles: int = 3              # ... and not before this many cycles (start-up transient)
    max_cycles: int = 400
    # steady-state acceleration: "none" (the seed's plain run) or "newton" speed restarts
    # (panelsim.steady_state; docs/method.md §2.7)
    acceleration: str = "none"

    def __post_init__(self):
        _check_fields(self)
        _check_steps_per_cycle(self)
        _check_gait(self)

    @property
    def C_D(self) -> float:
        return self.Li / self.S_wp

    def mass(self) -> float:
        """Body mass per unit span, kg/m: m = m* rho S_p c with S_p = c * 1 m."""
        return self.m_star * self.rho * self.chord * self.chord
