"""Snakemake script: one swimmer case -> per-case netCDF (atomic write)."""
import sys
import time

sys.path.insert(0, snakemake.scriptdir)  # noqa: F821 (snakemake is injected)
import _wf  # noqa: E402

log = _wf.setup(snakemake, "simulate")  # noqa: F821  -- before numba is imported

from panelsim.study.case_table import case_hash, swimmer_case  # noqa: E402
from panelsim.errors import ParameterError, SolverDivergenceError  # noqa: E402
from panelsim.io import annotate, failed_case_dataset, write_dataset  # noqa: E402

cid = snakemake.wildcards.case  # noqa: F821
# a pid file while this job runs: a later run refuses to start beside it (common.smk)
_wf.register_job(snakemake.params.jobs_dir, cid)  # noqa: F821
out = snakemake.output[0]  # noqa: F821
params = dict(snakemake.params.case)  # noqa: F821
numerics = dict(snakemake.params.numerics)  # noqa: F821

case = swimmer_case(params, numerics)  # config was validated: an error here is a bug, loud
log.info("case %s: %s", cid, case)
simulate, source = _wf.simulator()
log.info("simulator: %s", source)

t0 = time.perf_counter()
try:
    ds = simulate(case)
    status = int(ds["status_code"]) if "status_code" in ds else (0 if int(ds["converged"]) else 1)
    if status == 0:
        log.info("converged after %s cycles: U_mean=%.6g m/s, C_T_net=%.3g, CoT=%.6g",
                 int(ds["n_cycles"]), float(ds["U_mean"]), float(ds["C_T_net"]), float(ds["CoT"]))
    else:
        log.warning("NOT CONVERGED after %s cycles (|C_T,net|=%.3g > tolerance %g): kept with "
                    "status_code=%d, left out of fits", int(ds["n_cycles"]),
                    abs(float(ds["C_T_net"])), case.tolerance, status)
except (ParameterError, SolverDivergenceError) as exc:
    kind = "parameter refused" if isinstance(exc, ParameterError) else "physically failed"
    msg = f"{kind}: {type(exc).__name__}: {exc}"
    log.error("case %s %s -- recorded with status_code=2 (left out of fits)", cid, msg)
    ds = failed_case_dataset(case, msg)
ds.attrs["case_id"] = cid
# the identity of the file, checked before gathering (docs/method.md §8.2)
ds.attrs["case_hash"] = case_hash(case)
ds.attrs["workflow_wall_time"] = time.perf_counter() - t0
write_dataset(annotate(ds), out)   # units and long_name on every known variable
log.info("wrote %s (%.1f s)", out, time.perf_counter() - t0)
