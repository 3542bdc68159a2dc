"""The registry of diagnostic codes (compiler/errorcodes.py) against the code that reports them.

Every code written in the source is registered; `Diagnostics` refuses an unregistered one; every
scenario code is shown by a broken scenario here (mission codes are shown by specs/errors/, checked
by tests/test_golden.py), and the two map warnings without an error spec by maps of their own; and
docs/cli.md's table lists exactly the registered codes.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

from hindsight.compiler import errorcodes
from hindsight.compiler.diagnostics import CompileError, Diagnostic, Diagnostics
from hindsight.compiler.errorcodes import REGISTRY, ErrorCode
from hindsight.compiler.ltlmop import codes as ltlmop_codes
from hindsight.compiler.pipeline import compile_source
from hindsight.compiler.source import Source, Span

REPO = Path(__file__).resolve().parent.parent


def written_codes() -> dict[str, str]:
    """Return each code string passed to `.error`, `.warning` or `Diagnostic(...)`, with where it is.

    An f-string code (`f"memory-needs-{kind}"`) is returned as a regular expression, marked by `re:`.
    """
    found: dict[str, str] = {}
    for path in sorted((REPO / "hindsight").rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if not isinstance(node, ast.Call):
                continue
            function = node.func
            name = function.attr if isinstance(function, ast.Attribute) else getattr(function, "id", "")
            position = {"error": 0, "warning": 0, "Diagnostic": 1}.get(name)
            if position is None or len(node.args) <= position:
                continue
            argument = node.args[position]
            where = f"{path.relative_to(REPO)}:{node.lineno}"
            if isinstance(argument, ast.Constant) and isinstance(argument.value, str):
                if re.fullmatch(r"[a-z][a-z0-9]*(-[a-z0-9]+)+", argument.value):
                    found[argument.value] = where
            elif isinstance(argument, ast.JoinedStr):
                pattern = "".join(
                    re.escape(part.value) if isinstance(part, ast.Constant) else "[a-z0-9-]+"
                    for part in argument.values
                )
                found[f"re:{pattern}"] = where
    return found


def test_codes_are_the_registry_constants_and_every_pattern_is_registered() -> None:
    written = written_codes()
    assert "re:memory\\-needs\\-[a-z0-9-]+" in written
    bare = [f"{where}: {code}" for code, where in sorted(written.items()) if not code.startswith("re:")]
    assert not bare, f"codes written as strings, not compiler/errorcodes.py's constants: {bare}"
    missing = []
    for code, where in sorted(written.items()):
        if not any(re.fullmatch(code[3:], registered) for registered in REGISTRY):
            missing.append(f"{where}: {code}")
    assert not missing, f"codes missing from compiler/errorcodes.py: {missing}"


def test_the_registry_is_well_formed() -> None:
    for code, entry in REGISTRY.items():
        assert entry.code == code and re.fullmatch(r"[a-z][a-z0-9]*(-[a-z0-9]+)+", code), code
        assert entry.description and not entry.description.endswith("."), code
    constants = [value for value in vars(errorcodes).values() if isinstance(value, ErrorCode)]
    assert set(constants) <= set(REGISTRY.values())


def test_diagnostics_accept_only_registered_codes() -> None:
    source = Source("t.spec", "x\n")
    log = Diagnostics()
    log.error(errorcodes.UNKNOWN_NAME, "unknown name 'x'", source, Span(0, 1))
    log.warning("unused-name", "sensor 'x' is declared but no sentence uses it", source, Span(0, 1))
    assert [(d.severity, d.code) for d in log.items] == [
        ("error", "unknown-name"),
        ("warning", "unused-name"),
    ]
    with pytest.raises(ValueError, match=r"not in compiler/errorcodes\.py"):
        log.error("no-such-code", "m", source, None)
    with pytest.raises(ValueError, match=r"not in compiler/errorcodes\.py"):
        log.warning("unknown_name", "m", source, None)
    with pytest.raises(ValueError, match=r"not in compiler/errorcodes\.py"):
        Diagnostic("error", "made-up", "m", None, None)


# ---------------------------------------------------------------- scenario codes, one example each

MAP_OF_TWO = """regions:
  - name: a
    points: [[0, 0], [2, 0], [2, 2], [0, 2]]
  - name: b
    points: [[2, 0], [4, 0], [4, 2], [2, 2]]
"""

HIDDEN = "hidden:\n  - {name: c, points: [[0, 2], [2, 2], [2, 4], [0, 4]], sensor: found_c}\n"
SCENARIO_EXAMPLES: dict[str, str] = {
    "scenario-not-found": "",  # no file at all
    "spec-not-found": "spec: nowhere.spec\nstart: a\nduration: 1\n",
    "scenario-syntax": "spec: [mission.spec\n",
    "scenario-schema": "spec: mission.spec\nstart: a\nduraton: 1\n",
    "hidden-unreachable": "spec: mission.spec\nstart: a\nduration: 1\n"
    "hidden:\n  - {name: c, points: [[50, 50], [52, 50], [52, 52], [50, 52]], sensor: found_c}\n",
    "no-resynthesis": "spec: plain.spec\nstart: a\nduration: 1\n" + HIDDEN,
    "coarse-step": "spec: mission.spec\nstart: a\nduration: 1\ndt: 0.1\nspeed: 10\n",
    "immediate-actions": "spec: greet.spec\nstart: a\nduration: 1\nactions: immediate\n",
}

MISSION = """map: two.map.yaml
sensors: [found_c]
actions: [wave]
dialect: classic
---
Group Rooms is a, b
If you are sensing found_c then do re-synthesize and add it into Rooms
Visit a
Visit b
"""
PLAIN = "map: two.map.yaml\nsensors: [found_c]\nactions: [wave]\ndialect: classic\n---\nVisit a\nVisit b\n"
GREET = PLAIN.replace("sensors: [found_c]\nactions: [wave]", "actions: [greet]") + (
    "Do greet if and only if you are in b\n"
)


def scenario_codes(directory: Path, text: str) -> set[str]:
    """Load a scenario written into `directory`; return the codes of its diagnostics."""
    from hindsight.runtime.prepare import open_scenario

    (directory / "two.map.yaml").write_text(MAP_OF_TWO, encoding="utf-8")
    (directory / "mission.spec").write_text(MISSION, encoding="utf-8")
    (directory / "plain.spec").write_text(PLAIN, encoding="utf-8")
    (directory / "greet.spec").write_text(GREET, encoding="utf-8")
    path = directory / "x.scenario.yaml"
    if text:
        path.write_text(text, encoding="utf-8")
    try:
        loaded = open_scenario(path)
    except CompileError as error:
        return {d.code for d in error.diagnostics}
    return {d.code for d in loaded.diagnostics}


def test_every_scenario_code_has_an_example() -> None:
    registered = {entry.code for entry in REGISTRY.values() if entry.category == "scenario"}
    assert set(SCENARIO_EXAMPLES) == registered


@pytest.mark.parametrize("code", sorted(SCENARIO_EXAMPLES))
def test_scenario_example_shows_its_code(code: str, tmp_path: Path) -> None:
    assert code in scenario_codes(tmp_path, SCENARIO_EXAMPLES[code])


@pytest.mark.parametrize(
    ("code", "regions"),
    [
        (
            "isolated-region",
            MAP_OF_TWO.removeprefix("regions:\n") + "  - name: far\n    points: "
            "[[9, 9], [10, 9], [10, 10], [9, 10]]\n",
        ),
    ],
)
def test_map_warnings_without_an_error_spec(code: str, regions: str, tmp_path: Path) -> None:
    (tmp_path / "m.map.yaml").write_text(f"regions:\n{regions}", encoding="utf-8")
    spec = tmp_path / "x.spec"
    spec.write_text("map: m.map.yaml\nactions: [wave]\n---\nVisit a\n", encoding="utf-8")
    compilation = compile_source(Source(str(spec), spec.read_text(encoding="utf-8")))
    assert code in {d.code for d in compilation.diagnostics}


# ---------------------------------------------------------------- docs/cli.md


def test_docs_list_every_registered_code() -> None:
    text = (REPO / "docs" / "cli.md").read_text(encoding="utf-8")
    table = text[text.index("### Diagnostic codes") :]
    listed = re.findall(r"^\| `([a-z0-9-]+)` \|", table, flags=re.MULTILINE)
    assert listed == list(REGISTRY), "docs/cli.md's code table is the registry, in its order"
    for code in listed:
        entry = REGISTRY[code]
        assert f"| `{code}` | {entry.category} | {entry.description} |" in table, code


def test_the_ltlmop_family_registers_itself_and_the_registry_imports_nothing_of_it() -> None:
    assert all(REGISTRY[entry.code] is entry for entry in ltlmop_codes.CODES)
    assert {entry.category for entry in ltlmop_codes.CODES} == {"ltlmop"}
    tree = ast.parse((REPO / "hindsight" / "compiler" / "errorcodes.py").read_text(encoding="utf-8"))
    imported = [node.module or "" for node in tree.body if isinstance(node, ast.ImportFrom)] + [
        alias.name for node in tree.body if isinstance(node, ast.Import) for alias in node.names
    ]
    assert not [name for name in imported if "ltlmop" in name], imported
