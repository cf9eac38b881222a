"""Snakemake script: sweep.nc -> normalised.nc (CoT-hat, eta-hat, optimal DC, largest saving)."""
import sys

sys.path.insert(0, snakemake.scriptdir)  # noqa: F821
import _wf  # noqa: E402

log = _wf.setup(snakemake, "normalise")  # noqa: F821
import xarray as xr  # noqa: E402

from panelsim.study.gather import annotate_units  # noqa: E402
from panelsim.io import write_dataset  # noqa: E402

from panelsim.study import normalise  # noqa: E402

ref = snakemake.params.reference  # noqa: F821
with xr.open_dataset(snakemake.input[0]) as sweep:  # noqa: F821
    sweep.load()
ds = normalise.normalised_dataset(sweep, N=ref["N"], N_step=ref["N_step"])
log.info("%d intermittent cases, %d valid, %d extrapolated: %s", ds.sizes["case"], int(ds["valid"].sum()),
         int(ds["extrapolated"].sum()), ds.attrs["extrapolated_cases"] or "-")
ms = ds["max_saving"]
log.info("largest saving 1 - min CoT_hat = %.3f at Li=%s, A*=%s, DC=%s (extrapolated=%s; seed: 0.60)",
         float(ms), ms.attrs["Li"], ms.attrs["A_star"], ms.attrs["DC"], ms.attrs["extrapolated"])
write_dataset(annotate_units(ds), snakemake.output[0])  # noqa: F821
