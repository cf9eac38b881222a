"""panelsim: unsteady 2-D boundary-element method for self-propelled pitching swimmers."""
from importlib.metadata import PackageNotFoundError, version as _version

try:
    __version__ = _version("panelsim")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0+unknown"

from pathlib import Path as _Path

from .numba_cache import drop_stale_caches as _drop_stale_caches

# before any kernel is loaded from Numba's cache (panelsim.numba_cache: a cache is checked
# against its own file only, not against the callees it compiled in)
_drop_stale_caches(_Path(__file__).resolve().parent)

from . import io  # noqa: F401  (panelsim.io.write_dataset etc.)
from .errors import NotConvergedError, ParameterError, SolverDivergenceError
from .params import Numerics, PrescribedCase, SwimmerCase

__all__ = [
    "__version__", "ParameterError", "SolverDivergenceError", "NotConvergedError",
    "Numerics", "PrescribedCase", "SwimmerCase",
]

from .runs.prescribed import simulate_prescribed, steady_solve  # noqa: E402

__all__ += ["simulate_prescribed", "steady_solve"]
from .runs.swimmer import simulate  # noqa: E402

__all__ += ["simulate"]
from .school.simulate import SchoolCase, SchoolMember, simulate_school  # noqa: E402

__all__ += ["SchoolCase", "SchoolMember", "simulate_school"]
