"""A run as replay data: the map, the hidden regions, the trace, the timeline and the run's summary.

In: a checked `Scenario`, the `Trace` of its run, the re-synthesis steps of its hook and, when known,
the automaton the run started with. Out: plain JSON-ready data that the Studio's replay and the static
export (`hindsight run --html`) both draw: the trace exactly as `runtime.run.trace_to_json` writes it,
the map's polygons and doors (and each hidden region's door, for those behind one), the sensors',
actions' and memories' true intervals and the points where memories are set and reset (from
`runtime.timeline`, what the run picture draws: the thesis's Fig. 5.2), each re-synthesis with its full
explanation when it failed, and how often each goal was met, vacuously or not (`runtime.progress`, the
numbers `hindsight run` prints).
"""

from __future__ import annotations

import itertools
import json
from collections.abc import Sequence
from typing import Any

from hindsight.runtime.progress import goal_texts
from hindsight.studio.analysis import map_data

_GROUPS = {"sensor": "sensors", "action": "actions", "memory": "memories"}  # timeline group -> CSS row


def replay_data(
    scenario: Any, trace: Any, steps: Sequence[Any], *, name: str, automaton: Any = None
) -> dict[str, Any]:
    """Return everything a replay draws, from one run.

    `automaton` is the one the run started with: with it, a goal met only because its condition was
    false is counted as vacuous (as `hindsight run`'s summary does); without it that is not told apart.
    """
    from hindsight.runtime.run import trace_to_json
    from hindsight.runtime.timeline import timeline_of

    spec = scenario.compilation.spec
    recorded = json.loads(trace_to_json(trace))
    duration = trace.ticks * trace.dt
    line = timeline_of(trace, spec.variables, dict(scenario.sensors))
    return {
        "format": "hindsight-replay",
        "version": 2,
        "name": name,
        "duration": round(duration, 3),
        "end": trace.end,
        "actions": scenario.actions,
        "map": map_data(scenario.world),
        "hidden": [_hidden(scenario.world, h) for h in scenario.hidden],
        "trace": recorded,
        "timeline": [
            {
                "name": row.name,
                "group": _GROUPS[row.group],
                "intervals": [[_r(a), _r(b)] for a, b in row.intervals],
            }
            for row in line.rows
        ],
        "changes": memory_changes(line),
        "goals": goal_texts(spec),
        "resyntheses": [
            {
                "time": _r(step.time),
                "region": step.region,
                "sensor": step.sensor,
                "states": len(step.automaton.states) if step.automaton is not None else None,
                "failure": step.failure,
                "explanation": step.explanation,
                "goals": goal_texts(step.compilation.spec)
                if step.compilation is not None and step.automaton is not None
                else [],
            }
            for step in steps
        ],
        "summary": summary(trace, spec, steps, automaton),
    }


def relative_to(data: Any, root: str) -> Any:
    """Return the data with every path under `root` written relative to it (as the Studio names files):
    a refused re-synthesis's explanation and diagnostic name the mission by the path it was read from."""
    prefix = root.rstrip("/") + "/"
    if isinstance(data, str):
        return data.replace(prefix, "")
    if isinstance(data, list):
        return [relative_to(item, root) for item in data]
    if isinstance(data, dict):
        return {key: relative_to(value, root) for key, value in data.items()}
    return data


def summary(trace: Any, spec: Any, steps: Sequence[Any], automaton: Any = None) -> dict[str, Any]:
    """Return how often the run met each goal: `runtime.progress.summary`, the data `hindsight run`
    prints and writes as `NAME.summary.json`, and whether the automata told the vacuous visits apart."""
    from hindsight.runtime.progress import summary as run_summary

    done = [s for s in steps if s.compilation is not None and s.automaton is not None]
    specs = [spec, *(s.compilation.spec for s in done)]
    automata = [automaton, *(s.automaton for s in done)] if automaton is not None else []
    return {**run_summary(trace, specs, goal_texts, automata), "vacuous_known": automaton is not None}


def memory_changes(line: Any) -> list[dict[str, Any]]:
    """Return the points where memories were set or reset: one per time, with the robot's place and a
    text in the run picture's words ('6 s: truck on, m_truck set'), the sensors of that step included."""
    points = []
    for t, group in itertools.groupby(line.changes, key=lambda change: change.t):
        items = list(group)
        memories = [c for c in items if c.group == "memory"]
        if not memories:
            continue
        parts = [f"{c.name} {'on' if c.value else 'off'}" for c in items if c.group == "sensor"]
        parts += [f"{c.name} {'set' if c.value else 'reset'}" for c in memories]
        points.append(
            {
                "t": _r(t),
                "x": _r(memories[0].x),
                "y": _r(memories[0].y),
                "set": any(c.value for c in memories),
                "memories": [c.name for c in memories],
                "text": f"{t:g} s: " + ", ".join(parts),
            }
        )
    return points


def _hidden(world: Any, hidden: Any) -> dict[str, Any]:
    """A hidden region as drawing data; with `opens_at`, its doors: the edges it shares with the map."""
    data: dict[str, Any] = {
        "name": hidden.region.name,
        "points": [list(p) for p in hidden.region.points],
        "sensor": hidden.sensor,
        "opens_at": hidden.opens_at,
        "area": hidden.area,
    }
    if hidden.opens_at is not None:
        data["doors"] = _shared_edges(world, hidden.region)
    return data


def _shared_edges(world: Any, region: Any) -> list[list[list[float]]]:
    """Return the segments of the region's boundary that it shares with known regions ([a, b] each)."""
    edges = []
    for known in world.regions:
        shared = region.polygon.boundary.intersection(known.polygon.boundary)
        pieces = getattr(shared, "geoms", [shared])
        for piece in pieces:
            if piece.geom_type == "LineString" and piece.length > 1e-6:
                for a, b in itertools.pairwise(piece.coords):
                    edges.append([[_r(a[0]), _r(a[1])], [_r(b[0]), _r(b[1])]])
    return edges


def _r(value: float) -> float:
    rounded = round(float(value), 3)
    return 0.0 if rounded == 0 else rounded
