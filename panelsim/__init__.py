"""panelsim: unsteady 2-D boundary-element method for self-propelled pitching swimmers.

The public names below load their subpackage on first use (PEP 562), so that ``import panelsim``
and a job that needs one part of the code do not pay for the rest (xarray, SciPy, Numba's
kernels of the school...). Layout and layering: docs/method.md, "Layout".
"""
from pathlib import Path as _Path

from ._version import __version__
from .errors import BoundaryLayerError, NotConvergedError, ParameterError, SolverDivergenceError
from .numba_cache import install as _install_numba_cache

# before any kernel is decorated: Numba's cache folders of panelsim's kernels are named by a
# digest of the sources read now (panelsim.numba_cache), so a cache of other sources is never found
_install_numba_cache(_Path(__file__).resolve().parent)

#: public name -> the module that defines it
_LAZY = {
    "Numerics": "params",
    "PrescribedCase": "runs.cases", "SwimmerCase": "runs.cases",
    "simulate_prescribed": "runs.prescribed", "steady_solve": "runs.prescribed",
    "simulate": "runs.swimmer",
    "SchoolCase": "school.simulate", "SchoolMember": "school.simulate",
    "simulate_school": "school.simulate",
    "thwaites": "flow.boundary_layer",
}

__all__ = [
    "__version__", "ParameterError", "SolverDivergenceError", "NotConvergedError",
    "BoundaryLayerError",
    "Numerics", "PrescribedCase", "SwimmerCase",
    "simulate_prescribed", "steady_solve", "simulate",
    "SchoolCase", "SchoolMember", "simulate_school", "thwaites",
]


def __getattr__(name):
    import importlib

    if name in _LAZY:
        value = getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
        globals()[name] = value        # later look-ups skip this function
        return value
    if name in ("io", "kernels", "theory", "school", "plotting"):
        # subpackages and modules users reach as attributes (panelsim.io.write_dataset, ...)
        target = {"plotting": "post.plotting"}.get(name, name)
        return importlib.import_module(f".{target}", __name__)
    raise AttributeError(f"module 'panelsim' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(__all__) | {"io", "kernels", "theory", "school"})
