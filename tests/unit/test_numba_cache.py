"""panelsim.numba_cache: Numba's caches are dropped exactly when a source of the package
changed (Numba itself checks a kernel against its own file only)."""
from panelsim.numba_cache import STAMP, drop_stale_caches


def test_caches_dropped_when_any_source_changes(tmp_path):
    pkg = tmp_path / "pkg"
    (pkg / "sub" / "__pycache__").mkdir(parents=True)
    (pkg / "__pycache__").mkdir()
    (pkg / "a.py").write_text("x = 1\n")
    (pkg / "sub" / "b.py").write_text("y = 2\n")
    caches = [pkg / "__pycache__" / "a.f-1.py311.nbi",
              pkg / "sub" / "__pycache__" / "b.g-3.py311.1.nbc"]

    def make():
        for c in caches:
            c.write_bytes(b"cache")

    make()
    assert drop_stale_caches(pkg) == 2          # no stamp yet: caches of unknown sources
    assert not any(c.exists() for c in caches) and (pkg / STAMP).is_file()
    make()
    assert drop_stale_caches(pkg) == 0          # same sources: kept
    assert all(c.exists() for c in caches)
    (pkg / "sub" / "b.py").write_text("y = 3\n")   # a callee's file, not the caller's
    assert drop_stale_caches(pkg) == 2
    assert not any(c.exists() for c in caches)
    make()
    assert drop_stale_caches(pkg) == 0
    (pkg / "c.py").write_text("")                  # a new module counts too
    assert drop_stale_caches(pkg) == 2
