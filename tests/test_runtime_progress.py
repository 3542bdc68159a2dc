"""Goal counting on a trace: advances from j to k meet j..k-1 cyclically; a re-synthesis renumbers."""

from __future__ import annotations

from compiler import gr1, maps
from compiler.source import Source
from runtime.progress import goals_met
from runtime.run import Event, Trace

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
    assert goals_met(trace, [spec_with("a", "b", "c")], describe) == [("a", 3), ("b", 2), ("c", 2)]


def test_a_resynthesis_restarts_the_numbering_and_goals_keep_their_names() -> None:
    before, after = spec_with("a", "b"), spec_with("new", "b", "a")
    trace = trace_of(
        ("state", 0), ("state", 1), ("resynthesis", None), ("state", 0), ("state", 1), ("state", 2)
    )
    # before: 0 -> 1 meets a; after: 0 -> 1 meets new, 1 -> 2 meets b
    assert goals_met(trace, [before, after], describe) == [("new", 1), ("b", 1), ("a", 1)]


def test_a_goal_never_met_is_listed_with_zero() -> None:
    trace = trace_of(("state", 0), ("state", 0))
    assert goals_met(trace, [spec_with("a", "b")], describe) == [("a", 0), ("b", 0)]
