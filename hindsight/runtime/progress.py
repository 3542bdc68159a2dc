"""How often a run met each of its goals: a trace and the specs it ran in, per-goal counts and the
run's summary (as `hindsight run` prints it, writes it as `NAME.summary.json`, and Studio shows it) out.

A goal is met when the robot enters a state where it holds, whether the robot then waits there or
passes through: each entry into such a state from one where the goal did not so hold counts once. A
goal `C -> R` is met where R holds and C holds there or held in the state the robot came from (a
memory in C resets as the robot arrives); where C is false and was false, the goal holds vacuously (the
classic `If C then visit R` holds whenever C is false, and a robot passing through R asked nothing),
and such entries are counted apart. A re-synthesis starts a new spec with
its own goal order, so goals are told apart by their text (sentence and quantifier member), which
survives the reordering, and a goal that held before the re-synthesis and still holds after it is not
met anew. The values of a state come from the automaton that ran it; without the automata, from the
state event (its region and true outputs) and the sensor events before it.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal

from hindsight.backends.automaton import Automaton
from hindsight.compiler import gr1, maps
from hindsight.runtime.run import Event, Trace

SUMMARY_VERSION = 1
Holds = Literal["met", "vacuous", "no"]


@dataclass(frozen=True, slots=True)
class Tally:
    """A goal's text, how often the run met it, and how often only vacuously (its condition false)."""

    text: str
    met: int
    vacuous: int = 0


def goals_met(
    trace: Trace,
    specs: Sequence[gr1.Spec],
    describe: Callable[[gr1.Spec], list[str]],
    automata: Sequence[Automaton] = (),
) -> list[Tally]:
    """Return a tally for the goals of the last spec, then any others, in goal order.

    `specs[0]` is the spec the run started with and `specs[k]` the one its k-th re-synthesis made;
    `automata[k]`, when given, is the automaton that ran `specs[k]` (the state events name its states).
    """
    counts: dict[str, dict[Holds, int]] = {}
    for spec in specs:
        for text in describe(spec):
            counts.setdefault(text, {"met": 0, "vacuous": 0, "no": 0})
    holding: dict[str, Holds] = {}  # each goal's standing in the state the robot is in
    asked: dict[str, bool] = {}  # whether an implication goal's condition held in that state
    sensors: dict[str, bool] = {}
    segment = 0
    for event in trace.events:
        if event.kind == "resynthesis":
            segment += 1
        elif event.kind == "sensor":
            sensors[str(event.detail["sensor"])] = bool(event.detail["value"])
        elif event.kind == "state" and segment < len(specs):
            spec = specs[segment]
            values = _values(automata, segment, event) or _from_event(spec, event, sensors)
            for text, goal in zip(describe(spec), spec.sys_liveness, strict=True):
                now, condition = _holds(goal.formula, values, asked.get(text, False))
                if now != holding.get(text, "no"):
                    counts[text][now] += 1
                holding[text], asked[text] = now, condition
    last = describe(specs[-1]) if specs else []
    others = [text for text in counts if text not in last]
    return [Tally(text, counts[text]["met"], counts[text]["vacuous"]) for text in (*last, *others)]


def goal_texts(spec: gr1.Spec) -> list[str]:
    """Return each system goal as its sentence, with the quantifier member it stands for (how a run's
    summary, Studio's replay and a campaign's report word the goals)."""
    texts = []
    for conjunct in spec.sys_liveness:
        why = conjunct.provenance
        if why.sentence is not None and 0 <= why.sentence < len(spec.sentences):
            text = spec.sentences[why.sentence].text
        else:
            text = gr1.describe(why)
        texts.append(f"{text} ({why.note})" if why.note else text)
    return texts


def summary(
    trace: Trace,
    specs: Sequence[gr1.Spec],
    describe: Callable[[gr1.Spec], list[str]],
    automata: Sequence[Automaton] = (),
) -> dict[str, Any]:
    """Return the run's summary as data: how it ended, the states entered, the broken assumptions and
    each goal's tally (the numbers `hindsight run` prints and Studio shows)."""
    return {
        "end": trace.end,
        "seconds": round(trace.ticks * trace.dt, 3),
        "states": sum(event.kind == "state" for event in trace.events),
        "violations": sum(event.kind == "violation" for event in trace.events),
        "goals": [
            {"text": t.text, "met": t.met, "vacuous": t.vacuous}
            for t in goals_met(trace, specs, describe, automata)
        ],
    }


def summary_to_json(data: Mapping[str, Any]) -> str:
    """Return the summary as `NAME.summary.json`: sorted keys, a goal a line."""
    import json

    goals = [json.dumps(goal, sort_keys=True) for goal in data["goals"]]
    head = {key: value for key, value in data.items() if key != "goals"}
    lines = ["{", '  "format": "hindsight-run-summary",', '  "goals": [']
    lines += [f"    {goal}," for goal in goals[:-1]] + [f"    {goal}" for goal in goals[-1:]]
    lines.append("  ],")
    lines += [f"  {json.dumps(key)}: {json.dumps(value)}," for key, value in sorted(head.items())]
    lines.append(f'  "version": {SUMMARY_VERSION}')
    return "\n".join([*lines, "}"]) + "\n"


def _values(automata: Sequence[Automaton], segment: int, event: Event) -> dict[str, bool] | None:
    state = event.detail.get("state")
    if segment >= len(automata) or not isinstance(state, int) or isinstance(state, bool):
        return None
    automaton = automata[segment]
    if not 0 <= state < len(automaton.states):
        return None
    return automaton.valuation(automaton.states[state])


def _from_event(spec: gr1.Spec, event: Event, sensors: Mapping[str, bool]) -> dict[str, bool]:
    """Return a state's values as its event tells them: the region's bits, the true outputs, the
    sensors as last changed (every other variable false)."""
    values = dict.fromkeys((v.name for v in spec.variables), False)
    values.update(sensors)
    outputs = event.detail.get("outputs", ())
    values.update(dict.fromkeys(outputs if isinstance(outputs, tuple) else (), True))
    region = event.detail.get("region")
    if spec.regions is not None and isinstance(region, str) and region in spec.regions.regions:
        values.update(maps.code(spec.regions, region))
    return values


def _holds(goal: gr1.Formula, values: Mapping[str, bool], asked_before: bool) -> tuple[Holds, bool]:
    """Tell whether a goal holds in a state, and whether only vacuously; and whether its condition
    holds there. An implication goal is met where its requirement holds and its condition holds or held
    in the state before; it holds vacuously where its condition is false and was false."""
    if not isinstance(goal, gr1.Implies):
        return ("met" if gr1.evaluate(goal, values, values) else "no"), False
    condition = gr1.evaluate(goal.left, values, values)
    if gr1.evaluate(goal.right, values, values):
        return ("met" if condition or asked_before else "vacuous"), condition
    return ("no" if condition else "vacuous"), condition
