"""The spec header's `fastslow` (LTLMoP's compile option, compiler/passes/fastslow.py): synthesis for
immediate actions, where an action switches before the motion that goes with it completes."""

from __future__ import annotations

from pathlib import Path

from hindsight.backends.solver import Realizable, solve
from hindsight.compiler import gr1
from hindsight.compiler.pipeline import compile_source
from hindsight.compiler.source import Source
from hindsight.runtime.prepare import open_scenario

ROOT = Path(__file__).resolve().parent.parent
MAP = (ROOT / "specs" / "maps" / "example1.map.yaml").as_posix()
LISTING2 = ROOT / "specs" / "thesis" / "listing2_classroom.spec"


def _compiled(body: str, fastslow: bool) -> gr1.Spec:
    header = f"map: {MAP}\nsensors: [person]\nactions: [camera]\nfastslow: {str(fastslow).lower()}\n---\n"
    return compile_source(Source("mission.spec", header + body)).spec


def test_an_action_tied_to_the_next_region_must_also_hold_before_the_robot_moves() -> None:
    body = "Robot starts in r0\nIf you are in r1 then do camera\nVisit r1\nVisit r3\n"
    plain, fast = _compiled(body, False), _compiled(body, True)
    added = [c for c in fast.sys_safety if "fastslow" in c.provenance.note]
    assert len(fast.sys_safety) == len(plain.sys_safety) + len(added) and len(added) == 1
    (moment,) = added
    primed = {name for name, is_primed in gr1.atoms(moment.formula) if is_primed}
    assert primed == {"camera"}  # the region is read now, the action next
    assert moment.provenance.sentence == 1  # a core points at the sentence
    # leaving r1 the camera stays on while the robot is still there: still realizable
    assert isinstance(solve(fast, strategy=False), Realizable)


def test_an_action_that_must_switch_exactly_at_a_door_cannot_be_immediate() -> None:
    body = "Robot starts in r0\nDo camera if and only if you are in r1\nVisit r1\nVisit r3\n"
    assert isinstance(solve(_compiled(body, False), strategy=False), Realizable)
    assert not isinstance(solve(_compiled(body, True), strategy=False), Realizable)


def test_listing_2_ties_no_action_to_a_region_so_fastslow_changes_nothing() -> None:
    text = LISTING2.read_text(encoding="utf-8")
    fast = text.replace("exploration: depth-first\n", "exploration: depth-first\nfastslow: true\n")
    assert fast != text
    plain_spec = compile_source(Source(str(LISTING2), text)).spec
    fast_spec = compile_source(Source(str(LISTING2), fast)).spec
    assert fast_spec.sys_safety == plain_spec.sys_safety


def test_a_fastslow_spec_runs_with_immediate_actions_unless_the_scenario_says_otherwise(
    tmp_path: Path,
) -> None:
    spec = tmp_path / "fast.spec"
    spec.write_text(
        f"map: {MAP}\nsensors: [person]\nactions: [camera]\nfastslow: true\n---\n"
        "Robot starts in r0\nIf you are in r1 then do camera\nVisit r1\nVisit r3\n",
        encoding="utf-8",
    )
    scenario = tmp_path / "fast.scenario.yaml"
    scenario.write_text("spec: fast.spec\nstart: r0\nduration: 5\n", encoding="utf-8")
    assert open_scenario(scenario).actions == "immediate"
    scenario.write_text("spec: fast.spec\nstart: r0\nduration: 5\nactions: on-arrival\n", encoding="utf-8")
    assert open_scenario(scenario).actions == "on-arrival"
