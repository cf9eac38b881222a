"""Composable gaits: heave and pitch about a pivot, their sum, burst-and-coast, user-defined motion.

A gait is anything with the :class:`Gait` protocol: ``motion(t)`` returns the body's heave and pitch
and their first two time derivatives (:class:`Motion`), and ``pivot``, ``T_burst``, ``T_cycle``
say about which point it pitches and how it repeats (docs/method.md §3.1 and §3).

Conventions (the same as :func:`panelsim.body.geometry.to_inertial` and
:meth:`panelsim.flow.bem.BodyPose.place`):

* heave h (m) is the inertial z of the pivot, positive up (+z);
* pitch theta (rad) is nose-up positive: the trailing edge moves to -z;
* the pivot sits at x_p = pivot * c along the chord from the leading edge (pivot = 0: LE, the
  seed; 1: TE), allowed -0.5 <= pivot <= 1.5;
* the trailing edge (body frame (c, 0)) is then at z_TE(t) = h - (1 - pivot) c sin(theta).

Units in the Python API are SI and radians everywhere; only gait files give theta in degrees
(see :meth:`TabulatedGait.from_csv`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, NamedTuple, Protocol, runtime_checkable

import numpy as np
from scipy import optimize
from scipy.interpolate import CubicSpline

from ..errors import ParameterError

PIVOT_RANGE = (-0.5, 1.5)      # x_p / c, inclusive
MIN_GAIT_SAMPLES = 8           # a gait file needs at least this many rows
PERIODIC_RTOL = 1e-6           # last row must repeat the first to this fraction of the range


def burst_envelope(t_hat, m):
    """Seed eq. smoothing: y_s = -tanh(m t_hat) tanh(m (t_hat - 1)) and its first two derivatives
    with respect to t_hat (time in burst periods, docs/method.md §3.1)."""
    a = np.tanh(m * t_hat)
    b = np.tanh(m * (t_hat - 1.0))
    A, B = 1.0 - a * a, 1.0 - b * b
    y = -a * b
    y1 = -m * (A * b + a * B)
    y2 = 2.0 * m * m * (a * b * A + a * b * B - A * B)
    return y, y1, y2


class Motion(NamedTuple):
    """Heave and pitch of the body and their time derivatives at time(s) t.

    h, h_dot, h_ddot : heave of the pivot, m, m/s, m/s^2 (positive up).
    theta, theta_dot, theta_ddot : pitch about the pivot, rad, rad/s, rad/s^2 (nose up).
    """

    h: np.ndarray
    h_dot: np.ndarray
    h_ddot: np.ndarray
    theta: np.ndarray
    theta_dot: np.ndarray
    theta_ddot: np.ndarray


@runtime_checkable
class Gait(Protocol):
    """What the solver needs from a prescribed motion."""

    pivot: float      # x_p / c

    @property
    def T_burst(self) -> float: ...   # s, one period of the motion (the time step is T_burst/N_step)

    @property
    def T_cycle(self) -> float: ...   # s, the period after which the whole gait repeats

    def motion(self, t) -> Motion: ...


def check_pivot(pivot):
    """Raise ParameterError unless -0.5 <= pivot <= 1.5 (x_p / c)."""
    lo, hi = PIVOT_RANGE
    if not _is_real(pivot) or not (lo <= float(pivot) <= hi):
        raise ParameterError("pivot", pivot, f"[{lo}, {hi}] (x_p/c, 0 = leading edge)")


def _is_real(v):
    try:
        return math.isfinite(float(v)) and not isinstance(v, bool)
    except (TypeError, ValueError, OverflowError):
        return False


def _check_finite(name, v, allowed="a finite number"):
    if not _is_real(v):
        raise ParameterError(name, v, allowed)


def _check_positive(name, v, allowed):
    if not _is_real(v) or float(v) <= 0:
        raise ParameterError(name, v, allowed)


def _zeros(t):
    z = np.zeros(np.shape(t))
    return z[()] if z.ndim == 0 else z


# --------------------------------------------------------------------------------------------
# Sinusoidal parts
# --------------------------------------------------------------------------------------------
def _harmonic(amplitude, f, phase, t):
    """a sin(2 pi f t + phase) and its first two time derivatives."""
    t = np.asarray(t, dtype=float)
    w = 2.0 * math.pi * f
    s, c = np.sin(w * t + phase), np.cos(w * t + phase)
    return amplitude * s, amplitude * w * c, -amplitude * w * w * s


class _Periodic:
    """T_burst = T_cycle = 1/f for a continuous periodic part."""

    @property
    def T_burst(self):
        return 1.0 / self.f

    @property
    def T_cycle(self):
        return 1.0 / self.f


@dataclass(frozen=True)
class Pitch(_Periodic):
    """theta(t) = theta0 sin(2 pi f t + phase) about the pivot; no heave.

    theta0 : rad (any sign; the sign is a phase of pi).  f : Hz.  phase : rad.  pivot : x_p / c.
    """

    theta0: float
    f: float
    phase: float = 0.0
    pivot: float = 0.0

    def __post_init__(self):
        _check_finite("theta0", self.theta0, "a finite angle in radians")
        if abs(self.theta0) >= 0.5 * math.pi:
            raise ParameterError("theta0", self.theta0, "|theta0| < pi/2 rad")
        _check_positive("f", self.f, "(0, inf) Hz")
        _check_finite("phase", self.phase, "a finite angle in radians")
        check_pivot(self.pivot)

    def motion(self, t) -> Motion:
        z = _zeros(np.asarray(t, dtype=float))
        return Motion(z, z, z, *_harmonic(self.theta0, self.f, self.phase, t))


@dataclass(frozen=True)
class Heave(_Periodic):
    """h(t) = h0 sin(2 pi f t + phase), no pitch.  h0 : m (>= 0).  f : Hz.  phase : rad."""

    h0: float
    f: float
    phase: float = 0.0
    pivot: float = 0.0     # irrelevant without pitch; kept so Heave is a Gait on its own

    def __post_init__(self):
        if not _is_real(self.h0) or self.h0 < 0:
            raise ParameterError("h0", self.h0, "[0, inf) m (heave amplitude)")
        _check_positive("f", self.f, "(0, inf) Hz")
        _check_finite("phase", self.phase, "a finite angle in radians")
        check_pivot(self.pivot)

    def motion(self, t) -> Motion:
        z = _zeros(np.asarray(t, dtype=float))
        return Motion(*_harmonic(self.h0, self.f, self.phase, t), z, z, z)


@dataclass(frozen=True)
class HeavePitch:
    """The sum of a heave part and a pitch part of the same frequency (pitch about pitch.pivot)."""

    heave: Heave
    pitch: Pitch

    def __post_init__(self):
        if self.heave.f != self.pitch.f:
            raise ParameterError("f", (self.heave.f, self.pitch.f),
                                 "the same frequency for the heave and the pitch part")

    @classmethod
    def from_amplitudes(cls, h0, theta0, f, phase=0.0, pivot=0.0):
        """h = h0 sin(2 pi f t), theta = theta0 sin(2 pi f t + phase): pitch leads heave by
        ``phase`` (rad; pi/2 is the usual fish-tail / max-efficiency setting)."""
        return cls(Heave(h0, f), Pitch(theta0, f, phase, pivot))

    @property
    def pivot(self):
        return self.pitch.pivot

    @property
    def f(self):
        return self.pitch.f

    @property
    def T_burst(self):
        return self.pitch.T_burst

    @property
    def T_cycle(self):
        return self.pitch.T_cycle

    def motion(self, t) -> Motion:
        h = self.heave.motion(t)
        p = self.pitch.motion(t)
        return Motion(h.h, h.h_dot, h.h_ddot, p.theta, p.theta_dot, p.theta_ddot)


# --------------------------------------------------------------------------------------------
# Burst and coast
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Intermittent:
    """Burst-and-coast version of any periodic gait (seed eqs. signal, smoothing;
    docs/method.md §3.1).

    Within each cycle t_hat = (t mod T_cycle) / T_burst, T_burst = gait.T_burst,
    T_cycle = T_burst / DC.  Over the burst (0 <= t_hat <= 1) every motion component q of the gait
    becomes Y(t_hat) q(t_hat T_burst) with Y = y_s**envelope_power; over the coast the body is at
    rest in the translating frame (h = theta = 0).  DC = 1 returns the gait unchanged (no
    envelope, as the seed).

    Smoothness at the junctions: y_s vanishes there but its slope does not (m tanh m), so with
    the seed's envelope (envelope_power = 1) heave and pitch are continuous, and their rates are
    continuous only if the gait itself is zero at the burst's start and end (the seed's
    sin(2 pi f t), any sinusoid of zero phase).  Otherwise the rate jumps by
    y_s'(0) q(0) / T_burst (:meth:`junction_rate_jump`).  envelope_power = 2 makes the rates
    continuous for any gait (the accelerations then jump by a finite amount, the seed's own
    smoothness class).
    """

    gait: Gait
    DC: float = 1.0
    envelope_m: float = 9.0
    envelope_power: int = 1

    def __post_init__(self):
        if not _is_real(self.DC) or not (0.0 < self.DC <= 1.0):
            raise ParameterError("DC", self.DC, "(0.0, 1.0]")
        _check_positive("envelope_m", self.envelope_m, "(0.0, inf)")
        if self.envelope_power not in (1, 2):
            raise ParameterError("envelope_power", self.envelope_power,
                                 "1 (the seed's envelope) or 2")

    @property
    def pivot(self):
        return self.gait.pivot

    @property
    def T_burst(self):
        return self.gait.T_burst

    @property
    def T_cycle(self):
        return self.T_burst / self.DC

    def _envelope(self, th):
        y, y1, y2 = burst_envelope(th, self.envelope_m)
        if self.envelope_power == 2:
            y, y1, y2 = y * y, 2.0 * y * y1, 2.0 * (y1 * y1 + y * y2)
        Tb = self.T_burst
        return y, y1 / Tb, y2 / (Tb * Tb)          # d/dt of the envelope

    def junction_rate_jump(self):
        """Jumps of (h_dot, theta_dot) entering the burst and leaving it,
        ((dh_start, dtheta_start), (dh_end, dtheta_end)) in m/s and rad/s (value in the burst
        minus value in the coast); all zero when the junctions are smooth."""
        if self.DC == 1.0:
            return (0.0, 0.0), (0.0, 0.0)
        out = []
        for th in (0.0, 1.0):
            _, y1, _ = self._envelope(np.float64(th))
            g = self.gait.motion(th * self.T_burst)
            out.append((float(y1 * g.h), float(y1 * g.theta)))
        return tuple(out)

    def motion(self, t) -> Motion:
        t = np.asarray(t, dtype=float)
        if self.DC == 1.0:
            return self.gait.motion(t)
        Tb = self.T_burst
        th = np.mod(t, self.T_cycle) / Tb
        y, y1, y2 = self._envelope(th)
        g = self.gait.motion(th * Tb)
        burst = th <= 1.0

        def env(q, q1, q2):
            return (np.where(burst, y * q, 0.0), np.where(burst, y1 * q + y * q1, 0.0),
                    np.where(burst, y2 * q + 2.0 * y1 * q1 + y * q2, 0.0))

        return Motion(*env(g.h, g.h_dot, g.h_ddot), *env(g.theta, g.theta_dot, g.theta_ddot))


# --------------------------------------------------------------------------------------------
# User-defined gaits
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class CallableGait:
    """A gait from Python callables of t (s), vectorised over numpy arrays.

    theta, theta_dot, theta_ddot : rad, rad/s, rad/s^2.  h, h_dot, h_ddot : m, m/s, m/s^2 (all
    three or none; none means no heave).  period : s, the motion's period (T_burst = T_cycle).
    The derivatives are trusted as given (:func:`check_derivatives` compares them with finite
    differences).
    """

    theta: Callable
    theta_dot: Callable
    theta_ddot: Callable
    period: float
    h: Callable | None = None
    h_dot: Callable | None = None
    h_ddot: Callable | None = None
    pivot: float = 0.0

    def __post_init__(self):
        for name in ("theta", "theta_dot", "theta_ddot"):
            if not callable(getattr(self, name)):
                raise ParameterError(name, getattr(self, name), "a callable of t (s)")
        hs = [self.h, self.h_dot, self.h_ddot]
        if any(f is not None for f in hs) and not all(callable(f) for f in hs):
            raise ParameterError("h", hs, "h, h_dot and h_ddot all callables, or all None")
        _check_positive("period", self.period, "(0, inf) s")
        check_pivot(self.pivot)

    @property
    def T_burst(self):
        return float(self.period)

    @property
    def T_cycle(self):
        return float(self.period)

    def motion(self, t) -> Motion:
        t = np.asarray(t, dtype=float)

        def ev(f):
            return np.broadcast_to(np.asarray(f(t), dtype=float), t.shape).copy() \
                if f is not None else _zeros(t)

        return Motion(ev(self.h), ev(self.h_dot), ev(self.h_ddot),
                      ev(self.theta), ev(self.theta_dot), ev(self.theta_ddot))


@dataclass(frozen=True)
class TabulatedGait:
    """Samples over one period turned into periodic cubic splines (scipy CubicSpline,
    bc_type='periodic'); velocities and accelerations are the spline's derivatives.

    Parameters
    ----------
    t : (n,) strictly increasing sample times, s (n >= 8).
    theta : (n,) pitch, **rad**.
    h : (n,) heave, m (zeros if None).
    period : s, optional.  If None the samples must close the period: the last row is the first
        one repeated at t[0] + T (values equal to PERIODIC_RTOL of their peak-to-peak range).  If
        given, the samples cover [t[0], t[0] + period) and the first one is appended at the end.
    pivot : x_p / c.
    """

    t: np.ndarray
    theta: np.ndarray
    h: np.ndarray | None = None
    period: float | None = None
    pivot: float = 0.0
    source: str = "samples"
    _splines: tuple = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        check_pivot(self.pivot)
        name = "gait_file" if self.source != "samples" else "gait samples"
        t = np.asarray(self.t, dtype=float).ravel()
        th = np.asarray(self.theta, dtype=float).ravel()
        h = np.zeros_like(t) if self.h is None else np.asarray(self.h, dtype=float).ravel()
        if not (t.shape == th.shape == h.shape):
            raise ParameterError(name, self.source, "columns t, theta, h of equal length")
        if t.size < MIN_GAIT_SAMPLES:
            raise ParameterError(name, self.source,
                                 f"at least {MIN_GAIT_SAMPLES} samples (has {t.size})")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(th)) and np.all(np.isfinite(h))):
            raise ParameterError(name, self.source, "finite numbers only (found NaN/inf)")
        if np.any(np.diff(t) <= 0):
            raise ParameterError(name, self.source, "strictly increasing time t")
        if self.period is None:
            for q, label in ((th, "theta"), (h, "h")):
                tol = PERIODIC_RTOL * max(float(np.ptp(q)), 1e-300)
                if abs(q[-1] - q[0]) > tol:
                    raise ParameterError(
                        name, self.source,
                        f"a periodic gait: last {label} = first {label} within {tol:.3g} "
                        f"(got {float(q[-1])!r} vs {float(q[0])!r}), or give the period")
            th, h = th.copy(), h.copy()
            th[-1], h[-1] = th[0], h[0]
        else:
            _check_positive("period", self.period, "(0, inf) s")
            if t[-1] >= t[0] + self.period:
                raise ParameterError("period", self.period,
                                     f"> t[-1] - t[0] = {t[-1] - t[0]!r} s")
            t = np.append(t, t[0] + self.period)
            th, h = np.append(th, th[0]), np.append(h, h[0])
        object.__setattr__(self, "_splines", (float(t[0]), float(t[-1] - t[0]),
                                              CubicSpline(t, h, bc_type="periodic"),
                                              CubicSpline(t, th, bc_type="periodic")))

    @classmethod
    def from_csv(cls, path, pivot=0.0, period=None, chord=None):
        """Read a gait file: comma-separated, a header row naming the columns ``t, theta, h``
        (any order; ``#`` starts a comment), t in s, **theta in degrees** (as the CLI's
        ``--pitch-deg``), h in m.  One period of samples, closed (last row = first row at
        t0 + T) unless ``period`` is given.  UTF-8 text, with or without a byte-order mark (as
        Excel writes it).  theta must lie in the range of ``--pitch-deg`` and, when ``chord``
        (m) is given, |h| within that of ``--heave`` (h0 / c): ParameterError naming the column
        and the row otherwise."""
        import csv

        from ..params import OPTIONAL_RANGES, RANGES

        label = str(path)
        try:
            with open(path, "rb") as fh:
                raw = fh.read()
        except OSError as e:
            raise ParameterError("gait_file", label, f"a readable CSV file ({e.strerror})") from None
        try:
            text = raw.decode("utf-8-sig")
        except UnicodeDecodeError as e:
            raise ParameterError("gait_file", label, f"a UTF-8 text CSV file (byte {e.start} is "
                                 "not UTF-8: UTF-16 or binary?)") from None
        if "\x00" in text:
            raise ParameterError("gait_file", label, "a UTF-8 text CSV file (found NUL bytes: "
                                 "UTF-16 or binary?)")
        lines = [(n, line) for n, line in enumerate(text.splitlines(), start=1)
                 if line.strip() and not line.lstrip().startswith("#")]
        rows = [(n, next(csv.reader([line]))) for n, line in lines]
        need = ("t", "theta", "h")
        header = [c.strip().lower() for c in rows[0][1]] if rows else []
        if not all(c in header for c in need):
            raise ParameterError("gait_file", label,
                                 "a CSV with a header row naming columns t, theta (deg), h (m)")
        idx = [header.index(c) for c in need]
        lo, hi = OPTIONAL_RANGES["pitch_deg"][:2]
        limits = {"theta": (lo, hi, f"[{lo:g}, {hi:g}] degrees (the range of --pitch-deg)")}
        if chord is not None:
            h_max = RANGES["heave"][1] * chord
            limits["h"] = (-h_max, h_max, f"[{-h_max:g}, {h_max:g}] m ({RANGES['heave'][1]:g} "
                                          "chords, the range of --heave)")
        data = np.empty((len(rows) - 1, 3))
        for k, (n, r) in enumerate(rows[1:], start=1):
            for j, (col, i) in enumerate(zip(need, idx)):
                at = f"row {k} (line {n}), column {col}"     # the file is the parameter
                try:
                    value = float(r[i])
                except IndexError:
                    raise ParameterError("gait_file", label, f"a value in every column "
                                         f"t, theta, h; {at} is missing") from None
                except ValueError:
                    raise ParameterError("gait_file", label, f"numeric values; {at} is "
                                         f"{r[i].strip()!r}") from None
                vlo, vhi, allowed = limits.get(col, (-math.inf, math.inf, ""))
                if not math.isfinite(value):
                    raise ParameterError("gait_file", label, f"finite numbers only (found "
                                         f"NaN/inf); {at} is {value!r}")
                if not vlo <= value <= vhi:
                    raise ParameterError("gait_file", label, f"{col} in {allowed}; {at} is "
                                         f"{value!r}")
                data[k - 1, j] = value
        return cls(data[:, 0], np.radians(data[:, 1]), data[:, 2], period=period, pivot=pivot,
                   source=label)

    @property
    def T_burst(self):
        return self._splines[1]

    @property
    def T_cycle(self):
        return self._splines[1]

    def motion(self, t) -> Motion:
        t0, T, sh, sth = self._splines
        t = np.asarray(t, dtype=float)
        tau = t0 + np.mod(t - t0, T)
        return Motion(sh(tau), sh(tau, 1), sh(tau, 2), sth(tau), sth(tau, 1), sth(tau, 2))


def check_derivatives(gait: Gait, n=64, rtol=1e-4):
    """Largest relative mismatch between a gait's rates and central differences of its values
    over one cycle (a check for user-supplied CallableGait derivatives).  Returns the mismatch;
    raises ParameterError if it exceeds ``rtol``."""
    T = gait.T_cycle
    t = (np.arange(n) + 0.5) * T / n
    d = 1e-5 * T
    mp, mm, m0 = gait.motion(t + d), gait.motion(t - d), gait.motion(t)
    worst = 0.0
    for q, q1 in (("h", "h_dot"), ("h_dot", "h_ddot"), ("theta", "theta_dot"),
                  ("theta_dot", "theta_ddot")):
        fd = (getattr(mp, q) - getattr(mm, q)) / (2 * d)
        scale = max(float(np.max(np.abs(getattr(m0, q1)))), 1e-300)
        worst = max(worst, float(np.max(np.abs(fd - getattr(m0, q1)))) / scale)
    if worst > rtol:
        raise ParameterError("gait derivatives", f"mismatch {worst:.3g}",
                             f"rates consistent with the values to {rtol}")
    return worst


# --------------------------------------------------------------------------------------------
# Amplitude
# --------------------------------------------------------------------------------------------
def trailing_edge_z(gait: Gait, t, chord):
    """Inertial z of the trailing edge (body point (c, 0)) relative to the mean path, m:
    z_TE = h - (c - x_p) sin(theta) (geometry.to_inertial about the pivot)."""
    m = gait.motion(t)
    return m.h - (1.0 - gait.pivot) * chord * np.sin(m.theta)


def a_star_of_gait(gait: Gait, chord, n=2048):
    """A* = peak-to-peak trailing-edge excursion over one cycle / c, from the actual motion.

    Sampled at n points of the cycle, then the extreme samples refined by bounded scalar
    minimisation (so the result is exact to ~1e-12 for smooth gaits, not O(1/n^2)).
    """
    T = gait.T_cycle
    t = np.arange(n) * T / n
    z = trailing_edge_z(gait, t, chord)
    dt = T / n
    ext = []
    for sgn, i in ((1.0, int(np.argmax(z))), (-1.0, int(np.argmin(z)))):
        res = optimize.minimize_scalar(lambda s: -sgn * float(trailing_edge_z(gait, s, chord)),
                                       bounds=(t[i] - dt, t[i] + dt), method="bounded",
                                       options={"xatol": 1e-12 * T})
        ext.append(max(sgn * z[i], -res.fun) * sgn)
    return float((ext[0] - ext[1]) / chord)


def theta0_for_a_star(A_star, h0, f=1.0, phase=0.0, pivot=0.0, chord=1.0, DC=1.0,
                      envelope_m=9.0, envelope_power=1):
    """Smallest pitch amplitude theta0 (rad) giving the target A* for the gait
    h = h0 sin(2 pi f t), theta = theta0 sin(2 pi f t + phase) about ``pivot`` (optionally
    burst-and-coast with DC, envelope_m, envelope_power), found with brentq on :func:`a_star_of_gait`.

    A*(theta0) need not be monotonic (pitch can cancel heave at the trailing edge), so theta0 is
    scanned upward from 0 and the first bracket is refined.  Raises ParameterError if the target
    cannot be reached with |theta0| < pi/2.
    """
    _check_positive("A_star", A_star, "(0, 2)")
    if not _is_real(h0) or h0 < 0:
        raise ParameterError("h0", h0, "[0, inf) m (heave amplitude)")

    def excess(th0):
        g = HeavePitch.from_amplitudes(h0, th0, f, phase, pivot)
        if DC != 1.0:
            g = Intermittent(g, DC, envelope_m, envelope_power)
        return a_star_of_gait(g, chord) - A_star

    grid = np.linspace(0.0, 0.5 * math.pi * (1 - 1e-9), 91)
    prev = excess(grid[0])
    if prev == 0.0:
        return 0.0
    for a, b in zip(grid[:-1], grid[1:]):
        cur = excess(b)
        if np.sign(cur) != np.sign(prev):
            return float(optimize.brentq(excess, a, b, xtol=1e-13, rtol=1e-13))
        prev = cur
    raise ParameterError("A_star", A_star,
                         f"reachable with h0={h0}, phase={phase}, pivot={pivot} and |theta0| < pi/2")
