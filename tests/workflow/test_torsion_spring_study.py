"""The torsion-spring example study through the main Snakefile (studies/torsion_spring.yaml;
issue 22 example 1): the dry run lists one job per K*, a tiny version (2 K*, N = N_step = 24,
2 cycles) runs end to end and writes the gathered netCDF (every variable with units and a long
name, panelsim beside the typical section) and the figure, and a bad config stops before any job
with one line naming the key."""
import numpy as np
import pytest
import xarray as xr
import yaml

from workflow_helpers import REPO, job_counts, snakemake

pytestmark = pytest.mark.workflow

STUDY = REPO / "studies" / "torsion_spring.yaml"
TINY = ("torsion_spring={K_star: [2, 8], N: 24, N_step: 24, n_cycles: 2, results_dir: res, "
        "figures_dir: res/figures}")


def test_dry_run_lists_one_job_per_stiffness(workdir):
    r = snakemake(workdir, "-n", "--configfile", STUDY)
    out = r.stdout + r.stderr
    assert r.returncode == 0, out[-3000:]
    n = len(yaml.safe_load(STUDY.read_text())["torsion_spring"]["K_star"])
    counts = job_counts(out)
    assert counts == {"torsion_spring_case": n, "torsion_spring_gather": 1,
                      "torsion_spring_figure": 1, "torsion_spring": 1}, counts
    # its own folders, none of the seed study's rules
    assert "results/torsion_spring/cases/K0.5.nc" in out
    assert "simulate" not in counts and "gather" not in counts


def test_tiny_study_runs_end_to_end(workdir):
    r = snakemake(workdir, "-j2", "--configfile", STUDY, "--config", TINY, timeout=300)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    res = workdir / "res"
    assert (res / "figures" / "torsion_spring.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    for name in ("cases/K2", "cases/K8", "torsion_spring_gather", "torsion_spring_figure"):
        assert (res / "benchmarks" / f"{name}.tsv").exists(), name
    with xr.open_dataset(res / "torsion_spring.nc") as ds:
        for name in ds.variables:
            assert ds[name].attrs.get("units") and ds[name].attrs.get("long_name"), name
        assert list(ds.K_star.values) == [2.0, 8.0]
        for name in ("C_T", "C_P", "eta", "theta_amplitude_ratio", "thrust_coefficient_U",
                     "power_coefficient_U"):
            sim, theory = ds[name].values, ds[f"{name}_theory"].values
            assert np.all(np.isfinite(sim)) and np.all(np.isfinite(theory)), name
            # 2 cycles at N = 24: the trends only; a sign or a factor 2 would be a wiring error
            assert np.all((sim > 0.4 * theory) & (sim < 2.5 * theory)), (name, sim, theory)
        assert np.all((ds.eta.values > 0) & (ds.eta.values < 1))
        # the softer spring pitches less, the stiffer one nearer resonance (K* ~ 8) more
        assert ds.theta_amplitude_ratio.values[1] > ds.theta_amplitude_ratio.values[0]
        assert np.all(ds.coupling_iterations_mean.values <= 5.0)
        assert float(ds.eta_peak_K_star) in (2.0, 8.0)


@pytest.mark.parametrize("override, key", [
    ("torsion_spring={N: 25}", "N"),
    ("torsion_spring={K_star: [1, -2]}", "K_star"),
    ("torsion_spring={K_star: [1, 1.0]}", "K_star"),
    ("torsion_spring={unknown_key: 1}", "unknown_key"),
    ("torsion_spring={results_dir: results}", "results_dir"),
])
def test_bad_config_stops_before_any_job(workdir, override, key):
    r = snakemake(workdir, "-n", "--configfile", STUDY, "--config", override)
    out = r.stdout + r.stderr
    assert r.returncode != 0
    assert key in out and "torsion_spring" in out, out[-2000:]
    assert "torsion_spring_case" not in job_counts(out)
