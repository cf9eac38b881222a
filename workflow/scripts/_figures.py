"""Shared set-up of the figure scripts (imported after `sys.path.insert(0, snakemake.scriptdir)`).

The scripts are thin: open the netCDF inputs, sample flow fields with ``panelsim.post.flowfield``, draw
with a public ``panelsim.post.plotting`` function, save PNG and PDF. Nothing here simulates.
"""
import _wf


def setup(snakemake, name):
    """Threads, sys.path and logging as every workflow script (_wf.setup); matplotlib without a
    display."""
    log = _wf.setup(snakemake, name)
    import matplotlib
    matplotlib.use("Agg")
    return log


def open_ds(path):
    """Load a netCDF file into memory and close it."""
    import xarray as xr
    with xr.open_dataset(path) as ds:
        return ds.load()


def save(fig, paths, dpi, log):
    from panelsim.post.plotting import save_figure
    for p in save_figure(fig, list(paths), dpi=dpi):
        log.info("wrote %s", p)


def run_notes(runs):
    """Notes for figures of per-case time series: resolution and convergence status."""
    from panelsim.post.plotting import case_config, resolution_note
    notes = []
    for ds in runs:
        c = case_config(ds)
        notes.append(resolution_note(c["N"], c["N_step"]))
        if "status_code" in ds and int(ds["status_code"]) != 0:
            notes.append(f"DC = {c['DC']:g}: NOT converged (|C_T,net| = "
                         f"{abs(float(ds['C_T_net'])):.2g} after {int(ds['n_cycles'])} cycles)")
    return notes
