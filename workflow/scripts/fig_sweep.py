"""Snakemake script: the figures made from sweep.nc, scaling.nc and normalised.nc alone
(performance, Ct_Cp_unscaled, Ct_and_Cp, Scaling_vs_simulation, mechanism)."""
import sys

sys.path.insert(0, snakemake.scriptdir)  # noqa: F821
import _figures  # noqa: E402

log = _figures.setup(snakemake, "fig_sweep")  # noqa: F821
from panelsim.post import plotting  # noqa: E402

sm = snakemake  # noqa: F821
sw = _figures.open_ds(sm.input.sweep)
sc = _figures.open_ds(sm.input.scaling)
nm = _figures.open_ds(sm.input.normalised)
perf, mech = dict(sm.params.performance), dict(sm.params.mechanism)
figs = {
    "performance": lambda: plotting.performance_figure(sw, nm, Li=perf["Li"], A_star=perf["A_star"]),
    "Ct_Cp_unscaled": lambda: plotting.ct_cp_unscaled_figure(sw),
    "Ct_and_Cp": lambda: plotting.ct_and_cp_figure(sw, sc),
    "Scaling_vs_simulation": lambda: plotting.scaling_vs_simulation_figure(sc),
    "mechanism": lambda: plotting.mechanism_figure(
        sw, sc, nm, Li=mech["Li"], A_star=mech["A_star"],
        highlight=[(h["Li"], h["A_star"]) for h in mech["highlight"]],
        highlight_DC=tuple(mech["highlight_DC"])),
}
for name, make in figs.items():
    _figures.save(make(), getattr(sm.output, name), sm.params.dpi, log)
