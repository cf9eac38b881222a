"""Messages (issue 20 §6): a wall-image collision names the wall, a towed foil's frequency is
named k, an empty config says so, a school swimmer that cannot converge is refused as by
``run``, and --gait-file with --A-star is refused."""
import math

import pytest

import panelsim
from panelsim import PrescribedCase, SchoolCase, SchoolMember
from panelsim.cli import main
from panelsim.errors import ParameterError
from panelsim.school.multibody import OverlapError
from panelsim.school.config import school_from_dict

GAIT = "t,theta,h\n" + "".join(f"{i / 8},{10 * math.sin(2 * math.pi * i / 8):.12f},0\n"
                               for i in range(9))


def _one_error_line(capsys):
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1, lines
    return lines[0]


def test_a_collision_with_the_wall_names_the_body_and_its_image():
    # heaving 0.5 c with the wall 0.3 c below: the foil reaches its image within the cycle
    body = PrescribedCase(heave=0.5, pitch_deg=0.0, N=24, N_step=24, n_cycles=1)
    with pytest.raises(OverlapError) as exc:
        panelsim.simulate_school(SchoolCase(bodies=[body], wall_z=-0.3))
    text = str(exc.value)
    assert "body 0 and its image in the wall" in text and "bodies 0 and 1" not in text


def test_a_towed_foil_with_another_cycle_is_named_by_k():
    lead = PrescribedCase(N=24, N_step=24)
    fast = PrescribedCase(k=2.0, N=24, N_step=12)          # same dt, half the cycle
    with pytest.raises(ParameterError) as exc:
        SchoolCase(bodies=[lead, SchoolMember(fast, x0=3.0)])
    assert exc.value.name == "bodies[1].k" and exc.value.value == 2.0
    assert "f=" not in str(exc.value).split(":")[0]


@pytest.mark.parametrize("text", ["", "# nothing here\n", "~\n"], ids=["empty", "comment", "null"])
def test_an_empty_config_says_the_file_is_empty(tmp_path, capsys, text):
    path = tmp_path / "s.yaml"
    path.write_text(text)
    assert main(["school", "--config", str(path), "-o", str(tmp_path / "o.nc")]) == 2
    line = _one_error_line(capsys)
    assert "empty" in line and "NoneType" not in line
    with pytest.raises(ParameterError, match="empty"):
        school_from_dict(None)


@pytest.mark.parametrize("yaml_text,name", [
    ("- kind: swimmer\n  N: 24\n  N_step: 24\n  max_cycles: 2\n  min_cycles: 3\n",
     "bodies[0].min_cycles"),
    ("bodies:\n- kind: swimmer\n  N: 24\n  N_step: 24\n  steady_cycles: 3\nmax_cycles: 2\n",
     "bodies[0].min_cycles"),
    ("bodies:\n- kind: swimmer\n  N: 24\n  N_step: 24\n  min_cycles: 1\n  steady_cycles: 3\n"
     "max_cycles: 2\n", "bodies[0].steady_cycles"),
], ids=["own-max_cycles", "school-max_cycles", "steady_cycles"])
def test_a_school_swimmer_that_cannot_converge_is_refused_like_run(tmp_path, capsys, yaml_text,
                                                                    name):
    path = tmp_path / "s.yaml"
    path.write_text(yaml_text)
    assert main(["school", "--config", str(path), "-o", str(tmp_path / "o.nc")]) == 2
    school_line = _one_error_line(capsys)
    assert f"invalid {name}=3: allowed integers <= max_cycles = 2" in school_line
    assert main(["run", "--Li", "0.08", "--A-star", "0.5", "--DC", "0.5", "--f", "1",
                 "--max-cycles", "2", "-o", str(tmp_path / "r.nc")]) == 2
    run_line = _one_error_line(capsys)
    assert run_line.split("allowed ", 1)[1] == school_line.split("allowed ", 1)[1]   # one rule
    assert not (tmp_path / "o.nc").exists() and not (tmp_path / "r.nc").exists()


@pytest.mark.parametrize("command", [
    ["prescribed", "--k", "1", "--cycles", "1"],
    ["run", "--Li", "0.08", "--DC", "1", "--f", "1"],
])
def test_gait_file_with_a_star_is_refused(tmp_path, capsys, command):
    gait = tmp_path / "g.csv"
    gait.write_text(GAIT)
    out = tmp_path / "o.nc"
    assert main([*command, "--gait-file", str(gait), "--A-star", "0.5", "--N", "24", "--N-step",
                 "24", "-o", str(out)]) == 2
    line = _one_error_line(capsys)
    assert "invalid A_star=0.5" in line and "--gait-file" in line
    assert not out.exists()
