"""Rank strategies: the fixpoint's iterates as the strategy, their checker, their controller, the CLI.

The rank checker (backends/verifier/ranks.py) must accept the solver's iterates on every realizable
spec and reject broken ones. Beside it, the controller (backends/rank_step.py) is checked without the
rank checker: its closed loop, explored over every admissible input from its initial states, is an
explicit automaton that the explicit verifier (backends/verifier/verify.py) must accept.
"""

from __future__ import annotations

import dataclasses
import itertools
from pathlib import Path

import pytest

from hindsight.backends.automaton import Automaton, State
from hindsight.backends.automaton_json import AutomatonFormatError
from hindsight.backends.rank_step import RankController
from hindsight.backends.slugsin import read_slugsin
from hindsight.backends.solver import describe_goals
from hindsight.backends.solver.encoding import encode_spec
from hindsight.backends.solver.fixpoint import Fixpoint, initially_winning, solve_game
from hindsight.backends.solver.rank_strategy import export_ranks, rank_roots, rank_strategy
from hindsight.backends.symbolic_json import (
    SymbolicStrategy,
    emit_symbolic_json,
    rank_root,
    read_symbolic_json,
)
from hindsight.backends.symbolic_step import NoMove
from hindsight.backends.verifier.ranks import verify_ranks
from hindsight.backends.verifier.verify import verify
from hindsight.compiler import gr1
from tests.games import seeded_specs
from tests.in_process import Ran, hindsight

ROOT = Path(__file__).resolve().parent.parent
GOLDEN_SLUGSIN = sorted((ROOT / "golden").glob("*/*.slugsin"))
FIREFIGHTING = ROOT / "specs" / "firefighting.spec"
RANDOM_GAMES = 40
EXPLORE_LIMIT = 20_000  # closed-loop states explored before a spec counts as too large to list here


def _slugsin(path: Path, semantics: gr1.Initial) -> gr1.Spec:
    spec = read_slugsin(path.read_text(encoding="utf-8"), str(path))
    return dataclasses.replace(spec, name=path.stem, initial=semantics)


def _ranks(spec: gr1.Spec) -> tuple[SymbolicStrategy | None, object, Fixpoint | None]:
    """Solve; return the rank strategy read back from its file (None when unrealizable)."""
    encoding = encode_spec(spec)
    outcome = solve_game(encoding)
    if not isinstance(outcome, Fixpoint) or not initially_winning(encoding, outcome.z, spec.initial):
        return None, encoding, None
    found = rank_strategy(encoding, outcome, spec.initial, describe_goals(spec))
    return read_symbolic_json(emit_symbolic_json(found)), encoding, outcome


def _valuations(names: tuple[str, ...]) -> list[dict[str, bool]]:
    return [
        dict(zip(names, bits, strict=True)) for bits in itertools.product((False, True), repeat=len(names))
    ]


def closed_loop(strategy: SymbolicStrategy, spec: gr1.Spec) -> Automaton | None:
    """Return the controller's closed loop from its initial states over every admissible input, as an
    explicit automaton (None past EXPLORE_LIMIT states)."""
    controller = RankController(strategy, spec)
    env_safety = gr1.conj(c.formula for c in spec.env_safety)
    names = spec.inputs + spec.outputs
    ids: dict[tuple[tuple[bool, ...], int], int] = {}
    order: list[tuple[dict[str, bool], int]] = []

    def state_id(values: dict[str, bool], goal: int) -> int:
        key = (tuple(values[name] for name in names), goal)
        if key not in ids:
            ids[key] = len(order)
            order.append((values, goal))
        return ids[key]

    initial = tuple(state_id(values, goal) for values, goal in controller.initial(limit=EXPLORE_LIMIT))
    successors: list[tuple[int, ...]] = []
    while len(successors) < len(order):
        if len(order) > EXPLORE_LIMIT:
            return None
        values, goal = order[len(successors)]
        found = []
        for inputs in _valuations(spec.inputs):
            if gr1.evaluate(env_safety, values, {**values, **inputs}):
                move = controller.step(values, goal, inputs)
                found.append(state_id({**inputs, **move.outputs}, move.goal))
        successors.append(tuple(dict.fromkeys(found)))
    states = tuple(
        State(k, tuple(values[name] for name in names), goal, successors[k])
        for k, (values, goal) in enumerate(order)
    )
    return Automaton(spec.inputs, spec.outputs, strategy.goals, initial, states, spec.initial)


def _check(spec: gr1.Spec) -> SymbolicStrategy | None:
    strategy, _, _ = _ranks(spec)
    if strategy is None:
        return None
    verdict = verify_ranks(strategy, spec)
    assert verdict.ok, verdict.problems
    loop = closed_loop(strategy, spec)
    if loop is not None:
        explicit = verify(loop, spec)
        assert explicit.ok, explicit.problems[:3]
    return strategy


@pytest.mark.parametrize(
    ("path", "semantics"),
    [(path, semantics) for path in GOLDEN_SLUGSIN for semantics in ("robotics", "standard")],
    ids=lambda value: value.stem if isinstance(value, Path) else str(value),
)
def test_repository_specs_check_and_their_closed_loops_verify(path: Path, semantics: gr1.Initial) -> None:
    _check(_slugsin(path, semantics))


def test_random_games_check_and_their_closed_loops_verify() -> None:
    realizable = 0
    for seed, spec in seeded_specs(47_000, RANDOM_GAMES):
        try:
            realizable += _check(spec) is not None
        except AssertionError as error:
            raise AssertionError(f"game seed {seed}: {error}") from error
    assert realizable >= RANDOM_GAMES // 4  # the comparison saw enough realizable games


# ---------------------------------------------------------------- broken ranks are caught


def _firefighting() -> gr1.Spec:
    from hindsight.compiler.pipeline import compile_source
    from hindsight.compiler.source import Source

    return compile_source(Source(str(FIREFIGHTING), FIREFIGHTING.read_text(encoding="utf-8"))).spec


def _with_roots(spec: gr1.Spec, change: dict[str, object]) -> list[str]:
    """Solve, replace some roots by the BDDs `change` gives (from the encoding's BDDs), and return the
    rank checker's problem codes."""
    encoding = encode_spec(spec)
    outcome = solve_game(encoding)
    assert isinstance(outcome, Fixpoint)
    roots = rank_roots(encoding, outcome)
    for name, make in change.items():
        roots[name] = make(encoding, outcome, roots[name])  # type: ignore[operator]
    broken = export_ranks(encoding, roots, spec.initial, describe_goals(spec))
    return [
        problem.check
        for problem in verify_ranks(read_symbolic_json(emit_symbolic_json(broken)), spec).problems
    ]


def _one_state(encoding: object, u: object) -> object:
    bdd = encoding.bdd  # type: ignore[attr-defined]
    values = bdd.pick(u, care_vars=set(encoding.inputs + encoding.outputs))  # type: ignore[attr-defined]
    return bdd.cube(values)


def test_intact_ranks_pass() -> None:
    assert _with_roots(_firefighting(), {}) == []


def test_a_state_missing_from_every_rank_is_caught() -> None:
    spec = _firefighting()
    strategy, _, outcome = _ranks(spec)
    assert strategy is not None and outcome is not None

    def without_a_state(encoding: object, fixpoint: Fixpoint, x: object) -> object:
        # the same state each time: CUDD's first of a set that only depends on the spec
        return x & ~_one_state(encoding, fixpoint.z & ~fixpoint.goals[0].x[0][0])  # type: ignore[operator]

    change = {
        rank_root(0, r, i): without_a_state
        for r in range(len(outcome.goals[0].x))
        for i in range(len(outcome.goals[0].x[r]))
    }
    assert _with_roots(spec, change) == ["rank-gap"]


def test_a_rank_claiming_too_much_is_caught() -> None:
    """Goal 0's rank 0 said to be all of Z: the states of higher ranks cannot reach the goal at once."""
    spec = _firefighting()
    assert _with_roots(spec, {rank_root(0, 0, 0): lambda _e, outcome, _x: outcome.z}) == ["rank-not-forced"]


def test_a_state_that_breaks_a_safety_conjunct_without_next_outputs_is_caught() -> None:
    """The checker keeps sys_safety's conjuncts without y' out of the moves (B): a state of Z where B
    fails has moves into Z, and must still be rejected. Here B is !(a & b), over the current state."""
    text = "[INPUT]\na\n\n[OUTPUT]\nb\n\n[SYS_TRANS]\n! & a b\n| ! a' ! b'\n"
    spec = dataclasses.replace(read_slugsin(text, "b.slugsin"), initial="standard")

    def with_a_and_b(encoding: object, _outcome: Fixpoint, u: object) -> object:
        bdd = encoding.bdd  # type: ignore[attr-defined]
        return u | bdd.add_expr("a & b")  # type: ignore[operator]

    assert _with_roots(spec, {}) == []
    change = {"invariant": with_a_and_b, rank_root(0, 0, 0): with_a_and_b}
    assert _with_roots(spec, change) == ["rank-not-forced"]


def test_a_rank_outside_the_winning_region_is_caught() -> None:
    spec = _firefighting()
    codes = _with_roots(
        spec, {rank_root(1, 0, 0): lambda encoding, outcome, x: x | _one_state(encoding, ~outcome.z)}
    )
    assert codes == ["rank-outside"]


def test_an_initial_state_outside_the_winning_region_is_caught() -> None:
    spec = _firefighting()

    def without_an_initial_state(encoding: object, _outcome: object, z: object) -> object:
        return z & ~_one_state(encoding, encoding.env_init & encoding.sys_init & z)  # type: ignore[attr-defined,operator]

    codes = _with_roots(spec, {"invariant": without_an_initial_state})
    assert codes[0] == "initial-invalid" and set(codes[1:]) == {"rank-outside"}


def test_the_controller_refuses_states_outside_the_winning_region() -> None:
    spec = _firefighting()
    strategy, _, _ = _ranks(spec)
    assert strategy is not None
    controller = RankController(strategy, spec)
    with pytest.raises(NoMove):
        bad = {name: True for name in spec.inputs + spec.outputs}  # every region bit at once: not winning
        controller.step(bad, 0, {name: False for name in spec.inputs})


# ---------------------------------------------------------------- the file and the command line


def _emitted(spec: gr1.Spec) -> str:
    strategy, _, _ = _ranks(spec)
    assert strategy is not None
    return emit_symbolic_json(strategy)


@pytest.mark.parametrize(
    ("mutate", "message"),
    [
        (
            lambda text: text.replace('"goal_bits": []', '"goal_bits": ["g"]').replace(
                '"variables": [', '"variables": ["g", "g\'", ', 1
            ),
            "no goal bits",
        ),
        (lambda text: text.replace('"x.0.0.0"', '"z.0.0.0"'), "must name x.0.0.0"),
        (lambda text: text.replace('"x.1.0.0"', '"y.1.0.0"'), "name no rank of goal 1"),
        (lambda text: text.replace('"x.0.0.0": ', '"x.0.0.0": 1, "y": '), "'roots' must name"),
    ],
    ids=["goal-bits", "no-rank-0", "a-goal-without-ranks", "unknown-root"],
)
def test_reader_refuses_malformed_rank_files(mutate: object, message: str) -> None:
    text = _emitted(_slugsin(GOLDEN_SLUGSIN[0], "robotics"))
    broken = mutate(text)  # type: ignore[operator]
    assert broken != text
    with pytest.raises(AutomatonFormatError, match=message):
        read_symbolic_json(broken)


def _hindsight(*args: str) -> Ran:
    return hindsight(*args)


def test_synth_ranks_writes_the_same_bytes_and_verify_accepts_it(tmp_path: Path) -> None:
    first = _hindsight("synth", str(FIREFIGHTING), "-o", str(tmp_path / "a"), "--ranks")
    second = _hindsight("synth", str(FIREFIGHTING), "-o", str(tmp_path / "b"), "--ranks")
    assert (first.returncode, first.stdout) == (0, "realizable\n"), first.stderr
    assert second.returncode == 0
    [written] = (tmp_path / "a").iterdir()
    assert written.name == "firefighting.ranks.json"
    assert written.read_bytes() == (tmp_path / "b" / written.name).read_bytes()
    checked = _hindsight("verify", str(written), str(FIREFIGHTING))
    assert checked.returncode == 0, checked.stderr
    assert checked.stdout.startswith("ok: rank strategy, ") and "ranks over 7 goals" in checked.stdout


def test_verify_reports_broken_ranks(tmp_path: Path) -> None:
    out = tmp_path / "out"
    assert _hindsight("synth", str(FIREFIGHTING), "-o", str(out), "--ranks").returncode == 0
    [written] = out.iterdir()
    text = written.read_text(encoding="utf-8")
    # rank 0 of goal 0 becomes the whole winning region (the invariant's node)
    invariant = read_symbolic_json(text).root("invariant")
    broken = tmp_path / "broken.ranks.json"
    start = text.index('"x.0.0.0": ') + len('"x.0.0.0": ')
    end = text.index(",", start)
    broken.write_text(text[:start] + str(invariant) + text[end:], encoding="utf-8")
    checked = _hindsight("verify", str(broken), str(FIREFIGHTING))
    assert checked.returncode == 1, checked.stderr
    assert "rank-not-forced" in checked.stdout + checked.stderr


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (("--symbolic",), "--symbolic and --ranks write different files"),
        (("--only-realizability",), "--ranks writes a strategy: it needs -o DIR and no --only-realizability"),
        (("--max-states", "10"), "--max-states bounds the automaton written to -o DIR: it needs no --ranks"),
    ],
)
def test_ranks_usage_errors(tmp_path: Path, extra: tuple[str, ...], message: str) -> None:
    ran = _hindsight("synth", str(FIREFIGHTING), "-o", str(tmp_path / "out"), "--ranks", *extra)
    assert ran.returncode == 2
    assert message in ran.stderr
    assert not (tmp_path / "out").exists()


def test_unrealizable_spec_with_ranks_reports_as_usual(tmp_path: Path) -> None:
    spec = ROOT / "golden" / "firefighting_unrealizable" / "firefighting_unrealizable.slugsin"
    ran = _hindsight("synth", str(spec), "-o", str(tmp_path / "out"), "--ranks")
    assert ran.returncode == 1
    assert ran.stdout.startswith("unrealizable")
