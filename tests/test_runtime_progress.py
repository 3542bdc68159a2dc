"""Goal counting on a trace: advances from j to k meet j..k-1 cyclically; a re-synthesis renumbers;
an implication goal passed in a state where neither its condition nor its requirement holds is vacuous."""

from __future__ import annotations

from hindsight.backends.automaton import Automaton, State
from hindsight.compiler import gr1, maps
from hindsight.compiler.source import Source
from hindsight.runtime.progress import Tally, goals_met
from hindsight.runtime.run import Event, Trace

WORLD = maps.build_map(Source("m", ""), ())


def spec_with(*goals: str) -> gr1.Spec:
    why = [gr1.Provenance("sentence", note=text) for text in goals]
    return gr1.Spec((), sys_liveness=tuple(gr1.Conjunct(gr1.TRUE, w) for w in why))


def describe(spec: gr1.Spec) -> list[str]:
    return [c.provenance.note for c in spec.sys_liveness]


def trace_of(*events: tuple[str, int | None]) -> Trace:
    made = tuple(
        Event(float(t), kind, 0.0, 0.0, {"goal": goal} if goal is not None else {})
        for t, (kind, goal) in enumerate(events)
    )
    return Trace(0.1, len(made), (), made, WORLD)


def test_each_advance_meets_the_goals_it_passes() -> None:
    trace = trace_of(("state", 0), ("state", 0), ("state", 1), ("state", 0), ("state", 2), ("state", 1))
    # 0 -> 1 meets a; 1 -> 0 meets b, c (cyclic); 0 -> 2 meets a, b; 2 -> 1 meets c, a
    assert goals_met(trace, [spec_with("a", "b", "c")], describe) == [
        Tally("a", 3),
        Tally("b", 2),
        Tally("c", 2),
    ]


def test_a_resynthesis_restarts_the_numbering_and_goals_keep_their_names() -> None:
    before, after = spec_with("a", "b"), spec_with("new", "b", "a")
    trace = trace_of(
        ("state", 0), ("state", 1), ("resynthesis", None), ("state", 0), ("state", 1), ("state", 2)
    )
    # before: 0 -> 1 meets a; after: 0 -> 1 meets new, 1 -> 2 meets b
    assert goals_met(trace, [before, after], describe) == [Tally("new", 1), Tally("b", 1), Tally("a", 1)]


def test_a_goal_never_met_is_listed_with_zero() -> None:
    trace = trace_of(("state", 0), ("state", 0))
    assert goals_met(trace, [spec_with("a", "b")], describe) == [Tally("a", 0), Tally("b", 0)]


def test_an_implication_goal_passed_while_its_condition_is_false_is_vacuous() -> None:
    """`[]<>(low -> charger)`: passed with low false and the robot elsewhere asks nothing of it."""
    why = gr1.Provenance("sentence", note="if low then charger")
    goal = gr1.Conjunct(gr1.Implies(gr1.Var("low"), gr1.Var("charger")), why)
    patrol = gr1.Conjunct(gr1.Var("desk"), gr1.Provenance("sentence", note="desk"))
    spec = gr1.Spec((), sys_liveness=(goal, patrol))
    # states: (low, charger, desk) and the goal each pursues
    values = [(False, False, True), (False, False, True), (True, True, False), (False, False, True)]
    goals = [0, 1, 0, 1]
    automaton = Automaton(
        ("low",),
        ("charger", "desk"),
        ("a", "b"),
        (0,),
        tuple(State(i, v, g, ((i + 1) % 4,)) for i, (v, g) in enumerate(zip(values, goals, strict=True))),
    )
    made = tuple(
        Event(float(t), "state", 0.0, 0.0, {"goal": goals[s], "state": s})
        for t, s in enumerate([0, 1, 2, 3, 0])
    )
    trace = Trace(0.1, len(made), (), made, WORLD)
    # 0 -> 1 leaves state 0 (low false, not at the charger): vacuous; 2 -> 3 leaves state 2 (at the
    # charger while low): met; 1 -> 2 and 3 -> 0 pass the patrol, at the desk in states 1 and 3
    assert goals_met(trace, [spec], describe, [automaton]) == [
        Tally("if low then charger", 1, 1),
        Tally("desk", 2),
    ]
    # without the automata nothing can be told vacuous
    assert goals_met(trace, [spec], describe) == [Tally("if low then charger", 2), Tally("desk", 2)]


def test_an_implication_goal_whose_requirement_holds_is_met_though_its_condition_is_false() -> None:
    """*4's `[]<>(m_order_kitchen -> kitchen)`: in the kitchen the memory has just reset, and it is met."""
    kitchen = gr1.Conjunct(
        gr1.Implies(gr1.Var("m"), gr1.Var("kitchen")), gr1.Provenance("sentence", note="k")
    )
    anything = gr1.Conjunct(gr1.TRUE, gr1.Provenance("sentence", note="t"))
    spec = gr1.Spec((), sys_liveness=(kitchen, anything))
    in_kitchen = (False, True)  # (m, kitchen)
    automaton = Automaton(
        (), ("m", "kitchen"), ("k", "t"), (0,), (State(0, in_kitchen, 0, (1,)), State(1, in_kitchen, 1, (0,)))
    )
    made = tuple(Event(float(t), "state", 0.0, 0.0, {"goal": t % 2, "state": t % 2}) for t in range(3))
    trace = Trace(0.1, len(made), (), made, WORLD)
    assert goals_met(trace, [spec], describe, [automaton]) == [Tally("k", 1), Tally("t", 1)]
