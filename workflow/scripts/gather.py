"""Snakemake script: per-case files -> sweep.nc (one dataset along `case`).

The case files were checked by rule check_cases; they are checked again here (cheaply) so that a
file changed since then never reaches sweep.nc.
"""
import sys

sys.path.insert(0, snakemake.scriptdir)  # noqa: F821
import _wf  # noqa: E402

log = _wf.setup(snakemake, "gather")  # noqa: F821
from panelsim.study.gather import gather, status_summary  # noqa: E402
from panelsim.io import write_dataset  # noqa: E402

sm = snakemake  # noqa: F821
paths, ids = list(sm.input.cases), list(sm.params.case_ids)
_wf.check_case_files_or_exit(log, sm, paths)
ds = gather(paths, case_ids=ids, blocks=dict(sm.params.blocks))
log.info("%s", status_summary(ds))
write_dataset(ds, sm.output[0])
log.info("wrote %s: %d cases, %d variables", sm.output[0], ds.sizes["case"], len(ds.data_vars))
