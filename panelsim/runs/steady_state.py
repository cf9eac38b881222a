"""Acceleration of the approach to the self-propelled steady state (docs/method.md §6.1).

The plain loose coupling (panelsim.runs.swimmer) relaxes the cycle-mean speed toward its limit U* with
one slow mode, time constant about m / (rho Li c U*), 10-25 cycles: most cycles only wait for it.
The ``"newton"`` policy instead solves the cycle-mean force balance T(U) = D(U) for U* from the
cycle means and restarts the body speed there:

* D(U) = D_j (U / U_j)^2, the drag law (seed eq. ``draglaw``) scaled from the measured cycle
  mean D_j = mean(rho C_D S_w U^2 / 2), so the within-cycle speed oscillation is kept;
* T(U) = T_j (U / U_j)^p, a local power law of the cycle-mean thrust at fixed kinematics, with
  the exponent p from the last two measured cycles at distinct speeds (a secant in log-log).
  Before two such cycles exist p = ``p_prior``. Measured at N = 50 from the tight references of
  24 cases (benchmarks/bench_acceleration.py), p is nearly constant along a run and lies in
  [-4.7, -0.2] (thrust falls with speed, most steeply for continuous large-amplitude gaits).

So U* = U_j (T_j / D_j)^(1 / (2 - p)).
A restart shifts the instantaneous speed at a cycle boundary by U* - U_j - (drift over the
cycle) / 2, i.e. the periodic part of U(t) is kept and its cycle mean moved to U*. The wake keeps
its history: the restart changes only the body speed (Kelvin is untouched). The cycle right after
a restart is a settling cycle, neither measured nor counted: the wake's memory of the old speed,
measured at N = 50 (benchmarks/bench_restart_memory.py) as the C_T,net offset from the plain
run's C_T,net at the same speed, is 1-4 % of the restart's step in C_T,net in the first cycle and
< 1 % from the second on for intermittent gaits (DC <= 0.5); continuous gaits (DC = 1) keep
2-11 % for several cycles, decaying about as 1/cycles (their start-up transient decays alike), so
their restarts continue while the estimate still moves, up to ``max_restarts``. Restarts stop
when the predicted correction is below ``rel_stop`` of U; from then on the run is the plain one,
and the seed's criterion (|C_T,net| < tolerance in ``steady_cycles`` consecutive cycles, not
before ``min_cycles``) is applied to ordinary cycles only: those after the last restart's
settling cycle.

Continuous gaits (DC = 1) carry a start-up bias: the wake's memory of the impulsive start decays
about as 1/j (j = cycles since t = 0; a plain run started at the tight reference's speed shows it
too), so the last two ordinary cycles' means are biased (at N = 150, Li 0.4 / A* 0.3 / DC 1: CoT
-1.8e-3 relative to the tight reference, tolerance 1e-6). For them (``extrapolate``) the criterion
needs ``fit_cycles`` ordinary cycles after the last restart, and the reported cycle means
(U, thrust, drag, power, lift, T U) are the limits a of least-squares fits q_j = a + b / j over
all ordinary cycles after the last restart (:func:`finish_record`). Measured with
benchmarks/bench_acceleration.py: with 3 fitted cycles the Ubar and CoT errors against the tight
references are <= 3.5e-4 on the six DC = 1 cases at N = 50 (mean of the last two: up to 1.4e-3)
and 1.8e-4 / 3.5e-4 (Ubar) and 2e-5 / 1.9e-4 (CoT) at N = 150 for Li 0.04 / A* 0.7 and
Li 0.4 / A* 0.3; the age since the last restart as abscissa instead of j removes only ~10 % of the
bias, so the bias is the start-up's, not the restarts'.
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import ParameterError

ACCELERATIONS = ("none", "newton")


class PlainApproach:
    """No acceleration: every cycle counts, the speed is never restarted."""

    n_restarts = 0
    last_restart_cycle = 0

    def after_cycle(self, j, means):
        """Speed offset (m/s) to add at the end of cycle ``j`` (1-based): always 0."""
        return 0.0

    def counts(self, j):
        """Whether cycle ``j`` (1-based) may count toward the steady-state criterion."""
        return True


class NewtonSpeedRestart(PlainApproach):
    """Restart the body speed at the root of the cycle-mean force balance (module docstring).

    Parameters
    ----------
    mass : float
        Body mass per span, kg/m.
    T_cycle : float
        Cycle period, s.
    first_cycle : int
        First cycle whose means are used (cycle 1 carries the impulsive start).
    settle_cycles : int
        Cycles after a restart that are neither measured nor counted.
    rel_stop : float
        No restart when |U* - U_j| < rel_stop U_j: the relaxation is then left to the plain
        coupling (a restart costs ``settle_cycles`` + 1 cycles).
    max_restarts : int
        Upper bound on the number of restarts (then the plain path).
    p_prior : float
        Thrust exponent d ln T / d ln U before two measured speeds exist.
    quiet_ct : float
        No restart when the cycle's |C_T,net| is below this (default 0: off). Measured at
        N = 50 with a quarter of the tolerance: it did not stop restarts chasing the
        cycle-to-cycle noise of C_T,net in dense wakes (~6e-5 at Li 0.4, DC 0.2) and it stopped
        small-Li continuous cases early (Ubar error vs the tight reference 1.7e-4 -> 7.5e-4).

    extrapolate : bool
        Report the 1/j-extrapolated cycle means (module docstring; used for DC = 1).
    fit_cycles : int
        With ``extrapolate``: ordinary cycles needed after the last restart before the
        criterion's window may start counting (the window then ends at the last of them when
        ``steady_cycles`` <= ``fit_cycles``).
    steady_cycles : int
        The case's criterion window (cycles), to place the first counting cycle.
    """

    def __init__(self, mass, T_cycle, first_cycle=2, settle_cycles=1, rel_stop=1e-4,
                 max_restarts=6, p_prior=-1.0, min_secant_spread=1e-3, quiet_ct=0.0,
                 extrapolate=False, fit_cycles=3, steady_cycles=2):
        self.extrapolate = extrapolate
        self.fit_cycles = fit_cycles
        self.steady_cycles = steady_cycles
        self.mass = mass
        self.quiet_ct = quiet_ct
        self.T_cycle = T_cycle
        self.first_cycle = first_cycle
        self.settle_cycles = settle_cycles
        self.rel_stop = rel_stop
        self.max_restarts = max_restarts
        self.min_secant_spread = min_secant_spread
        self.points = []          # measured (U_j, T_j, D_j) cycle means
        self.p = p_prior          # thrust exponent d ln T / d ln U
        self.n_restarts = 0
        self.last_restart_cycle = 0
        self.history = []         # (cycle, U_j, estimate, offset) of every restart

    def ordinary(self, j):
        """Whether cycle ``j`` is past the last restart's settling cycles."""
        return j > self.last_restart_cycle + self.settle_cycles

    def counts(self, j):
        extra = max(self.fit_cycles - self.steady_cycles, 0) if self.extrapolate else 0
        return j > self.last_restart_cycle + self.settle_cycles + extra

    def report_means(self, cycles):
        """1/j-extrapolated cycle means (dict) over the ordinary cycles after the last restart,
        or None without ``extrapolate`` or with fewer than two such cycles."""
        js = [j for j in range(1, len(cycles) + 1) if self.ordinary(j)]
        if not self.extrapolate or len(js) < 2:
            return None
        x = 1.0 / np.array(js, dtype=float)
        basis = np.vstack([np.ones_like(x), x]).T
        return {k: float(np.linalg.lstsq(basis, np.array([cycles[j - 1][k] for j in js]),
                                         rcond=None)[0][0])
                for k in ("U", "thrust", "drag", "power", "lift", "TU")}

    def estimate(self, U, T, D):
        """U* (m/s) solving T (U*/U)^p = D (U*/U)^2; bounded to [0.7 U, 1.3 U]."""
        ratio = max(T, 1e-3 * D) / D
        return U * min(max(ratio ** (1.0 / (2.0 - self.p)), 0.7), 1.3)

    def after_cycle(self, j, means):
        if j < self.first_cycle or not self.ordinary(j) or self.n_restarts >= self.max_restarts:
            return 0.0
        U, T, D = means["U"], means["thrust"], means["drag"]
        self._update_exponent(U, T)
        self.points.append((U, T, D))
        U_star = self.estimate(U, T, D)
        quiet = abs(means.get("C_T_net", math.inf)) < self.quiet_ct
        if abs(U_star - U) < self.rel_stop * U or quiet:
            return 0.0
        drift = (T - D) * self.T_cycle / self.mass   # U_end - U_start over the cycle
        offset = U_star - U - 0.5 * drift
        self.n_restarts += 1
        self.last_restart_cycle = j
        self.history.append((j, U, U_star, offset))
        return offset

    def _update_exponent(self, U, T):
        for U0, T0, _ in reversed(self.points):
            if abs(U - U0) > self.min_secant_spread * U and T > 0.0 and T0 > 0.0:
                # bounded so that 2 - p >= 0.5: a noisy secant cannot flip the Newton step
                self.p = min(max(math.log(T / T0) / math.log(U / U0), -10.0), 1.5)
                return


def speed_policy(case, mass, T_cycle):
    """The policy named by ``case.acceleration``."""
    name = getattr(case, "acceleration", "none")
    if name == "none":
        return PlainApproach()
    if name == "newton":
        return NewtonSpeedRestart(mass, T_cycle, extrapolate=case.DC >= 1.0,
                                  steady_cycles=case.steady_cycles)
    raise ParameterError("acceleration", name, "'none' or 'newton'")


def finish_record(ds, policy, cycles, converged, case, mass, A_actual):
    """The per-case dataset with the policy's restart record and, for a converged run of an
    extrapolating policy, the scalars recomputed from :meth:`NewtonSpeedRestart.report_means`
    (seed eqs. coeffs and eff_cot, as in panelsim.runs.swimmer; the gait outputs, C_T_net and the
    cycle series stay those of the last cycles)."""
    from .metrics import coefficients

    ds = ds.assign(restart_record(policy))
    means = policy.report_means(cycles) if converged and hasattr(policy, "report_means") else None
    if means is None:
        return ds
    Um = means["U"]
    coef = coefficients(case.rho, case.chord, case.f, A_actual * case.chord, Um,
                        means["thrust"], means["power"], means["TU"], mass)
    values = {"U_mean": Um, "St": coef["St"], "k": case.f * case.chord / Um,
              "C_T": coef["C_T"], "C_P": coef["C_P"], "C_T_burst": coef["C_T"] / case.DC,
              "C_P_burst": coef["C_P"] / case.DC, "eta": coef["eta"], "CoT": coef["CoT"],
              "thrust_mean": means["thrust"], "power_mean": means["power"],
              "drag_mean": means["drag"], "lift_mean": means["lift"]}
    for name, v in values.items():
        ds[name] = ds[name].copy(data=np.asarray(v, dtype=ds[name].dtype))
    ds.attrs["cycle_means"] = ("a + b/j fit over the ordinary cycles after the last speed restart "
                               "(docs/method.md §6.1)")
    return ds


def restart_record(policy):
    """Per-case scalars recording the policy's interventions (xarray DataArrays with units)."""
    import xarray as xr

    from ..io import VARIABLES

    values = {"n_speed_restarts": policy.n_restarts,
              "last_restart_cycle": policy.last_restart_cycle}
    return {name: xr.DataArray(int(v), attrs={"units": VARIABLES[name][0],
                                              "long_name": VARIABLES[name][1]})
            for name, v in values.items()}
