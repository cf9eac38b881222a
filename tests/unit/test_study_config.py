"""Study configs (issue 20 §2): a generic study names its own folder, every option is checked
before any job, and the school study's errors are one line naming the key, its value and what
is allowed."""
import copy
from pathlib import Path

import pytest
import yaml

from panelsim.study.case_table import SWEEP_KEYS
from panelsim.study.config import (GENERIC_X, ConfigError, effective_config, load_schema,
                             school_study_config, seed_results_dirs)

REPO = Path(__file__).resolve().parents[2]
SEED = yaml.safe_load((REPO / "config.yaml").read_text())
GENERIC = yaml.safe_load((REPO / "studies" / "heave_pitch.yaml").read_text())
SCHOOL = yaml.safe_load((REPO / "studies" / "school.yaml").read_text())
SCHOOL_SCHEMA = yaml.safe_load((REPO / "panelsim" / "data" / "school.schema.yaml").read_text())


def _generic(**changes):
    cfg = copy.deepcopy(GENERIC)
    for key, value in changes.items():
        if value is None:
            cfg.pop(key)
        else:
            cfg[key] = value
    return cfg


def _one_line_error(fn, *args, **kw) -> str:
    with pytest.raises(ConfigError) as exc:
        fn(*args, **kw)
    msg = str(exc.value)
    assert "\n" not in msg and len(msg) < 400, msg
    return msg


def test_seed_folders_are_the_seed_configs():
    assert set(seed_results_dirs(SEED)) == {"results", "results/quick", "figures",
                                            "results/quick/figures"}


def test_generic_study_names_its_own_results_dir():
    seed = seed_results_dirs(SEED)
    assert effective_config(_generic(), seed_dirs=seed)["results_dir"] == "results/heave_pitch"
    msg = _one_line_error(effective_config, _generic(results_dir=None), seed_dirs=seed)
    assert msg.startswith("config key results_dir: missing") and "results/quick" in msg
    for bad in ("results", "results/", "./results", "results/quick", "figures"):
        msg = _one_line_error(effective_config, _generic(results_dir=bad), seed_dirs=seed)
        assert f"config key results_dir: value {bad!r} not allowed" in msg, msg
    figs = {**GENERIC["generic_figures"], "output_dir": "figures"}
    msg = _one_line_error(effective_config, _generic(generic_figures=figs), seed_dirs=seed)
    assert "generic_figures.output_dir: value 'figures'" in msg
    # the seed study itself keeps its folder
    assert effective_config(copy.deepcopy(SEED), seed_dirs=seed)["results_dir"] == "results"


@pytest.mark.parametrize("key, value", [("line", "colour"), ("marker", "h0"),
                                        ("linestyle", "U_mean"), ("x", "speed")])
def test_generic_figure_options_are_checked_before_any_job(key, value):
    figs = copy.deepcopy(GENERIC["generic_figures"])
    figs["cot_vs_speed"][key] = value
    msg = _one_line_error(effective_config, _generic(generic_figures=figs))
    assert f"config key generic_figures.cot_vs_speed.{key}: value {value!r} not allowed" in msg
    assert "'DC'" in msg or "'CoT'" in msg


def test_generic_figure_choices_are_the_sweep_keys_and_results():
    defs = load_schema()["$defs"]
    assert defs["generic_input"]["enum"] == list(SWEEP_KEYS)
    x = defs["generic_figures"]["properties"]["cot_vs_speed"]["properties"]["x"]
    assert x["enum"] == list(GENERIC_X)


def test_figure_blocks_of_the_other_study_are_refused():
    msg = _one_line_error(effective_config, _generic(figures={"dpi": 100}))
    assert msg.startswith("config key figures: not allowed with study: generic")
    seed = copy.deepcopy(SEED)
    seed["generic_figures"] = {"dpi": 100}
    msg = _one_line_error(effective_config, seed)
    assert msg.startswith("config key generic_figures: not allowed with study: seed")


def _school(**changes):
    cfg = copy.deepcopy(SCHOOL)
    cfg["school"].update(changes)
    return cfg


@pytest.mark.parametrize("cfg, expected", [
    ({"school": None}, "config key school: value None not allowed; allowed: a mapping"),
    ({"school": [1, 2]}, "config key school: value [1, 2] not allowed"),
    (_school(N=41), "config key school.N: value 41 not allowed; allowed: integers in [8, 4000]"),
    (_school(DC="abc"), "config key school.DC: value 'abc' not allowed; allowed: a non-empty list"),
    (_school(tandem=5), "config key school.tandem: value 5 not allowed"),
    (_school(phase_lags_deg=[0, 400]), "config key school.phase_lags_deg[1]: value 400"),
    (_school(colour=1), "config key school: unknown key(s) 'colour'"),
    (_school(results_dir="results"), "config key school.results_dir: value 'results' not allowed"),
], ids=["null", "list", "N", "DC", "tandem", "lag", "unknown", "seed-folder"])
def test_school_study_errors_are_one_line(cfg, expected):
    msg = _one_line_error(school_study_config, cfg, SCHOOL_SCHEMA, seed_results_dirs(SEED))
    assert expected in msg, msg


def test_school_study_config_applies_its_quick_preset():
    s = school_study_config(_school(preset="quick"), SCHOOL_SCHEMA, seed_results_dirs(SEED))
    assert s["N"] == 40 and s["results_dir"] == "results/school_quick" and "quick" not in s
    assert s["thrust_map"]["gaps"] == [1.6, 2.8] and s["tandem"]["A_star"] == 0.5


def test_torsion_spring_study_config_and_case():
    """The torsion-spring study's block: defaults filled, K* in SI (K = K* rho U^2 c^2), the
    spring's base unpitched; a bad value stops with one line naming the key."""
    from importlib import resources

    import yaml

    from panelsim.study.config import (ConfigError, torsion_spring_case,
                                       torsion_spring_study_config)

    schema = yaml.safe_load(resources.files("panelsim").joinpath(
        "data", "torsion_spring.schema.yaml").read_text())
    raw = {"study": "torsion_spring",
           "torsion_spring": {"k": "1", "heave": 0.1, "K_star": [2, "8"], "N": 24, "N_step": 24,
                              "n_cycles": 1}}
    s = torsion_spring_study_config(raw, schema, seed_dirs=["results", "figures"])
    assert s["results_dir"] == "results/torsion_spring" and s["thickness"] == 0.02
    case = torsion_spring_case(s, 8.0)
    assert case.torsion_stiffness == pytest.approx(8.0 * 1000.0 * 0.1 ** 2 * 0.07 ** 2)
    assert case.pitch_deg == 0.0 and case.heave == 0.1 and case.pitch_inertia == 0.0
    for bad, key in (({"K_star": [0]}, "K_star"), ({"section": "nacaXX"}, "section"),
                     ({"results_dir": "results"}, "results_dir"), ({"N": 25}, "N")):
        block = {**raw["torsion_spring"], **bad}
        with pytest.raises(ConfigError, match=key) as err:
            torsion_spring_study_config({**raw, "torsion_spring": block}, schema,
                                        seed_dirs=["results", "figures"])
        assert "\n" not in str(err.value)
