"""The one YAML loader of panelsim: school configs (``panelsim school --config``), the workflow
config's schema and command-line scalars (panelsim.study.config), and whatever else reads YAML.

PyYAML implements YAML 1.1, which reads ``1e-4`` and ``1e3`` (no dot, or no exponent sign) as
strings; YAML 1.2, and every user, reads them as numbers. :class:`Loader` resolves them as floats
(YAML 1.2's float rule). A key given twice in one mapping is an error (PyYAML lets the last one
win silently); keys merged in with ``<<`` may still be overridden.

Snakemake reads ``config.yaml`` and ``--configfile`` with its own loader, so a workflow config
can still hold the strings; panelsim.study.config resolves those where the schema wants a number
(:func:`is_yaml12_float`).
"""
from __future__ import annotations

import re

import yaml

__all__ = ["Loader", "YAML12_FLOAT", "is_yaml12_float", "load_yaml", "read_yaml"]

#: a float of YAML 1.2's core schema with an exponent, which YAML 1.1 reads as a string when it
#: has no dot or no exponent sign: 1e-4, 1e3, 2.5E4, -.5e+1 (the other floats both read alike)
YAML12_FLOAT = re.compile(r"^[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)[eE][-+]?[0-9]+$")


def is_yaml12_float(text) -> bool:
    """True if ``text`` (a str) is a float that YAML 1.2 reads as a number, YAML 1.1 as a string."""
    return isinstance(text, str) and YAML12_FLOAT.match(text) is not None


class Loader(yaml.SafeLoader):
    """SafeLoader with YAML 1.2 exponent floats and duplicate keys refused."""

    def construct_mapping(self, node, deep=False):
        if isinstance(node, yaml.MappingNode):
            seen = set()
            for key_node, _ in node.value:
                if key_node.tag == "tag:yaml.org,2002:merge":
                    continue
                key = self.construct_object(key_node, deep=True)
                try:
                    duplicate = key in seen
                except TypeError:          # an unhashable key: SafeConstructor reports it
                    break
                if duplicate:
                    raise yaml.constructor.ConstructorError(
                        "while constructing a mapping", node.start_mark,
                        f"found duplicate key {key!r}", key_node.start_mark)
                seen.add(key)
        return super().construct_mapping(node, deep)


Loader.add_implicit_resolver("tag:yaml.org,2002:float", YAML12_FLOAT, list("-+.0123456789"))


def load_yaml(stream):
    """Parse YAML text, bytes (UTF-8 or UTF-16 by their BOM) or a file object with
    :class:`Loader`. Raises ``yaml.YAMLError``, also for an integer too long to convert."""
    try:
        return yaml.load(stream, Loader=Loader)   # noqa: S506 -- Loader is a SafeLoader
    except ValueError as exc:   # int('1' * 5000): Python's limit on integer digits
        raise yaml.YAMLError(" ".join(str(exc).split())) from None


def read_yaml(path):
    """The YAML file at ``path`` (see :func:`load_yaml`); raises OSError or ``yaml.YAMLError``."""
    with open(path, "rb") as fh:
        return load_yaml(fh.read())


def one_line(exc) -> str:
    """A YAML error in one line: what is wrong and where (line, column)."""
    if isinstance(exc, yaml.MarkedYAMLError) and exc.problem:
        mark = exc.problem_mark
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        return f"{exc.problem}{where}"
    return " ".join(str(exc).split()) or type(exc).__name__
