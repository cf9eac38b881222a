"""``panelsim.kernels``: the panel and vortex kernels, which live in :mod:`panelsim.flow.kernels`.

This name stays for users' code; importing it gives the very module ``panelsim.flow.kernels``
(the same functions and the same Numba caches, not copies).
"""
import sys

from .flow import kernels as _kernels

sys.modules[__name__] = _kernels
