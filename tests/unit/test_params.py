"""The case dataclasses: strict types and ranges on every field, cross-field checks, defaults
defined once (Numerics -> cases -> CLI), and wrong argument types to simulate."""
import dataclasses
import math

import numpy as np
import pytest

import panelsim
from panelsim import Numerics, ParameterError, PrescribedCase, SwimmerCase
from panelsim.params import (CASE_NUMERICS, CHOICES, INTEGERS, NUMERICS_FIELDS, RANGES,
                             _CaseNumerics, check_can_converge, check_range, check_value)

CASES = (Numerics, PrescribedCase, SwimmerCase)


def _raises_naming(name, cls, **kw):
    with pytest.raises(ParameterError) as exc:
        cls(**kw)
    assert exc.value.name == name, exc.value
    msg = str(exc.value)
    assert f"{name}=" in msg and "allowed" in msg and "\n" not in msg
    return msg


# ---- strict API: every field checked for type and range ------------------------------------------
@pytest.mark.parametrize("cls, kw, name", [
    (SwimmerCase, dict(N_step=24.5), "N_step"),
    (SwimmerCase, dict(max_cycles=2.5), "max_cycles"),
    (SwimmerCase, dict(max_cycles=True), "max_cycles"),
    (SwimmerCase, dict(rollup="false"), "rollup"),
    (SwimmerCase, dict(rollup=0), "rollup"),
    (SwimmerCase, dict(Li="0.4"), "Li"),
    (SwimmerCase, dict(f=True), "f"),
    (SwimmerCase, dict(N=float("nan")), "N"),
    (SwimmerCase, dict(N=150.0), "N"),
    (SwimmerCase, dict(u0="fast"), "u0"),
    (SwimmerCase, dict(u0=float("inf")), "u0"),
    (SwimmerCase, dict(wake_method="Fast"), "wake_method"),
    (SwimmerCase, dict(tolerance=float("nan")), "tolerance"),
    (PrescribedCase, dict(n_cycles=2.0), "n_cycles"),
    (PrescribedCase, dict(U="0.1"), "U"),
    (PrescribedCase, dict(k=None), "k"),
    (PrescribedCase, dict(wake_method=None), "wake_method"),
    (Numerics, dict(tree_order=12.0), "tree_order"),
    (Numerics, dict(rollup=np.float64(1.0)), "rollup"),
])
def test_wrong_types_raise_parameter_error_naming_the_field(cls, kw, name):
    _raises_naming(name, cls, **kw)


@pytest.mark.parametrize("cls", CASES)
def test_every_field_is_checked_for_type(cls):
    """A value of the wrong type in ANY field raises ParameterError naming it: no field escapes
    the checks (fields added later must get a RANGES/CHOICES entry, or construction fails)."""
    for f in dataclasses.fields(cls):
        bad = "x" if f.type != "str" else 3
        if f.type == "float | str":
            bad = "not-a-word"
        _raises_naming(f.name, cls, **{f.name: bad})
        if f.type in ("int", "float"):
            _raises_naming(f.name, cls, **{f.name: True})
            _raises_naming(f.name, cls, **{f.name: float("nan")})


def test_values_are_normalised_and_numpy_scalars_accepted():
    case = SwimmerCase(N=np.int64(40), N_step=np.int32(40), Li=np.float64(0.4), f=1,
                       rollup=np.bool_(False), max_cycles=np.int64(5))
    assert type(case.N) is int and type(case.N_step) is int and type(case.max_cycles) is int
    assert type(case.Li) is float and type(case.f) is float and case.f == 1.0
    assert case.rollup is False
    assert case.as_dict()["N"] == 40 and case.numerics().rollup is False


# ---- cross-field checks: settings that can never converge ----------------------------------------
def test_cycle_settings_that_can_never_converge_are_rejected():
    def check(**kw):
        with pytest.raises(ParameterError) as exc:
            check_can_converge(SwimmerCase(**kw))
        assert "max_cycles = 4" in str(exc.value)
        return exc.value.name

    assert check(min_cycles=5, max_cycles=4) == "min_cycles"
    assert check(steady_cycles=5, max_cycles=4, min_cycles=1) == "steady_cycles"
    check_can_converge(SwimmerCase(min_cycles=4, steady_cycles=4, max_cycles=4))  # boundary ok
    # ... while a fixed-length run (stops at the cycle limit, converged = 0) stays constructible
    assert SwimmerCase(max_cycles=2).max_cycles == 2


def test_impossible_time_step_counts_are_rejected():
    _raises_naming("DC", SwimmerCase, DC=1e-300)          # N_step / DC time steps per cycle
    _raises_naming("k", PrescribedCase, k=1.0, U=1e4, chord=1e-4)  # f = k U / c = 1e8 Hz


# ---- sane bounds for extreme values --------------------------------------------------------------
@pytest.mark.parametrize("cls, kw, name", [
    (PrescribedCase, dict(delta=1e-300), "delta"),
    (PrescribedCase, dict(chord=1e308), "chord"),
    (PrescribedCase, dict(U=1e-300), "U"),
    (PrescribedCase, dict(U=1e300), "U"),
    (SwimmerCase, dict(N=200000), "N"),
    (SwimmerCase, dict(f=1e300), "f"),
    (SwimmerCase, dict(rho=1e-300), "rho"),
    (SwimmerCase, dict(Li=1e300), "Li"),
])
def test_extreme_values_are_out_of_range(cls, kw, name):
    _raises_naming(name, cls, **kw)


def test_bounds_keep_every_value_the_study_and_tests_use():
    # seed study (config.yaml sweeps and numerics) and the corners used by tests/benchmarks
    for Li in (0.04, 0.08, 0.4):
        for f in (0.2, 1.0, 2.0):
            for N, N_step in ((24, 24), (76, 75), (150, 150), (300, 300), (8, 8)):
                SwimmerCase(Li=Li, f=f, N=N, N_step=N_step, DC=0.2, A_star=0.7,
                            freeze_distance=15.0, delta=0.06, u0="scaling")
    PrescribedCase(k=4.0, U=0.3, rho=500.0, chord=0.07, N=400)
    panelsim.steady_solve("teardrop", 4.0, 40)     # U = rho = chord = 1 in the steady solve


# ---- defaults defined once (params.Numerics) -----------------------------------------------------
def test_case_numerics_are_derived_from_numerics():
    fields = {f.name: f for f in dataclasses.fields(_CaseNumerics)}
    assert tuple(fields) == CASE_NUMERICS
    for name in CASE_NUMERICS:
        assert fields[name].default == NUMERICS_FIELDS[name].default, name
        assert fields[name].type == NUMERICS_FIELDS[name].type, name
    # towed foils are the exact reference: direct wake and the plain path (no merging)
    own = {"wake_method": "direct", "merge_spacing": 0.0, "tree_near_cutoff": 12.0}
    for cls in (SwimmerCase, PrescribedCase):
        defaults = {f.name: f.default for f in dataclasses.fields(cls)}
        for name in CASE_NUMERICS:
            if cls is PrescribedCase and name in own:
                assert defaults[name] == own[name], name
            else:
                assert defaults[name] == NUMERICS_FIELDS[name].default, (cls, name)


def test_freeze_distance_has_one_default_of_15_chords():
    # docs/method.md §4.7: the study's value; swimmer Ubar, CoT within 2e-5 of 30 c
    assert Numerics().freeze_distance == 15.0
    assert SwimmerCase().freeze_distance == PrescribedCase().freeze_distance == 15.0
    assert SwimmerCase().numerics().freeze_distance == 15.0


def test_defaults_are_the_study_numerics():
    """Issue 20 §7: SwimmerCase(), a school's swimmer, `panelsim run` and the workflow schema
    default to the numerics the study runs with (config.yaml), from one table
    (params.STUDY_NUMERICS); the plain path stays available by explicit options."""
    from pathlib import Path

    import yaml

    from panelsim.cli import build_parser
    from panelsim.study.config import load_schema
    from panelsim.params import PLAIN_NUMERICS, STUDY_NUMERICS
    from panelsim.school.config import school_from_dict

    study = yaml.safe_load((Path(__file__).resolve().parents[2] / "config.yaml").read_text()
                           )["numerics"]
    assert {k: study[k] for k in STUDY_NUMERICS} == STUDY_NUMERICS
    parser = build_parser()
    run_args = ["run", "--Li", "0.08", "--A-star", "0.5", "--DC", "0.5", "--f", "1", "-o", "x.nc"]
    run = parser.parse_args(run_args)
    member = school_from_dict([{"kind": "swimmer"}]).bodies[0].case
    schema = load_schema()["$defs"]["numerics"]["properties"]
    for name, value in study.items():
        assert getattr(SwimmerCase(), name) == value, name
        assert getattr(member, name) == value, name
        assert getattr(run, name) == value, name
        assert schema[name]["default"] == value, name
    plain = parser.parse_args(run_args + ["--u0", "0.1", "--acceleration", "none",
                                          "--merge-spacing", "0", "--near-cutoff", "12"])
    assert {k: getattr(plain, k) for k in PLAIN_NUMERICS} == PLAIN_NUMERICS
    # towed foils keep the plain numerics (the exact reference: direct wake, no merging)
    pres = PrescribedCase()
    assert (pres.merge_spacing, pres.tree_near_cutoff, pres.wake_method) == (0.0, 12.0, "direct")


def test_cli_numerics_flags_come_from_the_dataclasses():
    from panelsim.cli import build_parser

    parser = build_parser()
    run = parser.parse_args(["run", "--Li", "0.08", "--A-star", "0.5", "--DC", "0.5", "--f", "1",
                             "-o", "x.nc"])
    pres = parser.parse_args(["prescribed", "--A-star", "0.5", "--k", "1", "-o", "x.nc"])
    for args, cls in ((run, SwimmerCase), (pres, PrescribedCase)):
        defaults = {f.name: f.default for f in dataclasses.fields(cls)}
        for name in (*CASE_NUMERICS, "thickness", "chord", "rho"):
            assert getattr(args, name) == defaults[name], (cls, name)
    swimmer_defaults = {f.name: f.default for f in dataclasses.fields(SwimmerCase)}
    for name in ("max_cycles", "min_cycles", "steady_cycles", "tolerance", "m_star", "S_wp", "u0"):
        assert getattr(run, name) == swimmer_defaults[name], name
    assert pres.n_cycles == PrescribedCase().n_cycles and pres.U == PrescribedCase().U
    help_text = parser._subparsers._group_actions[0].choices["run"].format_help()
    for name in CASE_NUMERICS:
        assert NUMERICS_FIELDS[name].metadata["flag"] in help_text, name


@pytest.mark.parametrize("kw, name", [
    (dict(tree_theta=1.5), "tree_theta"), (dict(tree_theta=0.0), "tree_theta"),
    (dict(tree_order=1), "tree_order"), (dict(tree_order=41), "tree_order"),
    (dict(tree_order=2.5), "tree_order"),
    (dict(tree_near_cutoff=-1.0), "tree_near_cutoff"),
    (dict(tree_near_cutoff=math.inf), "tree_near_cutoff"),
    (dict(tree_body_cutoff=float("nan")), "tree_body_cutoff"),
    (dict(tree_body_cutoff="30"), "tree_body_cutoff"),
])
def test_tree_settings_validated_in_one_place(kw, name):
    _raises_naming(name, Numerics, **kw)
    (key,) = kw
    assert key in RANGES        # ... against the one table


def test_ranges_table_is_consistent_with_the_field_types():
    for cls in CASES:
        for f in dataclasses.fields(cls):
            if f.type in ("int", "float"):
                assert f.name in RANGES and ((f.type == "int") == (f.name in INTEGERS)), f.name
            elif f.type == "str":
                assert f.name in CHOICES
            check_value(f.name, f.default, str(f.type))   # every default is allowed


# ---- wrong argument types to simulate ---------------------------------------------------------
@pytest.mark.parametrize("func, arg, expected", [
    (panelsim.simulate, None, "SwimmerCase"),
    (panelsim.simulate, PrescribedCase(), "SwimmerCase"),
    (panelsim.simulate, {"Li": 0.08}, "SwimmerCase"),
    (panelsim.simulate_prescribed, None, "PrescribedCase"),
    (panelsim.simulate_prescribed, SwimmerCase(), "PrescribedCase"),
])
def test_simulate_rejects_wrong_argument_type(func, arg, expected):
    with pytest.raises(TypeError, match=expected):
        func(arg)


def test_check_range_is_strict_about_types():
    for bad in ("0.4", True, None, float("inf"), math.nan, [0.4]):
        with pytest.raises(ParameterError):
            check_range("Li", bad)
    assert check_range("Li", np.float32(0.5)) == pytest.approx(0.5)
