"""The wake's memory of a speed restart: jumped run vs the plain run's C_T,net at the same speed.

    python benchmarks/bench_restart_memory.py --reference /tmp/sub50.json [--N 50] [--after 8]

--reference is the JSON written by bench_acceleration.py --tight (plain runs at tolerance 1e-6,
same N). In a plain run near steady state the cycle-mean C_T,net is a function of the cycle-mean
speed alone (the slow mode changes U by < 1 % per cycle): C_qs(U) = a + b ln(U / U*), fitted to
the reference's cycles from the 4th on within 5 % of U*. Each case is run again with ONE speed
restart (the one-point estimate after cycle 2, panelsim.runs.steady_state) and then --after plain
cycles. For cycle k after the restart the table gives

    memory_k = (C_T,net,k - C_qs(U_k)) / |C_qs(U_before) - C_qs(U_after)|,

the fraction of the restart's step in C_T,net that the wake still remembers (0: none), and the
absolute difference C_T,net,k - C_qs(U_k) to compare with the tolerance 1e-4.
"""
import argparse
import json
import math

import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reference", required=True)
    ap.add_argument("--N", type=int, default=50)
    ap.add_argument("--after", type=int, default=8)
    ap.add_argument("--cases", default=None, help="'Li,A,DC,f;...' (default: every reference case)")
    args = ap.parse_args()

    import panelsim
    import panelsim.runs.swimmer as sw
    from panelsim.runs.steady_state import NewtonSpeedRestart

    refs = json.load(open(args.reference))
    if args.cases:
        want = [tuple(float(v) for v in c.split(",")) for c in args.cases.split(";")]
        refs = [r for r in refs if tuple(r["case"]) in want]
    print(f"# N = N_step = {args.N}; one restart after cycle 2, then {args.after} plain cycles")
    print(f"{'Li':>5} {'A*':>4} {'DC':>4} {'f':>4} {'jump %':>7} | memory_k, k = 1.. (fraction) "
          "| dC_k, k = 1, 2, 3")
    for r in refs:
        Li, A, DC, f = r["case"]
        tg = r["tight"]
        Us = tg["U"]
        U = np.array(tg["U_cycle"][3:])
        C = np.array(tg["C_T_net_cycle"][3:])
        sel = np.abs(U / Us - 1.0) < 0.05
        if sel.sum() < 3:
            continue
        b, a = np.polyfit(np.log(U[sel] / Us), C[sel], 1)
        cqs = lambda u: a + b * math.log(u / Us)  # noqa: E731
        orig = sw.speed_policy
        sw.speed_policy = lambda case, m, T: NewtonSpeedRestart(m, T, max_restarts=1)
        try:
            case = panelsim.SwimmerCase(Li=Li, A_star=A, DC=DC, f=f, N=args.N, N_step=args.N,
                                        u0="scaling", freeze_distance=15.0, tolerance=1e-12,
                                        max_cycles=2 + args.after, acceleration="newton",
                                        merge_spacing=0.0, tree_near_cutoff=12.0)
            ds = panelsim.simulate(case)
        finally:
            sw.speed_policy = orig
        Uc, Cc = ds.U_cycle.values, ds.C_T_net_cycle.values
        step = abs(cqs(Uc[2]) - cqs(Uc[1]))
        d = [Cc[k] - cqs(Uc[k]) for k in range(2, len(Uc))]
        mem = " ".join(f"{v / step:+.3f}" for v in d)
        print(f"{Li:5.2f} {A:4.1f} {DC:4.1f} {f:4.1f} {100 * (Uc[2] / Uc[1] - 1):+7.2f} | {mem} | "
              + " ".join(f"{v:+.1e}" for v in d[:3]), flush=True)


if __name__ == "__main__":
    main()
