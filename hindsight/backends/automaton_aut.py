"""Write and read the `.aut` text of JTLV and slugs' `--explicitStrategy`, which LTLMoP executes.

In: an `Automaton`. Out: one `State N with rank J -> <name:0, ...>` line per state (inputs, then outputs)
and a tab-indented successor line. `read_aut` parses that text back, given which names are inputs; it
accepts JTLV's gaps in state numbers by renumbering states densely in file order.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass

from hindsight.backends.automaton import Automaton, State
from hindsight.backends.automaton_json import AutomatonFormatError

_STATE = re.compile(r"State (\d+) with rank (\(?[-\d, ]+\)?) -> <(.*)>")
_SUCCESSORS = re.compile(r"\s*With successors : (.*)")
_NO_SUCCESSORS = re.compile(r"\s*With no successors\.?")


_NUMBER = re.compile(r"-?\d+")
_WORD = re.compile(r"[^\s,]+")  # a successor
_PAIR = re.compile(r"[^\s,](?:[^,]*[^\s,])?")  # a name:value, which splits at commas only


@dataclass(frozen=True, slots=True)
class _Item:
    text: str
    offset: int  # in the whole text


def _items(pattern: re.Pattern[str], text: str, offset: int) -> list[_Item]:
    """The items of a line's part that starts at `offset` in the whole text."""
    return [_Item(match.group(), offset + match.start()) for match in pattern.finditer(text)]


def _number(digits: str, text: str, where: int) -> int:
    try:
        return int(digits)
    except ValueError:  # more digits than int() reads (sys.get_int_max_str_digits)
        raise AutomatonFormatError.at(
            f"{digits[:20]}... has too many digits", text, where, len(digits)
        ) from None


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
    start = 0  # the offset of the line in the text, for located errors
    for line in text.splitlines(keepends=True):
        at, start = start, start + len(line)
        line = line.rstrip("\r\n\x0b\x0c\x1c\x1d\x1e\x85\u2028\u2029")  # its line break
        if not line.strip() or line.startswith(("WARNING", "Removed")):
            continue
        indent = at + len(line) - len(line.lstrip())
        if match := _STATE.fullmatch(line.strip()):
            rank = match.group(2).strip("()").split(",")[-1].strip()
            if not _NUMBER.fullmatch(rank):
                where = indent + match.start(2)
                raise AutomatonFormatError.at(
                    f"the rank {match.group(2)!r} is not a number or a pair (i,j)",
                    text,
                    where,
                    len(match.group(2)),
                )
            pairs = []
            for item in _items(_PAIR, match.group(3), indent + match.start(3)):
                name, _, value = item.text.rpartition(":")
                if value not in ("0", "1") or not name:
                    raise AutomatonFormatError.at(
                        f"bad value {item.text!r} (expected name:0 or name:1)",
                        text,
                        item.offset,
                        len(item.text),
                    )
                pairs.append((name, value == "1"))
            state = _number(match.group(1), text, indent + match.start(1))
            raw.append((state, _number(rank, text, indent + match.start(2)), pairs, []))
        elif match := _SUCCESSORS.fullmatch(line):
            if not raw:
                raise AutomatonFormatError.at("successors before any state", text, indent)
            for item in _items(_WORD, match.group(1), at + match.start(1)):
                if not _NUMBER.fullmatch(item.text) or item.text.startswith("-"):
                    raise AutomatonFormatError.at(
                        f"successor {item.text!r} is not a state number",
                        text,
                        item.offset,
                        len(item.text),
                    )
                raw[-1][3].append(_number(item.text, text, item.offset))
        elif _NO_SUCCESSORS.fullmatch(line):
            continue
        else:
            raise AutomatonFormatError.at(
                "not an automaton line (expected 'State N with rank J -> <...>' or 'With successors : ...')",
                text,
                indent,
                len(line.strip()),
            )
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
