"""Snakemake script: seed fig. velocity from per-case time series."""
import sys

sys.path.insert(0, snakemake.scriptdir)  # noqa: F821
import _figures  # noqa: E402

log = _figures.setup(snakemake, "fig_velocity")  # noqa: F821
from panelsim.post import plotting  # noqa: E402

runs = [_figures.open_ds(p) for p in snakemake.input.runs]  # noqa: F821
notes = _figures.run_notes(runs)
u0 = {float(plotting.case_config(r).get("u0_used", float("nan"))) for r in runs}
notes.append("start speed U0 = " + ", ".join(f"{u:.3g}" for u in sorted(u0)) + " m/s")
fig = plotting.velocity_figure(runs, notes=notes)
_figures.save(fig, snakemake.output, snakemake.params.dpi, log)  # noqa: F821
