"""The conftest's wrapper is what every test and the runtime reach as `solve`, and it does verify."""

from __future__ import annotations

import dataclasses
import inspect

import pytest

from hindsight import backends
from hindsight.backends.solver import Realizable, Unrealizable
from hindsight.compiler import gr1
from hindsight.compiler.gr1 import Conjunct, Next, Provenance, Var, Variable
from tests import test_run_command, test_solver_games, test_thesis_runs

WHY = Provenance("sentence")


def test_every_importer_gets_the_verifying_solve() -> None:
    wrapper = backends.solver.solve
    assert wrapper.__code__.co_name == "_solve_and_verify" and wrapper.__wrapped__.__name__ == "solve"
    assert inspect.signature(wrapper) == inspect.signature(wrapper.__wrapped__)  # its keywords are solve's
    for module in (backends.synthesis, test_solver_games, test_run_command, test_thesis_runs):
        assert module.solve is wrapper, module.__name__


def test_a_wrong_strategy_fails_the_test(monkeypatch: pytest.MonkeyPatch) -> None:
    """Swap in a strategy that breaks the spec's safety: the wrapper must raise."""
    spec = gr1.Spec(
        variables=(Variable("x", "sensor"), Variable("y", "action")),
        sys_safety=(Conjunct(gr1.Iff(Next(Var("y")), Next(Var("x"))), WHY),),  # y copies x
    )
    real = backends.solver.solve.__wrapped_solve__  # type: ignore[attr-defined]
    good = real(spec)
    assert isinstance(good, Realizable) and good.automaton is not None
    flipped = tuple(
        dataclasses.replace(state, values=(state.values[0], not state.values[1]))
        for state in good.automaton.states
    )
    bad = Realizable(dataclasses.replace(good.automaton, states=flipped), good.statistics)
    monkeypatch.setattr(backends.solver.solve, "__wrapped_solve__", lambda spec, **options: bad)
    with pytest.raises(AssertionError, match="fails verification"):
        backends.solver.solve(spec)


def test_a_wrong_counter_strategy_fails_the_test(monkeypatch: pytest.MonkeyPatch) -> None:
    """An unrealizable verdict comes with a counter-strategy; drop a robot answer: the wrapper must raise."""
    spec = gr1.Spec(
        variables=(Variable("x", "sensor"), Variable("y", "action"), Variable("z", "action")),
        sys_safety=(Conjunct(gr1.Iff(Next(Var("y")), Next(Var("x"))), WHY),),  # y copies x
        sys_liveness=(Conjunct(Var("y"), WHY),),  # ... and must be true infinitely often: x decides
    )
    assert isinstance(backends.solver.solve(spec), Unrealizable)  # the real one passes
    real = backends.solver.solve.__counter_strategy__  # type: ignore[attr-defined]
    good = real(spec)
    assert good is not None
    states = list(good.states)
    k = next(k for k, state in enumerate(states) if len(state.successors) > 1)
    states[k] = dataclasses.replace(states[k], successors=states[k].successors[1:])
    bad = dataclasses.replace(good, states=tuple(states))
    monkeypatch.setattr(backends.solver.solve, "__counter_strategy__", lambda spec, **options: bad)
    with pytest.raises(AssertionError, match=r"counter-strategy .* fails verification"):
        backends.solver.solve(spec)
