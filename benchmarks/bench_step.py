"""Wall time of one full solver time step (Simulation.solve + Simulation.advance_wake) at N = 150,
direct vs fast wake path, as the wake grows (docs/method.md §4.6).

The wake is a real one: the self-propelled swimmer of bench_case.py (Li = 0.04, A* = 0.7,
DC = 0.2, f = 1 Hz, N = N_step = 150, the sweep's longest kind of case; started at the
Garrick-based speed estimate) is run on the fast path with the default far-wake policy until
the wake holds N_w nodes, so the rolled-up street and the frozen fraction are those of a run.
At each size the fast step is timed on that run (which simply continues), then the state
(wake, doublet history, speed) is copied into a wake_method="direct" simulation (no tree, no
freezing: every node rolls up) and its step is timed from the same state.

    python benchmarks/bench_step.py [--sizes 1000,10000,40000] [--reps 31] [--direct-reps 5]
                                    [--freeze CHORDS] [--threads T]

Prints one line per size, ``N_w=... direct_ms=... fast_ms=... ratio=... threads=T`` with median
wall times in ms, where ratio = fast_ms(N_w) / fast_ms(first size) (the target, docs/method.md
§4.6, is ratio <= 3 and fast_ms <= 5 at N_w = 4e4 vs 1e3); comment lines give the active/frozen
node counts, direct/fast speed-up and the load average. Growing the wake to 4e4 takes a few
minutes.
"""
import os

# Numba's OpenMP layer was seen to stall for milliseconds per parallel region on this loaded
# 2-core machine; the work-queue layer does not (set before numba is imported).
os.environ.setdefault("NUMBA_THREADING_LAYER", "workqueue")
os.environ.setdefault("OMP_WAIT_POLICY", "passive")

import argparse  # noqa: E402
import copy  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402


class Swimmer:
    """The loose-coupling loop of panelsim.runs.swimmer.simulate around one Simulation."""

    def __init__(self, case, wake_method, freeze_distance):
        from panelsim.body.geometry import teardrop
        from panelsim.motion.kinematics import PitchKinematics
        from panelsim.params import Numerics
        from panelsim.flow.simulation import Simulation
        from panelsim.runs.swimmer import scaling_initial_speed

        self.case = case
        self.kin = PitchKinematics(case.A_star, case.f, case.DC, case.envelope_m)
        self.dt = self.kin.T_burst / case.N_step
        section = teardrop(case.N, case.chord, case.thickness, case.collocation_inset)
        num = Numerics(N=case.N, N_step=case.N_step, wake_method=wake_method,
                       freeze_distance=freeze_distance, merge_spacing=0.0,
                       tree_near_cutoff=12.0)   # the plain path (not the study's defaults)
        self.sim = Simulation(section, num, case.rho, self.dt)
        self.m = case.mass()
        self.S_w = case.S_wp * case.chord
        self.U = scaling_initial_speed(case)
        self.x_le = 0.0
        self.n = 0

    def step(self):
        """One time step; returns the wall time (s) of solve + advance_wake alone."""
        from panelsim.dynamics.forward import drag_law

        t = self.n * self.dt
        th, thd, _ = self.kin(t)
        t0 = time.perf_counter()
        out = self.sim.solve(self.x_le, float(th), float(thd), self.U)
        t1 = time.perf_counter()
        thrust = -out.loads.fx
        U_next = self.U + (thrust - drag_law(self.case.rho, self.case.C_D, self.S_w, self.U)) \
            / self.m * self.dt
        self.x_le -= 0.5 * (U_next + self.U) * self.dt
        self.U = U_next
        t2 = time.perf_counter()
        self.sim.advance_wake()
        t3 = time.perf_counter()
        self.n += 1
        return (t1 - t0) + (t3 - t2)

    def copy_state_to(self, other):
        """Put this run's state (wake, doublet history, speed, position, time) into ``other``,
        unfreezing the wake if ``other`` is on the direct path."""
        w = copy.deepcopy(self.sim.wake)
        if other.sim.numerics.wake_method == "direct":
            w.n_frozen = 0
        other.sim.wake = w
        other.sim.mu_history = [m.copy() for m in self.sim.mu_history]
        other.sim.last = self.sim.last
        other.U, other.x_le, other.n = self.U, self.x_le, self.n


def median_ms(run, reps):
    return 1e3 * float(np.median([run.step() for _ in range(reps)]))


def main():
    from panelsim.params import Numerics

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="1000,10000,40000",
                    help="comma-separated wake sizes N_w (default 1000,10000,40000)")
    ap.add_argument("--reps", type=int, default=31, help="timed fast steps per size")
    ap.add_argument("--direct-reps", type=int, default=5, help="timed direct steps per size")
    ap.add_argument("--freeze", type=float, default=Numerics().freeze_distance,
                    help="freeze distance, chords (default: the Numerics default)")
    ap.add_argument("--threads", type=int, default=None, help="numba threads (default: all)")
    args = ap.parse_args()
    sizes = sorted(int(s) for s in args.sizes.split(",") if s.strip())

    import numba

    import panelsim

    if args.threads:
        numba.set_num_threads(args.threads)
    threads = numba.get_num_threads()
    case = panelsim.SwimmerCase(Li=0.04, A_star=0.7, DC=0.2, f=1.0, N=150, N_step=150)
    fast = Swimmer(case, "fast", args.freeze)
    direct = Swimmer(case, "direct", args.freeze)
    print(f"# numba {numba.__version__}, threads={threads}, layer env "
          f"{os.environ.get('NUMBA_THREADING_LAYER')}; N=150, N_step=150; wake of the "
          f"self-propelled case Li=0.04 A*=0.7 DC=0.2 f=1 Hz; freeze_distance={args.freeze} c")
    print(f"# median of {args.reps} fast / {args.direct_reps} direct steps (solve + advance_wake); "
          f"ratio = fast_ms(N_w) / fast_ms(N_w={sizes[0]})", flush=True)
    t_grow = time.perf_counter()
    base = None
    for n_w in sizes:
        while fast.sim.wake.n < n_w:
            fast.step()
        grown = time.perf_counter() - t_grow
        wake = fast.sim.wake
        n_frozen = wake.n_frozen
        t_fast = median_ms(fast, args.reps)
        fast.copy_state_to(direct)
        direct.step()                       # warm-up (compilation, caches)
        t_direct = median_ms(direct, args.direct_reps)
        base = t_fast if base is None else base
        load = os.getloadavg()
        print(f"# N_w={n_w}: active={n_w - n_frozen} frozen={n_frozen} "
              f"wake length={abs(wake.x[0] - wake.x[n_w - 1]) / case.chord:.0f} c, "
              f"U={fast.U:.4f} m/s, direct/fast={t_direct / t_fast:.1f}, "
              f"grown in {grown:.0f} s, load {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")
        print(f"N_w={n_w} direct_ms={t_direct:.3f} fast_ms={t_fast:.3f} "
              f"ratio={t_fast / base:.2f} threads={threads}", flush=True)
        t_grow = time.perf_counter()


if __name__ == "__main__":
    main()
