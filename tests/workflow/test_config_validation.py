"""A bad workflow config stops Snakemake before any job, naming the key and the allowed values."""
import pytest
import yaml

from workflow_helpers import snakemake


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
