"""Scenario checks: every problem of the hidden regions at once (a two-point region is a located
`too-few-points`, not a crash), and the `immediate-actions` warning where acting before the motion can
break the spec."""

from __future__ import annotations

from pathlib import Path

import pytest

from hindsight.compiler.diagnostics import CompileError
from hindsight.runtime.prepare import open_scenario

ROOT = Path(__file__).resolve().parent.parent


def cafe(tmp_path: Path, extra: str, spec_extra: str = "") -> Path:
    text = (ROOT / "specs" / "cafe.spec").read_text().replace("maps/", "m/") + spec_extra
    if spec_extra:
        text = text.replace("actions: []", "actions: [greet]")
    (tmp_path / "cafe.spec").write_text(text)
    (tmp_path / "m").mkdir(exist_ok=True)
    (tmp_path / "m" / "cafe.map.yaml").write_text((ROOT / "specs" / "maps" / "cafe.map.yaml").read_text())
    path = tmp_path / "x.scenario.yaml"
    path.write_text(f"spec: cafe.spec\nstart: door\nduration: 5\n{extra}")
    return path


def test_every_hidden_region_problem_is_reported_at_once(tmp_path: Path) -> None:
    hidden = (
        "hidden:\n"
        "  - {name: x1, points: [[0, 0], [1, 0]]}\n"
        "  - {name: x2, points: [[100, 100], [101, 100], [101, 101], [100, 101]], sensor: delivery}\n"
        "  - {name: 9bad, points: [[0, 0], [1, 0], [1, 1], [0, 1]]}\n"
    )
    with pytest.raises(CompileError) as caught:
        open_scenario(cafe(tmp_path, hidden))
    found = [(d.code, d.message) for d in caught.value.diagnostics if d.severity == "error"]
    assert [code for code, _ in found] == ["too-few-points", "hidden-unreachable", "bad-region-name"]
    assert found[0][1] == "hidden region 'x1' has 2 distinct corners, not a polygon"


def test_immediate_actions_without_fastslow_warn_where_an_action_is_tied_to_a_region(tmp_path: Path) -> None:
    tied = open_scenario(
        cafe(tmp_path, "actions: immediate\n", "Do greet if and only if you are in counter\n")
    )
    assert [d.code for d in tied.diagnostics if d.severity == "warning"] == ["immediate-actions"]
    (warning,) = tied.diagnostics
    assert (
        warning.span is not None
        and (tmp_path / "x.scenario.yaml").read_text()[warning.span.start : warning.span.end] == "immediate"
    )
    untied = open_scenario(cafe(tmp_path, "actions: immediate\n"))
    assert not untied.diagnostics
    # Listing 2 ties its flag to a sensor, not a region: immediate actions keep its meaning
    classroom = open_scenario(ROOT / "specs" / "thesis" / "listing2_classroom.scenario.yaml")
    assert "immediate-actions" not in {d.code for d in classroom.diagnostics}
