"""The solver's limits and progress (backends/solver/limits.py, progress.py) through `solve` itself."""

from __future__ import annotations

import io
import time

import pytest

from bench.grid import grid_spec
from hindsight.backends.slugsin import read_slugsin
from hindsight.backends.solver import LimitExceeded, Limits, Progress, Realizable, solve
from hindsight.backends.solver.limits import STATE_CHECK
from hindsight.backends.solver.progress import StatusLine
from tests.test_solver_cli import COPY, exponential_slugsin


def test_progress_sees_every_phase_in_order() -> None:
    seen: list[Progress] = []
    result = solve(grid_spec(6, 2, "standard"), progress=seen.append)
    assert isinstance(result, Realizable) and result.automaton is not None
    phases = [p.phase for p in seen]
    assert phases[0] == "encoding" and "fixpoint" in phases and phases[-1] == "strategy"
    assert phases == sorted(phases, key=["encoding", "fixpoint", "strategy"].index)
    fixpoint = [p for p in seen if p.phase == "fixpoint"]
    calls = [p.cpre_calls for p in fixpoint]
    assert calls == sorted(calls) and calls[-1] == result.statistics.cpre_calls > 0
    assert {p.goals for p in fixpoint} == {2} and {p.goal for p in fixpoint} == {0, 1}
    assert all(p.live_nodes > 0 for p in fixpoint)
    states = [p.states for p in seen if p.phase == "strategy"]
    assert states == sorted(states) and 0 < states[-1] <= len(result.automaton.states)
    elapsed = [p.elapsed for p in seen]
    assert elapsed == sorted(elapsed)


def test_a_timeout_raises_with_how_far_the_solve_got() -> None:
    spec = read_slugsin(exponential_slugsin(24), "big")
    with pytest.raises(LimitExceeded) as stopped:
        solve(spec, strategy=False, limits=Limits(timeout=0.3))
    assert stopped.value.limit == "timeout" and stopped.value.bound == 0.3
    assert stopped.value.progress.phase == "encoding"
    assert stopped.value.__traceback__ is not None  # raised from solve, without the inner frames
    assert str(stopped.value).startswith("stopped at the timeout of 0.3 s: ")


def test_a_timeout_inside_the_fixpoint_names_the_iteration() -> None:
    """The deadline passes while the fixpoint runs (the callback holds the first Z iteration past it)."""
    timeout = 2.0  # the encoding of this grid takes about a quarter of a second

    def hold(progress: Progress) -> None:
        if progress.phase == "fixpoint" and progress.z_iteration >= 1:
            time.sleep(max(0.0, timeout - progress.elapsed) + 0.05)

    with pytest.raises(LimitExceeded) as stopped:
        solve(grid_spec(8, 4, "standard"), strategy=False, limits=Limits(timeout=timeout), progress=hold)
    progress = stopped.value.progress
    assert progress.phase == "fixpoint" and progress.z_iteration >= 1 and progress.goals == 4
    assert "Z iteration 1, goal" in str(stopped.value)


def test_a_solve_after_a_stopped_one_is_unaffected() -> None:
    spec = read_slugsin(exponential_slugsin(24), "big")
    with pytest.raises(LimitExceeded):
        solve(spec, strategy=False, limits=Limits(timeout=0.2))
    grid = grid_spec(4, 2, "standard")
    first, second = solve(grid), solve(grid)
    assert isinstance(first, Realizable) and isinstance(second, Realizable)
    assert first.automaton == second.automaton and first.automaton is not None


def test_the_status_line_shows_the_iteration_and_nodes() -> None:
    stream = io.StringIO()
    line = StatusLine(stream, delay=0.0, refresh=0.0)
    solve(grid_spec(6, 2, "standard"), progress=line)
    line.close()
    text = stream.getvalue()
    assert "hindsight synth: " in text and "Z iteration 1, goal " in text and "live BDD nodes" in text
    assert "states found" in text


def test_the_status_line_waits_for_its_delay() -> None:
    stream = io.StringIO()
    line = StatusLine(stream, delay=3600.0)
    solve(grid_spec(4, 2, "standard"), progress=line)
    line.close()
    assert stream.getvalue() == ""


def test_a_state_budget_stops_the_extraction_at_the_first_state_past_it() -> None:
    spec = grid_spec(6, 2, "standard")
    whole = solve(spec)
    assert isinstance(whole, Realizable) and whole.automaton is not None
    size = len(whole.automaton.states)
    assert size % STATE_CHECK not in (0, 1)  # the budget is compared at every state, not every STATE_CHECK
    with pytest.raises(LimitExceeded) as stopped:
        solve(spec, limits=Limits(max_states=size - 1))
    assert stopped.value.limit == "states" and stopped.value.bound == size - 1
    assert stopped.value.progress.phase == "strategy" and stopped.value.progress.states == size
    with pytest.raises(LimitExceeded) as early:
        solve(spec, limits=Limits(max_states=3))
    assert early.value.progress.states == 4
    assert str(early.value).startswith("stopped at the state budget of 3 states: the spec is realizable")
    at_size = solve(spec, limits=Limits(max_states=size))
    assert isinstance(at_size, Realizable) and at_size.automaton == whole.automaton
    assert isinstance(solve(spec, strategy=False, limits=Limits(max_states=1)), Realizable)


def test_a_state_budget_below_the_initial_states_stops_before_the_first_step() -> None:
    spec = read_slugsin(COPY, "copy")  # 3 states, 2 of them initial
    with pytest.raises(LimitExceeded) as stopped:
        solve(spec, limits=Limits(max_states=1))
    assert stopped.value.limit == "states" and stopped.value.progress.states == 2
    with pytest.raises(LimitExceeded) as next_:
        solve(spec, limits=Limits(max_states=2))
    assert next_.value.progress.states == 3
    assert isinstance(solve(spec, limits=Limits(max_states=3)), Realizable)
