"""Symbolic strategies: extraction, the file, the independent checker, stepping, the CLI.

The symbolic strategy (backends/solver/symbolic_strategy.py) must make the same moves as the explicit
automaton (backends/solver/strategy.py) on every transition of the automaton, the independent checker
(backends/verifier/symbolic.py) must accept it and reject broken ones, and the file must be the same
bytes on every run. cinderella 14x6 is in bench/symbolic.py, not here.
"""

from __future__ import annotations

import dataclasses
import os
import random
import subprocess
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from hindsight.backends.automaton import Automaton
from hindsight.backends.automaton_json import AutomatonFormatError
from hindsight.backends.slugsin import read_slugsin
from hindsight.backends.solver import Realizable, solve
from hindsight.backends.solver.encoding import Function, encode_spec, primed
from hindsight.backends.solver.fixpoint import Fixpoint, initially_winning, solve_game
from hindsight.backends.solver.symbolic_strategy import export, goal_bits, solve_symbolic, symbolic_roots
from hindsight.backends.symbolic_json import SymbolicStrategy, emit_symbolic_json, read_symbolic_json
from hindsight.backends.symbolic_step import NoMove, SymbolicController
from hindsight.backends.verifier import symbolic as checker_module
from hindsight.backends.verifier.symbolic import _Checker, translate, verify_symbolic
from hindsight.compiler import gr1
from tests.games import seeded_specs
from tests.in_process import Ran, hindsight, hindsight_process

ROOT = Path(__file__).resolve().parent.parent
GOLDEN_SLUGSIN = sorted((ROOT / "golden").glob("*/*.slugsin"))
MISSIONS = [ROOT / "specs" / "firefighting.spec", ROOT / "specs" / "search_and_rescue.spec"]
RANDOM_GAMES = 80


def _slugsin(path: Path, semantics: gr1.Initial) -> gr1.Spec:
    spec = read_slugsin(path.read_text(encoding="utf-8"), str(path))
    return dataclasses.replace(spec, name=path.stem, initial=semantics)


def _mission(path: Path) -> gr1.Spec:
    from hindsight.compiler.pipeline import compile_source
    from hindsight.compiler.source import Source

    return compile_source(Source(str(path), path.read_text(encoding="utf-8"))).spec


def _specs() -> Iterator[tuple[str, gr1.Spec]]:
    for path in GOLDEN_SLUGSIN:
        for semantics in ("robotics", "standard"):
            yield f"{path.stem}-{semantics}", _slugsin(path, semantics)
    for path in MISSIONS:
        yield path.stem, _mission(path)


def _moves_agree(automaton: Automaton, strategy: SymbolicStrategy) -> None:
    """Every transition of the explicit automaton is the symbolic strategy's move, goal included."""
    controller = SymbolicController(strategy)
    for state in automaton.states:
        now = dict(zip(automaton.variables, state.values, strict=True))
        for target in state.successors:
            after = dict(zip(automaton.variables, automaton.states[target].values, strict=True))
            move = controller.step(now, state.goal, {name: after[name] for name in automaton.inputs})
            assert move.outputs == {name: after[name] for name in automaton.outputs}, (state.id, target)
            assert move.goal == automaton.states[target].goal, (state.id, target)


def _check(spec: gr1.Spec) -> SymbolicStrategy | None:
    """Solve both ways; on a realizable spec check the symbolic strategy and compare the moves."""
    explicit = solve(spec)
    symbolic, _ = solve_symbolic(spec)
    assert isinstance(explicit, Realizable) == (symbolic is not None)
    if symbolic is None:
        return None
    assert isinstance(explicit, Realizable) and explicit.automaton is not None
    strategy = read_symbolic_json(emit_symbolic_json(symbolic))
    assert strategy == symbolic
    verdict = verify_symbolic(strategy, spec)
    assert verdict.ok, verdict.problems
    checker = _Checker(strategy, spec)
    reachable = checker.reachable()
    reached = int(checker.bdd.count(reachable, nvars=len(checker.state_vars)))
    assert reached == len(explicit.automaton.states)
    assert verdict.reachable_states >= reached  # the invariant's states
    _moves_agree(explicit.automaton, strategy)
    return strategy


@pytest.mark.parametrize(
    ("name", "spec"), list(_specs()), ids=lambda value: value if isinstance(value, str) else ""
)
def test_repository_specs_agree_and_verify(name: str, spec: gr1.Spec) -> None:
    _check(spec)


@pytest.mark.slow  # random games: make fuzz; the bundled specs and the cases above stay in make test
def test_random_games_agree_and_verify() -> None:
    realizable = 0
    for seed, spec in seeded_specs(91_000, RANDOM_GAMES):
        try:
            strategy = _check(spec)
        except AssertionError as error:
            raise AssertionError(f"game seed {seed}: {error}") from error
        realizable += strategy is not None
    assert realizable >= RANDOM_GAMES // 4  # the comparison saw enough realizable games


def test_random_plays_keep_safety() -> None:
    """Random admissible inputs from the initial states: every move satisfies sys_safety."""
    spec = _mission(MISSIONS[0])
    strategy, _ = solve_symbolic(spec)
    assert strategy is not None
    controller = SymbolicController(strategy)
    choose = random.Random(5)
    env_safety = gr1.conj(c.formula for c in spec.env_safety)
    sys_safety = gr1.conj(c.formula for c in spec.sys_safety)
    starts = controller.initial()
    assert starts
    for _ in range(20):
        state, goal = starts[choose.randrange(len(starts))]
        for _ in range(30):
            options = [
                inputs
                for inputs in _valuations(spec.inputs)
                if gr1.evaluate(env_safety, state, {**state, **inputs})
            ]
            if not options:
                break
            inputs = options[choose.randrange(len(options))]
            move = controller.step(state, goal, inputs)
            after = {**inputs, **move.outputs}
            assert gr1.evaluate(sys_safety, state, after)
            state, goal = after, move.goal
    with pytest.raises(NoMove):
        bad = {name: True for name in spec.inputs + spec.outputs}  # every region bit at once: not winning
        controller.step(bad, 0, {name: False for name in spec.inputs})


def _valuations(names: tuple[str, ...]) -> list[dict[str, bool]]:
    return [{name: bool(k >> i & 1) for i, name in enumerate(names)} for k in range(1 << len(names))]


# ---------------------------------------------------------------- broken strategies are caught


def _roots(spec: gr1.Spec) -> tuple[object, dict[str, Function], tuple[str, ...]]:
    encoding = encode_spec(spec)
    outcome = solve_game(encoding)
    assert isinstance(outcome, Fixpoint) and initially_winning(encoding, outcome.z, spec.initial)
    roots = symbolic_roots(encoding, outcome, spec.initial)
    return encoding, roots, goal_bits(len(encoding.sys_liveness), encoding.variables)


def _checked(
    spec: gr1.Spec, encoding: object, roots: dict[str, Function], bits: tuple[str, ...]
) -> list[str]:
    goals = tuple(f"goal {j}" for j in range(max(1, len(spec.sys_liveness))))
    strategy = export(encoding.bdd, spec.inputs, spec.outputs, bits, goals, spec.initial, roots)  # type: ignore[attr-defined]
    return [
        problem.check
        for problem in verify_symbolic(read_symbolic_json(emit_symbolic_json(strategy)), spec).problems
    ]


def _one_cell(bdd: object, u: Function, names: list[str]) -> Function:
    """Return the cube of one valuation of `names` inside u."""
    values = bdd.pick(u, care_vars=set(names) | bdd.support(u))  # type: ignore[attr-defined]
    return bdd.cube({name: values[name] for name in names})  # type: ignore[attr-defined]


FIREFIGHTING = ROOT / "golden" / "firefighting" / "firefighting.slugsin"


@pytest.fixture(params=["clusters", "a part per conjunct"])
def parts(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> None:
    """The checker's admissible pairs in its own clusters, and with each env_safety conjunct apart."""
    if request.param != "clusters":
        monkeypatch.setattr(checker_module, "CLUSTER_NODES", 1)


def test_dropping_a_move_is_caught(parts: None) -> None:
    spec = _slugsin(FIREFIGHTING, "robotics")
    encoding, roots, bits = _roots(spec)
    assert _checked(spec, encoding, roots, bits) == []
    bdd = encoding.bdd  # type: ignore[attr-defined]
    names = list(spec.inputs + spec.outputs + bits) + [primed(name) for name in spec.inputs]
    cell = _one_cell(bdd, roots["strategy"] & roots["invariant"], names)
    broken = dict(roots, strategy=roots["strategy"] & ~cell)
    assert "missing-successor" in _checked(spec, encoding, broken, bits)


def test_breaking_safety_is_caught(parts: None) -> None:
    spec = _slugsin(FIREFIGHTING, "robotics")
    encoding, roots, bits = _roots(spec)
    bdd = encoding.bdd  # type: ignore[attr-defined]
    sys_safety = bdd.true
    for part in encoding.sys_safety.parts:  # type: ignore[attr-defined]
        sys_safety &= part
    names = list(spec.inputs + spec.outputs + bits) + [primed(name) for name in spec.inputs]
    # a state and next input where some move breaks sys_safety: answer with that move instead
    moves = roots["strategy"] & roots["invariant"]
    cells = bdd.exist([primed(n) for n in spec.outputs + bits], moves) & bdd.exist(
        [primed(n) for n in spec.outputs], ~sys_safety
    )
    cell = _one_cell(bdd, cells, names)
    unsafe = _one_cell(bdd, cell & ~sys_safety, names + [primed(n) for n in spec.outputs])
    keep_goal = bdd.exist([primed(n) for n in spec.outputs], moves & cell)
    broken = dict(roots, strategy=(roots["strategy"] & ~cell) | (unsafe & keep_goal))
    assert "unsafe-transition" in _checked(spec, encoding, broken, bits)


def test_never_reaching_a_goal_is_caught(parts: None) -> None:
    """A spec whose goal the robot meets only by moving; a strategy that never moves misses it."""
    spec = read_slugsin("[INPUT]\nx\n[OUTPUT]\ny\n[SYS_LIVENESS]\ny\n", "tiny.slugsin")
    spec = dataclasses.replace(spec, initial="robotics")
    encoding, roots, bits = _roots(spec)
    assert _checked(spec, encoding, roots, bits) == []
    bdd = encoding.bdd  # type: ignore[attr-defined]
    lazy = bdd.exist([primed("y")], roots["strategy"]) & ~bdd.var(primed("y"))
    assert "goal-cycle" in _checked(spec, encoding, dict(roots, strategy=lazy), bits)


def test_missing_initial_states_and_nondeterminism_are_caught(parts: None) -> None:
    spec = _slugsin(FIREFIGHTING, "robotics")
    encoding, roots, bits = _roots(spec)
    bdd = encoding.bdd  # type: ignore[attr-defined]
    assert "initial-missing" in _checked(spec, encoding, dict(roots, init=bdd.false), bits)
    # every safe move that stays winning, at once: more than one move per input somewhere
    loose = bdd.exist([primed(n) for n in spec.outputs], roots["strategy"]) & roots["invariant"]
    sys_safety = bdd.true
    for part in encoding.sys_safety.parts:  # type: ignore[attr-defined]
        sys_safety &= part
    permissive = roots["strategy"] | (loose & sys_safety & encoding.prime(roots["invariant"]))  # type: ignore[attr-defined]
    assert "nondeterministic" in _checked(spec, encoding, dict(roots, strategy=permissive), bits)


# ---------------------------------------------------------------- the file and the CLI


def _hindsight(*args: str) -> Ran:
    return hindsight(*args, cwd=ROOT)


def _hindsight_seeded(*args: str, seed: str) -> subprocess.CompletedProcess[str]:
    """A process of its own under a hash seed: the file must not depend on it."""
    return hindsight_process(*args, cwd=ROOT, env=dict(os.environ, PYTHONHASHSEED=seed))


CINDERELLA = ROOT / "bench" / "slugs" / "cinderella_stepmother_n6c2_14_by_6.slugsin"


@pytest.mark.parametrize(
    "path",
    [FIREFIGHTING, pytest.param(CINDERELLA, marks=pytest.mark.slow)],  # sifting in the fixpoint: 3 s each
    ids=lambda path: path.stem,
)
def test_synth_symbolic_writes_the_same_bytes_and_verify_accepts_it(tmp_path: Path, path: Path) -> None:
    """The file's order is the fixpoint's own: it must not depend on the hash seed (nor the run)."""
    spec = str(path)
    name = f"{path.stem}.symbolic.json"
    texts = []
    for seed in ("1", "2"):
        out = tmp_path / seed
        result = _hindsight_seeded("synth", spec, "-o", str(out), "--symbolic", seed=seed)
        assert result.returncode == 0, result.stderr
        assert result.stdout == "realizable\n"
        assert sorted(p.name for p in out.iterdir()) == [name]
        texts.append((out / name).read_bytes())
    assert texts[0] == texts[1]
    checked = _hindsight("verify", str(tmp_path / "1" / name), spec)
    assert checked.returncode == 0, checked.stdout + checked.stderr
    assert checked.stdout.startswith("ok: symbolic strategy, ")


def test_verify_reports_a_broken_file(tmp_path: Path) -> None:
    strategy, _ = solve_symbolic(_slugsin(FIREFIGHTING, "robotics"))
    assert strategy is not None
    root = strategy.root("strategy")
    # the strategy's root replaced by FALSE: no move anywhere
    broken = dataclasses.replace(
        strategy, roots=tuple((n, 0 if n == "strategy" else k) for n, k in strategy.roots)
    )
    path = tmp_path / "broken.symbolic.json"
    path.write_text(emit_symbolic_json(broken), encoding="utf-8")
    result = _hindsight("verify", str(path), str(FIREFIGHTING))
    assert result.returncode == 1
    assert "[missing-successor]" in result.stdout
    assert root > 1
    path.write_text(emit_symbolic_json(strategy).replace('"version": 1', '"version": 7'), encoding="utf-8")
    result = _hindsight("verify", str(path), str(FIREFIGHTING))
    assert result.returncode == 2
    assert "'version' is 7" in result.stderr


def test_unrealizable_spec_with_symbolic_reports_as_usual(tmp_path: Path) -> None:
    path = ROOT / "golden" / "firefighting_unrealizable" / "firefighting_unrealizable.slugsin"
    result = _hindsight("synth", str(path), "-o", str(tmp_path / "out"), "--symbolic", "--no-explain")
    assert result.returncode == 1
    assert result.stdout == "unrealizable\n"


def test_symbolic_needs_an_output_directory(tmp_path: Path) -> None:
    for extra in ((), ("-o", str(tmp_path / "out"), "--only-realizability")):
        result = _hindsight("synth", str(FIREFIGHTING), "--symbolic", *extra)
        assert result.returncode == 2, result.stderr
        assert "--symbolic writes a strategy: it needs -o DIR" in result.stderr
        assert result.stdout == ""
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize(
    ("mutate", "message"),
    [
        (
            lambda text: text.replace('"complemented_edges": false', '"complemented_edges": true'),
            "complemented",
        ),
        (lambda text: text.replace('"format": "hindsight-symbolic-strategy"', '"format": "x"'), "'format'"),
        (lambda text: text.replace('"nodes": [\n    [', '"nodes": [\n    [9999', 1), "node 2 names variable"),
    ],
)
def test_reader_refuses_malformed_files(mutate: object, message: str) -> None:
    strategy, _ = solve_symbolic(_slugsin(FIREFIGHTING, "robotics"))
    assert strategy is not None
    text = mutate(emit_symbolic_json(strategy))  # type: ignore[operator]
    with pytest.raises(AutomatonFormatError, match=message):
        read_symbolic_json(text)


# ---------------------------------------------------------------- the admissible pairs in parts


def test_admissible_parts_agree_with_one_bdd(monkeypatch: pytest.MonkeyPatch) -> None:
    """What the checks ask of the pairs in parts is what they would ask of the pairs as one BDD."""
    monkeypatch.setattr(checker_module, "CLUSTER_NODES", 1)
    compared = split = 0
    for seed, spec in seeded_specs(93_000, 24):
        strategy, _ = solve_symbolic(spec)
        if strategy is None or len(spec.env_safety) < 2:
            continue
        checker = _Checker(strategy, spec)
        bdd, admissible = checker.bdd, checker.admissible
        split += len(admissible.parts) > 2  # two env_safety parts and the invariant
        whole = checker.invariant
        for conjunct in spec.env_safety:
            whole &= translate(bdd, conjunct.formula, {})
        pairs = checker.state_vars + checker.next_inputs
        unanswered = ~bdd.exist(list(checker.next_outputs), checker.moves)
        for u in (bdd.true, checker.init, unanswered, bdd.var(pairs[-1]), ~checker.sys_goals[0]):
            for names in (checker.next_inputs, checker.state_vars, pairs):
                assert admissible.exists(u, names) == bdd.exist(list(names), u & whole), seed
            assert admissible.meets(u) == (u & whole != bdd.false), seed
            if admissible.meets(u):
                values = admissible.witness(u, pairs)
                assert u & whole & bdd.cube(values) != bdd.false, seed
        assert admissible.conjunction(10**9) == whole, seed
        compared += 1
    assert compared >= 5 and split >= 3  # enough games had a strategy and env_safety in parts


def test_transitions_past_the_budget_are_not_counted(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    strategy, _ = solve_symbolic(_slugsin(FIREFIGHTING, "standard"))
    assert strategy is not None
    counted = verify_symbolic(strategy, _slugsin(FIREFIGHTING, "standard"))
    assert counted.ok and counted.transitions is not None and counted.transitions > 0
    path = tmp_path / "firefighting.symbolic.json"
    path.write_text(emit_symbolic_json(strategy), encoding="utf-8")
    monkeypatch.setattr(checker_module, "COUNT_NODES", 0)
    uncounted = verify_symbolic(strategy, _slugsin(FIREFIGHTING, "standard"))
    assert uncounted.ok and uncounted.transitions is None
    assert uncounted.reachable_states == counted.reachable_states
    result = _hindsight("verify", str(path), str(FIREFIGHTING))
    assert result.returncode == 0, result.stderr
    assert result.stdout == (
        f"ok: symbolic strategy, {counted.reachable_states} invariant states and their transitions (not"
        " counted: too many admissible inputs to list as one BDD) satisfy firefighting (standard semantics)\n"
    )


def test_the_checker_stops_at_the_solves_deadline() -> None:
    """synth --symbolic's limits reach the checker's own manager: past the deadline CUDD gives up there."""
    from hindsight.backends.solver.limits import LimitExceeded, Limits, Watch, run_watched

    spec = _slugsin(FIREFIGHTING, "standard")
    strategy, _ = solve_symbolic(spec)
    assert strategy is not None

    def late_check(watch: Watch) -> object:
        while time.monotonic() < (watch.deadline or 0.0):
            time.sleep(0.01)
        return verify_symbolic(strategy, spec, attach=watch.attach)

    with pytest.raises(LimitExceeded) as stopped:
        run_watched(Limits(timeout=0.05), None, late_check)
    assert stopped.value.limit == "timeout"
    assert verify_symbolic(strategy, spec).ok  # unbounded, the same check passes
