"""panelsim: unsteady 2-D boundary-element method for self-propelled pitching swimmers."""
from ._version import __version__

from pathlib import Path as _Path

from .numba_cache import drop_stale_caches as _drop_stale_caches

# before any kernel is loaded from Numba's cache (panelsim.numba_cache: a cache is checked
# against its own file only, not against the callees it compiled in)
_drop_stale_caches(_Path(__file__).resolve().parent)

import sys as _sys

from . import io  # noqa: F401  (panelsim.io.write_dataset etc.)
from .flow import kernels

# ``import panelsim.kernels`` and ``from panelsim.kernels import ...`` keep working (the kernels
# live in panelsim.flow.kernels)
_sys.modules[__name__ + ".kernels"] = kernels
from .errors import NotConvergedError, ParameterError, SolverDivergenceError
from .params import Numerics
from .runs.cases import PrescribedCase, SwimmerCase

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
