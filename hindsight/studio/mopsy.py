"""Play the robot against the environment's counter-strategy on an unrealizable mission (LTLMoP's mopsy).

In: the counter-strategy a synthesis job extracted (`backends.solver.counterstrategy`, as Hindsight's
JSON), the mission's compiled spec, a counter-strategy state and, optionally, a region the user wants
to move to. Out: the position in the user's words (region, sensors, actions), the robot goal the
environment is keeping out of reach and the assumption it is meeting, the moves the rules allow after
the environment's next sensors, and for a move they do not allow the sentences that forbid it: the
robot safety conjuncts that are false on that move whatever the other outputs are (evaluated by the
verifier's `partial_evaluate`), or else the smallest set that every choice of outputs breaks.
"""

from __future__ import annotations

import itertools
from typing import Any

from hindsight.backends.verifier.valuations import partial_evaluate
from hindsight.compiler import gr1

MAX_FREE_OUTPUTS = 10  # outputs enumerated when no single rule forbids a move (2^10 valuations)


class MopsyRefused(Exception):
    """A request that does not fit the counter-strategy (unknown state or region)."""


def _values(counter: dict[str, Any], state: int) -> dict[str, bool]:
    names = [*counter["inputs"], *counter["outputs"]]
    return {name: bool(v) for name, v in zip(names, counter["states"][state]["values"], strict=True)}


def _region(spec: gr1.Spec, values: dict[str, bool]) -> str | None:
    regions = spec.regions
    if regions is None:
        return None
    code = tuple(values[bit] for bit in regions.bits)
    return regions.regions[regions.codes.index(code)] if code in regions.codes else None


def _words(spec: gr1.Spec, values: dict[str, bool]) -> dict[str, Any]:
    bits = set(spec.regions.bits) if spec.regions is not None else set()
    return {
        "region": _region(spec, values),
        "sensors": [v.name for v in spec.variables if v.is_input and values.get(v.name)],
        "actions": [
            v.name for v in spec.variables if not v.is_input and v.name not in bits and values.get(v.name)
        ],
    }


def position(counter: dict[str, Any], spec: gr1.Spec, state: int) -> dict[str, Any]:
    """Return a counter-strategy state as the page shows it, with the moves the robot may make."""
    if not isinstance(state, int) or not 0 <= state < len(counter["states"]):
        raise MopsyRefused("no such state of the counter-strategy")
    entry = counter["states"][state]
    values = _values(counter, state)
    assumption, goal = entry["rank"]
    env_goals = [g["text"] for g in counter["env_goals"]]
    sys_goals = [g["text"] for g in counter["sys_goals"]]
    successors = [s for s in entry["successors"] if not counter["states"][s]["deadlock"]]
    deadlock = entry["deadlock"] or (entry["successors"] and not successors)
    sensors_next: list[str] = []
    if entry["successors"]:
        after = _values(counter, entry["successors"][0])
        sensors_next = [name for name in counter["inputs"] if after[name]]
    return {
        "state": state,
        **_words(spec, values),
        "deadlock": bool(deadlock),
        "blocking": {"goal": goal, "text": sys_goals[goal] if 0 <= goal < len(sys_goals) else None},
        "meeting": {
            "assumption": assumption,
            "text": env_goals[assumption] if 0 <= assumption < len(env_goals) else None,
        },
        "next_sensors": sensors_next,
        "moves": [{"state": s, **_words(spec, _values(counter, s))} for s in successors],
    }


def why_not(counter: dict[str, Any], spec: gr1.Spec, state: int, region: str) -> dict[str, Any]:
    """Return the sentences that forbid moving to `region` after the environment's next sensors."""
    if spec.regions is None or region not in spec.regions.regions:
        raise MopsyRefused("unknown region")
    entry = (
        counter["states"][state] if isinstance(state, int) and 0 <= state < len(counter["states"]) else None
    )
    if entry is None or not entry["successors"]:
        raise MopsyRefused("the environment has no move from this state")
    now = _values(counter, state)
    environment = _values(counter, entry["successors"][0])
    after = {name: environment[name] for name in counter["inputs"]}
    code = spec.regions.codes[spec.regions.regions.index(region)]
    after |= dict(zip(spec.regions.bits, code, strict=True))
    rules = spec.sys_safety
    forbidding = [c for c in rules if partial_evaluate(c.formula, now, after) is False]
    if not forbidding:
        forbidding = _smallest_breach(spec, rules, now, after)
    return {"region": region, "allowed": not forbidding, "because": [rule_words(spec, c) for c in forbidding]}


def _smallest_breach(
    spec: gr1.Spec, rules: tuple[gr1.Conjunct, ...], now: dict[str, bool], after: dict[str, bool]
) -> list[gr1.Conjunct]:
    """Return the fewest rules broken by the best choice of the free outputs ([] if one breaks none)."""
    free = [v.name for v in spec.variables if not v.is_input and v.name not in after][:MAX_FREE_OUTPUTS]
    best: list[gr1.Conjunct] | None = None
    for choice in itertools.product((False, True), repeat=len(free)):
        values = after | dict(zip(free, choice, strict=True))
        broken = [c for c in rules if partial_evaluate(c.formula, now, values) is False]
        if best is None or len(broken) < len(best):
            best = broken
        if not best:
            break
    return best or []


def rule_words(spec: gr1.Spec, conjunct: gr1.Conjunct) -> dict[str, Any]:
    """Return a conjunct as the user wrote it: the sentence's line and text, or what made it."""
    why = conjunct.provenance
    sentence = (
        next((s for s in spec.sentences if s.index == why.sentence), None)
        if why.sentence is not None
        else None
    )
    if sentence is not None:
        return {"line": sentence.line, "text": sentence.text, "origin": why.origin, "note": why.note}
    return {"line": None, "text": why.note or why.origin, "origin": why.origin, "note": why.note}
