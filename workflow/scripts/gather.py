"""Snakemake script: per-case files -> sweep.nc (one dataset along `case`)."""
import sys

sys.path.insert(0, snakemake.scriptdir)  # noqa: F821
import _wf  # noqa: E402

log = _wf.setup(snakemake, "gather")  # noqa: F821
from panelsim import sweep  # noqa: E402

ds = sweep.gather(list(snakemake.input), case_ids=list(snakemake.params.case_ids),  # noqa: F821
                  blocks=dict(snakemake.params.blocks))  # noqa: F821
log.info("%s", sweep.status_summary(ds))
_wf.write(ds, snakemake.output[0])  # noqa: F821
log.info("wrote %s: %d cases, %d variables", snakemake.output[0], ds.sizes["case"],  # noqa: F821
         len(ds.data_vars))
