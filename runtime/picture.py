"""A picture of a run: the map, the hidden regions, the trajectory coloured by time and the events.

In: the map the run started with, the hidden regions of the scenario and the `Trace`. Out: a PNG.
Regions are filled and labelled, obstacles hatched, hidden regions dashed until the trace reveals
them; markers show state changes, sensors turning on, discoveries, re-syntheses and broken
assumptions. A matplotlib
`Figure` without pyplot, so it draws with the Agg canvas and needs no display.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from pathlib import Path

import shapely
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.patches import Polygon as Patch2D

from compiler import maps
from runtime.run import Event, Trace
from runtime.scenario import HiddenRegion

REGION_COLOURS = ("#dbe9f6", "#e3f1dc", "#fbe8d3", "#efe0f3", "#f7f3cf", "#d9f0ee", "#f6dede", "#e6e6e6")
MARKERS = {  # event kind -> (marker, colour, size, label)
    "state": ("o", "#333333", 18, "state change"),
    "resynthesis": ("D", "#9467bd", 110, "re-synthesis"),
    "discovery": ("*", "#d62728", 150, "discovery"),
    "resynthesis-requested": ("D", "#9467bd", 70, "re-synthesis requested (no hook)"),
    "resynthesis-failed": ("X", "#9467bd", 90, "re-synthesis failed"),
    "violation": ("x", "#d62728", 60, "assumption broken"),
    "stuck": ("X", "#d62728", 110, "stuck"),
}


def draw_run(world: maps.Map, hidden: Sequence[HiddenRegion], trace: Trace, path: str | Path) -> None:
    """Draw the run into a PNG file."""
    figure = Figure(figsize=(8, 7), dpi=110)
    axes = figure.add_subplot()
    revealed = {str(e.detail["region"]): e.t for e in trace.events if e.kind == "resynthesis"}
    for index, region in enumerate(world.regions):
        _region(axes, region, REGION_COLOURS[index % len(REGION_COLOURS)], dashed=False)
    for index, entry in enumerate(hidden, start=len(world.regions)):
        known = entry.region.name in revealed
        colour = REGION_COLOURS[index % len(REGION_COLOURS)] if known else "none"
        note = f"revealed at {revealed[entry.region.name]:g} s" if known else f"hidden ({entry.sensor})"
        _region(axes, entry.region, colour, dashed=not known, note=note)
    for obstacle in world.obstacles:
        axes.add_patch(
            Patch2D(obstacle.points, closed=True, facecolor="#777777", hatch="//", edgecolor="#444444")
        )
    handles = _trajectory(axes, figure, trace)
    handles += _events(axes, trace.events)
    if world.obstacles:
        handles.append(Patch(facecolor="#777777", hatch="//", edgecolor="#444444", label="obstacle"))
    if hidden:
        handles.append(Patch(facecolor="none", edgecolor="#555555", linestyle="--", label="hidden region"))
    axes.legend(
        handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.09), ncol=4, fontsize=8, frameon=False
    )
    axes.set_aspect("equal")
    axes.autoscale_view()
    axes.margins(0.04)
    axes.set_xlabel("x (m)")
    axes.set_ylabel("y (m)")
    name = Path(world.source.path).name
    title = f"{name}: {trace.ticks * trace.dt:g} simulated s, ended by {trace.end}"
    axes.set_title(title, fontsize=10)
    figure.tight_layout()
    figure.savefig(path)


def _region(axes: Axes, region: maps.Region, colour: str, *, dashed: bool, note: str = "") -> None:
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
    # the name near the top of the region, where the trajectory (through the faces' middles) rarely is
    polygon = region.polygon
    top = polygon.bounds[3] - min(0.35, (polygon.bounds[3] - polygon.bounds[1]) / 4)
    inside = polygon.intersection(shapely.LineString([(polygon.bounds[0], top), (polygon.bounds[2], top)]))
    centre = inside.centroid if not inside.is_empty else polygon.representative_point()
    axes.text(
        centre.x,
        centre.y,
        region.name + (f"\n{note}" if note else ""),
        ha="center",
        va="center",
        fontsize=9,
        color="#555555" if dashed else "#222222",
        bbox={"facecolor": "white", "alpha": 0.55, "edgecolor": "none", "boxstyle": "round,pad=0.2"},
        zorder=2,
    )


def _trajectory(axes: Axes, figure: Figure, trace: Trace) -> list[Line2D]:
    """Draw the path as segments coloured by time, with a colour bar; mark its start and end."""
    points = [(x, y) for _, x, y in trace.poses]
    if len(points) < 2:
        return []
    segments = list(itertools.pairwise(points))
    lines = LineCollection(segments, cmap="viridis", linewidths=2.2, zorder=3)
    lines.set_array([t for t, _, _ in trace.poses[:-1]])
    axes.add_collection(lines)
    bar = figure.colorbar(lines, ax=axes, fraction=0.04, pad=0.02)
    bar.set_label("time (s)")
    axes.plot(*points[0], marker="^", color="#2ca02c", markersize=10, zorder=5, linestyle="none")
    axes.plot(*points[-1], marker="s", color="#d62728", markersize=8, zorder=5, linestyle="none")
    return [
        Line2D([], [], color="#3b528b", linewidth=2.2, label="trajectory (colour: time)"),
        Line2D([], [], marker="^", color="#2ca02c", markersize=10, linestyle="none", label="start"),
        Line2D([], [], marker="s", color="#d62728", markersize=8, linestyle="none", label="end"),
    ]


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
    handles.extend(_sensor_onsets(axes, events))
    return handles


def _sensor_onsets(axes: Axes, events: Sequence[Event]) -> list[Line2D]:
    """Mark where each sensor turned true (not by a discovery), labelled with its name and time, as the
    thesis's Fig. 5.2 marks the events that set a memory."""
    onsets = [
        event
        for event in events
        if event.kind == "sensor"
        and event.detail.get("value") is True
        and event.detail.get("cause") != "discovery"
    ]
    if not onsets:
        return []
    axes.scatter([e.x for e in onsets], [e.y for e in onsets], marker="v", s=70, c="#ff7f0e", zorder=5)
    for event in onsets:
        axes.annotate(
            f"{event.detail['sensor']} ({event.t:g} s)",
            (event.x, event.y),
            xytext=(6, -12),
            textcoords="offset points",
            fontsize=7,
            color="#a04e00",
            zorder=7,
        )
    return [Line2D([], [], marker="v", color="#ff7f0e", linestyle="none", markersize=8, label="sensor on")]
