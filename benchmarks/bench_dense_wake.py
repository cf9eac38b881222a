"""Dense wakes: steps/s and accuracy of wake-node merging and of a smaller exact-kernel radius.

    python benchmarks/bench_dense_wake.py [--cycles 12] [--N 150] [--method fast]
                                          [--variants base,m0.25,m0.5,m0.5c6] [--no-fast-case]

Runs Li 0.4 / A* 0.3 / DC 0.2 (slow swimmer, shed spacing ~0.05 delta) for --cycles cycles from
the Garrick start (plain coupling, --method wake evaluation, freeze 15 c, single thread) with
each variant:

* base     no merging, the treecode's defaults (the reference of the difference columns);
* mS       ``merge_spacing = S`` (Numerics, docs/method.md §4.6): same-sign runs of free nodes of
           extent < S delta, more than 1 chord behind the TE, merged every 50 steps;
* mScK     the same with the treecode's exact-kernel radius for wake targets K delta (default 12;
           fast method only);

then (unless --no-fast-case) the base path for Li 0.04 / A* 0.7 / DC 0.2, the fast swimmer of
the ratio target. Prints steps/s, wake nodes at the end and, per variant, the max difference
over the cycles of the cycle-mean U (relative) and C_T,net (absolute), and the relative
difference of the last cycle's mean thrust and power. Run with --method direct --N 50 to measure
against the direct sums.
"""
import argparse
import dataclasses
import os
import re
import time

os.environ.setdefault("NUMBA_THREADING_LAYER", "workqueue")


def parse_variant(name):
    """'base' -> (0, None); 'm0.5' -> (0.5, None); 'm0.5c6' -> (0.5, 6.0)."""
    if name == "base":
        return 0.0, None
    m = re.fullmatch(r"m([0-9.]+)(?:c([0-9.]+))?", name)
    if not m:
        raise SystemExit(f"unknown variant {name!r}: base, mS or mScK")
    return float(m.group(1)), (float(m.group(2)) if m.group(2) else None)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cycles", type=int, default=12)
    ap.add_argument("--N", type=int, default=150)
    ap.add_argument("--method", default="fast", choices=("fast", "direct"))
    ap.add_argument("--variants", default="base,m0.25,m0.5,m0.5c6")
    ap.add_argument("--no-fast-case", action="store_true")
    args = ap.parse_args()

    import numba
    import numpy as np

    import panelsim
    import panelsim.flow.simulation as simmod

    numba.set_num_threads(1)
    orig_model = simmod.wake_model
    nodes = {}

    def run(params, variant):
        Li, A, DC = params
        spacing, cut = parse_variant(variant)
        case = panelsim.SwimmerCase(Li=Li, A_star=A, DC=DC, f=1.0, N=args.N, N_step=args.N,
                                    u0="scaling", freeze_distance=15.0, tolerance=1e-300,
                                    max_cycles=args.cycles, wake_method=args.method,
                                    merge_spacing=spacing, acceleration="none",
                                    tree_near_cutoff=12.0)   # plain unless the variant says

        def model(num, chord):
            if cut is not None:
                num = dataclasses.replace(num, tree_near_cutoff=cut)
            m = orig_model(num, chord)
            orig_freeze = m.freeze

            def freeze(wake, te_x, te_z):   # records the node count (merging comes after)
                orig_freeze(wake, te_x, te_z)
                nodes["last"] = wake.n
            m.freeze = freeze
            return m
        simmod.wake_model = model
        try:
            t0 = time.perf_counter()
            ds = panelsim.simulate(case)
            wall = time.perf_counter() - t0
        finally:
            simmod.wake_model = orig_model
        return ds, wall, nodes["last"]

    print(f"# N = N_step = {args.N}, {args.cycles} cycles from the Garrick start, plain coupling, "
          f"{args.method} wake, freeze 15 c, 1 thread; load {os.getloadavg()[0]:.2f}")
    print(f"{'case':>18} {'variant':>7} | {'steps':>6} {'wall_s':>7} {'steps/s':>8} {'nodes':>6} | "
          f"{'max dU/U':>9} {'max dCTnet':>10} {'dT/T':>9} {'dP/P':>9}")
    dense = (0.4, 0.3, 0.2)
    ref = None
    rates = {}
    for variant in args.variants.split(","):
        ds, wall, nn = run(dense, variant)
        steps = int(ds.attrs["n_steps"])
        rates[variant] = steps / wall
        cyc = {"U": ds.U_cycle.values, "C": ds.C_T_net_cycle.values}
        if ref is None:
            ref = (ds, cyc)
            diffs = f"{'-':>9} {'-':>10} {'-':>9} {'-':>9}"
        else:
            dU = np.max(np.abs(cyc["U"] / ref[1]["U"] - 1))
            dC = np.max(np.abs(cyc["C"] - ref[1]["C"]))
            dT = float(ds.thrust_mean) / float(ref[0].thrust_mean) - 1
            dP = float(ds.power_mean) / float(ref[0].power_mean) - 1
            diffs = f"{dU:9.1e} {dC:10.1e} {dT:+9.1e} {dP:+9.1e}"
        print(f"{'Li0.4 A0.3 DC0.2':>18} {variant:>7} | {steps:>6} {wall:7.1f} "
              f"{steps / wall:8.1f} {nn:>6} | {diffs}", flush=True)
    if args.no_fast_case:
        return
    ds, wall, nn = run((0.04, 0.7, 0.2), "base")
    steps = int(ds.attrs["n_steps"])
    fast_rate = steps / wall
    print(f"{'Li0.04 A0.7 DC0.2':>18} {'base':>7} | {steps:>6} {wall:7.1f} {fast_rate:8.1f} "
          f"{nn:>6} |")
    for v, r in rates.items():
        print(f"# steps/s ratio dense ({v}) / Li 0.04 (base): {r / fast_rate:.3f}")
    print(f"# load after {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
