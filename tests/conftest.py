"""Shared pytest configuration.

- Tests marked `fuzz` run only when HINDSIGHT_FUZZ=1 (`make fuzz`).
- Every automaton the solver produces while the tests run is checked by the independent verifier
  (`backends.verifier`): `backends.solver.solve` is wrapped here, before any test module imports it, so
  a test cannot forget. A strategy the verifier rejects fails the test that asked for it.
- Every unrealizable verdict is checked too: the environment's counter-strategy is extracted
  (`backends.solver.counterstrategy`) and checked by `backends.verifier.counter`, unless it has more than
  `COUNTER_STATES` states or `COUNTER_MOVES` moves (the explain analysis' game of a robot bound by
  nothing, on firefighting, has 1,024 states and half a million moves: a minute to build and check). A
  rejected counter-strategy fails the test that asked for the verdict.
  A spec whose unrealizable verdict has been checked is remembered for the session (the solver is
  deterministic), so a game solved again and again, such as `explain`'s check of a conditional goal on
  firefighting, is checked once rather than in every test that compiles it.
"""

from __future__ import annotations

import functools
import os
from typing import Any

import pytest

from hindsight import backends
from hindsight.backends.solver.counterstrategy import extract_counter_strategy
from hindsight.backends.verifier.counter import verify_counter
from hindsight.backends.verifier.verify import verify
from hindsight.compiler import gr1

COUNTER_STATES = 100_000  # larger counter-strategies are not enumerated ...
COUNTER_MOVES = 20_000  # ... nor those with more moves
# (spec, extractor) pairs whose counter-strategy passed or was too large; a test that swaps the
# extractor (tests/test_strategies_are_verified.py) is checked afresh
_CHECKED_UNREALIZABLE: set[tuple[gr1.Spec, Any]] = set()


@functools.wraps(backends.solver.solve)  # its name, docstring and signature stay the solver's
def _solve_and_verify(spec: gr1.Spec, **options: Any) -> backends.solver.Result:
    result = _solve_and_verify.__wrapped_solve__(spec, **options)  # type: ignore[attr-defined]
    if isinstance(result, backends.solver.Realizable) and result.automaton is not None:
        verdict = verify(result.automaton, spec)
        assert verdict.ok, (
            f"the solver's strategy for {spec.name or 'a spec'} fails verification: {verdict.problems[:3]}"
        )
    extract = _solve_and_verify.__counter_strategy__  # type: ignore[attr-defined]
    if isinstance(result, backends.solver.Unrealizable) and (spec, extract) not in _CHECKED_UNREALIZABLE:
        counter = extract(spec, max_states=COUNTER_STATES, max_moves=COUNTER_MOVES)
        if counter is not None:
            verdict = verify_counter(counter, spec)
            assert verdict.ok, (
                f"the counter-strategy for {spec.name or 'a spec'} fails verification: {verdict.problems[:3]}"
            )
        _CHECKED_UNREALIZABLE.add((spec, extract))
    return result


_solve_and_verify.__wrapped_solve__ = backends.solver.solve  # type: ignore[attr-defined]
_solve_and_verify.__counter_strategy__ = extract_counter_strategy  # type: ignore[attr-defined]
backends.solver.solve = _solve_and_verify  # type: ignore[assignment]


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Skip the long fuzzing runs unless they were asked for."""
    if os.environ.get("HINDSIGHT_FUZZ") == "1":
        return
    skip = pytest.mark.skip(reason="long fuzzing run: set HINDSIGHT_FUZZ=1 (make fuzz)")
    for item in items:
        if "fuzz" in item.keywords:
            item.add_marker(skip)
