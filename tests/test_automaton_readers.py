"""The automaton readers refuse malformed files with a located message, never a Python error.

`read_aut` (.aut text) and `read_automaton_json` (Hindsight's JSON) raise `AutomatonFormatError`
naming what is wrong and where: the .aut line and column, or the JSON value's state, key and
line:col. `verify` and `run --automaton` print `located(path, text)` and exit 2 (docs/cli.md).
The inputs are the fuzz campaign's (tests/test_fuzz_campaign.py) and their neighbours.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from hindsight.backends.automaton_aut import read_aut
from hindsight.backends.automaton_json import AutomatonFormatError, read_automaton_json, read_slugs_json
from hindsight.cli import main

ROOT = Path(__file__).resolve().parent.parent
RESCUE = ROOT / "specs" / "search_and_rescue.scenario.yaml"

_AUT = "State 0 with rank 0 -> <a:0, b:1>\n\tWith successors : {}\n"


def _refusal_of_aut(text: str) -> str:
    with pytest.raises(AutomatonFormatError) as caught:
        read_aut(text, ["a"])
    return caught.value.located("x.aut", text)


@pytest.mark.parametrize(
    ("text", "head", "carets"),
    [
        (_AUT.format("With"), "x.aut:2:20: successor 'With' is not a state number", "^^^^"),
        (_AUT.format("0, (3"), "x.aut:2:23: successor '(3' is not a state number", "^^"),
        (_AUT.format("0 -1"), "x.aut:2:22: successor '-1' is not a state number", "^^"),
        (
            "State 0 with rank (,) -> <a:0, b:1>\n\tWith no successors.\n",
            "x.aut:1:19: the rank '(,)' is not a number or a pair (i,j)",
            "^^^",
        ),
        (
            "State 0 with rank 0 -> <a:0, b:1>\n  State 1 with rank - -> <a:0, b:1>\n",
            "x.aut:2:21: the rank '-' is not a number or a pair (i,j)",
            "^",
        ),
        (
            "State 0 with rank 0 -> <a:0, b:7>\n",
            "x.aut:1:30: bad value 'b:7' (expected name:0 or name:1)",
            "^^^",
        ),
        ("\n  hello\n", "x.aut:2:3: not an automaton line", "^^^^^"),
        (_AUT.format("0, " + "9" * 5000), "x.aut:2:23: 99999999999999999999... has too many digits", "^"),
    ],
)
def test_a_bad_aut_line_is_located_with_a_caret(text: str, head: str, carets: str) -> None:
    first, _, under = _refusal_of_aut(text).split("\n")
    assert first.startswith(head)
    column = int(head.split(":")[2])
    assert under.split("| ", 1)[1].startswith(" " * (column - 1) + carets)


def test_good_aut_text_still_reads() -> None:
    text = "State 3 with rank (0, 1) -> <a:0, b:1>\n\tWith successors : 3, 7\n"
    text += "State 7 with rank -1 -> <a:1, b:0>\n"
    automaton = read_aut(text, ["a"])
    assert [s.successors for s in automaton.states] == [(0, 1), ()]
    assert [s.goal for s in automaton.states] == [1, -1]


def _automaton(state: dict[str, Any], **header: Any) -> dict[str, Any]:
    data: dict[str, Any] = {"format": "hindsight-automaton", "version": 1, "semantics": "robotics"}
    data |= {"inputs": ["a"], "outputs": [], "goals": [], "initial": [0], "states": [state]}
    return data | header


GOOD = {"id": 0, "values": [1], "goal": 0, "successors": [0]}


def _refusal_of_json(data: dict[str, Any]) -> tuple[str, str]:
    text = json.dumps(data, indent=1).replace("Infinity", "1e999")
    with pytest.raises(AutomatonFormatError) as caught:
        read_automaton_json(text)
    return caught.value.message, caught.value.located("x.json", text)


@pytest.mark.parametrize(
    ("data", "message", "shown"),
    [
        (
            _automaton(GOOD | {"id": 1e999}),
            "state 0's 'id' must be a whole number, not a number too large",
            "1e999",
        ),
        (_automaton(GOOD | {"goal": 1e999}), "state 0's 'goal' must be a whole number", "1e999"),
        (_automaton(GOOD | {"id": "a"}), "state 0's 'id' must be a whole number, not a string ('a')", '"a"'),
        (_automaton(GOOD | {"id": True}), "state 0's 'id' must be a whole number, not true", "true"),
        (
            _automaton(GOOD | {"goal": 1.5}),
            "state 0's 'goal' must be a whole number, not a number (1.5)",
            "1.5",
        ),
        (
            _automaton(GOOD | {"successors": [0, "x"]}),
            "state 0's 'successors' item 1 must be a whole number",
            '"x"',
        ),
        (
            _automaton(GOOD | {"values": [2]}),
            "state 0's 'values' item 0 must be 0 or 1, not a number (2)",
            "2",
        ),
        (_automaton(GOOD | {"values": "1"}), "state 0's 'values' must be a list, not a string", '"1"'),
        (_automaton(GOOD, states=1.5), "'states' must be a list, not a number (1.5)", "1.5"),
        (_automaton(GOOD, states=[3]), "state 0 must be an object, not a number (3)", "3"),
        (_automaton(GOOD, initial=[1e999]), "'initial' item 0 must be a whole number", "1e999"),
        (_automaton(GOOD, inputs=[1]), "'inputs' item 0 must be a string, not a number (1)", "1"),
        (_automaton(GOOD, goals=[{"text": 2}]), "goal 0's 'text' must be a string", "2"),
        (_automaton(GOOD, semantics="odd"), "unknown semantics 'odd'", '"odd"'),
    ],
)
def test_a_json_value_of_the_wrong_shape_names_its_state_and_key(
    data: dict[str, Any], message: str, shown: str
) -> None:
    said, located = _refusal_of_json(data)
    assert said.startswith(message)
    first, line, under = located.split("\n")
    assert first.startswith("x.json:") and first.endswith(said)
    column = int(first.split(":")[2])
    assert line.split("| ", 1)[1][column - 1 :].startswith(shown)
    assert under.split("| ", 1)[1] == " " * (column - 1) + "^" * len(shown)


def test_a_missing_key_names_the_state_and_points_at_it() -> None:
    state = {key: value for key, value in GOOD.items() if key != "successors"}
    said, located = _refusal_of_json(_automaton(state))
    assert said == "missing key 'successors' in state 0"
    assert located.split("\n")[1:] == ["    14 |   {", "       |   ^"]  # the state's opening brace


def test_a_number_with_more_digits_than_int_reads_is_not_json() -> None:
    with pytest.raises(AutomatonFormatError, match="not JSON"):
        read_automaton_json(json.dumps(_automaton(GOOD)).replace('"id": 0', '"id": ' + "1" * 5000))


def test_slugs_json_with_an_infinite_rank_is_malformed() -> None:
    text = '{"variables": ["a"], "nodes": {"0": {"rank": 1e999, "state": [1], "trans": [0]}}}'
    with pytest.raises(AutomatonFormatError, match="malformed slugs strategy"):
        read_slugs_json(text, ["a"])


def test_run_with_a_malformed_aut_automaton_is_a_located_usage_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    broken = tmp_path / "broken.aut"
    broken.write_text("State 0 with rank (,) -> <a:0>\n", encoding="utf-8")
    assert main(["run", str(RESCUE), "--automaton", str(broken), "-o", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert f"hindsight run: error: {broken}:1:19: the rank '(,)' is not a number" in err
    assert "^^^" in err and "Traceback" not in err
    assert not (tmp_path / "out").exists()
