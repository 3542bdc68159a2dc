"""Over the bundled unrealizable missions: every goal the diagnosis names is in its core, and the
sentence that says which goal the environment blocks agrees with the play-out. The incremental search
finds the first goal that cannot be added to the ones before; the environment may then block another
goal, as in traps/dock_closed_listing3 (goal 6 joins, and goal 1 is the one never met)."""

from __future__ import annotations

from pathlib import Path

import pytest

from hindsight.backends.solver.diagnosis import diagnose
from hindsight.compiler.pipeline import compile_file
from tests.golden_update import REPO, in_repo, spec_paths


def unrealizable_specs() -> list[str]:
    found = []
    for path in spec_paths():
        run = REPO / "golden" / Path(path).relative_to("specs").with_suffix("") / "run.txt"
        if run.is_file() and run.read_text(encoding="utf-8").startswith("exit: 1\nstdout:\nunrealizable"):
            found.append(path)
    return found


def test_the_bundled_unrealizable_missions_are_found() -> None:
    assert {"specs/firefighting_unrealizable.spec", "specs/traps/dock_closed_listing3.spec"} <= set(
        unrealizable_specs()
    )


@pytest.mark.parametrize("path", unrealizable_specs())
def test_every_goal_the_diagnosis_names_is_in_its_core(path: str) -> None:
    with in_repo():
        spec = compile_file(path).spec
    diagnosis = diagnose(spec)
    assert diagnosis.core is not None and diagnosis.category.goal is not None
    core = {unit.sentence for unit in diagnosis.core.units}
    named = [diagnosis.category.goal]
    if diagnosis.playout is not None and diagnosis.playout.goal is not None:
        named.append(diagnosis.playout.goal)
    for goal in named:
        index = spec.sys_liveness[goal].provenance.sentence
        assert index in core, f"{path}: goal {goal} (sentence {index}) is not in the core"
    message = diagnosis.category.message
    if "keep the robot from ever meeting goal" in message:  # says which goal is blocked: the play-out's
        assert diagnosis.playout is None or diagnosis.playout.goal == diagnosis.category.goal, message


def test_when_fastslow_makes_a_spec_unrealizable_the_diagnosis_names_its_header_line(tmp_path: Path) -> None:
    from hindsight.backends.diagnosis_report import explain_unrealizable
    from hindsight.compiler.pipeline import compile_source
    from hindsight.compiler.source import Source

    map_path = (REPO / "specs" / "maps" / "example1.map.yaml").as_posix()
    header = f"map: {map_path}\nsensors: [person]\nactions: [camera]\nfastslow: true\n---\n"
    path = tmp_path / "camera.spec"
    for body, named in (
        ("Robot starts in r0\nDo camera if and only if you are in r1\nVisit r1\nVisit r3\n", True),
        ("Robot starts in r0\nAlways not r1\nVisit r1\nIf you are in r3 then do camera\n", False),
    ):
        path.write_text(header + body)
        spec = compile_source(Source(str(path), header + body)).spec
        text, _ = explain_unrealizable(spec, str(path))
        note = f"{path}:4: 'fastslow: true' makes the spec unrealizable: with actions on arrival it is"
        assert (note in text) == named, text
