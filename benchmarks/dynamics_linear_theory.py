"""Body dynamics against Theodorsen's typical section (panelsim.theory.typical_section).

    python benchmarks/dynamics_linear_theory.py              # N = N_step = 150, 8 cycles
    python benchmarks/dynamics_linear_theory.py --N 300 --cycles 10

A thin teardrop (b/c = 0.02) towed at k = 1, small amplitude, planar wake (no rollup): a
torsional spring at the leading edge whose base is pitched (several K*, I*), passive pitch
driven by a prescribed heave, and a free heave (m*, K_h*) under a prescribed pitch. Prints
panelsim's first-harmonic amplitude and phase (relative to the drive), C_T, C_P, the strong
coupling's flow solves per step, and the linear theory's values. The comparison's goals
(issue 22): amplitude 5 %, phase 4 deg, C_T and C_P 12 %.
"""
import argparse
import cmath
import math
import os
import time

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import panelsim  # noqa: E402
from panelsim.theory import section_power, section_response  # noqa: E402

RHO, CHORD, U, K = 1000.0, 0.07, 0.1, 1.0
THETA_DEG = 4.0           # the body's pitch amplitude aimed at (small: linear theory)
THETA0_DEG = 3.0          # the prescribed pitch under a free heave


def cases():
    """(label, PrescribedCase keywords, typical-section keywords, what is compared)"""
    q = RHO * U ** 2 * CHORD ** 2
    out = []
    for K_star, I_star in ((1.0, 0.0), (2.0, 0.0), (5.0, 0.0), (2.0, 0.1), (10.0, 0.1)):
        # the base's amplitude such that the body pitches by about THETA_DEG
        ratio = abs(section_response(K, 0.0, K_star=K_star, I_star=I_star, theta_b0=1.0).theta)
        theta_b = min(THETA_DEG / ratio, 60.0)
        out.append((f"spring K*={K_star:g} I*={I_star:g}",
                    dict(pitch_deg=theta_b, torsion_stiffness=K_star * q,
                         pitch_inertia=I_star * RHO * CHORD ** 4),
                    dict(K_star=K_star, I_star=I_star, theta_b0=math.radians(theta_b)), "theta"))
    for K_star in (2.0, 5.0):
        per_h0 = abs(section_response(K, 0.0, K_star=K_star, h0=1.0).theta)
        h0 = math.radians(THETA_DEG) / per_h0
        out.append((f"heave-driven pitch K*={K_star:g}",
                    dict(heave=h0, pitch_deg=0.0, phase_deg=0.0, torsion_stiffness=K_star * q),
                    dict(K_star=K_star, h0=h0), "theta"))
    for m_star, Kh_star, Dh_star in ((1.0, 0.0, 0.0), (0.1, 0.0, 0.0), (1.0, 20.0, 3.0)):
        out.append((f"free heave m*={m_star:g} Kh*={Kh_star:g} Dh*={Dh_star:g}",
                    dict(pitch_deg=THETA0_DEG, free_heave=True,
                         heave_mass=m_star * RHO * CHORD ** 2,
                         heave_stiffness=Kh_star * RHO * U ** 2,
                         heave_damping=Dh_star * RHO * U * CHORD),
                    dict(free_heave=True, m_star=m_star, Kh_star=Kh_star, Dh_star=Dh_star,
                         theta_b0=math.radians(THETA0_DEG)), "h"))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--N", type=int, default=150)
    ap.add_argument("--cycles", type=int, default=8)
    a = ap.parse_args(argv)
    print(f"N = N_step = {a.N}, {a.cycles} cycles, k = {K}, b/c = 0.02, no rollup")
    print(f"{'case':30s} {'amp':>9s} {'theory':>9s} {'err':>7s} {'phase':>8s} {'theory':>8s} "
          f"{'C_T':>7s} {'theory':>7s} {'C_P':>7s} {'theory':>7s} {'solves':>6s} {'wall':>6s}")
    for label, kw, th_kw, what in cases():
        case = panelsim.PrescribedCase(k=K, U=U,
                                       chord=CHORD, thickness=0.02, N=a.N, N_step=a.N,
                                       n_cycles=a.cycles, rollup=False, **kw)
        t0 = time.perf_counter()
        ds = panelsim.simulate_prescribed(case)
        wall = time.perf_counter() - t0
        resp = section_response(K, 0.0, **th_kw)
        power = section_power(resp)
        if what == "theta":
            drive = resp.theta_b if abs(resp.theta_b) > 0 else resp.h * CHORD
            ratio = resp.theta / drive
            amp_th = abs(resp.theta)
            amp = float(ds.theta_amplitude)
            # phase relative to the drive: theta_b, or for the heave-driven pitch the heave
            phase = float(ds.theta_phase_deg) if abs(resp.theta_b) > 0 else _phase_to_heave(ds)
        else:
            ratio = resp.h / resp.theta_b
            amp_th = abs(resp.h) * CHORD
            amp = float(ds.heave_amplitude)
            phase = float(ds.heave_phase_deg)
        phase_th = math.degrees(cmath.phase(ratio))
        err = amp / amp_th - 1.0
        print(f"{label:30s} {amp:9.5f} {amp_th:9.5f} {err:+7.1%} {phase:8.1f} {phase_th:8.1f} "
              f"{float(ds.C_T):7.3f} {power.C_T:7.3f} {float(ds.C_P):7.3f} {power.C_P:7.3f} "
              f"{float(ds.coupling_iterations_mean):6.2f} {wall:6.1f}", flush=True)


def _phase_to_heave(ds):
    """Phase (deg) of the realised pitch relative to the prescribed heave (first harmonics over
    the last cycle)."""
    from panelsim.runs.passive import first_harmonic

    t = ds.time.values
    T = 1.0 / float(ds.f)
    t1 = t[-1]
    th = first_harmonic(t, ds.theta.values, t1 - T, t1)
    h = first_harmonic(t, ds.h.values, t1 - T, t1)
    return math.degrees(cmath.phase(th / h))


if __name__ == "__main__":
    main()
