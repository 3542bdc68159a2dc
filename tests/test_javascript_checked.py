"""Every JavaScript file of ours is type-checked: it starts with `// @ts-check` and a tools/jscheck
project lists it, so `make jscheck` (TypeScript's checker, strict) reads it. The checker itself needs
Node and npm and runs in .ci/run, not here."""

from __future__ import annotations

import json
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
JSCHECK = ROOT / "tools" / "jscheck"
OURS = ("hindsight", "editors")  # where our JavaScript lives (tools/jscheck/node_modules is npm's)


def _ours() -> list[Path]:
    return sorted(p for top in OURS for suffix in ("*.js", "*.mjs") for p in (ROOT / top).rglob(suffix))


def _checked() -> set[Path]:
    listed: set[Path] = set()
    for config in JSCHECK.glob("tsconfig.*.json"):
        project = json.loads(config.read_text(encoding="utf-8"))
        assert project["compilerOptions"]["strict"] is True, config.name
        assert project["compilerOptions"]["checkJs"] is True, config.name
        listed.update((JSCHECK / name).resolve() for name in project["files"])
    return listed


def test_every_javascript_file_starts_with_ts_check() -> None:
    found = _ours()
    assert len(found) >= 9  # Studio's six scripts and the VS Code extension's three files
    first_lines = {p: p.read_text(encoding="utf-8").split("\n", 1)[0] for p in found}
    unchecked = [str(p.relative_to(ROOT)) for p, line in first_lines.items() if line != "// @ts-check"]
    assert unchecked == []


def test_every_javascript_file_is_in_a_checked_project() -> None:
    listed = _checked()
    missing = [str(p.relative_to(ROOT)) for p in _ours() if p.resolve() not in listed]
    assert missing == []
    assert all(p.is_file() for p in listed), sorted(str(p) for p in listed if not p.is_file())
