"""Sweep definition for the reproduction workflow: config -> case table -> gathered dataset.

The workflow's ``config.yaml`` holds *named sweep blocks*; each block maps parameter names to
lists of values. The cases of a block are the Cartesian product of its lists, the study is the
union of the blocks, deduplicated by case id (a case that appears in two blocks runs once and
remembers both block names).

Case ids have a fixed format, so that file names carry no float noise and can be parsed back::

    Li0.040_f1.00_DC0.50_A0.50            (N = 150, N_step = 150, the defaults)
    Li0.080_f1.00_DC0.50_A0.50_N300_S150  (suffix only when N or N_step differ from the defaults)

Configuration checking (:func:`effective_config`) happens in two stages, both before any job runs:
the JSON Schema (``workflow/schemas/config.schema.yaml``: structure, unknown keys, empty lists,
types, ranges) and then every case is built as a :class:`panelsim.params.SwimmerCase`, whose checks
use :data:`panelsim.params.RANGES` -- the one table of allowed ranges. Either stage raises
:class:`ConfigError` with a one-line message naming the key and the allowed values.
"""
from __future__ import annotations

import copy
import dataclasses
import itertools
import json
import logging
import math
import os
import re
from collections.abc import Iterable, Mapping
from pathlib import Path

import numpy as np

from .errors import ParameterError
from .params import RANGES, SwimmerCase, describe_range

log = logging.getLogger("panelsim")

__all__ = [
    "ConfigError", "SWEEP_KEYS", "NUMERICS_KEYS", "CASE_ID_PATTERN", "DEFAULT_N", "DEFAULT_N_STEP",
    "case_id", "parse_case_id", "expand_block", "case_table", "effective_config", "apply_preset",
    "validate_schema", "load_schema", "swimmer_case", "gather", "read_case_scalars",
]

_FIELDS = {f.name: f for f in dataclasses.fields(SwimmerCase)}
DEFAULT_N = _FIELDS["N"].default
DEFAULT_N_STEP = _FIELDS["N_step"].default

#: parameters a sweep block may vary (lists of values)
SWEEP_KEYS = ("Li", "A_star", "DC", "f", "N", "N_step")
#: numerical settings of the config's ``numerics`` section, passed to every SwimmerCase
NUMERICS_KEYS = ("N", "N_step", "tolerance", "max_cycles", "steady_cycles", "min_cycles", "u0", "wake_method", "freeze_distance",
                 "delta", "te_panel_factor", "collocation_inset", "rollup")

# digits in the id: Li 3 decimals, f, DC, A* 2 decimals
_ID_FORMAT = "Li{Li:.3f}_f{f:.2f}_DC{DC:.2f}_A{A_star:.2f}"
_NUM = r"[0-9]+\.[0-9]+"
#: regular expression of a case id (used for Snakemake's wildcard_constraints)
CASE_ID_PATTERN = (rf"Li{_NUM}_f{_NUM}_DC{_NUM}_A{_NUM}(?:_N[0-9]+_S[0-9]+)?")
_ID_RE = re.compile(rf"^Li(?P<Li>{_NUM})_f(?P<f>{_NUM})_DC(?P<DC>{_NUM})_A(?P<A_star>{_NUM})"
                    r"(?:_N(?P<N>[0-9]+)_S(?P<N_step>[0-9]+))?$")


class ConfigError(ValueError):
    """The workflow configuration is invalid. The message names the key and the allowed values."""


# --------------------------------------------------------------------------------------------
# case ids
# --------------------------------------------------------------------------------------------
def case_id(Li, f, DC, A_star, N=DEFAULT_N, N_step=DEFAULT_N_STEP) -> str:
    """Stable, readable id of a case, e.g. ``Li0.040_f1.00_DC0.50_A0.50``.

    The ``_N{N}_S{N_step}`` suffix is added only when N or N_step differ from the SwimmerCase
    defaults (150, 150). Raises ConfigError when a value has more digits than the id shows
    (two different cases must never share a file name).
    """
    vals = {"Li": float(Li), "f": float(f), "DC": float(DC), "A_star": float(A_star)}
    cid = _ID_FORMAT.format(**vals)
    N, N_step = int(N), int(N_step)
    if (N, N_step) != (DEFAULT_N, DEFAULT_N_STEP):
        cid += f"_N{N}_S{N_step}"
    back = parse_case_id(cid)
    for name, v in vals.items():
        if not math.isclose(back[name], v, rel_tol=0.0, abs_tol=1e-9):
            digits = 3 if name == "Li" else 2
            raise ConfigError(f"config value {name}={v!r} has more digits than a case id keeps "
                              f"(allowed: at most {digits} decimals)")
    return cid


def parse_case_id(cid: str) -> dict:
    """Inverse of :func:`case_id`: ``{'Li', 'f', 'DC', 'A_star', 'N', 'N_step'}``."""
    m = _ID_RE.match(cid)
    if m is None:
        raise ValueError(f"not a case id: {cid!r} (expected e.g. 'Li0.040_f1.00_DC0.50_A0.50')")
    d = m.groupdict()
    out = {k: float(d[k]) for k in ("Li", "f", "DC", "A_star")}
    out["N"] = int(d["N"]) if d["N"] is not None else DEFAULT_N
    out["N_step"] = int(d["N_step"]) if d["N_step"] is not None else DEFAULT_N_STEP
    return out


# --------------------------------------------------------------------------------------------
# schema, presets, range checks
# --------------------------------------------------------------------------------------------
def default_schema_path() -> Path:
    return Path(__file__).resolve().parent.parent / "workflow" / "schemas" / "config.schema.yaml"


def load_schema(path=None) -> dict:
    import yaml
    with open(path or default_schema_path()) as fh:
        return yaml.safe_load(fh)


def _key_path(path: Iterable) -> str:
    out = ""
    for p in path:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out or "<top level>"


def _allowed_from_schema(sub: Mapping) -> str:
    """A short human description of what a (sub)schema allows."""
    if not isinstance(sub, Mapping):
        return ""
    parts = []
    if "enum" in sub:
        parts.append("one of " + ", ".join(repr(v) for v in sub["enum"]))
    if sub.get("type") == "array":
        items = sub.get("items", {})
        inner = _allowed_from_schema(items)
        parts.append("a non-empty list" + (f" of {inner}" if inner else ""))
    lo = sub.get("minimum", sub.get("exclusiveMinimum"))
    hi = sub.get("maximum", sub.get("exclusiveMaximum"))
    if lo is not None or hi is not None:
        left = "[" if "minimum" in sub else "("
        right = "]" if "maximum" in sub else ")"
        kind = "integers" if sub.get("type") == "integer" else "numbers"
        rng = f"{kind} in {left}{lo if lo is not None else '-inf'}, {hi if hi is not None else 'inf'}{right}"
        if sub.get("multipleOf"):
            rng += f", multiples of {sub['multipleOf']}"
        parts.append(rng)
    elif sub.get("type") in ("integer", "number", "string", "boolean") and not parts:
        parts.append(sub["type"])
    if "properties" in sub and sub.get("additionalProperties") is False:
        parts.append("keys " + ", ".join(sub["properties"]))
    if "description" in sub and not parts:
        parts.append(sub["description"])
    return "; ".join(parts)


def _validator(schema, set_default):
    import jsonschema
    cls = jsonschema.validators.validator_for(schema)
    if set_default:
        validate_properties = cls.VALIDATORS["properties"]

        def set_defaults(validator, properties, instance, sch):
            if isinstance(instance, dict):
                for prop, sub in properties.items():
                    if isinstance(sub, Mapping) and "default" in sub:
                        instance.setdefault(prop, copy.deepcopy(sub["default"]))
            yield from validate_properties(validator, properties, instance, sch)

        cls = jsonschema.validators.extend(cls, {"properties": set_defaults})
    return cls(schema)


def validate_schema(config: dict, schema: dict | None = None, set_default=True) -> dict:
    """Validate ``config`` in place against the JSON Schema (filling defaults); raise ConfigError.

    The message names the offending key (dotted path) and what the schema allows there.
    """
    schema = schema if schema is not None else load_schema()
    errors = sorted(_validator(schema, set_default).iter_errors(config),
                    key=lambda e: (len(e.absolute_path), list(map(str, e.absolute_path))))
    if errors:
        msgs = []
        for e in errors[:5]:
            key = _key_path(e.absolute_path)
            if e.validator == "additionalProperties":
                extra = sorted(set(e.instance) - set(e.schema.get("properties", {})))
                allowed = ", ".join(e.schema.get("properties", {}))
                msgs.append(f"config key {key}: unknown key(s) {', '.join(map(repr, extra))}; "
                            f"allowed keys: {allowed}")
            else:
                allowed = _allowed_from_schema(e.schema)
                msgs.append(f"config key {key}: {e.message}" + (f"; allowed: {allowed}" if allowed else ""))
        more = f" (and {len(errors) - 5} more)" if len(errors) > 5 else ""
        raise ConfigError("invalid workflow config: " + " | ".join(msgs) + more)
    return config


def _merge(base: dict, over: Mapping) -> dict:
    out = copy.deepcopy(base)
    for k, v in over.items():
        if k == "description":
            continue
        if isinstance(v, Mapping) and isinstance(out.get(k), Mapping) and k == "numerics":
            out[k] = {**out[k], **copy.deepcopy(dict(v))}
        else:
            out[k] = copy.deepcopy(v)
    return out


def apply_preset(config: dict) -> dict:
    """Return the effective config for ``config['preset']``.

    ``preset: full`` (or no preset) is the config as written. Any other name must be a key of
    ``config['presets']``; its entries replace the top-level ones, except ``numerics``, which is
    merged key by key (so a preset says only what it changes).
    """
    name = config.get("preset", "full")
    presets = config.get("presets", {}) or {}
    if name in (None, "", "full"):
        out = copy.deepcopy(config)
    elif name in presets:
        out = _merge(config, presets[name])
    else:
        raise ConfigError(f"config key preset: unknown preset {name!r}; allowed: "
                          + ", ".join(["full", *presets]))
    out["preset"] = name or "full"
    return out


def swimmer_case(params: Mapping, numerics: Mapping) -> SwimmerCase:
    """SwimmerCase for one row of the case table (the row's N/N_step win over numerics)."""
    kw = {k: numerics[k] for k in NUMERICS_KEYS if k in numerics}
    kw.update({k: params[k] for k in SWEEP_KEYS if k in params})
    kw["N"], kw["N_step"] = int(kw.get("N", DEFAULT_N)), int(kw.get("N_step", DEFAULT_N_STEP))
    return SwimmerCase(**kw)


def _allowed_for(name):
    if name in RANGES:
        return f"{describe_range(name)} ({RANGES[name][4]})"
    if name == "N":
        return "even integers >= 8"
    return "see panelsim.params"


def check_ranges(config: dict) -> None:
    """Check every sweep value and numerical setting against panelsim.params (RANGES)."""
    from .params import check_panel_count, check_range
    for bname, block in config["sweeps"].items():
        for key in SWEEP_KEYS:
            for i, v in enumerate(block.get(key, [])):
                try:
                    check_panel_count(v) if key == "N" else check_range(key, v)
                except ParameterError:
                    raise ConfigError(f"config key sweeps.{bname}.{key}[{i}]: value {v!r} not "
                                      f"allowed; allowed: {_allowed_for(key)}") from None
    num = config.get("numerics", {})
    try:
        swimmer_case({"Li": 0.08, "A_star": 0.5, "DC": 0.5, "f": 1.0}, num)
    except ParameterError as e:
        raise ConfigError(f"config key numerics.{e.name}: value {e.value!r} not allowed; "
                          f"allowed: {e.allowed}") from None


def effective_config(config: dict, schema: dict | None = None) -> dict:
    """Validate the raw config, apply its preset, fill defaults, check ranges. Raise ConfigError."""
    schema = schema if schema is not None else load_schema()
    validate_schema(copy.deepcopy(config), schema, set_default=False)
    eff = apply_preset(config)
    validate_schema(eff, schema, set_default=True)
    check_ranges(eff)
    table = case_table(eff)   # builds every SwimmerCase: any remaining ParameterError surfaces
    if not table:
        raise ConfigError("config key sweeps: no cases; allowed: at least one block with values")
    return eff


# --------------------------------------------------------------------------------------------
# case table
# --------------------------------------------------------------------------------------------
def expand_block(block: Mapping, numerics: Mapping | None = None) -> list[dict]:
    """Cartesian product of one sweep block -> list of case parameter dicts."""
    numerics = numerics or {}
    keys = [k for k in SWEEP_KEYS if k in block]
    for k in ("N", "N_step"):
        if k not in block:
            keys.append(k)
    lists = [block[k] if k in block else [numerics.get(k, _FIELDS[k].default)] for k in keys]
    rows = []
    for combo in itertools.product(*lists):
        row = dict(zip(keys, combo))
        row = {"Li": float(row["Li"]), "f": float(row["f"]), "DC": float(row["DC"]),
               "A_star": float(row["A_star"]), "N": int(row["N"]), "N_step": int(row["N_step"])}
        rows.append(row)
    return rows


def case_table(config: Mapping) -> dict[str, dict]:
    """Ordered ``{case_id: params}`` for the union of all sweep blocks of ``config``.

    ``params`` holds Li, f, DC, A_star, N, N_step and ``blocks`` (names of the blocks that contain
    the case). Every case is built as a SwimmerCase with the config's numerics, so a parameter
    outside panelsim.params.RANGES raises ConfigError naming the block and key.
    """
    numerics = config.get("numerics", {}) or {}
    table: dict[str, dict] = {}
    for bname, block in config["sweeps"].items():
        for row in expand_block(block, numerics):
            try:
                swimmer_case(row, numerics)
            except ParameterError as e:
                where = f"sweeps.{bname}.{e.name}" if e.name in SWEEP_KEYS else f"numerics.{e.name}"
                raise ConfigError(f"config key {where}: value {e.value!r} not allowed; "
                                  f"allowed: {e.allowed}") from None
            try:
                cid = case_id(**row)
            except ConfigError as e:
                raise ConfigError(f"config key sweeps.{bname}: {e}") from None
            if cid in table:
                table[cid]["blocks"].append(bname)
            else:
                table[cid] = {**row, "blocks": [bname]}
    return table


# --------------------------------------------------------------------------------------------
# gather
# --------------------------------------------------------------------------------------------
#: inputs kept as (case,) coordinates of the gathered dataset
COORD_KEYS = ("Li", "A_star", "DC", "f", "N", "N_step", "m_star", "S_wp", "chord", "thickness", "rho")


def read_case_scalars(path) -> tuple[dict, dict, dict]:
    """Scalars of one per-case file: (values, variable attrs, global attrs).

    Every 0-d data variable and 0-d coordinate is kept; time series and per-cycle arrays dropped.
    """
    import xarray as xr
    with xr.open_dataset(path) as ds:
        vals, attrs = {}, {}
        for name, var in {**ds.coords, **ds.data_vars}.items():
            if var.ndim == 0:
                v = var.values[()]
                vals[name] = v.decode() if isinstance(v, bytes) else v
                attrs[name] = dict(var.attrs)
        return vals, attrs, dict(ds.attrs)


def gather(paths: Iterable, case_ids: Iterable[str] | None = None,
           blocks: Mapping[str, Iterable[str]] | None = None):
    """Per-case netCDF files -> one xarray.Dataset along ``case``.

    Coordinates: ``case`` (the case ids, from ``case_ids`` or the file names), Li, A_star, DC, f, N,
    N_step (and m_star, S_wp, chord, rho when present). Data variables: every scalar result of the
    files (time series dropped), plus ``wall_time`` and ``case_json`` from the file attributes and,
    if ``blocks`` is given, ``blocks`` (comma-separated block names). Unconverged and failed cases
    are kept: ``converged`` and ``status_code`` (0 converged, 1 not converged, 2 failed) flag them.
    A variable missing from some file is NaN there.
    """
    import xarray as xr
    paths = [Path(p) for p in paths]
    ids = list(case_ids) if case_ids is not None else [p.name[:-3] if p.name.endswith(".nc")
                                                       else p.stem for p in paths]
    if len(ids) != len(paths):
        raise ValueError("case_ids and paths differ in length")
    rows, var_attrs, first_global = [], {}, None
    for p in paths:
        vals, attrs, gattrs = read_case_scalars(p)
        for k, a in attrs.items():
            var_attrs.setdefault(k, a)
        vals.setdefault("wall_time", gattrs.get("wall_time", np.nan))
        vals.setdefault("case_json", gattrs.get("case_json", ""))
        vals.setdefault("status_message", str(gattrs.get("status", "")))
        rows.append(vals)
        first_global = first_global or gattrs
    names = []
    for r in rows:
        for k in r:
            if k not in names:
                names.append(k)
    data = {}
    for name in names:
        col = [r.get(name, None) for r in rows]
        if all(isinstance(v, str) or v is None for v in col):
            arr = np.array(["" if v is None else v for v in col], dtype=object)
        else:
            num = [np.nan if v is None else v for v in col]
            arr = np.asarray(num)
            if arr.dtype == object:
                arr = np.asarray([float(v) for v in num])
            if any(v is None for v in col) and arr.dtype.kind in "iub":
                arr = arr.astype(float)
        data[name] = arr
    coords = {"case": ("case", np.array(ids, dtype=object))}
    for k in COORD_KEYS:
        if k in data:
            coords[k] = ("case", data.pop(k), var_attrs.get(k, {}))
    # cases whose file lacks an input coordinate: take it from the id
    for k in ("Li", "A_star", "DC", "f", "N", "N_step"):
        if k not in coords:
            coords[k] = ("case", np.array([parse_case_id(c)[k] for c in ids]))
    data_vars = {k: ("case", v, var_attrs.get(k, {})) for k, v in data.items()}
    if blocks is not None:
        data_vars["blocks"] = ("case", np.array([",".join(blocks.get(c, [])) for c in ids], dtype=object),
                               {"long_name": "sweep blocks (config.yaml) containing the case"})
    ds = xr.Dataset(data_vars, coords=coords)
    ds["case"].attrs["long_name"] = "case id"
    if "wall_time" in ds:
        ds["wall_time"].attrs.setdefault("units", "s")
        ds["wall_time"].attrs.setdefault("long_name", "wall-clock time of the case run")
    if "case_json" in ds:
        ds["case_json"].attrs.setdefault("long_name", "full case configuration (JSON)")
    if "status_message" in ds:
        ds["status_message"].attrs.setdefault("long_name", "run status (per-case attribute 'status')")
    status = ds["status_code"].values if "status_code" in ds else None
    n = len(ids)
    ds.attrs.update({
        "Conventions": "CF-1.8",
        "title": "panelsim sweep: scalar results of every case (Akoz & Moored 2018 reproduction)",
        "source": (first_global or {}).get("source", "panelsim"),
        "references": "Akoz, E. & Moored, K. W. 2018, J. Fluid Mech. 834, 149-172",
        "n_cases": n,
    })
    if status is not None:
        st = np.asarray(status, dtype=float)
        ds.attrs["n_converged"] = int(np.sum(st == 0))
        ds.attrs["not_converged_cases"] = ",".join(c for c, s in zip(ids, st) if s == 1)
        ds.attrs["failed_cases"] = ",".join(c for c, s in zip(ids, st) if s == 2 or not np.isfinite(s))
    return ds


def status_summary(ds) -> str:
    """One paragraph: how many cases converged; which did not; which failed."""
    n = ds.sizes.get("case", 0)
    nc = ds.attrs.get("n_converged", "?")
    out = [f"{nc} of {n} cases converged"]
    if ds.attrs.get("not_converged_cases"):
        out.append("not converged (kept, flagged status_code=1, left out of fits): "
                   + ds.attrs["not_converged_cases"].replace(",", ", "))
    if ds.attrs.get("failed_cases"):
        out.append("failed (status_code=2, left out of fits): "
                   + ds.attrs["failed_cases"].replace(",", ", "))
    return "; ".join(out)


def write_netcdf(ds, path) -> None:
    """Atomic netCDF write (panelsim.io.write_dataset when available)."""
    try:
        from .io import write_dataset
    except ImportError:  # pragma: no cover - io lands with the swimmer issue
        write_dataset = None
    if write_dataset is not None:
        write_dataset(ds, path)
        return
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        ds.to_netcdf(tmp)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def case_json(params: Mapping, numerics: Mapping) -> str:
    return json.dumps(swimmer_case(params, numerics).as_dict(), sort_keys=True)
