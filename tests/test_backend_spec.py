"""A small encoded spec shared by the backend tests, and the checks every emitter must pass."""

from __future__ import annotations

import copy
import json
import subprocess
import sys
from pathlib import Path

import pytest

from hindsight.backends import REPORTS, TARGETS, Emitter, ReportEmitter
from hindsight.backends.vacuity import find_vacuous_goals
from hindsight.compiler import gr1
from hindsight.compiler.gr1 import And, Conjunct, Iff, Implies, Next, Not, Or, Provenance, Var
from hindsight.compiler.source import Span

ROOT = Path(__file__).resolve().parent.parent


def region(code: str, primed: bool = False) -> gr1.Formula:
    """Return the cube of a two-bit region code, e.g. '01' -> !bit0 & bit1."""
    literals: list[gr1.Formula] = []
    for index, bit in enumerate(code):
        atom: gr1.Formula = Var(f"bit{index}")
        atom = Next(atom) if primed else atom  # type: ignore[arg-type]
        literals.append(atom if bit == "1" else Not(atom))
    return And(tuple(literals))


def small_spec() -> gr1.Spec:
    """Return a three-region spec as encode_regions would leave it: bits, topology, provenance."""
    sentences = (
        gr1.Sentence(0, 5, "Robot starts in kitchen."),
        gr1.Sentence(1, 6, "If you are sensing fire then activate radio."),
        gr1.Sentence(2, 7, "Visit hall."),
        gr1.Sentence(3, 8, "After you have been in porch, go to kitchen."),
    )

    def said(sentence: int, start: int = 0, end: int = 1) -> Provenance:
        return Provenance("sentence", sentence, Span(start, end))

    memory = Provenance("memory", 3, Span(0, 5), "m_porch: set on entering porch")
    return gr1.Spec(
        variables=(
            gr1.Variable("fire", "sensor"),
            gr1.Variable("radio", "action"),
            gr1.Variable("m_porch", "memory"),
            gr1.Variable("bit0", "region_bit"),
            gr1.Variable("bit1", "region_bit"),
        ),
        env_init=(Conjunct(Not(Var("fire")), Provenance("sentence", None, None, "default: sensors off")),),
        env_safety=(),
        env_liveness=(Conjunct(Not(Var("fire")), said(1)),),
        sys_init=(
            Conjunct(region("00"), said(0)),
            Conjunct(Not(Var("m_porch")), memory),
            Conjunct(Not(And((Var("bit0"), Var("bit1")))), Provenance("encoding", note="valid region codes")),
        ),
        sys_safety=(
            Conjunct(Implies(Next(Var("fire")), Next(Var("radio"))), said(1)),
            Conjunct(Iff(Next(Var("m_porch")), Or((Var("m_porch"), region("10", primed=True)))), memory),
            Conjunct(
                Implies(region("00"), Or((region("00", True), region("01", True)))),
                Provenance("topology", note="from kitchen to kitchen or hall"),
            ),
            Conjunct(
                Implies(region("01"), Or((region("01", True), region("00", True), region("10", True)))),
                Provenance("topology", note="from hall to hall, kitchen or porch"),
            ),
            Conjunct(
                Implies(region("10"), Or((region("10", True), region("01", True)))),
                Provenance("topology", note="from porch to porch or hall"),
            ),
            Conjunct(
                Not(And((Next(Var("bit0")), Next(Var("bit1"))))), Provenance("encoding", note="valid codes")
            ),
        ),
        sys_liveness=(
            Conjunct(region("01"), said(2)),
            Conjunct(Implies(Var("m_porch"), region("00")), memory),
        ),
        initial="robotics",
        regions=gr1.RegionEncoding(
            kind="binary",
            regions=("kitchen", "hall", "porch"),
            bits=("bit0", "bit1"),
            codes=((False, False), (False, True), (True, False)),
            adjacency=(("hall",), ("kitchen", "porch"), ("hall",)),
        ),
        sentences=sentences,
        resynthesis=(gr1.Resynthesis("new_region", "rooms"),),
        groups=(("rooms", ("kitchen", "hall")),),
        name="small",
    )


def test_targets_name_every_text_backend_with_its_suffix() -> None:
    assert {name: suffix for name, (_, suffix) in TARGETS.items()} == {
        "gr1": ".gr1",
        "slugsin": ".slugsin",
        "smv": ".smv",
        "ltl": ".ltl",
    }
    assert {name: suffix for name, (_, suffix) in REPORTS.items()} == {
        "explain": ".explain.txt",
        "explain-json": ".explain.json",
    }


def _analyzed(report: ReportEmitter) -> Emitter:
    """Return the report's emitter as spec -> text, the vacuous goals found first (as compile does)."""

    def emit(spec: gr1.Spec) -> str:
        return report(spec, find_vacuous_goals(spec))

    return emit


def _emitters() -> dict[str, Emitter]:
    """Every target's emitter as spec -> text."""
    reports = {name: _analyzed(report) for name, (report, _) in REPORTS.items()}
    return {**{name: emit for name, (emit, _) in TARGETS.items()}, **reports}


EMITTERS = _emitters()


@pytest.mark.parametrize("target", sorted(EMITTERS))
def test_emitters_are_deterministic_and_leave_their_input_alone(target: str) -> None:
    emit = EMITTERS[target]
    spec = small_spec()
    before = copy.deepcopy(spec)
    first = emit(spec)
    assert emit(spec) == first
    assert emit(small_spec()) == first
    assert spec == before
    # Conjunct equality ignores provenance, so compare it separately.
    assert [c.provenance for p in gr1.PARTS for c in spec.part(p)] == [
        c.provenance for p in gr1.PARTS for c in before.part(p)
    ]


@pytest.mark.parametrize("target", sorted(EMITTERS))
def test_emitters_start_with_a_dateless_generator_header(target: str) -> None:
    emit = EMITTERS[target]
    text = emit(small_spec())
    first = json.loads(text)["generator"] if target == "explain-json" else text.splitlines()[0]
    assert first.startswith(("# generated by ", "-- generated by ", "hindsight 0.2.0: "))
    assert "hindsight 0.2.0: " in first
    assert "2026" not in text and "2025" not in text
    assert text.endswith("\n")


def test_every_emitter_gives_the_same_bytes_under_another_hash_seed() -> None:
    program = (
        "from tests.test_backend_spec import small_spec\n"
        "from tests.test_backend_spec import EMITTERS\n"
        "import sys\n"
        "sys.stdout.write(''.join(EMITTERS[t](small_spec()) for t in sorted(EMITTERS)))\n"
    )
    outputs = {
        subprocess.run(
            [sys.executable, "-c", program],
            cwd=ROOT,
            env={"PYTHONHASHSEED": seed, "PATH": ""},
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        for seed in ("0", "12345")
    }
    assert len(outputs) == 1
    assert outputs.pop() == "".join(EMITTERS[t](small_spec()) for t in sorted(EMITTERS))


def test_backends_package_does_not_load_the_bdd_library() -> None:
    program = "import sys, hindsight.backends; print('dd' in sys.modules or 'dd.cudd' in sys.modules)"
    result = subprocess.run(
        [sys.executable, "-c", program], cwd=ROOT, capture_output=True, text=True, check=True
    )
    assert result.stdout.strip() == "False"


# LTLMoP projects (specs/ltlmop/) are not missions: tests/test_ltlmop_*.py compile them through the importer
BUNDLED = sorted(
    p for p in (ROOT / "specs").rglob("*.spec") if "errors" not in p.parts and "ltlmop" not in p.parts
)


@pytest.mark.parametrize("path", BUNDLED, ids=lambda p: str(p.relative_to(ROOT / "specs")))
def test_every_bundled_spec_emits_every_target_and_reads_back(path: Path) -> None:
    from hindsight.backends.gr1_text import read_gr1
    from hindsight.backends.slugsin import read_slugsin
    from hindsight.compiler.pipeline import compile_file

    spec = compile_file(path).spec
    texts = {target: emit(spec) for target, emit in EMITTERS.items()}
    assert read_gr1(texts["gr1"], f"{spec.name}.gr1") == spec
    again = read_slugsin(texts["slugsin"], f"{spec.name}.slugsin")
    assert (again.inputs, again.outputs) == (spec.inputs, spec.outputs)
    assert [len(again.part(p)) for p in gr1.PARTS] == [max(len(spec.part(p)), 1) for p in gr1.PARTS]
    assert json.loads(texts["explain-json"])["name"] == spec.name
