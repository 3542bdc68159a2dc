"""Where CUDD cannot be interrupted from inside, the timeout and the memory bound act from outside.

`HINDSIGHT_NO_CAPI=1` makes capi's layout check fail, as it does on a dd whose layout was not checked:
the solve then runs in a child process that is killed at the deadline (supervised.py).
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from bench.grid import grid_spec
from hindsight.backends.slugsin import emit_slugsin
from hindsight.backends.solver import Limits, Realizable, solve
from hindsight.backends.solver.limits import LimitExceeded, run_watched
from hindsight.backends.solver.supervised import GRACE, run_supervised
from hindsight.backends.verifier import verify

ROOT = Path(__file__).resolve().parents[1]


def test_a_supervised_solve_returns_the_same_verified_strategy() -> None:
    spec = grid_spec(4, 2, "standard")
    inside = solve(spec)
    outside = run_supervised(
        Limits(timeout=60), None, lambda watch: run_watched(None, None, lambda _: solve(spec))
    )
    assert isinstance(inside, Realizable) and isinstance(outside, Realizable)
    assert outside.automaton is not None and inside.automaton is not None
    assert len(outside.automaton.states) == len(inside.automaton.states)
    assert verify(outside.automaton, spec).ok


def test_an_operation_that_never_returns_is_killed_at_the_deadline() -> None:
    """time.sleep stands for one CUDD operation that never ticks the watch."""
    started = time.monotonic()
    with pytest.raises(LimitExceeded) as stopped:
        run_supervised(Limits(timeout=0.3), None, lambda watch: time.sleep(60))
    assert stopped.value.limit == "timeout" and stopped.value.bound == 0.3
    assert time.monotonic() - started < 0.3 + GRACE + 5


def test_the_memory_bound_covers_the_whole_child_process() -> None:
    def grow(_: object) -> int:
        hoard = []
        while True:
            hoard.append(bytearray(8 * 2**20))
            time.sleep(0.01)

    with pytest.raises(LimitExceeded) as stopped:
        run_supervised(Limits(max_memory=300), None, grow)
    assert stopped.value.limit == "memory" and stopped.value.bound == 300


def test_errors_in_the_child_reach_the_caller() -> None:
    with pytest.raises(ZeroDivisionError):
        run_supervised(Limits(timeout=30), None, lambda watch: 1 // 0)


NO_CAPI = {**os.environ, "HINDSIGHT_NO_CAPI": "1", "PYTHONPATH": str(ROOT)}


def synth_without_capi(*args: str) -> subprocess.CompletedProcess[str]:
    """`python -m hindsight synth ARGS` in a process whose capi layout check fails."""
    command = [sys.executable, "-m", "hindsight", "synth", *args]
    return subprocess.run(command, capture_output=True, text=True, env=NO_CAPI, timeout=300)


def test_synth_stops_a_long_solve_with_exit_4_without_capi(tmp_path: Path) -> None:
    spec = tmp_path / "grid.slugsin"
    spec.write_text(emit_slugsin(grid_spec(20, 4, "standard")), encoding="utf-8")
    started = time.monotonic()
    done = synth_without_capi(str(spec), "--timeout", "2", "-o", str(tmp_path / "out"))
    took = time.monotonic() - started
    assert done.returncode == 4, done.stderr
    assert "CUDD cannot be interrupted from inside (HINDSIGHT_NO_CAPI is set)" in done.stderr
    assert done.stderr.count("hindsight: note:") == 1
    assert "stopped at the timeout of 2 s" in done.stderr
    assert "Traceback" not in done.stderr
    assert took < 12  # 2 s, the grace, and start-up on a loaded machine
    assert not list(tmp_path.glob("out*"))


def test_the_state_budget_crosses_from_the_child(tmp_path: Path) -> None:
    """With a timeout the solve runs in the child; the budget's line is rebuilt in the parent."""
    spec = ROOT / "bench" / "slugs" / "firefighting.slugsin"  # 53 states
    done = synth_without_capi(str(spec), "--timeout", "60", "--max-states", "20", "-o", str(tmp_path / "out"))
    assert done.returncode == 4, done.stderr
    assert "CUDD cannot be interrupted from inside" in done.stderr  # the supervised path
    (line,) = [line for line in done.stderr.splitlines() if "stopped" in line]
    assert line.startswith(
        "hindsight synth: stopped at the state budget of 20 states: the spec is realizable, and its"
        " automaton has more states (21 found in "
    )
    assert not list(tmp_path.glob("out*"))
