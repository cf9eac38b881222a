"""Inputs read as the user wrote them (issue 20 §4): one YAML loader (exponent floats are numbers,
duplicate keys an error), huge numbers a ParameterError, gait files decoded and range-checked,
an output that is an input refused."""
import copy
import math
import os
from pathlib import Path

import pytest
import yaml

from panelsim import PrescribedCase, SchoolMember, SwimmerCase
from panelsim.cli import main
from panelsim.study.config import effective_config, load_schema
from panelsim.errors import ParameterError
from panelsim.school.config import load_school_config

CONFIG = Path(__file__).resolve().parents[2] / "config.yaml"


def _one_error_line(capsys):
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1, lines
    return lines[0]


# --- YAML ---------------------------------------------------------------------------------------
def test_the_loader_reads_exponent_floats_as_numbers():
    from panelsim.yaml_loader import load_yaml
    data = load_yaml("a: 1e-4\nb: 1e3\nc: 2.5E+2\nd: 1.0e-4\ne: name1e3\nf: 7\n")
    assert data == {"a": 1e-4, "b": 1000.0, "c": 250.0, "d": 1e-4, "e": "name1e3", "f": 7}
    assert yaml.safe_load("a: 1e-4") == {"a": "1e-4"}     # PyYAML's own loader is untouched


def test_the_loader_refuses_duplicate_keys_but_allows_merge_overrides():
    from panelsim.yaml_loader import load_yaml
    with pytest.raises(yaml.YAMLError, match="duplicate key 'Li'"):
        load_yaml("Li: 0.08\nLi: 0.4\n")
    assert load_yaml("b: &b {x: 1}\nm:\n  <<: *b\n  x: 2\n")["m"] == {"x": 2}


def test_a_school_config_reads_exponent_floats(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text("- kind: swimmer\n  tolerance: 1e-4\n  N: 24\n  N_step: 24\n"
                    "- kind: swimmer\n  x0: 1e3\n  N: 24\n  N_step: 24\n")
    school = load_school_config(path)
    assert school.bodies[0].case.tolerance == 1e-4 and school.bodies[1].x0 == 1000.0


@pytest.mark.parametrize("text,expect", [
    ("- kind: swimmer\n  Li: 0.08\n  Li: 0.4\n", "duplicate key 'Li' at line 3"),
    ("", "the file is empty"),
    ("# only a comment\n", "the file is empty"),
    ("- kind: prescribed\n- kind: prescribed\n  x0: 1" + "0" * 400 + "\n",
     "invalid bodies[1].x0=<an integer of about 401 digits>"),
], ids=["duplicate-key", "empty", "comment-only", "400-digit-x0"])
def test_bad_school_files_exit_2_with_one_line(tmp_path, capsys, text, expect):
    path = tmp_path / "s.yaml"
    path.write_text(text)
    assert main(["school", "--config", str(path), "-o", str(tmp_path / "out.nc")]) == 2
    assert expect in _one_error_line(capsys)
    assert sorted(os.listdir(tmp_path)) == ["s.yaml"]


def test_the_workflow_config_resolves_yaml12_floats_where_numbers_belong():
    raw = yaml.safe_load(CONFIG.read_text())     # as Snakemake reads it: YAML 1.1
    raw["numerics"]["tolerance"] = "1e-4"
    raw["sweeps"]["continuous"]["Li"] = ["4e-2", 0.08]
    raw["results_dir"] = "1e3"                   # a string where the schema wants one: kept
    eff = effective_config(copy.deepcopy(raw))
    assert eff["numerics"]["tolerance"] == 1e-4 and type(eff["numerics"]["tolerance"]) is float
    assert eff["sweeps"]["continuous"]["Li"] == [0.04, 0.08]
    assert eff["results_dir"] == "1e3"
    from panelsim.study.config import resolve_numeric_strings
    assert resolve_numeric_strings({"sweeps": {"b": {"Li": ["1e-1"]}}},
                                   load_schema())["sweeps"]["b"]["Li"] == [0.1]


# --- huge numbers -------------------------------------------------------------------------------
@pytest.mark.parametrize("build,name", [
    (lambda: SwimmerCase(Li=10 ** 400), "Li"),
    (lambda: SwimmerCase(Li=-10 ** 400), "Li"),
    (lambda: SwimmerCase(N=10 ** 5000), "N"),
    (lambda: SchoolMember(PrescribedCase(), x0=10 ** 400), "x0"),
    (lambda: SchoolMember(PrescribedCase(), z0=10 ** 400), "z0"),
])
def test_huge_numbers_are_a_parameter_error(build, name):
    with pytest.raises(ParameterError, match=rf"invalid {name}=.*digits.*allowed"):
        build()


# --- gait files ---------------------------------------------------------------------------------
GAIT = "t,theta,h\n" + "".join(f"{i / 8},{10 * math.sin(2 * math.pi * i / 8):.12f},0\n"
                               for i in range(9))


def _prescribed(tmp_path, gait, out="out.nc"):
    return main(["prescribed", "--k", "1", "--gait-file", str(gait), "--N", "24", "--N-step",
                 "24", "--cycles", "1", "-o", str(tmp_path / out)])


def test_a_gait_file_with_a_byte_order_mark_is_read(tmp_path):
    plain, bom = tmp_path / "plain.csv", tmp_path / "bom.csv"
    plain.write_text(GAIT)
    bom.write_text(GAIT, encoding="utf-8-sig")
    a = PrescribedCase(gait_file=str(plain), N=24, N_step=24)
    b = PrescribedCase(gait_file=str(bom), N=24, N_step=24)
    from panelsim.motion.case_gait import case_a_star
    assert case_a_star(a) == case_a_star(b) > 0.1


@pytest.mark.parametrize("content", [GAIT.encode("utf-16"), GAIT.encode("utf-16-le"),
                                     bytes(range(256))],
                         ids=["utf-16", "utf-16-le", "binary"])
def test_utf16_and_binary_gait_files_exit_2_with_one_line(tmp_path, capsys, content):
    path = tmp_path / "g.csv"
    path.write_bytes(content)
    assert _prescribed(tmp_path, path) == 2
    line = _one_error_line(capsys)
    assert "invalid gait_file=" in line and "UTF-8" in line
    assert not (tmp_path / "out.nc").exists()


@pytest.mark.parametrize("old,new,column,allowed", [
    ("\n0.25,10.000000000000,0", "\n0.25,95,0", "theta", "theta in [-89, 89] degrees"),
    ("\n0.25,10.000000000000,0", "\n0.25,1e300,0", "theta", "theta in [-89, 89] degrees"),
    ("\n0.25,10.000000000000,0", "\n0.25,10,0.5", "h", "h in [-0.14, 0.14] m"),
    ("\n0.25,10.000000000000,0", "\n0.25,ten,0", "theta", "numeric values"),
])
def test_gait_file_values_are_range_checked_naming_column_and_row(tmp_path, capsys, old, new,
                                                                   column, allowed):
    path = tmp_path / "g.csv"
    assert old in GAIT
    path.write_text(GAIT.replace(old, new))
    assert _prescribed(tmp_path, path) == 2
    line = _one_error_line(capsys)
    assert line.startswith("panelsim: error: invalid gait_file=")
    assert f"row 3 (line 4), column {column} is" in line and allowed in line
    assert not (tmp_path / "out.nc").exists()


# --- an output that is an input -----------------------------------------------------------------
@pytest.mark.parametrize("how", ["same", "dot", "symlink", "hardlink"])
def test_an_output_that_is_the_gait_file_is_refused(tmp_path, capsys, how):
    gait = tmp_path / "g.csv"
    gait.write_text(GAIT)
    out = {"same": "g.csv", "dot": "./g.csv", "symlink": "link.csv", "hardlink": "hard.csv"}[how]
    if how == "symlink":
        (tmp_path / out).symlink_to(gait)
    elif how == "hardlink":
        os.link(gait, tmp_path / out)
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        assert _prescribed(Path("."), "g.csv", out) == 2
    finally:
        os.chdir(cwd)
    assert "invalid output=" in _one_error_line(capsys)
    assert gait.read_text() == GAIT


def test_a_school_output_that_is_its_config_or_a_body_gait_file_is_refused(tmp_path, capsys):
    gait = tmp_path / "g.csv"
    gait.write_text(GAIT)
    config = tmp_path / "s.yaml"
    text = f"- kind: prescribed\n  N: 24\n  N_step: 24\n  n_cycles: 1\n  gait_file: {gait}\n"
    config.write_text(text)
    assert main(["school", "--config", str(config), "-o", str(config)]) == 2
    assert "--config" in _one_error_line(capsys)
    (tmp_path / "link.nc").symlink_to(gait)
    assert main(["school", "--config", str(config), "-o", str(tmp_path / "link.nc")]) == 2
    assert "bodies[0].gait_file" in _one_error_line(capsys)
    assert config.read_text() == text and gait.read_text() == GAIT
