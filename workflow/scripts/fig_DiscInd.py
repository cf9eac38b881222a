"""Snakemake script: seed fig. DiscInd (mean speed and CoT vs N_step and N)."""
import sys

sys.path.insert(0, snakemake.scriptdir)  # noqa: F821
import _figures  # noqa: E402

log = _figures.setup(snakemake, "fig_DiscInd")  # noqa: F821
from panelsim.post import plotting  # noqa: E402
from panelsim.study.gather import gather  # noqa: E402

paths = list(snakemake.input.runs)  # noqa: F821
ds = gather(paths, case_ids=[p.rsplit("/", 1)[-1][:-3] for p in paths])
notes = []
bad = [str(c) for c, s in zip(ds["case"].values, ds["status_code"].values) if int(s) != 0]
if bad:
    notes.append("not converged: " + ", ".join(bad))
fig = plotting.discretisation_figure(ds, snakemake.params.N_ref, snakemake.params.N_step_ref,  # noqa: F821
                                     notes=notes)
_figures.save(fig, snakemake.output, snakemake.params.dpi, log)  # noqa: F821
