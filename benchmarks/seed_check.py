"""Before/after check of the seed study: re-run a handful of committed cases and compare.

Runs each case with the committed config's numerics (exactly as the workflow does) and prints its
scalars next to the values in results/sweep.nc. Any solver change that must not move the seed's
numbers is checked with this script (docs/method.md §12.1).

    python benchmarks/seed_check.py                 # the default handful, full resolution
    python benchmarks/seed_check.py --json out.json # also store the numbers

BLAS runs on one thread, as in the workflow's jobs (workflow/rules/simulate.smk): a threaded
BLAS sums in another order, which moves the scalars by up to ~1e-7 and hides a real change.
"""
import argparse
import json
import os
import time

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import xarray as xr  # noqa: E402  (after the BLAS thread setting)
import yaml  # noqa: E402

from panelsim import simulate  # noqa: E402
from panelsim.study.case_table import case_table, swimmer_case  # noqa: E402
from panelsim.study.config import effective_config  # noqa: E402

DEFAULT_CASES = ["Li0.080_f1.00_DC0.50_A0.50", "Li0.040_f1.00_DC1.00_A0.70",
                 "Li0.040_f1.00_DC0.20_A0.70", "Li0.400_f0.60_DC1.00_A0.30"]
METRICS = ("U_mean", "CoT", "C_T", "C_P", "eta", "n_cycles")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("cases", nargs="*", default=DEFAULT_CASES)
    ap.add_argument("--config", default="config.yaml")
    ap.add_argument("--sweep", default="results/sweep.nc")
    ap.add_argument("--json")
    a = ap.parse_args(argv)
    with open(a.config) as fh:
        config = effective_config(yaml.safe_load(fh))   # schema defaults filled in
    table = case_table(config)
    committed = xr.open_dataset(a.sweep)
    out = {}
    print(f"{'case':34s} {'metric':8s} {'now':>14s} {'committed':>14s} {'rel diff':>10s}")
    for cid in a.cases:
        row = table[cid]
        case = swimmer_case(row, config["numerics"])
        t0 = time.perf_counter()
        ds = simulate(case)
        wall = time.perf_counter() - t0
        out[cid] = {m: float(ds[m]) for m in METRICS}
        out[cid]["wall_s"] = wall
        ref = committed.sel(case=cid)
        for m in METRICS:
            now, then = float(ds[m]), float(ref[m])
            rel = abs(now - then) / abs(then) if then else abs(now)
            print(f"{cid:34s} {m:8s} {now:14.8g} {then:14.8g} {rel:10.2e}")
        print(f"{cid:34s} wall {wall:.1f} s", flush=True)
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(out, fh, indent=1)


if __name__ == "__main__":
    main()
