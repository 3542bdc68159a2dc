"""Differential tests: brute force (two algorithms) vs our solver vs omega vs gr1py, strategies verified.

Random games come from tests/games.py by seed. Each game is solved by the brute force's nested fixpoint
and its parity reduction (they must agree on every state), by `backends.solver` (same verdict, and its
strategy must pass the verifier), and on the subsets they can express by omega (state goals) and gr1py
(state goals, standard initial semantics, an environment that always has a move). The games run in a
pool of worker processes; `make fuzz` runs ten times as many.
"""

from __future__ import annotations

import contextlib
import io
import multiprocessing
import os
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import assert_never

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hindsight.backends import solver
from hindsight.backends.verifier import verify
from hindsight.compiler import gr1
from hindsight.compiler.pipeline import compile_source
from hindsight.compiler.source import Source
from tests import bruteforce
from tests.games import Shape, random_formula, random_spec, seeded_choice, specs

BULK_SEED, GR1PY_SEED = 1_000_000, 2_000_000
GR1PY_SHAPE = Shape(max_inputs=2, max_outputs=2, primed_liveness=False, semantics=("standard",))

# ---------------------------------------------------------------- other solvers' input languages


def omega_text(node: gr1.Formula, primed: bool = False) -> str:
    """Print a formula in omega's TLA+-like syntax, primes on the variables."""
    match node:
        case gr1.Const(value):
            return "TRUE" if value else "FALSE"
        case gr1.Var(name):
            return f"{name}'" if primed else name
        case gr1.Next(arg):
            return omega_text(arg, True)
        case gr1.Not(arg):
            return f"(~ {omega_text(arg, primed)})"
        case gr1.And(args):
            return "(" + r" /\ ".join(omega_text(arg, primed) for arg in args) + ")" if args else "TRUE"
        case gr1.Or(args):
            return "(" + r" \/ ".join(omega_text(arg, primed) for arg in args) + ")" if args else "FALSE"
        case gr1.Implies(left, right):
            return f"({omega_text(left, primed)} => {omega_text(right, primed)})"
        case gr1.Iff(left, right):
            return f"({omega_text(left, primed)} <=> {omega_text(right, primed)})"
        case gr1.Stay():
            raise ValueError("STAY has no omega spelling")
        case _:
            assert_never(node)


def omega_realizable(spec: gr1.Spec) -> bool:
    """Decide a spec with omega's GR(1) (Streett) game: Mealy, env first, both initial semantics.

    omega's `moore=False, plus_one=False` is cpre = forall x'. exists y'. EnvNext => (SysNext & Z'),
    our turn order. Robotics semantics is omega's `\\A \\A` with env_init & sys_init as the env's init;
    standard is `\\A \\E`. An env goal A becomes the persistence set `<>[] ~A` that excuses the system.
    """
    from omega.games import gr1 as omega_gr1
    from omega.symbolic import temporal

    def conj(part: Sequence[gr1.Conjunct]) -> str:
        return omega_text(gr1.conj(c.formula for c in part))

    aut = temporal.Automaton()
    aut.declare_variables(**{name: "bool" for name in spec.inputs + spec.outputs})
    aut.varlist = {"env": list(spec.inputs), "sys": list(spec.outputs)}
    aut.prime_varlists()
    match spec.initial:
        case "robotics":
            aut.init["env"] = conj(spec.env_init + spec.sys_init)
            aut.init["sys"] = "TRUE"
            aut.qinit = r"\A \A"
        case "standard":
            aut.init["env"] = conj(spec.env_init)
            aut.init["sys"] = conj(spec.sys_init)
            aut.qinit = r"\A \E"
    aut.action["env"] = conj(spec.env_safety)
    aut.action["sys"] = conj(spec.sys_safety)
    aut.win["<>[]"] = [aut.add_expr(f"~ {omega_text(c.formula)}") for c in spec.env_liveness] or [aut.false]
    aut.win["[]<>"] = [aut.add_expr(omega_text(c.formula)) for c in spec.sys_liveness] or [aut.true]
    aut.moore = False
    aut.plus_one = False
    z, _, _ = omega_gr1.solve_streett_game(aut)
    with contextlib.redirect_stdout(io.StringIO()):  # omega prints why it is unrealizable
        return bool(omega_gr1.is_realizable(z, aut))


def gr1c_text(node: gr1.Formula, primed: bool = False) -> str:
    """Print a formula in gr1c's syntax, fully parenthesized, with only !, &, | (gr1py's parser has no
    precedence for -> and <->)."""
    match node:
        case gr1.Const(value):
            return "True" if value else "False"
        case gr1.Var(name):
            return f"{name}'" if primed else name
        case gr1.Next(arg):
            return gr1c_text(arg, True)
        case gr1.Not(arg):
            return f"(!{gr1c_text(arg, primed)})"
        case gr1.And(args):
            return "(" + " & ".join(gr1c_text(arg, primed) for arg in args) + ")" if args else "True"
        case gr1.Or(args):
            return "(" + " | ".join(gr1c_text(arg, primed) for arg in args) + ")" if args else "False"
        case gr1.Implies(left, right):
            return f"((!{gr1c_text(left, primed)}) | {gr1c_text(right, primed)})"
        case gr1.Iff(left, right):
            first, second = gr1c_text(left, primed), gr1c_text(right, primed)
            return f"(({first} & {second}) | ((!{first}) & (!{second})))"
        case gr1.Stay():
            raise ValueError("STAY has no gr1c spelling")
        case _:
            assert_never(node)


def gr1c_spec(spec: gr1.Spec) -> str:
    """Print a spec in gr1c's input format (the one gr1py reads)."""

    def section(header: str, part: Sequence[gr1.Conjunct], operator: str) -> str:
        return f"{header} " + " & ".join(f"{operator}{gr1c_text(c.formula)}" for c in part) + ";"

    return "\n".join(
        [
            "ENV: " + " ".join(spec.inputs) + ";",
            "SYS: " + " ".join(spec.outputs) + ";",
            section("ENVINIT:", spec.env_init, ""),
            section("ENVTRANS:", spec.env_safety, "[]"),
            section("ENVGOAL:", spec.env_liveness, "[]<>"),
            section("SYSINIT:", spec.sys_init, ""),
            section("SYSTRANS:", spec.sys_safety, "[]"),
            section("SYSGOAL:", spec.sys_liveness, "[]<>"),
        ]
    )


def gr1py_realizable(spec: gr1.Spec) -> bool:
    """Decide a spec with gr1py (standard initial semantics only; goals over states)."""
    from gr1py.cli import loads
    from gr1py.solve import check_realizable

    system, expressions = loads(gr1c_spec(spec))
    return bool(check_realizable(system, expressions))


def gr1py_can_say(spec: gr1.Spec, game: bruteforce.Game) -> bool:
    """Say whether gr1py decides this game as we do.

    gr1py supports only standard semantics and goals over states, and its predecessor breaks when the
    environment has no move (a stale loop flag), so only games where it always has one are compared.
    """
    return spec.initial == "standard" and not _primed_liveness(spec) and all(game.moves)


def _primed_liveness(spec: gr1.Spec) -> bool:
    return any(primed for c in spec.env_liveness + spec.sys_liveness for _, primed in gr1.atoms(c.formula))


# ---------------------------------------------------------------- one game, every solver


@dataclass(frozen=True, slots=True)
class Outcome:
    seed: int
    initial: gr1.Initial
    primed_liveness: bool
    states: int
    brute: bool
    fixpoint_agrees: bool
    brute_problems: tuple[str, ...]
    ours: bool
    ours_problems: tuple[str, ...]
    omega: bool | None  # None: not compared
    gr1py: bool | None
    seconds: dict[str, float]


@dataclass(frozen=True, slots=True)
class Job:
    seed: int
    shape: Shape
    omega: bool
    gr1py: bool


def run_game(job: Job) -> Outcome:
    """Solve one seeded game with every solver asked for and verify every strategy."""
    spec = random_spec(seeded_choice(job.seed), job.shape)
    seconds: dict[str, float] = {}
    started = time.perf_counter()
    game = bruteforce.build_game(spec)
    solution = bruteforce.solve(spec)
    seconds["brute"] = time.perf_counter() - started
    fixpoint_agrees = bruteforce.winning_fixpoint(game) == solution.winning
    brute_problems = _problems(solution.automaton, spec)
    started = time.perf_counter()
    result = solver.solve(spec)
    seconds["ours"] = time.perf_counter() - started
    ours = isinstance(result, solver.Realizable)
    ours_problems = _problems(result.automaton if isinstance(result, solver.Realizable) else None, spec)
    omega = gr1py = None
    if job.omega and not _primed_liveness(spec):
        started = time.perf_counter()
        omega = omega_realizable(spec)
        seconds["omega"] = time.perf_counter() - started
    if job.gr1py and gr1py_can_say(spec, game):
        started = time.perf_counter()
        gr1py = gr1py_realizable(spec)
        seconds["gr1py"] = time.perf_counter() - started
    return Outcome(
        job.seed,
        spec.initial,
        _primed_liveness(spec),
        len(game.states),
        solution.realizable,
        fixpoint_agrees,
        brute_problems,
        ours,
        ours_problems,
        omega,
        gr1py,
        seconds,
    )


def _problems(automaton: object, spec: gr1.Spec) -> tuple[str, ...]:
    from hindsight.backends.automaton import Automaton

    if not isinstance(automaton, Automaton):
        return ()
    return tuple(str(problem) for problem in verify(automaton, spec).problems[:3])


def run_all(jobs: Iterable[Job]) -> list[Outcome]:
    """Run jobs on every core (fork: the workers inherit the imported modules)."""
    jobs = list(jobs)
    workers = min(len(jobs), os.cpu_count() or 1)
    if workers <= 1:
        return [run_game(job) for job in jobs]
    with multiprocessing.get_context("fork").Pool(workers) as pool:
        return pool.map(run_game, jobs, chunksize=10)


def bulk_jobs(count: int, omega: int) -> list[Job]:
    """Return `count` games of the general shape; omega decides the first `omega` with state goals."""
    return [Job(BULK_SEED + offset, Shape(), offset < omega * 3 // 2, False) for offset in range(count)]


def gr1py_jobs(count: int) -> list[Job]:
    return [Job(GR1PY_SEED + offset, GR1PY_SHAPE, False, True) for offset in range(count)]


# ---------------------------------------------------------------- assertions over a run


def check_outcomes(outcomes: Sequence[Outcome], *, omega_at_least: int, gr1py_at_least: int) -> None:
    """Assert zero disagreements and zero verifier problems, and that the games were not trivial."""
    assert all(o.fixpoint_agrees for o in outcomes), [o.seed for o in outcomes if not o.fixpoint_agrees]
    assert [(o.seed, o.brute_problems) for o in outcomes if o.brute_problems] == []
    assert [(o.seed, o.brute, o.ours) for o in outcomes if o.brute != o.ours] == []
    assert [(o.seed, o.ours_problems) for o in outcomes if o.ours_problems] == []
    assert [o.seed for o in outcomes if o.omega is not None and o.omega != o.brute] == []
    assert [o.seed for o in outcomes if o.gr1py is not None and o.gr1py != o.brute] == []
    assert sum(o.omega is not None for o in outcomes) >= omega_at_least
    assert sum(o.gr1py is not None for o in outcomes) >= gr1py_at_least


def summarize(outcomes: Sequence[Outcome]) -> str:
    """One line per solver: games compared, realizable share, total seconds (for docs/verification.md)."""
    lines = []
    for name, compared in (
        ("brute", list(outcomes)),
        ("ours", list(outcomes)),
        ("omega", [o for o in outcomes if o.omega is not None]),
        ("gr1py", [o for o in outcomes if o.gr1py is not None]),
    ):
        realizable = sum(o.brute for o in compared)
        total = sum(o.seconds.get(name, 0.0) for o in compared)
        lines.append(f"{name}: {len(compared)} games, {realizable} realizable, {total:.1f} s")
    return "\n".join(lines)


def test_every_solver_agrees_on_random_games() -> None:
    outcomes = run_all(bulk_jobs(150, omega=60) + gr1py_jobs(30))
    check_outcomes(outcomes, omega_at_least=45, gr1py_at_least=12)
    bulk = outcomes[:150]
    realizable = sum(o.brute for o in bulk)
    assert 36 <= realizable <= 114, realizable  # both verdicts are well represented
    assert {o.initial for o in bulk if o.brute} == {"robotics", "standard"}
    assert sum(o.primed_liveness for o in bulk) >= 30
    print(summarize(outcomes))


@pytest.mark.fuzz
def test_every_solver_agrees_on_ten_thousand_random_games() -> None:
    outcomes = run_all(bulk_jobs(10_000, omega=3_000) + gr1py_jobs(1_500))
    check_outcomes(outcomes, omega_at_least=3_000, gr1py_at_least=600)
    print(summarize(outcomes))


# ---------------------------------------------------------------- hypothesis and known games


@settings(max_examples=60, deadline=None)
@given(
    specs(Shape(max_inputs=2, max_outputs=3)),
    st.booleans(),
    st.booleans(),
    st.booleans(),
    st.sampled_from((None, True, False)),
)
def test_brute_force_and_our_solver_agree_on_hypothesis_games(
    spec: gr1.Spec, reorder: bool, recycle: bool, early_exit: bool, ordered: bool | None
) -> None:
    game = bruteforce.build_game(spec)
    solution = bruteforce.solve(spec)
    assert bruteforce.winning_fixpoint(game) == solution.winning
    result = solver.solve(spec)
    assert isinstance(result, solver.Realizable) == solution.realizable
    # the solver's options change how it computes, never what it decides
    decided = solver.solve(
        spec,
        strategy=False,
        reorder=reorder,
        recycle=recycle,
        early_exit=early_exit,
        ordered_conjuncts=ordered,
    )
    assert isinstance(decided, solver.Realizable) == solution.realizable
    for automaton in (
        solution.automaton,
        result.automaton if isinstance(result, solver.Realizable) else None,
    ):
        if automaton is not None:
            assert verify(automaton, spec).ok


@settings(max_examples=300, deadline=None)
@given(st.integers(0, 2**32))
def test_compiled_formulas_mean_what_evaluate_says(seed: int) -> None:
    choose = seeded_choice(seed)
    names = ("a", "b", "c")
    atoms = [gr1.Var(n) for n in names] + [gr1.Next(gr1.Var(n)) for n in names]
    formula = random_formula(choose, atoms, 4)
    compiled = bruteforce.compile_formula(formula, names)
    for code in range(64):
        now = tuple(bool(code >> k & 1) for k in range(3))
        after = tuple(bool(code >> k & 1) for k in range(3, 6))
        assert compiled(now, after) == gr1.evaluate(
            formula, dict(zip(names, now, strict=True)), dict(zip(names, after, strict=True))
        )


def known(outputs: Sequence[str], **parts: list[gr1.Formula]) -> gr1.Spec:
    variables = (gr1.Variable("x", "sensor"), *(gr1.Variable(name, "action") for name in outputs))
    conjuncts = {
        name: tuple(gr1.Conjunct(f, gr1.Provenance("gr1")) for f in fs) for name, fs in parts.items()
    }
    return gr1.Spec(variables, **conjuncts)  # type: ignore[arg-type]


x, y = gr1.Var("x"), gr1.Var("y")
KNOWN: list[tuple[str, gr1.Spec, bool]] = [
    (
        "y follows x, goal y under assumption x",
        known(["y"], sys_safety=[gr1.Iff(gr1.Next(y), gr1.Next(x))], env_liveness=[x], sys_liveness=[y]),
        True,
    ),
    (
        "y follows x, goals y and !y: env holds x",
        known(["y"], sys_safety=[gr1.Iff(gr1.Next(y), gr1.Next(x))], sys_liveness=[y, gr1.Not(y)]),
        False,
    ),
    (
        "...unless env must alternate x",
        known(
            ["y"],
            sys_safety=[gr1.Iff(gr1.Next(y), gr1.Next(x))],
            env_liveness=[x, gr1.Not(x)],
            sys_liveness=[y, gr1.Not(y)],
        ),
        True,
    ),
    ("stuck environment: sys wins", known(["y"], env_safety=[gr1.FALSE], sys_liveness=[gr1.FALSE]), True),
    ("stuck system: sys loses", known(["y"], sys_safety=[gr1.FALSE]), False),
    ("transition goal: switch y on", known(["y"], sys_liveness=[gr1.And((gr1.Not(y), gr1.Next(y)))]), True),
    (
        "transition goal against y' <-> x",
        known(["y"], sys_safety=[gr1.Iff(gr1.Next(y), x)], sys_liveness=[gr1.And((gr1.Not(y), gr1.Next(y)))]),
        False,
    ),
    (
        "transition assumption excuses it",
        known(
            ["y"],
            sys_safety=[gr1.Iff(gr1.Next(y), x)],
            env_liveness=[gr1.And((gr1.Not(x), gr1.Next(x)))],
            sys_liveness=[gr1.And((gr1.Not(y), gr1.Next(y)))],
        ),
        True,
    ),
]


@pytest.mark.parametrize(("name", "spec", "realizable"), KNOWN, ids=[k[0] for k in KNOWN])
def test_brute_force_knows_small_games(name: str, spec: gr1.Spec, realizable: bool) -> None:
    solution = bruteforce.solve(spec)
    assert solution.realizable == realizable
    assert bruteforce.winning_fixpoint(bruteforce.build_game(spec)) == solution.winning
    if solution.automaton is not None:
        assert verify(solution.automaton, spec).ok


def test_robotics_semantics_is_stricter_than_standard() -> None:
    # the robot may not choose y initially under robotics semantics: y must equal x from the start
    spec = known(["y"], sys_safety=[gr1.Iff(gr1.Next(y), gr1.Next(x))], sys_liveness=[gr1.Iff(x, y)])
    standard = bruteforce.solve(
        gr1.Spec(
            spec.variables, sys_safety=spec.sys_safety, sys_liveness=spec.sys_liveness, initial="standard"
        )
    )
    assert bruteforce.solve(spec).realizable and standard.realizable
    bad = known(
        ["y"],
        sys_safety=[gr1.Iff(gr1.Next(y), y)],
        sys_liveness=[gr1.Iff(x, y)],
        env_safety=[gr1.Iff(gr1.Next(x), x)],
    )
    assert not bruteforce.solve(bad).realizable
    assert bruteforce.solve(
        gr1.Spec(
            bad.variables,
            env_safety=bad.env_safety,
            sys_safety=bad.sys_safety,
            sys_liveness=bad.sys_liveness,
            initial="standard",
        )
    ).realizable


# ---------------------------------------------------------------- the missions in specs/

SPECS = Path(__file__).parent.parent / "specs"
# specs/ltlmop/ holds LTLMoP projects, not missions: tests/test_ltlmop_*.py solve them through the importer
MISSIONS = sorted(
    path for path in SPECS.rglob("*.spec") if not {"errors", "ltlmop"} & set(path.relative_to(SPECS).parts)
)
BRUTE_FORCE_LIMIT = 8  # variables; beyond this the explicit game takes too long for make test


@pytest.mark.parametrize("path", MISSIONS, ids=[str(p.relative_to(SPECS)) for p in MISSIONS])
def test_our_strategies_for_the_example_missions_verify(path: Path) -> None:
    spec = compile_source(Source(str(path), path.read_text(encoding="utf-8"))).spec
    result = solver.solve(spec)
    if isinstance(result, solver.Realizable):
        assert result.automaton is not None
        verdict = verify(result.automaton, spec)
        assert verdict.ok, [str(problem) for problem in verdict.problems[:3]]
    if len(spec.variables) <= BRUTE_FORCE_LIMIT:
        solution = bruteforce.solve(spec)
        assert solution.realizable == isinstance(result, solver.Realizable)
        if solution.automaton is not None:
            assert verify(solution.automaton, spec).ok
