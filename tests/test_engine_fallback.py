"""Without CUDD the solver runs on dd.autoref, says so, and gives the same automata byte for byte.

The engine is chosen when `backends.solver` is imported, so each case runs in a fresh interpreter:
with `HINDSIGHT_BDD=autoref` (chosen on purpose, no warning) and with `dd.cudd` made unimportable
(what a dd built without CUDD looks like: the warning on stderr).
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

PROGRAM = """
import sys
if sys.argv[2] == "no-cudd":
    sys.modules["dd.cudd"] = None  # import dd.cudd now raises ImportError
from hindsight.backends.automaton_json import emit_automaton_json
from hindsight.backends.solver import Realizable, engine, solve
from hindsight.backends.verifier.verify import verify
from hindsight.compiler.pipeline import compile_file

spec = compile_file(sys.argv[1]).spec
result = solve(spec)
assert isinstance(result, Realizable) and result.automaton is not None
assert verify(result.automaton, spec).ok
sys.stdout.write(engine.NAME + "\\n" + emit_automaton_json(result.automaton, spec))
"""


def solve_in_child(spec: str, mode: str, engine: str | None) -> subprocess.CompletedProcess[str]:
    environment = dict(os.environ, PYTHONPATH=str(ROOT))
    environment.pop("HINDSIGHT_BDD", None)
    if engine is not None:
        environment["HINDSIGHT_BDD"] = engine
    return subprocess.run(
        [sys.executable, "-c", PROGRAM, spec, mode],
        capture_output=True,
        text=True,
        cwd=ROOT,
        env=environment,
        timeout=120,
        check=True,
    )


@pytest.fixture(scope="module")
def with_cudd() -> str:
    child = solve_in_child("specs/thesis/example1_search_and_rescue.spec", "cudd", None)
    name, _, automaton = child.stdout.partition("\n")
    assert name == "cudd" and child.stderr == ""
    return automaton


def test_autoref_on_request_gives_the_same_automaton(with_cudd: str) -> None:
    child = solve_in_child("specs/thesis/example1_search_and_rescue.spec", "cudd", "autoref")
    name, _, automaton = child.stdout.partition("\n")
    assert name == "autoref"
    assert child.stderr == ""  # asked for: no warning
    assert automaton == with_cudd


def test_a_dd_without_cudd_falls_back_and_says_so(with_cudd: str) -> None:
    child = solve_in_child("specs/thesis/example1_search_and_rescue.spec", "no-cudd", None)
    name, _, automaton = child.stdout.partition("\n")
    assert name == "autoref"
    assert "dd was installed without CUDD" in child.stderr and "dd.autoref" in child.stderr
    assert automaton == with_cudd
