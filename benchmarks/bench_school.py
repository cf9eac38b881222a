"""Time per step of a school of 1, 2 and 4 bodies at equal wake lengths (docs/method.md §7).

Each body is the towed foil (A* = 0.5, k = 1, N panels) with the fast wake; the bodies sit
side by side, SPACING apart (no body in another's wake). Every configuration first runs WARM steps (so every
wake has WARM nodes), then STEPS timed steps of the coupled solve + rollup. The lone-body
Simulation (the path of panelsim.simulate) is timed the same way for reference. Goal: 4 bodies
<= 6x one body.

    python benchmarks/bench_school.py [N] [WARM] [STEPS] [ROUNDS] [SPACING]

SPACING (chords, default 2) sets how far apart the bodies sit. At k = f c / U = 1 (St = 0.5)
each wake spreads about 1.5 c to either side within the first cycles (the starting vortices),
so at 2 c the neighbouring wakes interpenetrate (nodes 0.1 c apart) and their exact near-field
pairs are most of what the pairs cost; at 6 c they stay apart.

A configuration's time in a round is the median of its timed steps: another process on a
shared machine stretches a few steps, which moves the mean far more than the median. The same
code runs 10-25 % faster or slower from one run to the next on the shared machine, so every
round times all configurations (alternating their order) and the summary gives the median
over the rounds of each time and of each round's ratios, with their range.

BLAS runs single-threaded (OPENBLAS_NUM_THREADS=1 unless set): on a shared 2-core machine a
threaded 600^2 LU took 126 ms against 5.5 ms on one thread. Numba runs on one thread too
(NUMBA_NUM_THREADS=1 unless set), as every case of the workflow does (its rules have
threads: 1): with two, the lone Simulation's parallel kernels (the body's exact panel sums at
the wake nodes near it) take the second core, 0.75 against 0.95 ms per step here, while the
school's compiled calls run on one; NUMBA_NUM_THREADS=2 measures that setting.
"""
import os
import sys
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np  # noqa: E402  (after the BLAS thread setting)
from numba import get_num_threads  # noqa: E402

from panelsim import PrescribedCase, SchoolMember  # noqa: E402
from panelsim.motion.case_gait import case_gait, case_section  # noqa: E402
from panelsim.school.multibody import BodyState, SchoolSimulation  # noqa: E402
from panelsim.flow.simulation import Simulation  # noqa: E402


def _bodies(M, N, spacing=2.0):
    case = PrescribedCase(A_star=0.5, k=1.0, N=N, N_step=150, wake_method="fast")
    return [SchoolMember(case, z0=spacing * k) for k in range(M)], case


def run(M, N, warm, steps, lone=False, spacing=2.0):
    members, case = _bodies(M, N, spacing)
    gait = case_gait(case)
    dt = gait.T_burst / case.N_step
    c = case.chord
    sims = [Simulation(case_section(case), case.numerics(), case.rho, dt) for _ in members]
    school = None if lone else SchoolSimulation(sims)
    times = []
    for n in range(warm + steps):
        t0 = time.perf_counter()
        t = n * dt
        mo = gait.motion(t)
        if lone:
            sims[0].solve_motion(-case.U * t, mo, case.U)
            sims[0].advance_wake()
        else:
            school.solve([BodyState(-case.U * t, m.z0 * c, case.U, mo) for m in members])
            school.advance_wakes()
        if n >= warm:
            times.append(time.perf_counter() - t0)
    return float(np.median(times)), float(np.mean(times))


def main(argv):
    N = int(argv[1]) if len(argv) > 1 else 150
    warm = int(argv[2]) if len(argv) > 2 else 600
    steps = int(argv[3]) if len(argv) > 3 else 30
    rounds = int(argv[4]) if len(argv) > 4 else 5
    spacing = float(argv[5]) if len(argv) > 5 else 2.0
    run(1, 40, 5, 2)                       # compile
    configs = ("lone", 1, 2, 4)
    print(f"N = {N}, wake nodes per body = {warm}, timed steps = {steps}, rounds = {rounds}, "
          f"bodies {spacing:g} c apart, numba threads = {get_num_threads()}")
    print("ms / step, the median of a round's timed steps; 1 = a school of one body (the school "
          "path), lone = the lone Simulation (the path of simulate and of a one-body school)")
    print("| round | lone | 1 body | 2 | 4 | 4 / 1 body | 4 / lone |")
    print("|---|---|---|---|---|---|---|")
    table = []
    for r in range(rounds):
        # every round times all configurations, in reversed order every other round, so that a
        # change of the machine's state between configurations does not bias one ratio
        order = configs if r % 2 == 0 else configs[::-1]
        t = {c: run(1 if c == "lone" else c, N, warm, steps, lone=c == "lone",
                    spacing=spacing)[0] for c in order}
        table.append([t[c] for c in configs])
        print(f"| {r + 1} | " + " | ".join(f"{1e3 * t[c]:.2f}" for c in configs)
              + f" | {t[4] / t[1]:.2f} | {t[4] / t['lone']:.2f} |", flush=True)
    a = np.array(table)
    med = np.median(a, axis=0)
    r41, r4l = a[:, 3] / a[:, 1], a[:, 3] / a[:, 0]
    print("| median | " + " | ".join(f"{1e3 * m:.2f}" for m in med)
          + f" | {np.median(r41):.2f} ({r41.min():.2f}-{r41.max():.2f}) "
          f"| {np.median(r4l):.2f} ({r4l.min():.2f}-{r4l.max():.2f}) |")


if __name__ == "__main__":
    main(sys.argv)
