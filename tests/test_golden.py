"""Golden files (STYLE 15): each bundled spec's pass dumps, emitted files and error output, byte for byte.

A missing golden is written (so `git diff` shows it) and its test still fails; a golden that no spec
produces any more fails the run. `make golden` rewrites them all after a deliberate change.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from hindsight.compiler.errorcodes import MISSION_CATEGORIES, REGISTRY
from tests import golden_update as golden

SPECS = golden.spec_paths()


def _compare(path: Path, text: str) -> None:
    shown = path.relative_to(golden.REPO)
    if not path.exists():
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
        pytest.fail(f"{shown} was missing and has been written: review it, then commit it")
    assert path.read_text(encoding="utf-8") == text, (
        f"{shown} differs; run `make golden` if the change is meant"
    )


def _compare_directory(directory: Path, expected: dict[str, str], what: str) -> None:
    stale = sorted(p.name for p in directory.glob("*") if p.is_file() and p.name not in expected)
    for name, text in sorted(expected.items()):
        _compare(directory / name, text)
    assert not stale, f"{directory.relative_to(golden.REPO)} has files {what} no longer writes: {stale}"


@pytest.mark.parametrize("spec", [s for s in SPECS if not golden.is_error_spec(s)])
def test_spec_matches_its_golden_directory(spec: str) -> None:
    _compare_directory(golden.golden_path(spec), golden.cached_expected_files(spec), "this spec")


@pytest.mark.parametrize("spec", [s for s in SPECS if golden.is_error_spec(s)])
def test_error_spec_matches_its_golden_stderr(spec: str) -> None:
    _compare(golden.golden_path(spec), golden.cached_expected_error(spec))


@pytest.mark.parametrize("scenario", golden.scenario_paths())
def test_scenario_run_matches_its_golden_directory(scenario: str) -> None:
    """A run is deterministic (fixed timestep, seeded noise), so its trace and automata are goldens."""
    expected = golden.cached_expected_scenario_files(scenario)
    _compare_directory(golden.scenario_golden_path(scenario), expected, "this run")


def test_no_golden_is_an_orphan() -> None:
    expected: set[Path] = set()
    for spec in SPECS:
        path = golden.golden_path(spec)
        if golden.is_error_spec(spec):
            expected.add(path)
        else:
            expected.update(path / name for name in golden.cached_expected_files(spec))
    for scenario in golden.scenario_paths():
        directory = golden.scenario_golden_path(scenario)
        expected.update(directory / name for name in golden.cached_expected_scenario_files(scenario))
    orphans = [str(p.relative_to(golden.REPO)) for p in golden.orphans(expected)]
    assert not orphans, f"golden files with no spec behind them (run `make golden`): {orphans}"


def test_error_goldens_show_an_exit_code_then_the_diagnostics() -> None:
    for spec in (s for s in SPECS if golden.is_error_spec(s)):
        path = golden.golden_path(spec)
        if path.exists():
            first, _, rest = path.read_text(encoding="utf-8").partition("\n")
            assert first in ("exit: 0", "exit: 1"), f"{path.name}: {first}"
            assert rest.startswith("specs/"), f"{path.name}: paths in messages are relative to the repo"


# Map warnings whose demonstration needs a map file that specs/errors/maps/ does not have yet (a
# non-convex region, an isolated region): tests/test_errorcodes.py shows them on maps of its own.
NO_ERROR_SPEC = frozenset({"isolated-region"})


def mission_codes() -> set[str]:
    """Return the registered codes a mission (spec, header, map) can get: each needs an error spec."""
    return {entry.code for entry in REGISTRY.values() if entry.category in MISSION_CATEGORIES}


def test_every_diagnostic_code_has_an_error_spec() -> None:
    codes = mission_codes()
    assert {"unknown-name", "syntax-error", "map-syntax"} <= codes, "the registry has the known codes"
    specs = {Path(spec).stem for spec in SPECS if golden.is_error_spec(spec)}
    missing = sorted(codes - NO_ERROR_SPEC - specs)
    assert not missing, f"write specs/errors/<code>.spec for: {missing}"


def test_every_error_spec_is_named_after_a_code_it_shows() -> None:
    for spec in (s for s in SPECS if golden.is_error_spec(s)):
        code = Path(spec).stem
        assert code in mission_codes(), f"{spec}: '{code}' is not a mission code of compiler/errorcodes.py"
        path = golden.golden_path(spec)
        if path.exists():
            assert f"[{code}]" in path.read_text(encoding="utf-8"), f"{path.name} does not show [{code}]"
