"""The thesis's traps in the memory grammar (docs/memory.md), checked by running the memory rules.

`you have visited all G` and perfect-tense clauses joined by "and" mean that each event has happened,
at any times; the memory rules are played over a trace of events (every memory value of each step
found by brute force over the rule's conjuncts, and checked to be the only one), so a memory that only
a single step with all events could set fails here.
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import cast

import pytest

from hindsight.compiler import gr1
from hindsight.compiler.diagnostics import CompileError
from hindsight.compiler.pipeline import compile_source
from hindsight.compiler.source import Source

ROOT = Path(__file__).resolve().parent.parent
HEADER = """map: maps/restaurant.map.yaml
sensors: [truck, customer, order, found]
actions: [wear_tux, greet]
dialect: memory
---
Group dining_rooms is room1, room2, room3
"""
REGIONS = ("entrance", "check_in_desk", "loading_dock", "kitchen", "room1", "room2", "room3")


def lowered(sentences: str) -> gr1.Spec:
    path = ROOT / "specs" / "trap-example.spec"
    compilation = compile_source(Source(str(path), HEADER + sentences), stop_after="lower_to_gr1")
    return cast(gr1.Spec, compilation.lowered)


def memory_trace(spec: gr1.Spec, steps: Sequence[Mapping[str, bool]]) -> list[dict[str, bool]]:
    """Play the memory rules over steps (each names the true sensors, actions and region; the rest false)."""
    memories = [v.name for v in spec.variables if v.kind in ("memory", "env_memory")]
    others = [v.name for v in spec.variables if v.kind not in ("memory", "env_memory")]
    rules = [c.formula for part in gr1.PARTS for c in spec.part(part) if c.provenance.origin == "memory"]
    init = [f for f in rules if gr1.next_depth(f) == 0]
    update = [f for f in rules if gr1.next_depth(f) > 0]
    trace: list[dict[str, bool]] = []
    for step in steps:
        events = {name: bool(step.get(name, False)) for name in others}
        found = []
        for values in itertools.product((False, True), repeat=len(memories)):
            state = events | dict(zip(memories, values, strict=True))
            if trace:
                holds = all(gr1.evaluate(f, trace[-1], state) for f in update)
            else:
                holds = all(gr1.evaluate(f, state, state) for f in init)
            if holds:
                found.append(state)
        assert len(found) == 1, f"the memory rules leave {len(found)} choices at step {len(trace)}"
        trace.append(found[0])
    return trace


def at(region: str, **events: bool) -> dict[str, bool]:
    return {name: name == region for name in REGIONS} | events


def test_all_g_in_a_memory_condition_is_each_member_visited_at_any_time() -> None:
    spec = lowered("Once you have visited all dining_rooms then do greet from now on\n")
    names = [v.name for v in spec.variables if v.kind == "memory"]
    assert names == ["m_room1", "m_room2", "m_room3", "m_room1_room2_room3"]
    path = ["entrance", "check_in_desk", "room1", "room2", "room1", "check_in_desk", "room3", "entrance"]
    trace = memory_trace(spec, [at(region) for region in path])
    assert [state["m_room1_room2_room3"] for state in trace] == [False] * 6 + [True] * 2
    assert any(gr1.show(c.formula) == "m_room1_room2_room3' -> greet'" for c in spec.sys_safety)


def test_all_g_in_a_perfect_condition_outside_memory_sentences_is_each_member() -> None:
    spec = lowered("If you have visited all dining_rooms then do wear_tux\n")
    shown = [gr1.show(c.formula) for c in spec.sys_safety]
    assert "m_room1' & m_room2' & m_room3' -> wear_tux'" in shown
    trace = memory_trace(spec, [at("room3"), at("room2"), at("kitchen"), at("room1")])
    assert [all(state[f"m_room{i}"] for i in (1, 2, 3)) for state in trace] == [False] * 3 + [True]


def test_perfect_clauses_joined_by_and_each_have_their_own_memory() -> None:
    spec = lowered(
        "After you have sensed truck and you have visited kitchen then visit loading_dock repeatedly\n"
    )
    names = [v.name for v in spec.variables if v.kind == "memory"]
    assert names == ["m_truck", "m_kitchen", "m_truck_kitchen"]
    steps = [
        at("entrance"),
        at("check_in_desk", truck=True),
        at("check_in_desk"),
        at("kitchen"),
        at("kitchen"),
    ]
    trace = memory_trace(spec, steps)
    assert [state["m_truck_kitchen"] for state in trace] == [False, False, False, True, True]
    assert [gr1.show(c.formula) for c in spec.sys_liveness] == ["m_truck_kitchen -> loading_dock"]


def test_perfect_clauses_of_a_self_resetting_memory_reset_with_it() -> None:
    spec = lowered("After each time you have sensed truck and you have sensed customer, go to kitchen\n")
    steps = [
        at("entrance", truck=True),
        at("check_in_desk", customer=True),  # both have happened: set
        at("kitchen"),  # the requirement met: every memory of the sentence resets
        at("check_in_desk", customer=True),  # only the customer since then
        at("entrance"),
        at("entrance", truck=True),  # and now the truck: set again
    ]
    trace = memory_trace(spec, steps)
    assert [state["m_truck_customer_kitchen"] for state in trace] == [False, True, False, False, False, True]


def test_a_perfect_clause_with_a_present_one_is_remembered_and_the_other_read_then() -> None:
    spec = lowered("Once you have sensed truck and you are in kitchen then do wear_tux from now on\n")
    trace = memory_trace(
        spec, [at("entrance", truck=True), at("check_in_desk"), at("kitchen"), at("loading_dock")]
    )
    assert [state["m_truck_kitchen"] for state in trace] == [False, False, True, True]


def test_a_single_perfect_condition_keeps_its_one_memory() -> None:
    spec = lowered("Once you have sensed truck then do wear_tux from now on\n")
    assert [v.name for v in spec.variables if v.kind == "memory"] == ["m_truck"]


@pytest.mark.parametrize(
    ("sentence", "where"),
    [
        ("Environment starts with you have sensed truck", "an initial condition"),
        ("Robot starts in entrance with you have activated greet", "an initial condition"),
        ("While you have sensed customer then visit room2", "a 'while' condition"),
        (
            "Once you are sensing truck then always you have activated wear_tux from now on",
            "the requirement of a memory sentence",
        ),
    ],
)
def test_perfect_tense_where_it_means_nothing_is_a_located_error(sentence: str, where: str) -> None:
    with pytest.raises(CompileError) as raised:
        lowered(sentence + "\n")
    (diagnostic,) = [d for d in raised.value.diagnostics if d.severity == "error"]
    assert diagnostic.code == "perfect-tense-misplaced"
    assert where in diagnostic.message
    assert diagnostic.hint
    # located at the perfect-tense phrase itself
    assert diagnostic.span is not None
    text = (HEADER + sentence)[diagnostic.span.start : diagnostic.span.end]
    assert text.startswith("you have")


def test_eventually_sense_only_once_is_an_assumption_over_an_environment_memory() -> None:
    spec = lowered("Eventually sense truck only once\nRepeatedly visit kitchen\n")
    assert [(v.name, v.kind) for v in spec.variables if v.name.startswith("m_")] == [
        ("m_truck", "env_memory")
    ]
    assert [gr1.show(c.formula) for c in spec.env_liveness] == ["m_truck"]
    assert "m_truck -> !truck'" in [gr1.show(c.formula) for c in spec.env_safety]
    assert not any(c.provenance.origin == "memory" for c in spec.sys_safety + spec.sys_init)
    trace = memory_trace(spec, [at("entrance"), at("entrance", truck=True), at("kitchen")])
    assert [state["m_truck"] for state in trace] == [False, True, True]


def test_eventually_do_only_once_still_needs_a_goal_for_the_robot() -> None:
    with pytest.raises(CompileError) as raised:
        lowered("Eventually do wear_tux only once\n")
    assert [d.code for d in raised.value.diagnostics if d.severity == "error"] == ["memory-needs-liveness"]


def test_a_bare_new_region_sensor_is_read_when_the_robot_re_synthesizes() -> None:
    spec = lowered(
        "If found then do re-synthesize and add it to dining_rooms\n"
        "If you were sensing order then do re-synthesize\n"
        "If customer then do greet\n"
    )
    shown = [gr1.show(c.formula) for c in spec.sys_safety]
    assert shown == ["found' -> resynthesize'", "order -> resynthesize'", "customer -> greet'"]
    assert [(r.sensor, r.group) for r in spec.resynthesis] == [("found", "dining_rooms"), ("order", None)]


def test_all_g_in_a_present_tense_condition_warns_that_it_never_holds() -> None:
    path = ROOT / "specs" / "trap-example.spec"
    sentence = "Once you are in all dining_rooms then do greet from now on\n"
    compilation = compile_source(Source(str(path), HEADER + sentence), stop_after="lower_to_gr1")
    (warning,) = [d for d in compilation.diagnostics if d.code == "regions-at-once"]
    assert "'room1 and room2' can never hold" in warning.message
    assert warning.span is not None and (HEADER + sentence)[warning.span.start :].startswith(
        "Once you are in"
    )
    assert warning.hint and "you have visited all" in warning.hint
    visited = "Once you have visited all dining_rooms then do greet from now on\n"
    later = compile_source(Source(str(path), HEADER + visited), stop_after="lower_to_gr1")
    assert not [d for d in later.diagnostics if d.code == "regions-at-once"]
