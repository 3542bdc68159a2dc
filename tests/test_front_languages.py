"""The front of the compiler as a chain of typed stages: the traversal kit of the surface,
expanded and IR languages, the pipeline's chain of stages, the re-synthesis rules' own pass, and
re-synthesis growing the checked program without reading the spec text again."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from hindsight.compiler import gr1, ir, walk
from hindsight.compiler import syntax as s
from hindsight.compiler.diagnostics import CompileError, Diagnostics
from hindsight.compiler.passes.collect_resynthesis import collect_resynthesis
from hindsight.compiler.pipeline import (
    PASSES,
    Checked,
    Desugared,
    Encoded,
    Expanded,
    Lowered,
    Parsed,
    Validated,
    compile_source,
    run_passes,
)
from hindsight.compiler.resynthesis import Discovery, Snapshot, grow_mission, resynthesize_spec
from hindsight.compiler.source import Source, Span
from tests.test_resynthesis import DANGER1, example1, thesis_snapshot

ROOT = Path(__file__).resolve().parent.parent
a, b, c = s.Name("a", Span(0, 1)), s.Name("b", Span(2, 3)), s.Name("c", Span(4, 5))


def compiled(text: str) -> Desugared:
    """Compile a map-free spec to the IR."""
    compilation = compile_source(Source("t.spec", text), stop_after="desugar_memory")
    return compilation.stage(Desugared)


# ---------------------------------------------------------------- the kit


def test_map_children_rebuilds_each_node_with_its_span_and_keeps_leaves() -> None:
    upper = lambda e: s.Name(e.name.upper(), e.span) if isinstance(e, s.Name) else e  # noqa: E731
    phrase = s.Phrase("sensor", "past", True, a, Span(7, 9))
    rebuilt = walk.map_children(phrase, upper)
    assert rebuilt == s.Phrase("sensor", "past", True, s.Name("A")) and rebuilt.span == Span(7, 9)
    for node in (s.And(a, b), s.Or(a, b), s.Implies(a, b), s.Iff(a, b)):
        again = walk.map_children(node, upper)
        assert type(again) is type(node) and walk.children(again) == (s.Name("A"), s.Name("B"))
    assert walk.map_children(s.Perfect("action", False, a), upper) == s.Perfect("action", False, s.Name("A"))
    for leaf in (a, s.Bool(True), s.Edge("start", a), s.Quantified("any", a), s.AddTo(a)):
        assert walk.map_children(leaf, upper) is leaf


def test_preorder_and_postorder_visit_left_to_right() -> None:
    tree = s.And(s.Not(a), s.Or(b, c))
    assert [s.dump(n) for n in walk.preorder(tree)] == [
        "And(Not(a), Or(b, c))",
        "Not(a)",
        "a",
        "Or(b, c)",
        "b",
        "c",
    ]
    assert [s.dump(n) for n in walk.postorder(tree)] == [
        "a",
        "Not(a)",
        "b",
        "c",
        "Or(b, c)",
        "And(Not(a), Or(b, c))",
    ]
    assert walk.names(s.Implies(s.Edge("end", a), s.Quantified("all", b))) == [a]


def test_map_body_rewrites_conditions_before_the_requirement() -> None:
    seen: list[str] = []

    def record(expr: s.Expr) -> s.Expr:
        seen.append(s.dump(expr))
        return expr

    body = s.Unless(s.Safety(a, "sys"), b)
    assert walk.map_body(body, record, record) == body
    memory = s.Memory("until", a, s.Liveness(b, "sys"), c)
    assert walk.map_body(memory, record, record) == memory
    assert seen == ["b", "a", "a", "b", "c"]
    toggle = s.Toggle(a, b)
    assert walk.map_body(toggle, lambda e: c, lambda e: c) == s.Toggle(a, c)  # the target is kept


# ---------------------------------------------------------------- the chain


def test_the_chain_runs_each_pass_on_the_stage_before_it() -> None:
    compilation = example1()
    kinds = [type(stage) for stage in compilation.stages]
    assert kinds == [Parsed, Checked, Expanded, Desugared, Lowered, Encoded, Validated]
    assert [p.accepts for p in PASSES[1:]] == kinds[:-1]
    assert compilation.stage(Validated).spec == replace(compilation.spec, name="")  # the name is set last
    assert all(stage.unit is compilation.unit for stage in compilation.stages[1:])


def test_a_pass_refuses_a_stage_of_the_wrong_language() -> None:
    checked = example1().stage(Checked)
    with pytest.raises(TypeError, match="desugar_memory takes a Expanded stage, not a Checked"):
        run_passes(checked, Diagnostics(), lambda p: "", start="desugar_memory")


def test_a_compilation_stopped_early_has_no_later_stage() -> None:
    early = compile_source(Source("t.spec", "actions: [x]\n---\nDo x\n"), stop_after="expand_groups")
    assert [type(stage) for stage in early.stages] == [Parsed, Checked, Expanded]
    with pytest.raises(ValueError, match="stopped before its Lowered stage"):
        early.stage(Lowered)


def test_the_ir_has_no_memory_sentences_and_no_perfect_tense() -> None:
    spec = compiled(
        "sensors: [s1]\nactions: [x]\n---\nAfter each time s1, do x\nIf you have sensed s1 then do x\n"
    )
    for sentence in spec.spec.sentences:
        assert not isinstance(sentence.body, s.Memory)
        for expr in walk.body_exprs(sentence.body):
            assert not any(isinstance(node, s.Perfect | s.Quantified) for node in walk.preorder(expr))
    assert [m.form for m in spec.spec.memories] == ["*4 after each time", "1 perfect tense"]


# ---------------------------------------------------------------- the re-synthesis rules' pass


def test_collect_resynthesis_reads_each_rule_once_and_its_group() -> None:
    desugared = example1().stage(Desugared)
    assert collect_resynthesis(desugared.spec, Diagnostics()) == (
        gr1.Resynthesis("safe_new_region", "Safe"),
        gr1.Resynthesis("dangerous_new_region", "Dangerous"),
    )
    assert example1().spec.resynthesis == collect_resynthesis(desugared.spec, Diagnostics())


def test_collect_resynthesis_skips_do_not_and_needs_a_sensor_for_add_to() -> None:
    text = "sensors: [s1]\nactions: [x]\n---\nGroup G is x\n"
    text += "If you are sensing s1 then do not re-synthesize\nDo x\n"
    assert collect_resynthesis(compiled(text).spec, Diagnostics()) == ()
    desugared = compiled(text)
    no_sensor = s.Requirement(
        s.Safety(s.And(s.Name("resynthesize"), s.AddTo(s.Name("G"), Span(3, 4))), "sys")
    )
    spec = replace(desugared.spec, sentences=(s.Sentence(0, "", no_sensor),))
    diagnostics = Diagnostics()
    assert collect_resynthesis(spec, diagnostics) == ()
    assert [(d.code, d.span) for d in diagnostics.items] == [("add-to-needs-sensor", Span(3, 4))]
    assert isinstance(spec, ir.Spec)


# ---------------------------------------------------------------- re-synthesis without re-parsing


def test_grow_mission_adds_the_region_to_the_map_and_its_group() -> None:
    compilation = example1()
    rule = gr1.Resynthesis("dangerous_new_region", "Dangerous")
    grown = grow_mission(compilation.stage(Checked), compilation.spec, rule, DANGER1, Diagnostics())
    assert isinstance(grown, Parsed) and grown.unit.world is not None
    assert grown.unit.world.names[-1] == "danger1"
    groups = [sentence for sentence in grown.syntax.sentences if isinstance(sentence.body, s.GroupDef)]
    dangerous = [g for g in groups if g.body.name.name == "Dangerous"]
    assert dangerous[0].text.endswith(", danger1") and dangerous[0].body.members[-1].name == "danger1"


def test_resynthesis_works_from_the_checked_program_not_the_text() -> None:
    compilation = example1()
    expected = resynthesize_spec(compilation, DANGER1, thesis_snapshot(compilation))
    # The spec text is never read again: a compilation whose source says nothing resynthesizes the same.
    blank = replace(compilation.unit, source=Source(compilation.unit.source.path, ""))
    stages = tuple(replace(st, unit=blank) for st in compilation.stages)
    silent = replace(compilation, unit=blank, stages=stages)
    again = resynthesize_spec(silent, DANGER1, thesis_snapshot(compilation))
    assert again.spec == expected.spec and again.dumps == expected.dumps


def test_a_discovery_that_cannot_join_is_reported_before_any_pass() -> None:
    compilation = example1()
    far = Discovery(
        replace(DANGER1.region, name="far", points=((50, 50), (51, 50), (51, 51), (50, 51))), DANGER1.sensor
    )
    with pytest.raises(CompileError) as error:
        resynthesize_spec(compilation, far, thesis_snapshot(compilation))
    assert [d.code for d in error.value.diagnostics] == ["isolated-region"]
    assert isinstance(thesis_snapshot(compilation), Snapshot)


def test_copies_range_over_the_condition_quantifiers_first() -> None:
    text = (
        "map: maps/example1.map.yaml\nsensors: [s1, s2]\n---\nGroup S is s1, s2\nGroup G is r0, r1\n"
        "Visit each G unless you are sensing each S\n"
    )
    path = ROOT / "specs" / "t.spec"
    read = lambda p: p.read_text(encoding="utf-8")  # noqa: E731
    compilation = compile_source(Source(str(path), text), read, stop_after="expand_groups")
    copies = [
        sentence.instance for sentence in compilation.stage(Expanded).spec.sentences if sentence.instance
    ]
    assert copies == [
        "each S = s1, each G = r0",
        "each S = s1, each G = r1",
        "each S = s2, each G = r0",
        "each S = s2, each G = r1",
    ]
