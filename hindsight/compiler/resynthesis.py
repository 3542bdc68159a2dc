"""Re-synthesis (thesis Section 4.2, Algorithms 2 and 3): a compiled mission plus a discovered region in,
the mission the robot resumes with out.

In: a `Compilation`, the `Discovery` (the new region's polygon and the new-region sensor that found it)
and the `Snapshot` of the executing automaton (region, outputs, sensors, goal number). Out: a normal
`Compilation` of the same mission over the grown map, with the region added to the group the sensor's
rule names (so `all G`, `any G`, `each G` range over it), the snapshot as the only initial state (the
sensor and `resynthesize` reset to false) and the goals in Algorithm 3's order for the header's
`exploration`. A bad discovery is a diagnostic (`CompileError`); a snapshot that does not fit the
compilation is a bug of the caller (`ValueError`).

Three steps around the pipeline's own passes, nothing re-parsed: `grow_mission` (the compilation's
checked program and map, grown: a `Parsed` stage again, since the new region is a new name) runs
through the passes to `encode_regions`; `restart` rewrites that encoded spec; `validate_gr1` checks it.
"""

from __future__ import annotations

from collections.abc import Collection, Hashable, Mapping, Sequence
from dataclasses import dataclass, replace
from typing import assert_never

from hindsight.compiler import gr1, map_reader, maps
from hindsight.compiler import syntax as s
from hindsight.compiler.diagnostics import CompileError, Diagnostics
from hindsight.compiler.errorcodes import DUPLICATE_NAME, ISOLATED_REGION
from hindsight.compiler.names import RESYNTHESIZE
from hindsight.compiler.passes.encode_regions import region_cubes
from hindsight.compiler.pipeline import (
    Checked,
    Compilation,
    Encoded,
    Parsed,
    Unit,
    compilation_of,
    run_passes,
)
from hindsight.compiler.source import Source, Span

SNAPSHOT_KINDS = frozenset({"action", "custom", "memory", "resynthesize"})  # outputs a snapshot records


@dataclass(frozen=True, slots=True)
class Discovery:
    """A region found during execution: its geometry and the new-region sensor that reported it.

    `source` is where the region was described (a scenario file, with `region.span` pointing at its
    name there), for diagnostics; None describes the region in a one-line text of its own.
    """

    region: maps.Region
    sensor: str  # which spec.resynthesis rule fired (selects the group, or no group)
    source: Source | None = None


@dataclass(frozen=True, slots=True)
class Snapshot:
    """The executing automaton's state at the re-synthesis (thesis Algorithm 2, lines 2-3 and 6)."""

    region: str  # the region the robot is in (by name, not bits: the bit count may grow)
    outputs: Mapping[str, bool]  # every non-region output: actions, customs, memories, resynthesize
    sensors: Mapping[str, bool]  # every input: sensors and environment memories
    goal: int  # gamma_r: the goal being pursued, a 0-based index into the compilation's sys_liveness
    # the goals (indices as `goal`) the robot has never met but only passed vacuously (their condition
    # false): Algorithm 3 counts them incomplete even when numbered below `goal` (`reorder_goals`)
    unmet: frozenset[int] = frozenset()


@dataclass(frozen=True, slots=True)
class GoalKey:
    """What identifies a goal across compilations: its provenance, and which of its sentence's goals it is.

    `occurrence` numbers the goals with the same origin, sentence and note (for a quantifier copy the
    note names the member), in the compilation's order; every bundled spec has at most one.
    """

    origin: gr1.Origin
    sentence: int | None
    note: str
    occurrence: int


# ---------------------------------------------------------------- Algorithm 2


def resynthesize_spec(compilation: Compilation, discovery: Discovery, snapshot: Snapshot) -> Compilation:
    """Return the mission with the region added to the map and to its group, the current state as the
    initial condition, and the goals reordered by the header's exploration setting (Algorithm 3)."""
    old = compilation.spec
    world = compilation.unit.world
    if world is None:
        raise ValueError("only a spec with a map can discover regions")
    rule = _rule(old, discovery.sensor)
    check_snapshot(old, world, snapshot)
    diagnostics = Diagnostics()
    grown = grow_mission(compilation.stage(Checked), old, rule, discovery, diagnostics)
    if grown is None:
        raise CompileError(diagnostics.items)
    stages, dumps = run_passes(
        grown, diagnostics, _no_files, start="check_names", stop_after="encode_regions"
    )
    encoded = stages[-1]
    assert isinstance(encoded, Encoded)
    exploration = grown.syntax.header.exploration
    restarted = Encoded(encoded.unit, restart(encoded.spec, old, discovery.sensor, snapshot, exploration))
    validated, validated_dumps = run_passes(restarted, diagnostics, _no_files, start="validate_gr1")
    return compilation_of(
        (grown, *stages, *validated),
        (("parse", grown), *dumps, *validated_dumps),
        diagnostics,
        old.name,
    )


def _no_files(path: object) -> str:
    raise AssertionError(f"re-synthesis reads no files (asked for {path})")


def _rule(spec: gr1.Spec, sensor: str) -> gr1.Resynthesis:
    """Return the re-synthesis rule of a new-region sensor."""
    for rule in spec.resynthesis:
        if rule.sensor == sensor:
            return rule
    known = ", ".join(rule.sensor for rule in spec.resynthesis) or "none"
    raise ValueError(f"'{sensor}' triggers no re-synthesis rule (the rules' sensors: {known})")


def check_snapshot(spec: gr1.Spec, world: maps.Map, snapshot: Snapshot) -> None:
    """Raise ValueError unless the snapshot gives exactly the spec's inputs, recorded outputs and a goal."""
    inputs = set(spec.inputs)
    outputs = {v.name for v in spec.variables if v.kind in SNAPSHOT_KINDS}
    problems = []
    if snapshot.region not in world.names:
        problems.append(f"the robot's region '{snapshot.region}' is not on the map")
    for given, expected, what in (
        (snapshot.sensors, inputs, "inputs"),
        (snapshot.outputs, outputs, "outputs"),
    ):
        if missing := sorted(expected - set(given)):
            problems.append(f"no value for the {what} {', '.join(missing)}")
        if unknown := sorted(set(given) - expected):
            problems.append(f"{', '.join(unknown)} are not {what} of the spec")
    if not 0 <= snapshot.goal < max(1, len(spec.sys_liveness)):
        problems.append(f"goal {snapshot.goal} is not one of the spec's {len(spec.sys_liveness)} goals")
    if outside := sorted(j for j in snapshot.unmet if not 0 <= j < len(spec.sys_liveness)):
        problems.append(f"the unmet goals {', '.join(map(str, outside))} are not goals of the spec")
    if problems:
        raise ValueError("the snapshot does not fit the spec: " + "; ".join(problems))


# ---------------------------------------------------------------- the map and the groups (Section 4.2.2)


def grow_mission(
    checked: Checked, spec: gr1.Spec, rule: gr1.Resynthesis, discovery: Discovery, diagnostics: Diagnostics
) -> Parsed | None:
    """Return the checked program over the map with the discovered region, in the rule's group too.

    The result is a `Parsed` stage: the region is a new name, so check_names runs again. None after
    reporting why the region cannot join the map.
    """
    world = checked.unit.world
    assert world is not None, "only a spec with a map can discover regions"
    grown = _grow_map(world, spec, discovery, diagnostics)
    if grown is None:
        return None
    groups = dict(spec.groups)
    if rule.group is not None:
        groups[rule.group] = (*groups[rule.group], discovery.region.name)
    return Parsed(Unit(checked.unit.source, grown), grow_groups(checked.syntax, groups))


def _grow_map(
    world: maps.Map, spec: gr1.Spec, discovery: Discovery, diagnostics: Diagnostics
) -> maps.Map | None:
    """Return the map with the discovered region, or None after reporting why it cannot join."""
    source, region = _described(discovery)
    taken: dict[str, str] = {v.name: v.kind for v in spec.variables if v.kind not in ("region", "region_bit")}
    taken.update({name: "group" for name, _ in spec.groups})
    if region.name in taken:
        diagnostics.error(
            DUPLICATE_NAME,
            f"the new region '{region.name}' has the name of the {taken[region.name]} '{region.name}'",
            source,
            region.span,
            "each name is one sensor, action, custom proposition, group or region",
        )
    grown = map_reader.add_checked_region(world, region, source, diagnostics)
    if grown is None or diagnostics.has_errors:
        return None
    if not grown.neighbours(region.name):
        diagnostics.error(
            ISOLATED_REGION,
            f"the new region '{region.name}' shares no edge with a known region",
            source,
            region.span,
            "the robot could never reach it; a discovered region must border the known map "
            "(a corner touch is not adjacency)",
        )
        return None
    return grown


def _described(discovery: Discovery) -> tuple[Source, maps.Region]:
    """Return where the region is described: the discovery's source, else a short text of its own."""
    region = discovery.region
    if discovery.source is not None:
        return discovery.source, region
    points = ", ".join(f"[{x:.10g}, {y:.10g}]" for x, y in region.points)
    prefix = "- name: "
    text = f"{prefix}{region.name}\n  points: [{points}]\n"
    start = len(prefix)
    span = Span(start, start + max(1, len(region.name)))
    return Source(f"<region discovered by {discovery.sensor}>", text), replace(region, span=span)


def grow_groups(spec: s.Spec, groups: Mapping[str, tuple[str, ...]]) -> s.Spec:
    """Return the spec with each `Group G is ...` listing `groups[G]` (a grown group's text too)."""

    def grow(sentence: s.Sentence) -> s.Sentence:
        body = sentence.body
        if not isinstance(body, s.GroupDef) or body.name.name not in groups:
            return sentence
        written = {member.name: member for member in body.members}
        members = tuple(written.get(name, s.Name(name, body.span)) for name in groups[body.name.name])
        if members == body.members:
            return sentence
        text = f"Group {body.name.name} is {', '.join(m.name for m in members)}"
        return replace(sentence, text=text, body=replace(body, members=members))

    return replace(spec, sentences=tuple(grow(sentence) for sentence in spec.sentences))


# ---------------------------------------------------------------- the restart (Algorithm 2 lines 1-4, 6-7)


def restart(
    spec: gr1.Spec, old: gr1.Spec, sensor: str, snapshot: Snapshot, exploration: s.Exploration
) -> gr1.Spec:
    """Return the encoded spec starting in the snapshot, with its goals in Algorithm 3's order."""
    order = reorder_goals(goal_keys(old), goal_keys(spec), snapshot.goal, exploration, snapshot.unmet)
    env_init, sys_init = snapshot_init(spec, sensor, snapshot)
    return replace(
        spec,
        env_init=env_init,
        sys_init=sys_init,
        sys_liveness=tuple(spec.sys_liveness[j] for j in order),
    )


def snapshot_init(
    spec: gr1.Spec, sensor: str, snapshot: Snapshot
) -> tuple[tuple[gr1.Conjunct, ...], tuple[gr1.Conjunct, ...]]:
    """Return (env init, sys init): every recorded value of the snapshot, trigger reset (Algorithm 2 line 1).

    The region encoding's own init stays; a memory the snapshot cannot know (one the new region
    brought) keeps the initial rule of its memory sentence.
    """
    assert spec.regions is not None, "the spec is encoded"
    reset = {sensor: False, RESYNTHESIZE: False}
    values = {**snapshot.sensors, **snapshot.outputs, **reset}
    env: list[gr1.Conjunct] = []
    sys: list[gr1.Conjunct] = [c for c in spec.sys_init if c.provenance.origin == "encoding"]
    cube = region_cubes(spec.regions)[snapshot.region]
    sys.append(gr1.Conjunct(cube, gr1.Provenance("resynthesis", note=f"the robot is in {snapshot.region}")))
    for variable in spec.variables:
        if variable.kind in ("region", "region_bit"):
            continue
        target = env if variable.is_input else sys
        if variable.name in values:
            value = values[variable.name]
            why = "reset" if variable.name in reset else "snapshot"
            literal = gr1.Var(variable.name) if value else gr1.Not(gr1.Var(variable.name))
            target.append(
                gr1.Conjunct(
                    literal, gr1.Provenance("resynthesis", note=f"{_value(variable.name, value)} ({why})")
                )
            )
        else:
            target.extend(_memory_init(spec, variable))
    return tuple(env), tuple(sys)


def _value(name: str, value: bool) -> str:
    return f"{name} = {'true' if value else 'false'}"


def _memory_init(spec: gr1.Spec, variable: gr1.Variable) -> list[gr1.Conjunct]:
    """Return the initial rule `m <-> ...` of a memory that did not exist before the re-synthesis."""
    assert variable.kind in ("memory", "env_memory"), f"the snapshot records every {variable.kind}"
    part = spec.env_init if variable.is_input else spec.sys_init
    return [
        c
        for c in part
        if c.provenance.origin == "memory"
        and isinstance(c.formula, gr1.Iff)
        and c.formula.left == gr1.Var(variable.name)
    ]


# ---------------------------------------------------------------- Algorithm 3


def goal_keys(spec: gr1.Spec) -> tuple[GoalKey, ...]:
    """Return the key of each system goal, in the spec's goal order."""
    seen: dict[tuple[gr1.Origin, int | None, str], int] = {}
    keys = []
    for conjunct in spec.sys_liveness:
        provenance = conjunct.provenance
        base = (provenance.origin, provenance.sentence, provenance.note)
        seen[base] = seen.get(base, -1) + 1
        keys.append(GoalKey(*base, seen[base]))
    return tuple(keys)


def reorder_goals(
    old: Sequence[Hashable],
    new: Sequence[Hashable],
    current: int,
    exploration: s.Exploration,
    unmet: Collection[int] = (),
) -> tuple[int, ...]:
    """Return the indices of `new` in Algorithm 3's order: the goals old had at numbers >= `current`
    or in `unmet` (incomplete) and the others, below `current` (complete), each class in old's order,
    and the goals old did not have (new) in new's order: depth-first new, incomplete, complete;
    breadth-first incomplete, new, complete.

    `unmet` (old indices) are the goals the robot has never met, only passed because their condition
    was false (`vacuously_met`): numbered below `current` they were passed, not completed."""
    rank = {key: i for i, key in enumerate(old)}
    if len(rank) != len(old):
        raise ValueError("the old goals' keys are not distinct")
    if len(set(new)) != len(new):
        raise ValueError("the new goals' keys are not distinct")
    if not 0 <= current < max(1, len(old)):
        raise ValueError(f"goal {current} is not one of the {len(old)} old goals")
    if outside := sorted(j for j in unmet if not 0 <= j < len(old)):
        raise ValueError(f"the unmet goals {outside} are not among the {len(old)} old goals")
    fresh = [j for j, key in enumerate(new) if key not in rank]
    kept = sorted((j for j, key in enumerate(new) if key in rank), key=lambda j: rank[new[j]])
    done = {i for i in range(current) if i not in unmet}
    incomplete = [j for j in kept if rank[new[j]] not in done]
    complete = [j for j in kept if rank[new[j]] in done]
    match exploration:
        case "depth-first":
            return (*fresh, *incomplete, *complete)
        case "breadth-first":
            return (*incomplete, *fresh, *complete)
        case _:
            assert_never(exploration)


def vacuously_met(goal: gr1.Formula, values: Mapping[str, bool]) -> bool:
    """Tell whether a goal holds in a state only because its condition is false: an implication
    `C -> R` where neither C nor R holds (the rule of the run summary's "vacuously", runtime/progress.py).
    A goal that is not an implication, or whose requirement R holds, is met."""
    if not isinstance(goal, gr1.Implies):
        return False
    return not gr1.evaluate(goal.left, values, values) and not gr1.evaluate(goal.right, values, values)
