"""Several bodies in one fluid (docs/method.md §7): the school case and its run
(:mod:`.simulate`), its bodies (:mod:`.bodies`), the coupled solve of all bodies
(:mod:`.multibody`, :mod:`.coupled_solve`, :mod:`.kernels`), the wakes' mutual rollup
(:mod:`.rollup`, :mod:`.wakes`, :mod:`.cross`), the output (:mod:`.output`) and the YAML
config (:mod:`.config`)."""
from .simulate import SchoolCase, SchoolMember, simulate_school

__all__ = ["SchoolCase", "SchoolMember", "simulate_school"]
