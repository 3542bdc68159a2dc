"""The fuzz campaign over every reader and the command line (tests/fuzz_readers.py).

`make test` runs a quick slice: a few dozen inputs per reader. `make fuzz` (HINDSIGHT_FUZZ=1) runs
100,000 inputs (`HINDSIGHT_FUZZ_SCALE=0.1` runs a tenth), and prints how many each reader tried and
the total. Both fail on any traceback, any exit code outside the documented set, and any error that
does not say where it is; the failure lists each distinct problem with the input that showed it.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import pytest
from hypothesis import strategies as st

from tests.fuzz_readers import READERS, Outcome, Reader, Tally, campaign
from tests.test_cli_fuzz import DOCUMENTED_EXITS, _outputs, _run, _workspace, command_lines

QUICK = 25  # inputs per reader in `make test`
QUICK_COMMAND_LINES = 8
# The campaign's inputs per reader (100,000 in all): the compiling readers cost 10-50 ms an input,
# the others about 1 ms, and a command line up to a second.
BUDGET = {
    "spec sentences": 12_000,
    "spec headers": 8_000,
    "maps": 8_000,
    "scenarios": 14_000,
    "slugsin": 25_000,
    "automata (JSON)": 13_000,
    "automata (.aut)": 13_000,
    "LTLMoP .spec": 3_000,
    "LTLMoP .regions": 3_000,
    "command line": 1_000,
}
TALLIES: dict[str, Tally] = {}


def _scale() -> float:
    try:
        return float(os.environ.get("HINDSIGHT_FUZZ_SCALE", "1"))
    except ValueError:
        return 1.0


def _command_line_reader(root: Path) -> Reader:
    paths = _workspace(root)

    def check(argv: list[str]) -> Outcome:
        code, stderr = _run(argv)
        if code not in DOCUMENTED_EXITS or "internal error" in stderr or "Traceback" in stderr:
            raise AssertionError(f"exit {code}: {stderr[-1500:]}")
        return "read" if code == 0 else "refused"

    strategy: st.SearchStrategy[Any] = command_lines(paths, _outputs(root))
    return Reader("command line", strategy, check)


def _report(tally: Tally) -> str:
    problems = "\n".join(f"- {kind}\n  {detail}" for kind, detail in tally.problems.items())
    return f"{tally.name}: {tally.tried} inputs, {tally.refused} refused, problems:\n{problems}"


def _in(root: Path, reader: Reader, examples: int, *, derandomize: bool = False) -> Tally:
    cwd = Path.cwd()
    os.chdir(root)  # a relative default output (build/...) lands in the sandbox
    try:
        return campaign(reader, examples, derandomize=derandomize)
    finally:
        os.chdir(cwd)


def test_the_budget_is_the_campaign_target() -> None:
    assert set(BUDGET) == {*READERS, "command line"} and sum(BUDGET.values()) == 100_000


@pytest.mark.parametrize("name", sorted(READERS))
def test_a_quick_slice_of_each_reader(name: str) -> None:
    tally = campaign(READERS[name], QUICK, derandomize=True)
    assert tally.tried >= QUICK // 2 and not tally.problems, _report(tally)


# Defects the campaign found in readers outside this test's files (100,000 inputs, 6 distinct problems,
# all here): each exited 3 on `verify x.aut|x.json S` and `run --automaton`; the readers now refuse them
# as located AutomatonFormatErrors (tests/test_automaton_readers.py checks the messages).
_AUT = "State 0 with rank 0 -> <a:0, b:1>\n\tWith successors : {}\n"


@pytest.mark.parametrize(
    "text",
    [
        _AUT.format("With"),  # backends/automaton_aut.py:59, int() on a successor
        _AUT.format("(3"),
        "State 0 with rank (,) -> <a:0, b:1>\n\tWith no successors.\n",  # :55, int('') on the rank
    ],
)
def test_known_defect_aut_reader(text: str) -> None:
    from hindsight.backends.automaton_aut import read_aut
    from hindsight.backends.automaton_json import AutomatonFormatError

    with pytest.raises(AutomatonFormatError):
        read_aut(text, ["a"])


@pytest.mark.parametrize("field", ["goal", "id"])
def test_known_defect_json_reader_on_an_infinite_number(field: str) -> None:
    from hindsight.backends.automaton_json import AutomatonFormatError, read_automaton_json

    state = {"id": 0, "values": [True], "goal": 0, "successors": [0], field: 1e999}
    data = {"format": "hindsight-automaton", "version": 1, "semantics": "robotics", "inputs": ["a"]}
    data |= {"outputs": [], "goals": [], "initial": [0], "states": [state]}
    text = json.dumps(data).replace("Infinity", "1e999")  # backends/automaton_json.py:101/103: int(inf)
    with pytest.raises(AutomatonFormatError):
        read_automaton_json(text)


def test_a_quick_slice_of_command_lines(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("HINDSIGHT_DOT", "none")  # pictures are Graphviz's time, not a reader's
    tally = _in(tmp_path, _command_line_reader(tmp_path), QUICK_COMMAND_LINES, derandomize=True)
    assert tally.tried >= 1 and not tally.problems, _report(tally)


@pytest.fixture(scope="module")
def summary(pytestconfig: pytest.Config) -> Any:
    yield TALLIES
    if not TALLIES:
        return
    lines = ["", "fuzz campaign: inputs tried per reader"]
    lines += [
        f"  {name:<18} {tally.tried:>7,}  ({tally.refused:,} refused, {len(tally.problems)} problems)"
        for name, tally in TALLIES.items()
    ]
    total = sum(tally.tried for tally in TALLIES.values())
    problems = sum(len(tally.problems) for tally in TALLIES.values())
    lines.append(f"  {'total':<18} {total:>7,}  ({problems} distinct problems)")
    text = "\n".join(lines)
    capture = pytestconfig.pluginmanager.getplugin("capturemanager")
    if capture is not None:
        with capture.global_and_fixture_disabled():  # shown whether the tests pass or fail
            print(text, flush=True)
    else:
        print(text)


@pytest.mark.fuzz
@pytest.mark.parametrize("name", list(BUDGET))
def test_fuzz_campaign(
    name: str, summary: dict[str, Tally], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("HINDSIGHT_DOT", "none")
    examples = max(1, round(BUDGET[name] * _scale()))
    reader = _command_line_reader(tmp_path) if name == "command line" else READERS[name]
    tally = _in(tmp_path, reader, examples) if name == "command line" else campaign(reader, examples)
    summary[name] = tally
    assert not tally.problems, _report(tally)
