"""The seed's figures through the workflow: the quick preset makes every figure (PNG + PDF) from
its netCDF results, at low resolution, as CI runs it; the full study plans them without extra
sweep cases; presets without a figures section make none."""
import json
import re

import pytest

from workflow_helpers import job_counts, snakemake, write_preset_config

pytestmark = pytest.mark.workflow

LABELS = ["velocity", "performance", "generic_flow_field", "DC_similarity", "average_jet",
          "Ct_Cp_unscaled", "thrust_over_cycle", "Ct_and_Cp", "Scaling_vs_simulation",
          "mechanism", "DiscInd"]


@pytest.fixture(scope="module")
def quick_figures(tmp_path_factory):
    """`snakemake -j2 --config preset=quick` in a scratch folder (the real solver): the quick
    preset's default target makes every figure and the report's tables."""
    wd = tmp_path_factory.mktemp("quick_figures")
    r = snakemake(wd, "-j2", "--config", "preset=quick", timeout=1800)
    assert r.returncode == 0, r.stderr[-4000:]
    return wd, r


def test_quick_preset_makes_every_figure(quick_figures):
    import matplotlib.image as mpimg
    wd, _ = quick_figures
    figdir = wd / "results" / "quick" / "figures"
    for label in LABELS:
        png, pdf = figdir / f"{label}.png", figdir / f"{label}.pdf"
        assert png.exists() and pdf.exists(), label
        assert png.stat().st_size > 20_000 and pdf.stat().st_size > 10_000, label
        assert pdf.read_bytes()[:5] == b"%PDF-"
        img = mpimg.imread(png)
        assert img.shape[0] > 300 and img.shape[1] > 500, (label, img.shape)
        assert img[..., :3].std() > 0.02, label          # not a blank canvas
    # the quick preset never writes the full study's figures folder
    assert not (wd / "figures").exists()


def test_quick_report(quick_figures):
    """`snakemake --report report.html` after the quick run: one self-contained page with every
    figure (captioned from figures/README.md), the scaling-law table and the run statistics."""
    wd, _ = quick_figures
    r = snakemake(wd, "--report", "report.html", "--config", "preset=quick", timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    page = (wd / "report.html").read_text()
    assert len(page) > 500_000                      # the figures are embedded, not linked
    for label in LABELS:
        assert f"{label}.png" in page, label
    assert "scaling_table.html" in page and "run_statistics.html" in page
    # a caption sentence of figures/README.md made it into the page
    assert "four vortices per burst" in page


def test_quick_figures_inputs_are_netcdf_and_stable(quick_figures):
    wd, _ = quick_figures
    res = wd / "results" / "quick"
    flows = sorted(p.name for p in (res / "flow").glob("*.nc"))
    # DC = 0.2, 0.4, 0.6, 0.8 at f = 1 and the continuous counterpart at the matched frequency
    assert len(flows) == 5, flows
    match = json.loads((res / "flow" / "matched_continuous.json").read_text())
    assert 0.3 < match["f"] < 1.0 and match["U_target"] > 0
    assert any(f"_f{match['f']:.2f}_DC1.00_" in n for n in flows)
    import xarray as xr
    with xr.open_dataset(res / "flow" / flows[0]) as ds:
        assert ds.sizes["snapshot"] >= 20 and "snapshot_fraction" in ds
    # a second run has nothing to do: the checkpoint and the figures are up to date
    r = snakemake(wd, "figures", "-n", "--config", "preset=quick", timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    assert "Nothing to be done" in r.stdout + r.stderr


def test_full_study_plans_figures_without_extra_sweep_cases(workdir):
    r = snakemake(workdir, "-n", timeout=300)
    assert r.returncode == 0, r.stderr[-3000:]
    out = r.stdout + r.stderr
    counts = job_counts(out)
    assert counts["simulate"] == 199                        # the sweep, nothing added
    assert counts["flow_run"] == 4 and counts["match_frequency"] == 1
    assert counts["figure_run"] == 2                        # fig. velocity starts at 0.1 m/s
    for rule in ("fig_velocity", "fig_thrust_over_cycle", "fig_DiscInd", "fig_sweep",
                 "fig_flow_fields", "fig_average_jet"):
        assert counts[rule] == 1, rule
    outs = set(re.findall(r"figures/\w+\.(?:png|pdf)", out))
    assert {f"figures/{label}.{ext}" for label in LABELS for ext in ("png", "pdf")} <= outs
    # the discretisation figure uses the sweep's own discretisation cases
    assert "figure_runs/base/" not in out


def test_preset_without_figures_section_builds_none(workdir):
    cfg = write_preset_config(workdir / "tiny.yaml", "tiny",
                              {"b": {"Li": [0.08], "A_star": [0.5], "f": [1.0], "DC": [1.0]}},
                              {"N": 20, "N_step": 20})
    r = snakemake(workdir, "-n", "--configfile", cfg, timeout=300)
    assert r.returncode == 0, r.stderr[-3000:]
    assert not any(k.startswith("fig") or k in ("flow_run", "figure_run")
                   for k in job_counts(r.stdout))


def test_quick_figures_section_defaults_to_the_seed_selections():
    """The quick preset lists only what it changes; the rest (schema defaults) must be the full
    study's selections, so that both make the same figures at different resolutions."""
    import yaml

    from panelsim.study.config import effective_config
    from workflow_helpers import REPO
    cfg = yaml.safe_load((REPO / "config.yaml").read_text())
    full = effective_config(dict(cfg))["figures"]
    quick = effective_config({**cfg, "preset": "quick"})["figures"]
    for key in ("velocity", "thrust_over_cycle", "performance", "mechanism"):
        assert quick[key] == full[key], key
    changed = {k for k in full["flow"] if quick["flow"][k] != full["flow"][k]}
    assert changed <= {"n_mean_snapshots", "grid_spacing"}
    assert full["output_dir"] == "figures" and quick["output_dir"].startswith("results/quick")
