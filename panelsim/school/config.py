"""A school from a YAML file (``panelsim school --config school.yaml``; docs/method.md §7).

The file is either a list of bodies or a mapping with ``bodies`` and optional ``wall_z``,
``gap_tolerance``, ``max_cycles``.  Each body is a mapping::

    - kind: swimmer            # or prescribed
      x0: 0.0                  # leading edge at t = 0, chords of body 0, relative to body 0
      z0: 0.0
      phase_deg: 0.0           # gait lag, degrees of the cycle
      mirror: false            # gait reflected about the chord line
      Li: 0.08                 # ... any field of SwimmerCase / PrescribedCase
      A_star: 0.5

Every error is a ParameterError naming the body by index and the key, e.g. ``bodies[1].Li`` or
``bodies[2].colour`` for an unknown key.
"""
from __future__ import annotations

import dataclasses

from ..errors import ParameterError
from ..runs.cases import PrescribedCase, SwimmerCase
from .simulate import SchoolCase, SchoolMember

KINDS = {"swimmer": SwimmerCase, "prescribed": PrescribedCase}
MEMBER_KEYS = ("x0", "z0", "phase_deg", "mirror")
SCHOOL_KEYS = ("bodies", "wall_z", "gap_tolerance", "max_cycles")


def school_from_dict(data) -> SchoolCase:
    """Build a :class:`SchoolCase` from parsed YAML (a list of bodies or a mapping)."""
    if isinstance(data, list):
        data = {"bodies": data}
    if data is None:
        raise ParameterError("config", None, "a list of bodies or a mapping with bodies (the "
                             "config is empty)")
    if not isinstance(data, dict):
        raise ParameterError("config", type(data).__name__, "a list of bodies or a mapping "
                             f"with keys {', '.join(SCHOOL_KEYS)}")
    for key in data:
        if key not in SCHOOL_KEYS:
            raise ParameterError(str(key), data[key], f"a key among {', '.join(SCHOOL_KEYS)}")
    bodies = data.get("bodies")
    if not isinstance(bodies, list) or not bodies:
        raise ParameterError("bodies", bodies, "a list of at least one body")
    members = [_member(k, b) for k, b in enumerate(bodies)]
    kw = {k: data[k] for k in ("wall_z", "gap_tolerance", "max_cycles") if k in data}
    return SchoolCase(bodies=members, **kw)


def _member(k, body):
    where = f"bodies[{k}]"
    if not isinstance(body, dict):
        raise ParameterError(where, body, "a mapping of case fields")
    kind = body.get("kind", "swimmer")
    if kind not in KINDS:
        raise ParameterError(f"{where}.kind", kind, " or ".join(map(repr, KINDS)))
    cls = KINDS[kind]
    fields = {f.name for f in dataclasses.fields(cls)}
    case_kw, member_kw = {}, {}
    for key, value in body.items():
        if key == "kind":
            continue
        if key in MEMBER_KEYS:
            member_kw[key] = value
        elif key in fields:
            case_kw[key] = value
        else:
            raise ParameterError(f"{where}.{key}", value,
                                 f"a field of {cls.__name__} or one of {', '.join(MEMBER_KEYS)}")
    try:
        return SchoolMember(cls(**case_kw), **member_kw)
    except ParameterError as exc:
        raise ParameterError(f"{where}.{exc.name}", exc.value, exc.allowed) from None


def load_school_config(path) -> SchoolCase:
    """Read a YAML school file (see the module docstring) with panelsim's YAML loader
    (panelsim.yaml_loader: 1e-4 is a number, a duplicate key is an error)."""
    import yaml

    from ..yaml_loader import one_line, read_yaml

    try:
        data = read_yaml(path)
    except OSError as exc:
        raise ParameterError("config", str(path), f"a readable YAML file ({exc.strerror or exc})"
                             ) from None
    except yaml.YAMLError as exc:
        raise ParameterError("config", str(path), f"a valid YAML file ({one_line(exc)})"
                             ) from None
    if data is None:
        raise ParameterError("config", str(path), "a YAML file with a list of bodies or a "
                             "mapping with bodies (the file is empty)")
    return school_from_dict(data)
