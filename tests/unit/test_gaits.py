"""Composable gaits (panelsim.motion.gaits): values, derivatives, burst-and-coast, user-defined gaits,
validation, and A* from the actual motion.  Tolerances are defended next to each check."""
import math

import numpy as np
import pytest

from panelsim.errors import ParameterError
from panelsim.motion.gaits import (
    CallableGait,
    Gait,
    Heave,
    HeavePitch,
    Intermittent,
    Pitch,
    TabulatedGait,
    a_star_of_gait,
    check_derivatives,
    theta0_for_a_star,
    trailing_edge_z,
)
from panelsim.motion.case_gait import build_gait, nominal_a_star
from panelsim.motion.kinematics import PitchKinematics

FIELDS = ("h", "h_dot", "h_ddot", "theta", "theta_dot", "theta_ddot")


def _fd_check(gait, t, rtol):
    """Central differences of values vs the analytic rates (O(dt^2))."""
    dt = t[1] - t[0]
    m = gait.motion(t)
    for q, q1 in (("h", "h_dot"), ("h_dot", "h_ddot"), ("theta", "theta_dot"),
                  ("theta_dot", "theta_ddot")):
        a, b = getattr(m, q), getattr(m, q1)
        scale = max(np.abs(b).max(), 1e-300)
        err = np.abs(np.gradient(a, dt)[2:-2] - b[2:-2]).max() / scale
        assert err < rtol, (q1, err)


def test_sinusoids_and_their_sum():
    f, h0, th0 = 1.7, 0.01, 0.3
    t = np.linspace(0, 2 / f, 4001)
    w = 2 * np.pi * f
    p = Pitch(th0, f, 0.4, pivot=0.25).motion(t)
    np.testing.assert_array_equal(p.theta, th0 * np.sin(w * t + 0.4))
    np.testing.assert_array_equal(p.h, 0.0)
    hv = Heave(h0, f, -0.2).motion(t)
    np.testing.assert_array_equal(hv.h, h0 * np.sin(w * t - 0.2))
    np.testing.assert_array_equal(hv.theta, 0.0)
    g = HeavePitch.from_amplitudes(h0, th0, f, phase=math.pi / 2, pivot=0.5)
    assert isinstance(g, Gait) and g.pivot == 0.5 and g.T_burst == g.T_cycle == 1 / f
    m = g.motion(t)
    np.testing.assert_array_equal(m.h, Heave(h0, f).motion(t).h)
    np.testing.assert_array_equal(m.theta, Pitch(th0, f, math.pi / 2).motion(t).theta)
    # analytic rates vs central differences: O((w dt)^2) = 1e-5 relative here, tolerance 1e-4
    _fd_check(g, t, 1e-4)
    with pytest.raises(ParameterError, match="f="):
        HeavePitch(Heave(h0, 1.0), Pitch(th0, 2.0))


def test_pitch_kinematics_is_a_gait_and_equals_intermittent_pitch():
    for DC in (1.0, 0.5, 0.2):
        kin = PitchKinematics(A_star=0.7, f=1.3, DC=DC)
        t = np.linspace(0, 3 * kin.T_cycle, 3001)
        th, thd, thdd = kin(t)
        m = kin.motion(t)
        # the seed's own arrays, bit for bit, through the Gait protocol
        assert isinstance(kin, Gait) and kin.pivot == 0.0
        np.testing.assert_array_equal(m.theta, th)
        np.testing.assert_array_equal(m.theta_dot, thd)
        np.testing.assert_array_equal(m.theta_ddot, thdd)
        np.testing.assert_array_equal(m.h, 0.0)
        # the same motion from the parts: only the rounding of 2 pi f (t_hat T_burst) vs
        # 2 pi t_hat differs (a few ulp of the phase): 1e-12 relative to each amplitude
        g = kin.as_gait().motion(t)
        for a, b in ((g.theta, th), (g.theta_dot, thd), (g.theta_ddot, thdd)):
            np.testing.assert_allclose(a, b, rtol=0, atol=1e-12 * np.abs(b).max())
        assert kin.as_gait().T_cycle == pytest.approx(kin.T_cycle, rel=1e-15)


@pytest.mark.parametrize("DC", [0.25, 0.5])
def test_intermittent_heave_pitch(DC):
    base = HeavePitch.from_amplitudes(0.02, 0.2, 2.0, phase=math.radians(60), pivot=0.3)
    g = Intermittent(base, DC)
    assert g.T_burst == 0.5 and g.T_cycle == pytest.approx(0.5 / DC) and g.pivot == 0.3
    t = np.linspace(0, 2 * g.T_cycle, 80001)
    m = g.motion(t)
    that = np.mod(t, g.T_cycle) / g.T_burst
    coast = that > 1.0
    for q in FIELDS:
        assert np.all(getattr(m, q)[coast] == 0.0)
    # burst: envelope times the gait (the seed's y_s, evaluated independently here)
    b = ~coast
    ys = -np.tanh(9 * that[b]) * np.tanh(9 * (that[b] - 1))
    bm = base.motion(that[b] * g.T_burst)
    np.testing.assert_allclose(m.h[b], ys * bm.h, rtol=0, atol=1e-15)
    np.testing.assert_allclose(m.theta[b], ys * bm.theta, rtol=0, atol=1e-15)
    # values continuous at the junctions; the seed's envelope (power 1) leaves a rate jump
    # y_s'(0) q(0)/T_burst where the gait is not zero (theta0 sin(60 deg) here), power 2 none.
    # A step of 1e-9 T changes a smooth quantity by O(1e-9) of its scale: tolerance 1e-6.
    y1_0 = 9 * math.tanh(9)                               # y_s'(0) = -y_s'(1)
    q0, q1 = base.motion(0.0), base.motion(g.T_burst)
    jumps = g.junction_rate_jump()
    assert jumps[0][1] == pytest.approx(y1_0 * q0.theta / g.T_burst, rel=1e-12)
    assert jumps[1][1] == pytest.approx(-y1_0 * q1.theta / g.T_burst, rel=1e-12)
    assert jumps[0][0] == pytest.approx(0.0, abs=1e-15)   # heave has zero phase
    smooth = Intermittent(base, DC, envelope_power=2)
    assert smooth.junction_rate_jump() == ((0.0, 0.0), (0.0, 0.0))
    for tj, k in ((g.T_cycle, 0), (g.T_cycle + g.T_burst, 1)):
        for gg, expect in ((g, jumps[k]), (smooth, (0.0, 0.0))):
            lo, hi = gg.motion(tj - 1e-9), gg.motion(tj + 1e-9)
            for q, scale in (("h", 0.02), ("theta", 0.2)):
                assert abs(getattr(lo, q) - getattr(hi, q)) < 1e-6 * scale
            burst, coast = (hi, lo) if k == 0 else (lo, hi)
            for q, j, scale in (("h_dot", expect[0], 0.02 * 4 * np.pi * 9),
                                ("theta_dot", expect[1], 0.2 * 4 * np.pi * 9)):
                assert abs(getattr(burst, q) - getattr(coast, q) - j) < 1e-6 * scale
    # rates vs central differences away from the junctions (where the acceleration jumps)
    away = (that > 0.01) & (that < 0.99)
    dt = t[1] - t[0]
    ms = smooth.motion(t)
    for mm, q, q1 in [(mm, q, q1) for mm in (m, ms) for q, q1 in
                      (("h", "h_dot"), ("theta", "theta_dot"), ("theta_dot", "theta_ddot"))]:
        fd = np.gradient(getattr(mm, q), dt)
        ref = getattr(mm, q1)
        # O(dt^2 y''') with the steep envelope (m = 9): measured 2e-6 relative, tolerance 1e-4
        assert np.abs(fd - ref)[away].max() < 1e-4 * np.abs(ref).max()
    np.testing.assert_array_equal(Intermittent(base, 1.0).motion(t).theta, base.motion(t).theta)


def test_tabulated_gait_from_samples_and_csv(tmp_path):
    f, th0, h0 = 0.8, 0.25, 0.01
    n = 64
    T = 1 / f
    ts = np.linspace(0, T, n + 1)
    w = 2 * np.pi * f
    g = TabulatedGait(ts, th0 * np.sin(w * ts + 1.0), h0 * np.cos(w * ts), pivot=0.5)
    assert g.T_cycle == pytest.approx(T, rel=1e-15) and g.pivot == 0.5
    t = np.linspace(-2 * T, 3 * T, 5001)      # outside one period: periodic continuation
    m = g.motion(t)
    # periodic cubic spline of a sinusoid, h = T/64: error ~ (5/384) h^4 max|q''''|
    # = (5/384)(w h)^4 amp = 3.1e-6 amp; its derivatives lose one power of (w h) each:
    # tolerances 1e-5, 2e-4, 5e-3 of the respective amplitudes
    for q, ref, tol in ((m.theta, th0 * np.sin(w * t + 1.0), 1e-5 * th0),
                        (m.theta_dot, th0 * w * np.cos(w * t + 1.0), 2e-4 * th0 * w),
                        (m.theta_ddot, -th0 * w * w * np.sin(w * t + 1.0), 5e-3 * th0 * w * w),
                        (m.h, h0 * np.cos(w * t), 1e-5 * h0),
                        (m.h_dot, -h0 * w * np.sin(w * t), 2e-4 * h0 * w)):
        assert np.abs(q - ref).max() < tol
    # the same samples from a CSV file: theta in degrees, columns in any order, comments
    p = tmp_path / "gait.csv"
    rows = "\n".join(f"{float(hh)!r},{float(tt)!r},{math.degrees(a)!r}" for tt, a, hh in
                     zip(ts, th0 * np.sin(w * ts + 1.0), h0 * np.cos(w * ts)))
    p.write_text("# a test gait\nh, t, theta\n" + rows + "\n")
    gc = TabulatedGait.from_csv(p, pivot=0.5)
    mc = gc.motion(t)
    # degrees -> radians round trip costs ~1 ulp: 1e-14 of the amplitude
    np.testing.assert_allclose(mc.theta, m.theta, rtol=0, atol=1e-14)
    np.testing.assert_allclose(mc.h, m.h, rtol=0, atol=1e-16)
    # open samples with the period given: the same spline
    go = TabulatedGait(ts[:-1], th0 * np.sin(w * ts[:-1] + 1.0), h0 * np.cos(w * ts[:-1]),
                       period=T, pivot=0.5)
    np.testing.assert_allclose(go.motion(t).theta, m.theta, rtol=0, atol=1e-15)


def test_tabulated_gait_rejects_bad_files(tmp_path):
    ts = np.linspace(0, 1, 17)
    th = 0.2 * np.sin(2 * np.pi * ts)

    def write(name, t, a, h=None):
        h = np.zeros_like(t) if h is None else h
        p = tmp_path / name
        p.write_text("t,theta,h\n" + "\n".join(f"{x},{y},{z}" for x, y, z in
                                                 zip(t, np.degrees(a), h)) + "\n")
        return p

    cases = {
        "periodic": write("a.csv", ts, th + 0.01 * ts),
        "increasing": write("b.csv", np.r_[ts[:5], ts[4], ts[6:]], th),
        "NaN": write("c.csv", ts, np.r_[th[:3], np.nan, th[4:]]),
        "at least 8": write("d.csv", ts[::3], th[::3]),
    }
    for why, p in cases.items():
        with pytest.raises(ParameterError, match="gait_file=") as e:
            TabulatedGait.from_csv(p)
        assert why in str(e.value) and "\n" not in str(e.value)
    bad = tmp_path / "e.csv"
    bad.write_text("time,angle\n0,1\n")
    with pytest.raises(ParameterError, match="gait_file="):
        TabulatedGait.from_csv(bad)
    with pytest.raises(ParameterError, match="gait_file="):
        TabulatedGait.from_csv(tmp_path / "missing.csv")
    bad.write_text("t,theta,h\n0,1,x\n")
    with pytest.raises(ParameterError, match="numeric"):
        TabulatedGait.from_csv(bad)
    # a tiny mismatch (rounded file) is accepted and snapped shut
    ok = TabulatedGait(ts, np.r_[th[:-1], th[0] + 1e-9], None)
    assert ok.motion(0.0).theta == pytest.approx(0.0, abs=1e-15)


def test_callable_gait_and_derivative_check():
    f, th0, h0 = 1.0, 0.2, 0.05
    w = 2 * np.pi * f
    g = CallableGait(theta=lambda t: th0 * np.sin(w * t),
                     theta_dot=lambda t: th0 * w * np.cos(w * t),
                     theta_ddot=lambda t: -th0 * w * w * np.sin(w * t),
                     period=1 / f,
                     h=lambda t: h0 * np.cos(w * t), h_dot=lambda t: -h0 * w * np.sin(w * t),
                     h_ddot=lambda t: -h0 * w * w * np.cos(w * t), pivot=0.25)
    t = np.linspace(0, 1, 101)
    ref = HeavePitch(Heave(h0, f, math.pi / 2), Pitch(th0, f, 0.0, 0.25)).motion(t)
    for q in FIELDS:   # cos(x) vs sin(x + pi/2): round-off only
        np.testing.assert_allclose(getattr(g.motion(t), q), getattr(ref, q), rtol=0, atol=1e-13)
    # central differences with step 1e-5 T: error ~ (w d)^2/6 = 7e-10 << rtol 1e-4
    assert check_derivatives(g) < 1e-6
    wrong = CallableGait(theta=lambda t: th0 * np.sin(w * t),
                         theta_dot=lambda t: th0 * np.cos(w * t),      # missing the factor w
                         theta_ddot=lambda t: -th0 * w * w * np.sin(w * t), period=1 / f)
    with pytest.raises(ParameterError, match="derivatives"):
        check_derivatives(wrong)
    # no heave: zeros with the shape of t
    m = wrong.motion(np.zeros((2, 3)))
    assert m.h.shape == (2, 3) and not m.h.any()
    with pytest.raises(ParameterError, match="h="):
        CallableGait(g.theta, g.theta_dot, g.theta_ddot, 1.0, h=g.h)
    with pytest.raises(ParameterError, match="period="):
        CallableGait(g.theta, g.theta_dot, g.theta_ddot, 0.0)


@pytest.mark.parametrize("make,name", [
    (lambda: Pitch(0.1, 1.0, pivot=1.6), "pivot"),
    (lambda: Pitch(0.1, 1.0, pivot=-0.51), "pivot"),
    (lambda: Pitch(0.1, 1.0, pivot=float("nan")), "pivot"),
    (lambda: Heave(-0.01, 1.0), "h0"),
    (lambda: Heave(0.01, 1.0, phase=float("inf")), "phase"),
    (lambda: Pitch(0.1, 1.0, phase=float("nan")), "phase"),
    (lambda: Pitch(0.1, 0.0), "f"),
    (lambda: Pitch(2.0, 1.0), "theta0"),
    (lambda: Intermittent(Pitch(0.1, 1.0), DC=0.0), "DC"),
    (lambda: Intermittent(Pitch(0.1, 1.0), DC=1.2), "DC"),
])
def test_bad_parameters(make, name):
    with pytest.raises(ParameterError, match=f"{name}=") as e:
        make()
    assert "allowed" in str(e.value) and "\n" not in str(e.value)
    # the extremes of the allowed pivot range are accepted
    Pitch(0.1, 1.0, pivot=-0.5), Pitch(0.1, 1.0, pivot=1.5)


def test_a_star_from_the_motion():
    c = 0.07
    # LE pitch: A* = 2 sin(theta0), the seed's definition (refined extremes: 1e-12)
    for A in (0.1, 0.7, 1.5):
        kin = PitchKinematics(A, 2.0)
        assert a_star_of_gait(kin, c) == pytest.approx(A, abs=1e-12)
        assert a_star_of_gait(Pitch(math.asin(A / 2), 2.0), c) == pytest.approx(A, abs=1e-12)
    # pure heave: 2 h0 / c exactly; pitch about the TE moves the TE not at all
    assert a_star_of_gait(Heave(0.1 * c, 1.0), c) == pytest.approx(0.2, abs=1e-12)
    assert a_star_of_gait(Pitch(0.3, 1.0, pivot=1.0), c) == pytest.approx(0.0, abs=1e-15)
    # combined: compare with brute-force dense sampling of z_TE = h - (c - x_p) sin(theta)
    # (1e6 samples: sampling error ~ (pi/1e6)^2 A / 2 < 1e-11)
    g = HeavePitch.from_amplitudes(0.2 * c, 0.4, 1.0, phase=math.radians(75), pivot=0.25)
    tt = np.linspace(0, 1, 1_000_001)
    m = g.motion(tt)
    z = m.h - 0.75 * c * np.sin(m.theta)
    np.testing.assert_array_equal(trailing_edge_z(g, tt, c), z)
    assert a_star_of_gait(g, c) == pytest.approx(np.ptp(z) / c, abs=1e-10)
    # burst-and-coast: the envelope peaks at 0.98, so A* < nominal (seed, docs/method.md §3.1)
    assert 0.95 < a_star_of_gait(PitchKinematics(0.7, 1.0, DC=0.5), c) / 0.7 < 0.99


def test_theta0_for_a_star():
    c = 0.1
    # no heave, LE pivot: the seed's theta0 = asin(A*/2) (brentq to 1e-13)
    assert theta0_for_a_star(0.5, 0.0, pivot=0.0, chord=c) == pytest.approx(math.asin(0.25),
                                                                             abs=1e-11)
    # the example study's cases: A* = 0.5 with h0/c = 0.1, 0.2 and phases 60, 90, 120 deg
    for h0 in (0.1, 0.2):
        for ph in (60, 90, 120):
            th0 = theta0_for_a_star(0.5, h0 * c, phase=math.radians(ph), chord=c)
            g = HeavePitch.from_amplitudes(h0 * c, th0, 1.0, math.radians(ph))
            assert a_star_of_gait(g, c) == pytest.approx(0.5, abs=1e-9)
            assert 0 < th0 < 0.3
    # unreachable target
    with pytest.raises(ParameterError, match="A_star="):
        theta0_for_a_star(1.99, 0.0, pivot=1.2, chord=c)


def test_build_gait_from_case_fields(tmp_path):
    c, f = 0.07, 1.5
    # the seed's fields give the seed's object (so its numbers cannot move)
    g = build_gait(f, c, A_star=0.7, DC=0.5)
    assert isinstance(g, PitchKinematics) and g == PitchKinematics(0.7, f, 0.5)
    assert nominal_a_star(g, c) == 0.7
    # combined heave + pitch for a target A*: nominal A* hits it (brentq, 1e-9), envelope on top
    g = build_gait(f, c, A_star=0.5, heave=0.1, phase_deg=90, DC=0.5)
    assert isinstance(g, Intermittent) and g.T_cycle == pytest.approx(2 / f)
    assert nominal_a_star(g, c) == pytest.approx(0.5, abs=1e-9)
    assert g.gait.heave.h0 == pytest.approx(0.1 * c, rel=1e-15)
    assert g.gait.pitch.phase == pytest.approx(math.pi / 2, rel=1e-15)
    # pitch given directly: A* from the motion (LE pivot: 2 sin theta0)
    g = build_gait(f, c, pitch_deg=10.0, pivot=0.0)
    assert nominal_a_star(g, c) == pytest.approx(2 * math.sin(math.radians(10)), abs=1e-12)
    # pure heave
    g = build_gait(f, c, pitch_deg=0.0, heave=0.2)
    assert nominal_a_star(g, c) == pytest.approx(0.4, abs=1e-12)
    # from a file
    p = tmp_path / "g.csv"
    ts = np.linspace(0, 0.5, 33)
    p.write_text("t,theta,h\n" + "\n".join(f"{t},{5 * math.sin(4 * math.pi * t)},0" for t in ts))
    g = build_gait(None, c, gait_file=p, DC=0.5)
    assert g.T_burst == pytest.approx(0.5) and g.T_cycle == pytest.approx(1.0)
    for kw, name in ((dict(), "A_star="), (dict(A_star=0.5, pitch_deg=5.0), "A_star="),
                     (dict(A_star=0.5, heave=-0.1), "heave="),
                     (dict(A_star=0.5, phase_deg=float("nan")), "phase_deg="),
                     (dict(A_star=0.5, pivot=2.0), "pivot="),
                     (dict(A_star=0.5, gait_file=p), "gait_file=")):
        with pytest.raises(ParameterError, match=name):
            build_gait(f, c, **kw)
