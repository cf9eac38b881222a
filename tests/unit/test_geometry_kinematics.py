import math

import numpy as np
import pytest

from panelsim.body.geometry import teardrop, teardrop_half_thickness, points_inside, to_inertial
from panelsim.motion.kinematics import PitchKinematics
from panelsim.errors import ParameterError


def test_teardrop_shape():
    c, b = 0.07, 0.1
    sec = teardrop(150, c, b)
    assert sec.x.shape == (151,) and sec.n_panels == 150
    assert (sec.x[0], sec.z[0]) == (c, 0.0) and (sec.x[-1], sec.z[-1]) == (c, 0.0)
    assert sec.x.min() == 0.0
    # max thickness b/2 at x = b/2; the nearest node is within one panel of it (< 1 % lower)
    assert sec.z.max() == pytest.approx(b * c / 2, rel=1e-2) and sec.z.max() <= b * c / 2
    # outward normals: the polygon's signed area is negative (clockwise node order)
    area = 0.5 * np.sum(sec.x[:-1] * sec.z[1:] - sec.x[1:] * sec.z[:-1])
    exact = math.pi * (b * c / 2) ** 2 / 2 + (c - b * c / 2) * b * c / 2
    assert -area == pytest.approx(exact, rel=2e-3)  # polygon vs exact: O(1/N^2) on the nose
    # collocation points inside, inset 15 % of the half-thickness
    assert points_inside(sec.cx, sec.cz, sec.x, sec.z).all()
    h = teardrop_half_thickness(sec.mx, c, b)
    np.testing.assert_allclose(np.hypot(sec.cx - sec.mx, sec.cz - sec.mz), 0.15 * h, rtol=1e-9)


def test_teardrop_rejects_bad_N():
    for N in (7, 9, 4, 151):
        with pytest.raises(ParameterError, match="N="):
            teardrop(N)


def test_pitch_nose_up_moves_te_down():
    x, z = to_inertial(np.array([1.0]), np.array([0.0]), 0.0, 0.0, 0.1)
    assert x[0] == pytest.approx(math.cos(0.1)) and z[0] == pytest.approx(-math.sin(0.1))


def test_continuous_signal_and_derivatives():
    kin = PitchKinematics(A_star=0.5, f=2.0, DC=1.0)
    t = np.linspace(0, 1, 2001)
    th, thd, thdd = kin(t)
    assert kin.theta0 == pytest.approx(math.asin(0.25))
    np.testing.assert_allclose(th, kin.theta0 * np.sin(4 * np.pi * t), atol=1e-15)
    np.testing.assert_allclose(np.gradient(th, t)[5:-5], thd[5:-5], rtol=0, atol=2e-4 * thd.max())


@pytest.mark.parametrize("DC", [0.2, 0.5, 0.9])
def test_intermittent_signal(DC):
    kin = PitchKinematics(A_star=0.7, f=1.0, DC=DC, envelope_m=9.0)
    t = np.linspace(0, 3 * kin.T_cycle, 60001)
    th, thd, thdd = kin(t)
    dt = t[1] - t[0]
    that = np.mod(t, kin.T_cycle) / kin.T_burst
    # analytic derivatives agree with central differences (O(dt^2) ~ 1e-6 relative), except at
    # the samples straddling a junction, where theta'' jumps and the difference errs by O(dt)
    away = (np.abs(that - 1.0) > 3 * dt / kin.T_burst) & (that > 3 * dt / kin.T_burst)
    away[:2] = away[-2:] = False
    np.testing.assert_allclose(np.gradient(th, dt)[away], thd[away], atol=1e-4 * abs(thd).max())
    # coast: theta = 0 exactly
    assert np.all(th[that > 1.0] == 0.0)
    # smooth junctions: theta and theta_dot continuous (-> 0 at t_hat = 0, 1)
    for tj in (kin.T_cycle, kin.T_cycle + kin.T_burst):
        a, b = kin(tj - 1e-7), kin(tj + 1e-7)
        assert abs(a[0] - b[0]) < 1e-9 and abs(a[1] - b[1]) < 1e-5
    # peak pitch of the enveloped signal ~0.98 theta_0 (docs/method.md §3.1)
    assert th.max() / kin.theta0 == pytest.approx(0.98, abs=0.01)


def test_dc_one_equals_continuous_signal():
    a = PitchKinematics(0.5, 1.0, 1.0)
    t = np.linspace(0, 3, 301)
    np.testing.assert_array_equal(a(t)[0], a.theta0 * np.sin(2 * np.pi * t))


# ------------------------------------------------------------------------------------------
# BodyPose: pitch about a pivot and heave
# ------------------------------------------------------------------------------------------
def _seed_place(sec, te_dir, x_le, z_le, theta, theta_dot, u_frame, w_frame=0.0):
    """The seed's pose (pitch about the LE), written out as it was before pivots existed."""
    from panelsim.body.geometry import rotate

    x, z = to_inertial(sec.x, sec.z, x_le, z_le, theta)
    cx, cz = to_inertial(sec.cx, sec.cz, x_le, z_le, theta)
    mx, mz = to_inertial(sec.mx, sec.mz, x_le, z_le, theta)
    tx, tz = rotate(sec.tx, sec.tz, theta)
    nx, nz = rotate(sec.nx, sec.nz, theta)
    vpx = theta_dot * (mz - z_le)
    vpz = -theta_dot * (mx - x_le)
    dx, dz = rotate(te_dir[0], te_dir[1], theta)
    return dict(x=x, z=z, cx=cx, cz=cz, mx=mx, mz=mz, tx=tx, tz=tz, nx=nx, nz=nz,
                vx=u_frame + vpx, vz=w_frame + vpz, vpx=vpx, vpz=vpz, te_x=float(x[0]),
                te_z=float(z[0]), te_dir_x=float(dx), te_dir_z=float(dz))


def _body(N=40, c=0.07):
    from panelsim.flow.bem import BodySystem

    return BodySystem.assemble(teardrop(N, c, 0.1))


def test_pose_default_pivot_is_bit_identical_to_the_seed():
    from panelsim.flow.bem import BodyPose

    body = _body()
    rng = np.random.default_rng(7)
    for _ in range(20):
        x_le, th, thd, U = rng.uniform(-5, 5), rng.uniform(-0.8, 0.8), rng.uniform(-20, 20), \
            rng.uniform(-1, 0)
        ref = _seed_place(body.section, body.te_direction_body, x_le, 0.0, th, thd, U)
        for pose in (BodyPose.place(body, x_le, 0.0, th, thd, U),
                     BodyPose.place(body, x_le, 0.0, th, thd, U, 0.0, pivot=0.0, h_dot=0.0)):
            for k, v in ref.items():
                assert np.array_equal(getattr(pose, k), v), k
            assert (pose.pivot_x, pose.pivot_z) == (x_le, 0.0)


def test_pose_pivot_and_heave_kinematics():
    from panelsim.flow.bem import BodyPose
    from panelsim.motion.gaits import HeavePitch

    body = _body()
    c = body.section.chord
    g = HeavePitch.from_amplitudes(0.1 * c, 0.3, 2.0, phase=1.0, pivot=0.35)
    U = 0.2

    def pose(t):
        return BodyPose.place_motion(body, -U * t, -U, g.motion(t), g.pivot)

    t, d = 0.123, 1e-6
    p0, pp, pm = pose(t), pose(t + d), pose(t - d)
    m = g.motion(t)
    # the pivot is at (x_frame + x_p, h) and does not rotate
    assert p0.pivot_x == pytest.approx(-U * t + 0.35 * c, abs=1e-15)
    assert p0.pivot_z == float(m.h)
    # body-point velocity = d/dt of the inertial midpoint positions (central difference,
    # O(d^2 w^3) ~ 1e-11 relative): translation + heave + pitch about the pivot
    np.testing.assert_allclose(p0.vx, (pp.mx - pm.mx) / (2 * d), rtol=0, atol=1e-7)
    np.testing.assert_allclose(p0.vz, (pp.mz - pm.mz) / (2 * d), rtol=0, atol=1e-7)
    # relative to the translating frame: subtract the frame velocity only
    np.testing.assert_allclose(p0.vpx, p0.vx + U, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(p0.vpz, p0.vz)
    # minus the heave, what is left is a rotation about the pivot: speed |theta_dot| r (1e-12)
    r = np.hypot(p0.mx - p0.pivot_x, p0.mz - p0.pivot_z)
    np.testing.assert_allclose(np.hypot(p0.vpx, p0.vpz - float(m.h_dot)),
                               abs(float(m.theta_dot)) * r, rtol=1e-12)
    # geometry is rigid: pivot 0 and pivot 0.35 differ by a rigid motion only
    q = BodyPose.place(body, 0.0, 0.0, 0.3, 0.0, 0.0)
    np.testing.assert_allclose(np.hypot(np.diff(p0.x), np.diff(p0.z)),
                               np.hypot(np.diff(q.x), np.diff(q.z)), rtol=1e-12)


def test_pitching_moment_splits_the_power():
    # P = -sum F_j . v_j (forces.pressure_loads with the pose's frame-relative velocities) equals
    # P_h + P_theta = -F_z h_dot - M theta_dot for any pressure: the same sum regrouped, 1e-12
    from panelsim.flow.bem import BodyPose, pitching_moment
    from panelsim.flow.forces import pressure_loads

    body = _body(60)
    sec = body.section
    rng = np.random.default_rng(2)
    for pivot in (0.0, 0.25, 1.3, -0.4):
        th, thd, hd = 0.2, 3.0, -0.05
        pose = BodyPose.place(body, 1.0, 0.02, th, thd, -0.3, 0.0, pivot=pivot, h_dot=hd)
        p = rng.normal(size=sec.n_panels) * 100
        loads = pressure_loads(p, sec.length, pose.nx, pose.nz, pose.vpx, pose.vpz)
        M = pitching_moment(pose, p, sec.length)
        split = -loads.fz * hd - M * thd
        assert split == pytest.approx(loads.power, rel=1e-12, abs=1e-12 * np.abs(p).sum())
    # sign: an upward push on the tail (behind the LE pivot) lifts the TE, i.e. nose DOWN
    # (nose up moves the TE to -z), so M < 0
    pose = BodyPose.place(body, 0.0, 0.0, 0.0, 0.0, 0.0)
    p = np.where((sec.mx > 0.5 * sec.chord) & (sec.nz < 0), 1.0, 0.0)   # push up on the lower tail
    assert pitching_moment(pose, p, sec.length) < 0
