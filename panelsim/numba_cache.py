"""Numba's on-disk caches of panelsim's kernels, kept in a folder named by a digest of the sources.

Numba checks a cached kernel against its own source file only ("cache invalidation fails to
recognize changes in symbols defined in another file", Numba's caching notes): a kernel whose
callee in another module was edited keeps the old callee and computes wrong numbers (we met
that, and crashes). Deleting stale files is not enough: Numba also reads caches from
NUMBA_CACHE_DIR and, for a read-only install, from the user-wide folder, and a process that
imported the old sources writes old code after another one cleaned up.

Design: ``import panelsim`` (before any ``@njit(cache=True)`` is decorated) reads every .py of
the package once and hashes it (:class:`SourceSnapshot`, ~2 ms), then replaces Numba's list of
cache locators (``CacheImpl._locator_classes``) by subclasses of the same classes whose cache
folder, for a function defined in panelsim, gets one more component ``panelsim-<digest[:16]>``.
So whichever folder Numba picks (in-tree ``__pycache__``, NUMBA_CACHE_DIR, the user-wide folder
of a read-only install, IPython's, a zip's), a cache made from other sources is never found:
there is nothing to delete and no stamp to race on. A process keys its caches by the sources it
read at import, so one that imported before an edit writes into the old digest's folder, which
no newer process reads. Chosen over a digest in the index's source stamp or key: processes of
different sources then never write the same index, whose data files Numba numbers from the
index it read (two versions saving at once could pair one's index with the other's data).

A module imported lazily (flowfield, …) could have been edited after ``import panelsim``:
when a cached function is decorated, its module's file is compared (stat, then content) with the
snapshot; if it differs, the snapshot takes the bytes now read and the digest changes for every
function decorated from then on (those decorated before cannot call the new module's functions:
a kernel's callees are imported with its module). The residual window is Numba's own: the
moment between Python reading a module and the decoration of its first kernel.

If no source can be read (a zip install), each process caches into a folder of its own.
Other functions (not panelsim's) keep Numba's folders. Old digest folders untouched for
PRUNE_AGE_S, and the flat cache files of the former scheme, are removed best-effort when a
cache is written. A locator list of one's own (NUMBA_CACHE_LOCATOR_CLASSES) bypasses all this:
panelsim warns on import.
"""
from __future__ import annotations

import hashlib
import os
import re
import shutil
import time
import warnings
from pathlib import Path

#: cache folders of panelsim's functions are named FOLDER_PREFIX + the digest's first 16 hex
FOLDER_PREFIX = "panelsim-"
DIGEST_CHARS = 16
#: other digests' folders older than this (s, by mtime) are removed when a cache is written; a
#: process still using one recompiles and re-creates it
PRUNE_AGE_S = 3600.0
_DIGEST_FOLDER = re.compile(re.escape(FOLDER_PREFIX) + "[0-9a-f]{%d}$" % DIGEST_CHARS)
#: the former scheme's stamp file, removed with its flat cache files
_LEGACY_STAMP = "numba-sources.sha256"


def _file_sha(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


class SourceSnapshot:
    """The package's .py files as read once: relative path -> (mtime_ns, size, sha256)."""

    def __init__(self, package: Path):
        self.package = Path(os.path.realpath(package))
        self.files: dict[str, tuple[int, int, str]] = {}
        for path in sorted(self.package.rglob("*.py")):
            st = path.stat()
            self.files[path.relative_to(self.package).as_posix()] = (
                st.st_mtime_ns, st.st_size, _file_sha(path))
        self._digest = self._compute_digest()
        self._process_key = os.urandom(DIGEST_CHARS // 2).hex()

    def _compute_digest(self) -> str:
        h = hashlib.sha256()
        for rel in sorted(self.files):
            h.update(rel.encode())
            h.update(b"\0")
            h.update(self.files[rel][2].encode())
            h.update(b"\0")
        return h.hexdigest()

    @property
    def digest(self) -> str:
        return self._digest

    @property
    def folder(self) -> str:
        if not self.files:
            # no readable sources (a zip install): a folder of this process only, never shared
            return FOLDER_PREFIX + self._process_key
        return FOLDER_PREFIX + self._digest[:DIGEST_CHARS]

    def relative(self, py_file: str) -> str | None:
        """py_file relative to the package (posix), or None if it is not the package's."""
        real = os.path.realpath(py_file)
        root = str(self.package)
        if not real.startswith(root + os.sep):
            return None
        return Path(real[len(root) + 1:]).as_posix()

    def refresh(self, rel: str) -> bool:
        """Take the file's present content if it differs from the snapshot (a module imported
        after an edit); True if the digest changed."""
        path = self.package / rel
        try:
            st = path.stat()
        except OSError:
            return False
        old = self.files.get(rel)
        if old is not None and old[:2] == (st.st_mtime_ns, st.st_size):
            return False
        try:
            sha = _file_sha(path)
        except OSError:
            return False
        self.files[rel] = (st.st_mtime_ns, st.st_size, sha)
        if old is not None and old[2] == sha:
            return False    # touched, same bytes
        self._digest = self._compute_digest()
        return True


def sources_digest(package: Path) -> str:
    """SHA-256 over every .py file of the package (relative path and content's hash, sorted)."""
    return SourceSnapshot(package).digest


#: set by install(); None until then
SNAPSHOT: SourceSnapshot | None = None
_pruned: set[str] = set()


def prune_old_folders(parent: str, keep: str, now: float | None = None) -> int:
    """Remove, under parent, other digests' folders untouched for PRUNE_AGE_S and the former
    scheme's flat cache files; best-effort (a file in use elsewhere is only compiled again).
    Returns how many entries were removed."""
    now = time.time() if now is None else now
    removed = 0
    try:
        entries = list(os.scandir(parent))
    except OSError:
        return 0
    for entry in entries:
        try:
            if entry.is_dir(follow_symlinks=False) and _DIGEST_FOLDER.match(entry.name):
                if entry.name != keep and now - entry.stat().st_mtime > PRUNE_AGE_S:
                    shutil.rmtree(entry.path)
                    removed += 1
            elif entry.is_file(follow_symlinks=False) and (
                    entry.name.endswith((".nbi", ".nbc")) or entry.name == _LEGACY_STAMP):
                os.unlink(entry.path)
                removed += 1
        except OSError:
            pass
    return removed


def _keyed(locator_class):
    """locator_class, with panelsim's functions cached one folder deeper, in the digest's."""

    class DigestKeyedLocator(locator_class):
        def __init__(self, py_func, py_file):
            super().__init__(py_func, py_file)
            self._panelsim_folder = None
            snap = SNAPSHOT
            rel = None if snap is None else snap.relative(py_file)
            if rel is not None:
                snap.refresh(rel)
                # fixed now: the folder of the sources this function was compiled from
                self._panelsim_folder = snap.folder

        def get_cache_path(self):
            path = super().get_cache_path()
            if self._panelsim_folder is None:
                return path
            return os.path.join(path, self._panelsim_folder)

        def ensure_cache_path(self):
            super().ensure_cache_path()
            if self._panelsim_folder is not None:
                parent = super().get_cache_path()
                if parent not in _pruned:
                    _pruned.add(parent)
                    prune_old_folders(parent, self._panelsim_folder)

    DigestKeyedLocator.__name__ = DigestKeyedLocator.__qualname__ = \
        "DigestKeyed" + locator_class.__name__
    return DigestKeyedLocator


def install(package: Path) -> SourceSnapshot:
    """Snapshot the package's sources and key Numba's cache folders of its functions by their
    digest; call before any of its cached kernels is decorated. Idempotent."""
    global SNAPSHOT
    from numba import config
    from numba.core import caching

    SNAPSHOT = SourceSnapshot(package)
    impl = caching.CacheImpl
    if not getattr(impl, "_panelsim_keyed", False):
        impl._locator_classes = [_keyed(c) for c in impl._locator_classes]
        impl._panelsim_keyed = True
    if config.CACHE_LOCATOR_CLASSES:
        warnings.warn("NUMBA_CACHE_LOCATOR_CLASSES is set: panelsim's kernels are cached without "
                      "the sources' digest, and a cache made from other sources may be loaded",
                      RuntimeWarning, stacklevel=2)
    return SNAPSHOT
