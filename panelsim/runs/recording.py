"""Per-step time series of a run and their exact cycle means; shared by the lone swimmer
(:mod:`panelsim.runs.swimmer`) and the school (:mod:`panelsim.school.simulate`)."""
from __future__ import annotations

import numpy as np

from .metrics import cumulative_trapezoid


class TimeSeries:
    """Growing per-step records of the named variables (float64, amortised O(1) append)."""

    def __init__(self, names, capacity=256):
        self.n = 0
        self.data = {k: np.empty(max(int(capacity), 1)) for k in names}

    def append(self, **values):
        """One step: a value for every name (a missing name would leave garbage behind)."""
        if self.n == next(iter(self.data.values())).shape[0]:
            for k, v in self.data.items():
                self.data[k] = np.concatenate([v, np.empty_like(v)])
        for k, v in values.items():
            self.data[k][self.n] = v
        self.n += 1

    def last(self, name):
        return float(self.data[name][self.n - 1])

    def view(self):
        """{name: array of the steps so far} (views, not copies)."""
        return {k: v[: self.n] for k, v in self.data.items()}


def cycle_means(series, t0, t1, names):
    """Exact means over [t0, t1] of the piecewise-linear records ``series`` (a dict of arrays
    with "time"), fractional steps at the ends included (docs/method.md §6.3)."""
    t = series["time"]
    i0 = max(int(np.searchsorted(t, t0)) - 1, 0)
    i1 = int(np.searchsorted(t, t1)) + 1
    tt = t[i0:i1]
    out = {}
    for name in names:
        y = series[name][i0:i1]
        cum = cumulative_trapezoid(tt, y)
        out[name] = float((np.interp(t1, tt, cum) - np.interp(t0, tt, cum)) / (t1 - t0))
    return out
