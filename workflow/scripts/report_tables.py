"""Snakemake script: the report's tables -> scaling_table.html, run_statistics.html (+ .csv).

The scaling-law table: the fitted c1..c5 with standard errors beside the seed's printed values
and Garrick's theory, the fit quality and the largest deviations of R_U and R_CoT
(docs/method.md §8.3). Run statistics: cases, converged / not converged / failed, cycles, time
steps and wall times, from sweep.nc and the per-case benchmark files.
"""
import csv
import html
import sys
from pathlib import Path

sys.path.insert(0, snakemake.scriptdir)  # noqa: F821
import _wf  # noqa: E402

log = _wf.setup(snakemake, "report_tables")  # noqa: F821
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from panelsim.study.gather import run_statistics  # noqa: E402

sm = snakemake  # noqa: F821


def write_table(rows, header, title, note, html_path, csv_path):
    with open(csv_path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows(rows)
    cells = "\n".join("<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in r) + "</tr>"
                      for r in rows)
    head = "".join(f"<th>{html.escape(h)}</th>" for h in header)
    Path(html_path).write_text(
        "<!DOCTYPE html><html><head><meta charset='utf-8'><title>" + html.escape(title)
        + "</title><style>table{border-collapse:collapse;font-family:sans-serif}"
        "td,th{border:1px solid #999;padding:3px 8px;text-align:right}"
        "td:first-child,th:first-child{text-align:left}</style></head><body>"
        f"<h3>{html.escape(title)}</h3><table><tr>{head}</tr>\n{cells}\n</table>"
        f"<p>{html.escape(note)}</p></body></html>\n")


def fmt(v, spec=".4g"):
    v = float(v)
    return format(v, spec) if np.isfinite(v) else "-"


with xr.open_dataset(sm.input.scaling) as sc:
    rows = []
    for c in ("c1", "c2", "c3", "c4", "c5"):
        garrick = fmt(sc[f"{c}_garrick"]) if f"{c}_garrick" in sc else "-"
        rows.append([c, fmt(sc[c]), fmt(sc[f"{c}_stderr"], ".2g"), fmt(sc[f"{c}_seed"]), garrick])
    rows += [
        ["thrust fit R^2", fmt(sc["thrust_fit_r2"]), "", "", ""],
        ["power fit R^2", fmt(sc["power_fit_r2"]), "", "", ""],
        ["cases in the fits", int(sc["n_fit"]), "", "", ""],
        ["max |R_U - 1|", fmt(sc["max_abs_R_U_minus_1"]), "",
         fmt(sc.attrs.get("seed_max_abs_R_U_minus_1", np.nan)), ""],
        ["max |R_CoT - 1|", fmt(sc["max_abs_R_CoT_minus_1"]), "",
         fmt(sc.attrs.get("seed_max_abs_R_CoT_minus_1", np.nan)), ""],
    ]
    note = (f"Fits on the converged cases at N = {sc.attrs.get('reference_N')}, "
            f"N_step = {sc.attrs.get('reference_N_step')}. " + str(sc.attrs.get("seed_note", "")))
write_table(rows, ["quantity", "this study", "std. error", "seed", "Garrick"],
            "Scaling laws: C_T/DC = c1 - c2 w(k), C_P/DC = c3 + c4 phi1 + c5 phi2", note,
            sm.output.scaling_html, sm.output.scaling_csv)

with xr.open_dataset(sm.input.sweep) as sw:
    stats = run_statistics(sw)
bench = [Path(p) for p in sm.params.benchmarks if Path(p).exists()]
if bench:   # Snakemake's own per-job timing (s), a cross-check of the cases' wall_time
    secs = [float(next(csv.DictReader(open(p), delimiter="\t"))["s"]) for p in bench]
    stats["simulate jobs timed (benchmarks/)"] = len(secs)
    stats["simulate job time, sum (h)"] = f"{sum(secs) / 3600.0:.3f}"
write_table(list(stats.items()), ["statistic", "value"], "Run statistics of the sweep",
            f"From {sm.input.sweep} and {len(bench)} benchmark files.",
            sm.output.stats_html, sm.output.stats_csv)
log.info("wrote %s", ", ".join(map(str, sm.output)))
