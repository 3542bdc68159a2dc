"""Write and read the `.aut` text of JTLV and slugs' `--explicitStrategy`, which LTLMoP executes.

In: an `Automaton`. Out: one `State N with rank J -> <name:0, ...>` line per state (inputs, then outputs)
and a tab-indented successor line. `read_aut` parses that text back, given which names are inputs; it
accepts JTLV's gaps in state numbers by renumbering states densely in file order.
"""

from __future__ import annotations

import re
from collections.abc import Sequence

from backends.automaton import Automaton, State
from backends.automaton_json import AutomatonFormatError

_STATE = re.compile(r"State (\d+) with rank (\(?[-\d, ]+\)?) -> <(.*)>")
_SUCCESSORS = re.compile(r"\s*With successors : (.*)")
_NO_SUCCESSORS = re.compile(r"\s*With no successors\.?")


def emit_aut(automaton: Automaton) -> str:
    """Return the automaton as `.aut` text."""
    lines = []
    for state in automaton.states:
        values = ", ".join(
            f"{name}:{int(value)}" for name, value in zip(automaton.variables, state.values, strict=True)
        )
        lines.append(f"State {state.id} with rank {state.goal} -> <{values}>")
        if state.successors:
            lines.append("\tWith successors : " + ", ".join(str(s) for s in state.successors))
        else:
            lines.append("\tWith no successors.")
    return "\n".join(lines) + "\n"


def read_aut(
    text: str, inputs: Sequence[str], goals: Sequence[str] = (), initial: Sequence[int] | None = None
) -> Automaton:
    """Parse `.aut` text; states are renumbered 0, 1, ... in file order; a pair rank (i,j) keeps j.

    Without `initial`, the initial states are those no state leads to, or the first state.
    """
    raw: list[tuple[int, int, list[tuple[str, bool]], list[int]]] = []
    for number, line in enumerate(text.splitlines(), start=1):
        if not line.strip() or line.startswith(("WARNING", "Removed")):
            continue
        if match := _STATE.fullmatch(line.strip()):
            rank = match.group(2).strip("()").split(",")[-1].strip()
            pairs = []
            for item in filter(None, (part.strip() for part in match.group(3).split(","))):
                name, _, value = item.rpartition(":")
                if value not in ("0", "1") or not name:
                    raise AutomatonFormatError(f"line {number}: bad value {item!r}")
                pairs.append((name, value == "1"))
            raw.append((int(match.group(1)), int(rank), pairs, []))
        elif match := _SUCCESSORS.fullmatch(line):
            if not raw:
                raise AutomatonFormatError(f"line {number}: successors before any state")
            raw[-1][3].extend(int(s) for s in match.group(1).replace(",", " ").split())
        elif _NO_SUCCESSORS.fullmatch(line):
            continue
        else:
            raise AutomatonFormatError(f"line {number}: not an automaton line: {line!r}")
    if not raw:
        return Automaton(tuple(inputs), (), tuple(goals), (), ())
    names = [name for name, _ in raw[0][2]]
    unknown = [name for name in inputs if name not in names]
    if unknown:
        raise AutomatonFormatError(f"inputs not among the variables: {unknown}")
    outputs = tuple(name for name in names if name not in inputs)
    order = tuple(inputs) + outputs
    dense = {number: k for k, (number, _, _, _) in enumerate(raw)}
    states = []
    for k, (number, rank, pairs, successors) in enumerate(raw):
        values = dict(pairs)
        if sorted(values) != sorted(order):
            raise AutomatonFormatError(f"state {number} does not list the same variables as the first")
        missing = [s for s in successors if s not in dense]
        if missing:
            raise AutomatonFormatError(f"state {number} leads to unknown states {missing}")
        states.append(
            State(k, tuple(values[name] for name in order), rank, tuple(dense[s] for s in successors))
        )
    if initial is None:
        targets = {t for s in states for t in s.successors}
        initial = tuple(s.id for s in states if s.id not in targets) or (0,)
    else:
        initial = tuple(dense[s] for s in initial)
    goal_count = max(s.goal for s in states) + 1
    goal_texts = tuple(goals) if goals else tuple(f"goal {j}" for j in range(goal_count))
    return Automaton(tuple(inputs), outputs, goal_texts, tuple(initial), tuple(states))
