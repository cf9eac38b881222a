"""panelsim: unsteady 2-D boundary-element method for self-propelled pitching swimmers."""
from importlib.metadata import PackageNotFoundError, version as _version

try:
    __version__ = _version("panelsim")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0+unknown"

from pathlib import Path as _Path

from .numba_cache import install as _install_numba_cache

# before any kernel is decorated: Numba's cache folders of panelsim's kernels are named by a
# digest of the sources read now (panelsim.numba_cache), so a cache of other sources is never found
_install_numba_cache(_Path(__file__).resolve().parent)

from . import io  # noqa: F401  (panelsim.io.write_dataset etc.)
from .errors import NotConvergedError, ParameterError, SolverDivergenceError
from .params import Numerics, PrescribedCase, SwimmerCase

__all__ = [
    "__version__", "ParameterError", "SolverDivergenceError", "NotConvergedError",
    "Numerics", "PrescribedCase", "SwimmerCase",
]

from .prescribed import simulate_prescribed, steady_solve  # noqa: E402

__all__ += ["simulate_prescribed", "steady_solve"]
from .swimmer import simulate  # noqa: E402

__all__ += ["simulate"]
from .school import SchoolCase, SchoolMember, simulate_school  # noqa: E402

__all__ += ["SchoolCase", "SchoolMember", "simulate_school"]
