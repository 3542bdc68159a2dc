"""The top of the house: no hidden circle through hindsight/cli.py, one synthesis service.

hindsight/cli.py names its subcommand modules in a table (strings that importlib loads); none of them,
nor hindsight/common.py, imports cli.py back. `synth`, `run` and the re-synthesis during a run solve
through `backends.synthesis.synthesize_verified`, not through their own solve -> verify -> explain.
"""

from __future__ import annotations

import ast
from pathlib import Path

from hindsight import cli

REPO = Path(__file__).resolve().parent.parent


def imported(path: Path) -> set[str]:
    """Return every module a file imports, anywhere in its body, or names in a string."""
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
            names.update(f"{node.module}.{alias.name}" for alias in node.names)
        elif isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.Constant) and isinstance(node.value, str):
            names.add(node.value)
    return names


def test_no_module_below_the_entry_point_imports_cli() -> None:
    offenders = [
        path.name
        for path in sorted((REPO / "hindsight").glob("*.py"))
        if path.name not in ("cli.py", "__main__.py") and "hindsight.cli" in imported(path)
    ]
    assert not offenders, f"these import hindsight/cli.py back: {offenders}"


def test_common_imports_no_command_module() -> None:
    commands = {entry.module for entry in cli.COMMANDS}
    assert not commands & imported(REPO / "hindsight" / "common.py")


def test_every_subcommand_module_exists_and_has_its_two_functions() -> None:
    for entry in cli.COMMANDS:
        module = cli.command_module(entry)
        assert callable(module.add_parser) and callable(module.run), entry.name


def test_synthesis_goes_through_one_service() -> None:
    for relative in (
        "hindsight/synth_command.py",
        "hindsight/run_command.py",
        "hindsight/runtime/resynthesizer.py",
    ):
        names = imported(REPO / relative)
        assert "hindsight.backends.synthesis.synthesize_verified" in names, relative
        assert "hindsight.backends.solver.solve" not in names, f"{relative} calls the solver itself"
        assert "hindsight.backends.diagnosis_report.explain_unrealizable" not in names, relative
