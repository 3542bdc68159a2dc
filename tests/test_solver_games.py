"""The solver on hand-made games with known verdicts, slugs' example files, and its strategy's shape."""

from __future__ import annotations

import dataclasses
import os
import subprocess
import sys
from pathlib import Path

import pytest

from bench.grid import grid_spec
from hindsight.backends.automaton import Automaton
from hindsight.backends.slugsin import read_slugsin
from hindsight.backends.solver import Realizable, Unrealizable, solve
from hindsight.backends.verifier.verify import verify
from hindsight.compiler import gr1
from hindsight.compiler.gr1 import FALSE, Conjunct, Iff, Implies, Next, Not, Provenance, Var, Variable

ROOT = Path(__file__).resolve().parent.parent
SLUGS = ROOT / "bench" / "slugs"
WHY = Provenance("sentence")


def game(
    inputs: tuple[str, ...] = ("x",),
    outputs: tuple[str, ...] = ("y",),
    initial: gr1.Initial = "robotics",
    **parts: gr1.Formula | tuple[gr1.Formula, ...],
) -> gr1.Spec:
    """Build a spec from formulas per part (one formula or a tuple of them)."""
    conjuncts = {
        name: tuple(Conjunct(f, WHY) for f in (value if isinstance(value, tuple) else (value,)))
        for name, value in parts.items()
    }
    variables = tuple(Variable(n, "sensor") for n in inputs) + tuple(Variable(n, "action") for n in outputs)
    return gr1.Spec(variables=variables, initial=initial, **conjuncts)  # type: ignore[arg-type]


x, y, z = Var("x"), Var("y"), Var("z")
FOLLOW = Iff(Next(y), Next(x))  # the robot copies the sensor it has just seen (Mealy)

KNOWN: dict[str, tuple[gr1.Spec, bool]] = {
    "nothing asked": (game(), True),
    "copy the input": (game(sys_safety=FOLLOW, sys_liveness=Iff(y, x)), True),
    "copy, but the env never raises x": (game(sys_safety=FOLLOW, sys_liveness=y), False),
    "copy, env raises x infinitely often": (game(sys_safety=FOLLOW, sys_liveness=y, env_liveness=x), True),
    "contradictory safety": (game(sys_safety=(Next(y), Not(Next(y)))), False),
    "env has no move": (game(env_safety=FALSE, sys_liveness=FALSE), True),
    "goal false, env goal false": (game(sys_liveness=FALSE, env_liveness=FALSE), True),
    "goal false": (game(sys_liveness=FALSE), False),
    "anticipate the input (Moore would be needed)": (game(sys_safety=Iff(Next(y), Not(Next(x)))), True),
    "predict the next input": (game(sys_safety=Iff(y, Next(x))), False),
    # primed goals: a goal over a transition
    "toggle infinitely often": (
        game(sys_liveness=(gr1.And((y, Not(Next(y)))), gr1.And((Not(y), Next(y))))),
        True,
    ),
    "toggle, but y may never change": (
        game(sys_safety=Iff(Next(y), y), sys_liveness=gr1.And((y, Not(Next(y))))),
        False,
    ),
    "primed env goal rescues": (
        game(
            sys_safety=FOLLOW,
            env_liveness=gr1.And((Not(x), Next(x))),
            sys_liveness=gr1.And((Not(y), Next(y))),
        ),
        True,
    ),
    "two goals in order": (
        game(outputs=("y", "z"), sys_liveness=(gr1.And((y, z)), gr1.And((Not(y), Not(z))))),
        True,
    ),
}


@pytest.mark.parametrize("name", KNOWN)
def test_known_verdicts(name: str) -> None:
    spec, realizable = KNOWN[name]
    for semantics in ("robotics", "standard"):
        variant = dataclasses.replace(spec, initial=semantics)
        with_strategy = solve(variant)
        assert isinstance(with_strategy, Realizable) == realizable, semantics
        assert isinstance(solve(variant, strategy=False), Realizable) == realizable, "early exit"
        if isinstance(with_strategy, Realizable):
            assert with_strategy.automaton is not None
            assert verify(with_strategy.automaton, variant).ok


def test_initial_semantics_differ() -> None:
    # A state with y = 1 has no legal move: the robot must not start there.
    spec = game(sys_safety=Implies(y, FALSE))
    assert isinstance(solve(dataclasses.replace(spec, initial="standard")), Realizable)
    robotics = solve(dataclasses.replace(spec, initial="robotics"))
    assert isinstance(robotics, Unrealizable)
    assert "initial" in robotics.reason


def test_standard_initial_states_prefer_zero_per_bit() -> None:
    spec = game(outputs=("y", "z"), initial="standard")
    result = solve(spec)
    assert isinstance(result, Realizable) and result.automaton is not None
    automaton = result.automaton
    starts = [automaton.states[k].values for k in automaton.initial]
    assert starts == [(False, False, False), (True, False, False)]  # one per input, outputs 0


def test_robotics_starts_from_every_initial_state_in_lexicographic_order() -> None:
    spec = game(outputs=("y", "z"), sys_init=Not(z))
    result = solve(spec)
    assert isinstance(result, Realizable) and result.automaton is not None
    automaton = result.automaton
    starts = [automaton.states[k].values for k in automaton.initial]
    assert starts == sorted(starts)
    assert starts == [(a, b, False) for a in (False, True) for b in (False, True)]
    assert automaton.initial == (0, 1, 2, 3)


def test_goal_rank_advances_and_skips_goals_that_hold_on_the_same_transition() -> None:
    # goals 0 and 1 both hold when y' is true, so reaching goal 0 jumps to goal 2
    spec = game(sys_liveness=(Next(y), Next(y), Not(Next(y))))
    result = solve(spec)
    assert isinstance(result, Realizable) and result.automaton is not None
    automaton = result.automaton
    goals = {state.goal for state in automaton.states}
    assert 1 not in goals
    assert verify(automaton, spec).ok


def breadth_first(automaton: Automaton) -> bool:
    """Return whether ids are given in order of first discovery from the initial states."""
    seen = list(automaton.initial)
    for k in range(len(automaton.states)):
        seen.extend(s for s in automaton.states[k].successors if s not in seen)
    return seen == list(range(len(automaton.states)))


def test_strategy_is_breadth_first_and_deterministic() -> None:
    spec = grid_spec(4, 2)
    first, second = solve(spec), solve(spec)
    assert isinstance(first, Realizable) and isinstance(second, Realizable)
    assert first.automaton == second.automaton
    assert first.automaton is not None and breadth_first(first.automaton)
    assert verify(first.automaton, spec).ok


def test_strategy_does_not_depend_on_reordering_or_recycling() -> None:
    spec = grid_spec(4, 2)
    reference = solve(spec)
    assert isinstance(reference, Realizable)
    for options in ({"reorder": False}, {"recycle": False}):
        other = solve(spec, **options)
        assert isinstance(other, Realizable) and other.automaton == reference.automaton, options


PRINT_STRATEGY = """
import sys
from pathlib import Path
from hindsight.backends.automaton_json import emit_automaton_json
from hindsight.backends.slugsin import read_slugsin
from hindsight.backends.solver import solve
path = Path(sys.argv[1])
spec = read_slugsin(path.read_text(), str(path))
print(emit_automaton_json(solve(spec).automaton, spec))
"""


def test_strategy_is_byte_stable_across_hash_seeds() -> None:
    outputs = []
    for seed in ("0", "1"):
        environment = dict(os.environ, PYTHONHASHSEED=seed)
        command = [sys.executable, "-c", PRINT_STRATEGY, str(SLUGS / "firefighting.slugsin")]
        done = subprocess.run(command, env=environment, capture_output=True, text=True, cwd=ROOT, check=False)
        assert done.returncode == 0, done.stderr
        outputs.append(done.stdout)
    assert outputs[0] == outputs[1]
    assert '"format": "hindsight-automaton"' in outputs[0]


def test_grid_is_realizable_under_both_semantics() -> None:
    for semantics in ("robotics", "standard"):
        assert isinstance(solve(grid_spec(4, 4, semantics), strategy=False), Realizable)


def read(name: str) -> gr1.Spec:
    path = SLUGS / name
    return read_slugsin(path.read_text(), str(path))


# slugs' verdicts under standard semantics (bench/slugs/README.md); the slow ones run in bench/solver.py
@pytest.mark.parametrize(
    ("name", "realizable"),
    [
        ("firefighting.slugsin", True),
        ("unrealizable1.slugsin", False),
        ("two_customer_waiter.slugsin", True),
        ("cinderella_stepmother_n5c2_6_by_4.slugsin", False),
    ],
)
def test_slugs_verdicts(name: str, realizable: bool) -> None:
    spec = read(name)
    assert spec.initial == "standard"
    assert isinstance(solve(spec, strategy=False), Realizable) == realizable


def test_firefighting_strategy_matches_slugs_size_and_verifies() -> None:
    spec = read("firefighting.slugsin")
    result = solve(spec)
    assert isinstance(result, Realizable) and result.automaton is not None
    assert len(result.automaton.states) == 53  # slugs --explicitStrategy: 53 states
    assert verify(result.automaton, spec).ok


def test_deeply_nested_formulas_translate() -> None:
    # slugsin's prefix notation nests one binary operator per token: deeper than Python's recursion limit
    deep: gr1.Formula = Next(y)
    for _ in range(5000):
        deep = gr1.Or((Not(Next(x)), gr1.And((Next(x), deep))))
    result = solve(game(sys_safety=deep, sys_liveness=Next(y)))
    assert isinstance(result, Realizable)
