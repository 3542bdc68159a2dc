"""Scenario files: a `*.scenario.yaml` in, a checked `Scenario` (with its compiled spec) out.

A scenario says which spec to run, where the robot starts, for how long, at which timestep and
speed, how the sensors behave (initial values and scripted events) and which regions lie beyond the
known map (hidden until the new-region sensor reports them). `load_scenario` composes the YAML into
nodes, compiles the spec and checks every name against it; every problem is a diagnostic pointing
at the offending key or value (docs/runtime.md describes the format).
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import shapely
import yaml
from shapely import Polygon

from compiler import gr1, maps
from compiler.diagnostics import CompileError, Diagnostic, Diagnostics, did_you_mean
from compiler.ltlmop.project import compile_project, is_ltlmop_spec
from compiler.pipeline import Compilation, compile_file
from compiler.source import Source, Span
from compiler.yaml_reader import (
    error_offset,
    has_misspelt_key,
    node_span,
    read_boolean,
    read_keys,
    read_number,
    read_point,
    scalar,
)

# ---------------------------------------------------------------- the scenario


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


Trigger = At | Entering | Leaving


@dataclass(frozen=True, slots=True)
class SensorEvent:
    """A scripted sensor change: `sensor` becomes `value` on the trigger, for `hold` seconds if given."""

    sensor: str
    value: bool
    trigger: Trigger
    hold: float | None = None  # after this many seconds the sensor takes the opposite value
    span: Span | None = field(default=None, compare=False)


@dataclass(frozen=True, slots=True)
class HiddenRegion:
    """A region beyond the known map; its sensor reports it when the robot is in a `seen_from` region."""

    region: maps.Region
    sensor: str
    seen_from: tuple[str, ...]


@dataclass(frozen=True, slots=True)
class Scenario:
    """A checked scenario, with the compiled spec it runs."""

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

    @property
    def spec(self) -> gr1.Spec:
        return self.compilation.spec

    @property
    def world(self) -> maps.Map:
        world = self.compilation.unit.world
        assert world is not None, "a scenario's spec has a map (checked when loading)"
        return world


MAX_STRIDE = 0.25  # metres per timestep; the motion controller's margins are a few tenths of a metre
DEFAULTS = {"dt": 0.1, "seed": 0, "speed": 1.0, "noise": 0.0, "sample": 0.5}
_KEYS = ("spec", "start", "duration", "dt", "seed", "speed", "noise", "sample", "sensors", "events", "hidden")
_REQUIRED = ("spec", "start", "duration")
_EVENT_KEYS = ("sensor", "value", "at", "on_entering", "on_leaving", "for")
_TRIGGERS = ("at", "on_entering", "on_leaving")
_HIDDEN_KEYS = ("name", "points", "sensor", "seen_from")

# ---------------------------------------------------------------- loading


def load_scenario(path: str | Path) -> Scenario:
    """Read a scenario and compile its spec; raise CompileError with every diagnostic on an error."""
    path = Path(path)
    diagnostics = Diagnostics()
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        reason = error.strerror if isinstance(error, OSError) else "it is not UTF-8 text"
        diagnostics.error(
            "scenario-not-found", f"cannot read scenario '{path}': {reason or error}", None, None
        )
        raise CompileError(diagnostics.items) from None
    scenario = read_scenario(Source(str(path), text), diagnostics)
    if scenario is None or diagnostics.has_errors:
        raise CompileError(diagnostics.items)
    return scenario


def read_scenario(source: Source, diagnostics: Diagnostics) -> Scenario | None:
    """Check a scenario text and compile its spec; report every problem; None when one was an error."""
    reader = _Reader(source, diagnostics)
    root = reader.compose()
    if root is None:
        return None
    keys = reader.keys(root, _KEYS, "the scenario")
    for key in _REQUIRED:
        if key not in keys and not reader.misspelt(root, key):
            reader.error(
                "scenario-schema", f"the scenario has no '{key}'", node_span(root), _REQUIRED_HINTS[key]
            )
    compilation = _compile(reader, keys.get("spec"))
    numbers = _read_numbers(reader, keys)
    if compilation is None:
        return None
    world = compilation.unit.world
    if world is None:
        reader.error(
            "scenario-schema",
            "the scenario's spec has no map, so there is nowhere to drive",
            node_span(keys["spec"]),
            "give the spec a 'map:' in its header",
        )
        return None
    spec = compilation.spec
    sensors = tuple(v.name for v in spec.variables if v.kind == "sensor")
    hidden = _read_hidden(reader, keys.get("hidden"), world, sensors)
    driven = {h.sensor: h.region.name for h in hidden}
    start = _read_start(reader, keys.get("start"), world)
    initial = _read_initial(reader, keys.get("sensors"), sensors, driven)
    regions = (*world.names, *(h.region.name for h in hidden))
    events = _read_events(reader, keys.get("events"), sensors, driven, regions)
    _warn_unused_discoveries(reader, hidden, spec)
    if reader.errors or start is None or numbers is None:
        return None
    return Scenario(
        source=source,
        compilation=compilation,
        start=start,
        duration=numbers["duration"],
        dt=numbers["dt"],
        seed=int(numbers["seed"]),
        speed=numbers["speed"],
        noise=numbers["noise"],
        sample=numbers["sample"],
        sensors=tuple((name, initial.get(name, False)) for name in sensors),
        events=events,
        hidden=hidden,
        diagnostics=tuple(d for d in diagnostics.items if d.severity == "warning"),
    )


_REQUIRED_HINTS = {
    "spec": "add 'spec: PATH', the mission to run (relative to the scenario file)",
    "start": "add 'start: REGION', the region the robot starts in",
    "duration": "add 'duration: SECONDS', how long to simulate",
}


def _compile(reader: _Reader, node: yaml.Node | None) -> Compilation | None:
    """Compile the scenario's spec; its diagnostics join the scenario's."""
    if node is None:
        return None
    name = reader.text(node, "the spec", "write the path of a .spec file, relative to the scenario")
    if name is None:
        return None
    path = Path(reader.source.path).parent / name
    if not path.is_file():
        reader.error(
            "spec-not-found",
            f"cannot read spec '{name}'",
            node_span(node),
            f"the spec path is relative to the scenario file (looked for {path})",
        )
        return None
    try:
        text = path.read_text(encoding="utf-8")  # an LTLMoP project runs as it is (issue 10)
        compilation = compile_project(Source(str(path), text)) if is_ltlmop_spec(text) else compile_file(path)
    except CompileError as error:
        reader.diagnostics.extend(error.diagnostics)
        reader.errors += 1
        return None
    reader.diagnostics.extend(compilation.diagnostics)
    return compilation


def _read_numbers(reader: _Reader, keys: dict[str, yaml.Node]) -> dict[str, float] | None:
    """Read duration, dt, seed, speed, noise and sample, with their defaults and ranges."""
    values: dict[str, float] = dict(DEFAULTS)
    checks: dict[str, tuple[Callable[[float], bool], str]] = {
        "duration": (lambda v: v > 0, "a positive number of seconds"),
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
            reader.error("scenario-schema", f"'{key}' must be {wanted}", node_span(node))
            good = False
        else:
            values[key] = value
    if good and values["dt"] > values["duration"]:
        reader.error("scenario-schema", "'dt' is longer than 'duration'", node_span(keys["dt"]))
        good = False
    stride = values["speed"] * values["dt"]
    if good and stride > MAX_STRIDE:
        where = keys.get("speed") or keys.get("dt")
        reader.diagnostics.warning(
            "coarse-step",
            f"the robot moves {stride:g} m in one timestep",
            reader.source,
            node_span(where) if where is not None else None,
            f"keep speed × dt under {MAX_STRIDE:g} m, or the robot may jump past where it should stop",
        )
    return values if good else None


def _read_start(reader: _Reader, node: yaml.Node | None, world: maps.Map) -> str | None:
    if node is None:
        return None
    name = reader.text(node, "'start'", "write the name of the region the robot starts in")
    if name is not None and name not in world.names:
        reader.unknown(node, "region", name, world.names)
        return None
    return name


def _read_initial(
    reader: _Reader, node: yaml.Node | None, sensors: Sequence[str], driven: dict[str, str]
) -> dict[str, bool]:
    """Read 'sensors:', a mapping from sensor names to their initial values."""
    if node is None or _is_empty(node):
        return {}
    if not isinstance(node, yaml.MappingNode):
        reader.error(
            "scenario-schema",
            "'sensors' must map sensor names to their initial values",
            node_span(node),
            "write for example 'sensors: {fire: false, person: true}'",
        )
        return {}
    values: dict[str, bool] = {}
    for key_node, value_node in node.value:
        name = scalar(key_node)
        if name is None or not _sensor_fits(reader, key_node, name, sensors, driven):
            continue
        value = read_boolean(value_node)
        if value is None:
            reader.error(
                "scenario-schema",
                f"the initial value of '{name}' must be true or false",
                node_span(value_node),
            )
        elif name in values:
            reader.error("scenario-schema", f"sensor '{name}' is given twice", node_span(key_node))
        else:
            values[name] = value
    return values


def _sensor_fits(
    reader: _Reader, node: yaml.Node, name: str, sensors: Sequence[str], driven: dict[str, str]
) -> bool:
    """Report a name that is no sensor of the spec, or a sensor a hidden region drives."""
    if name in driven:
        reader.error(
            "scenario-schema",
            f"sensor '{name}' reports hidden region '{driven[name]}' and cannot be scripted",
            node_span(node),
            "a new-region sensor is true from when its region is seen until the robot re-synthesizes",
        )
        return False
    if name not in sensors:
        reader.unknown(node, "sensor", name, sensors)
        return False
    return True


def _read_events(
    reader: _Reader,
    node: yaml.Node | None,
    sensors: Sequence[str],
    driven: dict[str, str],
    regions: Sequence[str],
) -> tuple[SensorEvent, ...]:
    """Read 'events:', a list of scripted sensor changes."""
    items = reader.items(node, "events", "write each event as '- {sensor: NAME, value: true, at: SECONDS}'")
    events: list[SensorEvent] = []
    for item in items:
        event = _read_event(reader, item, sensors, driven, regions)
        if event is not None:
            events.append(event)
    return tuple(events)


def _read_event(
    reader: _Reader,
    node: yaml.Node,
    sensors: Sequence[str],
    driven: dict[str, str],
    regions: Sequence[str],
) -> SensorEvent | None:
    if not isinstance(node, yaml.MappingNode):
        reader.error(
            "scenario-schema",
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
            reader.error("scenario-schema", "the event has no 'sensor'", node_span(node))
        good = False
    else:
        sensor = reader.text(keys["sensor"], "the event's sensor", "write the name of a sensor of the spec")
        good = sensor is not None and _sensor_fits(reader, keys["sensor"], sensor, sensors, driven)
    value = None
    if "value" not in keys:
        if not reader.misspelt(node, "value"):
            reader.error(
                "scenario-schema",
                "the event has no 'value'",
                node_span(node),
                "add 'value: true' or 'value: false'",
            )
        good = False
    elif (value := read_boolean(keys["value"])) is None:
        reader.error("scenario-schema", "the event's 'value' must be true or false", node_span(keys["value"]))
        good = False
    trigger = _read_trigger(reader, node, keys, regions)
    hold = None
    if "for" in keys:
        hold = read_number(keys["for"])
        if hold is None or hold <= 0:
            reader.error(
                "scenario-schema", "'for' must be a positive number of seconds", node_span(keys["for"])
            )
            good = False
    if not good or trigger is None or sensor is None or value is None:
        return None
    return SensorEvent(sensor, value, trigger, hold, node_span(node))


def _read_trigger(
    reader: _Reader, node: yaml.MappingNode, keys: dict[str, yaml.Node], regions: Sequence[str]
) -> Trigger | None:
    given = [key for key in _TRIGGERS if key in keys]
    if len(given) != 1:
        reader.error(
            "scenario-schema",
            "an event needs exactly one of 'at', 'on_entering', 'on_leaving'"
            + (f" (it has {', '.join(repr(k) for k in given)})" if given else ""),
            node_span(keys[given[1]]) if len(given) > 1 else node_span(node),
            "'at: SECONDS' for a time, 'on_entering: REGION' or 'on_leaving: REGION' for the robot's moves",
        )
        return None
    key = given[0]
    if key == "at":
        time = read_number(keys[key])
        if time is None or time < 0:
            reader.error(
                "scenario-schema", "'at' must be a time in seconds, zero or more", node_span(keys[key])
            )
            return None
        return At(time)
    name = reader.text(keys[key], f"'{key}'", "write the name of a region")
    if name is None:
        return None
    if name not in regions:
        reader.unknown(keys[key], "region", name, regions)
        return None
    return Entering(name) if key == "on_entering" else Leaving(name)


# ---------------------------------------------------------------- hidden regions


@dataclass(frozen=True, slots=True)
class _HiddenEntry:
    region: maps.Region
    sensor: str
    seen_from: tuple[str, ...] | None
    points_span: Span
    seen_span: Span | None


def _read_hidden(
    reader: _Reader, node: yaml.Node | None, world: maps.Map, sensors: Sequence[str]
) -> tuple[HiddenRegion, ...]:
    """Read 'hidden:', the regions beyond the map, and check their names, geometry and neighbours."""
    items = reader.items(node, "hidden", "write each region as '- name: NAME' with 'points' and 'sensor'")
    entries = [entry for item in items if (entry := _read_hidden_entry(reader, item, world, sensors))]
    entries = _check_hidden_names(reader, entries, world)
    entries = [entry for entry in entries if _check_hidden_shape(reader, entry, world, entries)]
    if len(entries) != len(items):
        return ()
    everything = (*world.regions, *(e.region for e in entries))
    adjacency = maps.compute_adjacency(everything)
    hidden: list[HiddenRegion] = []
    for index, entry in enumerate(entries, start=len(world.regions)):
        known_neighbours = tuple(name for name in adjacency[index] if name in world.names)
        seen_from = entry.seen_from if entry.seen_from is not None else known_neighbours
        if not adjacency[index]:
            reader.error(
                "hidden-unreachable",
                f"hidden region '{entry.region.name}' shares no edge with the map or another hidden region",
                entry.points_span,
                "a discovered region must open onto the known map: share an edge with a region",
            )
        elif not seen_from:
            reader.error(
                "hidden-unreachable",
                f"hidden region '{entry.region.name}' touches no known region, so it is never seen",
                entry.points_span,
                "add 'seen_from: [REGION, ...]', the known regions it is seen from",
            )
        hidden.append(HiddenRegion(entry.region, entry.sensor, seen_from))
    return tuple(hidden)


def _read_hidden_entry(
    reader: _Reader, node: yaml.Node, world: maps.Map, sensors: Sequence[str]
) -> _HiddenEntry | None:
    if not isinstance(node, yaml.MappingNode):
        reader.error(
            "scenario-schema",
            "a hidden region must be a mapping with 'name', 'points' and 'sensor'",
            node_span(node),
            "write '- name: NAME', 'points: [[x, y], ...]' and 'sensor: SENSOR' on separate lines",
        )
        return None
    keys = reader.keys(node, _HIDDEN_KEYS, "a hidden region")
    for key in ("name", "points", "sensor"):
        if key not in keys and not reader.misspelt(node, key):
            reader.error(
                "scenario-schema", f"the hidden region has no '{key}'", node_span(node), _HIDDEN_HINTS[key]
            )
    name = reader.text(keys["name"], "a hidden region's name", "a single word") if "name" in keys else None
    points = _read_points(reader, keys["points"], name) if "points" in keys else None
    sensor = None
    if "sensor" in keys:
        sensor = reader.text(keys["sensor"], "the hidden region's sensor", "write the new-region sensor")
        if sensor is not None and sensor not in sensors:
            reader.unknown(keys["sensor"], "sensor", sensor, sensors)
            sensor = None
    seen_from = None
    if "seen_from" in keys:
        seen_from = _read_names(reader, keys["seen_from"], world.names)
    if name is None or points is None or sensor is None or ("seen_from" in keys and seen_from is None):
        return None
    return _HiddenEntry(
        maps.Region(name, points, node_span(keys["name"])),
        sensor,
        seen_from,
        node_span(keys["points"]),
        node_span(keys["seen_from"]) if "seen_from" in keys else None,
    )


_HIDDEN_HINTS = {
    "name": "add 'name: NAME', the region's name once it is discovered",
    "points": "add 'points: [[x, y], ...]', the corners the new-region sensor returns",
    "sensor": "add 'sensor: SENSOR', the spec's new-region sensor that reports it",
}


def _read_points(reader: _Reader, node: yaml.Node, name: str | None) -> tuple[maps.Point, ...] | None:
    shown = f"hidden region '{name}'" if name else "a hidden region"
    pairs = node.value if isinstance(node, yaml.SequenceNode) else None
    points = [read_point(item) for item in pairs] if pairs is not None else [None]
    if pairs is None or any(point is None for point in points):
        reader.error(
            "scenario-schema",
            f"the points of {shown} must be a list of [x, y] pairs of numbers",
            node_span(node),
            "write the points as [[x1, y1], [x2, y2], ...] in metres",
        )
        return None
    return tuple(point for point in points if point is not None)


def _read_names(reader: _Reader, node: yaml.Node, names: Sequence[str]) -> tuple[str, ...] | None:
    if not isinstance(node, yaml.SequenceNode) or not node.value:
        reader.error(
            "scenario-schema",
            "'seen_from' must be a list of region names",
            node_span(node),
            "write [REGION, ...]",
        )
        return None
    found: list[str] = []
    for item in node.value:
        name = reader.text(item, "a region in 'seen_from'", "write the name of a known region")
        if name is not None and name not in names:
            reader.unknown(item, "region", name, names)
        elif name is not None:
            found.append(name)
    return tuple(found) if len(found) == len(node.value) else None


def _check_hidden_names(reader: _Reader, entries: list[_HiddenEntry], world: maps.Map) -> list[_HiddenEntry]:
    """Keep the entries whose names are words, new to the map and not repeated."""
    kept: list[_HiddenEntry] = []
    seen: set[str] = set(world.names) | {o.name for o in world.obstacles}
    for entry in entries:
        name = entry.region.name
        problem = maps.name_problem(name)
        if problem is not None:
            reader.error(
                "bad-region-name",
                f"hidden region name '{name}' {problem}",
                entry.region.span,
                "a name is a letter or '_' followed by letters, digits or '_', and not a keyword",
            )
        elif name in seen:
            reader.error(
                "duplicate-region",
                f"hidden region '{name}' has the name of a region already there",
                entry.region.span,
                "a discovered region needs a name of its own",
            )
        else:
            kept.append(entry)
        seen.add(name)
    return kept


def _check_hidden_shape(
    reader: _Reader, entry: _HiddenEntry, world: maps.Map, entries: Sequence[_HiddenEntry]
) -> bool:
    """Report a hidden region that is not a simple polygon or overlaps a region or obstacle."""
    name = entry.region.name
    polygon = Polygon(entry.region.points)
    if len(set(entry.region.points)) < 3 or not polygon.is_valid or polygon.area <= 0:
        code = "too-few-points" if len(set(entry.region.points)) < 3 else "self-intersecting-region"
        reader.error(
            code,
            f"hidden region '{name}' is not a simple polygon ({shapely.is_valid_reason(polygon)})",
            entry.points_span,
            "list at least 3 corners in order around the boundary, without crossings",
        )
        return False
    others = [*world.regions, *world.obstacles, *(e.region for e in entries if e is not entry)]
    for other in others:
        area = float(shapely.intersection(polygon, other.polygon, grid_size=maps.GRID_SIZE).area)
        if area > maps.MIN_OVERLAP_AREA:
            reader.error(
                "overlapping-regions",
                f"hidden region '{name}' overlaps '{other.name}' ({round(area, 3)} m²)",
                entry.points_span,
                "a hidden region lies beyond the map: it may share edges with regions but not area",
            )
            return False
    return True


def _warn_unused_discoveries(reader: _Reader, hidden: Sequence[HiddenRegion], spec: gr1.Spec) -> None:
    rules = {rule.sensor for rule in spec.resynthesis}
    for region in hidden:
        if region.sensor not in rules:
            reader.diagnostics.warning(
                "no-resynthesis",
                f"no sentence of the spec re-synthesizes on '{region.sensor}', "
                f"so hidden region '{region.region.name}' is never added",
                reader.source,
                region.region.span,
                f"add 'If you are sensing {region.sensor} then do re-synthesize' to the spec",
            )


# ---------------------------------------------------------------- YAML nodes


class _Reader:
    """Reads the scenario's YAML nodes and reports problems at their spans."""

    def __init__(self, source: Source, diagnostics: Diagnostics) -> None:
        self.source = source
        self.diagnostics = diagnostics
        self.errors = 0

    def error(self, code: str, message: str, span: Span, hint: str | None = None) -> None:
        self.errors += 1
        self.diagnostics.error(code, message, self.source, span, hint)

    def compose(self) -> yaml.MappingNode | None:
        try:
            root = yaml.compose(self.source.text, Loader=yaml.SafeLoader)
        except yaml.MarkedYAMLError as error:
            offset = error_offset(error)
            problem = error.problem or error.context or "unreadable YAML"
            self.error(
                "scenario-syntax", f"the scenario is not valid YAML: {problem}", Span(offset, offset + 1)
            )
            return None
        except yaml.YAMLError as error:
            self.error("scenario-syntax", f"the scenario is not valid YAML: {error}", Span(0, 1))
            return None
        if not isinstance(root, yaml.MappingNode):
            self.error(
                "scenario-schema",
                "a scenario is a mapping with 'spec', 'start' and 'duration'",
                node_span(root) if root is not None else Span(0, 1),
                "start the file with 'spec: PATH'",
            )
            return None
        return root

    def keys(self, node: yaml.MappingNode, allowed: tuple[str, ...], where: str) -> dict[str, yaml.Node]:
        """Return a mapping's values by key; report unknown and repeated keys as scenario-schema."""
        return read_keys(node, allowed, where, functools.partial(self.error, "scenario-schema"))

    def misspelt(self, node: yaml.MappingNode, key: str) -> bool:
        """Tell whether the mapping has an unknown key close to `key` (already reported with a hint)."""
        return has_misspelt_key(node, key)

    def items(self, node: yaml.Node | None, key: str, hint: str) -> list[yaml.Node]:
        """Return the items of a list value; an absent or empty value is an empty list."""
        if node is None or _is_empty(node):
            return []
        if not isinstance(node, yaml.SequenceNode):
            self.error("scenario-schema", f"'{key}' must be a list", node_span(node), hint)
            return []
        return list(node.value)

    def text(self, node: yaml.Node, what: str, hint: str) -> str | None:
        """Return a plain text value, or report that it must be one."""
        value = scalar(node)
        if value is None or not value:
            self.error(
                "scenario-schema",
                f"{what} must be a name or a path, not a list or mapping",
                node_span(node),
                hint,
            )
            return None
        return value

    def unknown(self, node: yaml.Node, kind: str, name: str, known: Sequence[str]) -> None:
        listed = ", ".join(known) if known else "none"
        self.error(
            "unknown-name",
            f"unknown {kind} '{name}'",
            node_span(node),
            did_you_mean(name, known) or f"the {kind}s of the spec are: {listed}",
        )


def _is_empty(node: yaml.Node) -> bool:
    if isinstance(node, yaml.ScalarNode):
        return bool(node.tag == "tag:yaml.org,2002:null")
    return isinstance(node, yaml.SequenceNode | yaml.MappingNode) and not node.value
