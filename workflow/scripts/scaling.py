"""Snakemake script: sweep.nc -> scaling.nc (c1..c5, U_scale, CoT_scale, R_U, R_CoT)."""
import sys

sys.path.insert(0, snakemake.scriptdir)  # noqa: F821
import _wf  # noqa: E402

log = _wf.setup(snakemake, "scaling")  # noqa: F821
import xarray as xr  # noqa: E402

from panelsim.study.gather import annotate_units  # noqa: E402
from panelsim.io import write_dataset  # noqa: E402

from panelsim.study import scaling  # noqa: E402

ref = snakemake.params.reference  # noqa: F821
with xr.open_dataset(snakemake.input[0]) as sweep:  # noqa: F821
    sweep.load()
ds = scaling.scaling_dataset(sweep, N=ref["N"], N_step=ref["N_step"])
log.info("fit on %d converged cases at N=%d, N_step=%d", int(ds["n_fit"]), ref["N"], ref["N_step"])
for c in ("c1", "c2", "c3", "c4", "c5"):
    log.info("%s = %.4g +- %.2g   (seed %.4g)", c, float(ds[c]), float(ds[f"{c}_stderr"]),
             float(ds[f"{c}_seed"]))
for r in ("R_U", "R_CoT", "R_CoT_pred"):
    v = ds[f"max_abs_{r}_minus_1"]
    log.info("max |%s - 1| = %.4g at %s", r, float(v), v.attrs.get("case", ""))
log.info("%s", scaling.SEED_NOTE)
write_dataset(annotate_units(ds), snakemake.output[0])  # noqa: F821
