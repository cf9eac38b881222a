"""Snakemake script: the school example study's figures (panelsim.post.plotting.school;
docs/method.md §7) -- settled gap (or contact) and CoT ratios against the follower's lag, the
follower's thrust against a fixed gap, and its per-step C_T under impingement."""
import json
import sys

sys.path.insert(0, snakemake.scriptdir)  # noqa: F821
import _figures  # noqa: E402

sm = snakemake  # noqa: F821
log = _figures.setup(sm, "fig_school")
import pandas as pd  # noqa: E402

from panelsim.post.plotting import resolution_note  # noqa: E402
from panelsim.post.plotting.school import (follower_thrust_map_figure,  # noqa: E402
                                      follower_thrust_series_figure, school_cot_ratio_figure,
                                      school_gap_figure)

s = dict(sm.params.study)
note = [resolution_note(s["N"], s["N_step"])]
table = pd.read_csv(sm.input.table)
table["gap_history"] = table["gap_history"].map(json.loads)
thrust_map = pd.concat([pd.read_csv(p) for p in sm.input.thrust_map], ignore_index=True)
runs = [_figures.open_ds(p) for p in sm.input.tandem]
dpi = int(sm.params.dpi)
_figures.save(school_gap_figure(table, note), [sm.output.gap], dpi, log)
_figures.save(school_cot_ratio_figure(table, note), [sm.output.cot], dpi, log)
_figures.save(follower_thrust_map_figure(thrust_map, note), [sm.output.thrust_map], dpi, log)
_figures.save(follower_thrust_series_figure(runs), [sm.output.tandem], dpi, log)
