"""Hardening of the workflow with the fast synthetic simulator: case-file identity before gather,
truncated case files, units on every netCDF output, --config overrides of numerics, cross-field
config checks, and the report's tables."""
import csv
import shutil

import numpy as np
import pytest
import xarray as xr

from workflow_helpers import fake_env, job_counts, snakemake, write_preset_config

pytestmark = pytest.mark.workflow

SWEEP = {"cont": {"Li": [0.08, 0.4], "A_star": [0.5, 0.7], "f": [0.6, 1.0], "DC": [1.0]},
         "inter": {"Li": [0.08], "A_star": [0.5, 0.7], "f": [1.0], "DC": [0.5, 0.7]}}
NUM = {"N": 20, "N_step": 20, "max_cycles": 3, "tolerance": 0.01}
DONOR = "Li0.400_f1.00_DC1.00_A0.70_N20_S20"       # a finished case (Li 0.4, DC 1, A* 0.7) ...
VICTIM = "Li0.080_f1.00_DC0.70_A0.50_N20_S20"      # ... copied over another (Li 0.08, DC 0.7, A* 0.5)


def _missing_units(path):
    """Variables/coordinates of a netCDF file without units or long_name (strings need no
    units: CF-1.8 defines units for quantities only)."""
    out = []
    with xr.open_dataset(path) as ds:
        for name, var in ds.variables.items():
            need = ["long_name"] + ([] if var.dtype.kind in "OSU" else ["units"])
            out += [f"{path.name}:{name}.{a}" for a in need if a not in var.attrs]
    return out


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    wd = tmp_path_factory.mktemp("hardening")
    cfg = write_preset_config(wd / "tiny.yaml", "tiny", SWEEP, NUM)
    r = snakemake(wd, "-j2", "--configfile", cfg, env=fake_env())
    assert r.returncode == 0, r.stderr[-4000:]
    return wd, cfg


def test_every_netcdf_output_has_units_and_long_name(run):
    wd, _ = run
    files = sorted((wd / "res").rglob("*.nc"))
    assert {"sweep.nc", "scaling.nc", "normalised.nc"} <= {p.name for p in files}
    assert sum(p.parent.name == "cases" for p in files) == 12
    missing = [m for p in files for m in _missing_units(p)]
    assert not missing, missing
    with xr.open_dataset(wd / "res" / "sweep.nc") as sw:   # inputs as coordinates, with units
        for name, units in (("Li", "1"), ("f", "Hz"), ("chord", "m"), ("rho", "kg m-3"),
                            ("N", "1"), ("wall_time", "s")):
            assert sw[name].attrs["units"] == units, name
        assert sw.attrs["Conventions"] == "CF-1.8"


def test_report_tables(run):
    wd, _ = run
    rep = wd / "res" / "report"
    stats = dict(csv.reader(open(rep / "run_statistics.csv")))
    assert stats["cases"] == "12" and stats["converged"] == "12" and stats["failed"] == "0"
    # the fake simulator runs 2 cycles per case; a cycle is N_step / DC steps
    assert stats["cycles (total)"] == "24"
    assert stats["time steps (total, cycles x N_step / DC)"] == str(2 * (8 * 20 + 2 * 40 + 2 * 29))
    assert stats["simulate jobs timed (benchmarks/)"] == "12"
    table = {row[0]: row for row in csv.reader(open(rep / "scaling_table.csv"))}
    from fake_simulator import FAKE
    for c, v in FAKE.items():        # the synthetic data follow the laws exactly
        assert float(table[c][1]) == pytest.approx(v, rel=1e-3), c
    assert table["c1"][3] == "0.536"                     # the seed's printed value beside it
    assert "<table>" in (rep / "scaling_table.html").read_text()


def test_report_builds(run):
    wd, cfg = run
    r = snakemake(wd, "--configfile", cfg, "--report", "report.html", env=fake_env())
    assert r.returncode == 0, r.stderr[-3000:]
    page = (wd / "report.html").read_text()
    assert "scaling_table.html" in page and "run_statistics.html" in page


def test_copied_case_file_is_rejected_and_resimulated(run):
    wd, cfg = run
    cases, sweep = wd / "res" / "cases", wd / "res" / "sweep.nc"
    before = sweep.read_bytes()
    shutil.copy(cases / f"{DONOR}.nc", cases / f"{VICTIM}.nc")
    r = snakemake(wd, "-j2", "--configfile", cfg, env=fake_env())
    assert r.returncode != 0
    log = (wd / "res" / "logs" / "check_cases.log").read_text()
    errors = [line for line in log.splitlines() if " ERROR " in line and VICTIM in line]
    assert len(errors) == 1 and "does not match" in errors[0] and "Li=0.4" in errors[0], log
    assert "Traceback" not in r.stderr and "Traceback" not in log
    assert sweep.read_bytes() == before         # sweep.nc untouched: garbage never reaches it
    assert not (cases / f"{VICTIM}.nc").exists()
    # the same command again re-simulates that case, and only that case
    r = snakemake(wd, "-n", "--configfile", cfg, env=fake_env())
    assert job_counts(r.stdout)["simulate"] == 1 and f"{VICTIM}.nc" in r.stdout
    r = snakemake(wd, "-j2", "--configfile", cfg, env=fake_env())
    assert r.returncode == 0, r.stderr[-3000:]
    with xr.open_dataset(sweep) as sw:
        row = sw.sel(case=VICTIM)
        assert float(row["Li"]) == 0.08 and float(row["DC"]) == 0.7 and float(row["A_star"]) == 0.5
        # the fake's U_mean depends on Li, DC, A*: the row holds this case's own result
        assert float(row["U_mean"]) != float(sw["U_mean"].sel(case=DONOR))


def test_truncated_case_file_is_rejected_and_resimulated(run):
    wd, cfg = run
    cases, sweep = wd / "res" / "cases", wd / "res" / "sweep.nc"
    target = cases / f"{VICTIM}.nc"
    target.write_bytes(target.read_bytes()[:300])
    r = snakemake(wd, "-j2", "--configfile", cfg, env=fake_env())
    assert r.returncode != 0
    log = (wd / "res" / "logs" / "check_cases.log").read_text()
    errors = [line for line in log.splitlines() if " ERROR " in line and VICTIM in line]
    assert len(errors) == 1 and "unreadable" in errors[0], log
    assert "Traceback" not in r.stderr and "Traceback" not in log
    assert sweep.exists()                       # not deleted before a new one is ready
    r = snakemake(wd, "-j2", "--configfile", cfg, env=fake_env())
    assert r.returncode == 0, r.stderr[-3000:]
    with xr.open_dataset(sweep) as sw:
        assert np.isfinite(float(sw["U_mean"].sel(case=VICTIM)))
    # both bad files kept for a look, and named in the rejections log
    assert len(list((cases / "rejected").glob("*.rejected.nc"))) == 2
    assert len((cases / "rejected" / "rejections.log").read_text().splitlines()) == 2


def test_rejected_case_is_remade_by_a_targeted_run(run):
    """Issue 20 §1.3: another gait's file without a case_hash (a heave case's case_json over a
    pitching case) is rejected (keys compared both ways), and the next run of the *targeted*
    command `snakemake -j2 res/sweep.nc` re-makes the case -- not "Nothing to be done"."""
    import json
    wd, cfg = run
    cases, sweep = wd / "res" / "cases", wd / "res" / "sweep.nc"
    target = cases / f"{VICTIM}.nc"
    with xr.open_dataset(target) as ds:
        forged = ds.load()
    forged.attrs["case_json"] = json.dumps({**json.loads(forged.attrs["case_json"]),
                                            "heave": 0.05})
    del forged.attrs["case_hash"]
    forged["U_mean"] = forged["U_mean"] * 0 + 123.0
    forged.to_netcdf(target)
    r = snakemake(wd, "-j2", "res/sweep.nc", "--configfile", cfg, env=fake_env())
    assert r.returncode != 0
    log = (wd / "res" / "logs" / "check_cases.log").read_text()
    errors = [line for line in log.splitlines() if " ERROR " in line and VICTIM in line]
    assert len(errors) == 1 and "heave=0.05 (expected none)" in errors[0], log + r.stderr[-3000:]
    assert "whatever its target" in log
    r = snakemake(wd, "-n", "res/sweep.nc", "--configfile", cfg, env=fake_env())
    assert job_counts(r.stdout) == {"simulate": 1, "check_cases": 1, "gather": 1}, r.stdout
    r = snakemake(wd, "-j2", "res/sweep.nc", "--configfile", cfg, env=fake_env())
    assert r.returncode == 0, r.stderr[-3000:]
    with xr.open_dataset(sweep) as sw:
        assert float(sw["U_mean"].sel(case=VICTIM)) != 123.0
        assert "heave" not in sw.coords
    r = snakemake(wd, "-n", "res/sweep.nc", "--configfile", cfg, env=fake_env())
    assert "Nothing to be done" in r.stdout + r.stderr


def test_numerics_override_on_the_command_line(workdir):
    r = snakemake(workdir, "-n", "--config", "preset=quick", "numerics={N: 40, N_step: 40}",
                  timeout=300)
    assert r.returncode == 0, r.stderr[-3000:]
    assert "_N40_S40.nc" in r.stdout and "is not of type" not in r.stdout + r.stderr


@pytest.mark.parametrize("override, key", [
    ("numerics={min_cycles: 500}", "numerics.min_cycles"),
    ("numerics={steady_cycles: 8, max_cycles: 5, min_cycles: 2}", "numerics.steady_cycles"),
])
def test_cycle_settings_that_cannot_converge_stop_before_any_job(workdir, override, key):
    r = snakemake(workdir, "-n", "--config", override, timeout=300)
    out = r.stdout + r.stderr
    assert r.returncode != 0
    lines = [line for line in out.splitlines() if key in line]
    assert len(lines) == 1 and "max_cycles" in lines[0], out[-2000:]
    assert "Traceback" not in out and "Building DAG" not in out
