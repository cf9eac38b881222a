"""Snakemake script: one swimmer case for a figure (optionally with wake snapshots after steady
state) -> per-case netCDF, written atomically. Rules figure_run and flow_run."""
import sys
import time

sys.path.insert(0, snakemake.scriptdir)  # noqa: F821 (snakemake is injected)
import _wf  # noqa: E402

log = _wf.setup(snakemake, "figure_run")  # noqa: F821  -- before numba is imported

import numpy as np  # noqa: E402

import panelsim  # noqa: E402
from panelsim.study.case_table import swimmer_case  # noqa: E402
from panelsim.io import write_dataset  # noqa: E402

out = snakemake.output[0]  # noqa: F821
params = dict(snakemake.params.case)  # noqa: F821
numerics = dict(snakemake.params.numerics)  # noqa: F821
snaps = sorted(float(s) for s in snakemake.params.snapshots) or None  # noqa: F821

case = swimmer_case(params, numerics)
log.info("case %s (%s snapshots): %s", snakemake.wildcards.case,  # noqa: F821
         len(snaps or []), case)
t0 = time.perf_counter()
ds = panelsim.simulate(case, snapshot_cycle_fractions=snaps)   # a failure fails the job loudly
status = "converged" if int(ds["converged"]) else "NOT converged (cycle limit)"
log.info("%s after %d cycles: U_mean=%.6g m/s, C_T_net=%.3g, CoT=%.6g", status,
         int(ds["n_cycles"]), float(ds["U_mean"]), float(ds["C_T_net"]), float(ds["CoT"]))
if snaps:
    # the requested t/T_cycle of each snapshot (simulate stores one snapshot per request, sorted)
    ds = ds.assign(snapshot_fraction=("snapshot", np.asarray(snaps)))
    ds["snapshot_fraction"].attrs.update(units="1", long_name="requested t / T_cycle of the "
                                         "snapshot within the extra cycle after steady state")
    ds.attrs["n_mean_snapshots"] = int(getattr(snakemake.params, "n_mean_snapshots", 0) or 0)  # noqa: F821
ds.attrs["case_id"] = snakemake.wildcards.case  # noqa: F821
ds.attrs["purpose"] = "figure run (workflow/rules/figures.smk)"
ds.attrs["workflow_wall_time"] = time.perf_counter() - t0
write_dataset(ds, out)
log.info("wrote %s (%.1f s)", out, time.perf_counter() - t0)
