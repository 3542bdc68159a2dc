"""Diagnosis on random small games: categories agree with the solver, cores and runs check out."""

from __future__ import annotations

import pytest

from hindsight.backends.solver import Realizable, solve
from hindsight.backends.solver.counterplay import counter_fixpoint
from hindsight.backends.solver.diagnosis import diagnose
from hindsight.backends.solver.diagnosis_game import (
    epre,
    least_layers,
    lost_starts,
    safety_iterates,
    safety_region,
    safety_winning,
    translate_conjuncts,
    winning_region,
)
from hindsight.backends.solver.fixpoint import Fixpoint, solve_game
from hindsight.compiler.gr1 import Spec
from tests.games import seeded_specs
from tests.test_diagnosis import check_core, check_run

GAMES = 80
FUZZ_GAMES = 3000


def check_game(seed: int, spec: Spec) -> None:
    verdict = solve(spec, strategy=False)
    diagnosis = diagnose(spec)
    assert diagnosis.problems == (), (seed, diagnosis.problems)
    if isinstance(verdict, Realizable):
        # every category implies a loss: none may fire on a spec the solver wins
        assert diagnosis.category.kind == "realizable", seed
        return
    assert diagnosis.category.kind not in ("realizable", "unknown"), seed
    assert diagnosis.core is not None and diagnosis.core.minimal, seed
    check_core(spec, diagnosis.core.units)
    assert diagnosis.playout is not None, seed
    check_run(spec, diagnosis.playout)


def run_games(seed: int, count: int) -> int:
    unrealizable = 0
    for game_seed, spec in seeded_specs(seed, count):
        if not isinstance(solve(spec, strategy=False), Realizable):
            unrealizable += 1
        check_game(game_seed, spec)
    return unrealizable


def test_random_games() -> None:
    assert run_games(7_000, GAMES) >= GAMES // 10  # enough unrealizable games to mean something


@pytest.mark.fuzz
def test_random_games_fuzz() -> None:
    run_games(70_000, FUZZ_GAMES)


def test_the_environment_wins_exactly_where_the_system_loses() -> None:
    for seed, spec in seeded_specs(9_000, 40):
        bdds = translate_conjuncts(spec)
        encoding = bdds.encoding(bdds.everything())
        outcome = solve_game(encoding)
        assert isinstance(outcome, Fixpoint)
        assert counter_fixpoint(encoding)[-1].w == ~outcome.z, seed


def test_a_bound_from_a_smaller_sub_spec_leaves_the_winning_region_as_it_is() -> None:
    """The core search bounds a sub-spec's fixpoint by the Z of a realizable sub-spec it contains."""
    bounded = 0
    for seed, spec in seeded_specs(9_500, 60):
        bdds = translate_conjuncts(spec)
        every = bdds.everything()
        system = [(part, k) for part in ("sys_safety", "sys_liveness") for k in sorted(every[part])]
        smaller = {part: frozenset(k for p, k in system[::2] if p == part) for part in every}
        smaller = {**every, "sys_safety": smaller["sys_safety"], "sys_liveness": smaller["sys_liveness"]}
        region = winning_region(bdds.encoding(smaller, memo=False), spec.initial)
        if region is None:
            continue
        plain = solve_game(bdds.encoding(every, memo=False))
        within = solve_game(bdds.encoding(every, memo=False, within=region))
        assert isinstance(plain, Fixpoint) and isinstance(within, Fixpoint), seed
        assert plain.z == within.z, seed
        bounded += region != bdds.bdd.true
    assert bounded >= 5


def test_the_deadlock_attractor_is_the_complement_of_the_safety_iterates() -> None:
    for seed, spec in seeded_specs(9_700, 40):
        bdds = translate_conjuncts(spec)
        game = bdds.encoding(bdds.everything())
        attractor = least_layers(lambda a, game=game: epre(game, game.prime(a)), game.bdd.false)
        assert attractor == tuple(~w for w in safety_iterates(bdds, game)), seed
        assert safety_iterates(bdds, game)[-1] == safety_winning(game), seed


def test_the_safety_region_holds_the_winning_region_and_decides_as_the_core_search_needs() -> None:
    """The core search solves a sub-spec's safety game first: a lost one must be a lost game, a won one's
    W must hold Z (so that it bounds the GR(1) fixpoint), and W bounded by a smaller sub-spec's W is W."""
    lost_early = 0
    for seed, spec in seeded_specs(9_800, 60):
        bdds = translate_conjuncts(spec)
        every = bdds.everything()
        safe = safety_iterates(bdds, bdds.encoding(every))[-1]
        w = safety_region(bdds, every, spec.initial)
        game_lost = winning_region(bdds.encoding(every, memo=False), spec.initial) is None
        starts_lost = lost_starts(bdds.encoding(every), safe, spec.initial) != bdds.bdd.false
        assert (w is None) == starts_lost, seed
        if w is None:
            assert game_lost, seed
            lost_early += 1
            continue
        assert w == safe, seed
        plain = solve_game(bdds.encoding(every, memo=False))
        assert isinstance(plain, Fixpoint) and plain.z <= w, seed
        smaller = {**every, "sys_safety": frozenset(sorted(every["sys_safety"])[::2])}
        w_smaller = safety_region(bdds, smaller, spec.initial)
        assert w_smaller is not None and w <= w_smaller, seed
        assert safety_region(bdds, every, spec.initial, within=w_smaller) == w, seed
    assert lost_early >= 5
