"""panelsim.numba_cache: Numba's caches of panelsim's kernels live in a folder named by a digest
of the package's sources, whichever folder Numba uses, so a cache made from other sources is
never loaded (issue 20 §1).

The end-to-end tests copy the package to a temporary folder, run a kernel there in a fresh
process, edit a callee that lives in another module than its caller (Numba checks a cache
against the caller's own file only), and run again with the same cache folder: the result must
be the fresh compile's. The kernel is school.kernels.shed_panel_rates, which calls
kernels.doublet_panel_potential: the cheapest cross-module pair (a few s to compile)."""
import json
import os
import shutil
import stat
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from numba.core import caching

import panelsim
from panelsim.flow import kernels
from panelsim import numba_cache
from panelsim.numba_cache import FOLDER_PREFIX, PRUNE_AGE_S, SourceSnapshot, prune_old_folders

PACKAGE = Path(panelsim.__file__).resolve().parent
CALLEE = "    return -_subtended_angle(px, pz, x1, z1, x2, z2) / TWO_PI\n"
EDITED = "    return -1.01 * _subtended_angle(px, pz, x1, z1, x2, z2) / TWO_PI\n"

RUN_KERNEL = r'''
import json, os, sys
if os.environ.get("TEST_READ_ONLY_AS_ROOT"):
    # root writes into a read-only folder anyway: make the in-tree locator fail as it does for
    # a user (Numba falls through to the user-wide folder on this OSError)
    from numba.core import caching
    def _read_only(self):
        raise PermissionError("read-only package folder")
    caching.InTreeCacheLocator.ensure_cache_path = _read_only
import numpy as np
import panelsim
from panelsim.school import kernels as school_kernels
if os.environ.get("TEST_WAIT_BEFORE_COMPILE"):
    print("imported", flush=True)
    sys.stdin.readline()
assert os.path.dirname(panelsim.__file__) == sys.argv[1], panelsim.__file__
px = np.linspace(0.0, 3.0, 6)
pz = 0.3 * np.sin(px)
out = np.zeros(6)
panels = np.array([[1.0, 0.0, 1.1, 0.1], [2.0, 0.0, 2.1, 0.05]])
school_kernels.shed_panel_rates(px, pz, np.array([0, 3, 6]), panels, np.array([0.3, -0.2]),
                                0.01, out)
print(json.dumps(out.tolist()))
'''


def _copy_package(root: Path) -> Path:
    pkg = root / "panelsim"
    shutil.copytree(PACKAGE, pkg, ignore=shutil.ignore_patterns("__pycache__"))
    (root / "run_kernel.py").write_text(RUN_KERNEL)
    return pkg


def _edit_callee(pkg: Path):
    path = pkg / "flow" / "kernels.py"
    source = path.read_text()
    assert source.count(CALLEE) == 1
    path.write_text(source.replace(CALLEE, EDITED))


def _env(root: Path, **extra):
    env = {k: v for k, v in os.environ.items()
           if k not in ("NUMBA_CACHE_DIR", "NUMBA_CACHE_LOCATOR_CLASSES", "NUMBA_DISABLE_JIT")}
    env["PYTHONPATH"] = str(root)
    env.update({k: str(v) for k, v in extra.items()})
    return env


def _run(root: Path, **env) -> np.ndarray:
    done = subprocess.run([sys.executable, str(root / "run_kernel.py"), str(root / "panelsim")],
                          env=_env(root, **env), capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    return np.array(json.loads(done.stdout.splitlines()[-1]))


def _assert_edited_is_fresh(unedited, edited_same_cache, edited_fresh_cache):
    # the edit scales the callee by 1.01: the rates move by 1 %, far above round-off
    assert np.max(np.abs(edited_fresh_cache / unedited - 1.01)) < 1e-12
    # same code compiled into another folder: same machine code, round-off at most
    np.testing.assert_allclose(edited_same_cache, edited_fresh_cache, rtol=1e-12, atol=0)


def test_numba_cache_dir_never_serves_a_cache_of_other_sources(tmp_path):
    pkg = _copy_package(tmp_path)
    cache = tmp_path / "cache"
    unedited = _run(tmp_path, NUMBA_CACHE_DIR=cache)
    _edit_callee(pkg)
    edited = _run(tmp_path, NUMBA_CACHE_DIR=cache)
    fresh = _run(tmp_path, NUMBA_CACHE_DIR=tmp_path / "fresh")
    _assert_edited_is_fresh(unedited, edited, fresh)
    # nothing was written into the package folder, and the two sources have two folders
    assert not list(pkg.rglob("*.nbi"))
    assert len({p.parent for p in cache.rglob("kernels.shed_panel_rates*.nbi")}) == 2


def test_read_only_package_uses_the_user_wide_folder_keyed_by_the_sources(tmp_path):
    pkg = _copy_package(tmp_path)
    as_root = {"TEST_READ_ONLY_AS_ROOT": 1} if os.geteuid() == 0 else {}

    def read_only(flag):
        for path in [pkg, *pkg.rglob("*")]:
            mode = path.stat().st_mode
            path.chmod(mode & ~0o222 if flag else mode | stat.S_IWUSR)

    read_only(True)
    try:
        unedited = _run(tmp_path, XDG_CACHE_HOME=tmp_path / "xdg", **as_root)
        read_only(False)
        _edit_callee(pkg)
        read_only(True)
        edited = _run(tmp_path, XDG_CACHE_HOME=tmp_path / "xdg", **as_root)
        fresh = _run(tmp_path, XDG_CACHE_HOME=tmp_path / "xdg-fresh", **as_root)
    finally:
        read_only(False)
    _assert_edited_is_fresh(unedited, edited, fresh)
    assert not list(pkg.rglob("*.nbi"))
    assert len({p.parent for p in (tmp_path / "xdg").rglob("kernels.shed_panel_rates*.nbi")}) == 2


def test_a_process_that_imported_before_the_edit_never_poisons_later_ones(tmp_path):
    """The late process (in-tree caches, as in the issue): it imported the old sources; the
    callee is edited; a process of the new sources imports the package (on 2ffb9a3 this renewed
    the stamp); then the late one compiles and writes its old code. Later processes must not
    load it."""
    pkg = _copy_package(tmp_path)
    late = subprocess.Popen([sys.executable, str(tmp_path / "run_kernel.py"), str(pkg)],
                            env=_env(tmp_path, TEST_WAIT_BEFORE_COMPILE=1),
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    try:
        assert late.stdout.readline().strip() == "imported"
        _edit_callee(pkg)
        imported = subprocess.run(
            [sys.executable, "-c", "import panelsim; print(panelsim.__file__)"],
            env=_env(tmp_path), cwd=tmp_path, capture_output=True, text=True, timeout=300)
        assert imported.stdout.strip() == str(pkg / "__init__.py"), imported.stderr
        out, _ = late.communicate("go\n", timeout=300)
    finally:
        if late.poll() is None:
            late.kill()
    assert late.returncode == 0
    late_result = np.array(json.loads(out.splitlines()[-1]))
    edited = _run(tmp_path)
    fresh = _run(tmp_path, NUMBA_CACHE_DIR=tmp_path / "fresh")
    _assert_edited_is_fresh(late_result, edited, fresh)   # the late one ran the old code


def test_every_locator_kind_puts_panelsim_kernels_in_the_digest_folder(tmp_path, monkeypatch):
    monkeypatch.setattr(caching.config, "CACHE_DIR", str(tmp_path / "numba-cache-dir"))
    folder = numba_cache.SNAPSHOT.folder
    py_func = kernels.doublet_panel_potential.py_func
    py_file = kernels.__file__

    def not_panelsim(x):
        return x

    kinds = {c.__name__: c for c in caching.CacheImpl._locator_classes}
    for name in ("UserProvidedCacheLocator", "InTreeCacheLocator", "UserWideCacheLocator"):
        keyed = kinds["DigestKeyed" + name]
        base = getattr(caching, name)
        path = keyed(py_func, py_file).get_cache_path()
        assert path == os.path.join(base(py_func, py_file).get_cache_path(), folder)
        # other packages' functions keep Numba's folder
        assert (keyed(not_panelsim, __file__).get_cache_path()
                == base(not_panelsim, __file__).get_cache_path())
    # the kernels themselves were decorated with the keyed locators
    assert Path(kernels.doublet_panel_potential._cache.cache_path).name == folder
    assert folder == FOLDER_PREFIX + numba_cache.SNAPSHOT.digest[:16]


def test_digest_covers_every_source_and_takes_a_late_module_as_imported(tmp_path):
    pkg = tmp_path / "pkg"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "a.py").write_text("x = 1\n")
    (pkg / "sub" / "b.py").write_text("y = 2\n")
    digest = SourceSnapshot(pkg).digest
    (pkg / "sub" / "b.py").write_text("y = 3\n")       # a callee's file, not the caller's
    assert SourceSnapshot(pkg).digest != digest
    (pkg / "sub" / "b.py").write_text("y = 2\n")
    assert SourceSnapshot(pkg).digest == digest        # content, not mtime
    (pkg / "c.py").write_text("")                      # a new module counts too
    assert SourceSnapshot(pkg).digest != digest
    (pkg / "c.py").unlink()

    # a module edited after the snapshot and imported only then: the snapshot takes it
    snap = SourceSnapshot(pkg)
    folder = snap.folder
    assert snap.relative(str(pkg / "sub" / "b.py")) == "sub/b.py"
    assert snap.relative(str(tmp_path / "elsewhere.py")) is None
    assert not snap.refresh("sub/b.py")                # unchanged
    (pkg / "sub" / "b.py").write_text("y = 4\n")
    assert snap.refresh("sub/b.py")
    assert snap.folder != folder and snap.digest == SourceSnapshot(pkg).digest


def test_old_digest_folders_and_former_flat_caches_are_pruned(tmp_path):
    keep, old, recent = (FOLDER_PREFIX + c * 16 for c in "abc")
    for name in (keep, old, recent, "unrelated"):
        (tmp_path / name).mkdir()
        (tmp_path / name / "f-1.py311.nbi").write_bytes(b"x")
    (tmp_path / "kernels.f-1.py311.nbi").write_bytes(b"x")   # the former scheme's
    (tmp_path / "numba-sources.sha256").write_text("0\n")
    now = time.time()
    os.utime(tmp_path / old, (now - 2 * PRUNE_AGE_S,) * 2)
    os.utime(tmp_path / keep, (now - 2 * PRUNE_AGE_S,) * 2)
    assert prune_old_folders(str(tmp_path), keep, now) == 3
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([keep, recent, "unrelated"])


def test_own_locator_list_is_warned_about(monkeypatch):
    monkeypatch.setattr(caching.config, "CACHE_LOCATOR_CLASSES", "InTreeCacheLocator")
    monkeypatch.setattr(numba_cache, "SNAPSHOT", numba_cache.SNAPSHOT)
    with pytest.warns(RuntimeWarning, match="NUMBA_CACHE_LOCATOR_CLASSES"):
        numba_cache.install(PACKAGE)
