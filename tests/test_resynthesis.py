"""Re-synthesis (thesis Section 4.2): thesis Example 1 discovering danger1 then safe1, Algorithm 3's goal
orders, the snapshot as initial state, realizability and verification, bad discoveries, determinism."""

from __future__ import annotations

import os
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest

from hindsight.backends import TARGETS
from hindsight.backends.explain import emit_explain
from hindsight.backends.gr1_text import read_gr1
from hindsight.backends.solver import Realizable, solve
from hindsight.backends.vacuity import find_vacuous_goals
from hindsight.backends.verifier.verify import verify
from hindsight.compiler import gr1, maps
from hindsight.compiler.diagnostics import CompileError, Diagnostics, render_all
from hindsight.compiler.gr1 import Formula, Implies, Next, Not, Or, Var
from hindsight.compiler.passes.encode_regions import region_cubes
from hindsight.compiler.passes.validate_gr1 import validate_gr1
from hindsight.compiler.pipeline import PASS_NAMES, Compilation, Validated, compile_file, compile_source
from hindsight.compiler.resynthesis import (
    SNAPSHOT_KINDS,
    Discovery,
    Snapshot,
    goal_keys,
    reorder_goals,
    resynthesize_spec,
    vacuously_met,
)
from hindsight.compiler.source import Source, Span

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE1 = ROOT / "specs" / "thesis" / "example1_search_and_rescue.spec"
NO_SPAN = Span(0, 0)


def rect(name: str, x0: float, y0: float, x1: float, y1: float) -> maps.Region:
    return maps.Region(name, ((x0, y0), (x1, y0), (x1, y1), (x0, y1)), NO_SPAN)


# Section 4.1.2: danger1 borders the corridor r2 (on its east side; it only touches r1's corner), safe1
# borders r3 (on its north side).
DANGER1 = Discovery(rect("danger1", 6, 3, 8, 5), "dangerous_new_region")
SAFE1 = Discovery(rect("safe1", 0, 8, 4, 10), "safe_new_region")


def example1(exploration: str | None = None) -> Compilation:
    """Compile thesis Example 1, with an `exploration` header line when one is given."""
    text = EXAMPLE1.read_text(encoding="utf-8")
    if exploration is not None:
        text = text.replace("dialect: classic\n", f"dialect: classic\nexploration: {exploration}\n")
    return compile_source(Source(str(EXAMPLE1.relative_to(ROOT)), text), lambda p: (ROOT / p).read_text())


def snapshot(compilation: Compilation, region: str, goal: int, sensor: str, **values: bool) -> Snapshot:
    """The state when `sensor` fired in `region`: that sensor and resynthesize true, the rest as given."""
    spec = compilation.spec
    outputs = {v.name: values.get(v.name, False) for v in spec.variables if v.kind in SNAPSHOT_KINDS}
    outputs["resynthesize"] = True
    sensors = {name: name == sensor for name in spec.inputs}
    return Snapshot(region, outputs, sensors, goal)


# The thesis's snapshot (Section 4.2.3): danger1 is found on entering r2, with r2 visited, so the robot
# pursues goal 1 (`!guide -> r3`) of the goals r2, r3, Safe (numbered in source order after expansion).
def thesis_snapshot(compilation: Compilation) -> Snapshot:
    return snapshot(compilation, "r2", 1, "dangerous_new_region")


def goal(spec: gr1.Spec, guide: bool, *regions: str) -> Formula:
    """`guide -> r` or `!guide -> r0 | r1` over the spec's region encoding."""
    assert spec.regions is not None
    cubes = region_cubes(spec.regions)
    condition: Formula = Var("guide") if guide else Not(Var("guide"))
    return Implies(condition, gr1.disj(cubes[region] for region in regions))


def goals(spec: gr1.Spec) -> list[Formula]:
    return [conjunct.formula for conjunct in spec.sys_liveness]


def realizable(spec: gr1.Spec) -> Realizable:
    result = solve(spec)
    assert isinstance(result, Realizable) and result.automaton is not None
    assert verify(result.automaton, spec).ok
    return result


# ---------------------------------------------------------------- Algorithm 3 alone

OLD = ("r2", "r3", "safe")


@pytest.mark.parametrize(
    ("current", "exploration", "expected"),
    [
        (1, "depth-first", ["danger1", "r3", "safe", "r2"]),
        (1, "breadth-first", ["r3", "safe", "danger1", "r2"]),
        (0, "depth-first", ["danger1", "r2", "r3", "safe"]),  # nothing complete yet
        (0, "breadth-first", ["r2", "r3", "safe", "danger1"]),
        (2, "depth-first", ["danger1", "safe", "r2", "r3"]),  # the last goal: only it is incomplete
        (2, "breadth-first", ["safe", "danger1", "r2", "r3"]),
    ],
)
def test_reorder_goals_puts_new_goals_by_exploration(
    current: int, exploration: str, expected: list[str]
) -> None:
    new = ("r2", "r3", "danger1", "safe")  # the new compilation's source order
    order = reorder_goals(OLD, new, current, exploration)  # type: ignore[arg-type]
    assert [new[j] for j in order] == expected


def test_reorder_goals_without_new_goals_rotates_to_the_current_goal() -> None:
    for exploration in ("depth-first", "breadth-first"):
        assert reorder_goals(OLD, OLD, 1, exploration) == (1, 2, 0)  # type: ignore[arg-type]


def test_reorder_goals_keeps_the_old_order_of_an_already_reordered_spec() -> None:
    old = ("d", "r3", "safe", "r2")  # after one re-synthesis; the passes give source order again
    new = ("r2", "r3", "d", "safe", "s")
    order = reorder_goals(old, new, 2, "breadth-first")
    assert [new[j] for j in order] == ["safe", "r2", "s", "d", "r3"]


def test_reorder_goals_keeps_the_new_goals_in_their_order() -> None:
    order = reorder_goals(("a", "b"), ("x", "a", "y", "b"), 1, "depth-first")
    assert order == (0, 2, 3, 1)


def test_reorder_goals_on_a_spec_without_goals() -> None:
    assert reorder_goals((), (), 0, "depth-first") == ()
    assert reorder_goals((), ("a",), 0, "breadth-first") == (0,)


@pytest.mark.parametrize(
    ("old", "new", "current"),
    [(("a", "a"), ("a",), 0), (("a",), ("b", "b"), 0), (("a", "b"), ("a", "b"), 2), (("a",), ("a",), -1)],
)
def test_reorder_goals_rejects_what_no_compilation_gives(
    old: tuple[str, ...], new: tuple[str, ...], current: int
) -> None:
    with pytest.raises(ValueError):
        reorder_goals(old, new, current, "depth-first")


@pytest.mark.parametrize(
    ("current", "unmet", "exploration", "expected"),
    [
        # r2 was only passed (its condition false), never met: incomplete although numbered below 1
        (1, {0}, "depth-first", ["danger1", "r2", "r3", "safe"]),
        (1, {0}, "breadth-first", ["r2", "r3", "safe", "danger1"]),
        (2, {0}, "depth-first", ["danger1", "r2", "safe", "r3"]),  # r3 met, r2 not
        (2, {1}, "breadth-first", ["r3", "safe", "danger1", "r2"]),
        (1, {1, 2}, "depth-first", ["danger1", "r3", "safe", "r2"]),  # unmet and incomplete anyway
    ],
)
def test_reorder_goals_counts_a_goal_never_met_as_incomplete(
    current: int, unmet: set[int], exploration: str, expected: list[str]
) -> None:
    new = ("r2", "r3", "danger1", "safe")
    order = reorder_goals(OLD, new, current, exploration, unmet)  # type: ignore[arg-type]
    assert [new[j] for j in order] == expected


def test_reorder_goals_rejects_unmet_goals_it_does_not_have() -> None:
    with pytest.raises(ValueError, match="unmet goals"):
        reorder_goals(OLD, OLD, 1, "depth-first", {3})


def test_a_goal_is_met_vacuously_only_when_neither_its_condition_nor_its_requirement_holds() -> None:
    goal = Implies(Not(Var("carrying")), Var("classroom2"))
    assert vacuously_met(goal, {"carrying": True, "classroom2": False})
    assert not vacuously_met(goal, {"carrying": True, "classroom2": True})  # there: visited
    assert not vacuously_met(goal, {"carrying": False, "classroom2": True})
    assert not vacuously_met(Var("classroom2"), {"classroom2": True})  # not an implication


def test_a_snapshot_with_unmet_goals_orders_them_as_incomplete() -> None:
    compilation = example1("depth-first")
    plain = resynthesize_spec(compilation, DANGER1, thesis_snapshot(compilation))
    only_passed = replace(thesis_snapshot(compilation), unmet=frozenset({0}))
    passed = resynthesize_spec(compilation, DANGER1, only_passed)
    spec = plain.spec
    assert goals(spec) == [
        goal(spec, False, "danger1"),
        goal(spec, False, "r3"),
        goal(spec, True, "r0", "r1"),
        goal(spec, False, "r2"),
    ]
    assert goals(passed.spec) == [  # r2 only passed (guide on): not complete
        goal(spec, False, "danger1"),
        goal(spec, False, "r2"),
        goal(spec, False, "r3"),
        goal(spec, True, "r0", "r1"),
    ]


# ---------------------------------------------------------------- Example 1: danger1


def test_danger1_joins_the_map_next_to_r2_only() -> None:
    result = resynthesize_spec(example1(), DANGER1, thesis_snapshot(example1()))
    world = result.unit.world
    assert world is not None
    assert world.names == ("r0", "r1", "r2", "r3", "danger1")
    assert world.neighbours("danger1") == ("r2",)
    assert world.neighbours("r2") == ("danger1", "r0", "r1", "r3")
    assert world.neighbours("r1") == ("r2",)  # a corner touch is not a doorway
    assert result.spec.regions is not None and len(result.spec.regions.bits) == 3


def test_danger1_joins_the_dangerous_group() -> None:
    result = resynthesize_spec(example1(), DANGER1, thesis_snapshot(example1()))
    assert dict(result.spec.groups) == {"Safe": ("r0", "r1"), "Dangerous": ("r2", "r3", "danger1")}
    texts = [sentence.text for sentence in result.spec.sentences]
    assert texts[1] == "Group Dangerous is r2, r3, danger1"
    assert texts[0] == "Group Safe is r0, r1"


def test_topology_is_the_thesis_section_4_2_2_formula() -> None:
    spec = resynthesize_spec(example1(), DANGER1, thesis_snapshot(example1())).spec
    assert spec.regions is not None
    cubes = region_cubes(spec.regions)

    def moves(region: str, *targets: str) -> Formula:
        return Implies(cubes[region], gr1.disj(gr1.prime_atoms(cubes[t]) for t in (region, *targets)))

    topology = [c.formula for c in spec.sys_safety if c.provenance.origin == "topology"]
    assert topology == [
        moves("r0", "r2"),
        moves("r1", "r2"),
        moves("r2", "r0", "r1", "r3", "danger1"),
        moves("r3", "r2"),
        moves("danger1", "r2"),
    ]


def test_goals_follow_algorithm_3_depth_first() -> None:
    spec = resynthesize_spec(example1(), DANGER1, thesis_snapshot(example1())).spec
    assert goals(spec) == [
        goal(spec, False, "danger1"),  # new
        goal(spec, False, "r3"),  # incomplete: the goal being pursued, and the ones after it
        goal(spec, True, "r0", "r1"),
        goal(spec, False, "r2"),  # complete
    ]


def test_goals_follow_algorithm_3_breadth_first() -> None:
    compilation = example1("breadth-first")
    spec = resynthesize_spec(compilation, DANGER1, thesis_snapshot(compilation)).spec
    assert goals(spec) == [
        goal(spec, False, "r3"),
        goal(spec, True, "r0", "r1"),
        goal(spec, False, "danger1"),
        goal(spec, False, "r2"),
    ]


@pytest.mark.parametrize(
    ("exploration", "thesis"),
    [("depth-first", ["danger1", "r3", "r2"]), ("breadth-first", ["r3", "danger1", "r2"])],
)
def test_the_dangerous_goals_are_in_the_thesis_order(exploration: str, thesis: list[str]) -> None:
    """Section 4.2.3 prints the Safe goal last; Algorithm 3 puts it among the incomplete goals
    (docs/memory.md); the goals of the group that grew are in exactly the printed order."""
    compilation = example1(exploration)
    spec = resynthesize_spec(compilation, DANGER1, thesis_snapshot(compilation)).spec
    dangerous = [g for g in goals(spec) if isinstance(g, Implies) and isinstance(g.left, Not)]
    assert dangerous == [goal(spec, False, region) for region in thesis]


def test_the_snapshot_is_the_only_initial_state() -> None:
    compilation = example1()
    state = snapshot(compilation, "r2", 1, "dangerous_new_region", guide=True)
    spec = resynthesize_spec(compilation, DANGER1, state).spec
    assert spec.regions is not None
    cube = region_cubes(spec.regions)["r2"]
    assert [c.formula for c in spec.env_init] == [
        Not(Var("safe_new_region")),
        Not(Var("dangerous_new_region")),
    ]
    snapshot_init = [c.formula for c in spec.sys_init if c.provenance.origin == "resynthesis"]
    assert snapshot_init == [cube, Var("guide"), Not(Var("resynthesize"))]
    assert {c.provenance.origin for c in spec.env_init + spec.sys_init} == {"resynthesis", "encoding"}
    notes = [c.provenance.note for c in spec.env_init]
    assert notes == ["safe_new_region = false (snapshot)", "dangerous_new_region = false (reset)"]
    automaton = realizable(spec).automaton
    assert automaton is not None and len(automaton.initial) == 1
    first = automaton.states[automaton.initial[0]]
    values = dict(zip(automaton.inputs + automaton.outputs, first.values, strict=True))
    assert values["guide"] and not values["resynthesize"] and not values["dangerous_new_region"]
    assert (values["bit0"], values["bit1"], values["bit2"]) == spec.regions.codes[2]


def test_the_result_validates_and_is_realizable_and_verified() -> None:
    result = resynthesize_spec(example1(), DANGER1, thesis_snapshot(example1()))
    diagnostics = Diagnostics()
    validate_gr1(result.spec, result.unit.source, diagnostics)
    assert not diagnostics.items
    assert [name for name, _ in result.dumps] == list(PASS_NAMES)
    assert result.dumps[-1][1] == gr1.dump(result.stage(Validated).spec)
    assert result.spec.name == "example1_search_and_rescue"
    realizable(result.spec)


def test_safe1_after_danger1() -> None:
    """The thesis's second discovery: safe1 next to r3, found on entering r3 while pursuing r3."""
    first = resynthesize_spec(example1(), DANGER1, thesis_snapshot(example1()))
    second = resynthesize_spec(first, SAFE1, snapshot(first, "r3", 1, "safe_new_region"))
    spec = second.spec
    world = second.unit.world
    assert world is not None and world.neighbours("safe1") == ("r3",)
    assert world.neighbours("r3") == ("r2", "safe1")
    assert dict(spec.groups) == {"Safe": ("r0", "r1", "safe1"), "Dangerous": ("r2", "r3", "danger1")}
    # `visit any Safe` widens but is no new goal: the goals rotate to r3, the one being pursued.
    assert goals(spec) == [
        goal(spec, False, "r3"),
        goal(spec, True, "r0", "r1", "safe1"),
        goal(spec, False, "r2"),
        goal(spec, False, "danger1"),
    ]
    assert spec.regions is not None
    assert (
        next(c.formula for c in spec.sys_init if c.provenance.origin == "resynthesis")
        == region_cubes(spec.regions)["r3"]
    )
    realizable(spec)


def test_a_rule_without_group_only_grows_the_map() -> None:
    text = (
        "map: ../maps/example1.map.yaml\nsensors: [door]\n---\n"
        "Group Dangerous is r2, r3\nVisit all Dangerous\nIf you are sensing door then do re-synthesize\n"
    )
    compilation = compile_source(Source("specs/thesis/door.spec", text), lambda p: (ROOT / p).read_text())
    assert compilation.spec.resynthesis == (gr1.Resynthesis("door", None),)
    discovery = Discovery(rect("hall", 6, 3, 8, 5), "door")
    outputs = {v.name: False for v in compilation.spec.variables if v.kind in SNAPSHOT_KINDS}
    result = resynthesize_spec(compilation, discovery, Snapshot("r2", outputs, {"door": True}, 1))
    assert result.unit.world is not None and result.unit.world.neighbours("hall") == ("r2",)
    assert dict(result.spec.groups) == {"Dangerous": ("r2", "r3")}
    assert goal_keys(result.spec) == (goal_keys(compilation.spec)[1], goal_keys(compilation.spec)[0])
    realizable(result.spec)


def test_a_memory_the_new_region_brings_keeps_its_initial_rule() -> None:
    """Memory dialect: `Visit all Dangerous` keeps m_r2 and m_r3; m_danger1 is new and starts by its rule."""
    text = (
        "map: ../maps/example1.map.yaml\nsensors: [found]\n---\n"
        "Group Dangerous is r2, r3\nVisit all Dangerous\n"
        "If you are sensing found then do re-synthesize and add it into Dangerous\n"
    )
    compilation = compile_source(Source("specs/thesis/found.spec", text), lambda p: (ROOT / p).read_text())
    state = snapshot(compilation, "r2", 1, "found", m_r2=True)
    spec = resynthesize_spec(compilation, Discovery(DANGER1.region, "found"), state).spec
    assert spec.regions is not None
    init = {gr1.show(c.formula): c.provenance.origin for c in spec.sys_init}
    assert init["m_r2"] == init["!m_r3"] == "resynthesis"
    assert init["m_danger1 <-> " + gr1.show(region_cubes(spec.regions)["danger1"])] == "memory"
    assert [gr1.show(g) for g in goals(spec)] == ["m_danger1", "m_r3", "m_r2"]
    realizable(spec)


def test_one_hot_encoding() -> None:
    text = EXAMPLE1.read_text(encoding="utf-8").replace(
        "dialect: classic\n", "dialect: classic\nencoding: one-hot\n"
    )
    compilation = compile_source(Source("specs/thesis/onehot.spec", text), lambda p: (ROOT / p).read_text())
    spec = resynthesize_spec(compilation, DANGER1, thesis_snapshot(compilation)).spec
    assert next(c.formula for c in spec.sys_init if c.provenance.origin == "resynthesis") == Var("r2")
    assert Implies(Var("danger1"), Or((Next(Var("danger1")), Next(Var("r2"))))) in [
        c.formula for c in spec.sys_safety
    ]
    realizable(spec)


# ---------------------------------------------------------------- bad discoveries and snapshots


def discovery_error(region: maps.Region, sensor: str = "dangerous_new_region") -> str:
    compilation = example1()
    with pytest.raises(CompileError) as caught:
        resynthesize_spec(compilation, Discovery(region, sensor), thesis_snapshot(compilation))
    return render_all(caught.value.diagnostics)


def test_an_overlapping_region_is_a_diagnostic() -> None:
    assert discovery_error(rect("danger1", 5, 4, 7, 6)) == (
        "<region discovered by dangerous_new_region>:1:9: error: regions 'r2' and 'danger1' overlap (1 m²)"
        " [overlapping-regions]\n"
        "     1 | - name: danger1\n"
        "       |         ^^^^^^^\n"
        "  hint: 'r2' is on line 9 of specs/thesis/../maps/example1.map.yaml; regions may share edges but"
        " not area\n"
        "1 error\n"
    )


def test_a_region_away_from_the_map_is_a_diagnostic() -> None:
    shown = discovery_error(rect("danger1", 10, 10, 11, 11))
    assert "error: the new region 'danger1' shares no edge with a known region [isolated-region]" in shown
    corner = discovery_error(rect("danger1", 6, 5, 7, 6))  # touches r2's corner (6, 5) only
    assert "[isolated-region]" in corner


@pytest.mark.parametrize(
    ("name", "code"),
    [
        ("r1", "duplicate-region"),
        ("guide", "duplicate-name"),
        ("Safe", "duplicate-name"),
        ("resynthesize", "duplicate-name"),
        ("bit0", "bad-region-name"),
        ("and", "bad-region-name"),
    ],
)
def test_a_taken_or_reserved_name_is_a_diagnostic(name: str, code: str) -> None:
    shown = discovery_error(rect(name, 6, 3, 8, 5))
    assert f"[{code}]" in shown and "Traceback" not in shown
    assert shown.startswith("<region discovered by dangerous_new_region>:1:9: error: ")


def test_a_bad_polygon_is_a_diagnostic() -> None:
    line = maps.Region("danger1", ((6, 3), (8, 3), (7, 3)), NO_SPAN)
    assert "[self-intersecting-region]" in discovery_error(line)
    assert "[too-few-points]" in discovery_error(maps.Region("danger1", ((6, 3), (8, 3)), NO_SPAN))


def test_a_discovery_points_into_the_file_that_describes_it() -> None:
    text = "hidden:\n  - name: danger1\n"
    source = Source("specs/scenario.yaml", text)
    start = text.index("danger1")
    region = maps.Region("danger1", rect("danger1", 5, 4, 7, 6).points, Span(start, start + 7))
    compilation = example1()
    with pytest.raises(CompileError) as caught:
        resynthesize_spec(
            compilation, Discovery(region, "dangerous_new_region", source), thesis_snapshot(compilation)
        )
    assert render_all(caught.value.diagnostics).startswith(
        "specs/scenario.yaml:2:11: error: regions 'r2' and"
    )


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"region": "danger1"}, "the robot's region 'danger1' is not on the map"),
        ({"goal": 3}, "goal 3 is not one of the spec's 3 goals"),
        ({"unmet": frozenset({0, 3})}, "the unmet goals 3 are not goals of the spec"),
        ({"outputs": {"guide": False}}, "no value for the outputs resynthesize"),
        (
            {"sensors": {"safe_new_region": False, "dangerous_new_region": True, "fire": True}},
            "fire are not inputs",
        ),
    ],
)
def test_a_snapshot_that_does_not_fit_is_a_bug_of_the_caller(change: dict[str, object], message: str) -> None:
    compilation = example1()
    state = thesis_snapshot(compilation)
    fields: dict[str, object] = {
        "region": state.region,
        "outputs": state.outputs,
        "sensors": state.sensors,
        "goal": state.goal,
    }
    fields.update(change)
    with pytest.raises(ValueError, match=message):
        resynthesize_spec(compilation, DANGER1, Snapshot(**fields))  # type: ignore[arg-type]


def test_a_sensor_without_rule_is_a_bug_of_the_caller() -> None:
    compilation = example1()
    with pytest.raises(ValueError, match="'guide' triggers no re-synthesis rule"):
        resynthesize_spec(compilation, Discovery(DANGER1.region, "guide"), thesis_snapshot(compilation))


# ---------------------------------------------------------------- determinism

SCRIPT = """
from hindsight.compiler import gr1
from hindsight.compiler.pipeline import compile_file
from tests.test_resynthesis import DANGER1, SAFE1, EXAMPLE1, resynthesize_spec, snapshot, thesis_snapshot
first = resynthesize_spec(compile_file(EXAMPLE1), DANGER1, thesis_snapshot(compile_file(EXAMPLE1)))
second = resynthesize_spec(first, SAFE1, snapshot(first, "r3", 1, "safe_new_region"))
print(gr1.dump(first.spec) + gr1.dump(second.spec), end="")
"""


def test_the_same_inputs_give_the_same_spec_under_any_hash_seed() -> None:
    compilation = compile_file(EXAMPLE1)
    here = gr1.dump(resynthesize_spec(compilation, DANGER1, thesis_snapshot(compilation)).spec)
    assert here == gr1.dump(resynthesize_spec(compilation, DANGER1, thesis_snapshot(compilation)).spec)
    outputs = []
    for seed in ("0", "12345"):
        environment = {**os.environ, "PYTHONHASHSEED": seed}
        run = subprocess.run(
            [sys.executable, "-c", SCRIPT],
            cwd=ROOT,
            env=environment,
            capture_output=True,
            text=True,
            check=True,
        )
        outputs.append(run.stdout)
    assert outputs[0] == outputs[1]
    assert outputs[0].startswith(here)


def test_every_backend_writes_the_result_and_its_gr1_text_reads_back() -> None:
    spec = resynthesize_spec(example1(), DANGER1, thesis_snapshot(example1())).spec
    texts = {name: emit(spec) for name, (emit, _) in TARGETS.items()}
    assert "resynthesis: dangerous_new_region = false (reset)" in texts["gr1"]
    assert "resynthesis" in emit_explain(spec, find_vacuous_goals(spec))
    again = read_gr1(texts["gr1"], "example1.gr1")
    for part in gr1.PARTS:
        assert [c.formula for c in again.part(part)] == [c.formula for c in spec.part(part)]
    assert again.groups == spec.groups and again.regions == spec.regions
