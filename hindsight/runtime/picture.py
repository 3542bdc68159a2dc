"""A picture of a run, as the thesis's Fig. 5.2 draws one: the map, the path, the memories, a timeline.

In: the map the run started with, the hidden regions of the scenario, the `Trace` and, optionally, the
spec's variables (which outputs are memories and actions) and the sensors' initial values. Out: a
`Picture` (what is drawn: every label and its box, the memory spans and events, the timeline rows;
`picture_to_json` writes it, deterministic, as a golden can pin it) and a PNG of it. Regions are
filled and named, obstacles hatched, hidden regions dashed until the trace reveals them; the path is
coloured by time; each memory proposition is a line of its own style beside the path while it is true
(with a legend), and each point where memories are set or reset is labelled with their names and the
time. An action a goal's condition names (`If you are activating guide then visit any Safe`) is a solid
line on the other side of the path while it is on: where the robot went while doing it.
Labels are placed by `runtime.layout` so that no two overlap. Under the map, a strip shows the
sensors, actions and memories over time. A matplotlib `Figure` without pyplot, drawn with the Agg
canvas; the figure's geometry is computed here, so label boxes are known in metres before drawing.
"""

from __future__ import annotations

import itertools
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Literal

from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.patches import Polygon as Patch2D

from hindsight.compiler import gr1, maps
from hindsight.runtime import layout
from hindsight.runtime.json_lines import json_items, round3
from hindsight.runtime.run import Event, Trace
from hindsight.runtime.scenario import HiddenRegion
from hindsight.runtime.timeline import Change, Timeline, timeline_of

Vector = tuple[float, float]
LabelKind = Literal["region", "event"]

FONT = "DejaVu Sans"  # shipped with matplotlib: the same text sizes on every machine
DPI = 110
MAP_WIDTH, MAP_HEIGHT = 7.0, 6.0  # inches, the most the map may take
LEFT, RIGHT, TOP, BELOW_MAP = 1.3, 0.7, 0.45, 0.5  # inches round the map
ROW, TIMELINE_AXIS, LEGEND_ROW, LEGEND_COLUMNS = 0.15, 0.42, 0.2, 4  # inches, and entries a row
REGION_FONT, SMALL_REGION_FONT, EVENT_FONT = 9.0, 7.0, 7.0  # points
PAD = 2.0  # points of padding round a label's text (its white box)
GAPS = (4.0, 12.0, 24.0, 38.0, 56.0, 78.0)  # points from an anchor to its label's box, tried in turn
RAIL = 2.6  # points between the path and each memory's line beside it
ACTION_RAIL = 3.4  # points between the path and each drawn action's line, on its other side
ACTION_COLOURS = ("#2ca02c", "#006d2c", "#74c476", "#31a354")
WRAP = 34  # characters: an event label's lines are wrapped at this length

REGION_COLOURS = ("#dbe9f6", "#e3f1dc", "#fbe8d3", "#efe0f3", "#f7f3cf", "#d9f0ee", "#f6dede", "#e6e6e6")
MEMORY_STYLES = (  # colour, dashes (points on, off): one per memory, in the spec's order
    ("#d62728", (1.0, 1.6)),
    ("#1f77b4", (4.0, 2.0)),
    ("#ff7f0e", (6.0, 2.0, 1.0, 2.0)),
    ("#8c564b", (2.0, 2.0)),
    ("#e377c2", (8.0, 3.0)),
    ("#17becf", (3.0, 1.5, 1.0, 1.5, 1.0, 1.5)),
    ("#7f7f7f", (1.0, 3.0)),
    ("#bcbd22", (5.0, 1.5, 1.5, 1.5)),
)
GROUP_COLOURS = {"sensor": "#ff7f0e", "action": "#2ca02c"}
MARKERS = {  # event kind -> (marker, colour, size, label)
    "state": ("o", "#333333", 14, "state change"),
    "resynthesis": ("D", "#9467bd", 110, "re-synthesis"),
    "discovery": ("*", "#d62728", 150, "discovery"),
    "resynthesis-requested": ("D", "#9467bd", 70, "re-synthesis requested (no hook)"),
    "resynthesis-failed": ("X", "#9467bd", 90, "re-synthesis failed"),
    "violation": ("x", "#d62728", 60, "assumption broken"),
    "stuck": ("X", "#d62728", 110, "stuck"),
}


# ---------------------------------------------------------------- what is drawn


@dataclass(frozen=True, slots=True)
class PlacedLabel:
    """A label's text, what it names, the point it belongs to and its box (metres)."""

    text: str
    kind: LabelKind
    anchor: Vector
    box: layout.Box
    size: float  # font size, points


@dataclass(frozen=True, slots=True)
class MemorySpan:
    """A memory proposition (or an action drawn along the path) true from t0 to t1: its line beside the
    path (metres) and its style."""

    memory: str
    style: int
    t0: float
    t1: float
    points: tuple[Vector, ...]
    group: Literal["memory", "action"] = "memory"


@dataclass(frozen=True, slots=True)
class Geometry:
    """The figure's layout: its size (inches), the map's and the timeline's axes (figure fractions:
    left, bottom, width, height), the map's limits (x0, x1, y0, y1) and points per metre."""

    size: tuple[float, float]
    map_axes: tuple[float, float, float, float]
    timeline_axes: tuple[float, float, float, float]
    limits: tuple[float, float, float, float]
    scale: float


@dataclass(frozen=True, slots=True)
class Picture:
    """Everything the picture of a run shows, before any pixel is drawn."""

    title: str
    geometry: Geometry
    labels: tuple[PlacedLabel, ...]
    spans: tuple[MemorySpan, ...]
    changes: tuple[Change, ...]  # the labelled changes: memories set and reset, the sensors with them
    timeline: Timeline
    world: maps.Map = field(compare=False)
    hidden: tuple[HiddenRegion, ...] = field(compare=False)
    trace: Trace = field(compare=False)


def draw_run(
    world: maps.Map,
    hidden: Sequence[HiddenRegion],
    trace: Trace,
    path: str | Path,
    *,
    variables: Sequence[gr1.Variable] = (),
    sensors: Sequence[tuple[str, bool]] | None = None,
    along: Sequence[str] = (),
) -> Picture:
    """Lay the run out, draw it into a PNG file and return what was drawn."""
    picture = picture_of(world, hidden, trace, variables=variables, sensors=sensors, along=along)
    render(picture).savefig(path)
    return picture


def picture_of(
    world: maps.Map,
    hidden: Sequence[HiddenRegion],
    trace: Trace,
    *,
    variables: Sequence[gr1.Variable] = (),
    sensors: Sequence[tuple[str, bool]] | None = None,
    along: Sequence[str] = (),
) -> Picture:
    """Return what the picture of a run shows: the labels placed, the memory spans, the timeline.

    `along` names the actions drawn along the path while they are on (those a goal's condition names,
    `actions_along`)."""
    timeline = timeline_of(trace, variables, dict(sensors) if sensors is not None else None)
    rows = len(timeline.rows) + 1  # and the time colour strip
    actions = tuple(row.name for row in timeline.rows if row.group == "action" and row.name in along)
    entries = _legend_entries(world, hidden, trace, timeline, actions)
    geometry = _geometry(world, hidden, rows, entries)
    styles = {name: k % len(MEMORY_STYLES) for k, name in enumerate(timeline.memories)}
    spans = tuple(_spans(trace, timeline, styles, geometry.scale))
    spans += tuple(_action_spans(trace, timeline, actions, geometry.scale))
    changes = _labelled_changes(timeline)
    labels = _labels(world, hidden, trace, changes, geometry)
    title = f"{Path(world.source.path).name}: {trace.ticks * trace.dt:g} simulated s, ended by {trace.end}"
    return Picture(title, geometry, labels, spans, changes, timeline, world, tuple(hidden), trace)


# ---------------------------------------------------------------- geometry


def _geometry(world: maps.Map, hidden: Sequence[HiddenRegion], rows: int, entries: int) -> Geometry:
    """Fit the map into MAP_WIDTH x MAP_HEIGHT inches at equal scale; the timeline and legend below."""
    polygons = [r.polygon for r in world.regions] + [h.region.polygon for h in hidden]
    polygons += [o.polygon for o in world.obstacles]
    x0 = min(p.bounds[0] for p in polygons)
    y0 = min(p.bounds[1] for p in polygons)
    x1 = max(p.bounds[2] for p in polygons)
    y1 = max(p.bounds[3] for p in polygons)
    margin = 0.04 * max(x1 - x0, y1 - y0)
    x0, y0, x1, y1 = x0 - margin, y0 - margin, x1 + margin, y1 + margin
    inches = min(MAP_WIDTH / (x1 - x0), MAP_HEIGHT / (y1 - y0))  # inches per metre
    width, height = (x1 - x0) * inches, (y1 - y0) * inches
    strip = ROW * rows
    legend = LEGEND_ROW * math.ceil(entries / LEGEND_COLUMNS) + 0.1
    figure_w = LEFT + max(width, 5.0) + RIGHT
    figure_h = TOP + height + BELOW_MAP + strip + TIMELINE_AXIS + legend
    left = LEFT + (max(width, 5.0) - width) / 2
    map_axes = (left / figure_w, 1 - (TOP + height) / figure_h, width / figure_w, height / figure_h)
    strip_bottom = legend + TIMELINE_AXIS
    timeline_axes = (LEFT / figure_w, strip_bottom / figure_h, max(width, 5.0) / figure_w, strip / figure_h)
    return Geometry(
        (round(figure_w, 4), round(figure_h, 4)),
        map_axes,
        timeline_axes,
        (x0, x1, y0, y1),
        inches * 72.0,
    )


# ---------------------------------------------------------------- memory spans


def _spans(trace: Trace, timeline: Timeline, styles: Mapping[str, int], scale: float) -> list[MemorySpan]:
    """Return each memory's true intervals as lines beside the path, memory k at (k + 1) RAIL points."""
    path = _timed_path(trace)
    spans = []
    for name in timeline.memories:
        offset = (styles[name] + 1) * RAIL / scale
        for t0, t1 in timeline.row(name).intervals:
            piece = [point for point in path if t0 - 1e-9 <= point[0] <= t1 + 1e-9]
            points = _beside([(x, y) for _, x, y in piece], offset)
            if len(points) >= 2:
                spans.append(MemorySpan(name, styles[name], t0, t1, points))
    return spans


def _action_spans(trace: Trace, timeline: Timeline, actions: Sequence[str], scale: float) -> list[MemorySpan]:
    """Return each drawn action's true intervals as lines on the path's right, action k at (k + 1)
    ACTION_RAIL points."""
    path = _timed_path(trace)
    spans = []
    for k, name in enumerate(actions):
        offset = -(k + 1) * ACTION_RAIL / scale
        for t0, t1 in timeline.row(name).intervals:
            piece = [point for point in path if t0 - 1e-9 <= point[0] <= t1 + 1e-9]
            points = _beside([(x, y) for _, x, y in piece], offset)
            if len(points) >= 2:
                spans.append(MemorySpan(name, k % len(ACTION_COLOURS), t0, t1, points, "action"))
    return spans


def actions_along(spec: gr1.Spec) -> tuple[str, ...]:
    """Return the actions a goal's condition names (`C` of a goal `C -> R`), in the spec's order: where
    the robot goes while they are on is what those goals ask."""
    named: set[str] = set()
    for goal in spec.sys_liveness:
        if isinstance(goal.formula, gr1.Implies):
            named |= {name for name, _ in gr1.atoms(goal.formula.left)}
    return tuple(v.name for v in spec.variables if v.kind == "action" and v.name in named)


def _timed_path(trace: Trace) -> list[tuple[float, float, float]]:
    """Return the path as (t, x, y): the sampled poses and every event's position, in time order."""
    points = {(t, x, y) for t, x, y in trace.poses}
    points |= {(e.t, e.x, e.y) for e in trace.events}
    return sorted(points)


def _beside(points: Sequence[Vector], offset: float) -> tuple[Vector, ...]:
    """Return the polyline moved `offset` metres to its left (standing points dropped)."""
    kept = [p for k, p in enumerate(points) if k == 0 or math.dist(p, points[k - 1]) > 1e-6]
    if len(kept) < 2:
        return tuple(kept)
    normals = []
    for a, b in itertools.pairwise(kept):
        length = math.dist(a, b)
        normals.append((-(b[1] - a[1]) / length, (b[0] - a[0]) / length))
    moved = []
    for k, point in enumerate(kept):
        around = [normals[j] for j in (k - 1, k) if 0 <= j < len(normals)]
        nx, ny = sum(n[0] for n in around), sum(n[1] for n in around)
        norm = math.hypot(nx, ny)
        if norm < 1e-9:  # a turn back on itself: keep the previous side
            nx, ny, norm = around[0][0], around[0][1], 1.0
        moved.append((point[0] + nx / norm * offset, point[1] + ny / norm * offset))
    return tuple(moved)


# ---------------------------------------------------------------- labels


def _labelled_changes(timeline: Timeline) -> tuple[Change, ...]:
    """Return the changes that get a label: every memory set or reset, each sensor coming on (not a
    discovery's), and each sensor going off while a memory it set stays true (Fig. 5.2's B and D)."""
    memories = set(timeline.memories)
    true: set[str] = set()
    chosen = []
    for change in timeline.changes:
        if change.group == "memory":
            chosen.append(change)
            (true.add if change.value else true.discard)(change.name)
        elif (
            change.group == "sensor"
            and change.cause not in ("discovery", "resynthesis")
            and (change.value or true & memories)
        ):
            chosen.append(change)
    return tuple(chosen)


def _event_texts(changes: Sequence[Change]) -> list[tuple[Vector, str]]:
    """Return one text per time with changes: 'T s: sensor on, memory set, ...' (wrapped)."""
    texts = []
    for t, group in itertools.groupby(changes, key=lambda c: c.t):
        items = list(group)
        words = {("sensor", True): "on", ("sensor", False): "off", ("memory", True): "set"}
        parts = [f"{c.name} {words.get((c.group, c.value), 'reset')}" for c in items]
        lines = [f"{t:g} s:"]
        for part in parts:
            joined = f"{lines[-1]} {part}" if lines[-1].endswith(":") else f"{lines[-1]}, {part}"
            if len(joined) > WRAP and not lines[-1].endswith(":"):
                lines[-1] += ","
                lines.append(part)
            else:
                lines[-1] = joined
        texts.append(((items[0].x, items[0].y), "\n".join(lines)))
    return texts


def _labels(
    world: maps.Map,
    hidden: Sequence[HiddenRegion],
    trace: Trace,
    changes: Sequence[Change],
    geometry: Geometry,
) -> tuple[PlacedLabel, ...]:
    """Place the region names (inside their regions) and the event labels (near their points)."""
    metre = 1.0 / geometry.scale  # metres per point
    revealed = {str(e.detail["region"]): e.t for e in trace.events if e.kind == "resynthesis"}
    wanted: list[tuple[str, LabelKind, float, layout.Label]] = []
    regions = [(r, "") for r in world.regions] + [
        (
            h.region,
            f"revealed at {revealed[h.region.name]:g} s"
            if h.region.name in revealed
            else f"hidden ({h.sensor or 'by size'})",
        )
        for h in hidden
    ]
    for region, note in regions:
        text = region.name + (f"\n{note}" if note else "")
        polygon = region.polygon
        anchor = (polygon.representative_point().x, polygon.representative_point().y)
        for size in (REGION_FONT, SMALL_REGION_FONT):  # smaller where the name does not fit inside
            width, height = (v * metre for v in _text_box(text, size))
            inside = layout.within(polygon, width, height, max(height / 2, 0.1))
            if inside:
                break
        # inside the region if it fits, else round its representative point
        outside = layout.around(anchor, width, height, [0.0, *(gap * metre for gap in GAPS)])
        candidates = (*inside, anchor, *outside)
        wanted.append((text, "region", size, layout.Label(anchor, width, height, candidates, polygon)))
    for anchor, text in _event_texts(changes):
        width, height = (v * metre for v in _text_box(text, EVENT_FONT))
        gaps = [gap * metre for gap in GAPS]
        candidates = layout.around(anchor, width, height, gaps)
        wanted.append((text, "event", EVENT_FONT, layout.Label(anchor, width, height, candidates)))
    x0, x1, y0, y1 = geometry.limits
    markers = [(c.x, c.y) for c in changes] + [
        (e.x, e.y) for e in trace.events if e.kind in MARKERS and e.kind != "state"
    ]
    boxes = layout.place([label for *_, label in wanted], layout.Box(x0, y0, x1, y1), markers)
    return tuple(
        PlacedLabel(text, kind, label.anchor, placed, size)
        for (text, kind, size, label), placed in zip(wanted, boxes, strict=True)
    )


@lru_cache(maxsize=4096)
def _text_box(text: str, size: float) -> tuple[float, float]:
    """Return the size in points of a label's box: its text as Agg draws it, and the padding."""
    figure = Figure(figsize=(4, 4), dpi=DPI)  # at the picture's resolution: hinting changes sizes
    artist = figure.text(0, 0, text, fontsize=size, family=FONT)
    extent = artist.get_window_extent()
    points = 72.0 / DPI
    return extent.width * points + 2 * PAD + 1.0, extent.height * points + 2 * PAD + 1.0


# ---------------------------------------------------------------- drawing


def render(picture: Picture) -> Figure:
    """Draw the picture into a matplotlib Figure (no pyplot)."""
    geometry = picture.geometry
    figure = Figure(figsize=geometry.size, dpi=DPI)
    axes = figure.add_axes(geometry.map_axes)
    _map(axes, picture)
    handles: list[Artist] = [*_trajectory(axes, picture.trace)]
    handles += _memory_lines(axes, picture)
    handles += _action_lines(axes, picture)
    handles += _events(axes, picture.trace.events)
    handles += _change_points(axes, picture)
    for label in picture.labels:
        _label(axes, label)
    x0, x1, y0, y1 = geometry.limits
    axes.set_xlim(x0, x1)
    axes.set_ylim(y0, y1)
    axes.set_aspect("equal", adjustable="box")
    axes.set_xlabel("x (m)", fontsize=8, labelpad=1)
    axes.set_ylabel("y (m)", fontsize=8, labelpad=1)
    axes.tick_params(labelsize=7)
    axes.set_title(picture.title, fontsize=10)
    if picture.world.obstacles:
        handles.append(Patch(facecolor="#777777", hatch="//", edgecolor="#444444", label="obstacle"))
    if picture.hidden:
        handles.append(Patch(facecolor="none", edgecolor="#555555", linestyle="--", label="hidden region"))
    _timeline(figure.add_axes(geometry.timeline_axes), picture)
    figure.legend(
        handles=handles, loc="lower center", ncol=LEGEND_COLUMNS, fontsize=7, frameon=False, borderaxespad=0.2
    )
    return figure


def _map(axes: Axes, picture: Picture) -> None:
    revealed = {str(e.detail["region"]) for e in picture.trace.events if e.kind == "resynthesis"}
    for index, region in enumerate(picture.world.regions):
        _region(axes, region, REGION_COLOURS[index % len(REGION_COLOURS)], dashed=False)
    for index, entry in enumerate(picture.hidden, start=len(picture.world.regions)):
        known = entry.region.name in revealed
        colour = REGION_COLOURS[index % len(REGION_COLOURS)] if known else "none"
        _region(axes, entry.region, colour, dashed=not known)
    for obstacle in picture.world.obstacles:
        axes.add_patch(
            Patch2D(obstacle.points, closed=True, facecolor="#777777", hatch="//", edgecolor="#444444")
        )


def _region(axes: Axes, region: maps.Region, colour: str, *, dashed: bool) -> None:
    axes.add_patch(
        Patch2D(
            region.points,
            closed=True,
            facecolor=colour,
            edgecolor="#555555",
            linewidth=1.5 if dashed else 1.0,
            linestyle="--" if dashed else "-",
            zorder=1,
        )
    )


def _label(axes: Axes, label: PlacedLabel) -> None:
    centre = label.box.centre
    axes.text(
        centre[0],
        centre[1],
        label.text,
        ha="center",
        va="center",
        fontsize=label.size,
        family=FONT,
        color="#222222",
        bbox={
            "facecolor": "white",
            "alpha": 0.8,
            "edgecolor": "#bbbbbb" if label.kind == "event" else "none",
            "boxstyle": f"square,pad={PAD / label.size:.3f}",
            "linewidth": 0.5,
        },
        zorder=8,
    )
    end = label.box.nearest(label.anchor)
    if label.kind == "event" and math.dist(end, label.anchor) > 1e-9:
        axes.plot(*zip(label.anchor, end, strict=True), color="#888888", linewidth=0.6, zorder=7)


def _trajectory(axes: Axes, trace: Trace) -> list[Line2D]:
    """Draw the path as segments coloured by time; mark its start and end."""
    points = [(x, y) for _, x, y in trace.poses]
    if len(points) < 2:
        return []
    lines = LineCollection(list(itertools.pairwise(points)), cmap="viridis", linewidths=2.0, zorder=3)
    lines.set_array([t for t, _, _ in trace.poses[:-1]])
    lines.set_clim(0, max(trace.ticks * trace.dt, 1e-9))
    axes.add_collection(lines)
    axes.plot(*points[0], marker="^", color="#2ca02c", markersize=10, zorder=5, linestyle="none")
    axes.plot(*points[-1], marker="s", color="#d62728", markersize=8, zorder=5, linestyle="none")
    return [
        Line2D([], [], color="#3b528b", linewidth=2.0, label="path (colour: time, as in the strip)"),
        Line2D([], [], marker="^", color="#2ca02c", markersize=10, linestyle="none", label="start"),
        Line2D([], [], marker="s", color="#d62728", markersize=8, linestyle="none", label="end"),
    ]


def _memory_lines(axes: Axes, picture: Picture) -> list[Line2D]:
    handles = []
    for name in picture.timeline.memories:
        style = next((s.style for s in picture.spans if s.memory == name and s.group == "memory"), None)
        if style is None:
            continue
        colour, dashes = MEMORY_STYLES[style]
        for span in (s for s in picture.spans if s.memory == name and s.group == "memory"):
            xs, ys = zip(*span.points, strict=True)
            axes.plot(xs, ys, color=colour, linewidth=1.1, dashes=dashes, zorder=2.5, solid_capstyle="butt")
        handles.append(Line2D([], [], color=colour, linewidth=1.1, dashes=dashes, label=f"{name} true"))
    return handles


def _action_lines(axes: Axes, picture: Picture) -> list[Line2D]:
    handles = []
    drawn = dict.fromkeys(s.memory for s in picture.spans if s.group == "action")
    for name in drawn:
        spans = [s for s in picture.spans if s.memory == name and s.group == "action"]
        colour = ACTION_COLOURS[spans[0].style]
        for span in spans:
            xs, ys = zip(*span.points, strict=True)
            axes.plot(xs, ys, color=colour, linewidth=2.2, zorder=2.6, solid_capstyle="butt")
        handles.append(Line2D([], [], color=colour, linewidth=2.2, label=f"doing {name}"))
    return handles


def _events(axes: Axes, events: Sequence[Event]) -> list[Line2D]:
    handles: list[Line2D] = []
    for kind, (marker, colour, size, label) in MARKERS.items():
        chosen = [event for event in events if event.kind == kind]
        if not chosen:
            continue
        axes.scatter(
            [e.x for e in chosen],
            [e.y for e in chosen],
            marker=marker,
            s=size,
            c=colour,
            zorder=4 if kind == "state" else 6,  # in table order: a discovery's star over its re-synthesis
            linewidths=1.5,
        )
        handles.append(
            Line2D([], [], marker=marker, color=colour, linestyle="none", markersize=size**0.5, label=label)
        )
    return handles


def _change_points(axes: Axes, picture: Picture) -> list[Line2D]:
    """Mark the labelled points: memories set (filled) or reset (open), sensors (orange triangles)."""
    handles = []
    memories = [c for c in picture.changes if c.group == "memory"]
    sensed = [c for c in picture.changes if c.group == "sensor"]
    if memories:
        axes.scatter(
            [c.x for c in memories],
            [c.y for c in memories],
            s=46,
            facecolors=["#222222" if c.value else "white" for c in memories],
            edgecolors="#222222",
            linewidths=1.2,
            zorder=7,
        )
        handles += [
            Line2D([], [], marker="o", color="#222222", linestyle="none", markersize=6, label="memory set"),
            Line2D(
                [],
                [],
                marker="o",
                markerfacecolor="white",
                color="#222222",
                linestyle="none",
                markersize=6,
                label="memory reset",
            ),
        ]
    if sensed:
        axes.scatter([c.x for c in sensed], [c.y for c in sensed], marker="v", s=50, c="#ff7f0e", zorder=6)
        handles.append(
            Line2D([], [], marker="v", color="#ff7f0e", linestyle="none", markersize=7, label="sensor change")
        )
    return handles


def _timeline(axes: Axes, picture: Picture) -> None:
    """Draw the strip: a row per sensor, action and memory, bars where it is true; time colours on top."""
    timeline = picture.timeline
    rows = list(reversed(timeline.rows))
    for y, row in enumerate(rows):
        if row.group == "memory":
            style = next((s.style for s in picture.spans if s.memory == row.name and s.group == "memory"), 0)
            colour = MEMORY_STYLES[style][0]
        else:
            colour = GROUP_COLOURS[row.group]
        axes.broken_barh([(t0, t1 - t0) for t0, t1 in row.intervals], (y - 0.35, 0.7), facecolors=colour)
    top = len(rows)
    axes.imshow(
        [[k / 255 for k in range(256)]],
        cmap="viridis",
        aspect="auto",
        extent=(0, max(timeline.duration, 1e-9), top - 0.35, top + 0.35),
    )
    for y in range(1, len(rows)):
        if rows[y].group != rows[y - 1].group:
            axes.axhline(y - 0.5, color="#999999", linewidth=0.6)
    axes.set_yticks(range(top + 1), [row.name for row in rows] + ["time"], fontsize=6)
    for group, caption in (("sensor", "sensors"), ("action", "actions"), ("memory", "memories")):
        ys = [y for y, row in enumerate(rows) if row.group == group]
        if ys:
            middle = (min(ys) + max(ys)) / 2
            axes.text(1.005, middle, caption, transform=axes.get_yaxis_transform(), fontsize=6, va="center")
    axes.set_xlim(0, max(timeline.duration, 1e-9))
    axes.set_ylim(-0.6, top + 0.6)
    axes.tick_params(axis="x", labelsize=7)
    axes.set_xlabel("time (s)", fontsize=8, labelpad=1)
    axes.grid(axis="x", color="#dddddd", linewidth=0.5)
    axes.set_axisbelow(True)


def _legend_entries(
    world: maps.Map, hidden: Sequence[HiddenRegion], trace: Trace, timeline: Timeline, actions: Sequence[str]
) -> int:
    """Return how many entries the legend will have (for the figure's height)."""
    kinds = {e.kind for e in trace.events}
    count = 3 + sum(kind in kinds for kind in MARKERS)
    count += sum(1 for name in actions if timeline.row(name).intervals)
    count += sum(1 for row in timeline.rows if row.group == "memory" and row.intervals)
    count += 3 if timeline.memories else 1
    return count + bool(world.obstacles) + bool(hidden)


# ---------------------------------------------------------------- the picture's data as JSON

PICTURE_VERSION = 1


def picture_to_json(picture: Picture) -> str:
    """Return what the picture shows as JSON: sorted keys, metres and seconds to 3 places, an item a line."""
    geometry = picture.geometry
    labels = [
        json.dumps(
            {
                "text": label.text,
                "kind": label.kind,
                "anchor": _point(label.anchor),
                "box": [
                    round3(label.box.x0),
                    round3(label.box.y0),
                    round3(label.box.x1),
                    round3(label.box.y1),
                ],
            },
            sort_keys=True,
        )
        for label in picture.labels
    ]
    spans = [
        json.dumps(
            {
                span.group: span.memory,
                "style": span.style,
                "t0": round3(span.t0),
                "t1": round3(span.t1),
                "from": _point(span.points[0]),
                "to": _point(span.points[-1]),
                "points": len(span.points),
            },
            sort_keys=True,
        )
        for span in picture.spans
    ]
    changes = [
        json.dumps(
            {
                "t": round3(c.t),
                "x": round3(c.x),
                "y": round3(c.y),
                "name": c.name,
                "group": c.group,
                "value": c.value,
            },
            sort_keys=True,
        )
        for c in picture.changes
    ]
    rows = [
        json.dumps(
            {
                "name": row.name,
                "group": row.group,
                "intervals": [[round3(a), round3(b)] for a, b in row.intervals],
            },
            sort_keys=True,
        )
        for row in picture.timeline.rows
    ]
    lines = [
        "{",
        '  "changes": [',
        *json_items(changes),
        "  ],",
        '  "format": "hindsight-picture",',
        f'  "limits": {json.dumps([round3(v) for v in geometry.limits])},',
        '  "labels": [',
        *json_items(labels),
        "  ],",
        f'  "size": {json.dumps(list(geometry.size))},',
        '  "spans": [',
        *json_items(spans),
        "  ],",
        '  "timeline": [',
        *json_items(rows),
        "  ],",
        f'  "title": {json.dumps(picture.title)},',
        f'  "version": {PICTURE_VERSION}',
        "}",
    ]
    return "\n".join(lines) + "\n"


def _point(point: Vector) -> list[float]:
    return [round3(point[0]), round3(point[1])]
