"""The package's layers (README, "What is in it"): each part imports only the parts below it.

The imports are read from the source (every ``import`` statement, those inside functions
included), so that a lazy import cannot hide an upward dependency or a cycle.
"""

import ast
from pathlib import Path

import tow_drake

PACKAGE = Path(tow_drake.__file__).parent

LAYERS = (
    # foundations (the private helpers with them)
    "_validation",
    "_compiled",
    "params",
    "signals",
    "ports",
    "simulation",
    "sysid",
    # models
    "vehicles",
    "cable",
    "guidance",
    "linearization",
    "control",
    "sea",
    # assembly
    "scenarios",
    # presentation and tools
    "io",
    "viz",
    "sweeps",
    "cli",
    "__init__",
)
"""Every top-level part of ``tow_drake``, lowest first: the README's table, row by row."""


def _part(module: str) -> str:
    """``tow_drake.cable.model`` -> ``cable``; ``tow_drake`` -> ``__init__``."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _imports(path: Path) -> set[str]:
    """The ``tow_drake`` modules ``path`` imports, anywhere in the file."""
    module = _module_name(path)
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:  # relative: resolve against this module's package
                anchor = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*anchor, base] if base else anchor)
            if base == "tow_drake":
                found.update(f"tow_drake.{alias.name}" for alias in node.names)
            else:
                found.add(base)
    return {name for name in found if name == "tow_drake" or name.startswith("tow_drake.")}


def _edges() -> list[tuple[str, str, str]]:
    """(importing part, imported part, file) for every import between two parts."""
    edges = []
    for path in sorted(PACKAGE.rglob("*.py")):
        source = _part(_module_name(path))
        for name in _imports(path):
            target = _part(name)
            if target != source:
                edges.append((source, target, str(path.relative_to(PACKAGE.parent))))
    return edges


def test_every_part_of_the_package_has_a_layer():
    parts = {_part(_module_name(path)) for path in PACKAGE.rglob("*.py")}
    assert parts == set(LAYERS), "a new part of tow_drake needs its place in LAYERS and the README"


def test_each_part_imports_only_parts_below_it():
    rank = {part: index for index, part in enumerate(LAYERS)}
    edges = _edges()
    assert len(edges) > 100  # the reader finds the imports (166 file-to-part edges)
    upward = [
        f"{file}: {source} imports {target}"
        for source, target, file in edges
        if rank[target] >= rank[source]
    ]
    assert not upward, "\n".join(upward)


def test_the_models_of_the_three_bodies_know_nothing_of_each_other():
    """The vehicles, the cable and the guidance meet only through parameters and ports."""
    bodies = {"vehicles", "cable", "guidance"}
    crossing = [
        f"{file}: {source} imports {target}"
        for source, target, file in _edges()
        if source in bodies and target in bodies
    ]
    assert not crossing, "\n".join(crossing)
