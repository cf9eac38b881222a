"""Cycles to steady state, plain coupling vs speed restarts (panelsim.runs.steady_state), on a subset.

    python benchmarks/bench_acceleration.py [--N 50] [--cases subset|full8|LIST] [--tight]
                                            [--committed results/sweep.nc] [--json out.json]

For each case (Li, A*, DC, f) runs ``acceleration="none"`` and ``"newton"`` from the Garrick start
(u0 = "scaling") at the study's numerics (tolerance 1e-4, steady_cycles 2, min_cycles 3, freeze
15 c) and N = N_step = --N; with --tight also a plain reference at tolerance 1e-6. Prints one row
per case: cycles, restarts, last restart cycle, and relative differences of Ubar and CoT
(newton vs plain, vs the tight reference, vs the committed sweep at N = 150). Cases run one after
another (single process); set NUMBA_NUM_THREADS=1.
"""
import argparse
import json
import time

SUBSET = [(Li, A, DC, 1.0) for Li in (0.04, 0.08, 0.4) for DC in (0.2, 0.5, 1.0)
          for A in (0.3, 0.7)] + [(Li, A, 1.0, 0.2) for Li in (0.04, 0.08, 0.4) for A in (0.3, 0.7)]
FULL8 = [(0.04, 0.7, 1.0, 1.0), (0.04, 0.7, 0.2, 1.0), (0.08, 0.5, 0.5, 1.0),
         (0.4, 0.3, 0.2, 1.0), (0.4, 0.3, 1.0, 1.0), (0.08, 0.3, 1.0, 0.2),
         (0.4, 0.7, 0.5, 1.0), (0.04, 0.3, 1.0, 0.2)]


def run(params, N, acceleration, tolerance=1e-4, max_cycles=400):
    import panelsim

    Li, A, DC, f = params
    case = panelsim.SwimmerCase(Li=Li, A_star=A, DC=DC, f=f, N=N, N_step=N, u0="scaling",
                                freeze_distance=15.0, tolerance=tolerance, steady_cycles=2,
                                min_cycles=3, max_cycles=max_cycles, acceleration=acceleration,
                                merge_spacing=0.0, tree_near_cutoff=12.0)   # no merging
    t0 = time.perf_counter()
    ds = panelsim.simulate(case)
    wall = time.perf_counter() - t0
    return {"cycles": int(ds.n_cycles), "steps": int(ds.attrs["n_steps"]), "wall": wall,
            "U": float(ds.U_mean), "CoT": float(ds.CoT), "C_T": float(ds.C_T),
            "C_P": float(ds.C_P), "eta": float(ds.eta), "converged": int(ds.converged),
            "restarts": int(ds.n_speed_restarts), "last": int(ds.last_restart_cycle),
            "U_cycle": [float(v) for v in ds.U_cycle.values],
            "C_T_net_cycle": [float(v) for v in ds.C_T_net_cycle.values]}


def committed_row(sweep, params):
    Li, A, DC, f = params
    sel = ((abs(sweep.Li - Li) < 1e-9) & (abs(sweep.A_star - A) < 1e-9) & (abs(sweep.DC - DC) < 1e-9)
           & (abs(sweep.f - f) < 1e-9) & (sweep.N == 150) & (sweep.N_step == 150))
    sub = sweep.where(sel, drop=True)
    if sub.sizes["case"] == 0:
        return None
    return {k: float(sub[k].values[0]) for k in ("U_mean", "CoT", "n_cycles")}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--N", type=int, default=50)
    ap.add_argument("--cases", default="subset",
                    help="subset (24 cases), full8, or 'Li,A,DC,f;Li,A,DC,f;...'")
    ap.add_argument("--tight", action="store_true", help="also a plain run at tolerance 1e-6")
    ap.add_argument("--no-plain", action="store_true", help="skip the plain run")
    ap.add_argument("--committed", default=None, help="results/sweep.nc to compare with (N=150)")
    ap.add_argument("--json", default=None, help="write every run's numbers here")
    ap.add_argument("--reuse", default=None,
                    help="JSON of an earlier run: its plain and tight runs are reused")
    ap.add_argument("--tight-max-cycles", type=int, default=400)
    args = ap.parse_args()
    if args.cases == "subset":
        cases = SUBSET
    elif args.cases == "full8":
        cases = FULL8
    else:
        cases = [tuple(float(v) for v in c.split(",")) for c in args.cases.split(";")]
    sweep = None
    if args.committed:
        import xarray as xr

        sweep = xr.open_dataset(args.committed)
    rel = lambda a, b: (a - b) / b  # noqa: E731
    print(f"# N = N_step = {args.N}; tolerance 1e-4 (tight 1e-6), steady 2, min 3, freeze 15 c, "
          "u0 scaling")
    print(f"{'Li':>5} {'A*':>4} {'DC':>4} {'f':>4} | {'plain':>5} {'newton':>6} {'rst':>3} "
          f"{'last':>4} | {'dU/U pl':>8} {'dCoT pl':>8} | {'tight':>5} {'dU/U t':>8} "
          f"{'dCoT t':>8} | {'dU/U c':>8} {'dCoT c':>8}")
    out = []
    old = {}
    if args.reuse:
        old = {tuple(r["case"]): r for r in json.load(open(args.reuse))}
    tot = {"plain": 0, "newton": 0}
    for params in cases:
        rec = {"case": params}
        prev = old.get(tuple(params), {})
        if "plain" in prev:
            rec["plain"] = prev["plain"]
            tot["plain"] += rec["plain"]["cycles"]
        elif not args.no_plain:
            rec["plain"] = run(params, args.N, "none")
            tot["plain"] += rec["plain"]["cycles"]
        rec["newton"] = nw = run(params, args.N, "newton")
        tot["newton"] += nw["cycles"]
        if "tight" in prev:
            rec["tight"] = prev["tight"]
        elif args.tight:
            rec["tight"] = run(params, args.N, "none", tolerance=1e-6,
                               max_cycles=args.tight_max_cycles)
        if sweep is not None:
            rec["committed"] = committed_row(sweep, params)
        out.append(rec)
        pl, tg, cm = rec.get("plain"), rec.get("tight"), rec.get("committed")
        f8 = lambda v: f"{v:+8.1e}"  # noqa: E731
        cols = [f"{params[0]:5.2f} {params[1]:4.1f} {params[2]:4.1f} {params[3]:4.1f} |",
                f"{pl['cycles'] if pl else '-':>5} {nw['cycles']:>6} {nw['restarts']:>3} "
                f"{nw['last']:>4} |",
                (f"{f8(rel(nw['U'], pl['U']))} {f8(rel(nw['CoT'], pl['CoT']))} |" if pl
                 else f"{'-':>8} {'-':>8} |"),
                (f"{tg['cycles']:>5} {f8(rel(nw['U'], tg['U']))} {f8(rel(nw['CoT'], tg['CoT']))} |"
                 if tg else f"{'-':>5} {'-':>8} {'-':>8} |"),
                (f"{f8(rel(nw['U'], cm['U_mean']))} {f8(rel(nw['CoT'], cm['CoT']))}" if cm
                 else f"{'-':>8} {'-':>8}")]
        print(" ".join(cols), flush=True)
        if args.json:
            with open(args.json, "w") as fh:
                json.dump(out, fh)
    n = len(cases)
    print(f"# total cycles: plain {tot['plain']}, newton {tot['newton']} over {n} cases")


if __name__ == "__main__":
    main()
