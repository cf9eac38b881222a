"""A bad workflow config stops Snakemake before any job, naming the key and the allowed values."""
import pytest
import yaml

from workflow_helpers import REPO, snakemake


@pytest.mark.parametrize("config, key, allowed", [
    ({"bogus": 1}, "bogus", "allowed keys: preset, results_dir, numerics, sweeps, presets"),
    ({"sweeps": {"intermittent": {"DC": [1.3]}}}, "sweeps.intermittent.DC[0]", "(0, 1]"),
    ({"sweeps": {"continuous": {"f": []}}}, "sweeps.continuous.f", "a non-empty list"),
], ids=["unknown-key", "DC=1.3", "empty-list"])
def test_bad_config_fails_fast(workdir, config, key, allowed):
    cfg = workdir / "bad.yaml"
    cfg.write_text(yaml.safe_dump(config))
    r = snakemake(workdir, "-j1", "--configfile", cfg, timeout=120)
    out = r.stdout + r.stderr
    assert r.returncode != 0
    assert key in out and allowed in out, out[-2000:]
    assert "Building DAG" not in out and "rule simulate" not in out
    assert not (workdir / "results").exists()


def test_unknown_preset_fails_fast(workdir):
    r = snakemake(workdir, "-n", "--config", "preset=huge", timeout=120)
    assert r.returncode != 0
    assert "preset" in r.stderr + r.stdout and "quick" in r.stderr + r.stdout


def _error_lines(out):
    return [line for line in out.splitlines() if "config key" in line]


@pytest.mark.parametrize("change, key", [
    ({"results_dir": None}, "config key results_dir: missing"),
    ({"results_dir": "results"}, "config key results_dir: value 'results' not allowed"),
    ({"generic_figures": {"cot_vs_speed": {"line": "colour"}}},
     "config key generic_figures.cot_vs_speed.line: value 'colour' not allowed"),
], ids=["no-results_dir", "seed-folder", "line-colour"])
def test_generic_study_errors_stop_the_dry_run(workdir, change, key):
    """Issue 20 §1.3: a generic study names its own folder (not the seed's `results`), and its
    figure options are checked at -n, not by a KeyError in the figure job after the cases."""
    study = yaml.safe_load((REPO / "studies" / "heave_pitch.yaml").read_text())
    for k, v in change.items():
        if v is None:
            study.pop(k)
        else:
            study[k] = v
    cfg = workdir / "study.yaml"
    cfg.write_text(yaml.safe_dump(study))
    r = snakemake(workdir, "-n", "--configfile", cfg, timeout=120)
    out = r.stdout + r.stderr
    assert r.returncode != 0
    lines = _error_lines(out)
    assert len(lines) == 1 and key in lines[0], out[-2000:]
    assert "Building DAG" not in out and "Traceback" not in out and "KeyError" not in out


@pytest.mark.parametrize("override, key", [
    (None, "config key school: value None not allowed"),
    ("school={N: 41}", "config key school.N: value 41 not allowed"),
    ("school={tandem: 5}", "config key school.tandem: value 5 not allowed"),
], ids=["null", "N", "tandem"])
def test_school_study_errors_are_one_line(workdir, override, key):
    """Issue 20 §1.3: one line naming the key, its value and what is allowed (not a jsonschema
    dump of 11-164 lines, nor a TypeError for `school: null` in the study's file)."""
    if override is None:
        (workdir / "null.yaml").write_text("school: null\n")
        args = ["--configfile", workdir / "null.yaml"]
    else:
        args = ["--configfile", REPO / "studies" / "school.yaml", "--config", override]
    r = snakemake(workdir, "-n", *args, timeout=120)
    out = r.stdout + r.stderr
    assert r.returncode != 0
    lines = _error_lines(out)
    assert len(lines) == 1 and key in lines[0] and "allowed" in lines[0], out[-3000:]
    assert "Traceback" not in out and "TypeError" not in out and "Failed validating" not in out


def test_school_study_takes_numbers_from_the_command_line(workdir):
    """`--config school='{N: 40}'` arrives as the string '40': read as a number, as numerics are."""
    r = snakemake(workdir, "-n", "--configfile", REPO / "studies" / "school.yaml", "--config",
                  "school={preset: quick, N: 24, N_step: 24}", timeout=120)
    assert r.returncode == 0, (r.stdout + r.stderr)[-2000:]
