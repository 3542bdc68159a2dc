"""Scenario files: a `*.scenario.yaml` in, its data as written (`ScenarioFile`) out; and the run's types.

A scenario says which spec to run, where the robot starts, for how long, at which timestep and
speed, how the sensors behave (initial values and scripted events) and which regions lie beyond the
known map (hidden until the new-region sensor reports them). `load_scenario` and `read_scenario`
compose the YAML into nodes and read every value, reporting each problem of form as a diagnostic
that points at the offending key or value (docs/runtime.md describes the format). They compile
nothing: `runtime.prepare` compiles the spec the scenario names and checks the names against it,
which gives the `Scenario` a run takes. (Past 400 lines: the reader of every part of the format, kept
in one place beside the types it fills, so that a new key is one edit here and one in prepare.py.)
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Literal

import yaml

from hindsight.compiler import files, gr1, maps
from hindsight.compiler.diagnostics import CompileError, Diagnostic, Diagnostics
from hindsight.compiler.errorcodes import COARSE_STEP, SCENARIO_NOT_FOUND, SCENARIO_SCHEMA, SCENARIO_SYNTAX
from hindsight.compiler.map_reader import RANGE_TEXT, in_range
from hindsight.compiler.source import Source, Span
from hindsight.compiler.yaml_reader import (
    YamlReader,
    error_offset,
    is_empty,
    node_span,
    read_boolean,
    read_number,
    read_point,
    scalar,
)
from hindsight.runtime import motion

if TYPE_CHECKING:
    from hindsight.compiler.pipeline import Compilation

# ---------------------------------------------------------------- the run's scenario

Actions = Literal["on-arrival", "immediate"]


@dataclass(frozen=True, slots=True)
class At:
    """At a time, in simulated seconds from the start."""

    time: float


@dataclass(frozen=True, slots=True)
class Entering:
    """Each time the robot enters a region (the start region is not entered)."""

    region: str


@dataclass(frozen=True, slots=True)
class Leaving:
    """Each time the robot leaves a region."""

    region: str


@dataclass(frozen=True, slots=True)
class Arriving:
    """Each time the robot arrives in a region: its automaton state moves there (after the motion)."""

    region: str


Trigger = At | Entering | Leaving | Arriving


@dataclass(frozen=True, slots=True)
class SensorEvent:
    """A scripted sensor change: `sensor` becomes `value` on the trigger, for `hold` seconds if given."""

    sensor: str
    value: bool
    trigger: Trigger
    hold: float | None = None  # after this many seconds the sensor takes the opposite value
    span: Span | None = field(default=None, compare=False)
    once: bool = False  # an on_entering/on_leaving event fires the first time only
    after: float = 0.0  # an on_entering/on_leaving event is armed from this time on


@dataclass(frozen=True, slots=True)
class SizeClass:
    """A class of the new-region sensor: a region of at most `up_to` m² (None: larger than the rest)
    raises `sensor` (thesis Section 4.3.2: larger than the threshold is a classroom, else an office)."""

    sensor: str
    up_to: float | None


@dataclass(frozen=True, slots=True)
class HiddenRegion:
    """A region beyond the known map; its sensor reports it when the robot is in a `seen_from` region.

    `sensor` is the one written in the scenario, or the one its size class names (then `area` is the
    area the new-region sensor measured); behind a door (`opens_at`) it is walled off until then.
    """

    region: maps.Region
    sensor: str
    seen_from: tuple[str, ...]
    opens_at: float | None = None  # seconds: the door to it opens then (None: open from the start)
    area: float | None = None  # m², when the region was classified by size


@dataclass(frozen=True, slots=True)
class Scenario:
    """A scenario checked against the compiled spec it runs (made by `runtime.prepare`)."""

    source: Source
    compilation: Compilation
    start: str
    duration: float  # simulated seconds
    dt: float  # the fixed timestep, seconds
    seed: int
    speed: float  # metres per second
    noise: float  # standard deviation of the velocity noise, metres per second
    sample: float  # seconds between recorded poses
    sensors: tuple[tuple[str, bool], ...]  # the initial value of every sensor of the spec
    events: tuple[SensorEvent, ...]
    hidden: tuple[HiddenRegion, ...]
    diagnostics: tuple[Diagnostic, ...] = ()  # warnings
    actions: Actions = "on-arrival"  # when a successor's actions take effect (LTLMoP's fast-slow)
    size_classes: tuple[SizeClass, ...] = ()  # how the new-region sensor classifies by size
    arrival: motion.Arrival = motion.POINT  # where a robot sent to a region counts as arrived
    latched: frozenset[str] = frozenset()  # sensors whose pulses between two steps reach the next step

    @property
    def spec(self) -> gr1.Spec:
        return self.compilation.spec

    @property
    def world(self) -> maps.Map:
        world = self.compilation.unit.world
        assert world is not None, "a scenario's spec has a map (checked when loading)"
        return world


# ---------------------------------------------------------------- the file's data, as written


@dataclass(frozen=True, slots=True)
class Named:
    """A name or path as written in the scenario, and where."""

    text: str
    span: Span


@dataclass(frozen=True, slots=True)
class ScriptedEvent:
    """An event as written; `place` is where an on_entering/on_leaving region is named."""

    sensor: Named
    value: bool
    trigger: Trigger
    place: Span | None
    hold: float | None
    span: Span
    once: bool = False
    after: float = 0.0


@dataclass(frozen=True, slots=True)
class HiddenEntry:
    """A hidden region as written: its polygon, its sensor (None: classified by size) and, if given,
    the regions it is seen from and when its door opens."""

    region: maps.Region
    sensor: Named | None
    seen_from: tuple[Named, ...] | None
    points_span: Span
    opens_at: float | None = None


@dataclass(frozen=True, slots=True)
class ScenarioFile:
    """A scenario file's values, each read and of the right form; names are not checked yet."""

    source: Source
    spec: Named  # the path of the spec to run, relative to the scenario file
    start: Named | None  # None when missing or unreadable (already reported)
    numbers: dict[str, float] | None  # duration, dt, seed, speed, noise, sample; None after an error
    sensors: tuple[tuple[Named, bool], ...]  # initial values, in file order
    events: tuple[ScriptedEvent, ...]
    hidden: tuple[HiddenEntry, ...]
    actions: Actions | None = None  # None: as the spec's header says (fastslow: immediate)
    size_classes: tuple[tuple[Named, float | None], ...] = ()  # (sensor, up_to m²), in file order
    size_classes_span: Span | None = None
    arrival: motion.Arrival = motion.POINT  # 'arrival:' (point, crossing or {depth: METRES})
    latched: tuple[Named, ...] = ()  # 'latched:', sensors declared latched
    level: tuple[Named, ...] = ()  # 'level:', sensors declared level-triggered
    actions_span: Span | None = None  # where 'actions:' is written

    @property
    def spec_path(self) -> Path:
        """Return the spec's path: as written, relative to the scenario file's folder."""
        return Path(self.source.path).parent / self.spec.text


MAX_STRIDE = 0.25  # metres per timestep; the motion controller's margins are a few tenths of a metre
MAX_DURATION = 86_400.0  # simulated seconds: one day
MAX_TICKS = 1_000_000  # duration / dt: a run of at most a million timesteps (minutes of wall time)
DEFAULTS = {"dt": 0.1, "seed": 0, "speed": 1.0, "noise": 0.0, "sample": 0.5}
_KEYS = (
    "spec",
    "start",
    "duration",
    "dt",
    "seed",
    "speed",
    "noise",
    "sample",
    "actions",
    "sensors",
    "events",
    "hidden",
    "size_classes",
    "arrival",
    "latched",
    "level",
)
_REQUIRED = ("spec", "start", "duration")
_EVENT_KEYS = ("sensor", "value", "at", "on_entering", "on_leaving", "on_arriving", "for", "once", "after")
_TRIGGERS = ("at", "on_entering", "on_leaving", "on_arriving")
_HIDDEN_KEYS = ("name", "points", "sensor", "seen_from", "opens_at")
_ACTIONS: tuple[Actions, ...] = ("on-arrival", "immediate")

# ---------------------------------------------------------------- loading


def load_scenario(path: str | Path) -> ScenarioFile:
    """Read a scenario file's data; raise CompileError with every diagnostic on an error."""
    diagnostics = Diagnostics()
    source = read_scenario_text(path, diagnostics)
    data = read_scenario(source, diagnostics) if source is not None else None
    if data is None or diagnostics.has_errors:
        raise CompileError(diagnostics.items)
    return data


def read_scenario_text(path: str | Path, diagnostics: Diagnostics) -> Source | None:
    """Return a scenario file's text, or None after reporting why it cannot be read."""
    return files.read_source(path, diagnostics, "scenario", SCENARIO_NOT_FOUND)


def read_scenario(source: Source, diagnostics: Diagnostics) -> ScenarioFile | None:
    """Read a scenario text's values and report every problem of form.

    Returns what could be read (a part that is wrong is left out, after its diagnostic), so that
    the spec can still be compiled and the rest checked; None when no spec is named.
    """
    reader = _Reader(source, diagnostics, SCENARIO_SCHEMA.code)
    root = _compose(reader)
    if root is None:
        return None
    keys = reader.keys(root, _KEYS, "the scenario")
    for key in _REQUIRED:
        if key not in keys and not reader.misspelt(root, key):
            reader.schema(f"the scenario has no '{key}'", node_span(root), _REQUIRED_HINTS[key])
    spec = None
    if "spec" in keys:
        spec = reader.named(
            keys["spec"], "the spec", "write the path of a .spec file, relative to the scenario"
        )
    numbers = _read_numbers(reader, keys)
    if spec is None:
        return None
    classes_node = keys.get("size_classes")
    start = None
    if "start" in keys:
        start = reader.named(keys["start"], "'start'", "write the name of the region the robot starts in")
    return ScenarioFile(
        source=source,
        spec=spec,
        start=start,
        numbers=numbers,
        sensors=_read_initial(reader, keys.get("sensors")),
        events=tuple(
            event
            for item in reader.items(
                keys.get("events"),
                "events",
                "write each event as '- {sensor: NAME, value: true, at: SECONDS}'",
            )
            if (event := _read_event(reader, item)) is not None
        ),
        hidden=tuple(
            entry
            for item in reader.items(
                keys.get("hidden"), "hidden", "write each region as '- name: NAME' with 'points' and 'sensor'"
            )
            if (entry := _read_hidden_entry(reader, item)) is not None
        ),
        actions=_read_actions(reader, keys.get("actions")),
        size_classes=_read_size_classes(reader, classes_node),
        size_classes_span=node_span(classes_node) if classes_node is not None else None,
        arrival=_read_arrival(reader, keys.get("arrival")),
        latched=_read_sensor_list(reader, keys.get("latched"), "latched"),
        level=_read_sensor_list(reader, keys.get("level"), "level"),
        actions_span=node_span(keys["actions"]) if "actions" in keys else None,
    )


def _read_actions(reader: _Reader, node: yaml.Node | None) -> Actions | None:
    """Read 'actions:', when a successor's actions take effect: on arrival or when it is chosen."""
    if node is None:
        return None
    value = scalar(node)
    for choice in _ACTIONS:
        if value == choice:
            return choice
    reader.schema(
        "'actions' must be 'on-arrival' or 'immediate'",
        node_span(node),
        "'immediate': actions take effect when the successor is chosen, motion completes later",
    )
    return None


def _read_arrival(reader: _Reader, node: yaml.Node | None) -> motion.Arrival:
    """Read 'arrival:', where a robot sent to a region counts as arrived (docs/runtime.md)."""
    hint = (
        "write 'point' (the region's arrival point), 'crossing' (just across the door, as LTLMoP)"
        " or '{depth: METRES}' (that far inside the region)"
    )
    if node is None:
        return motion.POINT
    if isinstance(node, yaml.MappingNode):
        keys = reader.keys(node, ("depth",), "'arrival'")
        depth = read_number(keys["depth"]) if "depth" in keys else None
        if depth is not None and depth > 0:
            return motion.Inside(depth)
        reader.schema("'arrival: {depth: ...}' must be a positive number of metres", node_span(node), hint)
        return motion.POINT
    value = scalar(node)
    if value == "point":
        return motion.POINT
    if value == "crossing":
        return motion.CROSSING
    reader.schema("'arrival' must be 'point', 'crossing' or '{depth: METRES}'", node_span(node), hint)
    return motion.POINT


def _read_size_classes(reader: _Reader, node: yaml.Node | None) -> tuple[tuple[Named, float | None], ...]:
    """Read 'size_classes:', the new-region sensor's classes by area: '- {sensor: S, up_to: M2}'."""
    hint = "write '- {sensor: SMALL, up_to: SQUARE_METRES}' per class, the largest as '- {sensor: LARGE}'"
    classes: list[tuple[Named, float | None]] = []
    bounds: list[float] = []
    for item in reader.items(node, "size_classes", hint):
        if not isinstance(item, yaml.MappingNode):
            reader.schema("a size class must be a mapping with 'sensor' and 'up_to'", node_span(item), hint)
            continue
        keys = reader.keys(item, ("sensor", "up_to"), "a size class")
        if "sensor" not in keys:
            if not reader.misspelt(item, "sensor"):
                reader.schema("the size class has no 'sensor'", node_span(item), hint)
            continue
        sensor = reader.named(keys["sensor"], "a size class's sensor", "write a sensor of the spec")
        up_to = None
        if "up_to" in keys:
            up_to = read_number(keys["up_to"])
            if up_to is None or up_to <= 0:
                reader.schema("'up_to' must be a positive area in m²", node_span(keys["up_to"]))
                continue
            if classes and (not bounds or classes[-1][1] is None or up_to <= bounds[-1]):
                reader.schema(
                    "the size classes must go from small to large, each 'up_to' above the one before,"
                    " the one without 'up_to' last",
                    node_span(keys["up_to"]),
                )
                continue
            bounds.append(up_to)
        elif classes and classes[-1][1] is None:
            reader.schema("only the last size class goes without 'up_to'", node_span(item), hint)
            continue
        if sensor is not None:
            classes.append((sensor, up_to))
    return tuple(classes)


_REQUIRED_HINTS = {
    "spec": "add 'spec: PATH', the mission to run (relative to the scenario file)",
    "start": "add 'start: REGION', the region the robot starts in",
    "duration": "add 'duration: SECONDS', how long to simulate",
}


def _compose(reader: _Reader) -> yaml.MappingNode | None:
    """Compose the scenario; report scenario-syntax, or scenario-schema unless it is a mapping."""
    if reader.too_deep(
        "the scenario", "a scenario is 'key: value' lines; events and hidden regions are lists"
    ):
        return None
    try:
        root = reader.compose()
    except yaml.MarkedYAMLError as error:
        offset = error_offset(error)
        problem = error.problem or error.context or "unreadable YAML"
        reader.error(SCENARIO_SYNTAX, f"the scenario is not valid YAML: {problem}", Span(offset, offset + 1))
        return None
    except yaml.YAMLError as error:
        reader.error(SCENARIO_SYNTAX, f"the scenario is not valid YAML: {error}", Span(0, 1))
        return None
    if root is None:
        reader.schema("the scenario file is empty", Span(0, 1), "start the file with 'spec: PATH'")
        return None
    if not isinstance(root, yaml.MappingNode) or reader.knows_no_key(root, _KEYS):
        what = "a list" if isinstance(root, yaml.SequenceNode) else "text"
        why = f"its top level is {what}, not a mapping with 'spec', 'start' and 'duration'"
        if isinstance(root, yaml.MappingNode):
            why = "none of its keys is a scenario's ('spec', 'start', 'duration', ...)"
        reader.not_this_kind(SCENARIO_SCHEMA, "a scenario", why, "start the file with 'spec: PATH'")
        return None
    return root


def _read_numbers(reader: _Reader, keys: dict[str, yaml.Node]) -> dict[str, float] | None:
    """Read duration, dt, seed, speed, noise and sample, with their defaults and ranges."""
    values: dict[str, float] = dict(DEFAULTS)
    checks: dict[str, tuple[Callable[[float], bool], str]] = {
        "duration": (
            lambda v: 0 < v <= MAX_DURATION,
            f"a positive number of seconds, at most {MAX_DURATION:g}",
        ),
        "dt": (lambda v: 0 < v <= 1, "a positive number of seconds, at most 1"),
        "seed": (lambda v: v == int(v), "a whole number"),
        "speed": (lambda v: v > 0, "a positive number of metres per second"),
        "noise": (lambda v: v >= 0, "zero or a positive number of metres per second"),
        "sample": (lambda v: v > 0, "a positive number of seconds"),
    }
    good = True
    for key, (fits, wanted) in checks.items():
        node = keys.get(key)
        if node is None:
            good = good and key in values
            continue
        value = read_number(node)
        if value is None or not fits(value):
            reader.schema(f"'{key}' must be {wanted}", node_span(node))
            good = False
        else:
            values[key] = value
    if good and values["dt"] > values["duration"]:
        reader.schema("'dt' is longer than 'duration'", node_span(keys["dt"]))
        good = False
    if good and values["duration"] / values["dt"] > MAX_TICKS:
        reader.schema(
            f"'duration' / 'dt' is {values['duration'] / values['dt']:.3g} timesteps,"
            f" more than {MAX_TICKS:,}",
            node_span(keys["duration"]),
            "shorten the duration or lengthen dt",
        )
        good = False
    stride = values["speed"] * values["dt"]
    if good and stride > MAX_STRIDE:
        where = keys.get("speed") or keys.get("dt")
        reader.warning(
            COARSE_STEP,
            f"the robot moves {stride:g} m in one timestep",
            node_span(where) if where is not None else None,
            f"keep speed × dt under {MAX_STRIDE:g} m, or the robot may jump past where it should stop",
        )
    return values if good else None


def _read_initial(reader: _Reader, node: yaml.Node | None) -> tuple[tuple[Named, bool], ...]:
    """Read 'sensors:', a mapping from sensor names to their initial values."""
    if node is None or is_empty(node):
        return ()
    if not isinstance(node, yaml.MappingNode):
        reader.schema(
            "'sensors' must map sensor names to their initial values",
            node_span(node),
            "write for example 'sensors: {fire: false, person: true}'",
        )
        return ()
    values: dict[str, tuple[Named, bool]] = {}
    for key_node, value_node in node.value:
        name = scalar(key_node)
        if name is None:
            continue
        value = read_boolean(value_node)
        if value is None:
            reader.schema(f"the initial value of '{name}' must be true or false", node_span(value_node))
        elif name in values:
            reader.schema(f"sensor '{name}' is given twice", node_span(key_node))
        else:
            values[name] = (Named(name, node_span(key_node)), value)
    return tuple(values.values())


def _read_event(reader: _Reader, node: yaml.Node) -> ScriptedEvent | None:
    """Read one scripted sensor change, or report why it cannot be read."""
    if not isinstance(node, yaml.MappingNode):
        reader.schema(
            "an event must be a mapping",
            node_span(node),
            "write for example '- {sensor: fire, value: true, at: 12.5}'",
        )
        return None
    keys = reader.keys(node, _EVENT_KEYS, "an event")
    good = True
    sensor = None
    if "sensor" not in keys:
        if not reader.misspelt(node, "sensor"):
            reader.schema("the event has no 'sensor'", node_span(node))
        good = False
    else:
        sensor = reader.named(keys["sensor"], "the event's sensor", "write the name of a sensor of the spec")
    value = None
    if "value" not in keys:
        if not reader.misspelt(node, "value"):
            reader.schema("the event has no 'value'", node_span(node), "add 'value: true' or 'value: false'")
        good = False
    elif (value := read_boolean(keys["value"])) is None:
        reader.schema("the event's 'value' must be true or false", node_span(keys["value"]))
        good = False
    trigger = _read_trigger(reader, node, keys)
    hold = None
    if "for" in keys:
        hold = read_number(keys["for"])
        if hold is None or hold <= 0:
            reader.schema("'for' must be a positive number of seconds", node_span(keys["for"]))
            good = False
    once, after = False, 0.0
    for key in ("once", "after"):
        if key in keys and isinstance(trigger, At):
            reader.schema(f"'{key}' is for events on the robot's moves, not 'at'", node_span(keys[key]))
            good = False
    if "once" in keys:
        flag = read_boolean(keys["once"])
        if flag is None:
            reader.schema("'once' must be true or false", node_span(keys["once"]))
            good = False
        once = bool(flag)
    if "after" in keys:
        found = read_number(keys["after"])
        if found is None or found < 0:
            reader.schema("'after' must be a time in seconds, zero or more", node_span(keys["after"]))
            good = False
        else:
            after = found
    if not good or trigger is None or sensor is None or value is None:
        return None
    place = next((node_span(keys[key]) for key in _TRIGGERS[1:] if key in keys), None)
    return ScriptedEvent(sensor, value, trigger, place, hold, node_span(node), once, after)


def _read_trigger(reader: _Reader, node: yaml.MappingNode, keys: dict[str, yaml.Node]) -> Trigger | None:
    given = [key for key in _TRIGGERS if key in keys]
    if len(given) != 1:
        reader.schema(
            "an event needs exactly one of 'at', 'on_entering', 'on_leaving', 'on_arriving'"
            + (f" (it has {', '.join(repr(k) for k in given)})" if given else ""),
            node_span(keys[given[1]]) if len(given) > 1 else node_span(node),
            "'at: SECONDS' for a time, 'on_entering: REGION', 'on_leaving: REGION' or 'on_arriving: REGION'"
            " for the robot's moves",
        )
        return None
    key = given[0]
    if key == "at":
        time = read_number(keys[key])
        if time is None or time < 0:
            reader.schema("'at' must be a time in seconds, zero or more", node_span(keys[key]))
            return None
        return At(time)
    name = reader.named(keys[key], f"'{key}'", "write the name of a region")
    if name is None:
        return None
    if key == "on_arriving":
        return Arriving(name.text)
    return Entering(name.text) if key == "on_entering" else Leaving(name.text)


def _read_hidden_entry(reader: _Reader, node: yaml.Node) -> HiddenEntry | None:
    """Read one hidden region, or report why it cannot be read."""
    if not isinstance(node, yaml.MappingNode):
        reader.schema(
            "a hidden region must be a mapping with 'name', 'points' and 'sensor'",
            node_span(node),
            "write '- name: NAME', 'points: [[x, y], ...]' and 'sensor: SENSOR' on separate lines",
        )
        return None
    keys = reader.keys(node, _HIDDEN_KEYS, "a hidden region")
    for key in ("name", "points"):  # no 'sensor': the scenario's size_classes classify it
        if key not in keys and not reader.misspelt(node, key):
            reader.schema(f"the hidden region has no '{key}'", node_span(node), _HIDDEN_HINTS[key])
    name = reader.named(keys["name"], "a hidden region's name", "a single word") if "name" in keys else None
    points = _read_points(reader, keys["points"], name) if "points" in keys else None
    sensor = None
    if "sensor" in keys:
        sensor = reader.named(keys["sensor"], "the hidden region's sensor", "write the new-region sensor")
    seen_from = None
    if "seen_from" in keys:
        seen_from = _read_names(reader, keys["seen_from"])
    opens_at = None
    if "opens_at" in keys:
        opens_at = read_number(keys["opens_at"])
        if opens_at is None or opens_at < 0:
            reader.schema("'opens_at' must be a time in seconds, zero or more", node_span(keys["opens_at"]))
            return None
    if (
        name is None
        or points is None
        or ("sensor" in keys and sensor is None)
        or ("seen_from" in keys and seen_from is None)
    ):
        return None
    return HiddenEntry(
        maps.Region(name.text, points, name.span), sensor, seen_from, node_span(keys["points"]), opens_at
    )


_HIDDEN_HINTS = {
    "name": "add 'name: NAME', the region's name once it is discovered",
    "points": "add 'points: [[x, y], ...]', the corners the new-region sensor returns",
    "sensor": "add 'sensor: SENSOR', the spec's new-region sensor that reports it",
}


def _read_points(reader: _Reader, node: yaml.Node, name: Named | None) -> tuple[maps.Point, ...] | None:
    shown = f"hidden region '{name.text}'" if name else "a hidden region"
    pairs = node.value if isinstance(node, yaml.SequenceNode) else None
    points = [read_point(item) for item in pairs] if pairs is not None else [None]
    if pairs is None or any(point is None for point in points):
        reader.schema(
            f"the points of {shown} must be a list of [x, y] pairs of numbers",
            node_span(node),
            "write the points as [[x1, y1], [x2, y2], ...] in metres",
        )
        return None
    kept = tuple(point for point in points if point is not None)
    if not all(in_range(point) for point in kept):
        reader.schema(
            f"a point of {shown} lies outside the map's range {RANGE_TEXT}",
            node_span(node),
            "coordinates are metres from the map's origin, as in the map file",
        )
        return None
    return kept


def _read_sensor_list(reader: _Reader, node: yaml.Node | None, key: str) -> tuple[Named, ...]:
    """Read 'latched:' or 'level:', a list of sensor names."""
    if node is None or is_empty(node):
        return ()
    hint = f"write '{key}: [SENSOR, ...]'"
    if not isinstance(node, yaml.SequenceNode):
        reader.schema(f"'{key}' must be a list of sensor names", node_span(node), hint)
        return ()
    found = (reader.named(item, f"a sensor in '{key}'", hint) for item in node.value)
    return tuple(name for name in found if name is not None)


def _read_names(reader: _Reader, node: yaml.Node) -> tuple[Named, ...] | None:
    if not isinstance(node, yaml.SequenceNode) or not node.value:
        reader.schema("'seen_from' must be a list of region names", node_span(node), "write [REGION, ...]")
        return None
    found = [
        reader.named(item, "a region in 'seen_from'", "write the name of a known region")
        for item in node.value
    ]
    names = tuple(name for name in found if name is not None)
    return names if len(names) == len(found) else None


# ---------------------------------------------------------------- YAML nodes


class _Reader(YamlReader):
    """The scenario's YAML reader: lists and plain text values, with the scenario's wording."""

    def items(self, node: yaml.Node | None, key: str, hint: str) -> list[yaml.Node]:
        """Return the items of a list value; an absent or empty value is an empty list."""
        if node is None or is_empty(node):
            return []
        if not isinstance(node, yaml.SequenceNode):
            self.schema(f"'{key}' must be a list", node_span(node), hint)
            return []
        return list(node.value)

    def named(self, node: yaml.Node, what: str, hint: str) -> Named | None:
        """Return a plain text value and its span, or report that it must be one."""
        value = scalar(node)
        if value is None or not value:
            self.schema(f"{what} must be a name or a path, not a list or mapping", node_span(node), hint)
            return None
        return Named(value, node_span(node))
