"""Cost of the strongly coupled body dynamics against the rigid step.

    python benchmarks/bench_dynamics.py                 # N = N_step = 150, 3 cycles, 3 rounds
    python benchmarks/bench_dynamics.py --N 150 --cycles 4 --rounds 5

A towed seed teardrop (A* 0.5 about the LE, k = 1, free wake with the fast evaluator) run rigid,
on a massless torsional spring (I = 0, K* = 5), with a light free heave (m* = 0.1) and with both.
Prints, per case, the flow solves per step (mean, max) and the wall time per step (median over
interleaved rounds), and the ratio to the rigid step. The issue-22 goals: <= 5 solves per step on
average at I = 0 and m* = 0.1, and a spring step <= 2x a rigid one at N = 150.
"""
import argparse
import os
import statistics
import time

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import panelsim  # noqa: E402

RHO, CHORD, U = 1000.0, 0.07, 0.1


def cases():
    q = RHO * U ** 2 * CHORD ** 2
    light = 0.1 * RHO * CHORD ** 2
    return {
        "rigid": {},
        "spring I=0 K*=5": dict(torsion_stiffness=5.0 * q),
        "free heave m*=0.1": dict(free_heave=True, heave_mass=light),
        "spring + free heave": dict(torsion_stiffness=5.0 * q, free_heave=True, heave_mass=light),
    }


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--N", type=int, default=150)
    ap.add_argument("--cycles", type=int, default=3)
    ap.add_argument("--rounds", type=int, default=3)
    a = ap.parse_args(argv)
    made = {name: panelsim.PrescribedCase(A_star=0.5, k=1.0, U=U, N=a.N, N_step=a.N,
                                          n_cycles=a.cycles, wake_method="fast", **kw)
            for name, kw in cases().items()}
    panelsim.simulate_prescribed(panelsim.PrescribedCase(N=24, N_step=24, n_cycles=1,
                                                         torsion_stiffness=1.0))   # compile
    times = {name: [] for name in made}
    solves = {}
    for _ in range(a.rounds):
        for name, case in made.items():
            t0 = time.perf_counter()
            ds = panelsim.simulate_prescribed(case)
            times[name].append((time.perf_counter() - t0) / ds.time.size)
            solves[name] = (float(ds.coupling_iterations_mean) if "coupling_iterations_mean" in ds
                            else 1.0, int(ds.coupling_iterations_max)
                            if "coupling_iterations_max" in ds else 1)
    rigid = statistics.median(times["rigid"])
    print(f"N = N_step = {a.N}, {a.cycles} cycles, median of {a.rounds} interleaved rounds")
    print(f"{'case':24s} {'solves/step':>11s} {'max':>4s} {'ms/step':>8s} {'/ rigid':>8s}")
    for name in made:
        med = statistics.median(times[name])
        mean_solves, max_solves = solves[name]
        print(f"{name:24s} {mean_solves:11.2f} {max_solves:4d} {1e3 * med:8.2f} "
              f"{med / rigid:8.2f}")


if __name__ == "__main__":
    main()
