"""What was true when: a `Trace` and the spec's variable kinds in, a `Timeline` out.

For each sensor, action and memory proposition, the intervals when it was true, and every change of
one (its time and where the robot was). Sensors change at the trace's `sensor` events; actions and
memories are outputs, so they change at its `state` events, and actions also at its `actions` events
(immediate actions take effect when the transition is chosen). This is what the thesis's Fig. 5.2 shows
on its path (memory spans, the points where memories are set and reset) and what the picture's
timeline strip draws. Pure; no drawing.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Literal

from hindsight.compiler import gr1
from hindsight.runtime.run import Trace

Group = Literal["sensor", "action", "memory"]
GROUPS: Mapping[gr1.VariableKind, Group] = {
    "sensor": "sensor",
    "action": "action",
    "custom": "action",
    "resynthesize": "action",
    "memory": "memory",
}


@dataclass(frozen=True, slots=True)
class Row:
    """One proposition: the intervals [t0, t1] when it was true, in time order."""

    name: str
    group: Group
    intervals: tuple[tuple[float, float], ...]


@dataclass(frozen=True, slots=True)
class Change:
    """A proposition turned true (`value`) or false at time t, with the robot at (x, y)."""

    t: float
    x: float
    y: float
    name: str
    group: Group
    value: bool
    cause: str = ""  # for sensors: the trace's cause ('at 6 s', 'end of hold', 'discovery', ...)


@dataclass(frozen=True, slots=True)
class Timeline:
    duration: float
    rows: tuple[Row, ...]  # sensors, then actions, then memories; each group in the spec's order
    changes: tuple[Change, ...]  # in time order; a memory true in the first state is set at its time

    def row(self, name: str) -> Row:
        return next(row for row in self.rows if row.name == name)

    @property
    def memories(self) -> tuple[str, ...]:
        return tuple(row.name for row in self.rows if row.group == "memory")


def timeline_of(
    trace: Trace, variables: Sequence[gr1.Variable] = (), initial: Mapping[str, bool] | None = None
) -> Timeline:
    """Return what was true when during the run.

    `variables` (the spec's) name the rows and their groups; without them, every sensor in the trace
    is a sensor row and every output an action. `initial` gives the sensors' values at t = 0 (a
    sensor not in it starts false; without it, a sensor whose first change is to false started true).
    """
    duration = round(trace.ticks * trace.dt, 9)
    groups = {v.name: GROUPS[v.kind] for v in variables if v.kind in GROUPS}
    sensed = [e for e in trace.events if e.kind == "sensor"]
    states = [e for e in trace.events if e.kind == "state"]
    if not variables:
        for event in sensed:
            groups.setdefault(str(event.detail["sensor"]), "sensor")
        for event in states:
            for name in _outputs(event.detail):
                groups.setdefault(name, "action")
    values: dict[str, bool] = {}
    for name, group in groups.items():
        if group == "sensor":
            first = next((e for e in sensed if e.detail["sensor"] == name), None)
            start = first is not None and first.detail["value"] is False
            values[name] = bool(initial.get(name, False)) if initial is not None else start
    since = {name: 0.0 for name, value in values.items() if value}
    intervals: dict[str, list[tuple[float, float]]] = {name: [] for name in groups}
    changes: list[Change] = []

    def switch(name: str, value: bool, t: float, x: float, y: float, cause: str = "") -> None:
        if values.get(name, False) == value:
            return
        values[name] = value
        changes.append(Change(t, x, y, name, groups[name], value, cause))
        if value:
            since[name] = t
        else:
            intervals[name].append((since.pop(name), t))

    for event in trace.events:
        if event.kind == "sensor" and str(event.detail["sensor"]) in groups:
            cause = str(event.detail.get("cause", ""))
            switch(
                str(event.detail["sensor"]), event.detail["value"] is True, event.t, event.x, event.y, cause
            )
        elif event.kind == "state":
            true = set(_outputs(event.detail))
            for name, group in groups.items():
                if group != "sensor":
                    switch(name, name in true, event.t, event.x, event.y)
        elif event.kind == "actions":  # immediate actions: in effect before the state is reached
            acting = set(_outputs(event.detail, "actions"))
            for name, group in groups.items():
                if group == "action":
                    switch(name, name in acting, event.t, event.x, event.y)
    for name, begun in sorted(since.items()):
        intervals[name].append((begun, duration))
    order = {"sensor": 0, "action": 1, "memory": 2}
    names = sorted(groups, key=lambda name: order[groups[name]])  # stable: the spec's order in a group
    rows = tuple(Row(name, groups[name], tuple(intervals[name])) for name in names)
    return Timeline(duration, rows, tuple(changes))


def _outputs(detail: Mapping[str, object], key: str = "outputs") -> tuple[str, ...]:
    outputs = detail.get(key, ())
    return tuple(str(name) for name in outputs) if isinstance(outputs, tuple | list) else ()
