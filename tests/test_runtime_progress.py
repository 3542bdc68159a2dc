"""Goal counting on a trace: a goal is met each time the robot enters a state where it holds, coming
from one where it did not, whether it then waits there or passes through; an implication goal whose
condition is false and was false holds only vacuously; a re-synthesis renumbers, goals keep their names.
The CLI summary, the run's NAME.summary.json and Studio's summary are the same numbers."""

from __future__ import annotations

import json
from pathlib import Path

from hindsight.backends.automaton import Automaton, State
from hindsight.backends.automaton_json import read_automaton_json
from hindsight.backends.verifier.verify import verify
from hindsight.compiler import gr1, maps
from hindsight.compiler.source import Source
from hindsight.runtime.prepare import open_scenario
from hindsight.runtime.progress import Tally, goals_met
from hindsight.runtime.run import Event, Trace, run
from hindsight.studio.replay import goal_texts, summary
from tests.golden_update import run_cli

ROOT = Path(__file__).resolve().parent.parent
CAFE = ROOT / "specs" / "cafe.scenario.yaml"
WORLD = maps.build_map(Source("m", ""), ())


def goal(text: str, formula: gr1.Formula) -> gr1.Conjunct:
    return gr1.Conjunct(formula, gr1.Provenance("sentence", note=text))


def describe(spec: gr1.Spec) -> list[str]:
    return [c.provenance.note for c in spec.sys_liveness]


def machine(inputs: tuple[str, ...], outputs: tuple[str, ...], rows: list[tuple[bool, ...]]) -> Automaton:
    """An automaton whose states are the rows, each the successor of the one before (a cycle)."""
    n = len(rows)
    states = tuple(State(i, row, 0, ((i + 1) % n,)) for i, row in enumerate(rows))
    return Automaton(inputs, outputs, ("g",), (0,), states)


def visiting(path: list[int]) -> Trace:
    made = tuple(Event(float(t), "state", 0.0, 0.0, {"goal": 0, "state": s}) for t, s in enumerate(path))
    return Trace(0.1, len(made), (), made, WORLD)


def test_each_entry_into_a_state_where_the_goal_holds_counts_once() -> None:
    spec = gr1.Spec((), sys_liveness=(goal("desk", gr1.Var("desk")),))
    automaton = machine((), ("desk",), [(False,), (True,), (True,), (False,)])
    # enters the desk at state 1, stays through 2 (a chain of desk states), leaves at 3, back at 1
    trace = visiting([0, 1, 2, 3, 0, 1])
    assert goals_met(trace, [spec], describe, [automaton]) == [Tally("desk", 2)]


def test_a_goal_met_in_the_state_where_the_robot_then_waits_is_counted() -> None:
    spec = gr1.Spec((), sys_liveness=(goal("desk", gr1.Var("desk")),))
    automaton = machine((), ("desk",), [(False,), (True,)])
    assert goals_met(visiting([0, 1]), [spec], describe, [automaton]) == [Tally("desk", 1)]


def test_a_goal_never_met_is_listed_with_zero() -> None:
    spec = gr1.Spec((), sys_liveness=(goal("a", gr1.Var("a")), goal("b", gr1.Var("b"))))
    automaton = machine((), ("a", "b"), [(False, False)])
    assert goals_met(visiting([0, 0]), [spec], describe, [automaton]) == [Tally("a", 0), Tally("b", 0)]


def test_an_implication_goal_is_met_only_when_asked() -> None:
    """`[]<>(low -> charger)`: at the charger while low it is met; passing the charger with low false,
    or being anywhere with low false, it holds only vacuously."""
    spec = gr1.Spec(
        (), sys_liveness=(goal("if low then charger", gr1.Implies(gr1.Var("low"), gr1.Var("charger"))),)
    )
    # (low, charger): elsewhere, passing the charger, low elsewhere, low at the charger
    automaton = machine(("low",), ("charger",), [(False, False), (False, True), (True, False), (True, True)])
    assert goals_met(visiting([0, 1, 2, 3]), [spec], describe, [automaton]) == [
        Tally("if low then charger", 1, 1)
    ]


def test_a_memory_that_resets_on_arrival_still_meets_its_goal() -> None:
    """*4's `[]<>(m_order_kitchen -> kitchen)`: in the kitchen the memory has just reset."""
    spec = gr1.Spec((), sys_liveness=(goal("k", gr1.Implies(gr1.Var("m"), gr1.Var("kitchen"))),))
    automaton = machine((), ("m", "kitchen"), [(False, False), (True, False), (False, True)])
    assert goals_met(visiting([0, 1, 2]), [spec], describe, [automaton]) == [Tally("k", 1, 1)]


def test_a_resynthesis_renumbers_and_a_goal_still_held_is_not_met_again() -> None:
    before = gr1.Spec((), sys_liveness=(goal("a", gr1.Var("a")), goal("b", gr1.Var("b"))))
    after = gr1.Spec(
        (), sys_liveness=(goal("new", gr1.Var("n")), goal("b", gr1.Var("b")), goal("a", gr1.Var("a")))
    )
    first = machine((), ("a", "b"), [(False, False), (True, False)])
    second = machine((), ("a", "b", "n"), [(True, False, False), (False, True, True)])
    made = (
        Event(0.0, "state", 0, 0, {"goal": 0, "state": 0}),
        Event(1.0, "state", 0, 0, {"goal": 0, "state": 1}),  # a met
        Event(2.0, "resynthesis", 0, 0, {}),
        Event(2.0, "state", 0, 0, {"goal": 0, "state": 0}),  # a still holds: not met again
        Event(3.0, "state", 0, 0, {"goal": 0, "state": 1}),  # new and b met
    )
    trace = Trace(0.1, 4, (), made, WORLD)
    assert goals_met(trace, [before, after], describe, [first, second]) == [
        Tally("new", 1),
        Tally("b", 1),
        Tally("a", 1),
    ]


def test_without_the_automata_the_state_events_tell_the_values() -> None:
    spec = gr1.Spec(
        (gr1.Variable("low", "sensor"), gr1.Variable("beep", "action")),
        sys_liveness=(goal("if low then beep", gr1.Implies(gr1.Var("low"), gr1.Var("beep"))),),
    )
    made = (
        Event(0.0, "state", 0, 0, {"goal": 0, "state": 0, "outputs": ()}),
        Event(1.0, "sensor", 0, 0, {"sensor": "low", "value": True, "cause": ""}),
        Event(1.0, "state", 0, 0, {"goal": 0, "state": 1, "outputs": ()}),
        Event(2.0, "state", 0, 0, {"goal": 0, "state": 2, "outputs": ("beep",)}),
    )
    trace = Trace(0.1, 3, (), made, WORLD)
    assert goals_met(trace, [spec], describe) == [Tally("if low then beep", 1, 1)]


def test_the_cafe_summary_counts_the_counter_passed_and_the_galley_waited_in(tmp_path: Path) -> None:
    """The counter is met on the way to the back door (passing), the galley after the request where the
    robot then waits till the end; the CLI, NAME.summary.json and Studio agree."""
    code, stdout, _ = run_cli("run", str(CAFE), "-o", str(tmp_path), "--no-picture")
    assert code == 0
    lines = stdout.splitlines()
    assert "       1  Go to counter" in lines
    assert any(
        line.startswith("       1  After each time you have sensed request, go to galley") for line in lines
    )
    written = json.loads((tmp_path / "cafe.summary.json").read_text())
    assert written["format"] == "hindsight-run-summary"
    met = {g["text"]: g["met"] for g in written["goals"]}
    assert met == {
        "Go to counter": 1,
        "After the first time you have sensed delivery, go to back_door": 1,
        "After each time you have sensed request, go to galley": 1,
    }
    scenario = open_scenario(CAFE)
    automaton = read_automaton_json((tmp_path / "cafe.json").read_text())
    assert verify(automaton, scenario.spec).ok
    trace = run(scenario, automaton, scenario.spec)
    states = [e for e in trace.events if e.kind == "state"]
    assert states[-1].detail["region"] == "galley", "the robot waits in the galley to the end"
    studio = summary(trace, scenario.spec, [], automaton)
    assert {key: studio[key] for key in written if key not in ("format", "version")} == {
        key: value for key, value in written.items() if key not in ("format", "version")
    }
    assert goal_texts(scenario.spec) == [g["text"] for g in written["goals"]]
