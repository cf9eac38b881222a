"""Numba's on-disk caches of panelsim's kernels, dropped when any of panelsim's sources changed.

Numba checks a cached kernel against its own source file only ("cache invalidation fails to
recognize changes in symbols defined in another file", Numba's caching notes): a kernel whose
callee in another module was edited, or changed by an upgrade, keeps the old callee, and can
compute wrong numbers or crash (we met both). So on import panelsim hashes all its sources and,
if the hash differs from the one the caches were made with, deletes every cache file under the
package before any kernel is loaded. Costs a few ms per import; a cache that cannot be written
(a read-only install) is left alone.
"""
from __future__ import annotations

import hashlib
import os
from pathlib import Path

#: where the sources' hash of the present caches is kept
STAMP = Path("__pycache__") / "numba-sources.sha256"


def sources_digest(package: Path) -> str:
    """SHA-256 over every .py file of the package (relative path and content, sorted)."""
    h = hashlib.sha256()
    for path in sorted(package.rglob("*.py")):
        h.update(path.relative_to(package).as_posix().encode())
        h.update(b"\0")
        h.update(path.read_bytes())
        h.update(b"\0")
    return h.hexdigest()


def drop_stale_caches(package: Path) -> int:
    """Delete the package's Numba cache files (*.nbi, *.nbc) if its sources changed since they
    were made; returns how many were deleted. Safe with several processes at once: a cache
    file another one deletes is only compiled again."""
    digest = sources_digest(package)
    stamp = package / STAMP
    try:
        if stamp.read_text().strip() == digest:
            return 0
    except OSError:
        pass
    deleted = 0
    for pattern in ("*.nbi", "*.nbc"):
        for path in package.rglob(pattern):
            try:
                path.unlink()
                deleted += 1
            except OSError:
                pass
    try:
        stamp.parent.mkdir(exist_ok=True)
        tmp = stamp.with_name(f"{stamp.name}.{os.getpid()}.tmp")
        tmp.write_text(digest + "\n")
        os.replace(tmp, stamp)
    except OSError:
        pass
    return deleted
