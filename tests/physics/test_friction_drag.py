"""Friction drag, opt-in (issue 23 §1; panelsim.runs.friction): the fields, the flags, the off
path bit for bit, the towed teardrop's friction against a flat plate, the swimmer's slow-down,
the snapshots, and the failures (exit 2 naming the parameter, exit 3 with one line)."""
import math

import numpy as np
import pytest
import xarray as xr

import panelsim
from panelsim import cli
from panelsim.errors import ParameterError
from panelsim.runs import friction

SMALL = dict(N=24, N_step=24)


@pytest.fixture
def no_boundary_layer(monkeypatch):
    """The off path must never march the boundary layer."""
    def refuse(*a, **k):
        raise AssertionError("the boundary layer was marched with viscous_drag off")
    monkeypatch.setattr(friction, "body_boundary_layer", refuse)


# ------------------------------------------------------------------------------- off: unchanged
def test_fields_defaults_and_identity():
    for cls in (panelsim.PrescribedCase, panelsim.SwimmerCase):
        c = cls(**SMALL)
        assert c.viscosity == 1.0e-6 and c.viscous_drag is False
        d = c.as_dict()
        assert "viscosity" not in d and "viscous_drag" not in d      # identities unchanged
        assert cls(**SMALL, viscous_drag=True).as_dict()["viscous_drag"] is True
        assert cls(**SMALL) == cls(**SMALL, viscosity=1.0e-6, viscous_drag=False)


def test_off_prescribed_is_bit_for_bit(no_boundary_layer):
    kw = dict(A_star=0.5, k=1.0, n_cycles=1, **SMALL)
    a = panelsim.simulate_prescribed(panelsim.PrescribedCase(**kw))
    b = panelsim.simulate_prescribed(panelsim.PrescribedCase(**kw, viscosity=3e-6,
                                                             viscous_drag=False))
    for name in ("thrust", "lift", "power", "moment"):
        assert np.array_equal(a[name].values, b[name].values), name
    assert float(a.C_T) == float(b.C_T)
    assert not any(k in b for k in ("friction_drag", "C_f", "transition_upper"))


def test_off_swimmer_is_bit_for_bit(no_boundary_layer):
    kw = dict(Li=0.08, A_star=0.5, DC=0.5, f=1.0, max_cycles=1, min_cycles=1, steady_cycles=1,
              **SMALL)
    a = panelsim.simulate(panelsim.SwimmerCase(**kw), snapshot_cycle_fractions=[1.0])
    b = panelsim.simulate(panelsim.SwimmerCase(**kw, viscosity=2e-6),
                          snapshot_cycle_fractions=[1.0])
    for name in ("thrust", "U", "power", "drag"):
        assert np.array_equal(a[name].values, b[name].values), name
    assert float(a.CoT) == float(b.CoT) and float(a.U_mean) == float(b.U_mean)
    assert "snapshot_cf" not in b and "friction_drag" not in b


# ------------------------------------------------------------------------------ on: the edges
def test_on_prescribed_records_and_balance():
    """thrust = -(pressure fx + friction fx): on and off see the same flow (the friction does
    not act on a towed foil's flow), so thrust_off - thrust_on is the friction drag, exactly."""
    kw = dict(A_star=0.3, k=1.0, U=0.15, n_cycles=1, **SMALL)
    off = panelsim.simulate_prescribed(panelsim.PrescribedCase(**kw))
    on = panelsim.simulate_prescribed(panelsim.PrescribedCase(**kw, viscous_drag=True))
    fd = on.friction_drag.values
    assert np.allclose(off.thrust.values - on.thrust.values, fd, rtol=1e-12, atol=1e-15)
    assert np.all(fd > 0.0)
    assert np.allclose(on.power.values - off.power.values, on.power_friction.values,
                       rtol=1e-9, atol=1e-15)
    assert float(on.C_f) == pytest.approx(
        float(on.friction_drag_mean) / (0.5 * 1000.0 * 0.15 ** 2 * 0.07), rel=1e-12)
    for side in ("upper", "lower"):
        tr = on[f"transition_{side}"].values
        assert np.all((tr[np.isfinite(tr)] > 0.0) & (tr[np.isfinite(tr)] < 1.0))
    for name in ("friction_drag", "C_f", "separation_upper", "power_friction"):
        assert on[name].attrs["units"] and on[name].attrs["long_name"]


def test_snapshots_carry_the_skin_friction():
    case = panelsim.SwimmerCase(Li=0.08, A_star=0.5, DC=1.0, f=1.0, max_cycles=1, min_cycles=1,
                                steady_cycles=1, viscous_drag=True, **SMALL)
    ds = panelsim.simulate(case, snapshot_cycle_fractions=[0.5, 1.0])
    assert ds.snapshot_cf.shape == (2, 24) and ds.snapshot_tau.shape == (2, 24)
    assert ds.snapshot_tau.attrs["units"] == "Pa"
    assert np.all(np.isfinite(ds.snapshot_cf.values)) and np.any(ds.snapshot_cf.values != 0.0)
    assert float(ds.friction_drag_mean) > 0.0 and float(ds.C_f) > 0.0


def test_cli_flags(tmp_path):
    out = tmp_path / "t.nc"
    rc = cli.main(["prescribed", "--A-star", "0.3", "--k", "1", "--U", "0.15", "--cycles", "1",
                   "--N", "24", "--N-step", "24", "--viscous-drag", "--viscosity", "2e-6",
                   "-o", str(out)])
    assert rc == 0
    with xr.open_dataset(out) as ds:
        assert "friction_drag" in ds and float(ds.C_f) > 0.0
        assert ds.friction_drag.attrs["units"] == "N m-1"
    help_text = cli.build_parser()._subparsers._group_actions[0].choices["run"].format_help()
    assert "--viscous-drag" in help_text and "--viscosity" in help_text


# ---------------------------------------------------------------------------------- failures
@pytest.mark.parametrize("value", ["-1e-6", "0", "nan", "inf", "2"])
def test_cli_bad_viscosity_exit_2(tmp_path, capsys, value):
    for cmd in (["prescribed", "--A-star", "0.3", "--k", "1"],
                ["run", "--Li", "0.08", "--A-star", "0.5", "--DC", "0.5", "--f", "1"]):
        with pytest.raises(SystemExit) as exc:
            cli.main([*cmd, "--viscous-drag", f"--viscosity={value}",
                      "-o", str(tmp_path / "x.nc")])
        assert exc.value.code == cli.EXIT_BAD_PARAMETER
        err = capsys.readouterr().err
        assert "viscosity" in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("kw, name", [
    (dict(viscosity=-1e-6), "viscosity"), (dict(viscosity=math.nan), "viscosity"),
    (dict(viscosity="1e-6"), "viscosity"), (dict(viscous_drag=1), "viscous_drag"),
    (dict(viscous_drag=True, torsion_stiffness=1.0), "viscous_drag"),
])
def test_api_bad_values_name_the_parameter(kw, name):
    for cls in (panelsim.PrescribedCase, panelsim.SwimmerCase):
        with pytest.raises(ParameterError) as exc:
            cls(**SMALL, **kw)
        assert exc.value.name == name


def test_a_school_refuses_viscous_drag_so_far():
    c = panelsim.PrescribedCase(**SMALL, viscous_drag=True)
    with pytest.raises(ParameterError, match=r"bodies\[0\]\.viscous_drag"):
        panelsim.SchoolCase(bodies=[panelsim.SchoolMember(c, 0.0, 0.0),
                                    panelsim.SchoolMember(c, 3.0, 0.0)])


def test_failing_march_exit_3_one_line(tmp_path, capsys):
    """A fast heave (h0 = c, k = 5) drives the relative flow round the whole surface one way:
    no stagnation point, so no boundary layer to march."""
    rc = cli.main(["prescribed", "--heave", "1", "--pitch-deg", "0", "--k", "5", "--U", "0.1",
                   "--cycles", "1", "--N", "24", "--N-step", "24", "--viscous-drag",
                   "-o", str(tmp_path / "x.nc")])
    assert rc == cli.EXIT_FAILED
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "no stagnation point" in err and "step" in err
    assert not (tmp_path / "x.nc").exists()


# ------------------------------------------------------------------------------------ physics
def _flat_plate(re_c, x_tr, x_sep):
    """Two-sided friction drag / (q c) of a flat plate attached to x_sep/c: Blasius to x_tr,
    then Prandtl's 1/7 law from a virtual origin matching theta at x_tr (D = rho U^2 theta)."""
    if x_tr >= x_sep:
        return 2.0 * 1.328 * math.sqrt(x_sep / re_c)
    theta_tr = 0.664 * x_tr / math.sqrt(re_c * x_tr)
    x_eff = (theta_tr / 0.036 * re_c ** 0.2) ** (1.0 / 0.8)
    return 2.0 * 2.0 * 0.036 * (x_eff + x_sep - x_tr) ** 0.8 * re_c ** -0.2


@pytest.mark.physics
@pytest.mark.parametrize("nu, band", [(1.0e-6, (1.2, 2.4)), (1.0e-7, (0.6, 1.1))])
def test_towed_teardrop_against_a_flat_plate(nu, band):
    """The seed's teardrop towed at U = 0.15 m/s with a tiny pitch (0.5 deg), Re = U c / nu =
    1.05e4 and 1.05e5, N = 80: C_f > 0 and within a factor of the flat plate attached over the
    same length (laminar to the mean transition, turbulent to the mean separation).

    The factor, from the velocity distribution: at Re 1e4 the attached part is the nose alone
    (separation x/c ~ 0.1), where u_e reaches 1.65 U (the semicircular nose joining the straight
    taper) and the laminar shear, ~ u_e^1.5 at a given length, is up to 2.1x the plate's, with a
    favourable gradient (lambda up to 0.075: l 0.33 against 0.22): measured 1.70. At Re 1e5 the
    layer stays attached to the TE and the turbulent afterbody decelerates (u_e from 1.65 U to
    ~1 U): Head's H rises and Ludwieg-Tillmann's c_f falls ~ 10^(-0.678 dH): measured 0.81."""
    U, c = 0.15, 0.07
    ds = panelsim.simulate_prescribed(panelsim.PrescribedCase(
        pitch_deg=0.5, k=1.0, U=U, N=80, N_step=40, n_cycles=2, viscous_drag=True,
        viscosity=nu))
    last = slice(ds.time.size // 2, None)
    tr = np.nanmedian(np.r_[ds.transition_upper.values[last], ds.transition_lower.values[last]])
    sep = np.r_[ds.separation_upper.values[last], ds.separation_lower.values[last]]
    x_sep = float(np.median(np.where(np.isnan(sep), 1.0, sep)))
    C_f = float(ds.C_f)
    ref = _flat_plate(U * c / nu, float(tr), x_sep)
    assert C_f > 0.0
    assert 0.03 < tr < 0.08                                        # at the nose's velocity peak
    assert band[0] < C_f / ref < band[1], (C_f, ref, tr, x_sep)
    # a nearly symmetric flow: both sides alike
    assert np.nanmedian(ds.transition_upper.values[last]) == pytest.approx(
        np.nanmedian(ds.transition_lower.values[last]), abs=0.01)


@pytest.mark.physics
def test_swimmer_with_friction_swims_slower():
    """The seed's DC 1 swimmer (Li 0.04, A* 0.7) at N = N_step = 40 over 6 cycles from the same
    start: with the propulsor's friction added to the drag law, Ubar falls and CoT changes
    (measured, cycle 6: Ubar 0.2603 -> 0.2508 m/s, -3.6 %, still falling; CoT +0.8 %. At steady
    state, N = 80: Ubar -6.8 %, CoT +1.8 %)."""
    kw = dict(Li=0.04, A_star=0.7, DC=1.0, f=1.0, N=40, N_step=40, u0=0.25, max_cycles=6,
              min_cycles=6, acceleration="none")
    off = panelsim.simulate(panelsim.SwimmerCase(**kw))
    on = panelsim.simulate(panelsim.SwimmerCase(**kw, viscous_drag=True))
    u_off, u_on = float(off.U_cycle[-1]), float(on.U_cycle[-1])
    assert u_on < 0.98 * u_off
    assert float(on.CoT) != float(off.CoT)
    assert float(on.friction_drag_mean) > 0.0
    assert 0.0 < float(on.C_f) < 0.1
