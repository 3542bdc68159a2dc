"""docs/memory.md's examples compile to the GR(1) they show, so the reference cannot drift."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from hindsight.compiler.pipeline import compile_source
from hindsight.compiler.source import Source

ROOT = Path(__file__).resolve().parent.parent
DOC = ROOT / "docs" / "memory.md"
HEADER = """map: maps/restaurant.map.yaml
sensors: [truck, customer, order]
actions: [wear_tux, greet]
dialect: memory
---
Group dining_rooms is room1, room2, room3
"""


def examples() -> list[tuple[str, list[str]]]:
    blocks = re.findall(r"```hindsight-memory\n(.*?)```", DOC.read_text(), re.DOTALL)
    found = []
    for block in blocks:
        lines = block.strip().splitlines()
        sentence = lines[0].removeprefix("sentence: ")
        found.append((sentence, [line.removeprefix("gr1: ") for line in lines[1:]]))
    return found


def test_the_doc_has_examples() -> None:
    assert len(examples()) >= 8


@pytest.mark.parametrize(("sentence", "formulas"), examples())
def test_example_compiles_to_its_formulas(sentence: str, formulas: list[str]) -> None:
    text = HEADER + sentence + "\n"
    path = ROOT / "specs" / "doc-example.spec"
    compilation = compile_source(Source(str(path), text), stop_after="lower_to_gr1")
    lowered = {
        line.split("    #")[0].strip() for line in dict(compilation.dumps)["lower_to_gr1"].splitlines()
    }
    for formula in formulas:
        assert formula in lowered, f"{sentence!r} should give {formula!r}"
