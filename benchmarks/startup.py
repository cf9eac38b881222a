"""Start-up cost: `import panelsim`, a tiny case's whole process, and the study's overhead.

    python benchmarks/startup.py                # 5 repeats each, warm caches
    python benchmarks/startup.py --repeat 9 --results results

Prints one table:
* ``import panelsim`` in a fresh interpreter (median of the repeats), and ``import panelsim;
  panelsim.SwimmerCase`` (the case classes with their gaits);
* a tiny case's process from start to finish: ``python -m panelsim prescribed`` at N = N_step = 24,
  one cycle (median), and the same for ``run`` (a tiny self-propelled case);
* the study's non-simulation overhead per case job, from a finished ``snakemake -j2`` run: the
  Snakemake benchmark's wall time of each simulate job minus the simulation's own ``wall_time``
  in its case file (median and total), when ``RESULTS/benchmarks/simulate/*.tsv`` exist.

Each timing runs after one untimed warm-up (Numba's caches built); the first, cold, process is
reported apart. Goals (issue 21, on the 2-core machine): import <= 0.5 s, tiny case <= 1.2 s.
"""
import argparse
import glob
import os
import statistics
import subprocess
import sys
import tempfile
import time


def _wall(cmd, env):
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0


def _median_wall(cmd, env, repeat):
    first = _wall(cmd, env)
    return first, statistics.median(_wall(cmd, env) for _ in range(repeat))


def _study_overhead(results):
    import xarray as xr

    rows = []
    for tsv in sorted(glob.glob(os.path.join(results, "benchmarks", "simulate", "*.tsv"))):
        case = os.path.splitext(os.path.basename(tsv))[0]
        nc = os.path.join(results, "cases", case + ".nc")
        if not os.path.exists(nc):
            continue
        with open(tsv) as fh:
            header, values = fh.readline().split("\t"), fh.readline().split("\t")
        job = float(values[header.index("s")])
        with xr.open_dataset(nc) as ds:
            sim = float(ds.attrs.get("wall_time", "nan"))
        rows.append(job - sim)
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--results", default="results")
    a = ap.parse_args(argv)
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
    py = sys.executable
    out = os.path.join(tempfile.mkdtemp(), "tiny.nc")
    timings = [
        ("import panelsim", [py, "-c", "import panelsim"]),
        ("import panelsim; panelsim.SwimmerCase", [py, "-c", "import panelsim; panelsim.SwimmerCase"]),
        ("tiny prescribed case (process)",
         [py, "-m", "panelsim", "prescribed", "--k", "1", "--A-star", "0.5", "--N", "24",
          "--N-step", "24", "--cycles", "1", "-o", out]),
        ("tiny run case (process)",
         [py, "-m", "panelsim", "run", "--Li", "0.4", "--A-star", "0.7", "--DC", "1", "--f", "1", "--N", "24",
          "--N-step", "24", "--max-cycles", "3", "--min-cycles", "2", "--steady-cycles", "2",
          "-o", out]),
    ]
    print(f"{'what':42s} {'first (s)':>10s} {'median (s)':>11s}")
    for name, cmd in timings:
        first, med = _median_wall(cmd, env, a.repeat)
        print(f"{name:42s} {first:10.3f} {med:11.3f}", flush=True)
    over = _study_overhead(a.results)
    if over:
        print(f"{'study: overhead per simulate job':42s} {'':10s} {statistics.median(over):11.3f}"
              f"   ({len(over)} jobs, total {sum(over):.0f} s of job time)")
    else:
        print(f"study overhead: no {a.results}/benchmarks/simulate/*.tsv with case files "
              "(run snakemake -j2 first)")


if __name__ == "__main__":
    main()
