"""panelsim.study.case_table, panelsim.study.config, panelsim.study.gather: case ids, config checking, case table, gather."""
import copy
import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from panelsim import SwimmerCase
from panelsim.study.case_table import (CaseFileError, ConfigError, case_hash, case_id, case_table,
                            check_case_file, parse_case_id, swimmer_case)
from panelsim.study.config import effective_config, load_schema
from panelsim.study.gather import check_case_files, gather, status_summary
from panelsim.params import RANGES, Numerics

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def raw_config():
    with open(REPO / "config.yaml") as fh:
        return yaml.safe_load(fh)


def test_case_id_format_and_round_trip():
    assert case_id(0.04, 1.0, 0.5, 0.5) == "Li0.040_f1.00_DC0.50_A0.50"
    assert case_id(0.4, 0.2, 1, 0.7) == "Li0.400_f0.20_DC1.00_A0.70"
    assert case_id(0.08, 1.0, 0.5, 0.5, N=300, N_step=150) == "Li0.080_f1.00_DC0.50_A0.50_N300_S150"
    assert case_id(0.08, 1.0, 0.5, 0.5, N=150, N_step=75) == "Li0.080_f1.00_DC0.50_A0.50_N150_S75"
    # float noise never reaches the file name
    assert case_id(0.1 + 0.2 - 0.2, 0.6000000000000001, 0.30000000000000004, 0.5) == \
        "Li0.100_f0.60_DC0.30_A0.50"
    for cid in ("Li0.040_f1.00_DC0.50_A0.50", "Li0.080_f1.00_DC0.50_A0.50_N76_S150"):
        p = parse_case_id(cid)
        assert case_id(**p) == cid
    p = parse_case_id("Li0.080_f0.60_DC1.00_A0.70_N48_S48")
    assert p == {"Li": 0.08, "f": 0.6, "DC": 1.0, "A_star": 0.7, "N": 48, "N_step": 48}
    with pytest.raises(ValueError):
        parse_case_id("Li0.04_f1")


def test_case_id_refuses_values_it_cannot_represent():
    with pytest.raises(ConfigError, match="Li"):
        case_id(0.0425, 1.0, 0.5, 0.5)


def test_full_config_case_table(raw_config):
    eff = effective_config(copy.deepcopy(raw_config))
    table = case_table(eff)
    seed = [c for c, r in table.items() if {"continuous", "intermittent"} & set(r["blocks"])]
    assert len(seed) == 195
    assert sum(r["DC"] == 1.0 for c, r in table.items() if "continuous" in r["blocks"]) == 75
    assert sum("intermittent" in r["blocks"] for r in table.values()) == 120
    disc = [c for c, r in table.items() if set(r["blocks"]) & {"discretisation_N", "discretisation_N_step"}]
    assert len(disc) == 5                       # the base case is shared ...
    base = "Li0.080_f1.00_DC0.50_A0.50"
    assert set(table[base]["blocks"]) == {"intermittent", "discretisation_N", "discretisation_N_step"}
    assert len(table) == 195 + 4                # ... and runs once
    assert {"Li0.080_f1.00_DC0.50_A0.50_N76_S150", "Li0.080_f1.00_DC0.50_A0.50_N300_S150",
            "Li0.080_f1.00_DC0.50_A0.50_N150_S75", "Li0.080_f1.00_DC0.50_A0.50_N150_S300"} <= set(table)


def test_quick_preset(raw_config):
    cfg = copy.deepcopy(raw_config)
    cfg["preset"] = "quick"
    eff = effective_config(cfg)
    assert eff["results_dir"] != "results"
    table = case_table(eff)
    assert 6 <= len(table) <= 20
    rows = list(table.values())
    for li, a in {(r["Li"], r["A_star"]) for r in rows}:
        fs = {r["f"] for r in rows if r["Li"] == li and r["A_star"] == a and r["DC"] == 1.0}
        assert len(fs) >= 2
    assert any(r["DC"] < 1 for r in rows)
    assert eff["numerics"]["N"] < 150 and eff["numerics"]["tolerance"] >= 1e-4
    # numerics not named by the preset keep their defaults
    assert eff["numerics"]["delta"] == 0.06


@pytest.mark.parametrize("mutate, key, allowed", [
    (lambda c: c.update(bogus=1), "<top level>", "allowed keys"),
    (lambda c: c["sweeps"]["intermittent"].update(DC=[1.3]), "sweeps.intermittent.DC[0]", "(0, 1]"),
    (lambda c: c["sweeps"]["continuous"].update(f=[]), "sweeps.continuous.f", "non-empty"),
    (lambda c: c["sweeps"]["continuous"].update(colour=[1]), "sweeps.continuous", "allowed keys"),
    (lambda c: c["numerics"].update(N=75), "numerics.N", "multiples of 2"),
    (lambda c: c["numerics"].update(tolerance=0.0), "numerics.tolerance", "(0, 1)"),
    (lambda c: c["numerics"].update(wake_method="magic"), "numerics.wake_method", "'fast'"),
    (lambda c: c.update(preset="nope"), "preset", "quick"),
    (lambda c: c["sweeps"]["continuous"].update(A_star=[2.5]), "sweeps.continuous.A_star[0]", "2"),
])
def test_bad_config_names_key_and_allowed(raw_config, mutate, key, allowed):
    cfg = copy.deepcopy(raw_config)
    mutate(cfg)
    with pytest.raises(ConfigError) as exc:
        effective_config(cfg)
    msg = str(exc.value)
    assert key in msg and allowed in msg, msg


def test_schema_ranges_agree_with_params_RANGES():
    schema = load_schema()
    defs = schema["$defs"]
    for name in ("Li", "A_star", "DC", "f", "heave", "phase_deg", "pivot", "envelope_power"):
        lo, hi, lo_inc, hi_inc, _ = RANGES[name]
        items = defs[f"values_{name}"]["items"]
        assert items.get("minimum" if lo_inc else "exclusiveMinimum") == lo, name
        if math.isinf(hi):
            assert "maximum" not in items and "exclusiveMaximum" not in items
        else:
            assert items.get("maximum" if hi_inc else "exclusiveMaximum") == hi, name
    num = defs["numerics"]["properties"]
    for name in ("tolerance", "delta", "te_panel_factor", "collocation_inset", "freeze_distance",
                 "max_cycles", "steady_cycles", "min_cycles", "N_step"):
        lo, hi, lo_inc, hi_inc, _ = RANGES[name]
        assert num[name].get("minimum" if lo_inc else "exclusiveMinimum") == lo, name
        if not math.isinf(hi):
            assert num[name].get("maximum" if hi_inc else "exclusiveMaximum") == hi, name
    # schema defaults are SwimmerCase's defaults, and for the numerical settings Numerics' (the
    # one place they are defined, e.g. freeze_distance = 15 chords, docs/method.md §4.7)
    fields = {f.name: f.default for f in dataclasses.fields(SwimmerCase)}
    numerics = {f.name: f.default for f in dataclasses.fields(Numerics)}
    for name, sub in num.items():
        assert sub["default"] == fields[name], name
        if name in numerics:
            assert sub["default"] == numerics[name], name
    assert num["freeze_distance"]["default"] == 15.0
    # every numerics key is a SwimmerCase argument
    assert set(num) <= set(fields)


def _fake_case_dataset(cid, status=0):
    import xarray as xr
    p = parse_case_id(cid)
    ds = xr.Dataset({"theta": ("time", np.zeros(5)), "U_cycle": ("cycle", np.ones(3))},
                    coords={"time": np.arange(5.0), "cycle": np.arange(3)})
    vals = {"U_mean": 0.1 * p["f"], "St": 0.3, "k": 0.7, "C_T": 0.5, "C_P": 4.0, "C_T_burst": 0.5 / p["DC"],
            "C_P_burst": 4.0 / p["DC"], "eta": 0.12, "CoT": 0.02, "C_T_net": 1e-5}
    if status == 2:
        vals = {k: np.nan for k in vals}
    for k, v in vals.items():
        ds[k] = ((), v, {"units": "1", "long_name": k})
    ds["converged"] = ((), int(status == 0))
    ds["n_cycles"] = ((), 12)
    ds["status_code"] = ((), status)
    for k in ("Li", "A_star", "DC", "f", "N", "N_step"):
        ds.coords[k] = p[k]
    ds.coords["m_star"] = 3.86
    ds.attrs.update(case_json="{}", wall_time=1.5, status="synthetic")
    return ds


def test_gather(tmp_path):
    ids = ["Li0.040_f1.00_DC1.00_A0.50", "Li0.040_f1.00_DC0.50_A0.50",
           "Li0.040_f0.60_DC1.00_A0.50", "Li0.080_f1.00_DC0.50_A0.50_N300_S150"]
    statuses = [0, 1, 2, 0]
    paths = []
    for cid, st in zip(ids, statuses):
        p = tmp_path / f"{cid}.nc"
        _fake_case_dataset(cid, st).to_netcdf(p)
        paths.append(p)
    ds = gather(paths, blocks={ids[0]: ["continuous", "intermittent"]})
    assert list(ds["case"].values) == ids
    for c in ("Li", "A_star", "DC", "f", "N", "N_step", "m_star"):
        assert ds[c].dims == ("case",) and c in ds.coords
    assert list(ds["N"].values) == [150, 150, 150, 300]
    assert "time" not in ds.dims and "cycle" not in ds.dims and "theta" not in ds
    assert list(ds["status_code"].values) == statuses
    assert list(ds["converged"].values) == [1, 0, 0, 1]
    assert np.isnan(ds["U_mean"].values[2]) and ds["U_mean"].values[0] == pytest.approx(0.1)
    assert ds["U_mean"].attrs["long_name"] == "U_mean"
    assert ds["wall_time"].values[0] == 1.5
    assert ds["blocks"].values[0] == "continuous,intermittent" and ds["blocks"].values[1] == ""
    assert ds.attrs["n_converged"] == 2
    assert ds.attrs["not_converged_cases"] == ids[1] and ds.attrs["failed_cases"] == ids[2]
    s = status_summary(ds)
    assert "2 of 4 cases converged" in s and ids[1] in s and ids[2] in s
    out = tmp_path / "sweep.nc"
    ds.to_netcdf(out)          # strings and NaNs survive a netCDF round trip
    import xarray as xr
    with xr.open_dataset(out) as back:
        assert list(back["case"].values) == ids


def test_schema_is_package_data():
    """The schema ships inside the package (a non-editable install has no workflow/ folder)."""
    from importlib import resources
    text = resources.files("panelsim").joinpath("data/config.schema.yaml").read_text()
    assert yaml.safe_load(text) == load_schema()
    assert not (REPO / "workflow" / "schemas").exists()


@pytest.mark.parametrize("numerics, key", [
    ({"min_cycles": 500, "max_cycles": 400}, "numerics.min_cycles"),
    ({"steady_cycles": 5, "max_cycles": 4, "min_cycles": 2}, "numerics.steady_cycles"),
])
def test_cycle_settings_that_can_never_converge_are_refused(raw_config, numerics, key):
    cfg = copy.deepcopy(raw_config)
    cfg["numerics"].update(numerics)
    with pytest.raises(ConfigError) as exc:
        effective_config(cfg)
    msg = str(exc.value)
    assert key in msg and "max_cycles" in msg and "\n" not in msg, msg


def test_command_line_numerics_are_read_as_yaml(raw_config):
    """`--config numerics='{N: 40, ...}'` reaches the config as strings (Snakemake's parser)."""
    cfg = copy.deepcopy(raw_config)
    cfg["numerics"] = {"N": "40", "N_step": "40", "rollup": "false", "tolerance": "1e-3",
                       "u0": "scaling"}
    num = effective_config(cfg)["numerics"]
    assert num["N"] == 40 and isinstance(num["N"], int)
    assert num["rollup"] is False and num["tolerance"] == 1e-3 and num["u0"] == "scaling"
    assert num["delta"] == 0.06            # not named: the default
    cfg["numerics"] = {"N": "forty"}
    with pytest.raises(ConfigError, match="numerics.N"):
        effective_config(cfg)


def _case_file(path, case, cid, **attrs):
    import xarray as xr
    ds = xr.Dataset({"status_code": ((), 0), "converged": ((), 1)})
    ds.attrs.update(case_json=json.dumps(case.as_dict(), sort_keys=True), case_id=cid,
                    case_hash=case_hash(case), **attrs)
    ds.to_netcdf(path)
    return path


def test_case_hash_is_stable_and_sensitive():
    a = SwimmerCase(Li=0.4, A_star=0.7, DC=0.5, N=40, N_step=40)
    assert case_hash(a) == case_hash(SwimmerCase(Li=0.4, A_star=0.7, DC=0.5, N=40, N_step=40))
    assert case_hash(a) == case_hash(json.loads(json.dumps(a.as_dict())))
    assert len({case_hash(a), case_hash(dataclasses.replace(a, N_step=42)),
                case_hash(dataclasses.replace(a, tolerance=2e-4)),
                case_hash(dataclasses.replace(a, Li=0.08))}) == 4


def test_case_file_is_checked_against_its_id_and_the_config(tmp_path):
    num = {"N": 20, "N_step": 20, "tolerance": 0.01}
    rows = {"Li0.400_f1.00_DC1.00_A0.70_N20_S20": dict(Li=0.4, f=1.0, DC=1.0, A_star=0.7, N=20, N_step=20),
            "Li0.080_f1.00_DC0.70_A0.50_N20_S20": dict(Li=0.08, f=1.0, DC=0.7, A_star=0.5, N=20, N_step=20)}
    (a, ra), (b, rb) = rows.items()
    good = _case_file(tmp_path / f"{a}.nc", swimmer_case(ra, num), a)
    check_case_file(good, a, swimmer_case(ra, num))
    # another case's file copied over this one (docs/method.md §8.2)
    with pytest.raises(CaseFileError, match=f"{b}.*does not match case {b}") as exc:
        check_case_file(good.rename(tmp_path / f"{b}.nc"), b, swimmer_case(rb, num))
    assert "Li=0.4" in str(exc.value) and "\n" not in str(exc.value)
    # same inputs, other numerics
    other = _case_file(tmp_path / "other.nc", swimmer_case(ra, {**num, "tolerance": 0.02}), a)
    with pytest.raises(CaseFileError, match="tolerance"):
        check_case_file(other, a, swimmer_case(ra, num))
    # truncated file: unreadable, one line naming it
    trunc = tmp_path / f"{a}.nc"
    _case_file(trunc, swimmer_case(ra, num), a)
    trunc.write_bytes(trunc.read_bytes()[:200])
    with pytest.raises(CaseFileError, match="unreadable") as exc:
        check_case_file(trunc, a, swimmer_case(ra, num))
    assert str(trunc) in str(exc.value) and "\n" not in str(exc.value)
    # check_case_files moves bad files aside (so Snakemake re-simulates them) and says where
    errors = check_case_files([trunc], [a], rows, num, rejected_dir=tmp_path / "rejected")
    assert len(errors) == 1 and "moved to" in errors[0] and not trunc.exists()
    # as <case>.<timestamp>.rejected.nc, named in the rejections log (an input of gather)
    moved = list((tmp_path / "rejected").glob(f"{a}.*.rejected.nc"))
    assert len(moved) == 1 and str(moved[0]) in errors[0]
    logged = (tmp_path / "rejected" / "rejections.log").read_text().splitlines()
    assert len(logged) == 1 and logged[0].endswith(errors[0])     # timestamp, then the line


def test_case_json_is_compared_both_ways(tmp_path):
    """Issue 20 §1.3: an input missing from the file, or one the file has and the case has not, is
    a mismatch -- except a later field (LATER_FIELDS) at its seed default, which as_dict leaves
    out by design (a file that writes it out is the same case)."""
    import xarray as xr
    case = SwimmerCase(Li=0.4, A_star=0.7, DC=0.5, N=40, N_step=40)

    def file_with(d, name):
        p = tmp_path / name
        xr.Dataset(attrs={"case_json": json.dumps(d)}).to_netcdf(p)
        return p

    check_case_file(file_with(case.as_dict(), "same.nc"), "x", case)
    # what the run derived (the starting speed it used) is recorded beside the inputs
    check_case_file(file_with({**case.as_dict(), "u0_used": 0.2}, "run_record.nc"), "x", case)
    check_case_file(file_with({**case.as_dict(), "heave": 0.0, "pivot": 0.0},
                              "defaults_written.nc"), "x", case)
    d = case.as_dict()
    d.pop("collocation_inset")
    with pytest.raises(CaseFileError, match="collocation_inset missing"):
        check_case_file(file_with(d, "missing.nc"), "x", case)
    # another gait's file (a heave case) over a pitching case: the extra input is a difference
    with pytest.raises(CaseFileError, match=r"heave=0\.05 \(expected none\)"):
        check_case_file(file_with({**case.as_dict(), "heave": 0.05}, "extra.nc"), "x", case)
    with pytest.raises(CaseFileError, match="bogus"):
        check_case_file(file_with({**case.as_dict(), "bogus": 1}, "unknown.nc"), "x", case)


def test_case_file_coordinates_are_compared_with_the_case(tmp_path):
    """Issue 20 §1.3: a DC 0.5 file carrying DC 0.7's case_hash, case_id and case_json is refused
    by its own coordinates (the values gather puts into sweep.nc)."""
    import xarray as xr
    num = {"N": 20, "N_step": 20, "tolerance": 0.01}
    want = swimmer_case(dict(Li=0.4, f=1.0, DC=0.7, A_star=0.7, N=20, N_step=20), num)
    run = swimmer_case(dict(Li=0.4, f=1.0, DC=0.5, A_star=0.7, N=20, N_step=20), num)
    cid = "Li0.400_f1.00_DC0.70_A0.70_N20_S20"
    p = tmp_path / f"{cid}.nc"
    ds = xr.Dataset({"status_code": ((), 0)},
                    coords={k: getattr(run, k) for k in ("Li", "A_star", "DC", "f", "N", "N_step")})
    ds.attrs.update(case_json=json.dumps(want.as_dict(), sort_keys=True), case_id=cid,
                    case_hash=case_hash(want))
    ds.to_netcdf(p)
    with pytest.raises(CaseFileError, match=r"coordinate DC=0\.5 \(expected 0\.7\)") as exc:
        check_case_file(p, cid, want)
    assert "\n" not in str(exc.value)
    ds.assign_coords(DC=0.7).to_netcdf(tmp_path / "right.nc")
    check_case_file(tmp_path / "right.nc", cid, want)


def test_a_file_without_the_later_numerics_ran_on_the_plain_path(tmp_path):
    """A case_json without acceleration, merge_spacing, tree_near_cutoff (a file of the plain
    path, or written before these existed) is not a case of the study's numerics, which are
    the defaults now (issue 20 §7)."""
    import xarray as xr
    plain = SwimmerCase(Li=0.4, A_star=0.7, DC=0.5, N=40, N_step=40, acceleration="none",
                        merge_spacing=0.0, tree_near_cutoff=12.0)
    d = plain.as_dict()
    assert not {"acceleration", "merge_spacing", "tree_near_cutoff"} & set(d)
    p = tmp_path / "plain.nc"
    xr.Dataset(attrs={"case_json": json.dumps(d)}).to_netcdf(p)
    check_case_file(p, "x", plain)
    with pytest.raises(CaseFileError, match="acceleration missing"):
        check_case_file(p, "x", dataclasses.replace(plain, acceleration="newton"))
    with pytest.raises(CaseFileError, match="merge_spacing missing"):
        check_case_file(p, "x", SwimmerCase(Li=0.4, A_star=0.7, DC=0.5, N=40, N_step=40))


def test_command_line_numerics_win_over_the_preset(raw_config):
    """`--config preset=quick numerics='{N: 40}'`: the command line wins over the preset."""
    cfg = copy.deepcopy(raw_config)
    cfg["preset"] = "quick"
    cfg["numerics"]["N"] = "40"           # Snakemake merged the command line into the config
    eff = effective_config(cfg, overrides={"preset": "quick", "numerics": {"N": "40"}})
    assert eff["numerics"]["N"] == 40 and eff["numerics"]["N_step"] == 48
    assert eff["results_dir"] == "results/quick"


# ---- gaits and sections in sweep blocks (docs/method.md §3) ----------------------------------
STUDY = REPO / "studies" / "heave_pitch.yaml"


def test_gait_case_ids_are_readable_unique_and_round_trip():
    import re

    from panelsim.study.case_table import CASE_ID_PATTERN
    cid = case_id(0.08, 1.0, 0.5, 0.5, heave=0.1, phase_deg=60)
    assert cid == "Li0.080_f1.00_DC0.50_A0.50_h0.100_ph60.0"
    full = case_id(0.08, 1.0, 0.5, 0.5, N=76, N_step=150, heave=0.2, phase_deg=-120,
                   pitch_deg=10, pivot=0.25, section="NACA0012", envelope_power=2)
    assert full == ("Li0.080_f1.00_DC0.50_A0.50_N76_S150"
                    "_h0.200_ph-120.0_th10.00_xp0.250_naca0012_ep2")
    for c in (cid, full, "Li0.040_f1.00_DC0.50_A0.50"):
        assert re.fullmatch(CASE_ID_PATTERN, c)
        assert case_id(**parse_case_id(c)) == c
    # the seed's gait values give the seed's id; the phase is not used (nor named) without heave
    assert case_id(0.08, 1.0, 0.5, 0.5, heave=0.0, phase_deg=60.0, pivot=0.0, section="teardrop",
                   envelope_power=1, pitch_deg=None) == "Li0.080_f1.00_DC0.50_A0.50"
    # with heave the phase is always named (also at its default, 90 degrees)
    assert case_id(0.08, 1.0, 0.5, 0.5, heave=0.1).endswith("_h0.100_ph90.0")
    with pytest.raises(ConfigError, match="heave"):
        case_id(0.08, 1.0, 0.5, 0.5, heave=0.1234)


def test_seed_case_table_ignores_gait_defaults(raw_config):
    """A seed block that spells the seed's gait out gives the same ids, rows and case hashes."""
    eff = effective_config(copy.deepcopy(raw_config))
    cfg = copy.deepcopy(raw_config)
    for block in cfg["sweeps"].values():
        block.update(heave=[0.0], phase_deg=[45.0], pivot=[0.0], section=["teardrop"],
                     envelope_power=[1])
    eff2 = effective_config(cfg)
    t1, t2 = case_table(eff), case_table(eff2)
    assert list(t1) == list(t2) and t1 == t2
    for cid in ("Li0.080_f1.00_DC0.50_A0.50", "Li0.400_f0.20_DC1.00_A0.70"):
        row = {k: v for k, v in t1[cid].items() if k != "blocks"}
        assert set(row) == {"Li", "f", "DC", "A_star", "N", "N_step"}
        assert case_hash(swimmer_case(row, eff["numerics"])) == \
            case_hash(SwimmerCase(**row, **{k: v for k, v in eff["numerics"].items()
                                            if k not in ("N", "N_step")}))


@pytest.mark.parametrize("block, key, allowed", [
    ({"heave": [-0.1]}, "sweeps.b.heave[0]", "[0, 2]"),
    ({"pivot": [2.0]}, "sweeps.b.pivot[0]", "[-0.5, 1.5]"),
    ({"phase_deg": [400]}, "sweeps.b.phase_deg[0]", "[-360, 360]"),
    ({"section": ["naca12"]}, "sweeps.b.section[0]", "nacaMPTT"),
    ({"pitch_deg": [95]}, "sweeps.b.pitch_deg[0]", "89"),
    ({"envelope_power": [3]}, "sweeps.b.envelope_power[0]", "2"),
], ids=["heave<0", "pivot", "phase", "section", "pitch", "envelope"])
def test_bad_gait_values_name_key_and_allowed(block, key, allowed):
    cfg = {"sweeps": {"b": {"Li": [0.08], "A_star": [0.5], "DC": [1.0], "f": [1.0], **block}}}
    with pytest.raises(ConfigError) as exc:
        effective_config(cfg)
    assert key in str(exc.value) and allowed in str(exc.value), str(exc.value)


def test_example_study_config():
    """studies/heave_pitch.yaml validates and expands to its 12 cases (3 phases x 2 h0 x 2 DC)
    with unique ids, each reaching A* = 0.5 with theta0 solved for (docs/method.md §3)."""
    from panelsim.motion.case_gait import case_a_star
    with open(STUDY) as fh:
        eff = effective_config(yaml.safe_load(fh))
    assert eff["study"] == "generic" and eff["results_dir"] == "results/heave_pitch"
    table = case_table(eff)
    assert len(table) == 12 == len(set(table))
    rows = list(table.values())
    assert {(r["phase_deg"], r["heave"], r["DC"]) for r in rows} == {
        (p, h, d) for p in (60.0, 90.0, 120.0) for h in (0.1, 0.2) for d in (1.0, 0.5)}
    assert all(r["Li"] == 0.08 and "pitch_deg" not in r for r in rows)
    case = swimmer_case({k: v for k, v in rows[0].items() if k != "blocks"}, eff["numerics"])
    assert (case.N, case.N_step) == (150, 150)
    # A* is the target: the solved theta0 gives it to solver precision (1e-9)
    assert case_a_star(case) == pytest.approx(0.5, abs=1e-9)


def test_gather_keeps_gait_inputs_as_coordinates(tmp_path):
    ids = ["Li0.080_f1.00_DC1.00_A0.50_h0.100_ph60.0", "Li0.080_f1.00_DC0.50_A0.50"]
    cjs = [json.dumps({"heave": 0.1, "phase_deg": 60.0}), json.dumps({})]
    paths = []
    for cid, cj in zip(ids, cjs):
        ds = _fake_case_dataset(cid)
        ds.attrs["case_json"] = cj
        ds["A_star_actual"] = ((), 0.5)
        p = tmp_path / f"{cid}.nc"
        ds.to_netcdf(p)
        paths.append(p)
    ds = gather(paths, case_ids=ids)
    for k in ("heave", "phase_deg", "pitch_deg", "pivot", "section", "envelope_power"):
        assert k in ds.coords and ds[k].dims == ("case",), k
    assert list(ds["heave"].values) == [0.1, 0.0] and list(ds["phase_deg"].values) == [60.0, 90.0]
    assert np.isnan(ds["pitch_deg"].values).all() and list(ds["section"].values) == ["teardrop"] * 2
    assert ds["heave"].attrs["units"] == "1" and "heave" in ds["heave"].attrs["long_name"]
    assert ds["A_star_actual"].attrs["units"] == "1"
    # a seed-only sweep gets no gait coordinates (its sweep.nc is unchanged)
    seed = gather(paths[1:], case_ids=ids[1:])
    assert "heave" not in seed.coords
