"""compiler/recheck.py: the passes run again agree with the first run, and a disagreement is found."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from hindsight.compiler.pipeline import compile_file
from hindsight.compiler.recheck import recheck_passes

REPO = Path(__file__).resolve().parent.parent
SPEC = REPO / "specs" / "firefighting.spec"


def test_a_compilation_rechecks_clean() -> None:
    compilation = compile_file(SPEC)
    assert recheck_passes(compilation.unit.source, compilation) == []


def test_a_dump_that_differs_is_found() -> None:
    compilation = compile_file(SPEC)
    dumps = tuple(
        (name, text + "x" if name == "desugar_memory" else text) for name, text in compilation.dumps
    )
    tampered = dataclasses.replace(compilation, outputs=dumps)
    assert recheck_passes(compilation.unit.source, tampered) == [
        "after desugar_memory: the dump differs between two runs"
    ]


def test_a_map_that_changed_between_runs_is_found() -> None:
    compilation = compile_file(SPEC)
    first_map = (REPO / "specs" / "maps" / "firefighting.map.yaml").read_text(encoding="utf-8")

    def read(path: Path) -> str:  # the map lost its last region since the first run
        return first_map[: first_map.rindex("  - name: hallway")] if path.name.endswith(".map.yaml") else ""

    problems = recheck_passes(compilation.unit.source, compilation, read)
    assert problems and problems[0].startswith("after "), problems
