"""The verifier accepts correct strategies and names what is wrong with broken ones."""

from __future__ import annotations

import dataclasses
import random
from pathlib import Path

import pytest

from hindsight.backends import solver
from hindsight.backends.automaton import Automaton, State
from hindsight.backends.automaton_json import emit_automaton_json, emit_slugs_json
from hindsight.backends.slugsin import emit_slugsin, read_slugsin
from hindsight.backends.verifier import verify
from hindsight.backends.verifier.scc import strongly_connected_components
from hindsight.backends.verifier.valuations import (
    compile_formula,
    compile_next_inputs,
    models,
    partial_evaluate,
    project,
)
from hindsight.cli import main
from hindsight.compiler import gr1
from tests import bruteforce
from tests.games import random_formula, seeded_specs

x, y, z = gr1.Var("x"), gr1.Var("y"), gr1.Var("z")


def spec(
    outputs: tuple[str, ...] = ("y",), initial: gr1.Initial = "robotics", **parts: list[gr1.Formula]
) -> gr1.Spec:
    """Build a spec with input x and the given outputs from lists of formulas per part."""
    variables = (gr1.Variable("x", "sensor"), *(gr1.Variable(name, "action") for name in outputs))
    conjuncts = {
        name: tuple(gr1.Conjunct(formula, gr1.Provenance("gr1")) for formula in formulas)
        for name, formulas in parts.items()
    }
    return gr1.Spec(variables, initial=initial, **conjuncts)  # type: ignore[arg-type]


def automaton(
    states: list[tuple[tuple[int, ...], list[int]]], initial: list[int], semantics: gr1.Initial = "robotics"
) -> Automaton:
    """Build an automaton over input x and output y from (values, successors) per state."""
    return Automaton(
        ("x",),
        ("y",),
        ("goal",),
        tuple(initial),
        tuple(
            State(i, tuple(bool(v) for v in values), 0, tuple(successors))
            for i, (values, successors) in enumerate(states)
        ),
        semantics,
    )


# y follows x; the robot must see y infinitely often if x comes infinitely often.
FOLLOW = spec(
    sys_init=[gr1.Not(y)], sys_safety=[gr1.Iff(gr1.Next(y), gr1.Next(x))], env_liveness=[x], sys_liveness=[y]
)
# states: A = (x=0, y=0), B = (1, 0), C = (1, 1); successors for x' = 0 and x' = 1
FOLLOWER = automaton([((0, 0), [0, 2]), ((1, 0), [0, 2]), ((1, 1), [0, 2])], [0, 1])


def checks(verdict_automaton: Automaton, the_spec: gr1.Spec) -> set[str]:
    return {problem.check for problem in verify(verdict_automaton, the_spec).problems}


def test_a_correct_strategy_passes() -> None:
    verdict = verify(FOLLOWER, FOLLOW)
    assert verdict.ok, verdict.problems
    assert (verdict.reachable_states, verdict.transitions) == (3, 6)


def test_flipping_an_output_bit_breaks_safety() -> None:
    broken = automaton([((0, 0), [0, 2]), ((1, 0), [0, 2]), ((1, 0), [0, 2])], [0, 1])
    verdict = verify(broken, FOLLOW)
    # y never holds now, so the env's x infinitely often also exposes a cycle without the goal
    assert {p.check for p in verdict.problems} == {"unsafe-transition", "goal-cycle"}
    assert any(p.states == (0, 2) and "y' <-> x'" in p.message for p in verdict.problems)


def test_dropping_a_successor_leaves_an_input_unanswered() -> None:
    broken = automaton([((0, 0), [0]), ((1, 0), [0, 2]), ((1, 1), [0, 2])], [0, 1])
    verdict = verify(broken, FOLLOW)
    assert [p.check for p in verdict.problems] == ["missing-successor"]
    assert "x=1" in verdict.problems[0].message and verdict.problems[0].states == (0,)


def test_robotics_initial_states_must_cover_every_allowed_valuation() -> None:
    assert checks(dataclasses.replace(FOLLOWER, initial=(0,)), FOLLOW) == {"initial-missing"}
    assert checks(dataclasses.replace(FOLLOWER, initial=(0, 1, 2)), FOLLOW) == {"initial-invalid"}


def test_standard_initial_states_need_one_per_input_valuation() -> None:
    standard = dataclasses.replace(FOLLOW, initial="standard")
    assert checks(dataclasses.replace(FOLLOWER, semantics="standard"), standard) == set()
    assert checks(dataclasses.replace(FOLLOWER, semantics="standard", initial=(1,)), standard) == {
        "initial-missing"
    }
    # env_init x: only x=1 must be covered
    standard_x = dataclasses.replace(standard, env_init=(gr1.Conjunct(x, gr1.Provenance("gr1")),))
    assert checks(dataclasses.replace(FOLLOWER, semantics="standard", initial=(1,)), standard_x) == set()
    assert checks(FOLLOWER, standard) == {"semantics"}


def test_successors_the_environment_cannot_cause_are_reported() -> None:
    steady = dataclasses.replace(
        FOLLOW, env_safety=(gr1.Conjunct(gr1.Iff(gr1.Next(x), x), gr1.Provenance("gr1")),)
    )
    verdict = verify(FOLLOWER, steady)
    assert {p.check for p in verdict.problems} == {"inadmissible-successor"}
    assert {p.states for p in verdict.problems} == {(0, 2), (1, 0), (2, 0)}


GOAL_Y = spec(env_liveness=[x], sys_liveness=[y])
EVERY_VALUATION = [0, 1, 2, 3]


def test_a_cycle_that_keeps_the_assumptions_and_misses_a_goal_is_caught() -> None:
    lazy = automaton(
        [((0, 0), [0, 1]), ((1, 0), [0, 1]), ((0, 1), [0, 1]), ((1, 1), [0, 1])], EVERY_VALUATION
    )
    problems = verify(lazy, GOAL_Y).problems
    assert [p.check for p in problems] == ["goal-cycle"]
    assert "sys goal 0 (y)" in problems[0].message


def test_a_cycle_missing_a_goal_is_fine_when_it_also_misses_an_assumption() -> None:
    steady = spec(
        env_safety=[gr1.Iff(gr1.Next(x), x)], sys_init=[gr1.Iff(x, y)], env_liveness=[x], sys_liveness=[y]
    )
    lazy = automaton([((0, 0), [0]), ((1, 1), [1])], [0, 1])
    assert verify(lazy, steady).ok
    lazier = automaton([((0, 0), [0]), ((1, 1), [2]), ((1, 0), [2])], [0, 1])
    assert checks(lazier, steady) == {"goal-cycle"}


def test_a_bad_cycle_hidden_inside_a_good_component_is_caught() -> None:
    # P=(0,0) -> R=(0,1) | Q=(1,0); Q -> P | Q; R -> P | S=(1,1); S -> P | Q. The component {P,Q,R,S}
    # sees x and y, but the environment alternating x forever keeps the robot on P -> Q -> P without y.
    hidden = automaton(
        [((0, 0), [2, 1]), ((1, 0), [0, 1]), ((0, 1), [0, 3]), ((1, 1), [0, 1])], EVERY_VALUATION
    )
    problems = verify(hidden, GOAL_Y).problems
    assert [p.check for p in problems] == ["goal-cycle"]
    assert "forever 0 -> 1 -> 0" in problems[0].message or "forever 1 -> 0 -> 1" in problems[0].message
    fixed = automaton(
        [((0, 0), [2, 3]), ((1, 0), [0, 3]), ((0, 1), [0, 3]), ((1, 1), [0, 3])], EVERY_VALUATION
    )
    assert verify(fixed, GOAL_Y).ok


def test_a_bad_cycle_must_keep_every_assumption() -> None:
    # env goals x and !x; initial states (0,1) and (1,0)
    two = spec(env_liveness=[x, gr1.Not(x)], sys_init=[gr1.Iff(x, gr1.Not(y))], sys_liveness=[y])
    # staying on x=1 forever keeps only one assumption, so skipping y there is allowed
    runs = automaton([((0, 1), [0, 1]), ((1, 0), [0, 1])], [0, 1])
    assert verify(runs, two).ok
    # alternating x between (1,0) and (0,0) keeps both and never sees y
    looping = automaton([((0, 1), [0, 1]), ((1, 0), [2, 1]), ((0, 0), [2, 1])], [0, 1])
    assert checks(looping, two) == {"goal-cycle"}


def test_transition_goals_are_read_on_state_and_successor() -> None:
    # goal y' & !y: the robot must switch y on, infinitely often
    switch = spec(sys_liveness=[gr1.And((gr1.Next(y), gr1.Not(y)))])
    toggling = automaton(
        [((0, 0), [2, 3]), ((1, 0), [2, 3]), ((0, 1), [0, 1]), ((1, 1), [0, 1])], [0, 1, 2, 3]
    )
    assert verify(toggling, switch).ok
    stuck_on = automaton(
        [((0, 0), [2, 3]), ((1, 0), [2, 3]), ((0, 1), [2, 3]), ((1, 1), [2, 3])], [0, 1, 2, 3]
    )
    assert checks(stuck_on, switch) == {"goal-cycle"}


def test_shape_problems_stop_the_check() -> None:
    renamed = dataclasses.replace(FOLLOWER, outputs=("w",))
    assert checks(renamed, FOLLOW) == {"variables"}
    dangling = automaton([((0, 0), [0, 7]), ((1, 0), [0, 2]), ((1, 1), [0, 2])], [0, 1])
    assert checks(dangling, FOLLOW) == {"successor-id"}


def test_random_strategies_with_a_dropped_successor_or_initial_state_are_rejected() -> None:
    rng = random.Random(7)
    mutated = 0
    for _, game in seeded_specs(5000, 150):
        solution = bruteforce.solve(game)
        if solution.automaton is None:
            continue
        strategy = solution.automaton
        assert verify(strategy, game).ok
        # every state of a brute-force strategy has one successor per admissible input: drop one
        candidates = [s for s in strategy.states if s.successors]
        if candidates:
            victim = rng.choice(candidates)
            dropped = rng.randrange(len(victim.successors))
            shorter = dataclasses.replace(
                victim, successors=victim.successors[:dropped] + victim.successors[dropped + 1 :]
            )
            states = (*strategy.states[: victim.id], shorter, *strategy.states[victim.id + 1 :])
            problems = verify(dataclasses.replace(strategy, states=states), game).problems
            assert "missing-successor" in {p.check for p in problems}
            mutated += 1
        if game.initial == "robotics" and strategy.initial:
            fewer = dataclasses.replace(strategy, initial=strategy.initial[1:])
            assert "initial-missing" in {p.check for p in verify(fewer, game).problems}
    assert mutated >= 30


def test_models_enumerates_in_order_and_prunes() -> None:
    formula = gr1.Or((x, gr1.And((y, gr1.Next(z)))))
    found = list(models(formula, ["x", "y"], {}, {"z": True}, primed=False))
    assert found == [{"x": False, "y": True}, {"x": True, "y": False}, {"x": True, "y": True}]
    assert list(models(gr1.Next(x), ["x"], {}, {}, primed=True)) == [{"x": True}]
    assert partial_evaluate(gr1.And((x, y)), {"x": False}, {}) is False
    assert partial_evaluate(gr1.And((x, y)), {"x": True}, {}) is None
    assert list(project(gr1.And((x, y)), ["x"], ["y"])) == [{"x": True}]


def test_tarjan_handles_deep_graphs_without_recursion() -> None:
    size = 50_000
    chain = strongly_connected_components(range(size), lambda n: [n + 1] if n + 1 < size else [0])
    assert chain == [tuple(range(size))]
    line = strongly_connected_components(range(size), lambda n: [n + 1] if n + 1 < size else [])
    assert len(line) == size and line[0] == (size - 1,)


# ---------------------------------------------------------------- hindsight verify


def write_pair(tmp_path: Path, automaton_text: str, spec_text: str) -> tuple[str, str]:
    automaton_path, spec_path = tmp_path / "strategy.json", tmp_path / "game.slugsin"
    automaton_path.write_text(automaton_text, encoding="utf-8")
    spec_path.write_text(spec_text, encoding="utf-8")
    return str(automaton_path), str(spec_path)


FOLLOW_SLUGSIN = dataclasses.replace(FOLLOW, initial="standard")


def test_verify_command_accepts_a_correct_automaton(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    solution = bruteforce.solve(FOLLOW_SLUGSIN)
    assert solution.automaton is not None
    paths = write_pair(tmp_path, emit_automaton_json(solution.automaton), emit_slugsin(FOLLOW_SLUGSIN))
    assert main(["verify", *paths]) == 0
    assert capsys.readouterr().out.startswith("ok: ")


def test_verify_command_lists_problems(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    solution = bruteforce.solve(FOLLOW_SLUGSIN)
    assert solution.automaton is not None
    first = solution.automaton.states[0]
    broken = dataclasses.replace(
        solution.automaton,
        states=(dataclasses.replace(first, successors=first.successors[1:]), *solution.automaton.states[1:]),
    )
    paths = write_pair(tmp_path, emit_automaton_json(broken), emit_slugsin(FOLLOW_SLUGSIN))
    assert main(["verify", *paths]) == 1
    out = capsys.readouterr().out
    assert "[missing-successor]" in out and "problems" in out.splitlines()[-1]


def test_verify_command_refuses_unreadable_files(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["verify", str(tmp_path / "none.json"), str(tmp_path / "none.slugsin")]) == 2
    assert "cannot read" in capsys.readouterr().err
    paths = write_pair(tmp_path, "{", emit_slugsin(FOLLOW_SLUGSIN))
    assert main(["verify", *paths]) == 2
    (tmp_path / "spec.txt").write_text(emit_slugsin(FOLLOW_SLUGSIN), encoding="utf-8")
    assert main(["verify", paths[0], str(tmp_path / "spec.txt")]) == 2
    assert "expected a .slugsin or .spec file" in capsys.readouterr().err


def test_verify_command_prints_a_malformed_slugsin_as_a_diagnostic(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    solution = bruteforce.solve(FOLLOW_SLUGSIN)
    assert solution.automaton is not None
    paths = write_pair(tmp_path, emit_automaton_json(solution.automaton), "[INPUT]\nx\n[BOGUS]\n")
    assert main(["verify", *paths]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{paths[1]}:3:1: error: ") and "[slugsin-syntax]" in err
    assert "hindsight verify: error:" not in err and err.count("error:") == 1


def test_verify_command_locates_a_malformed_aut(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from hindsight.backends.automaton_aut import emit_aut

    solution = bruteforce.solve(FOLLOW_SLUGSIN)
    assert solution.automaton is not None
    text = emit_aut(solution.automaton).replace("With successors : ", "With successors : With, ", 1)
    automaton, spec = write_pair(tmp_path, text, emit_slugsin(FOLLOW_SLUGSIN))
    aut = Path(automaton).with_suffix(".aut")
    Path(automaton).rename(aut)
    assert main(["verify", str(aut), spec]) == 2
    first, shown, carets = capsys.readouterr().err.rstrip("\n").split("\n")
    assert first == f"hindsight verify: error: {aut}:2:20: successor 'With' is not a state number"
    assert shown == "     2 |  With successors : With, " + shown.split("With, ", 1)[1]
    assert carets == "       | " + " " * 19 + "^^^^"


def test_our_solver_strategy_for_an_ltlmop_spec_passes(tmp_path: Path) -> None:
    path = Path(__file__).parent.parent / "bench" / "slugs" / "firefighting.slugsin"
    spec = read_slugsin(path.read_text(encoding="utf-8"), str(path))
    for semantics in ("standard", "robotics"):
        result = solver.solve(dataclasses.replace(spec, initial=semantics))
        assert isinstance(result, solver.Realizable) and result.automaton is not None
        verdict = verify(result.automaton, dataclasses.replace(spec, initial=semantics))
        assert verdict.ok, verdict.problems[:3]
        assert verdict.reachable_states == len(result.automaton.states)


def test_compiled_formulas_agree_with_evaluate_and_share_nodes() -> None:
    rng = random.Random(3)
    names = ("x", "y", "z")
    atoms: list[gr1.Formula] = [gr1.Var(n) for n in names] + [gr1.Next(gr1.Var(n)) for n in names]
    for _ in range(200):
        formula = random_formula(rng.randint, atoms, 4)
        compiled = compile_formula(formula, names)
        for code in range(64):
            now = tuple(bool(code >> k & 1) for k in range(3))
            after = tuple(bool(code >> k & 1) for k in range(3, 6))
            expected = gr1.evaluate(
                formula, dict(zip(names, now, strict=True)), dict(zip(names, after, strict=True))
            )
            assert compiled(now, after) == expected, gr1.show(formula)
    # a chain of 60 shared Iff nodes is a tree of 2^60 leaves: compiled, it is 60 lines
    shared: gr1.Formula = x
    for _ in range(60):
        shared = gr1.Iff(shared, shared)
    assert compile_formula(shared, names)((True, False, False), (False, False, False)) is True
    assert partial_evaluate(shared, {"x": False}, {}) is True
    assert partial_evaluate(shared, {}, {}) is None


def test_the_next_inputs_of_a_state_at_once_are_the_moves_compile_formula_admits() -> None:
    rng = random.Random(4)
    names = ("x", "y", "z", "u")  # x and y are the inputs; z and u the outputs, false when next
    atoms: list[gr1.Formula] = [gr1.Var(n) for n in names] + [gr1.Next(gr1.Var(n)) for n in names]
    for _ in range(200):
        formula = random_formula(rng.randint, atoms, 4)
        compiled, at_once = compile_formula(formula, names), compile_next_inputs(formula, names, ("x", "y"))
        for code in range(16):
            now = tuple(bool(code >> k & 1) for k in range(4))
            moves = [(a, b) for a in (False, True) for b in (False, True)]  # lexicographic order
            expected = [m for m, move in enumerate(moves) if compiled(now, (*move, False, False))]
            mask = at_once(now)
            assert [m for m in range(4) if mask >> m & 1] == expected, gr1.show(formula)
            assert mask >> 4 == 0


def test_verify_command_reads_slugs_json(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # one initial input valuation and any initial y: under standard semantics the strategy starts in
    # one state (state 0, which slugs' JSON reader assumes); robotics semantics wants both values of y
    spec = dataclasses.replace(
        FOLLOW_SLUGSIN, env_init=(gr1.Conjunct(x, gr1.Provenance("gr1")),), sys_init=()
    )
    solution = bruteforce.solve(spec)
    assert solution.automaton is not None and solution.automaton.initial == (0,)
    paths = write_pair(tmp_path, emit_slugs_json(solution.automaton), emit_slugsin(spec))
    assert main(["verify", *paths, "--slugs-json", "--semantics", "standard"]) == 0
    assert "standard semantics" in capsys.readouterr().out
    assert main(["verify", *paths, "--slugs-json", "--semantics", "robotics"]) == 1
    assert "[initial-missing]" in capsys.readouterr().out


# ---------------------------------------------------------------- an independent oracle for liveness


def env_can_break_liveness(strategy: Automaton, spec: gr1.Spec) -> bool:
    """Decide by a parity game (not by components) whether some admissible run keeps every assumption
    and misses a goal: the environment picks inputs and every nondeterministic choice of the automaton;
    goal counters and colours as in tests/bruteforce.py."""
    names = strategy.variables
    env_safety = bruteforce.compile_formula(gr1.conj(c.formula for c in spec.env_safety), names)
    env_goals = [bruteforce.compile_formula(c.formula, names) for c in spec.env_liveness] or [
        lambda a, b: True
    ]
    sys_goals = [bruteforce.compile_formula(c.formula, names) for c in spec.sys_liveness] or [
        lambda a, b: True
    ]
    values = [state.values for state in strategy.states]
    successors: dict[bruteforce.Vertex, tuple[bruteforce.Vertex, ...]] = {bruteforce.WIN: (bruteforce.WIN,)}
    stack: list[bruteforce.Vertex] = [("env", q, 0, 0, 0) for q in strategy.initial]
    while stack:
        vertex = stack.pop()
        if vertex in successors:
            continue
        _, q, e, k, _ = vertex
        assert isinstance(q, int) and isinstance(e, int) and isinstance(k, int)
        following: list[bruteforce.Vertex] = []
        for t in strategy.states[q].successors:
            if not env_safety(values[q], values[t]):
                continue
            env_held = env_goals[e](values[q], values[t])
            sys_held = sys_goals[k](values[q], values[t])
            e_next = (e + 1) % len(env_goals) if env_held else e
            k_next = (k + 1) % len(sys_goals) if sys_held else k
            sys_round = sys_held and k == len(sys_goals) - 1
            env_round = env_held and e == len(env_goals) - 1
            following.append(("env", t, e_next, k_next, 2 if sys_round else 1 if env_round else 0))
        successors[vertex] = tuple(dict.fromkeys(following)) or (bruteforce.WIN,)
        stack.extend(successors[vertex])
    predecessors: dict[bruteforce.Vertex, list[bruteforce.Vertex]] = {v: [] for v in successors}
    for vertex, targets in successors.items():
        for target in targets:
            predecessors[target].append(vertex)
    game = bruteforce.ParityGame(
        successors,
        {v: tuple(p) for v, p in predecessors.items()},
        {v: bruteforce.ENV for v in successors},
        {v: int(v[4]) if v[0] == "env" else 0 for v in successors},  # type: ignore[call-overload]
    )
    won, _ = bruteforce.zielonka(game, frozenset(successors))
    return any(("env", q, 0, 0, 0) in won[bruteforce.ENV] for q in strategy.initial)


def test_goal_cycle_check_matches_a_parity_oracle_on_mutated_strategies() -> None:
    rng = random.Random(11)
    compared = caught = 0
    for _, game in seeded_specs(7000, 200):
        solution = bruteforce.solve(game)
        if solution.automaton is None or not solution.automaton.states:
            continue
        strategy = solution.automaton
        assert not env_can_break_liveness(strategy, game)
        for _ in range(3):
            states = list(strategy.states)
            for victim in rng.sample(states, max(1, len(states) // 3)):
                if rng.randrange(3) and victim.successors:
                    # redirect each successor to a random state with the same inputs (coverage is kept)
                    width = len(strategy.inputs)
                    successors = tuple(
                        rng.choice([s.id for s in states if s.values[:width] == states[t].values[:width]])
                        for t in victim.successors
                    )
                    states[victim.id] = dataclasses.replace(victim, successors=successors)
                else:
                    # flip one output bit
                    bit = len(strategy.inputs) + rng.randrange(len(strategy.outputs))
                    flipped = tuple(not v if k == bit else v for k, v in enumerate(victim.values))
                    states[victim.id] = dataclasses.replace(states[victim.id], values=flipped)
            mutant = dataclasses.replace(strategy, states=tuple(states))
            expected = env_can_break_liveness(mutant, game)
            assert ("goal-cycle" in checks(mutant, game)) == expected, game
            compared += 1
            caught += expected
    assert compared >= 150 and caught >= 30, (compared, caught)


def test_strategies_that_ignore_a_goal_are_caught_exactly_when_they_miss_it() -> None:
    # our solver's strategy for the spec without its last sys goal, checked against the whole spec
    compared = caught = 0
    for _, game in seeded_specs(1_000_000, 120):
        if len(game.sys_liveness) < 2:
            continue
        result = solver.solve(dataclasses.replace(game, sys_liveness=game.sys_liveness[:-1]))
        if not isinstance(result, solver.Realizable) or result.automaton is None:
            continue
        expected = env_can_break_liveness(result.automaton, game)
        assert ("goal-cycle" in checks(result.automaton, game)) == expected
        compared += 1
        caught += expected
    assert compared >= 30 and caught >= 5, (compared, caught)
