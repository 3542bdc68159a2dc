"""A run as replay data: the map, the hidden regions, the trace, and a sensors/actions/memories timeline.

In: a checked `Scenario`, the `Trace` of its run and the re-synthesis steps of its hook. Out: plain
JSON-ready data that the Studio's replay and the static export (`hindsight run --html`) both draw: the
trace exactly as `runtime.run.trace_to_json` writes it, the map's polygons and doors, and for each
sensor, action and memory the intervals when it was true (the thesis's Fig. 5.2).
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from typing import Any

from studio.analysis import map_data

_ROWS = (("sensor", "sensors"), ("action", "actions"), ("custom", "actions"), ("memory", "memories"))


def replay_data(scenario: Any, trace: Any, steps: Sequence[Any], *, name: str) -> dict[str, Any]:
    """Return everything a replay draws, from one run."""
    from runtime.run import trace_to_json

    spec = scenario.compilation.spec
    recorded = json.loads(trace_to_json(trace))
    duration = trace.ticks * trace.dt
    return {
        "format": "hindsight-replay",
        "version": 1,
        "name": name,
        "duration": round(duration, 3),
        "end": trace.end,
        "map": map_data(scenario.world),
        "hidden": [
            {"name": h.region.name, "points": [list(p) for p in h.region.points], "sensor": h.sensor}
            for h in scenario.hidden
        ],
        "trace": recorded,
        "timeline": timeline(spec, recorded["events"], duration, scenario.sensors),
        "goals": [_goal_text(spec, c) for c in spec.sys_liveness],
        "resyntheses": [
            {
                "time": round(step.time, 3),
                "region": step.region,
                "sensor": step.sensor,
                "states": len(step.automaton.states) if step.automaton is not None else None,
                "failure": step.failure,
            }
            for step in steps
        ],
    }


def _goal_text(spec: Any, conjunct: Any) -> str:
    why = conjunct.provenance
    if why.sentence is not None and 0 <= why.sentence < len(spec.sentences):
        text = spec.sentences[why.sentence].text
        return f"{text} ({why.note})" if why.note else text
    return str(why.note or why.origin)


def timeline(
    spec: Any, events: Sequence[dict[str, Any]], duration: float, initial: Sequence[tuple[str, bool]] = ()
) -> list[dict[str, Any]]:
    """Return one row per sensor, action and memory: its kind and the intervals [t0, t1] it was true."""
    kinds = {v.name: v.kind for v in spec.variables}
    rows: dict[str, dict[str, Any]] = {}
    for kind, group in _ROWS:
        for variable in spec.variables:
            if variable.kind == kind:
                rows[variable.name] = {"name": variable.name, "group": group, "intervals": []}
    since: dict[str, float] = {name: 0.0 for name, value in initial if value and name in rows}

    def switch(name: str, value: bool, t: float) -> None:
        if name not in rows:
            return
        if value and name not in since:
            since[name] = t
        elif not value and name in since:
            rows[name]["intervals"].append([since.pop(name), t])

    for event in events:
        t, detail = float(event["t"]), event["detail"]
        if event["kind"] == "sensor":
            switch(str(detail["sensor"]), bool(detail["value"]), t)
        elif event["kind"] == "state":
            true = set(detail.get("outputs", []))
            for name, row in rows.items():
                if row["group"] != "sensors" and kinds.get(name) != "sensor":
                    switch(name, name in true, t)
    for name, start in since.items():
        rows[name]["intervals"].append([start, round(duration, 3)])
    return list(rows.values())
