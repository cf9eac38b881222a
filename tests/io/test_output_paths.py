"""Output paths: checked before any simulation, never replacing a non-regular file, file modes
that follow the umask (or are kept on overwrite), symlinks written through (panelsim.io)."""
import os
import stat

import numpy as np
import pytest
import xarray as xr

from panelsim import ParameterError, io
from panelsim.cli import main

PRESCRIBED = ["prescribed", "--A-star", "0.5", "--k", "1", "--N", "8", "--N-step", "8",
              "--cycles", "1"]


def _tiny():
    return io.annotate(xr.Dataset({"U_mean": ((), 0.1)}))


@pytest.fixture
def no_simulation(monkeypatch):
    """Any simulation started fails the test: the path must be refused before that."""
    import panelsim.runs.prescribed

    def boom(*a, **k):
        raise AssertionError("simulation started before the output path was checked")

    monkeypatch.setattr(panelsim.runs.prescribed, "simulate_prescribed", boom)


def _bad_paths(tmp_path):
    (tmp_path / "somedir").mkdir()
    (tmp_path / "existing.nc").write_bytes(b"keep")
    fifo = tmp_path / "fifo.nc"
    os.mkfifo(fifo)
    return {
        "proc": "/proc/x.nc",
        "directory": str(tmp_path / "somedir"),
        "empty": "",
        "under a file": str(tmp_path / "existing.nc" / "x.nc"),
        "device": "/dev/null",
        "fifo": str(fifo),
        "dir slash": str(tmp_path / "new") + "/",
    }


# ---- bad output paths: refused before any simulation, nothing replaced ---------------------------
@pytest.mark.parametrize("which", ["proc", "directory", "empty", "under a file", "device", "fifo",
                                   "dir slash"])
def test_bad_output_path_exits_2_before_simulation(tmp_path, capsys, no_simulation, which):
    path = _bad_paths(tmp_path)[which]
    before = sorted(os.listdir(tmp_path))
    dev = os.stat("/dev/null")
    assert main([*PRESCRIBED, "-o", path]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "output=" in err[0] and "allowed" in err[0], err
    assert sorted(os.listdir(tmp_path)) == before              # nothing written
    assert (tmp_path / "existing.nc").read_bytes() == b"keep"
    assert stat.S_ISFIFO(os.stat(tmp_path / "fifo.nc").st_mode)
    now = os.stat("/dev/null")
    assert stat.S_ISCHR(now.st_mode) and now.st_rdev == dev.st_rdev   # the device is untouched


def test_write_dataset_never_replaces_a_non_regular_file(tmp_path):
    fifo = tmp_path / "fifo.nc"
    os.mkfifo(fifo)
    for path in (fifo, "/dev/null", tmp_path):
        with pytest.raises(ParameterError, match="output="):
            io.write_dataset(_tiny(), path)
    assert stat.S_ISFIFO(os.stat(fifo).st_mode) and stat.S_ISCHR(os.stat("/dev/null").st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fifo.nc"]   # no temporary left


def test_new_directories_are_created(tmp_path):
    target = tmp_path / "a" / "b" / "x.nc"
    assert io.check_output_path(target) == str(target)
    assert not (tmp_path / "a").exists()                       # the check creates nothing
    io.write_dataset(_tiny(), target)
    assert xr.open_dataset(target).U_mean.item() == 0.1


# ---- file modes follow the umask; an overwritten file keeps its mode -----------------------------
@pytest.mark.parametrize("umask, mode", [(0o022, 0o644), (0o002, 0o664), (0o077, 0o600)])
def test_new_file_mode_follows_the_umask(tmp_path, umask, mode):
    old = os.umask(umask)
    try:
        io.write_dataset(_tiny(), tmp_path / "x.nc")
    finally:
        os.umask(old)
    assert stat.S_IMODE(os.stat(tmp_path / "x.nc").st_mode) == mode


def test_overwritten_file_keeps_its_mode(tmp_path):
    out = tmp_path / "x.nc"
    io.write_dataset(_tiny(), out)
    os.chmod(out, 0o640)
    old = os.umask(0o077)
    try:
        io.write_dataset(_tiny(), out)
    finally:
        os.umask(old)
    assert stat.S_IMODE(os.stat(out).st_mode) == 0o640


def test_cli_output_is_0644_under_umask_022(tmp_path):
    old = os.umask(0o022)
    try:
        assert main([*PRESCRIBED, "-o", str(tmp_path / "p.nc")]) == 0
    finally:
        os.umask(old)
    assert stat.S_IMODE(os.stat(tmp_path / "p.nc").st_mode) == 0o644


# ---- symlinks are written through ----------------------------------------------------------------
def test_symlink_is_written_through_to_its_target(tmp_path):
    data = tmp_path / "data"
    data.mkdir()
    target = data / "run.nc"
    target.write_bytes(b"old")
    os.chmod(target, 0o640)
    link = tmp_path / "link.nc"
    link.symlink_to(target)
    io.write_dataset(_tiny(), link)
    assert link.is_symlink() and os.readlink(link) == str(target)     # the link stays a link
    assert xr.open_dataset(target).U_mean.item() == 0.1               # ... the target is new
    assert stat.S_IMODE(os.stat(target).st_mode) == 0o640
    assert sorted(p.name for p in data.iterdir()) == ["run.nc"]       # temp made next to target
    assert sorted(p.name for p in tmp_path.iterdir()) == ["data", "link.nc"]


def test_dangling_symlink_creates_its_target(tmp_path):
    link = tmp_path / "link.nc"
    link.symlink_to(tmp_path / "sub" / "new.nc")
    io.write_dataset(_tiny(), link)
    assert link.is_symlink() and (tmp_path / "sub" / "new.nc").is_file()


def test_symlink_to_a_device_or_uncreatable_place_is_refused(tmp_path, capsys, no_simulation):
    for i, dest in enumerate(("/dev/null", "/proc/nope/x.nc")):
        link = tmp_path / f"link{i}.nc"
        link.symlink_to(dest)
        assert main([*PRESCRIBED, "-o", str(link)]) == 2
        assert "output=" in capsys.readouterr().err
        assert link.is_symlink() and os.readlink(link) == dest
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)


def test_write_is_atomic_on_failure(tmp_path):
    out = tmp_path / "x.nc"
    out.write_bytes(b"previous")

    class Bad(xr.Dataset):
        __slots__ = ()

        def to_netcdf(self, *a, **k):
            raise RuntimeError("disk full")

    with pytest.raises(RuntimeError):
        io.write_dataset(Bad({"a": ((), np.float64(1))}), out)
    assert out.read_bytes() == b"previous" and sorted(os.listdir(tmp_path)) == ["x.nc"]


# ---- panelsim animate: GIFs follow the same rules (one helper, io.atomic_write) ------------------
@pytest.fixture(scope="module")
def snapshot_case(tmp_path_factory):
    """A tiny snapshot run (N = N_step = 24, one cycle, two snapshots; not converged: only the
    file layout matters here), with the plain numerics given explicitly."""
    path = tmp_path_factory.mktemp("anim") / "case.nc"
    assert main(["run", "--Li", "0.4", "--A-star", "0.7", "--DC", "0.5", "--f", "1", "--N", "24",
                 "--N-step", "24", "--max-cycles", "1", "--min-cycles", "1", "--steady-cycles",
                 "1", "--u0", "0.1", "--acceleration", "none", "--merge-spacing", "0",
                 "--near-cutoff", "12", "--snapshots", "2", "-o", str(path)]) == 0
    return path


def _animate(case, out, *extra):
    return main(["animate", str(case), "-o", str(out), "--frames", "1", *extra])


@pytest.mark.parametrize("umask, mode", [(0o022, 0o644), (0o002, 0o664)])
def test_gif_mode_follows_the_umask(snapshot_case, tmp_path, umask, mode):
    old = os.umask(umask)
    try:
        assert _animate(snapshot_case, tmp_path / "w.gif") == 0
    finally:
        os.umask(old)
    assert stat.S_IMODE(os.stat(tmp_path / "w.gif").st_mode) == mode
    assert sorted(os.listdir(tmp_path)) == ["w.gif"]                  # no temporary left


def test_overwritten_gif_keeps_its_mode(snapshot_case, tmp_path):
    out = tmp_path / "w.gif"
    out.write_bytes(b"old")
    os.chmod(out, 0o644)
    old = os.umask(0o077)
    try:
        assert _animate(snapshot_case, out) == 0
    finally:
        os.umask(old)
    assert stat.S_IMODE(os.stat(out).st_mode) == 0o644 and out.read_bytes()[:3] == b"GIF"


def test_gif_symlink_is_written_through(snapshot_case, tmp_path):
    data = tmp_path / "data"
    data.mkdir()
    target = data / "wake.gif"
    target.write_bytes(b"old")
    os.chmod(target, 0o640)
    link = tmp_path / "link.gif"
    link.symlink_to(target)
    assert _animate(snapshot_case, link) == 0
    assert link.is_symlink() and os.readlink(link) == str(target)     # the link stays a link
    assert target.read_bytes()[:3] == b"GIF"                          # ... the target is new
    assert stat.S_IMODE(os.stat(target).st_mode) == 0o640
    assert sorted(p.name for p in data.iterdir()) == ["wake.gif"]


@pytest.mark.parametrize("fps", ["1e-300", "1000", "51", "0", "-1", "nan", "inf", "0.001"])
def test_gif_fps_outside_what_a_gif_stores_exits_2(snapshot_case, tmp_path, capsys, fps):
    out = tmp_path / "w.gif"
    assert _animate(snapshot_case, out, "--fps", fps) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "fps=" in err[0] and "[0.01, 50]" in err[0] and "1/100 s" in err[0]
    assert not out.exists()


def test_gif_fps_limits_are_what_the_gif_stores(snapshot_case, tmp_path):
    from PIL import Image

    for fps, delay_ms in (("50", 20), ("0.01", 100000)):
        out = tmp_path / f"w{fps}.gif"
        assert _animate(snapshot_case, out, "--fps", fps) == 0
        with Image.open(out) as im:
            assert im.info["duration"] == delay_ms


@pytest.mark.parametrize("missing", ["snapshot_time", "U_mean", "case_json"])
def test_animate_names_what_the_case_file_lacks(snapshot_case, tmp_path, capsys, missing):
    ds = xr.load_dataset(snapshot_case)
    if missing == "case_json":
        del ds.attrs["case_json"]
    else:
        ds = ds.drop_vars(missing)
    case = tmp_path / "lacking.nc"
    ds.to_netcdf(case)
    out = tmp_path / "w.gif"
    assert _animate(case, out) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and missing in err[0] and str(case) in err[0], err
    assert not out.exists()
