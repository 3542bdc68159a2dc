"""A run's inputs put together: a scenario file in, the checked `Scenario` with its compiled spec out.

`runtime.scenario` reads the file's data and compiles nothing; here the spec it names is compiled
(a mission, or an LTLMoP project as it is) and every name of the scenario is checked against it:
the start region, the scripted sensors and regions, and the hidden regions (their sensors, the
regions they are seen from, and that they fit beside the known map without overlapping it). Each
problem is a diagnostic pointing into the scenario; the spec's own diagnostics come along.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import shapely
from shapely import Polygon

from hindsight.compiler import files, gr1, maps
from hindsight.compiler.diagnostics import CompileError, Diagnostics, did_you_mean
from hindsight.compiler.errorcodes import (
    DUPLICATE_REGION,
    HIDDEN_UNREACHABLE,
    IMMEDIATE_ACTIONS,
    NO_RESYNTHESIS,
    OVERLAPPING_REGIONS,
    SCENARIO_SCHEMA,
    SELF_INTERSECTING_REGION,
    SPEC_NOT_FOUND,
    TOO_FEW_POINTS,
    UNKNOWN_NAME,
)
from hindsight.compiler.ltlmop.detect import is_ltlmop_spec
from hindsight.compiler.map_reader import check_region_name
from hindsight.compiler.pipeline import Checked, Compilation, compile_source
from hindsight.compiler.source import Source
from hindsight.compiler.yaml_reader import YamlReader
from hindsight.runtime.scenario import (
    Arriving,
    Entering,
    HiddenEntry,
    HiddenRegion,
    Leaving,
    Named,
    Scenario,
    ScenarioFile,
    ScriptedEvent,
    SensorEvent,
    SizeClass,
    read_scenario,
    read_scenario_text,
)
from hindsight.runtime.sensing import tracked_sensors


def open_scenario(path: str | Path) -> Scenario:
    """Read a scenario file, compile its spec and check it; raise CompileError with every diagnostic."""
    diagnostics = Diagnostics()
    source = read_scenario_text(path, diagnostics)
    scenario = prepare_scenario(source, diagnostics) if source is not None else None
    if scenario is None:
        raise CompileError(diagnostics.items)
    return scenario


def prepare_scenario(source: Source, diagnostics: Diagnostics) -> Scenario | None:
    """Read a scenario text, compile its spec and check it; report every problem; None on an error.

    A scenario with problems of form still has its spec compiled and its names checked, as far as it
    could be read, so that one run shows them all.
    """
    local = Diagnostics()  # the log given may hold other files' errors
    data = read_scenario(source, local)
    scenario = check_scenario(data, local) if data is not None else None
    diagnostics.extend(local.items)
    return None if local.has_errors else scenario


def check_scenario(data: ScenarioFile, diagnostics: Diagnostics) -> Scenario | None:
    """Compile the scenario's spec and check the scenario's names against it; None on an error."""
    compilation = _compile(data, diagnostics)
    if compilation is None:
        return None
    check = _Check(data.source, diagnostics, SCENARIO_SCHEMA.code)
    world = compilation.unit.world
    if world is None:
        check.error(
            SCENARIO_SCHEMA,
            "the scenario's spec has no map, so there is nowhere to drive",
            data.spec.span,
            "give the spec a 'map:' in its header",
        )
        return None
    spec = compilation.spec
    sensors = tuple(v.name for v in spec.variables if v.kind == "sensor")
    classes = _check_size_classes(check, data, sensors)
    hidden = _check_hidden(check, data.hidden, world, sensors, classes, bool(data.size_classes))
    driven = {c.sensor: "reports the regions of its size class" for c in classes} | {
        h.sensor: f"reports hidden region '{h.region.name}'" for h in hidden
    }
    start = _check_start(check, data.start, world)
    initial = {name.text: value for name, value in data.sensors if _sensor_fits(check, name, sensors, driven)}
    regions = (*world.names, *(h.region.name for h in hidden))
    events = tuple(
        SensorEvent(
            event.sensor.text, event.value, event.trigger, event.hold, event.span, event.once, event.after
        )
        for event in data.events
        if _event_fits(check, event, sensors, driven, regions)
    )
    _warn_unused_discoveries(check, hidden, spec)
    if data.actions == "immediate" and not _fastslow(compilation) and _ties_actions_to_regions(spec):
        check.diagnostics.warning(
            IMMEDIATE_ACTIONS,
            "'actions: immediate' runs a controller synthesized for actions on arrival: an action tied to a "
            "region may switch on while the robot is still outside it",
            data.source,
            data.actions_span,
            "put 'fastslow: true' in the spec's header, so that synthesis accounts for it (docs/runtime.md, "
            "Immediate actions)",
        )
    latched = _check_latching(check, data, spec, driven)
    numbers = data.numbers
    if check.errors or start is None or numbers is None:
        return None
    return Scenario(
        source=data.source,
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
        actions=data.actions or ("immediate" if _fastslow(compilation) else "on-arrival"),
        size_classes=classes,
        arrival=data.arrival,
        latched=latched,
    )


def _check_latching(
    check: _Check, data: ScenarioFile, spec: gr1.Spec, driven: dict[str, str]
) -> frozenset[str]:
    """Return the latched sensors: those a memory sentence tracks, then as the scenario declares."""
    sensors = [v.name for v in spec.variables if v.kind == "sensor"]
    declared: dict[str, str] = {}
    for key, names in (("latched", data.latched), ("level", data.level)):
        for name in names:
            if not _sensor_fits(check, name, sensors, driven):
                continue
            if name.text in declared:
                check.error(
                    SCENARIO_SCHEMA,
                    f"sensor '{name.text}' is declared {declared[name.text]} and {key}"
                    if declared[name.text] != key
                    else f"sensor '{name.text}' is declared {key} twice",
                    name.span,
                    "a sensor is either latched (a pulse reaches the next step) or level (read as it is)",
                )
                continue
            declared[name.text] = key
    tracked = tracked_sensors(spec) - set(driven)
    return frozenset(
        name for name in sensors if declared.get(name, "latched" if name in tracked else "level") == "latched"
    )


def _ties_actions_to_regions(spec: gr1.Spec) -> bool:
    """Tell whether synthesis for immediate actions would add to the spec (`fastslow: true`): a next
    action tied to the next region, which a switch before the motion can break."""
    from hindsight.compiler.passes.fastslow import add_intermediate_safety

    return add_intermediate_safety(spec).sys_safety != spec.sys_safety


def _fastslow(compilation: Compilation) -> bool:
    """Return whether the spec was synthesized for immediate actions (its header's `fastslow`)."""
    try:
        return compilation.stage(Checked).syntax.header.fastslow
    except ValueError:  # a compilation without a checked program (none is run today)
        return False


def _compile(data: ScenarioFile, diagnostics: Diagnostics) -> Compilation | None:
    """Compile the scenario's spec; its diagnostics join the scenario's."""
    path = data.spec_path
    if not path.is_file():
        diagnostics.error(
            SPEC_NOT_FOUND,
            f"cannot read spec '{data.spec.text}'",
            data.source,
            data.spec.span,
            f"the spec path is relative to the scenario file (looked for {path})",
        )
        return None
    try:  # the spec a scenario names: within the size cap, inside --root / HINDSIGHT_ROOT if one is set
        text = files.read_text(path, files.limits_from_environment(), confined=True)
    except files.FileProblem as problem:
        diagnostics.error(
            problem.code,
            f"cannot read spec '{data.spec.text}': {problem.message}",
            data.source,
            data.spec.span,
        )
        return None
    try:
        source = Source(str(path), text)
        if is_ltlmop_spec(text):  # an LTLMoP project runs as it is
            from hindsight.compiler.ltlmop.project import compile_project

            compilation = compile_project(source)
        else:
            compilation = compile_source(source)
    except CompileError as error:
        diagnostics.extend(error.diagnostics)
        return None
    diagnostics.extend(compilation.diagnostics)
    return compilation


# ---------------------------------------------------------------- names


class _Check(YamlReader):
    """Diagnostics about the scenario file's names, with the file filled in, errors counted."""

    def unknown(self, name: Named, kind: str, known: Sequence[str]) -> None:
        listed = ", ".join(known) if known else "none"
        self.error(
            UNKNOWN_NAME,
            f"unknown {kind} '{name.text}'",
            name.span,
            did_you_mean(name.text, known) or f"the {kind}s of the spec are: {listed}",
        )


def _check_start(check: _Check, start: Named | None, world: maps.Map) -> str | None:
    if start is None:
        return None
    if start.text not in world.names:
        check.unknown(start, "region", world.names)
        return None
    return start.text


def _sensor_fits(check: _Check, name: Named, sensors: Sequence[str], driven: dict[str, str]) -> bool:
    """Report a name that is no sensor of the spec, or a sensor a hidden region drives."""
    if name.text in driven:
        check.error(
            SCENARIO_SCHEMA,
            f"sensor '{name.text}' {driven[name.text]} and cannot be scripted",
            name.span,
            "a new-region sensor is true from when its region is seen until the robot re-synthesizes",
        )
        return False
    if name.text not in sensors:
        check.unknown(name, "sensor", sensors)
        return False
    return True


def _event_fits(
    check: _Check,
    event: ScriptedEvent,
    sensors: Sequence[str],
    driven: dict[str, str],
    regions: Sequence[str],
) -> bool:
    """Report an event's sensor that cannot be scripted and a region that is neither known nor hidden."""
    good = _sensor_fits(check, event.sensor, sensors, driven)
    trigger, place = event.trigger, event.place
    if (
        isinstance(trigger, Entering | Leaving | Arriving)
        and place is not None
        and trigger.region not in regions
    ):
        check.unknown(Named(trigger.region, place), "region", regions)
        good = False
    return good


# ---------------------------------------------------------------- hidden regions


def _check_size_classes(check: _Check, data: ScenarioFile, sensors: Sequence[str]) -> tuple[SizeClass, ...]:
    """Check that the size classes name sensors of the spec."""
    classes = []
    for name, up_to in data.size_classes:
        if name.text not in sensors:
            check.unknown(name, "sensor", sensors)
        else:
            classes.append(SizeClass(name.text, up_to))
    return tuple(classes) if len(classes) == len(data.size_classes) else ()


def classify(area: float, classes: Sequence[SizeClass]) -> str | None:
    """Return the sensor of the first size class the area fits (at most its `up_to`), None if none."""
    for size in classes:
        if size.up_to is None or area <= size.up_to + maps.MIN_OVERLAP_AREA:
            return size.sensor
    return None


def _sensor_of(
    check: _Check, entry: HiddenEntry, classes: Sequence[SizeClass], classes_written: bool
) -> tuple[str, float | None] | None:
    """Return the hidden region's sensor (as written, or its size class's) and the area it was classed by."""
    if entry.sensor is not None:
        return entry.sensor.text, None
    area = round(Polygon(entry.region.points).area, 6)
    if not classes:
        if not classes_written:  # written but wrong: reported already
            check.error(
                SCENARIO_SCHEMA,
                f"hidden region '{entry.region.name}' has no 'sensor' and the scenario no 'size_classes'",
                entry.region.span,
                "add 'sensor: SENSOR', or 'size_classes:' that classify discovered regions by area",
            )
        return None
    sensor = classify(area, classes)
    if sensor is None:
        largest = max(c.up_to for c in classes if c.up_to is not None)
        check.error(
            SCENARIO_SCHEMA,
            f"hidden region '{entry.region.name}' ({area:g} m²) is larger than every size class"
            f" (the largest goes up to {largest:g} m²)",
            entry.points_span,
            "give the last size class no 'up_to', so that it takes every larger region",
        )
    return (sensor, area) if sensor is not None else None


def _check_hidden(
    check: _Check,
    entries: Sequence[HiddenEntry],
    world: maps.Map,
    sensors: Sequence[str],
    classes: Sequence[SizeClass],
    classes_written: bool,
) -> tuple[HiddenRegion, ...]:
    """Check the hidden regions' sensors, names, geometry and neighbours against the map."""
    kept = [entry for entry in entries if _names_fit(check, entry, world, sensors)]
    kept = _check_hidden_names(check, kept, world)
    kept = [entry for entry in kept if _check_hidden_polygon(check, entry)]
    kept = [entry for entry in kept if _check_hidden_overlap(check, entry, world, kept)]
    # the regions that passed are checked on: every problem is reported at once, not one a run
    everything = (*world.regions, *(e.region for e in kept))
    adjacency = maps.compute_adjacency(everything)
    hidden: list[HiddenRegion] = []
    for index, entry in enumerate(kept, start=len(world.regions)):
        known_neighbours = tuple(name for name in adjacency[index] if name in world.names)
        seen_from = (
            tuple(name.text for name in entry.seen_from) if entry.seen_from is not None else known_neighbours
        )
        if not adjacency[index]:
            check.error(
                HIDDEN_UNREACHABLE,
                f"hidden region '{entry.region.name}' shares no edge with the map or another hidden region",
                entry.points_span,
                "a discovered region must open onto the known map: share an edge with a region",
            )
        elif not seen_from:
            check.error(
                HIDDEN_UNREACHABLE,
                f"hidden region '{entry.region.name}' touches no known region, so it is never seen",
                entry.points_span,
                "add 'seen_from: [REGION, ...]', the known regions it is seen from",
            )
        found = _sensor_of(check, entry, classes, classes_written)
        if found is not None:
            sensor, area = found
            hidden.append(HiddenRegion(entry.region, sensor, seen_from, entry.opens_at, area))
    return tuple(hidden) if len(hidden) == len(entries) else ()


def _names_fit(check: _Check, entry: HiddenEntry, world: maps.Map, sensors: Sequence[str]) -> bool:
    """Report a hidden region's sensor that is no sensor of the spec and seen_from names not on the map."""
    good = entry.sensor is None or entry.sensor.text in sensors
    if entry.sensor is not None and not good:
        check.unknown(entry.sensor, "sensor", sensors)
    for name in entry.seen_from or ():
        if name.text not in world.names:
            check.unknown(name, "region", world.names)
            good = False
    return good


def _check_hidden_names(check: _Check, entries: list[HiddenEntry], world: maps.Map) -> list[HiddenEntry]:
    """Keep the entries whose names are words, new to the map and not repeated."""
    kept: list[HiddenEntry] = []
    seen: set[str] = set(world.names) | {o.name for o in world.obstacles}
    for entry in entries:
        name = entry.region.name
        if check_region_name(check, "hidden region", name, entry.region.span):
            if name in seen:
                check.error(
                    DUPLICATE_REGION,
                    f"hidden region '{name}' has the name of a region already there",
                    entry.region.span,
                    "a discovered region needs a name of its own",
                )
            else:
                kept.append(entry)
        seen.add(name)
    return kept


def _check_hidden_polygon(check: _Check, entry: HiddenEntry) -> bool:
    """Report a hidden region that is not a simple polygon."""
    name = entry.region.name
    hint = "list at least 3 corners in order around the boundary, without crossings"
    if len(set(entry.region.points)) < 3:  # shapely refuses to make a polygon of fewer
        count = len(set(entry.region.points))
        check.error(
            TOO_FEW_POINTS,
            f"hidden region '{name}' has {count} distinct corner{'s' if count != 1 else ''}, not a polygon",
            entry.points_span,
            hint,
        )
        return False
    polygon = Polygon(entry.region.points)
    if not polygon.is_valid or polygon.area <= 0:
        check.error(
            SELF_INTERSECTING_REGION,
            f"hidden region '{name}' is not a simple polygon ({shapely.is_valid_reason(polygon)})",
            entry.points_span,
            hint,
        )
        return False
    return True


def _check_hidden_overlap(
    check: _Check, entry: HiddenEntry, world: maps.Map, entries: Sequence[HiddenEntry]
) -> bool:
    """Report a hidden region (a simple polygon) that overlaps a region, an obstacle or another one."""
    name = entry.region.name
    polygon = entry.region.polygon
    others = [*world.regions, *world.obstacles, *(e.region for e in entries if e is not entry)]
    for other in others:
        area = maps.overlap_area(polygon, other.polygon)
        if area > maps.MIN_OVERLAP_AREA:
            check.error(
                OVERLAPPING_REGIONS,
                f"hidden region '{name}' overlaps '{other.name}' ({round(area, 3)} m²)",
                entry.points_span,
                "a hidden region lies beyond the map: it may share edges with regions but not area",
            )
            return False
    return True


def _warn_unused_discoveries(check: _Check, hidden: Sequence[HiddenRegion], spec: gr1.Spec) -> None:
    rules = {rule.sensor for rule in spec.resynthesis}
    for region in hidden:
        if region.sensor not in rules:
            check.diagnostics.warning(
                NO_RESYNTHESIS,
                f"no sentence of the spec re-synthesizes on '{region.sensor}', "
                f"so hidden region '{region.region.name}' is never added",
                check.source,
                region.region.span,
                f"add 'If you are sensing {region.sensor} then do re-synthesize' to the spec",
            )
