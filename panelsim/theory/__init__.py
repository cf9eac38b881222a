"""Analytic references the code is verified against (nothing here uses the solver):
Theodorsen, Garrick and Wagner's linear theory (:mod:`.linear`), Theodorsen's typical section with
a pitch spring and a free heave (:mod:`.typical_section`) and the exact flow about a Van de Vooren
airfoil (:mod:`.vandevooren`)."""
from .linear import *  # noqa: F401,F403  (the names of linear.__all__)
from .linear import __all__ as _linear_all
from .typical_section import (  # noqa: F401
    SectionPower,
    SectionResponse,
    added_heave_mass,
    added_pitch_inertia,
    divergence_stiffness,
    free_heave_response,
    pitch_spring_response,
    section_power,
    section_response,
)
from .typical_section import __all__ as _ts_all

__all__ = list(_linear_all) + list(_ts_all)
