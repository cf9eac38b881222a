"""Snakemake script: seed figs. generic_flow_field and DC_similarity (vorticity of the wake)."""
import sys

sys.path.insert(0, snakemake.scriptdir)  # noqa: F821
import _figures  # noqa: E402

log = _figures.setup(snakemake, "fig_flow_fields")  # noqa: F821
from panelsim.post import flowfield, plotting  # noqa: E402

sm = snakemake  # noqa: F821
flow = dict(sm.params.flow)
win, h = flow["vorticity_window"], flow["grid_spacing"]

ds = _figures.open_ds(sm.input.generic)
fields = [flowfield.vorticity_field(ds, flowfield.snapshot_index(ds, t), win, h)
          for t in flow["generic_times"]]
notes = _figures.run_notes([ds])
_figures.save(plotting.generic_flow_field_figure(fields, notes=notes),
              sm.output.generic_flow_field, sm.params.dpi, log)

runs = sorted((_figures.open_ds(p) for p in sm.input.runs), key=lambda d: float(d["DC"]))
fields = []
for d in runs:
    frac = min(1.0, flow["similarity_phase"] * float(d["DC"]))
    fields.append(flowfield.vorticity_field(d, flowfield.snapshot_index(d, frac), win, h))
notes = _figures.run_notes(runs) + [f"each at t/T_burst = {flow['similarity_phase']:g} of its burst"]
_figures.save(plotting.dc_similarity_figure(fields, notes=notes), sm.output.DC_similarity,
              sm.params.dpi, log)
