"""Figures of the seed (Akoz & Moored 2018) from the study's netCDF results.

Every ``*_figure`` function takes xarray Datasets (per-case files, ``sweep.nc``, ``scaling.nc``,
``normalised.nc``, or sampled flow fields) and returns a :class:`matplotlib.figure.Figure`. Nothing
here simulates, shows a window or touches pyplot's global state: figures are built on
``matplotlib.figure.Figure`` directly and written with :func:`save_figure`. Plotting only draws:
the flow fields are computed by :mod:`panelsim.post.flowfield` (re-exported here for convenience).

Modules by figure family:

* :mod:`.style` -- rc settings, colours per DC / A*, markers per Li, legends, notes, :func:`pick`,
  :func:`save_figure`;
* :mod:`.timeseries` -- ``velocity``, ``thrust_over_cycle``, ``DiscInd``;
* :mod:`.sweep` -- ``performance``, ``mechanism``;
* :mod:`.scaling_laws` -- ``Ct_Cp_unscaled``, ``Ct_and_Cp``, ``Scaling_vs_simulation``;
* :mod:`.flowfields` -- ``generic_flow_field``, ``DC_similarity``, ``average_jet``;
* :mod:`.animation` -- the wake over one cycle as a GIF (``panelsim animate``).
"""
from ..flowfield import (case_config, mean_snapshot_indices, mean_velocity_field,
                         snapshot_fractions, snapshot_index, vorticity_field)
from .animation import animate_wake
from .flowfields import (average_jet_figure, dc_similarity_figure, generic_flow_field_figure,
                         vorticity_panels_figure)
from .scaling_laws import ct_and_cp_figure, ct_cp_unscaled_figure, scaling_vs_simulation_figure
from .style import (RC, WIDTH, astar_color, dc_color, fraction_label, li_marker, pick,
                    resolution_note, save_figure)
from .sweep import mechanism_figure, performance_figure
from .timeseries import (discretisation_figure, last_cycle, thrust_over_cycle_figure,
                         velocity_figure)

__all__ = [
    "WIDTH", "RC", "dc_color", "astar_color", "li_marker", "save_figure", "pick",
    "resolution_note", "case_config", "fraction_label",
    "velocity_figure", "thrust_over_cycle_figure", "discretisation_figure", "last_cycle",
    "performance_figure", "mechanism_figure",
    "ct_cp_unscaled_figure", "ct_and_cp_figure", "scaling_vs_simulation_figure",
    "snapshot_fractions", "snapshot_index", "mean_snapshot_indices", "vorticity_field",
    "mean_velocity_field", "vorticity_panels_figure", "generic_flow_field_figure",
    "dc_similarity_figure", "average_jet_figure", "animate_wake",
]
