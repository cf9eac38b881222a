"""panelsim's version, from the installed distribution's metadata (one place: the package's
``__version__`` and the ``source`` attribute of every output)."""
from importlib.metadata import PackageNotFoundError, version as _version

try:
    __version__ = _version("panelsim")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0+unknown"
