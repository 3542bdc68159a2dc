"""Draw a strategy automaton with Graphviz: DOT text, and SVG and PNG when the `dot` program exists.

In: an `Automaton` (and optionally its `gr1.Spec`, whose region encoding turns region bits back into
a region name). Out: DOT source where each state shows its number, region, true actions and goal, and
each edge shows the inputs true in the state it enters; `render_dot` writes the images.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import graphviz

from backends.automaton import Automaton, State
from backends.automaton_json import decode_region
from compiler import gr1


def emit_automaton_dot(automaton: Automaton, spec: gr1.Spec | None = None) -> str:
    """Return DOT source for the automaton; initial states are drawn with a double border."""
    regions = spec.regions if spec is not None else None
    hidden = set(regions.bits) if regions is not None else set()
    graph = graphviz.Digraph(name=spec.name or "strategy" if spec is not None else "strategy")
    graph.attr(rankdir="LR")
    graph.attr("node", shape="box", style="rounded", fontname="Helvetica", fontsize="11")
    graph.attr("edge", fontname="Helvetica", fontsize="9")
    initial = set(automaton.initial)
    for state in automaton.states:
        values = automaton.valuation(state)
        lines = [f"{state.id}"]
        if regions is not None:
            lines.append(f"region: {decode_region(regions, values) or '?'}")
        actions = [name for name in automaton.outputs if values[name] and name not in hidden]
        lines.append("actions: " + (", ".join(actions) if actions else "-"))
        lines.append(f"goal {state.goal}")
        extra = {"peripheries": "2"} if state.id in initial else {}
        graph.node(str(state.id), "\\n".join(lines), **extra)
    for state in automaton.states:
        for target in state.successors:
            graph.edge(str(state.id), str(target), label=_true_inputs(automaton, automaton.states[target]))
    return graph.source


def _true_inputs(automaton: Automaton, state: State) -> str:
    names = [name for name, value in zip(automaton.inputs, state.values, strict=False) if value]
    return ", ".join(names) if names else "-"


def can_render() -> bool:
    """Return whether Graphviz's `dot` program is installed."""
    return shutil.which("dot") is not None


def render_dot(source: str, stem: Path, formats: tuple[str, ...] = ("svg", "png")) -> list[Path]:
    """Render DOT source to `stem.svg`, `stem.png`; return the files written (none without `dot`)."""
    if not can_render():
        return []
    written = []
    for image_format in formats:
        data = graphviz.Source(source).pipe(format=image_format)
        path = stem.with_suffix(f".{image_format}")
        path.write_bytes(data)
        written.append(path)
    return written
