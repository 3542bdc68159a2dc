"""Counter-strategies: extracted for every unrealizable game, checked by the verifier, which rejects bad ones.

The verifier (`backends.verifier.counter`) is sound only if it can never accept a counter-strategy for a
realizable spec: counter-strategies built for harder variants of realizable games (without the
environment's goals, with a robot goal that can never hold, with less freedom for the environment) are
all offered to it against the real game, and it must reject every one.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from pathlib import Path

import pytest

from hindsight import cli
from hindsight.backends.automaton_aut import read_aut
from hindsight.backends.counter_strategy import (
    CounterFormatError,
    CounterStrategy,
    emit_counter_json,
    emit_counter_slugs,
    read_counter_json,
)
from hindsight.backends.slugsin import read_slugsin
from hindsight.backends.solver import Realizable, solve
from hindsight.backends.solver.counterplay import counter_fixpoint
from hindsight.backends.solver.counterstrategy import NotUnrealizable, extract_counter_strategy, lost_start
from hindsight.backends.solver.encoding import encode_spec
from hindsight.backends.verifier.counter import verify_counter
from hindsight.compiler import gr1
from hindsight.compiler.gr1 import Conjunct, Next, Not, Provenance, Var, Variable
from tests import bruteforce
from tests.games import seeded_specs

WHY = Provenance("sentence")
ROOT = Path(__file__).resolve().parents[1]
GAMES = 100


def unrealizable_games(seed: int, count: int) -> list[tuple[int, gr1.Spec]]:
    return [(s, spec) for s, spec in seeded_specs(seed, count) if not bruteforce.solve(spec).realizable]


def test_every_unrealizable_random_game_has_a_verified_counter_strategy() -> None:
    games = unrealizable_games(31_000, GAMES)
    assert len(games) >= GAMES // 3
    for seed, spec in games:
        counter = extract_counter_strategy(spec)
        assert counter is not None
        verdict = verify_counter(counter, spec)
        assert verdict.ok, (seed, verdict.problems[:3])
        assert verdict.reachable_states == len(counter.states), seed  # only reachable states are kept
        assert read_counter_json(emit_counter_json(counter)) == counter, seed
        # slugs' text: LTLMoP's reader takes it (a pair rank keeps the robot goal)
        aut = read_aut(emit_counter_slugs(counter), counter.inputs)
        assert [s.values for s in aut.states] == [s.values for s in counter.states], seed
        assert [s.goal for s in aut.states] == [s.rank[1] for s in counter.states], seed


# a robot that must count up (0 to 3 in bits a, b, saturating) and may never reach 3, starting at 1:
# the environment wins from W_1 = {2, 3} (no legal robot move), W_2 adds 1, W_3 adds 0
COUNTDOWN = """[INPUT]
d

[OUTPUT]
a
b

[SYS_TRANS]
! ^ a' | ! a b
! ^ b' | a b
! & a' b'

[SYS_INIT]
& a ! b
"""


def test_the_dual_fixpoint_stops_at_the_first_layer_that_wins_a_start() -> None:
    spec = read_slugsin(COUNTDOWN, "countdown")
    encoding = encode_spec(spec)
    full = counter_fixpoint(encoding)
    early = counter_fixpoint(encoding, lambda w: lost_start(encoding, w, "standard") != encoding.bdd.false)
    assert (len(early), len(full)) == (2, 4)  # W_1, W_2; the full one goes to W_3 and sees it stable
    assert [layer.w for layer in early] == [layer.w for layer in full[:2]]
    counter = extract_counter_strategy(spec)
    assert counter is not None and verify_counter(counter, spec).ok
    assert counter == extract_counter_strategy(spec, early_exit=False)
    robotics = dataclasses.replace(spec, initial="robotics")
    counter = extract_counter_strategy(robotics)
    assert counter is not None and verify_counter(counter, robotics).ok


def test_the_files_are_deterministic() -> None:
    for _, spec in unrealizable_games(31_500, 20):
        texts = set()
        for reorder in (True, False):
            counter = extract_counter_strategy(spec, reorder=reorder)
            assert counter is not None
            texts.add(emit_counter_json(counter))
        assert len(texts) == 1


def test_a_realizable_spec_has_no_counter_strategy() -> None:
    spec = gr1.Spec(variables=(Variable("x", "sensor"), Variable("y", "action")))
    assert isinstance(solve(spec), Realizable)
    with pytest.raises(NotUnrealizable):
        extract_counter_strategy(spec)


def test_the_state_limit_gives_none() -> None:
    sizes = []
    for _, spec in unrealizable_games(31_000, 40):
        counter = extract_counter_strategy(spec)
        assert counter is not None
        sizes.append((len(counter.states), spec))
    size, spec = max(sizes, key=lambda entry: entry[0])
    assert size > 1
    assert extract_counter_strategy(spec, max_states=size - 1) is None
    assert extract_counter_strategy(spec, max_states=size) is not None


def test_the_move_limit_gives_none() -> None:
    moves = []
    for _, spec in unrealizable_games(31_000, 40):
        counter = extract_counter_strategy(spec)
        assert counter is not None
        moves.append((sum(len(state.successors) for state in counter.states), spec))
    most, spec = max(moves, key=lambda entry: entry[0])
    assert most > 1
    assert extract_counter_strategy(spec, max_moves=most - 1) is None
    assert extract_counter_strategy(spec, max_moves=most) is not None


# ---------------------------------------------------------------- soundness


def harder_variants(spec: gr1.Spec) -> list[gr1.Spec]:
    """Variants of a spec that the robot may lose although the spec itself is realizable."""
    never = Conjunct(gr1.FALSE, WHY)
    variants = [
        dataclasses.replace(spec, env_liveness=()),
        dataclasses.replace(spec, env_safety=()),
        dataclasses.replace(spec, sys_liveness=(*spec.sys_liveness, never)),
        dataclasses.replace(spec, sys_safety=(*spec.sys_safety, never)),
        dataclasses.replace(spec, env_init=()),
        # the robot may not set its first output: answers that set it are missing
        dataclasses.replace(
            spec, sys_safety=(*spec.sys_safety, Conjunct(Not(Next(Var(spec.outputs[0]))), WHY))
        ),
    ]
    if spec.env_liveness:
        variants.append(dataclasses.replace(spec, env_liveness=spec.env_liveness[1:]))
    if spec.sys_liveness:
        flipped = Conjunct(Not(spec.sys_liveness[0].formula), WHY)
        variants.append(dataclasses.replace(spec, sys_liveness=(flipped, *spec.sys_liveness[1:])))
    return variants


def test_no_counter_strategy_passes_for_a_realizable_game() -> None:
    offered = 0
    checks: set[str] = set()
    for seed, spec in seeded_specs(32_000, GAMES // 2):
        if not bruteforce.solve(spec).realizable:
            continue
        for variant in harder_variants(spec):
            if bruteforce.solve(variant).realizable:
                continue
            counter = extract_counter_strategy(variant)
            assert counter is not None
            verdict = verify_counter(counter, spec)
            assert not verdict.ok, (seed, variant)
            checks |= {problem.check for problem in verdict.problems}
            offered += 1
    assert offered >= 30
    # each way of beating a robot that the real game forbids is caught by its own check
    expected = {"assumption-missed", "illegal-move", "missing-answer", "robot-goals-met", "false-deadlock"}
    assert expected <= checks, checks


# ---------------------------------------------------------------- hand-made defects


def copy_game() -> gr1.Spec:
    """The robot must copy x into y and see y infinitely often; z is free: the environment keeps x false."""
    return gr1.Spec(
        variables=(Variable("x", "sensor"), Variable("y", "action"), Variable("z", "action")),
        sys_safety=(Conjunct(gr1.Iff(Next(Var("y")), Next(Var("x"))), WHY),),
        sys_liveness=(Conjunct(Var("y"), WHY),),
    )


Mutation = Callable[[CounterStrategy], CounterStrategy]


def _with_state(counter: CounterStrategy, k: int, **changes: object) -> CounterStrategy:
    states = list(counter.states)
    states[k] = dataclasses.replace(states[k], **changes)  # type: ignore[arg-type]
    return dataclasses.replace(counter, states=tuple(states))


def _robot_meets_its_goal(counter: CounterStrategy) -> CounterStrategy:
    states = tuple(dataclasses.replace(s, values=(s.values[0], True, s.values[2])) for s in counter.states)
    return dataclasses.replace(counter, states=states)


MUTATIONS: dict[str, Mutation] = {
    "missing-answer": lambda c: _with_state(c, 0, successors=c.states[0].successors[1:]),
    "environment-stuck": lambda c: _with_state(c, 0, successors=()),
    "false-deadlock": lambda c: _with_state(c, c.states[0].successors[-1], deadlock=True, successors=()),
    "initial-missing": lambda c: dataclasses.replace(c, initial=()),
    "robot-goals-met": _robot_meets_its_goal,
}


@pytest.mark.parametrize("check", sorted(MUTATIONS))
def test_a_defect_is_named(check: str) -> None:
    spec = copy_game()
    counter = extract_counter_strategy(spec)
    assert counter is not None and verify_counter(counter, spec).ok
    verdict = verify_counter(MUTATIONS[check](counter), spec)
    assert check in {problem.check for problem in verdict.problems}, verdict.problems


def test_an_environment_that_breaks_its_assumption_is_caught() -> None:
    """With 'infinitely often x' assumed, keeping x false is no longer a win for the environment."""
    spec = copy_game()
    counter = extract_counter_strategy(spec)
    assert counter is not None
    assuming = dataclasses.replace(spec, env_liveness=(Conjunct(Var("x"), WHY),))
    checks = {problem.check for problem in verify_counter(counter, assuming).problems}
    assert checks == {"assumption-missed"}


def test_a_malformed_file_is_refused() -> None:
    counter = extract_counter_strategy(copy_game())
    assert counter is not None
    text = emit_counter_json(counter)
    wrong_version = text.replace('"version": 1', '"version": 7')
    unknown_successor = text.replace('"successors": [', '"successors": [99, ')
    for bad in ("[]", "{", wrong_version, unknown_successor):
        with pytest.raises(CounterFormatError):
            read_counter_json(bad)


# ---------------------------------------------------------------- hindsight synth --counter-strategy


def test_synth_writes_a_counter_strategy_that_verifies(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    slugsin = ROOT / "bench" / "slugs" / "unrealizable1.slugsin"
    spec = dataclasses.replace(
        read_slugsin(slugsin.read_text(encoding="utf-8"), str(slugsin)), initial="standard"
    )
    for name in ("counter.json", "counter.aut"):
        target = tmp_path / name
        code = cli.main(["synth", str(slugsin), "--only-realizability", "--counter-strategy", str(target)])
        assert code == 1 and capsys.readouterr().out == "unrealizable\n"
        text = target.read_text(encoding="utf-8")
        if name.endswith(".json"):
            counter = read_counter_json(text)
            assert verify_counter(counter, spec).ok
        else:
            assert text.startswith("State 0 with rank (0,0) -> <a:0, b:0, x:0, y:0>\n")
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "counter.aut",
        "counter.json",
    ]  # nothing half-written


def test_synth_writes_no_counter_strategy_for_a_realizable_spec(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    target = tmp_path / "counter.json"
    slugsin = ROOT / "bench" / "slugs" / "firefighting.slugsin"
    assert cli.main(["synth", str(slugsin), "--only-realizability", "--counter-strategy", str(target)]) == 0
    assert capsys.readouterr().out == "realizable\n" and not target.exists()
