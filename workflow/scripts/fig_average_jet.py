"""Snakemake script: seed fig. average_jet (continuous swimmer at the matched frequency vs the
intermittent swimmer: vorticity and time-averaged streamwise velocity)."""
import json
import sys

sys.path.insert(0, snakemake.scriptdir)  # noqa: F821
import _figures  # noqa: E402

log = _figures.setup(snakemake, "fig_average_jet")  # noqa: F821
from panelsim.post import flowfield, plotting  # noqa: E402

sm = snakemake  # noqa: F821
flow = dict(sm.params.flow)
win, h = flow["mean_window"], flow["grid_spacing"]
with open(sm.input.match) as fh:
    match = json.load(fh)
cont = _figures.open_ds(sm.input.continuous)
inter = _figures.open_ds(sm.input.intermittent)
vc = flowfield.vorticity_field(cont, flowfield.snapshot_index(cont, 1.0), win, h)
vi = flowfield.vorticity_field(inter, flowfield.snapshot_index(inter, 1.0), win, h)
log.info("time-averaging the velocity fields (%d + %d snapshots)",
         len(flowfield.mean_snapshot_indices(cont)), len(flowfield.mean_snapshot_indices(inter)))
mc = flowfield.mean_velocity_field(cont, win, h)
mi = flowfield.mean_velocity_field(inter, win, h)
notes = _figures.run_notes([cont, inter])
notes.append(f"continuous f = {match['f']:.2f} Hz: log-log interpolation of the f-sweep to "
             f"U = {match['U_target']:.3f} m/s" + (" (EXTRAPOLATED)" if match["extrapolated"] else ""))
notes += match.get("notes", [])
fig = plotting.average_jet_figure(vc, vi, mc, mi, notes=notes)
_figures.save(fig, sm.output, sm.params.dpi, log)
