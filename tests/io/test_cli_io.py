"""CLI behaviour and the netCDF format: exit codes, no partial files, units and long names."""
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

from panelsim.cli import main

#: the plain path's flags (the CLI's defaults are the study's numerics since issue 20 §7)
PLAIN = ["--u0", "0.1", "--acceleration", "none", "--merge-spacing", "0", "--near-cutoff", "12"]


def _run(args):
    return subprocess.run([sys.executable, "-m", "panelsim", *args], capture_output=True, text=True)


@pytest.mark.parametrize("args,param", [
    (["prescribed", "--A-star", "0.5", "--k", "1", "--N", "7"], "N"),
    (["prescribed", "--A-star", "0.5", "--k", "1", "--N", "6"], "N"),
    (["prescribed", "--A-star", "2.5", "--k", "1"], "A_star"),
    (["prescribed", "--A-star", "0.5", "--k", "0"], "k"),
    (["prescribed", "--A-star", "0.5", "--k", "1", "--DC", "1.3"], "DC"),
    (["steady", "--airfoil", "naca12"], "airfoil"),   # malformed NACA code (naca0012 is valid)
    (["run", "--Li", "0.08", "--A-star", "0.5", "--DC", "0", "--f", "1"], "DC"),
    (["run", "--Li", "-1", "--A-star", "0.5", "--DC", "0.5", "--f", "1"], "Li"),
    (["run", "--Li", "0.08", "--A-star", "0.5", "--DC", "0.5", "--f", "1", "--u0", "fast"], "u0"),
])
def test_bad_input_exits_2_with_one_line_and_no_file(tmp_path, args, param):
    out = tmp_path / "x.nc"
    r = _run([*args, "-o", str(out)])
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and f"{param}=" in lines[0] and "allowed" in lines[0]
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_prescribed_cli_writes_annotated_file(tmp_path):
    out = tmp_path / "p.nc"
    assert main(["prescribed", "--A-star", "0.5", "--k", "1", "--N", "20", "--N-step", "20",
                 "--cycles", "1", "--thickness", "0.12", "--no-rollup", "-o", str(out)]) == 0
    ds = xr.open_dataset(out)
    for name in ("time", "theta", "thrust", "lift", "power", "C_T", "C_P", "eta"):
        assert name in ds.variables
        assert ds[name].attrs["units"] and ds[name].attrs["long_name"]
    assert ds.thrust.attrs["units"] == "N m-1" and ds.power.attrs["units"] == "W m-1"
    assert ds.attrs["input_thickness"] == 0.12 and ds.attrs["input_rollup"] == 0
    assert ds.attrs["input_A_star"] == 0.5 and ds.attrs["input_N"] == 20
    assert np.isfinite(ds.C_T.item())
    assert [p.name for p in tmp_path.iterdir()] == ["p.nc"]  # no temporary left behind


def test_steady_cli(tmp_path):
    out = tmp_path / "s.nc"
    assert main(["steady", "--airfoil", "teardrop", "--alpha-deg", "4", "--N", "40",
                 "-o", str(out)]) == 0
    ds = xr.open_dataset(out)
    assert {"x", "z", "Cp", "C_l"} <= set(ds.variables)
    assert 0.4 < ds.C_l.item() < 0.6   # ~2 pi sin(4 deg) (1 + 0.77 t/c) for a 10 % section


# ---- argparse type errors name the allowed range -------------------------------------------------
@pytest.mark.parametrize("extra, flag, param", [
    (["--N", "nan"], "--N", "N"),
    (["--N", "24.5"], "--N", "N"),
    (["--N-step", "1e3"], "--N-step", "N_step"),
    (["--cycles", "2.5"], "--cycles", "n_cycles"),
    (["--U", "fast"], "--U", "U"),
    (["--delta", "nan"], "--delta", "delta"),
    (["--wake-method", "magic"], "--wake-method", "wake_method"),
])
def test_type_errors_name_the_flag_and_allowed_range(tmp_path, capsys, extra, flag, param):
    out = tmp_path / "x.nc"
    with pytest.raises(SystemExit) as exc:
        main(["prescribed", "--A-star", "0.5", "--k", "1", *extra, "-o", str(out)])
    assert exc.value.code == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and flag in lines[0] and f"{param}=" in lines[0], lines
    assert "allowed" in lines[0] and ("[" in lines[0] or "'" in lines[0])
    assert not out.exists()


# ---- extreme values never give a traceback -------------------------------------------------------
@pytest.mark.parametrize("args, param", [
    (["prescribed", "--A-star", "0.5", "--k", "1", "--delta", "1e-300"], "delta"),
    (["prescribed", "--A-star", "0.5", "--k", "1", "--chord", "1e308"], "chord"),
    (["prescribed", "--A-star", "0.5", "--k", "1", "--U", "1e-300"], "U"),
    (["prescribed", "--A-star", "0.5", "--k", "1", "--U", "1e300"], "U"),
    (["prescribed", "--A-star", "0.5", "--k", "1", "--U", "1e4", "--chord", "1e-4"], "k"),
    (["run", "--Li", "0.08", "--A-star", "0.5", "--DC", "0.5", "--f", "1", "--N", "200000"], "N"),
    (["run", "--Li", "0.08", "--A-star", "0.5", "--DC", "1e-300", "--f", "1"], "DC"),
])
def test_extreme_values_exit_2_with_one_line(tmp_path, args, param):
    out = tmp_path / "x.nc"
    r = _run([*args, "-o", str(out)])
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and f"{param}=" in lines[0] and "allowed" in lines[0], lines
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("error", [MemoryError("Unable to allocate 298. GiB"),
                                   FloatingPointError("overflow encountered"),
                                   np.linalg.LinAlgError("Singular matrix"),
                                   ZeroDivisionError("float division by zero"),
                                   OverflowError("math range error")])
def test_numerical_failures_exit_3_with_one_line(tmp_path, capsys, monkeypatch, error):
    import panelsim.runs.prescribed

    def fail(*a, **k):
        raise error

    monkeypatch.setattr(panelsim.runs.prescribed, "simulate_prescribed", fail)
    out = tmp_path / "x.nc"
    assert main(["prescribed", "--A-star", "0.5", "--k", "1", "-o", str(out)]) == 3
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("panelsim: failed:"), lines
    assert type(error).__name__ in lines[0]
    assert list(tmp_path.iterdir()) == []


def test_diverging_swimmer_exits_3(tmp_path):
    """A tiny mass ratio makes the explicit speed update blow up in the first step."""
    out = tmp_path / "x.nc"
    r = _run(["run", "--Li", "0.4", "--A-star", "0.5", "--DC", "1", "--f", "1", "--N", "20",
              "--N-step", "20", "--max-cycles", "2", "--min-cycles", "1", "--m-star", "1e-3",
              *PLAIN, "-o", str(out)])
    assert r.returncode == 3 and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert not out.exists()


# ---- cross-field checks through the CLI ----------------------------------------------------------
@pytest.mark.parametrize("extra, param", [
    (["--max-cycles", "2", "--min-cycles", "3"], "min_cycles"),
    (["--max-cycles", "2", "--min-cycles", "1", "--steady-cycles", "3"], "steady_cycles"),
])
def test_cycle_settings_that_cannot_converge_exit_2(tmp_path, capsys, extra, param):
    out = tmp_path / "x.nc"
    assert main(["run", "--Li", "0.08", "--A-star", "0.5", "--DC", "0.5", "--f", "1", *extra,
                 "-o", str(out)]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and f"{param}=" in lines[0] and "max_cycles" in lines[0]
    assert not out.exists()


# ---- units and long_name on every variable and coordinate (docs/method.md §8.2) -----------------
def _case_files(tmp_path):
    import panelsim
    from panelsim import io

    small = dict(N=20, N_step=20, u0=0.1, acceleration="none", merge_spacing=0.0,
                 tree_near_cutoff=12.0)
    files = {"swimmer": tmp_path / "swimmer.nc", "prescribed": tmp_path / "prescribed.nc",
             "steady": tmp_path / "steady.nc", "failed": tmp_path / "failed.nc"}
    assert main(["run", "--Li", "0.4", "--A-star", "0.5", "--DC", "0.5", "--f", "1", "--N", "20",
                 "--N-step", "20", "--max-cycles", "2", "--min-cycles", "1", "--snapshots",
                 "0.5,1", *PLAIN, "-o", str(files["swimmer"])]) == 0
    assert main(["prescribed", "--A-star", "0.5", "--k", "1", "--N", "20", "--N-step", "20",
                 "--cycles", "1", "-o", str(files["prescribed"])]) == 0
    assert main(["steady", "--airfoil", "teardrop", "--N", "40", "-o", str(files["steady"])]) == 0
    io.write_dataset(io.failed_case_dataset(panelsim.SwimmerCase(**small), "diverged"),
                     files["failed"])
    return files


def test_every_variable_and_coordinate_has_units_and_long_name(tmp_path):
    files = _case_files(tmp_path)
    for kind, path in files.items():
        ds = xr.open_dataset(path)
        assert ds.attrs["Conventions"] == "CF-1.8"
        for name in ds.variables:             # data variables and coordinates alike
            attrs = ds[name].attrs
            assert isinstance(attrs.get("units"), str) and attrs["units"], (kind, name)
            assert isinstance(attrs.get("long_name"), str) and attrs["long_name"], (kind, name)
    # the input coordinates carry the right units
    sw = xr.open_dataset(files["swimmer"])
    expected = {"Li": "1", "A_star": "1", "DC": "1", "f": "Hz", "N": "1", "N_step": "1",
                "m_star": "1", "S_wp": "1", "chord": "m", "thickness": "1", "rho": "kg m-3"}
    for name, units in expected.items():
        assert name in sw.coords and sw[name].attrs["units"] == units, name
    pr = xr.open_dataset(files["prescribed"])
    assert pr["k"].attrs["units"] == "1" and pr["U"].attrs["units"] == "m s-1"
    assert "towing" in pr["U"].attrs["long_name"]


def test_variables_table_covers_the_sweep_and_scaling_coordinates():
    from panelsim.io import VARIABLES

    for name in ("coef_T", "coef_P", "coef_T_", "coef_P_", "case", "Li_grid", "A_star_grid",
                 "Li", "A_star", "DC", "f", "N", "N_step", "m_star", "S_wp", "chord",
                 "thickness", "rho", "k", "U"):
        units, long_name, _ = VARIABLES[name]
        assert units and long_name, name
