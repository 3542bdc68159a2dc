"""The execution loop: a scenario, an automaton and its spec in, a `Trace` of poses and events out.

LTLMoP's control loop (executeStrategy.py) at a fixed timestep: read the sensors (scripted events,
doors that open, new-region sensors of hidden regions coming into view, one region at a time), pick
the successor with `executor.step`, drive towards its region until arrived, then make it the current
state. Its actions take effect on arrival, or when it is chosen with the scenario's `actions:
immediate` (LTLMoP's fast-slow mode). When the successor asks to re-synthesize while a discovery is
pending, the `resynthesize` hook gets a `Request` and may return a new spec and automaton; the run goes
on from the new automaton's initial state that matches the current readings. Deterministic: the
world is pymunk at a fixed timestep, the noise comes from the scenario's seed, nothing reads a clock.
"""

from __future__ import annotations

import itertools
import json
import math
import random
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Literal, assert_never

from hindsight.backends.automaton import Automaton, State
from hindsight.compiler import gr1, maps
from hindsight.compiler.resynthesis import Discovery, GoalKey, Snapshot, goal_keys, vacuously_met
from hindsight.runtime import motion
from hindsight.runtime.executor import NoMove, initial_state, step
from hindsight.runtime.json_lines import json_items, round3
from hindsight.runtime.scenario import Arriving, At, Entering, HiddenRegion, Leaving, Scenario, SensorEvent
from hindsight.runtime.world import World

# ---------------------------------------------------------------- what the run produces

EventKind = Literal[
    "state",  # the robot is in a new automaton state (the first one too)
    "sensor",  # a sensor changed
    "held",  # a latched sensor went off before a step read it: it reads true until the next step
    "door",  # the door to a hidden region opened: it can be seen and entered from now on
    "discovery",  # the new-region sensor reports a hidden region; its sensor is true until re-synthesis
    "actions",  # immediate actions: the chosen successor's actions took effect before the robot arrived
    "resynthesis",  # the hook returned a new automaton; the hidden region is now known
    "resynthesis-requested",  # re-synthesis was asked for and there is no hook: the run stops
    "resynthesis-failed",  # the hook returned None: the run stops
    "violation",  # no successor fits the sensors: an environment assumption was broken
    "stuck",  # the robot has been driving towards a region far longer than the way should take: stops
    "no-initial-state",  # no initial state fits the start region and the sensors: the run stops
    "end",  # the run is over
]
Detail = str | int | float | bool | tuple[str, ...]


@dataclass(frozen=True, slots=True)
class Event:
    """A discrete event at time t, where the robot was then, and what happened."""

    t: float
    kind: EventKind
    x: float
    y: float
    detail: Mapping[str, Detail]


@dataclass(frozen=True, slots=True)
class Trace:
    """A run: the sampled poses (t, x, y), the events in time order, the map known at the end."""

    dt: float
    ticks: int
    poses: tuple[tuple[float, float, float], ...]
    events: tuple[Event, ...]
    known: maps.Map = field(compare=False)

    @property
    def end(self) -> str:
        """Return why the run ended (the reason of its last event)."""
        last = self.events[-1]
        assert last.kind == "end", "a trace ends with an end event"
        return str(last.detail["reason"])


# ---------------------------------------------------------------- the re-synthesis hook


@dataclass(frozen=True, slots=True)
class Request:
    """The run's request to re-synthesize (thesis Algorithm 2, lines 1-3 and 6), handed to the hook.

    In the snapshot the new-region sensor and the re-synthesize outputs are already reset to false;
    the discovery's `source` is the scenario, where the hidden region is written.
    """

    snapshot: Snapshot
    discovery: Discovery
    spec: gr1.Spec  # the spec being run
    known: maps.Map  # the map known so far (without the discovered region)
    time: float


@dataclass(frozen=True, slots=True)
class Refusal:
    """The hook's answer when the robot cannot go on: the reason in a line, the full explanation (the
    unrealizability diagnosis, as `hindsight explain` gives it, or the rendered diagnostic)."""

    reason: str
    explanation: str = ""


Resynthesize = Callable[[Request], tuple[gr1.Spec, Automaton] | Refusal | None]
Progress = Callable[[float, float], None]  # (simulated seconds so far, duration)

# ---------------------------------------------------------------- the loop


@dataclass(slots=True)
class _Run:
    """The loop's mutable state (one run, never shared)."""

    spec: gr1.Spec
    automaton: Automaton
    world: World
    readings: dict[str, bool]
    state: State | None = None
    place: str | None = None  # the known region the robot was last seen in
    settled: str | None = None  # the region of the automaton state at the last sensing
    fired: set[int] = field(default_factory=set)  # 'at' events that have happened
    reverts: list[tuple[float, int, str, bool]] = field(default_factory=list)  # (due, order, sensor, value)
    discovered: set[str] = field(default_factory=set)
    pending: list[HiddenRegion] = field(default_factory=list)  # seen; the sensor reports pending[0]
    reported: str | None = None  # the region the new-region sensor reports
    opened: set[str] = field(default_factory=set)  # hidden regions whose door has opened
    acting: tuple[str, ...] | None = None  # the actions in effect (immediate actions)
    violation: tuple[int, tuple[tuple[str, bool], ...]] | None = None
    heading: tuple[str, str, float] | None = None  # (from region, to region, since when)
    allowed: tuple[maps.Map, str, str, float] | None = None  # the last `patience`: (map, from, to, seconds)
    events: list[Event] = field(default_factory=list)
    met: set[GoalKey] = field(default_factory=set)  # goals met at least once, not only vacuously
    latched: frozenset[str] = frozenset()  # sensors whose rises reach the next step (docs/runtime.md)
    owed: set[str] = field(default_factory=set)  # latched sensors that rose and no step has read yet


EPSILON = 1e-9


def run(
    scenario: Scenario,
    automaton: Automaton,
    spec: gr1.Spec,
    *,
    resynthesize: Resynthesize | None = None,
    progress: Progress | None = None,
) -> Trace:
    """Simulate the scenario with the automaton; call `resynthesize` when a discovery asks for it.

    `progress`, if given, is called with the simulated time every `sample` seconds."""
    start = motion.start_point(scenario.world.regions[scenario.world.index(scenario.start)])
    closed = [h.region.name for h in scenario.hidden if h.opens_at is not None and h.opens_at > 0]
    world = World(scenario.world, [h.region for h in scenario.hidden], start, closed=closed)
    loop = _Run(
        spec,
        automaton,
        world,
        dict(scenario.sensors),
        place=scenario.start,
        settled=scenario.start,
        latched=scenario.latched,
    )
    loop.owed = {name for name, value in scenario.sensors if value and name in scenario.latched}
    rng = random.Random(scenario.seed)
    every = max(1, round(scenario.sample / scenario.dt))
    ticks = round(scenario.duration / scenario.dt)
    poses: list[tuple[float, float, float]] = []
    reason = "duration"
    for tick in range(ticks + 1):
        t = round(tick * scenario.dt, 9)
        pose = world.pose()
        if tick % every == 0 or tick == ticks:
            poses.append((t, pose[0], pose[1]))
            if progress is not None:
                progress(t, scenario.duration)
        if tick == ticks:
            break
        _sense(loop, scenario, t, pose)
        outcome = _decide(loop, scenario, t, pose, resynthesize)
        if isinstance(outcome, str):
            reason = outcome
            if poses[-1][0] != t:
                poses.append((t, pose[0], pose[1]))
            break
        vx, vy = outcome
        if scenario.noise > 0 and (vx, vy) != (0.0, 0.0):
            vx, vy = vx + rng.gauss(0.0, scenario.noise), vy + rng.gauss(0.0, scenario.noise)
        world.step((vx, vy), scenario.dt)
    end = world.pose()
    loop.events.append(Event(round(tick * scenario.dt, 9), "end", end[0], end[1], {"reason": reason}))
    return Trace(scenario.dt, tick, tuple(poses), tuple(loop.events), world.known)


def _sense(loop: _Run, scenario: Scenario, t: float, pose: tuple[float, float]) -> None:
    """Update the readings: scripted events, then discoveries; log what changed."""
    before = dict(loop.readings)
    causes: dict[str, str] = {}
    here = loop.world.region_at(pose)
    entered = here if here is not None and here != loop.place else None
    left = loop.place if entered is not None else None
    if here is not None:
        loop.place = here
    state_region = region_of(loop.spec, loop.automaton, loop.state) if loop.state is not None else None
    arrived = state_region if state_region not in (None, loop.settled) else None
    if state_region is not None:
        loop.settled = state_region
    due = sorted(r for r in loop.reverts if r[0] <= t + EPSILON)
    loop.reverts = [r for r in loop.reverts if r[0] > t + EPSILON]
    for _, _, sensor, value in due:
        loop.readings[sensor] = value
        causes[sensor] = "end of hold"
    for order, event in enumerate(scenario.events):
        if _fires(event, order, loop, t, entered, left, arrived):
            loop.readings[event.sensor] = event.value
            causes[event.sensor] = _describe(event)
            # the latest event of a sensor decides: an earlier hold no longer ends it
            loop.reverts = [r for r in loop.reverts if r[2] != event.sensor]
            if event.hold is not None:
                loop.reverts.append((t + event.hold, order, event.sensor, not event.value))
    for hidden in scenario.hidden:
        name = hidden.region.name
        if hidden.opens_at is not None and name not in loop.opened and t + EPSILON >= hidden.opens_at:
            loop.opened.add(name)
            loop.world.open_door(name)
            if hidden.opens_at > 0:
                _log(loop, t, "door", pose, {"region": name})
        if (
            name not in loop.discovered
            and (hidden.opens_at is None or name in loop.opened)
            and loop.place in hidden.seen_from
            and _borders_known_map(loop.world.known, hidden.region)
        ):
            loop.discovered.add(name)
            loop.pending.append(hidden)
    _report(loop, t, pose)
    for sensor in sorted({h.sensor for h in scenario.hidden} | {c.sensor for c in scenario.size_classes}):
        loop.readings[sensor] = bool(loop.pending) and loop.pending[0].sensor == sensor
        causes.setdefault(sensor, "discovery")
    for name, value in loop.readings.items():
        if before.get(name) != value:
            _log(loop, t, "sensor", pose, {"sensor": name, "value": value, "cause": causes.get(name, "")})
            if name in loop.latched and value:
                loop.owed.add(name)
            elif name in loop.owed:
                _log(loop, t, "held", pose, {"sensor": name})


def _given(loop: _Run) -> dict[str, bool]:
    """Return the readings a step is given: the sensors as they are, a latched rise no step has read
    yet as true."""
    return {**loop.readings, **dict.fromkeys(loop.owed, True)}


def _read_by(loop: _Run, state: State) -> None:
    """A step into `state` was taken: the latched rises it read are delivered."""
    values = loop.automaton.valuation(state)
    loop.owed = {name for name in loop.owed if not values.get(name, False)}


def _report(loop: _Run, t: float, pose: tuple[float, float]) -> None:
    """Let the new-region sensor report the first region seen and not yet added (one at a time, so
    that two rooms seen together raise their sensors one after the other)."""
    if not loop.pending or loop.pending[0].region.name == loop.reported:
        return
    hidden = loop.pending[0]
    loop.reported = hidden.region.name
    detail: dict[str, Detail] = {"region": hidden.region.name, "sensor": hidden.sensor}
    if hidden.area is not None:
        detail["area"] = hidden.area
    _log(loop, t, "discovery", pose, detail)


def patience(world: maps.Map, here: str, there: str, speed: float) -> float:
    """Return how long a move between two neighbouring regions may take before the robot counts as stuck:
    5 s plus three times the time to cross both regions' bounding boxes diagonally."""
    diagonals = 0.0
    for name in (here, there):
        x0, y0, x1, y1 = world.regions[world.index(name)].polygon.bounds
        diagonals += math.hypot(x1 - x0, y1 - y0)
    return 5.0 + 3.0 * diagonals / speed


def _allowed(loop: _Run, known: maps.Map, here: str, there: str, speed: float) -> float:
    """Return `patience` for this move, computed once per map and move (every tick asks)."""
    last = loop.allowed
    if last is None or last[0] is not known or last[1:3] != (here, there):
        last = loop.allowed = (known, here, there, patience(known, here, there, speed))
    return last[3]


def _borders_known_map(known: maps.Map, region: maps.Region) -> bool:
    """Return whether a hidden region opens onto the known map (a region beyond another hidden one
    cannot be seen, nor join the map, until that one is known)."""
    polygon = region.polygon
    return any(
        maps.shared_boundary_length(polygon, other.polygon) > maps.MIN_SHARED_LENGTH
        for other in known.regions
    )


def _fires(
    event: SensorEvent,
    order: int,
    loop: _Run,
    t: float,
    entered: str | None,
    left: str | None,
    arrived: str | None,
) -> bool:
    match event.trigger:
        case At(time):
            if order in loop.fired or t + EPSILON < time:
                return False
            loop.fired.add(order)
            return True
        case Entering(region):
            return _armed(event, order, loop, t, entered == region)
        case Leaving(region):
            return _armed(event, order, loop, t, left == region)
        case Arriving(region):
            return _armed(event, order, loop, t, arrived == region)
        case _:
            assert_never(event.trigger)


def _armed(event: SensorEvent, order: int, loop: _Run, t: float, happened: bool) -> bool:
    """Return whether an event on the robot's moves fires: it happened, after `after`, not spent."""
    if not happened or t + EPSILON < event.after or (event.once and order in loop.fired):
        return False
    if event.once:
        loop.fired.add(order)
    return True


def _describe(event: SensorEvent) -> str:
    match event.trigger:
        case At(time):
            return f"at {time:g} s"
        case Entering(region):
            return f"entering {region}"
        case Leaving(region):
            return f"leaving {region}"
        case Arriving(region):
            return f"arriving in {region}"
        case _:
            assert_never(event.trigger)


def _decide(
    loop: _Run, scenario: Scenario, t: float, pose: tuple[float, float], resynthesize: Resynthesize | None
) -> tuple[float, float] | str:
    """Take one discrete decision; return the velocity to drive with, or why the run stops."""
    readings = _with_env_memories(loop.spec, loop.automaton, loop.state, _given(loop))
    if loop.state is None:
        return _begin(loop, t, pose, readings, scenario.start)
    current = loop.state
    target = step(loop.automaton, current, readings)
    if isinstance(target, NoMove) and loop.owed:  # no successor reads the latched rise now: a later one may
        readings = _with_env_memories(loop.spec, loop.automaton, current, loop.readings)
        target = step(loop.automaton, current, readings)
    if isinstance(target, NoMove):
        key = (current.id, tuple(sorted(readings.items())))
        if loop.violation != key:
            loop.violation = key
            true = tuple(name for name, value in sorted(readings.items()) if value)
            _log(loop, t, "violation", pose, {"state": current.id, "reason": target.reason, "sensors": true})
        return (0.0, 0.0)
    loop.violation = None
    here, there = region_of(loop.spec, loop.automaton, current), region_of(loop.spec, loop.automaton, target)
    known = loop.world.known
    if there != here and not motion.arrived(known, pose, there, scenario.arrival):
        if scenario.actions == "immediate":  # LTLMoP's fast-slow: the actions switch before the motion
            _act(loop, t, pose, target)
        if loop.heading is None or loop.heading[:2] != (here, there):
            loop.heading = (here, there, t)
        elif t - loop.heading[2] > _allowed(loop, known, here, there, scenario.speed):
            detail: dict[str, Detail] = {"from": here, "to": there, "seconds": round(t - loop.heading[2], 3)}
            _log(loop, t, "stuck", pose, detail)
            return "stuck"
        return motion.velocity(known, pose, here, there, scenario.speed, scenario.arrival)
    loop.heading = None
    # arrived: the successor's outputs apply now (LTLMoP without fast-slow), re-synthesize among them
    _passed(loop, current, target)
    loop.state = target
    _read_by(loop, target)
    if target.id != current.id:
        _log_state(loop, t, pose)
    if loop.pending and _asks_resynthesis(loop.spec, loop.automaton, target):
        return _resynthesize(loop, scenario, t, pose, resynthesize)
    return _onwards(loop, scenario, pose, readings)


def _onwards(
    loop: _Run, scenario: Scenario, pose: tuple[float, float], readings: Mapping[str, bool]
) -> tuple[float, float]:
    """Return the velocity towards the next successor's region, so the robot does not halt on arrival.

    Only the motion looks ahead: the next tick picks the successor again (and takes it when arrived).
    """
    assert loop.state is not None
    following = step(
        loop.automaton, loop.state, _with_env_memories(loop.spec, loop.automaton, loop.state, readings)
    )
    if isinstance(following, NoMove):
        return (0.0, 0.0)
    here = region_of(loop.spec, loop.automaton, loop.state)
    there = region_of(loop.spec, loop.automaton, following)
    if there == here or motion.arrived(loop.world.known, pose, there, scenario.arrival):
        return (0.0, 0.0)
    return motion.velocity(loop.world.known, pose, here, there, scenario.speed, scenario.arrival)


def _begin(
    loop: _Run, t: float, pose: tuple[float, float], readings: Mapping[str, bool], start: str
) -> tuple[float, float] | str:
    """Find the initial state that agrees with the start region and the sensors."""
    found = initial_state(loop.automaton, {**readings, **region_bits(loop.spec, start)})
    if isinstance(found, NoMove):
        _log(loop, t, "no-initial-state", pose, {"region": start, "reason": found.reason})
        return "no initial state"
    loop.state = found
    _read_by(loop, found)
    _log_state(loop, t, pose)
    return (0.0, 0.0)


def _resynthesize(
    loop: _Run, scenario: Scenario, t: float, pose: tuple[float, float], resynthesize: Resynthesize | None
) -> tuple[float, float] | str:
    """Hand the pending discovery to the hook; go on with the new automaton it returns."""
    assert loop.state is not None
    hidden = loop.pending[0]
    region = region_of(loop.spec, loop.automaton, loop.state)
    detail: dict[str, Detail] = {"region": hidden.region.name, "sensor": hidden.sensor}
    if resynthesize is None:
        _log(loop, t, "resynthesis-requested", pose, detail)
        return "resynthesis requested"
    values = loop.automaton.valuation(loop.state)
    bits = set(loop.spec.regions.bits) if loop.spec.regions is not None else set()
    resets = {v.name for v in loop.spec.variables if v.kind == "resynthesize"}
    snapshot = Snapshot(
        region=region,
        outputs={
            name: values[name] and name not in resets for name in loop.automaton.outputs if name not in bits
        },
        sensors={**_given(loop), hidden.sensor: False},
        goal=loop.state.goal,
        unmet=frozenset(j for j, key in enumerate(goal_keys(loop.spec)) if key not in loop.met),
    )
    discovery = Discovery(hidden.region, hidden.sensor, scenario.source)
    result = resynthesize(Request(snapshot, discovery, loop.spec, loop.world.known, t))
    if result is None or isinstance(result, Refusal):
        if result is not None:
            detail["reason"] = result.reason
            if result.explanation:
                detail["explanation"] = result.explanation
        _log(loop, t, "resynthesis-failed", pose, detail)
        return "resynthesis failed"
    loop.spec, loop.automaton = result
    loop.world.reveal(hidden.region.name)
    loop.pending.pop(0)
    loop.reported = (
        None  # the sensor resets (Algorithm 2, line 1); the next region seen is reported next tick
    )
    loop.readings[hidden.sensor] = False
    _log(loop, t, "sensor", pose, {"sensor": hidden.sensor, "value": False, "cause": "resynthesis"})
    _log(loop, t, "resynthesis", pose, {**detail, "states": len(loop.automaton.states)})
    readings = _with_env_memories(loop.spec, loop.automaton, None, _given(loop))
    location = {**readings, **region_bits(loop.spec, region)}
    outputs = {k: v for k, v in snapshot.outputs.items() if k in loop.automaton.variables}
    found = initial_state(loop.automaton, {**location, **outputs})
    if isinstance(found, NoMove):
        found = initial_state(loop.automaton, location)
    if isinstance(found, NoMove):
        _log(loop, t, "no-initial-state", pose, {"region": region, "reason": found.reason})
        return "no initial state"
    loop.state = found
    _read_by(loop, found)
    _log_state(loop, t, pose)
    return (0.0, 0.0)


# ---------------------------------------------------------------- reading the automaton


def region_of(spec: gr1.Spec, automaton: Automaton, state: State) -> str:
    """Return the region a state is in, decoded from its region bits with the spec's encoding."""
    encoding = spec.regions
    assert encoding is not None, "a spec that runs has regions"
    region = encoding.decode(automaton.valuation(state))
    assert region is not None, f"state {state.id} has no valid region encoding"
    return region


def region_bits(spec: gr1.Spec, region: str) -> dict[str, bool]:
    """Return the values of the region bits that mean `region`."""
    encoding = spec.regions
    assert encoding is not None, "a spec that runs has regions"
    return maps.code(encoding, region)


def _passed(loop: _Run, left: State, entered: State) -> None:
    """Record the goals the strategy passed on a step, in the state it left (from the goal that state
    pursued up to the one the next pursues, cyclically), unless they held only vacuously there.

    Goals are told apart by `GoalKey`, which survives the reordering of a re-synthesis, so what the
    robot met before one still counts after it (Algorithm 3's complete goals, `Snapshot.unmet`)."""
    goals = loop.spec.sys_liveness
    j, k = left.goal, entered.goal
    if j == k or not (0 <= j < len(goals) and 0 <= k < len(goals)):
        return
    keys = goal_keys(loop.spec)
    values = loop.automaton.valuation(left)
    while j != k:
        if not vacuously_met(goals[j].formula, values):
            loop.met.add(keys[j])
        j = (j + 1) % len(goals)


def _asks_resynthesis(spec: gr1.Spec, automaton: Automaton, state: State) -> bool:
    values = automaton.valuation(state)
    return any(values[v.name] for v in spec.variables if v.kind == "resynthesize")


def _with_env_memories(
    spec: gr1.Spec, automaton: Automaton, state: State | None, sensors: Mapping[str, bool]
) -> dict[str, bool]:
    """Add the environment memories to the sensor readings: the values the environment safety forces."""
    memories = [v.name for v in spec.variables if v.kind == "env_memory"]
    readings = {name: value for name, value in sensors.items() if name in automaton.inputs}
    if not memories:
        return readings
    if state is None:  # initially the environment's init decides; let the initial state choose
        return readings
    now = automaton.valuation(state)
    rules = [c.formula for c in spec.env_safety if any(n in memories and p for n, p in gr1.atoms(c.formula))]
    for values in itertools.product((False, True), repeat=len(memories)):
        after = {**now, **readings, **dict(zip(memories, values, strict=True))}
        if all(gr1.evaluate(rule, now, after) for rule in rules):
            return {**readings, **dict(zip(memories, values, strict=True))}
    return {**readings, **{name: now[name] for name in memories}}


# ---------------------------------------------------------------- logging


def _log(loop: _Run, t: float, kind: EventKind, pose: tuple[float, float], detail: dict[str, Detail]) -> None:
    loop.events.append(Event(t, kind, pose[0], pose[1], detail))


def _actions(loop: _Run, state: State) -> tuple[str, ...]:
    """Return the actions (outputs of kind action) true in a state."""
    values = loop.automaton.valuation(state)
    return tuple(v.name for v in loop.spec.variables if v.kind == "action" and values.get(v.name, False))


def _act(loop: _Run, t: float, pose: tuple[float, float], target: State) -> None:
    """Apply the chosen successor's actions now (immediate actions); log them when they change."""
    acting = _actions(loop, target)
    if acting != loop.acting:
        loop.acting = acting
        _log(loop, t, "actions", pose, {"state": target.id, "actions": acting})


def _log_state(loop: _Run, t: float, pose: tuple[float, float]) -> None:
    assert loop.state is not None
    loop.acting = _actions(loop, loop.state)
    values = loop.automaton.valuation(loop.state)
    bits = set(loop.spec.regions.bits) if loop.spec.regions is not None else set()
    true = tuple(name for name in loop.automaton.outputs if values[name] and name not in bits)
    detail: dict[str, Detail] = {
        "state": loop.state.id,
        "region": region_of(loop.spec, loop.automaton, loop.state),
        "goal": loop.state.goal,
        "outputs": true,
    }
    _log(loop, t, "state", pose, detail)


# ---------------------------------------------------------------- the trace as JSON

TRACE_VERSION = 1


def trace_to_json(trace: Trace) -> str:
    """Return the trace as JSON: sorted keys, metres and seconds rounded to 3 places, one item per line."""
    events = [
        json.dumps(
            {
                "t": round3(event.t),
                "kind": event.kind,
                "x": round3(event.x),
                "y": round3(event.y),
                "detail": {key: _plain(value) for key, value in event.detail.items()},
            },
            sort_keys=True,
        )
        for event in trace.events
    ]
    poses = [json.dumps([round3(t), round3(x), round3(y)]) for t, x, y in trace.poses]
    lines = [
        "{",
        f'  "dt": {json.dumps(trace.dt)},',
        f'  "end": {json.dumps(trace.end)},',
        '  "events": [',
        *json_items(events),
        "  ],",
        '  "format": "hindsight-trace",',
        '  "poses": [',
        *json_items(poses),
        "  ],",
        f'  "ticks": {trace.ticks},',
        f'  "version": {TRACE_VERSION}',
        "}",
    ]
    return "\n".join(lines) + "\n"


def _plain(value: Detail) -> str | int | float | bool | list[str]:
    if isinstance(value, tuple):
        return list(value)
    if isinstance(value, float):
        return round3(value)
    return value
