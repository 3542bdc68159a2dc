"""The automaton writers' exact output on a tiny game, their readers' round trips, and DOT rendering."""

from __future__ import annotations

from pathlib import Path

import pytest

from backends.automaton import Automaton
from backends.automaton_aut import emit_aut, read_aut
from backends.automaton_dot import can_render, emit_automaton_dot, render_dot
from backends.automaton_json import (
    AutomatonFormatError,
    emit_automaton_json,
    emit_slugs_json,
    read_automaton_json,
    read_slugs_json,
)
from backends.solver import Realizable, solve
from compiler import gr1
from compiler.gr1 import And, Conjunct, Iff, Next, Not, Provenance, RegionEncoding, Sentence, Var, Variable

SENTENCE = Provenance("sentence", sentence=0)
TINY = gr1.Spec(
    variables=(Variable("person", "sensor"), Variable("bit0", "region_bit"), Variable("radio", "action")),
    env_init=(Conjunct(Not(Var("person")), SENTENCE),),
    sys_init=(Conjunct(And((Not(Var("bit0")), Not(Var("radio")))), SENTENCE),),
    sys_safety=(Conjunct(Iff(Next(Var("radio")), Next(Var("person"))), SENTENCE),),
    sys_liveness=(
        Conjunct(Next(Var("bit0")), SENTENCE),
        Conjunct(Not(Next(Var("bit0"))), Provenance("topology")),
    ),
    regions=RegionEncoding(
        "binary", ("kitchen", "hall"), ("bit0",), ((False,), (True,)), (("hall",), ("kitchen",))
    ),
    sentences=(Sentence(0, 3, "Visit the hall."),),
    name="tiny",
)


def tiny_automaton() -> Automaton:
    result = solve(TINY)
    assert isinstance(result, Realizable) and result.automaton is not None
    return result.automaton


JSON = """\
{
  "format": "hindsight-automaton",
  "version": 1,
  "semantics": "robotics",
  "inputs": ["person"],
  "outputs": ["bit0", "radio"],
  "regions": {"kind": "binary", "bits": ["bit0"], "names": ["kitchen", "hall"], "codes": [[0], [1]]},
  "goals": [{"index": 0, "text": "Visit the hall.", "sentence": 0, "line": 3}, \
{"index": 1, "text": "!bit0'", "sentence": null, "line": null}],
  "initial": [0],
  "states": [
    {"id": 0, "goal": 0, "region": "kitchen", "values": [0, 0, 0], "successors": [1, 2]},
    {"id": 1, "goal": 1, "region": "hall", "values": [0, 1, 0], "successors": [0, 3]},
    {"id": 2, "goal": 1, "region": "hall", "values": [1, 1, 1], "successors": [0, 3]},
    {"id": 3, "goal": 0, "region": "kitchen", "values": [1, 0, 1], "successors": [1, 2]}
  ]
}
"""

SLUGS_JSON = """\
{
  "version": 0,
  "slugs": "0.0.1",
  "variables": ["person", "bit0", "radio"],
  "nodes": {
    "0": {"rank": 0, "state": [0, 0, 0], "trans": [1, 2]},
    "1": {"rank": 1, "state": [0, 1, 0], "trans": [0, 3]},
    "2": {"rank": 1, "state": [1, 1, 1], "trans": [0, 3]},
    "3": {"rank": 0, "state": [1, 0, 1], "trans": [1, 2]}
  }
}
"""

AUT = """\
State 0 with rank 0 -> <person:0, bit0:0, radio:0>
\tWith successors : 1, 2
State 1 with rank 1 -> <person:0, bit0:1, radio:0>
\tWith successors : 0, 3
State 2 with rank 1 -> <person:1, bit0:1, radio:1>
\tWith successors : 0, 3
State 3 with rank 0 -> <person:1, bit0:0, radio:1>
\tWith successors : 1, 2
"""

DOT = """\
digraph tiny {
\trankdir=LR
\tnode [fontname=Helvetica fontsize=11 shape=box style=rounded]
\tedge [fontname=Helvetica fontsize=9]
\t0 [label="0\\nregion: kitchen\\nactions: -\\ngoal 0" peripheries=2]
\t1 [label="1\\nregion: hall\\nactions: -\\ngoal 1"]
\t2 [label="2\\nregion: hall\\nactions: radio\\ngoal 1"]
\t3 [label="3\\nregion: kitchen\\nactions: radio\\ngoal 0"]
\t0 -> 1 [label="-"]
\t0 -> 2 [label=person]
\t1 -> 0 [label="-"]
\t1 -> 3 [label=person]
\t2 -> 0 [label="-"]
\t2 -> 3 [label=person]
\t3 -> 1 [label="-"]
\t3 -> 2 [label=person]
}
"""


def test_writers_exact_output() -> None:
    automaton = tiny_automaton()
    assert emit_automaton_json(automaton, TINY) == JSON
    assert emit_slugs_json(automaton) == SLUGS_JSON
    assert emit_aut(automaton) == AUT
    assert emit_automaton_dot(automaton, TINY) == DOT


def test_json_round_trip() -> None:
    automaton = tiny_automaton()
    assert read_automaton_json(emit_automaton_json(automaton, TINY)) == automaton
    assert read_automaton_json(emit_automaton_json(automaton)) == automaton


def test_slugs_json_and_aut_round_trip() -> None:
    automaton = tiny_automaton()
    back = read_slugs_json(emit_slugs_json(automaton), automaton.inputs)
    assert back.states == automaton.states and back.initial == automaton.initial
    aut = read_aut(emit_aut(automaton), automaton.inputs, automaton.goals)
    assert aut == automaton


def test_slugs_json_reorders_file_order_variables() -> None:
    text = (
        '{"version": 0, "variables": ["a", "x"], "nodes": {"0": {"rank": 0, "state": [1, 0], "trans": [0]}}}'
    )
    automaton = read_slugs_json(text, inputs=["x"])
    assert automaton.inputs == ("x",) and automaton.outputs == ("a",)
    assert automaton.states[0].values == (False, True)


def test_aut_reader_renumbers_gaps_and_reads_counter_strategy_ranks() -> None:
    text = (
        "State 3 with rank (0,1) -> <x:1, y:0>\n\tWith successors : 7\n"
        "State 7 with rank (0,-1) -> <x:0, y:1>\n\tWith no successors.\n"
    )
    automaton = read_aut(text, inputs=["x"])
    assert [s.successors for s in automaton.states] == [(1,), ()]
    assert [s.goal for s in automaton.states] == [1, -1]
    assert automaton.initial == (0,)


@pytest.mark.parametrize(
    "text",
    [
        "not json",
        '{"format": "other", "version": 1}',
        '{"format": "hindsight-automaton", "version": 2}',
        '{"format": "hindsight-automaton", "version": 1, "inputs": []}',
        '{"format": "hindsight-automaton", "version": 1, "semantics": "robotics", "inputs": [], '
        '"outputs": [], "goals": [], "initial": [0], "states": [{"id": 0, "goal": 0, "values": [], '
        '"successors": [5]}]}',
    ],
)
def test_json_reader_rejects_malformed_files(text: str) -> None:
    with pytest.raises(AutomatonFormatError):
        read_automaton_json(text)


def test_aut_reader_rejects_garbage() -> None:
    with pytest.raises(AutomatonFormatError):
        read_aut("State 0 with rank 0 -> <x:2>\n", inputs=["x"])
    with pytest.raises(AutomatonFormatError):
        read_aut("hello\n", inputs=[])


@pytest.mark.skipif(not can_render(), reason="Graphviz's dot is not installed")
def test_render_svg_and_png(tmp_path: Path) -> None:
    written = render_dot(emit_automaton_dot(tiny_automaton(), TINY), tmp_path / "tiny")
    assert [path.name for path in written] == ["tiny.svg", "tiny.png"]
    assert b"region: kitchen" in (tmp_path / "tiny.svg").read_bytes()
    assert (tmp_path / "tiny.png").read_bytes().startswith(b"\x89PNG")
