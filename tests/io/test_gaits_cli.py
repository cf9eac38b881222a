"""Gait and section fields on the cases and the CLI (docs/method.md §3): bad input names the
field (exit 2, one line, no file), a gait file is checked at construction, id suffixes, and the
new variables in the output file."""
import math
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

import panelsim
from panelsim import ParameterError, PrescribedCase, SwimmerCase
from panelsim.motion.case_gait import case_a_star, case_gait, gait_id_suffix
from panelsim.cli import main
from panelsim.motion.kinematics import PitchKinematics


def _gait_csv(path, rows=33, closed=True, nan=False, t_back=False, T=0.5):
    ts = np.linspace(0.0, T, rows) if closed else np.linspace(0.0, T, rows + 1)[:-1]
    th = 5.0 * np.sin(2 * math.pi * ts / T) + (0.0 if closed else 1.0 * ts)
    h = 0.002 * np.cos(2 * math.pi * ts / T)
    if not closed:
        th[-1] += 3.0                               # last row != first row: not periodic
    if nan:
        th[3] = np.nan
    if t_back:
        ts[5] = ts[4]
    path.write_text("t,theta,h\n" + "\n".join(f"{a:.17g},{b:.17g},{c:.17g}" for a, b, c in zip(ts, th, h)))
    return path


@pytest.mark.parametrize("cls", [PrescribedCase, SwimmerCase])
@pytest.mark.parametrize("kw, name", [
    (dict(pivot=1.6), "pivot"), (dict(pivot=-0.6), "pivot"), (dict(heave=-0.1), "heave"),
    (dict(phase_deg=math.inf), "phase_deg"), (dict(phase_deg=math.nan), "phase_deg"),
    (dict(section="naca12"), "section"), (dict(section="naca9012x"), "section"),
    (dict(section="joukowski"), "section"), (dict(pitch_deg=95.0), "pitch_deg"),
    (dict(pitch_deg="5"), "pitch_deg"), (dict(envelope_power=3), "envelope_power"),
    (dict(gait_file="/no/such/gait.csv"), "gait_file"),
    (dict(heave=0.4), "A_star"),                   # A* = 0.5 target below the heave's 0.8
])
def test_bad_gait_fields_raise_naming_the_field(cls, kw, name):
    with pytest.raises(ParameterError) as exc:
        cls(**kw)
    assert exc.value.name == name and "allowed" in str(exc.value) and "\n" not in str(exc.value)


@pytest.mark.parametrize("bad", [dict(closed=False), dict(nan=True), dict(t_back=True),
                                 dict(rows=7)])
def test_bad_gait_files_are_refused_at_construction(tmp_path, bad):
    path = _gait_csv(tmp_path / "g.csv", **bad)
    with pytest.raises(ParameterError) as exc:
        SwimmerCase(gait_file=str(path))
    assert exc.value.name == "gait_file"
    with pytest.raises(ParameterError, match="gait_file="):   # a file and amplitudes: not both
        SwimmerCase(gait_file=str(_gait_csv(tmp_path / "ok.csv")), heave=0.1)


def test_gait_file_is_played_at_the_case_frequency(tmp_path):
    """The file's shape over one period, its time rescaled to 1/f: rates scale with the ratio."""
    path = _gait_csv(tmp_path / "g.csv", T=0.5)
    case = SwimmerCase(gait_file=str(path), f=2.0, DC=1.0, N=20, N_step=20)
    g = case_gait(case)
    assert g.T_cycle == pytest.approx(0.5)
    case = SwimmerCase(gait_file=str(path), f=1.0, DC=1.0, N=20, N_step=20)
    g = case_gait(case)
    t = np.linspace(0, 1, 9)
    m = g.motion(t)
    w = 2 * math.pi
    np.testing.assert_allclose(m.theta, np.radians(5.0) * np.sin(w * t), atol=2e-5)
    np.testing.assert_allclose(m.theta_dot, np.radians(5.0) * w * np.cos(w * t), atol=2e-3)
    # A* of the motion: 2 |h0 - c sin(theta0) e^{-i pi/2}| (h = 0.002 cos, pitch sin, LE pivot)
    A = case_a_star(case)
    assert A == pytest.approx(2 * math.hypot(0.002, 0.07 * math.sin(math.radians(5))) / 0.07,
                              rel=1e-3)
    assert gait_id_suffix(case).startswith("_gait-g-")


def test_fields_combine_as_documented():
    seed = SwimmerCase(A_star=0.7, DC=0.5)
    assert case_gait(seed) == PitchKinematics(0.7, 1.0, 0.5, 9.0) and gait_id_suffix(seed) == ""
    target = SwimmerCase(A_star=0.5, heave=0.1, phase_deg=90.0)       # A* target, theta0 solved
    assert case_a_star(target) == pytest.approx(0.5, abs=1e-9)
    direct = SwimmerCase(pitch_deg=10.0, pivot=0.5)                   # A_star ignored
    assert case_a_star(direct) == pytest.approx(2 * 0.5 * math.sin(math.radians(10)), abs=1e-12)
    # without heave the phase is ignored: the pitch starts from zero, as the seed's
    assert case_gait(SwimmerCase(pitch_deg=10.0, phase_deg=30.0)).motion(0.0).theta == 0.0
    assert gait_id_suffix(SwimmerCase(heave=0.2, pitch_deg=0.0, section="NACA0012")) == \
        "_h0.200_ph90.0_th0.00_naca0012"
    assert gait_id_suffix(SwimmerCase(pivot=0.25, envelope_power=2)) == "_xp0.250_ep2"
    # distinct gaits get distinct suffixes
    sufs = {gait_id_suffix(SwimmerCase(heave=h, pitch_deg=5.0, phase_deg=p, pivot=x, section=s))
            for h in (0.1, 0.2) for p in (60.0, 90.0, 120.0) for x in (0.0, 0.25)
            for s in ("teardrop", "naca0012")}
    assert len(sufs) == 24
    assert math.isclose(case_a_star(SwimmerCase(heave=0.2, pitch_deg=0.0)), 0.4)   # pure heave


def _run(args):
    return subprocess.run([sys.executable, "-m", "panelsim", *args], capture_output=True, text=True)


@pytest.mark.parametrize("args, param", [
    (["prescribed", "--k", "1"], "A_star"),
    (["prescribed", "--k", "1", "--heave", "0.1", "--pivot", "1.6"], "pivot"),
    (["prescribed", "--k", "1", "--heave", "-0.1"], "heave"),
    (["prescribed", "--k", "1", "--heave", "0.1", "--phase-deg", "nan"], "phase_deg"),
    (["prescribed", "--k", "1", "--pitch-deg", "5", "--section", "naca12"], "section"),
    (["prescribed", "--k", "1", "--gait-file", "/no/such.csv"], "gait_file"),
    (["run", "--Li", "0.08", "--DC", "0.5", "--f", "1", "--heave", "0.1", "--pitch-deg", "x"],
     "pitch_deg"),
    (["run", "--Li", "0.08", "--DC", "0.5", "--f", "1", "--A-star", "0.5", "--heave", "0.4"],
     "A_star"),
])
def test_cli_bad_gait_input_exits_2_with_one_line_and_no_file(tmp_path, args, param):
    out = tmp_path / "x.nc"
    r = _run([*args, "-o", str(out)])
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and f"{param}=" in lines[0] and "allowed" in lines[0], lines
    assert list(tmp_path.iterdir()) == []


def test_cli_bad_gait_file_exits_2(tmp_path):
    path = _gait_csv(tmp_path / "g.csv", closed=False)
    out = tmp_path / "x.nc"
    r = _run(["run", "--Li", "0.08", "--DC", "1", "--f", "1", "--gait-file", str(path),
              "-o", str(out)])
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert "gait_file=" in r.stderr and "periodic" in r.stderr and not out.exists()


def test_new_variables_have_units_and_long_names(tmp_path):
    out = tmp_path / "h.nc"
    assert main(["run", "--Li", "0.4", "--heave", "0.2", "--pitch-deg", "10", "--phase-deg",
                 "90", "--pivot", "0.25", "--section", "naca0012", "--DC", "0.5", "--f", "1",
                 "--N", "20", "--N-step", "20", "--max-cycles", "2", "--min-cycles", "1",
                 "--snapshots", "1", "--u0", "0.1", "--acceleration", "none", "--merge-spacing",
                 "0", "--near-cutoff", "12", "-o", str(out)]) == 0
    ds = xr.open_dataset(out)
    for name in ("h", "moment", "power_heave", "power_pitch", "moment_mean", "C_M",
                 "moment_amplitude", "C_M_amplitude", "power_heave_mean", "power_pitch_mean",
                 "A_star_actual", "snapshot_h", "snapshot_h_dot"):
        assert name in ds.variables, name
    for name in ds.variables:
        assert ds[name].attrs.get("units") and ds[name].attrs.get("long_name"), name
    assert ds.attrs["input_section"] == "naca0012" and ds.attrs["input_pivot"] == 0.25
    assert ds.attrs["input_pitch_deg"] == 10.0 and ds.attrs["input_heave"] == 0.2
    from panelsim.io import VARIABLES

    for name in ("section", "heave", "pitch_deg", "phase_deg", "pivot", "gait_file",
                 "envelope_power"):
        assert VARIABLES[name][0] and VARIABLES[name][1], name
    assert np.isfinite(ds.C_T.item()) and ds.A_star_actual.item() > 0
