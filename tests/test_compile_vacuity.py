"""Warnings where a goal can be met by doing nothing, and sentences that ask nothing, in `hindsight
compile` and Studio (backends/vacuity.py's analysis, backends/vacuity_warnings.py's `vacuity_diagnostics`,
codes `vacuous-goal`, `asks-nothing`).

Conditions over sensors the environment can keep false were flagged before (by `explain`); now also
conditions over the robot's actions and memories where the robot wins without ever meeting the
requirement (it never makes the condition true, or waits for it to turn false), and mixed conditions
the environment can keep false (Listing 2's `assignment & !resynthesize`)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from hindsight.backends.explain import goal_warnings
from hindsight.backends.vacuity import always_true, find_vacuous_goals
from hindsight.backends.vacuity_warnings import vacuity_diagnostics
from hindsight.compiler import gr1
from hindsight.compiler.pipeline import compile_source
from hindsight.compiler.source import Source
from hindsight.studio.work import synthesize
from tests.golden_update import run_cli

ROOT = Path(__file__).resolve().parent.parent
SPECS = ROOT / "specs"

# Example 1 as it was: guide only while the person is sensed, and the person promised to go away
WAITING = """map: maps/example1.map.yaml
sensors: [person]
actions: [guide]
dialect: classic
---
Group Safe is r0, r1
Group Dangerous is r2, r3
Environment starts with false
Robot starts in r0 with false
Infinitely often sense not person
Do guide if and only if you are sensing person
If you are not activating guide then visit all Dangerous
If you are activating guide then visit any Safe
"""


def compiled(text: str) -> gr1.Spec:
    return compile_source(Source(str(SPECS / "vacuity-example.spec"), text)).spec


def bundled(name: str) -> gr1.Spec:
    path = SPECS / name
    return compile_source(Source(str(path), path.read_text(encoding="utf-8"))).spec


def vacuous_goals(spec: gr1.Spec) -> list[dict[str, Any]]:
    """Return the explain report's warnings of the goals the analysis finds, as compile gives them."""
    return goal_warnings(spec, find_vacuous_goals(spec))


def flagged(spec: gr1.Spec) -> list[int]:
    return [warning["goal"] for warning in vacuous_goals(spec)]


def test_a_goal_the_robot_meets_by_waiting_for_its_condition_to_end_is_flagged() -> None:
    """The old Example 1: the robot stands still until the person is gone, and guide with it."""
    spec = compiled(WAITING)
    assert flagged(spec) == [2]
    (warning,) = vacuous_goals(spec)
    assert "goal 2 is met whenever 'guide' is false" in warning["message"]
    assert "keep it until the goal is met" in warning["hint"]


def test_guiding_until_a_safe_room_is_not_flagged() -> None:
    """The bundled Example 1: guide lasts until the robot is in a safe room, no promise that the person
    goes: the Safe goal must be met."""
    fixed = WAITING.replace("Infinitely often sense not person\n", "").replace(
        "Do guide if and only if you are sensing person\n",
        "Do guide if and only if you are sensing person or (you were activating guide and you are not in "
        "any Safe)\n",
    )
    assert flagged(compiled(fixed)) == []
    assert flagged(bundled("search_and_rescue.spec")) == []


def test_the_thesis_example1_with_guide_free_is_flagged_for_every_goal() -> None:
    spec = bundled("thesis/example1_search_and_rescue.spec")
    assert flagged(spec) == [0, 1, 2]  # the robot may guide for ever, or never


def test_a_mixed_condition_the_environment_can_keep_false_is_flagged() -> None:
    spec = bundled("thesis/listing2_classroom.spec")
    conditions = [spec.sys_liveness[goal].formula for goal in flagged(spec)]
    texts = [gr1.show(f.left) for f in conditions if isinstance(f, gr1.Implies)]
    assert "assignment & !resynthesize" in texts


def test_a_memory_that_the_environment_sets_and_the_goal_resets_is_not_flagged() -> None:
    for name in ("cafe.spec", "thesis/listing3_restaurant.spec"):
        assert flagged(bundled(name)) == [], name


def test_a_sentence_that_is_always_true_asks_nothing() -> None:
    text = """map: maps/restaurant.map.yaml
sensors: [fire]
---
Always not (you are sensing fire and you are not sensing fire)
If you are in kitchen then visit kitchen
Visit room1
If you are sensing fire then visit kitchen
"""
    spec = compiled(text)
    assert [index for index, _ in always_true(spec)] == [0, 1]
    codes = [(d.code, d.span.start if d.span else None) for d in vacuity_diagnostics(spec, None)]
    assert [code for code, _ in codes].count("asks-nothing") == 2


def test_compile_prints_the_warnings_located(tmp_path: Path) -> None:
    (tmp_path / "maps").mkdir()
    (tmp_path / "maps" / "example1.map.yaml").write_text((SPECS / "maps" / "example1.map.yaml").read_text())
    spec = tmp_path / "waiting.spec"
    spec.write_text(WAITING)
    code, _, stderr = run_cli("compile", str(spec), "-o", str(tmp_path / "out"))
    assert code == 0
    assert f"{spec}:13:1: warning: goal 2 is met whenever 'guide' is false" in stderr
    assert "[vacuous-goal]" in stderr and "    13 | If you are activating guide then visit any Safe" in stderr


def test_studio_shows_the_same_warnings(tmp_path: Path) -> None:
    (tmp_path / "maps").mkdir()
    (tmp_path / "maps" / "example1.map.yaml").write_text((SPECS / "maps" / "example1.map.yaml").read_text())
    (tmp_path / "waiting.spec").write_text(WAITING)
    result = synthesize(str(tmp_path), "waiting.spec", WAITING, {}, lambda _fraction, _what: None)
    assert result["kind"] == "realizable"
    assert any(
        "goal 2 is met whenever 'guide' is false" in w and "[vacuous-goal]" in w for w in result["warnings"]
    )
