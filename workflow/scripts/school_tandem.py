"""Snakemake script: the impingement check of the school solver at the study's resolutions
(workflow/rules/school.smk; docs/method.md §7) -- a towed tandem (A* = 0.5, k = 1, clear gap
0.5 c) whose leader's wake runs into the follower, in phase and in anti-phase, and the same foil
alone; per-step C_T of every body and the cycle means, into one netCDF per resolution N."""
import sys

sys.path.insert(0, snakemake.scriptdir)  # noqa: F821
import _wf  # noqa: E402

sm = snakemake  # noqa: F821
log = _wf.setup(sm, "school_tandem")
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

import panelsim  # noqa: E402
from panelsim.school.output import annotate_school  # noqa: E402

t = dict(sm.params.study["tandem"])
N = int(sm.params.N)
case = panelsim.PrescribedCase(A_star=t["A_star"], k=t["k"], N=N, N_step=N,
                               n_cycles=t["n_cycles"])
lone = panelsim.simulate_prescribed(case)
scale = float(lone.thrust_mean) / float(lone.C_T)      # rho S_p f^2 A^2, N/m
series, means, last_change = [], [], []
for lag in t["lags_deg"]:
    ds = panelsim.simulate_school(panelsim.SchoolCase(
        bodies=[case, panelsim.SchoolMember(case, x0=1.0 + t["gap"], phase_deg=lag)]))
    series.append(ds["thrust"].values / scale)
    means.append(ds["C_T"].values)
    tc = ds["thrust_cycle"].values
    last_change.append(np.abs(tc[:, -1] / tc[:, -2] - 1.0))
    log.info("lag %g: C_T leader %.4f follower %.4f, max |C_T(t)| follower %.3f (lone %.3f)",
             lag, *ds["C_T"].values, np.abs(series[-1][1]).max(),
             np.abs(lone.thrust.values).max() / scale)
out = xr.Dataset(
    {"C_T_step": (("lag_deg", "body", "time"), np.array(series)),
     "C_T_lone_step": ("time", lone.thrust.values / scale),
     "C_T": (("lag_deg", "body"), np.array(means)),
     "C_T_lone": ((), float(lone.C_T)),
     "last_cycle_change": (("lag_deg", "body"), np.array(last_change))},
    coords={"lag_deg": np.array(t["lags_deg"], float), "body": [0, 1],
            "time": lone.time.values})
units = {"C_T_step": ("1", "per-step thrust / (rho S_p f^2 A^2)"),
         "C_T_lone_step": ("1", "per-step thrust of the lone foil / (rho S_p f^2 A^2)"),
         "C_T": ("1", "mean thrust coefficient (last cycle)"),
         "C_T_lone": ("1", "mean thrust coefficient of the lone foil"),
         "last_cycle_change": ("1", "|last / previous cycle-mean thrust - 1|"),
         "lag_deg": ("degree", "phase lag of the follower's gait")}
for name, (u, ln) in units.items():
    out[name].attrs.update(units=u, long_name=ln)
out = annotate_school(out)
out.attrs.update(N=N, N_step=N, k=t["k"], A_star=t["A_star"], gap=t["gap"],
                 T_cycle=float(1.0 / case.f), title="panelsim towed tandem, impingement check")
panelsim.io.write_dataset(out, sm.output[0])
