"""Snakemake script (checkpoint match_frequency): the frequency f at which the continuous swimmer
of the same Li and A* swims at the mean speed of the intermittent flow-field swimmer.

Log-log interpolation of f against U over the gathered continuous f-sweep (converged cases at the
reference resolution; nearest available Li / A* if the exact ones are absent), rounded to 0.01 Hz
(the precision of a case id). Writes JSON: f, the unrounded value, the target speed, whether it was
extrapolated, and the sweep points used."""
import json
import sys

sys.path.insert(0, snakemake.scriptdir)  # noqa: F821
import _figures  # noqa: E402

log = _figures.setup(snakemake, "match_frequency")  # noqa: F821

import numpy as np  # noqa: E402

from panelsim.study.normalise import loglog_interp  # noqa: E402
from panelsim.post.plotting import pick  # noqa: E402
from panelsim.study.scaling import reference_mask  # noqa: E402

p = snakemake.params  # noqa: F821
sw = _figures.open_ds(snakemake.input.sweep)  # noqa: F821
inter = _figures.open_ds(snakemake.input.intermittent)  # noqa: F821
U_target = float(inter["U_mean"])

ok, N, N_step = reference_mask(sw, p.N, p.N_step)
if not ok.any():                         # flow runs at another resolution: the sweep's own
    ok, N, N_step = reference_mask(sw)
cont = ok & np.isclose(sw["DC"].values.astype(float), 1.0)
m, chosen, notes = pick(sw, cont, order=("Li", "A_star"), Li=p.Li, A_star=p.A_star)
U = sw["U_mean"].values[m].astype(float)
f = sw["f"].values[m].astype(float)
if np.unique(U).size < 2:
    raise RuntimeError(f"match_frequency: fewer than two converged continuous cases at Li={p.Li}, "
                       f"A*={p.A_star} in {snakemake.input.sweep}")  # noqa: F821
(f_match,), (extra,) = loglog_interp([U_target], U, f)
f_round = max(0.01, round(float(f_match), 2))
info = {
    "f": f_round, "f_interpolated": float(f_match), "U_target": U_target,
    "intermittent_DC": float(inter["DC"]), "Li": chosen.get("Li", p.Li),
    "A_star": chosen.get("A_star", p.A_star), "extrapolated": bool(extra),
    "reference_N": int(N), "reference_N_step": int(N_step),
    "continuous_sweep": {"f": f[np.argsort(U)].tolist(), "U_mean": np.sort(U).tolist()},
    "notes": notes,
    "method": "log-log linear interpolation of f(U) over the continuous f-sweep (end segments "
              "extended outside it), rounded to 0.01 Hz",
}
log.info("U_target = %.5f m/s -> f = %.4f Hz (rounded %.2f Hz)%s", U_target, f_match, f_round,
         " EXTRAPOLATED" if extra else "")
with open(snakemake.output[0], "w") as fh:  # noqa: F821
    json.dump(info, fh, indent=2)
