"""Time per evaluation of the wake's influence: fast (panelsim.flow.fastwake) vs direct (kernels).

One evaluation = what the solver needs from the wake each time step:
  update of the tree (the active nodes moved) + Krasny-blob velocity of all N_w nodes at the
  active nodes and the TE-panel tip + chain potential of all panels at 150 body points.
The wake is tests/unit/synthetic_wake.py's (reverse Karman street with rolled-up spirals,
node spacing 0.01 c); nodes farther than --freeze chords from the TE are frozen (the solver's
default policy, 15 c), i.e. at most 1500 active nodes.

    python benchmarks/bench_fastwake.py [--threads 2] [--reps 21] [--freeze 15]

Prints one line per N_w with the median wall times (ms) and the fast path's relative rms errors,
then the body-on-wake velocity at the active nodes (kernels.body_induced_velocity vs
fastwake.body_induced_velocity_fast), another O(N * N_active) term of the step.
"""
import argparse
import pathlib
import sys
import time

import numpy as np

# the synthetic test wake lives with the tests that use it (one copy)
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests" / "unit"))


def median_ms(fn, reps, setup=None):
    times = []
    for _ in range(reps):
        if setup is not None:
            setup()
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return 1e3 * float(np.median(times))


def foil(n=150, chord=0.07):
    s = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False) + np.pi / n
    xl = 0.5 * (1.0 - np.cos(s))
    half = 0.075 * chord * np.sqrt(xl) * (1.0 - 0.4 * xl)
    return -xl * chord, np.sign(np.sin(s)) * 0.85 * half


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--threads", type=int, default=None, help="numba threads (default: all)")
    ap.add_argument("--reps", type=int, default=21)
    ap.add_argument("--freeze", type=float, default=15.0, help="freeze distance, chords")
    ap.add_argument("--sizes", type=int, nargs="+", default=[1000, 10000, 40000])
    ap.add_argument("--theta", type=float, default=None, help="FastWake theta (default: its own)")
    ap.add_argument("--order", type=int, default=None, help="FastWake order (default: its own)")
    args = ap.parse_args()

    import numba

    from synthetic_wake import synthetic_wake

    from panelsim.flow.fastwake import FastWake, body_induced_velocity_fast
    from panelsim.kernels import blob_velocity, body_induced_velocity, chain_potential

    if args.threads:
        numba.set_num_threads(args.threads)
    threads = numba.get_num_threads()
    chord = 0.07
    delta = 0.06 * chord
    spacing = 0.01
    bx, bz = foil(150, chord)
    rng = np.random.default_rng(0)

    print(f"# numba {numba.__version__}, threads={threads}, reps={args.reps}, "
          f"freeze={args.freeze} c, node spacing {spacing} c")
    kw = {k: v for k, v in (("theta", args.theta), ("order", args.order)) if v is not None}
    probe = FastWake(delta, **kw)
    print(f"# theta={probe.theta} order={probe.order} leaf={probe.leaf_size}/"
          f"{probe.target_leaf_size} near_cutoff={probe.near_cutoff} delta")
    rows = []
    for n in args.sizes:
        wx, wz, mu, gamma = synthetic_wake(n, chord=chord, spacing=spacing)
        n_active = min(n, int(args.freeze / spacing))
        nf = n - n_active
        tip_x, tip_z = -0.002 * chord, 0.0
        fw = FastWake(delta, **kw)
        fw.update(wx, wz, mu, gamma, n, nf)
        state = {}

        def move():  # the solver's Euler step of the active nodes (not timed)
            wx[nf:] += 1e-7 * rng.normal(size=n_active)
            wz[nf:] += 1e-7 * rng.normal(size=n_active)
            state["px"] = np.concatenate([wx[nf:], [tip_x]])
            state["pz"] = np.concatenate([wz[nf:], [tip_z]])

        def fast():
            fw.update(wx, wz, mu, gamma, n, nf)
            px, pz = state["px"], state["pz"]
            u = np.zeros(px.shape[0])
            w = np.zeros(px.shape[0])
            fw.velocity(px, pz, u, w, ordered=True)
            state["fast"] = (u, w, fw.potential(bx, bz))

        def direct():
            px, pz = state["px"], state["pz"]
            u = np.zeros(px.shape[0])
            w = np.zeros(px.shape[0])
            blob_velocity(px, pz, wx, wz, gamma, n, delta, u, w)
            state["direct"] = (u, w, chain_potential(bx, bz, wx, wz, mu, n - 1))

        move()
        fast()
        direct()
        t_fast = median_ms(fast, args.reps, move)
        t_upd = median_ms(lambda: fw.update(wx, wz, mu, gamma, n, nf), args.reps, move)
        fw.update(wx, wz, mu, gamma, n, nf)
        uu = np.zeros(n_active + 1)
        t_vel = median_ms(lambda: fw.velocity(state["px"], state["pz"], uu, uu.copy(),
                                              ordered=True), args.reps)
        t_pot = median_ms(lambda: fw.potential(bx, bz), args.reps)
        t_direct = median_ms(direct, max(3, args.reps // 4), move)
        fast()
        u, w, phi = state["fast"]
        ud, wd, phid = state["direct"]
        ev = np.sqrt(np.mean((u - ud) ** 2 + (w - wd) ** 2) / np.mean(ud ** 2 + wd ** 2))
        ep = np.sqrt(np.mean((phi - phid) ** 2) / np.mean(phid ** 2))
        rows.append((n, t_fast))
        print(f"N_w={n:6d} active={n_active:5d} frozen={nf:6d}  fast_ms={t_fast:7.3f} "
              f"(update {t_upd:.3f} velocity {t_vel:.3f} potential {t_pot:.3f})  "
              f"direct_ms={t_direct:8.2f} ratio={t_direct / t_fast:6.1f}  "
              f"err_vel={ev:.1e} err_pot={ep:.1e} threads={threads}", flush=True)
    if len(rows) > 1:
        print(f"# fast time at N_w={rows[-1][0]} / at N_w={rows[0][0]}: "
              f"{rows[-1][1] / rows[0][1]:.2f}")

    # body -> active wake nodes (the lead's kernel vs the multipole far field)
    N = 150
    th = np.linspace(0.0, 2.0 * np.pi, N + 1)
    body_x = -0.5 * chord * (1.0 + np.cos(th))
    body_z = -0.05 * chord * np.sin(th)
    sigma = rng.normal(0.0, 0.01, N)
    mub = np.cumsum(rng.normal(0.0, 1e-3, N))
    wx, wz, _, _ = synthetic_wake(max(args.sizes), chord=chord, spacing=spacing)
    for m in sorted({min(s, int(args.freeze / spacing)) for s in args.sizes}):
        px, pz = wx[-m:].copy(), wz[-m:].copy()
        u = np.zeros(m)
        w = np.zeros(m)
        body_induced_velocity_fast(px, pz, body_x, body_z, sigma, mub, 1e-3, delta, 4.0, u, w)
        body_induced_velocity(px, pz, body_x, body_z, sigma, mub, 1e-3, delta, 4.0, u, w)
        t_k = median_ms(lambda: body_induced_velocity(px, pz, body_x, body_z, sigma, mub, 1e-3,
                                                      delta, 4.0, u, w), max(3, args.reps // 4))
        t_f = median_ms(lambda: body_induced_velocity_fast(px, pz, body_x, body_z, sigma, mub,
                                                           1e-3, delta, 4.0, u, w), args.reps)
        print(f"body->wake N=150 active={m:5d}  kernels_ms={t_k:7.3f}  fast_ms={t_f:6.3f}  "
              f"threads={threads}")


if __name__ == "__main__":
    main()
