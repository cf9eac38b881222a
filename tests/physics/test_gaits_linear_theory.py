"""Other gaits against linear theory nobody here wrote (docs/method.md §3): Garrick's (1936) mean
thrust and power for heave, pitch about the quarter and the mid-chord, and heave + LE pitch at
90 degrees; Theodorsen's (1935) lift amplitude and phase for heave and mid-chord pitch.

Set-up as tests/physics/test_linear_theory.py (LE pitch): thin teardrop b/c = 0.02, planar wake
(rollup off), St = A* k = 0.05 (nonlinear terms < ~4 %), N_step = 150, three cycles, N = 150 and
300.  Run ``pytest -s`` to see the tables (k, value, reference, error).
"""
import math

import numpy as np
import pytest

import panelsim
from panelsim.theory import garrick_coefficients, theodorsen_lift

pytestmark = pytest.mark.physics

K = (0.5, 1.0, 2.0, 4.0)
NS = (150, 300)
ST = 0.05


def _gait(name, k):
    """Case fields and the matching linear-theory motion (h0/c, theta0, phase, pivot) at A* k = St."""
    A = ST / k
    if name == "heave":
        return dict(heave=A / 2, pitch_deg=0.0), (A / 2, 0.0, 0.0, 0.0)
    if name.startswith("pitch"):
        xp = float(name[5:])
        th = A / (2 * (1 - xp))                 # A* = 2 (1 - x_p/c) theta0 (linearised)
        return dict(pitch_deg=math.degrees(th), pivot=xp), (0.0, th, 0.0, xp)
    h = A / (2 * math.sqrt(2))                  # |h0 - theta0 e^{i pi/2}| = sqrt(2) h0
    return dict(heave=h, pitch_deg=math.degrees(h), phase_deg=90.0), (h, h, math.pi / 2, 0.0)


def _run(name, k, N):
    kw, _ = _gait(name, k)
    return panelsim.simulate_prescribed(panelsim.PrescribedCase(
        k=k, N=N, N_step=150, n_cycles=3, rollup=False, thickness=0.02, **kw))


def _garrick_table(name):
    rows = []
    for N in NS:
        for k in K:
            ds = _run(name, k, N)
            ct, cp = garrick_coefficients(k, *_gait(name, k)[1])
            rows.append((N, k, ds.C_T.item(), ct, ds.C_P.item(), cp))
    print(f"\nGarrick, {name}: N, k, C_T, ref, C_T - ref, C_P, ref, C_P/ref - 1")
    for N, k, ct, rct, cp, rcp in rows:
        print(f"  {N:4d} {k:4.1f} {ct:8.4f} {rct:8.4f} {ct - rct:+8.4f} {cp:8.4f} {rcp:8.4f} "
              f"{cp / rcp - 1:+8.4f}")
    return {N: [(r[2] - r[3], r[4] / r[5] - 1) for r in rows if r[0] == N] for N in NS}


# Thrust errors are absolute (Delta C_T): the dominant error is a drag offset, the numerical
# zero-incidence drag of the thick-ish section, C_d0 / (2 St^2) in this normalisation (~0.13 at
# N = 150 for C_d0 ~ 6.6e-4, second order in 1/N), the same for every gait, which makes relative
# errors meaningless where the reference crosses zero (mid-chord pitch, C_T = -0.27 at k = 0.5).
# Power errors are relative: the TE-panel factor 0.4 leaves a ~+6 % offset that does not vanish
# with N (docs/method.md §11), as for LE pitch.  Measured (Delta C_T range; C_P error range):
#   heave     N=150: -0.11..-0.04; +7.3..+11.9 %   N=300: -0.01..+0.05; +6.0..+8.3 %
#   pitch .25 N=150: -0.11..-0.09; +8.1..+10.6 %   N=300: -0.02..-0.01; +6.4..+7.3 %
#   pitch .5  N=150: -0.22..-0.13; +8.5..+9.9 %    N=300: -0.10..-0.04; +6.1..+8.3 %
#   combined  N=150: -0.09..-0.01; +7.3..+10.8 %   N=300: -0.01..+0.07; +6.1..+7.7 %
# At k = 0.5 the N = 300 thrust overshoots slightly (+0.05): three cycles leave the starting
# vortex 6 c behind the TE there, a wake-length effect N does not remove; so the trend is tested
# on the sum over k of |Delta C_T| (and on every C_P error).
BOUNDS = {150: (0.25, 0.13), 300: (0.12, 0.09)}     # |Delta C_T|, |C_P/ref - 1|


@pytest.mark.parametrize("name", ["heave", "pitch0.25", "pitch0.5", "combined"])
def test_garrick_mean_thrust_and_power(name):
    err = _garrick_table(name)
    for N, (b_ct, b_cp) in BOUNDS.items():
        for dct, ecp in err[N]:
            assert abs(dct) < b_ct and abs(ecp) < b_cp, (N, dct, ecp)
    coarse, fine = err[150], err[300]
    assert sum(abs(e[0]) for e in fine) < 0.6 * sum(abs(e[0]) for e in coarse)
    assert all(abs(f[1]) < abs(c[1]) for c, f in zip(coarse, fine))


def _lift_fit(ds):
    """|C_L| and phase psi of C_L = |C_L| sin(2 pi f t + psi) + mean over the last cycle."""
    f, U, c, rho = ds.f.item(), ds.U.item(), ds.chord.item(), ds.rho.item()
    t = ds.time.values
    sel = t >= t[-1] - 1.0 / f + 1e-12
    w = 2 * math.pi * f
    X = np.stack([np.sin(w * t[sel]), np.cos(w * t[sel]), np.ones(sel.sum())], 1)
    a, b, _ = np.linalg.lstsq(X, ds.lift.values[sel] / (0.5 * rho * U * U * c), rcond=None)[0]
    return math.hypot(a, b), math.atan2(b, a)


# Measured: amplitude +2.5..+6.1 % at N = 150, +2.5..+5.1 % at N = 300 (the 2 % thickness alone
# raises the lift slope by ~1.5 %; the rest is the TE panel, shrinking with N); phase within
# 1.5 deg (N = 150) and 2.1 deg (N = 300) of Theodorsen's (one time step is 2.4 deg; the
# mid-chord pitch at k = 4 lags most, and that lag is a time-step effect N does not remove).
@pytest.mark.parametrize("name", ["heave", "pitch0.5"])
def test_theodorsen_lift_amplitude_and_phase(name):
    rows = []
    for N in NS:
        for k in K:
            amp, psi = _lift_fit(_run(name, k, N))
            ra, rp = theodorsen_lift(k, *_gait(name, k)[1])
            rows.append((N, k, amp, ra, math.degrees(psi), math.degrees(rp)))
    print(f"\nTheodorsen lift, {name}: N, k, |C_L|, ref, error, phase, ref (deg), difference")
    for N, k, amp, ra, psi, rp in rows:
        print(f"  {N:4d} {k:4.1f} {amp:8.4f} {ra:8.4f} {amp / ra - 1:+8.4f} {psi:8.2f} {rp:8.2f} "
              f"{psi - rp:+6.2f}")
    for N, k, amp, ra, psi, rp in rows:
        assert abs(amp / ra - 1) < 0.07 and abs(psi - rp) < 2.5, (N, k)
    for (_, _, a1, r1, *_), (_, _, a2, r2, *_) in zip(rows[:len(K)], rows[len(K):]):
        assert abs(a2 / r2 - 1) < abs(a1 / r1 - 1)        # the amplitude error shrinks with N
