"""Bodies that do not move (issue 20 §3): a lone still body is refused before running (exit 2
naming pitch_deg, heave or the gait file; a sweep at validation); in a school it is allowed, its
forces and power reported, its own-amplitude coefficients NaN with a comment saying why."""
import copy

import numpy as np
import pytest
import yaml

import panelsim
from panelsim import PrescribedCase, SchoolCase, SchoolMember, SwimmerCase
from panelsim.study.case_table import ConfigError
from panelsim.cli import main
from panelsim.study.config import effective_config
from panelsim.errors import ParameterError

from pathlib import Path

CONFIG = Path(__file__).resolve().parents[2] / "config.yaml"


def _zeros_csv(path):
    path.write_text("t,theta,h\n" + "".join(f"{i / 8},0,0\n" for i in range(9)))
    return path


@pytest.mark.parametrize("args,name", [
    (["prescribed", "--k", "1", "--pitch-deg", "0", "--cycles", "1"], "pitch_deg"),
    (["run", "--Li", "0.08", "--DC", "1", "--f", "1", "--pitch-deg", "0"], "pitch_deg"),
    (["prescribed", "--k", "1", "--pitch-deg", "10", "--pivot", "1", "--cycles", "1"], "pivot"),
    (["prescribed", "--k", "1", "--gait-file", "{zeros}", "--cycles", "1"], "gait_file"),
    (["run", "--Li", "0.08", "--DC", "0.5", "--f", "1", "--gait-file", "{zeros}"], "gait_file"),
])
def test_a_lone_still_body_is_refused_before_running(tmp_path, capsys, args, name):
    zeros = _zeros_csv(tmp_path / "zeros.csv")
    out = tmp_path / "out.nc"
    argv = [a.format(zeros=zeros) for a in args] + ["--N", "24", "--N-step", "24", "-o", str(out)]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and f"invalid {name}=" in err[0] and "does not move" in err[0]
    assert not out.exists()


def test_the_python_api_refuses_a_lone_still_body_too():
    with pytest.raises(ParameterError, match="pitch_deg"):
        panelsim.simulate_prescribed(PrescribedCase(pitch_deg=0.0, N=24, N_step=24, n_cycles=1))
    with pytest.raises(ParameterError, match="pitch_deg"):
        panelsim.simulate(SwimmerCase(pitch_deg=0.0, N=24, N_step=24, max_cycles=1))


def test_a_sweep_with_a_still_gait_is_refused_at_validation():
    raw = yaml.safe_load(CONFIG.read_text())
    good = copy.deepcopy(raw)
    good["sweeps"]["continuous"]["pitch_deg"] = [10.0]
    effective_config(good)
    raw["sweeps"]["continuous"]["pitch_deg"] = [10.0, 0.0]
    with pytest.raises(ConfigError, match=r"sweeps\.continuous\.pitch_deg: value 0\.0 .*move"):
        effective_config(raw)


@pytest.fixture(scope="module")
def school_with_a_still_body():
    moving = PrescribedCase(A_star=0.5, k=1.0, N=24, N_step=24, n_cycles=1)
    still = PrescribedCase(pitch_deg=0.0, k=1.0, N=24, N_step=24, n_cycles=1)
    return panelsim.simulate_school(SchoolCase(bodies=[moving, SchoolMember(still, x0=1.5)]))


def test_a_still_body_in_a_school_is_reported_with_nan_coefficients(school_with_a_still_body):
    ds = school_with_a_still_body
    for name in ("thrust_mean", "lift_mean", "power_mean", "U_mean"):
        assert np.all(np.isfinite(ds[name].values)), name
    assert ds["lift_mean"].values[1] != 0.0            # the leader's wake loads the still foil
    for name in ("C_T", "C_P", "eta"):
        assert np.isfinite(ds[name].values[0]) and np.isnan(ds[name].values[1]), name
        assert "body 1" in ds[name].attrs["comment"] and "does not move" in ds[name].attrs["comment"]
    assert ds.attrs["still_bodies"] == "1"
    assert 2.0 < float(ds["C_T"].values[0]) < 2.6     # the leader: a normal towed foil


def test_a_one_body_school_of_a_still_body_runs():
    still = PrescribedCase(pitch_deg=0.0, k=1.0, N=24, N_step=24, n_cycles=1)
    ds = panelsim.simulate_school(SchoolCase(bodies=[still]))
    assert np.isnan(ds["C_T"].values[0]) and np.isfinite(ds["thrust_mean"].values[0])


def test_a_still_swimmer_in_a_school_needs_a_starting_speed():
    moving = PrescribedCase(A_star=0.5, k=1.0, N=24, N_step=24, n_cycles=1)
    still = SwimmerCase(pitch_deg=0.0, f=moving.f, DC=1.0, N=24, N_step=24, u0="scaling")
    with pytest.raises(ParameterError, match=r"bodies\[1\]\.u0"):
        SchoolCase(bodies=[moving, SchoolMember(still, x0=1.5)])
