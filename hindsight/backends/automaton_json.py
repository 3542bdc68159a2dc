"""Write and read strategy automata as JSON: Hindsight's versioned format and slugs' `--jsonOutput` layout.

In: an `Automaton` (and optionally the `gr1.Spec` it came from, for the region encoding and the goals'
sentences). Out: deterministic text, one state per line. `read_automaton_json` and `read_slugs_json` give
the `Automaton` back. The format is documented in docs/automaton.md.
"""

from __future__ import annotations

import json
import re
from collections.abc import Sequence
from typing import Any

from hindsight.backends.automaton import Automaton, State
from hindsight.backends.explain import GENERATOR
from hindsight.compiler import gr1
from hindsight.compiler.diagnostics import (
    _shown_line as shown_line,  # the same cut and escapes as a spec error
)
from hindsight.compiler.source import Source

FORMAT = "hindsight-automaton"
VERSION = 1


class AutomatonFormatError(ValueError):
    """The text is not an automaton in the expected layout; `offset` (and `width`) locate it when known.

    Made with `at(message, text, offset)`, the message says `line L, column C: ...`; `located(path,
    text)` is the message for a user: `path:line:col: message`, the line and carets under the
    offending value, as compiler/diagnostics.py renders a spec's error.
    """

    def __init__(self, message: str, offset: int | None = None, width: int = 1, *, where: str = "") -> None:
        super().__init__(f"{where}: {message}" if where else message)
        self.message = message
        self.offset = offset
        self.width = max(1, width)

    @classmethod
    def at(cls, message: str, text: str, offset: int, width: int = 1) -> AutomatonFormatError:
        """The error at an offset of the text, its line and column in the message."""
        line = text.count("\n", 0, offset) + 1
        column = offset - (text.rfind("\n", 0, offset) + 1) + 1
        return cls(message, offset, width, where=f"line {line}, column {column}")

    def located(self, path: str, text: str) -> str:
        """Return the message with the file's path and, when the offset is known, its line and carets."""
        if self.offset is None:
            return f"{path}: {self.message}"
        source = Source(path, text)
        line, col = source.line_col(self.offset)
        raw = source.line_text(line)
        shown, first, width = shown_line(raw, col, max(col, min(len(raw), col + self.width - 1)))
        carets = " " * (first - 1) + "^" * width
        return f"{path}:{line}:{col}: {self.message}\n  {line:>4} | {shown}\n       | {carets}"


def emit_automaton_json(automaton: Automaton, spec: gr1.Spec | None = None) -> str:
    """Return Hindsight's JSON for an automaton; with a spec, add regions and the goals' sentences."""
    regions = spec.regions if spec is not None else None
    header: dict[str, Any] = {
        "format": FORMAT,
        "version": VERSION,
        "generator": f"{GENERATOR}: strategy automaton",
        "semantics": automaton.semantics,
        "inputs": list(automaton.inputs),
        "outputs": list(automaton.outputs),
        "regions": _regions(regions),
        "goals": _goals(automaton, spec),
        "initial": list(automaton.initial),
    }
    if spec is not None and (spec.groups or spec.resynthesis):
        # for the runtime (thesis Section 4.1.2): which sensor's new region joins which group
        header["groups"] = {name: list(members) for name, members in spec.groups}
        header["resynthesis"] = [{"sensor": rule.sensor, "group": rule.group} for rule in spec.resynthesis]
        header["resynthesize"] = [v.name for v in spec.variables if v.kind == "resynthesize"]
    lines = ["{"]
    for key, value in header.items():
        lines.append(f"  {json.dumps(key)}: {json.dumps(value)},")
    lines.append('  "states": [')
    variables = automaton.variables
    for k, state in enumerate(automaton.states):
        entry: dict[str, Any] = {"id": state.id, "goal": state.goal}
        if regions is not None:
            entry["region"] = regions.decode(dict(zip(variables, state.values, strict=True)))
        entry["values"] = [int(value) for value in state.values]
        entry["successors"] = list(state.successors)
        comma = "," if k + 1 < len(automaton.states) else ""
        lines.append(f"    {json.dumps(entry)}{comma}")
    lines.append("  ]")
    lines.append("}")
    return "\n".join(lines) + "\n"


def _regions(regions: gr1.RegionEncoding | None) -> dict[str, Any] | None:
    if regions is None:
        return None
    return {
        "kind": regions.kind,
        "bits": list(regions.bits),
        "names": list(regions.regions),
        "codes": [[int(bit) for bit in code] for code in regions.codes],
    }


def _goals(automaton: Automaton, spec: gr1.Spec | None) -> list[dict[str, Any]]:
    goals = []
    for j, text in enumerate(automaton.goals):
        goal: dict[str, Any] = {"index": j, "text": text}
        if spec is not None and j < len(spec.sys_liveness):
            conjunct = spec.sys_liveness[j]
            sentence = conjunct.provenance.sentence
            goal["sentence"] = sentence
            lines = [s.line for s in spec.sentences if s.index == sentence]
            goal["line"] = lines[0] if lines else None
        goals.append(goal)
    return goals


def read_automaton_json(text: str) -> Automaton:
    """Parse Hindsight's automaton JSON back into an `Automaton`.

    A value of the wrong shape is an `AutomatonFormatError` naming the key (and the state) and what
    was expected, located at the value in the text.
    """
    data = _load(text)
    if data.get("format") != FORMAT:
        raise AutomatonFormatError(f"not a {FORMAT} file (format: {data.get('format')!r})")
    if data.get("version") != VERSION:
        raise AutomatonFormatError(f"unsupported version {data.get('version')!r} (this reader: {VERSION})")
    reader = _Reader(text)
    inputs = tuple(reader.name(data, ("inputs", j)) for j in range(reader.length(data, ("inputs",))))
    outputs = tuple(reader.name(data, ("outputs", j)) for j in range(reader.length(data, ("outputs",))))
    states = tuple(reader.state(data, k) for k in range(reader.length(data, ("states",))))
    goals = tuple(reader.goal(data, j) for j in range(reader.length(data, ("goals",))))
    initial = tuple(reader.number(data, ("initial", j)) for j in range(reader.length(data, ("initial",))))
    semantics = reader.value(data, ("semantics",))
    if semantics not in ("robotics", "standard"):
        raise reader.error(
            ("semantics",), f"unknown semantics {semantics!r} (expected 'robotics' or 'standard')"
        )
    _check(states, len(inputs) + len(outputs), initial)
    return Automaton(inputs, outputs, goals, initial, states, semantics)


Step = str | int


class _Reader:
    """Reads values out of parsed automaton JSON; an error names where the value is and what it must be."""

    def __init__(self, text: str) -> None:
        self.text = text

    def value(self, data: Any, path: tuple[Step, ...]) -> Any:
        for depth, step in enumerate(path):
            if isinstance(step, str) and (not isinstance(data, dict) or step not in data):
                raise self.error(path[:depth], f"missing key {step!r}{_of(path[:depth])}")
            data = data[step]
        return data

    def length(self, data: Any, path: tuple[Step, ...]) -> int:
        value = self.value(data, path)
        if not isinstance(value, list):
            raise self.error(path, f"{_where(path)} must be a list, not {_kind(value)}")
        return len(value)

    def number(self, data: Any, path: tuple[Step, ...]) -> int:
        value = self.value(data, path)
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.error(path, f"{_where(path)} must be a whole number, not {_kind(value)}")
        return value

    def name(self, data: Any, path: tuple[Step, ...]) -> str:
        value = self.value(data, path)
        if not isinstance(value, str):
            raise self.error(path, f"{_where(path)} must be a string, not {_kind(value)}")
        return value

    def state(self, data: Any, k: int) -> State:
        path: tuple[Step, ...] = ("states", k)
        if not isinstance(self.value(data, path), dict):
            raise self.error(path, f"{_where(path)} must be an object, not {_kind(self.value(data, path))}")
        values = []
        for j in range(self.length(data, (*path, "values"))):
            value = self.value(data, (*path, "values", j))
            if not isinstance(value, int) or value not in (0, 1):  # bool is an int
                raise self.error(
                    (*path, "values", j), f"{_where((*path, 'values', j))} must be 0 or 1, not {_kind(value)}"
                )
            values.append(bool(value))
        successors = (*path, "successors")
        return State(
            id=self.number(data, (*path, "id")),
            values=tuple(values),
            goal=self.number(data, (*path, "goal")),
            successors=tuple(
                self.number(data, (*successors, j)) for j in range(self.length(data, successors))
            ),
        )

    def goal(self, data: Any, j: int) -> str:
        if not isinstance(self.value(data, ("goals", j)), dict):
            raise self.error(
                ("goals", j), f"goal {j} must be an object, not {_kind(self.value(data, ('goals', j)))}"
            )
        return self.name(data, ("goals", j, "text"))

    def error(self, path: tuple[Step, ...], message: str) -> AutomatonFormatError:
        span = _locate(self.text, path)
        if span is None:
            return AutomatonFormatError(message)
        return AutomatonFormatError.at(message, self.text, span[0], span[1] - span[0])


def _where(path: tuple[Step, ...]) -> str:
    """`state 2's 'id'`, `'initial' item 0`, `'semantics'`: where a value sits, in words."""
    if len(path) >= 2 and path[0] == "states" and isinstance(path[1], int):
        rest = path[2:]
        head = f"state {path[1]}"
        if not rest:
            return head
        key = f"{head}'s {rest[0]!r}"
        return f"{key} item {rest[1]}" if len(rest) > 1 else key
    if len(path) >= 2 and path[0] == "goals" and isinstance(path[1], int):
        return f"goal {path[1]}'s {path[2]!r}" if len(path) > 2 else f"goal {path[1]}"
    if len(path) == 2:
        return f"{path[0]!r} item {path[1]}"
    return repr(path[0]) if path else "the file"


def _of(path: tuple[Step, ...]) -> str:
    return f" in {_where(path)}" if path else ""


def _kind(value: Any) -> str:
    """A JSON value in words: `a string ('a')`, `a number (1.5)`, `a list`."""
    if isinstance(value, bool) or value is None:
        return json.dumps(value)
    if isinstance(value, int | float):
        return (
            f"a number ({value})" if abs(value) != float("inf") else "a number too large for a whole number"
        )
    if isinstance(value, str):
        return f"a string ({value[:40]!r})"
    return "a list" if isinstance(value, list) else "an object"


_SPACE = re.compile(r"[ \t\n\r]*")


def _locate(text: str, path: tuple[Step, ...]) -> tuple[int, int] | None:
    """The [start, end) offsets of the value at `path` in JSON text that parses (the last of repeated
    keys, as json.loads keeps); None when it cannot be found."""
    decoder = json.JSONDecoder()
    try:
        start = _SPACE.match(text, 0).end()  # type: ignore[union-attr]
        end = decoder.raw_decode(text, start)[1]
        for step in path:
            opener, closer = ("{", "}") if isinstance(step, str) else ("[", "]")
            if text[start] != opener:
                return None
            pos = _SPACE.match(text, start + 1).end()  # type: ignore[union-attr]
            found: tuple[int, int] | None = None
            index = 0
            while text[pos] != closer:
                if isinstance(step, str):
                    key, pos = decoder.raw_decode(text, pos)
                    pos = _SPACE.match(text, pos).end() + 1  # type: ignore[union-attr]  # the ':'
                    pos = _SPACE.match(text, pos).end()  # type: ignore[union-attr]
                value_end = decoder.raw_decode(text, pos)[1]
                if (key == step) if isinstance(step, str) else (index == step):
                    found = (pos, value_end)
                index += 1
                pos = _SPACE.match(text, value_end).end()  # type: ignore[union-attr]
                if text[pos] == ",":
                    pos = _SPACE.match(text, pos + 1).end()  # type: ignore[union-attr]
            if found is None:
                return None
            start, end = found
        return start, end
    except (ValueError, IndexError):
        return None


def emit_slugs_json(automaton: Automaton) -> str:
    """Return the automaton in slugs' `--explicitStrategy --jsonOutput` layout."""
    lines = ["{", '  "version": 0,', '  "slugs": "0.0.1",']
    lines.append(f'  "variables": {json.dumps(list(automaton.variables))},')
    lines.append('  "nodes": {')
    for k, state in enumerate(automaton.states):
        node = {"rank": state.goal, "state": [int(v) for v in state.values], "trans": list(state.successors)}
        comma = "," if k + 1 < len(automaton.states) else ""
        lines.append(f"    {json.dumps(str(state.id))}: {json.dumps(node)}{comma}")
    lines.append("  }")
    lines.append("}")
    return "\n".join(lines) + "\n"


def read_slugs_json(text: str, inputs: Sequence[str], initial: Sequence[int] | None = None) -> Automaton:
    """Parse slugs' JSON strategy; `inputs` names the environment variables, which slugs does not mark.

    slugs does not mark initial states either: without `initial`, they are the states no state leads to,
    or state 0 when every state has a predecessor.
    """
    data = _load(text)
    try:
        variables = tuple(str(name) for name in data["variables"])
        nodes = data["nodes"]
        states = tuple(
            State(
                id=int(key),
                values=tuple(bool(value) for value in nodes[key]["state"]),
                goal=int(nodes[key]["rank"]),
                successors=tuple(int(s) for s in nodes[key]["trans"]),
            )
            for key in sorted(nodes, key=int)
        )
    except (KeyError, TypeError, ValueError, OverflowError) as error:  # int(1e999) overflows
        raise AutomatonFormatError(f"malformed slugs strategy: {error!r}") from error
    unknown = [name for name in inputs if name not in variables]
    if unknown:
        raise AutomatonFormatError(f"inputs not among the variables: {unknown}")
    # slugs lists variables in file order; ours lists inputs first
    order = [variables.index(name) for name in inputs] + [
        k for k, name in enumerate(variables) if name not in inputs
    ]
    states = tuple(State(s.id, tuple(s.values[k] for k in order), s.goal, s.successors) for s in states)
    if initial is None:
        targets = {t for s in states for t in s.successors}
        initial = tuple(s.id for s in states if s.id not in targets) or ((0,) if states else ())
    outputs = tuple(name for name in variables if name not in inputs)
    goals = tuple(f"goal {j}" for j in range(max((s.goal for s in states), default=0) + 1))
    _check(states, len(variables), tuple(initial))
    return Automaton(tuple(inputs), outputs, goals, tuple(initial), states, "standard")


MAX_JSON_NESTING = 50  # arrays and objects inside one another


def _nesting(text: str) -> int:
    """The deepest nesting of brackets outside strings (an upper bound of the JSON's nesting)."""
    if text.count("[") + text.count("{") <= MAX_JSON_NESTING:
        return 0
    depth = deepest = 0
    for match in _BRACKET_OR_STRING.finditer(text):
        token = match.group()
        if token in "[{":
            depth += 1
            deepest = max(deepest, depth)
        elif token in "]}":
            depth -= 1
    return deepest


_BRACKET_OR_STRING = re.compile(r'"(?:[^"\\]|\\.)*"|[\[\]{}]')


def _load(text: str) -> dict[str, Any]:
    depth = _nesting(text)
    if depth > MAX_JSON_NESTING:  # json.loads recurses: measure the nesting first, without recursion
        raise AutomatonFormatError(f"nested more than {MAX_JSON_NESTING} levels deep (an automaton needs 3)")
    try:
        data = json.loads(text)
    except ValueError as error:  # JSONDecodeError, or a number of more digits than int() reads
        raise AutomatonFormatError(f"not JSON: {error}") from error
    if not isinstance(data, dict):
        raise AutomatonFormatError("not a JSON object")
    return data


def _check(states: tuple[State, ...], width: int, initial: tuple[int, ...]) -> None:
    for k, state in enumerate(states):
        if state.id != k:
            raise AutomatonFormatError(f"state {k} has id {state.id}: ids must be 0, 1, 2, ...")
        if len(state.values) != width:
            raise AutomatonFormatError(f"state {k} has {len(state.values)} values for {width} variables")
        for target in state.successors:
            if not 0 <= target < len(states):
                raise AutomatonFormatError(f"state {k} leads to unknown state {target}")
    for target in initial:
        if not 0 <= target < len(states):
            raise AutomatonFormatError(f"unknown initial state {target}")
