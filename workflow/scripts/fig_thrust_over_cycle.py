"""Snakemake script: seed fig. thrust_over_cycle from per-case time series."""
import sys

sys.path.insert(0, snakemake.scriptdir)  # noqa: F821
import _figures  # noqa: E402

log = _figures.setup(snakemake, "fig_thrust_over_cycle")  # noqa: F821
from panelsim.post import plotting  # noqa: E402

runs = [_figures.open_ds(p) for p in snakemake.input.runs]  # noqa: F821
fig = plotting.thrust_over_cycle_figure(runs, notes=_figures.run_notes(runs))
_figures.save(fig, snakemake.output, snakemake.params.dpi, log)  # noqa: F821
