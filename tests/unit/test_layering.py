"""The package's layering (docs/method.md, "Layout"): every import arrow between panelsim's modules
points down the layers, and the import graph has no cycle.

The graph is read from the sources with ``ast``, imports inside functions included: a lazy import
is an arrow like any other.
"""
import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[2] / "panelsim"

#: lowest first; a module may import from its own folder (without cycles) and from lower layers
LAYERS = (
    ("_version", "errors", "numba_cache", "yaml_loader"),
    ("params",),
    ("io",),
    ("theory",),
    ("body",),
    ("motion",),
    ("flow",),
    ("dynamics",),
    ("runs",),
    ("school",),
    ("study",),
    ("post",),
    ("cli", "kernels"),        # kernels: the old name of panelsim.flow.kernels
    ("__main__", ""),          # "" is panelsim/__init__.py, the public API
)
RANK = {part: rank for rank, parts in enumerate(LAYERS) for part in parts}
MAX_TOP_LEVEL_MODULES = 12


def _modules(package=PACKAGE):
    """{dotted name relative to panelsim ('' for the package itself): path}"""
    out = {}
    for path in package.rglob("*.py"):
        parts = list(path.relative_to(package).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def import_graph(package=PACKAGE):
    """{module: set of the modules it imports}, names relative to panelsim."""
    mods = _modules(package)
    graph = {m: set() for m in mods}
    for mod, path in mods.items():
        parent = mod.split(".") if path.name == "__init__.py" else mod.split(".")[:-1]
        parent = [p for p in parent if p]
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            targets = []
            if isinstance(node, ast.ImportFrom):
                if node.level:
                    base = parent[: len(parent) - (node.level - 1)]
                    target = ".".join(base + ([node.module] if node.module else []))
                elif node.module and (node.module == "panelsim" or node.module.startswith("panelsim.")):
                    target = node.module[len("panelsim."):] if node.module != "panelsim" else ""
                else:
                    continue
                for alias in node.names:
                    sub = f"{target}.{alias.name}".strip(".")
                    targets.append(sub if sub in mods else target)
            elif isinstance(node, ast.Import):
                targets = [a.name[len("panelsim."):] for a in node.names
                           if a.name.startswith("panelsim.")]
                targets += ["" for a in node.names if a.name == "panelsim"]
            for t in targets:
                if t in mods and t != mod:
                    graph[mod].add(t)
    return graph


def _layer(mod):
    return mod.split(".")[0]


def test_every_module_has_a_layer_and_few_stay_at_the_top():
    mods = _modules()
    unplaced = sorted({_layer(m) for m in mods} - set(RANK))
    assert not unplaced, f"modules or folders without a layer in LAYERS: {unplaced}"
    top = sorted(m for m, p in mods.items() if "." not in m and m and p.name != "__init__.py")
    assert len(top) <= MAX_TOP_LEVEL_MODULES, top


def test_imports_point_down_the_layers():
    upward = []
    for mod, targets in import_graph().items():
        for t in targets:
            same_folder = bool(mod) and _layer(mod) == _layer(t)
            if not same_folder and not RANK[_layer(t)] < RANK[_layer(mod)]:
                upward.append(f"panelsim.{mod} -> panelsim.{t}")
    assert not upward, "imports that do not point down the layers:\n" + "\n".join(sorted(upward))


def test_no_import_cycles():
    graph = import_graph()
    state, cycles = {}, []

    def visit(v, stack):
        state[v] = "open"
        stack.append(v)
        for w in sorted(graph[v]):
            if state.get(w) == "open":
                cycles.append(" -> ".join(stack[stack.index(w):] + [w]))
            elif w not in state:
                visit(w, stack)
        stack.pop()
        state[v] = "done"

    for v in sorted(graph):
        if v not in state:
            visit(v, [])
    assert not cycles, "import cycles:\n" + "\n".join(cycles)


@pytest.mark.parametrize("source, expected", [
    ("from .b import x\n", {"a.b"}),
    ("def f():\n    from ..flow import kernels\n", {"flow.kernels"}),
])
def test_the_graph_sees_lazy_and_relative_imports(tmp_path, source, expected):
    # the checker itself: a lazy import and a relative import are arrows
    pkg = tmp_path / "panelsim"
    (pkg / "a").mkdir(parents=True)
    (pkg / "flow").mkdir()
    for p in ("__init__.py", "a/__init__.py", "a/b.py", "flow/__init__.py", "flow/kernels.py"):
        (pkg / p).write_text("")
    (pkg / "a" / "c.py").write_text(source)
    assert import_graph(pkg)["a.c"] == expected
