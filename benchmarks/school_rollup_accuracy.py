"""Per-step loads of a 4-body school with the fast wake against the direct wake (docs/method.md §7,
Cost (8)): the default rollup of three or more bodies (one mutual traversal of all wakes) and
the per-pair path (school_rollup with combine=False, the evaluation of two-body schools).

Four towed foils (A* = 0.5, k = 1, N = N_step = N), in tandem 0.5 c apart (each wake runs into
the bodies behind) and side by side 1 c apart, CYCLES cycles. Prints, per layout and path, the
rms over bodies and steps of the difference of thrust, power and lift from the direct wake's,
relative to the rms of the direct wake's series, and the same between the two fast paths.

    python benchmarks/school_rollup_accuracy.py [N] [CYCLES]
"""
import os
import sys

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402  (after the BLAS thread setting)

import panelsim.school.multibody as mb  # noqa: E402
from panelsim import PrescribedCase  # noqa: E402
from panelsim.motion.case_gait import case_gait, case_section  # noqa: E402
from panelsim.flow.simulation import Simulation  # noqa: E402

LAYOUTS = {"tandem 0.5 c": [(1.5 * k, 0.0) for k in range(4)],    # chords; chord 1 c + gap
           "side by side 1 c": [(0.0, 1.0 * k) for k in range(4)]}


def run(positions, wake_method, per_pair, N, cycles):
    """(steps, bodies, 3) thrust force x, power, lift of the towed school."""
    case = PrescribedCase(A_star=0.5, k=1.0, N=N, N_step=N, wake_method=wake_method)
    gait = case_gait(case)
    dt = gait.T_burst / case.N_step
    c = case.chord
    sims = [Simulation(case_section(case), case.numerics(), case.rho, dt) for _ in positions]
    school = mb.SchoolSimulation(sims)
    rollup = mb.school_rollup
    if per_pair:
        mb.school_rollup = lambda s, t, first=None: rollup(s, t, combine=False)
    try:
        out = []
        for n in range(cycles * case.N_step):
            t = n * dt
            mo = gait.motion(t)
            res = school.solve([mb.BodyState(-case.U * t + x * c, z * c, case.U, mo)
                                for x, z in positions])
            school.advance_wakes()
            out.append([[r.loads.fx, r.loads.power, r.loads.fz] for r in res])
    finally:
        mb.school_rollup = rollup
    return np.array(out)


def relative_rms(a, ref):
    return np.sqrt(np.mean((a - ref) ** 2, axis=(0, 1))) / np.sqrt(np.mean(ref ** 2, axis=(0, 1)))


def main(argv):
    N = int(argv[1]) if len(argv) > 1 else 60
    cycles = int(argv[2]) if len(argv) > 2 else 3
    print(f"4 towed foils, A* = 0.5, k = 1, N = N_step = {N}, {cycles} cycles; rms of the "
          "per-step difference / rms of the reference series")
    print("| layout | comparison | thrust | power | lift |")
    print("|---|---|---|---|---|")
    for name, pos in LAYOUTS.items():
        ref = run(pos, "direct", False, N, cycles)
        mutual = run(pos, "fast", False, N, cycles)
        pairs = run(pos, "fast", True, N, cycles)
        for label, a, b in (("mutual traversal vs direct wake", mutual, ref),
                            ("per-pair path vs direct wake", pairs, ref),
                            ("mutual traversal vs per-pair path", mutual, pairs)):
            print(f"| {name} | {label} | " + " | ".join(f"{v:.2e}" for v in relative_rms(a, b))
                  + " |", flush=True)


if __name__ == "__main__":
    main(sys.argv)
