"""Diagnosis of unrealizable specs: categories on tiny specs, cores checked with the solver, real runs."""

from __future__ import annotations

import itertools
import json
import os
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from hindsight.backends.diagnosis_report import diagnosis_json, explain_unrealizable, render_diagnosis_text
from hindsight.backends.slugsin import read_slugsin
from hindsight.backends.solver import Realizable, Unrealizable, solve
from hindsight.backends.solver.counterplay import MAX_STEPS, Playout
from hindsight.backends.solver.diagnosis import check_assumptions, classify, diagnose
from hindsight.backends.solver.diagnosis_core import (
    FURTHER_BUDGET,
    Unit,
    ddmin,
    find_core,
    hitting_sets,
    short_formula,
)
from hindsight.backends.solver.diagnosis_game import translate_conjuncts
from hindsight.backends.solver.encoding import encode_spec, primed
from hindsight.compiler import gr1
from hindsight.compiler.gr1 import (
    And,
    Conjunct,
    Iff,
    Implies,
    Next,
    Not,
    Provenance,
    Sentence,
    Spec,
    Var,
    Variable,
)
from hindsight.compiler.pipeline import compile_file, compile_source
from hindsight.compiler.source import Source

ROOT = Path(__file__).resolve().parent.parent
UNREALIZABLE = ROOT / "specs" / "firefighting_unrealizable.spec"
SLUGS = ROOT / "bench" / "slugs"


@pytest.fixture(scope="module")
def firefighting() -> Spec:
    return compile_file(UNREALIZABLE).spec


# ---------------------------------------------------------------- tiny specs


def said(formula: gr1.Formula, sentence: int) -> Conjunct:
    return Conjunct(formula, Provenance("sentence", sentence))


def tiny(
    *,
    inputs: tuple[str, ...] = ("x",),
    outputs: tuple[str, ...] = ("y",),
    initial: gr1.Initial = "robotics",
    **parts: tuple[gr1.Formula, ...],
) -> Spec:
    """Return a spec with one sentence per formula, numbered across the parts in PARTS order."""
    conjuncts: dict[str, tuple[Conjunct, ...]] = {}
    sentences: list[Sentence] = []
    for part in gr1.PARTS:
        chosen = []
        for formula in parts.get(part, ()):
            index = len(sentences)
            sentences.append(Sentence(index, index + 1, f"{part} {gr1.show(formula)}"))
            chosen.append(said(formula, index))
        conjuncts[part] = tuple(chosen)
    variables = tuple(Variable(name, "sensor") for name in inputs) + tuple(
        Variable(name, "action") for name in outputs
    )
    return Spec(variables, initial=initial, sentences=tuple(sentences), name="tiny", **conjuncts)


x, y, a = Var("x"), Var("y"), Var("a")

CATEGORIES: dict[str, Spec] = {
    "sys-init-unsatisfiable": tiny(initial="standard", sys_init=(y, Not(y))),
    "sys-safety-unsatisfiable": tiny(sys_safety=(Next(y), Not(Next(y)))),
    # a counter that must step on and has nowhere to go from its last value
    "sys-safety-dead-end": tiny(
        outputs=("a", "y"),
        sys_init=(Not(a), Not(y)),
        sys_safety=(
            Implies(And((Not(a), Not(y))), Next(a)),
            Implies(a, Next(y)),
            Not(y),
        ),
    ),
    # the first input x leaves the robot no legal move
    "init-inconsistent-with-safety": tiny(
        sys_safety=(Implies(Next(x), Next(y)), Implies(Next(x), Not(Next(y))))
    ),
    # y toggles and must be off whenever x comes: x twice in a row wins for the environment
    "safety-violation": tiny(
        sys_init=(y,), sys_safety=(Iff(Next(y), Not(y)), Implies(Next(x), Not(Next(y))))
    ),
    "goal-unsatisfiable": tiny(sys_safety=(Not(Next(y)),), sys_liveness=(Next(y),)),
    "goal-unreachable": tiny(
        sys_init=(Not(y),), sys_safety=(Implies(Not(y), Not(Next(y))),), sys_liveness=(y,)
    ),
    "goal-unrealizable": tiny(sys_liveness=(y, x)),
}


@pytest.mark.parametrize("kind", sorted(CATEGORIES))
def test_each_category_on_a_tiny_spec(kind: str) -> None:
    spec = CATEGORIES[kind]
    assert isinstance(solve(spec, strategy=False), Unrealizable)
    diagnosis = diagnose(spec)
    assert diagnosis.problems == ()
    assert diagnosis.category.kind == kind
    assert diagnosis.playout is not None
    check_run(spec, diagnosis.playout)
    assert diagnosis.core is not None and diagnosis.core.minimal
    check_core(spec, diagnosis.core.units)


def test_the_failing_goal_is_the_first_whose_addition_loses() -> None:
    diagnosis = diagnose(CATEGORIES["goal-unrealizable"])
    assert diagnosis.category.goal == 1  # "y" alone can be met; "x" is up to the environment
    assert diagnosis.playout is not None and diagnosis.playout.goal == 1
    assert [unit.text for unit in diagnosis.core.units] == ["sys_liveness x"]  # type: ignore[union-attr]


def test_a_realizable_spec_has_nothing_to_explain() -> None:
    spec = tiny(sys_liveness=(y,))
    diagnosis = diagnose(spec)
    assert diagnosis.category.kind == "realizable"
    assert diagnosis.core is None and diagnosis.playout is None


# ---------------------------------------------------------------- the firefighting example


def test_firefighting_core_is_the_three_sentences(firefighting: Spec) -> None:
    diagnosis = diagnose(firefighting)
    assert diagnosis.category.kind == "goal-unrealizable" and diagnosis.category.goal == 0
    core = diagnosis.core
    assert core is not None and core.minimal
    assert [(unit.line, unit.text) for unit in core.units] == [
        (23, "Always not deck unless you are not sensing fire"),
        (33, "If you are sensing person then stay there"),
        (36, "Visit deck"),
    ]
    check_core(firefighting, core.units)
    # the second problem: fire forbids the living room, people pin the robot there
    assert [25, 33, 36] in [[unit.line for unit in alternative] for alternative in core.alternatives]
    for alternative in core.alternatives:
        check_core(firefighting, alternative)
    assert [unit.line for unit in core.shared] == [33]
    assert core.complete


def test_a_spent_budget_for_further_cores_keeps_the_first_and_says_the_search_stopped(
    firefighting: Spec,
) -> None:
    """With no checks left for further cores, the first core is still minimal; the report does not say
    the list is complete, and says why it stopped."""
    unlimited = diagnose(firefighting, further_share=None)
    whole = unlimited.core
    core = find_core(firefighting, translate_conjuncts(firefighting), further_share=0.0)
    assert whole is not None and whole.complete and core.minimal
    assert core.units == whole.units or core.units in whole.alternatives
    check_core(firefighting, core.units)
    assert not core.complete and core.stopped == FURTHER_BUDGET
    assert core.solver_calls < whole.solver_calls
    for alternative in core.alternatives:  # only cores whose search ended: each is minimal
        assert alternative in (whole.units, *whole.alternatives)
    text = render_diagnosis_text(replace(unlimited, core=core))
    stopped = "the search stopped at its budget of checks for further cores"
    if core.alternatives:
        assert f"  (there may be more cores: {stopped})" in text
    else:
        assert f"other cores: there may be some ({stopped})" in text
    assert "there may be" not in render_diagnosis_text(unlimited)


def test_firefighting_run_is_a_real_run(firefighting: Spec) -> None:
    diagnosis = diagnose(firefighting)
    assert diagnosis.playout is not None
    check_run(firefighting, diagnosis.playout)
    # the story of the first core: fire closes the deck, a person pins the robot, in turn, forever
    assert diagnosis.playout.ending == "loop" and diagnosis.playout.goal == 0
    loop = diagnosis.playout.steps[diagnosis.playout.loop_start :]
    assert "deck" not in {step.region for step in loop}
    assert {"fire", "person"} <= {sensor for step in loop for sensor in step.sensors}
    regions = {step.region for step in diagnosis.playout.steps}
    assert regions <= set(firefighting.regions.regions)  # type: ignore[union-attr]
    assert diagnosis.playout.steps[0].region == "porch"


def test_the_repaired_firefighting_spec_is_realizable_and_has_no_warnings() -> None:
    spec = compile_file(ROOT / "specs" / "firefighting.spec").spec
    assert isinstance(solve(spec, strategy=False), Realizable)
    assert diagnose(spec).category.kind == "realizable"
    assert check_assumptions(spec) == ()


# ---------------------------------------------------------------- slugs' files


def test_slugs_unrealizable1_is_a_goal_the_environment_prevents_forever() -> None:
    path = SLUGS / "unrealizable1.slugsin"
    spec = read_slugsin(path.read_text(encoding="utf-8"), str(path))
    diagnosis = diagnose(spec)
    assert (diagnosis.category.kind, diagnosis.category.goal) == ("goal-unrealizable", 0)
    assert diagnosis.playout is not None and diagnosis.playout.ending == "loop"
    check_run(spec, diagnosis.playout)
    assert [unit.line for unit in diagnosis.core.units] == [24]  # type: ignore[union-attr]


@pytest.mark.parametrize(
    "name", ["cinderella_stepmother_n5c2_6_by_4.slugsin", "factory_assembly_5x4_1_0errors.slugsin"]
)
def test_slugs_unrealizable_benchmarks_get_a_category(name: str) -> None:
    path = SLUGS / name
    spec = read_slugsin(path.read_text(encoding="utf-8"), str(path))
    bdds = translate_conjuncts(spec)
    assert classify(spec, bdds.encoding(bdds.everything())).kind == "safety-violation"


def test_cinderella_diagnosis_is_a_deadlock_within_budget() -> None:
    path = SLUGS / "cinderella_stepmother_n5c2_6_by_4.slugsin"
    spec = read_slugsin(path.read_text(encoding="utf-8"), str(path))
    diagnosis = diagnose(spec, core_seconds=5.0)
    assert diagnosis.problems == ()
    assert diagnosis.playout is not None and diagnosis.playout.ending == "deadlock"
    check_run(spec, diagnosis.playout)
    assert diagnosis.core is not None and diagnosis.core.units
    assert all(unit.line is not None for unit in diagnosis.core.units)


# ---------------------------------------------------------------- assumptions


@pytest.mark.parametrize(
    ("kind", "spec"),
    [
        ("env-init-unsatisfiable", tiny(env_init=(x, Not(x)), sys_liveness=(y,))),
        ("no-start", tiny(sys_init=(y, Not(y)))),
        ("env-safety-unsatisfiable", tiny(env_safety=(Next(x), Not(Next(x))))),
        ("env-safety-forced", tiny(env_safety=(Not(y),))),
        ("env-goal-unsatisfiable", tiny(env_safety=(Not(Next(x)),), env_liveness=(Next(x),))),
        ("env-goal-preventable", tiny(env_safety=(Implies(y, Not(Next(x))),), env_liveness=(x,))),
    ],
)
def test_assumption_warnings(kind: str, spec: Spec) -> None:
    assert isinstance(solve(spec, strategy=False), Realizable)
    assert [warning.kind for warning in check_assumptions(spec)] == [kind]


# ---------------------------------------------------------------- delta debugging


@pytest.mark.parametrize(
    ("needed", "size"), [({3, 7}, 10), ({0}, 5), ({1, 2, 3, 4}, 6), (set(), 4), ({5}, 6)]
)
def test_ddmin_finds_a_one_minimal_set(needed: set[int], size: int) -> None:
    def loses(chosen: frozenset[int]) -> bool:
        return needed <= chosen

    assert sorted(ddmin(list(range(size)), loses)) == sorted(needed)


def test_ddmin_result_is_one_minimal_for_disjunctive_failures() -> None:
    def loses(chosen: frozenset[int]) -> bool:
        return {1, 4} <= chosen or {2, 6, 7} <= chosen

    found = set(ddmin(list(range(9)), loses))
    assert loses(frozenset(found))
    assert all(not loses(frozenset(found - {u})) for u in found)


# ---------------------------------------------------------------- rendering


def test_report_text_and_json(firefighting: Spec) -> None:
    text, data = explain_unrealizable(firefighting, "specs/firefighting_unrealizable.spec")
    assert 'goal 0, "Visit deck" (line 36)' in text.splitlines()[1]
    for line, sentence in [
        (23, "Always not deck unless"),
        (33, "If you are sensing person"),
        (36, "Visit deck"),
    ]:
        assert f"  specs/firefighting_unrealizable.spec:{line}: {sentence}" in text
    assert "step  sensors" in text
    parsed = json.loads(data)
    assert data == json.dumps(parsed, sort_keys=True, indent=2) + "\n"
    assert [s["line"] for s in parsed["core"]["sentences"]] == [23, 33, 36]
    assert parsed["category"]["kind"] == "goal-unrealizable"
    again = diagnose(firefighting)
    assert render_diagnosis_text(again, "specs/firefighting_unrealizable.spec") == text
    assert diagnosis_json(again, "specs/firefighting_unrealizable.spec") == data


def test_diagnosis_never_raises_on_a_spec_it_cannot_encode() -> None:
    broken = tiny(sys_safety=(Var("undeclared"),))
    diagnosis = diagnose(broken)
    assert diagnosis.category.kind == "unknown" and diagnosis.problems
    assert "unrealizable" in render_diagnosis_text(diagnosis)


# ---------------------------------------------------------------- checks against the spec itself


def holds(part: tuple[Conjunct, ...], now: dict[str, bool], after: dict[str, bool]) -> bool:
    return all(gr1.evaluate(conjunct.formula, now, after) for conjunct in part)


def check_run(spec: Spec, playout: Playout) -> None:
    """Check a play-out against the spec's formulas, independently of the BDDs that made it."""
    states = [dict(step.values) for step in playout.steps]
    first = states[0]
    if playout.ending == "no-start":
        assert holds(spec.env_init, first, first)
        assert not any(holds(spec.sys_init, first | outputs, first) for outputs in valuations(spec.outputs))
        return
    assert holds(spec.env_init, first, first) and holds(spec.sys_init, first, first)
    moves = list(itertools.pairwise(states))
    if playout.ending == "loop":
        assert playout.loop_start is not None and playout.goal is not None
        assert states[-1] == states[playout.loop_start]
    for k, (now, after) in enumerate(moves):
        assert holds(spec.env_safety, now, after), f"environment move {k} breaks its assumptions"
        stuck = playout.ending == "deadlock" and k == len(moves) - 1
        if not stuck:
            assert holds(spec.sys_safety, now, after), f"robot move {k} breaks its safety"
    match playout.ending:
        case "deadlock":
            assert playout.steps[-1].stuck
            now, after = moves[-1]
            inputs = {name: after[name] for name in spec.inputs}
            assert not has_legal_move(spec, now, inputs), "the robot had a legal move"
        case "loop":
            loop = moves[playout.loop_start :]
            goal = spec.sys_liveness[playout.goal].formula  # type: ignore[index]
            assert not any(gr1.evaluate(goal, now, after) for now, after in loop)
            for assumption in spec.env_liveness:
                assert any(gr1.evaluate(assumption.formula, now, after) for now, after in loop)
        case "cut":
            assert len(playout.steps) > MAX_STEPS  # only a long run is cut; its moves were checked above
        case _:
            raise AssertionError(f"unexpected ending {playout.ending}")


BRUTE_FORCE_OUTPUTS = 12  # beyond this many outputs, ask the solver's own encoder instead


def has_legal_move(spec: Spec, now: dict[str, bool], inputs: dict[str, bool]) -> bool:
    """Return whether some outputs follow every robot safety conjunct after `inputs`."""
    if len(spec.outputs) <= BRUTE_FORCE_OUTPUTS:
        return any(holds(spec.sys_safety, now, inputs | outputs) for outputs in valuations(spec.outputs))
    encoding = encode_spec(spec, reorder=False)
    moves = encoding.bdd.true
    given = now | {primed(name): value for name, value in inputs.items()}
    for part in encoding.sys_safety.parts:
        moves &= encoding.bdd.let(given, part)
    return moves != encoding.bdd.false


def valuations(names: tuple[str, ...]) -> list[dict[str, bool]]:
    return [
        dict(zip(names, bits, strict=True)) for bits in itertools.product((False, True), repeat=len(names))
    ]


def restrict(spec: Spec, kept: tuple[Unit, ...]) -> Spec:
    """Return the spec with only the kept units' system conjuncts (and every fixed conjunct)."""
    keep = {(part, k) for unit in kept for part, k in unit.conjuncts}
    removable = ("sys_safety", "sys_liveness") + (("sys_init",) if spec.initial == "standard" else ())

    def kept_part(part: gr1.Part) -> tuple[Conjunct, ...]:
        return tuple(
            conjunct
            for k, conjunct in enumerate(spec.part(part))
            if conjunct.provenance.origin in ("topology", "encoding") or (part, k) in keep
        )

    return replace(spec, **{part: kept_part(part) for part in removable})  # type: ignore[arg-type]


def check_core(spec: Spec, core: tuple[Unit, ...]) -> None:
    """Check with the solver itself that the core loses and that dropping any one unit wins."""
    assert isinstance(solve(restrict(spec, core), strategy=False), Unrealizable)
    for unit in core:
        rest = tuple(other for other in core if other is not unit)
        assert isinstance(solve(restrict(spec, rest), strategy=False), Realizable), unit.text


def testhitting_sets_are_the_minimal_ways_to_break_every_core() -> None:
    assert hitting_sets([[1, 2], [2, 3]]) == [frozenset({2}), frozenset({1, 3})]
    assert hitting_sets([[0]]) == [frozenset({0})]
    assert hitting_sets([list(range(k * 10, k * 10 + 10)) for k in range(4)]) is None  # 10^4 ways


def test_slugsin_cores_are_file_lines() -> None:
    path = SLUGS / "unrealizable1.slugsin"
    spec = read_slugsin(path.read_text(encoding="utf-8"), str(path))
    text = render_diagnosis_text(diagnose(spec), "unrealizable1.slugsin")
    assert "  unrealizable1.slugsin:24: robot goal: a & b\n" in text


def test_one_hot_regions_give_the_same_core_and_a_real_run() -> None:
    text = UNREALIZABLE.read_text(encoding="utf-8").replace("encoding: binary", "encoding: one-hot")
    spec = compile_source(Source(str(UNREALIZABLE), text)).spec
    assert spec.regions is not None and spec.regions.kind == "one-hot"
    diagnosis = diagnose(spec)
    assert diagnosis.core is not None
    assert [unit.line for unit in diagnosis.core.units] == [23, 33, 36]
    assert diagnosis.playout is not None
    check_run(spec, diagnosis.playout)
    assert all(step.region in spec.regions.regions for step in diagnosis.playout.steps)


def test_the_report_is_the_same_under_other_hash_seeds() -> None:
    program = (
        "from hindsight.compiler.pipeline import compile_file\n"
        "from hindsight.backends.diagnosis_report import explain_unrealizable\n"
        f"text, data = explain_unrealizable(compile_file({str(UNREALIZABLE)!r}).spec, 'x.spec')\n"
        "print(text + data, end='')\n"
    )
    outputs = {
        subprocess.run(
            [sys.executable, "-c", program],
            cwd=ROOT,
            env={**os.environ, "PYTHONHASHSEED": seed},
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        for seed in ("1", "2")
    }
    assert len(outputs) == 1


def test_the_worked_example_in_the_docs_is_the_real_output(firefighting: Spec) -> None:
    docs = (ROOT / "docs" / "diagnosis.md").read_text(encoding="utf-8")
    text, _ = explain_unrealizable(firefighting, "specs/firefighting_unrealizable.spec")
    assert f"```\n{text}```\n" in docs


@given(
    st.lists(st.frozensets(st.integers(0, 11), min_size=1, max_size=4), min_size=1, max_size=4),
    st.integers(1, 12),
)
def test_ddmin_is_one_minimal_on_random_monotone_failures(cores: list[frozenset[int]], size: int) -> None:
    items = list(range(size))

    def loses(chosen: frozenset[int]) -> bool:
        return any(core <= chosen for core in cores)

    if not loses(frozenset(items)):
        return
    found = frozenset(ddmin(items, loses))
    assert loses(found)
    assert all(not loses(found - {u}) for u in found)


def test_huge_formulas_are_not_printed() -> None:
    shared: gr1.Formula = x
    for _ in range(40):  # a DAG of 40 nodes whose tree has 2^40 leaves
        shared = And((shared, shared))
    assert short_formula(shared, 100) is None
    assert short_formula(And((x, Not(y))), 100) == "x & !y"
    assert short_formula(And(tuple(Var(f"v{k}") for k in range(50))), 20) == "v0 & v1 & v2 & v3..."


def test_the_first_core_fails_the_way_the_spec_does() -> None:
    # a safety violation (two sentences) and, smaller, a goal the environment controls (one sentence)
    spec = tiny(
        sys_init=(y,),
        sys_safety=(Iff(Next(y), Not(y)), Implies(Next(x), Not(Next(y)))),
        sys_liveness=(x,),
    )
    diagnosis = diagnose(spec)
    assert diagnosis.category.kind == "safety-violation"
    assert diagnosis.core is not None
    assert [unit.line for unit in diagnosis.core.units] == [2, 3]
    assert [[unit.line for unit in core] for core in diagnosis.core.alternatives] == [[4]]
    assert diagnosis.playout is not None and diagnosis.playout.ending == "deadlock"
    check_run(spec, diagnosis.playout)
