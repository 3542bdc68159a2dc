"""A controller's files: an automaton and its spec in, files beside a path stem out.

`write_controller` is the one place that writes them: Hindsight's JSON (`NAME.json`), and unless only
that is asked, slugs' JSON (`NAME.slugs.json`, when asked), `.aut`, `.dot`, the region-level picture
(`NAME-regions.dot`, with `.svg`/`.png` when Graphviz is installed) and the automaton drawn as
`.svg`/`.png` when it has at most `RENDER_LIMIT` transitions.
"""

from __future__ import annotations

from pathlib import Path

from hindsight.backends.automaton import Automaton
from hindsight.compiler import gr1
from hindsight.compiler.files import write_text

# Graphviz's layout time grows steeply with edges and with the automaton's shape: 364 edges took 2.6 s
# on a thesis spec, but search_and_rescue's 424 took 2-3 minutes and 872 edges take longer still.
# Above this many transitions only the .dot file is written (and the caller says how to draw it).
RENDER_LIMIT = 150


def transition_count(automaton: Automaton) -> int:
    """Return the automaton's number of transitions."""
    return sum(len(state.successors) for state in automaton.states)


def drawable(automaton: Automaton) -> bool:
    """Tell whether the automaton is small enough to lay out (at most `RENDER_LIMIT` transitions)."""
    return transition_count(automaton) <= RENDER_LIMIT


def write_controller(
    automaton: Automaton, spec: gr1.Spec, stem: Path, *, json_only: bool = False, slugs_json: bool = False
) -> str | None:
    """Write the controller's files beside `stem`; return why the automaton was not drawn, if so."""
    from hindsight.backends.automaton_json import emit_automaton_json

    write_text(stem.with_name(f"{stem.name}.json"), emit_automaton_json(automaton, spec))
    if json_only:
        return None
    from hindsight.backends.automaton_aut import emit_aut
    from hindsight.backends.automaton_dot import emit_automaton_dot, emit_region_dot, render_dot
    from hindsight.backends.automaton_json import emit_slugs_json

    if slugs_json:
        write_text(stem.with_name(f"{stem.name}.slugs.json"), emit_slugs_json(automaton))
    write_text(stem.with_name(f"{stem.name}.aut"), emit_aut(automaton))
    dot = emit_automaton_dot(automaton, spec)
    write_text(stem.with_name(f"{stem.name}.dot"), dot)
    regions = emit_region_dot(automaton, spec)
    if regions is not None:
        summary = stem.with_name(f"{stem.name}-regions")
        write_text(summary.with_name(f"{summary.name}.dot"), regions)
        render_dot(regions, summary)
    if drawable(automaton):
        render_dot(dot, stem)
        return None
    return (
        f"{len(automaton.states)} states, {transition_count(automaton)} transitions: too many to draw; "
        f"`dot -Tsvg {stem.name}.dot` draws it (slowly)"
    )
