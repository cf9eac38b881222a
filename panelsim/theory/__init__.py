"""Analytic references the code is verified against (nothing here uses the solver):
Theodorsen, Garrick and Wagner's linear theory (:mod:`.linear`) and the exact flow about a
Van de Vooren airfoil (:mod:`.vandevooren`)."""
from .linear import *  # noqa: F401,F403  (the names of linear.__all__)
from .linear import __all__  # noqa: F401
