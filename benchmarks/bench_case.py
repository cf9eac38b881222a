"""Whole self-propelled cases, the plain path and a new path side by side on the same cases.

    python benchmarks/bench_case.py [--cases dense|Li,A,DC,f;...] [--new-acceleration newton]
                                    [--new-merge-spacing 1.0] [--new-near-cutoff 6]
                                    [--fixed-cycles K] [--N 150] [--N-step 150] [--u0 scaling]
                                    [--wake-method fast|direct] [--freeze 15] [--threads 1]

Every case runs twice, one run after the other in this process: the plain path (``acceleration
= "none"``, no wake merging, the treecode's defaults: the seed study's numerics) and the new path
(``--new-acceleration``, panelsim.runs.steady_state; ``merge_spacing = --new-merge-spacing`` delta,
panelsim.flow.wake_merge; the exact-kernel radius for wake targets ``--new-near-cutoff`` delta,
docs/method.md §6.1 and §4.6), to the seed's steady-state criterion (tolerance 1e-4,
steady_cycles 2, min_cycles 3) from u0. ``--fixed-cycles K`` instead runs exactly K cycles
(tolerance 0, no speed restarts: a throughput measurement). The default cases are the dense-wake
pair of the performance targets: Li 0.4 / A* 0.3 / DC 0.2 (slow swimmer, wake spacing ~0.05 delta)
and Li 0.04 / A* 0.7 / DC 0.2. Prints one row per case: cycles, steps, wall time, steps/s, Ubar
and CoT of each path, the new path's restarts and its Ubar and CoT relative to the plain path;
then the total cycles per path and the steps/s ratio of the first case to the second per path,
with numba's thread count and the load average before and after.
"""
import os

# see bench_step.py: the OpenMP layer stalled under load on this 2-core machine
os.environ.setdefault("NUMBA_THREADING_LAYER", "workqueue")
os.environ.setdefault("OMP_WAIT_POLICY", "passive")

import argparse  # noqa: E402
import dataclasses  # noqa: E402
import time  # noqa: E402

DENSE_PAIR = [(0.4, 0.3, 0.2, 1.0), (0.04, 0.7, 0.2, 1.0)]


def run_case(kw, near_cutoff=None):
    """simulate(SwimmerCase(**kw)) with the wake targets' exact-kernel radius ``near_cutoff``
    delta (None: the Numerics default); returns (dataset, wall seconds)."""
    import panelsim
    import panelsim.flow.simulation as simmod

    orig = simmod.wake_model
    if near_cutoff is not None:
        simmod.wake_model = lambda num, chord: orig(
            dataclasses.replace(num, tree_near_cutoff=near_cutoff), chord)
    try:
        case = panelsim.SwimmerCase(**kw)
        t0 = time.perf_counter()
        ds = panelsim.simulate(case)
        return ds, time.perf_counter() - t0
    finally:
        simmod.wake_model = orig


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", default="dense", help="'dense' or 'Li,A,DC,f;Li,A,DC,f;...'")
    ap.add_argument("--new-acceleration", default="newton", help="acceleration of the new path")
    ap.add_argument("--new-merge-spacing", type=float, default=1.0,
                    help="merge_spacing of the new path, delta (0: off)")
    ap.add_argument("--new-near-cutoff", type=float, default=None,
                    help="exact-kernel radius for wake targets on the new path, delta "
                         "(default: the Numerics default, 12)")
    ap.add_argument("--fixed-cycles", type=int, default=None,
                    help="run exactly this many cycles (no restarts; throughput only)")
    ap.add_argument("--u0", default="scaling", help="initial speed, m/s, or 'scaling' (default)")
    ap.add_argument("--threads", type=int, default=1, help="numba threads (default 1)")
    ap.add_argument("--wake-method", default="fast", choices=("fast", "direct"))
    ap.add_argument("--freeze", type=float, default=15.0, help="freeze distance, chords (15)")
    ap.add_argument("--N", type=int, default=150, help="body panels (default 150)")
    ap.add_argument("--N-step", type=int, default=150, help="steps per burst period (150)")
    args = ap.parse_args()

    import numba

    numba.set_num_threads(args.threads)
    cases = DENSE_PAIR if args.cases == "dense" else [
        tuple(float(v) for v in c.split(",")) for c in args.cases.split(";")]
    u0 = args.u0 if args.u0 == "scaling" else float(args.u0)
    new_accel = "none" if args.fixed_cycles else args.new_acceleration
    load0 = os.getloadavg()
    print(f"# numba {numba.__version__} threads={numba.get_num_threads()}; N={args.N} "
          f"N_step={args.N_step} u0={args.u0} wake_method={args.wake_method} "
          f"freeze={args.freeze} c; "
          + (f"fixed {args.fixed_cycles} cycles" if args.fixed_cycles else
             "to steady state (tolerance 1e-4, steady 2, min 3)")
          + f"; new path: acceleration={new_accel} merge_spacing={args.new_merge_spacing} "
          f"near_cutoff={args.new_near_cutoff or 'default'}"
          + f"; load {load0[0]:.2f} {load0[1]:.2f} {load0[2]:.2f}", flush=True)
    side = f"{'cyc':>4} {'steps':>6} {'wall_s':>7} {'steps/s':>8} {'Ubar':>9} {'CoT':>10}"
    print(f"{'':>20} | {'plain':^47} | {'new':^51} |")
    print(f"{'Li':>5} {'A*':>4} {'DC':>4} {'f':>4} | {side} | {side} {'rst':>3} | "
          f"{'dU/U':>8} {'dCoT':>8}")
    rate = {"plain": [], "new": []}
    total = {"plain": 0, "new": 0}
    for Li, A, DC, f in cases:
        # the plain path explicitly (the package's defaults are now the study's numerics)
        kw = dict(Li=Li, A_star=A, DC=DC, f=f, N=args.N, N_step=args.N_step, u0=u0,
                  wake_method=args.wake_method, freeze_distance=args.freeze,
                  acceleration="none", merge_spacing=0.0, tree_near_cutoff=12.0)
        if args.fixed_cycles:
            kw.update(tolerance=1e-300, max_cycles=args.fixed_cycles)
        cols, res = [], {}
        for path, extra, cut in (("plain", {}, None),
                                 ("new", {"acceleration": new_accel,
                                          "merge_spacing": args.new_merge_spacing},
                                  args.new_near_cutoff)):
            ds, wall = run_case({**kw, **extra}, cut)
            steps, cycles = int(ds.attrs["n_steps"]), int(ds.n_cycles.item())
            total[path] += cycles
            rate[path].append(steps / wall)
            res[path] = (ds.U_mean.item(), ds.CoT.item())
            cols.append(f"{cycles:>4} {steps:>6} {wall:7.1f} {steps / wall:8.1f} "
                        f"{ds.U_mean.item():9.6f} {ds.CoT.item():10.4e}"
                        + (f" {int(ds.n_speed_restarts.item()):>3}" if path == "new" else ""))
        dU = res["new"][0] / res["plain"][0] - 1
        dC = res["new"][1] / res["plain"][1] - 1
        print(f"{Li:5.2f} {A:4.1f} {DC:4.1f} {f:4.1f} | {cols[0]} | {cols[1]} | "
              f"{dU:+8.1e} {dC:+8.1e}", flush=True)
    print(f"# total cycles: plain {total['plain']}, new {total['new']}")
    if len(cases) >= 2:
        for path, r in rate.items():
            print(f"# steps/s ratio, first case / second case ({path}): {r[0] / r[1]:.3f}")
    load1 = os.getloadavg()
    print(f"# load after {load1[0]:.2f} {load1[1]:.2f} {load1[2]:.2f}", flush=True)


if __name__ == "__main__":
    main()
