"""Schools (docs/method.md §7): the coupled multi-body solve against identities of the physics.

Small resolutions (N = 40, N_step = 40) keep the file to about a minute on one core; each
tolerance says why it is what it is.
"""
from dataclasses import replace

import numpy as np
import pytest

import panelsim
from panelsim import ParameterError, PrescribedCase, SchoolCase, SchoolMember, SwimmerCase

TOWED = PrescribedCase(A_star=0.5, k=1.0, N=40, N_step=40, n_cycles=4)
# the plain path explicitly (a school's swimmers couple plainly: no restarts, no merging)
SWIMMER = SwimmerCase(Li=0.4, A_star=0.7, DC=0.5, N=40, N_step=40, max_cycles=4, min_cycles=1,
                      u0=0.1, acceleration="none", merge_spacing=0.0, tree_near_cutoff=12.0)


@pytest.fixture(scope="module")
def lone_towed():
    return panelsim.simulate_prescribed(TOWED)


@pytest.fixture(scope="module")
def mirrored_pair():
    """Two towed foils side by side 1 c apart, mirrored about z = -0.5 c (anti-phase)."""
    return panelsim.simulate_school(SchoolCase(bodies=[TOWED,
                                                       SchoolMember(TOWED, z0=-1.0, mirror=True)]))


@pytest.mark.parametrize("case", [SWIMMER, PrescribedCase(A_star=0.5, k=1, N=40, N_step=40,
                                                          n_cycles=2)])
def test_one_body_school_equals_simulate_bit_for_bit(case):
    lone = (panelsim.simulate(case) if isinstance(case, SwimmerCase)
            else panelsim.simulate_prescribed(case))
    school = panelsim.simulate_school(SchoolCase(bodies=[case]))
    assert school.sizes["body"] == 1
    for name in ("C_T", "C_P", "eta") + (("U_mean", "CoT") if "CoT" in lone else ()):
        assert float(school[name][0]) == float(lone[name]), name   # exact: same code path
    np.testing.assert_array_equal(school["thrust"].values[0], lone["thrust"].values)


def test_bodies_far_apart_reproduce_the_lone_body(lone_towed):
    """1000 chords apart the other body's influence is ~ (c / 1000 c)^1 of its wake's far field
    times its circulation: ~1e-7 relative, so 1e-6 tests the coupled solve, the onset flow and
    its pressure terms against the lone-body scheme."""
    school = panelsim.simulate_school(SchoolCase(bodies=[TOWED, SchoolMember(TOWED, x0=1000.0)]))
    for k in range(2):
        for name in ("C_T", "C_P"):
            assert abs(float(school[name][k]) / float(lone_towed[name]) - 1.0) < 1e-6, (k, name)


def test_self_propelled_bodies_far_apart_reproduce_the_lone_swimmer():
    """Each swimmer's own 1-DOF x-motion, fast wake; reference=True runs the swimmer alone
    (panelsim.simulate): its CoT is the lone CoT exactly and the ratio is 1 to 1e-6."""
    lone = panelsim.simulate(SWIMMER)
    school = panelsim.simulate_school(SchoolCase(bodies=[SWIMMER,
                                                         SchoolMember(SWIMMER, z0=1000.0)]),
                                      reference=True)
    for k in range(2):
        for name in ("C_T", "C_P", "U_mean", "CoT"):
            assert abs(float(school[name][k]) / float(lone[name]) - 1.0) < 1e-6, (k, name)
        assert float(school["CoT_alone"][k]) == float(lone["CoT"])
        assert abs(float(school["CoT_ratio"][k]) - 1.0) < 1e-6
    assert abs(float(school["CoT_group"]) / float(lone["CoT"]) - 1.0) < 1e-6
    assert int(school["converged"]) == int(lone["converged"])


def test_mirror_symmetry_every_step(mirrored_pair):
    """Mirrored bodies: equal thrust, opposite lift at every step. The scheme is symmetric in
    exact arithmetic; 1e-10 of the load amplitude leaves round-off (seen ~1e-12) room."""
    T, L = mirrored_pair["thrust"].values, mirrored_pair["lift"].values
    assert np.abs(T[0] - T[1]).max() < 1e-10 * np.abs(T).max()
    assert np.abs(L[0] + L[1]).max() < 1e-10 * np.abs(L).max()


def test_wall_by_images_equals_the_mirrored_pair(mirrored_pair):
    """A wall 0.5 c below the body is the mirrored pair at a gap of 1 c: same numbers to
    round-off (the image is solved as the pair's second body)."""
    wall = panelsim.simulate_school(SchoolCase(bodies=[TOWED], wall_z=-0.5))
    assert wall.sizes["body"] == 1
    for name in ("thrust", "lift", "power"):
        a, b = wall[name].values[0], mirrored_pair[name].values[0]
        assert np.abs(a - b).max() <= 1e-12 * np.abs(b).max(), name


def test_kelvin_whole_school(mirrored_pair):
    """Bound plus wake circulation of the whole school is zero at every step (shedding keeps
    each body's sum zero; 1e-14 of the bound circulation is round-off)."""
    total = (mirrored_pair["circulation_bound"] + mirrored_pair["circulation_wake"]).sum("body")
    scale = np.abs(mirrored_pair["circulation_bound"].values).max()
    assert np.abs(total.values).max() < 1e-14 * scale


def test_four_bodies_mirror_symmetry_and_kelvin(monkeypatch):
    """Two staggered foils and their mirror images about z = -0.5 c (anti-phase), fast wake:
    four bodies, so the rollup goes through one mutual traversal of all wakes
    (panelsim.school.wakes), whose cells are each wake's chain blocks, mirrored with the wakes.
    Each body and its image have equal thrust and opposite lift at every step to 1e-7 of the
    amplitude. Measured up to 2.9e-9 (thrust) and 7.4e-9 (lift): the traversal is symmetric to
    round-off for exact images (unit test), but z -> -c - z is not exact in floating point,
    and 1-ulp differences now and then decide a cell pair differently (expansion or exact
    sum). The per-pair path's Morton target trees depend on the orientation: 7e-5 here,
    1.1e-5 for the mirrored pair with the fast wake (the pair's 1e-10 check uses the direct
    wake). The whole school's bound plus wake
    circulation is zero at every step (1e-14 of the bound circulation)."""
    import panelsim.school.rollup as sr

    calls = []
    traversal = sr.school_wake_velocity
    monkeypatch.setattr(sr, "school_wake_velocity",
                        lambda *a: calls.append(1) or traversal(*a))
    case = replace(TOWED, n_cycles=3, wake_method="fast")
    s = panelsim.simulate_school(SchoolCase(bodies=[
        case, SchoolMember(case, x0=1.5, z0=1.0),
        SchoolMember(case, z0=-1.0, mirror=True), SchoolMember(case, x0=1.5, z0=-2.0,
                                                               mirror=True)]))
    assert len(calls) > 40          # the mutual traversal ran (wakes past 64 nodes)
    T, L = s["thrust"].values, s["lift"].values
    for k, image in ((0, 2), (1, 3)):
        assert np.abs(T[k] - T[image]).max() < 1e-7 * np.abs(T).max(), k
        assert np.abs(L[k] + L[image]).max() < 1e-7 * np.abs(L).max(), k
    assert np.abs(T[1] - T[0]).max() > 1e-3 * np.abs(T).max()    # the bodies interact
    total = (s["circulation_bound"] + s["circulation_wake"]).sum("body")
    assert np.abs(total.values).max() < 1e-14 * np.abs(s["circulation_bound"].values).max()


@pytest.mark.parametrize("N_step", [40, 80])
def test_onset_flow_matches_panels_without_impingement(mirrored_pair, N_step):
    """Side by side nothing impinges: the other wake as Gaussian-core vortices in the source term
    (with its d phi/dt in the pressure) must give the loads of the doublet-panel potential in the
    Dirichlet condition to < 1e-3 (N = 40; measured C_T 4.5e-5 / 4.9e-4, C_P 6.6e-4 / 7.0e-4 at
    N_step = 40 / 80). It holds because the rollup sees each body as the lone-body scheme does
    (docs/method.md §7, The rollup): without that, C_P differed by 1.2e-3 at N_step = 80."""
    case = TOWED if N_step == 40 else replace(TOWED, N_step=N_step)
    school = SchoolCase(bodies=[case, SchoolMember(case, z0=-1.0, mirror=True)])
    blobs = mirrored_pair if N_step == 40 else panelsim.simulate_school(school)
    panels = panelsim.simulate_school(school, external="panels")
    for name in ("C_T", "C_P"):
        a, b = float(blobs[name][0]), float(panels[name][0])
        assert abs(a / b - 1.0) < 1e-3, name


def test_onset_flow_matches_panels_for_a_wake_passing_close():
    """Staggered: the leader's wake passes 1 c beside the follower (0.75 c clear gap behind,
    towed at the self-propelled conditions k = 0.35) without crossing it, so the lone-body
    scheme (the wake's doublet-panel potential in the follower's Dirichlet condition) is valid
    there too. The follower's loads from the onset flow and its d phi/dt then agree with it:
    per step to < 1.5 % of the thrust range (measured 0.65 % at N = 40, 0.40 % at 60, 0.31 %
    at 100: the two discretisations of a wake passing close converge together), cycle means to
    < 1 % (C_T 0.55 / 0.37 / 0.23 %, C_P 0.02-0.03 %), while the follower's thrust is 1.37x the
    lone foil's: the wake's effect is 60x larger than the disagreement."""
    case = PrescribedCase(A_star=0.5, k=0.35, U=0.2, N=40, N_step=40, n_cycles=6)
    school = SchoolCase(bodies=[case, SchoolMember(case, x0=1.75, z0=1.0)])
    blobs = panelsim.simulate_school(school)
    panels = panelsim.simulate_school(school, external="panels")
    lone = panelsim.simulate_prescribed(case)
    a, b = blobs["thrust"].values[1], panels["thrust"].values[1]
    assert np.abs(a - b).max() < 0.015 * np.abs(b).max()
    for name in ("C_T", "C_P"):
        assert abs(float(blobs[name][1]) / float(panels[name][1]) - 1.0) < 0.01, name
    assert float(blobs["C_T"][1]) / float(lone["C_T"]) > 1.2


@pytest.mark.parametrize("phase_deg", [0.0, 180.0])
def test_tandem_impingement_is_smooth_and_cycle_converged(lone_towed, phase_deg):
    """Gap 0.5 c: the leader's wake runs into the follower. Ten cycles, both bodies' cycle means
    converged (last two cycles within 1 %: the lone body's own cycle-to-cycle change at this
    resolution is ~0.1 %), and no per-step spike: |thrust(t)| within 3x the lone body's range
    (a panel cutting the follower gave 100-700x)."""
    case = PrescribedCase(A_star=0.5, k=1.0, N=40, N_step=40, n_cycles=10)
    s = panelsim.simulate_school(SchoolCase(bodies=[case, SchoolMember(case, x0=1.5,
                                                                       phase_deg=phase_deg)]))
    lone_range = np.abs(lone_towed["thrust"].values).max()
    T = s["thrust"].values
    assert np.all(np.isfinite(T))
    assert np.abs(T).max() < 3.0 * lone_range
    tc = s["thrust_cycle"].values
    assert np.all(np.abs(tc[:, -1] / tc[:, -2] - 1.0) < 0.01), tc[:, -3:]


def test_bad_schools_name_the_body_and_parameter():
    with pytest.raises(ParameterError, match="bodies"):
        SchoolCase(bodies=[])
    with pytest.raises(ParameterError) as exc:
        SchoolCase(bodies=[TOWED, SchoolMember(TOWED, x0=0.3)])
    assert exc.value.name == "bodies[1].x0"
    with pytest.raises(ParameterError) as exc:
        SchoolCase(bodies=[TOWED, SchoolMember(PrescribedCase(N=40, N_step=50), x0=3.0)])
    assert exc.value.name == "bodies[1].N_step"
    with pytest.raises(ParameterError) as exc:
        SchoolCase(bodies=[TOWED], wall_z=-0.02)     # the body would overlap its image
    assert exc.value.name == "bodies[0].z0"
    with pytest.raises(ParameterError) as exc:
        SchoolCase(bodies=[PrescribedCase(N=40, N_step=40, section="naca2412")], wall_z=-1.0)
    assert exc.value.name == "bodies[0].section"
    with pytest.raises(ParameterError) as exc:
        SchoolMember(TOWED, x0="1")
    assert exc.value.name == "x0"
    with pytest.raises(TypeError):
        panelsim.simulate_school(TOWED)


@pytest.mark.parametrize("x0, z0", [(1.5, 0.0), (0.0, -1.0), (3.0, 2.0)])
def test_cross_influence_expansion_matches_exact_kernels(x0, z0):
    """The far-field expansion of a body's panels at another body (tandem 0.5 c, side by side,
    diagonal) against the exact panel kernels: 1e-12 of the largest entry (aimed at 1e-13);
    the source potential against the size of its terms, sum_j |S_ij sigma_j| (the sum itself
    nearly cancels for these strengths)."""
    from panelsim.flow.bem import BodyPose, BodySystem
    from panelsim.motion.case_gait import case_section
    from panelsim.kernels import influence_matrices
    from panelsim.school.coupled_solve import cross_influence

    case = PrescribedCase(N=150)
    body = BodySystem.assemble(case_section(case))
    a = BodyPose.place(body, 0.0, 0.0, 0.3, 0.0, -0.1)
    b = BodyPose.place(body, x0 * case.chord, z0 * case.chord, -0.2, 0.0, -0.1)
    sigma = np.sin(np.arange(150.0))
    S, D = influence_matrices(b.cx, b.cz, a.x, a.z)
    Df, phi = cross_influence(b.cx, b.cz, a.x, a.z, sigma)
    assert np.abs(Df - D).max() < 1e-12 * np.abs(D).max()
    assert np.abs(phi - S @ sigma).max() < 1e-12 * (np.abs(S) @ np.abs(sigma)).max()


@pytest.mark.parametrize("cls, kw, name", [
    (SchoolMember, dict(case="x"), "case"),
    (SchoolMember, dict(case=TOWED, x0="x"), "x0"),
    (SchoolMember, dict(case=TOWED, z0=float("nan")), "z0"),
    (SchoolMember, dict(case=TOWED, phase_deg=True), "phase_deg"),
    (SchoolMember, dict(case=TOWED, mirror="yes"), "mirror"),
    (SchoolCase, dict(bodies="x"), "bodies"),
    (SchoolCase, dict(bodies=[TOWED, 3]), "bodies[1].case"),
    (SchoolCase, dict(bodies=[TOWED], wall_z="x"), "wall_z"),
    (SchoolCase, dict(bodies=[TOWED], gap_tolerance=0.0), "gap_tolerance"),
    (SchoolCase, dict(bodies=[TOWED], max_cycles=2.5), "max_cycles"),
])
def test_every_school_field_is_checked(cls, kw, name):
    with pytest.raises(ParameterError) as exc:
        cls(**kw)
    assert exc.value.name == name


def test_frozen_far_wake_nodes_are_pushed_out_of_another_body():
    """A leader whose wake freezes 0.3 c behind its TE (fast wake, §4.7) and a towed follower
    0.5 c behind: frozen nodes stand still while the follower swims through them. No node of the
    leader's wake, frozen or not, may be inside the follower after the push-out of any step
    (a vortex inside a body breaks its Dirichlet condition), and frozen nodes were moved."""
    from panelsim.motion.case_gait import case_gait, case_section
    from panelsim.body.geometry import points_inside
    from panelsim.school.multibody import BodyState, SchoolSimulation
    from panelsim.flow.simulation import Simulation

    case = PrescribedCase(A_star=0.5, k=1.0, N=40, N_step=40, n_cycles=3, wake_method="fast",
                          freeze_distance=0.3)
    gait, c = case_gait(case), case.chord
    dt = gait.T_burst / case.N_step
    sims = [Simulation(case_section(case), case.numerics(), case.rho, dt) for _ in range(2)]
    school = SchoolSimulation(sims)
    leader = sims[0].wake
    frozen_seen = 0
    for n in range(3 * case.N_step):
        t = n * dt
        mo = gait.motion(t)
        school.solve([BodyState(-case.U * t, 0.0, case.U, mo),
                      BodyState(1.5 * c - case.U * t, 0.0, case.U, mo)])
        follower = sims[1].last.pose
        inside = points_inside(leader.x[:leader.n], leader.z[:leader.n], follower.x, follower.z)
        assert not inside.any(), (n, np.nonzero(inside)[0], leader.n_frozen)
        frozen_seen = max(frozen_seen, leader.n_frozen)
        school.advance_wakes()
    assert frozen_seen > 0 and school.pushed_out[0] > 0
