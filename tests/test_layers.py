"""The house's layers: which package may import which, and no circle between modules.

    hindsight.compiler  <  hindsight.backends  <  hindsight.runtime  <  hindsight.analysis
        <  hindsight.studio  <  hindsight

(`analysis` is what both editors show, Studio's and the language server's; the last is the command
line: the modules directly in hindsight/, and `hindsight.lsp`). A module may import its own
package and the packages below it, never one above. Imports inside functions count (they are how a
circle hides), and so does a module named in a string (a table of modules for
`importlib.import_module` counts as importing them). `python -m tests.test_layers` prints the graph's
size: modules, imports, upward imports and circles.
"""

from __future__ import annotations

import ast
import sys
from collections.abc import Iterator
from pathlib import Path

from hindsight.backends.verifier.scc import strongly_connected_components

ROOT = Path(__file__).resolve().parent.parent
LAYERS = (
    "hindsight.compiler",
    "hindsight.backends",
    "hindsight.runtime",
    "hindsight.analysis",
    "hindsight.studio",
    "hindsight",
)


def _modules() -> dict[str, Path]:
    found: dict[str, Path] = {}
    for path in sorted((ROOT / "hindsight").rglob("*.py")):
        parts = path.relative_to(ROOT).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        found[name] = path
    return found


def _imported(tree: ast.AST, module: str, is_package: bool) -> Iterator[str]:
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = module.split(".")
                base = base[: len(base) - node.level + (1 if is_package else 0)]
                prefix = ".".join(base + ([node.module] if node.module else []))
            else:
                prefix = node.module or ""
            yield prefix
            for alias in node.names:
                yield f"{prefix}.{alias.name}"
        elif isinstance(node, ast.Constant) and isinstance(node.value, str) and "." in node.value:
            yield node.value  # a module named in a string: what importlib.import_module loads


def import_graph() -> dict[str, set[str]]:
    """Each project module and the project modules it imports (anywhere in its body)."""
    modules = _modules()
    graph: dict[str, set[str]] = {}
    for name, path in modules.items():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        targets = {t for t in _imported(tree, name, path.name == "__init__.py") if t in modules}
        # a package's __init__ runs before any of its modules anyway: that is no edge of the design
        graph[name] = {t for t in targets if t != name and not name.startswith(t + ".")}
    return graph


def _layer(module: str) -> int:
    return next(i for i, layer in enumerate(LAYERS) if module == layer or module.startswith(layer + "."))


def upward_imports(graph: dict[str, set[str]]) -> list[tuple[str, str]]:
    return sorted((a, b) for a, targets in graph.items() for b in targets if _layer(b) > _layer(a))


def circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (the verifier's iterative Tarjan)."""
    names = sorted(graph)
    position = {name: i for i, name in enumerate(names)}
    successors = [[position[child] for child in sorted(graph[name])] for name in names]
    components = strongly_connected_components(range(len(names)), successors.__getitem__)
    return sorted(sorted(names[i] for i in component) for component in components if len(component) > 1)


def test_no_module_imports_a_layer_above_its_own() -> None:
    assert upward_imports(import_graph()) == []


def test_no_import_circle_between_modules() -> None:
    assert circles(import_graph()) == []


def test_dynamic_imports_are_seen() -> None:
    tree = ast.parse("import importlib\nimportlib.import_module('hindsight.cli')\n")
    assert "hindsight.cli" in set(_imported(tree, "x", False))


if __name__ == "__main__":
    graph = import_graph()
    edges = sum(len(targets) for targets in graph.values())
    print(f"modules {len(graph)}, imports {edges}")
    print(f"upward imports {len(upward_imports(graph))}: {upward_imports(graph)}")
    print(f"circles {len(circles(graph))}: {circles(graph)}")
    sys.exit(0)
