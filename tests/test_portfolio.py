"""The solver portfolio (backends/solver/portfolio.py): the same verdicts, and no process left behind.

Two configurations race in forked children; these tests force the race on small specs (`small_spec=0`,
`head_start=0`: both children start at once) and check the verdicts and automata against the plain
solver, then that no child outlives a normal finish, a timeout, SIGTERM or SIGKILL to the coordinator,
and that nothing is written when a limit stops the race.
"""

from __future__ import annotations

import itertools
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from hindsight import backends
from hindsight.backends.slugsin import read_slugsin
from hindsight.backends.solver import LimitExceeded, Limits, Progress, Realizable
from hindsight.backends.solver.portfolio import SMALL_SPEC, solve_portfolio
from hindsight.cli import main
from hindsight.synth_command import LIMIT, USAGE
from tests.games import seeded_specs
from tests.test_solver_cli import exponential_slugsin

ROOT = Path(__file__).resolve().parent.parent
SLUGS = ROOT / "bench" / "slugs"
FIREFIGHTING = ROOT / "golden" / "firefighting" / "firefighting.slugsin"

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="fork and /proc (Linux)")


def read(path: Path) -> backends.solver.gr1.Spec:
    return read_slugsin(path.read_text(), str(path))


def children_of(pid: int) -> set[int]:
    """Return the live (not zombie) processes whose parent is `pid`, from /proc."""
    found = set()
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            stat = Path(f"/proc/{entry}/stat").read_text()
        except OSError:
            continue
        state, parent = stat.rsplit(")", 1)[1].split()[:2]
        if int(parent) == pid and state != "Z":
            found.add(int(entry))
    return found


def alive(pid: int) -> bool:
    """Return whether `pid` is a running process (a zombie, waiting for a reaper, is not)."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat.rsplit(")", 1)[1].split()[0] != "Z"


def wait_until(condition: object, seconds: float) -> bool:
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        if condition():  # type: ignore[operator]
            return True
        time.sleep(0.02)
    return bool(condition())  # type: ignore[operator]


@pytest.mark.parametrize("strategy", [False, True])
@pytest.mark.parametrize("name", ["firefighting", "unrealizable1", "two_customer_waiter"])
def test_the_race_gives_the_plain_solvers_verdict_and_automaton(name: str, strategy: bool) -> None:
    if name == "two_customer_waiter" and strategy:
        pytest.skip("its strategy takes seconds (6,824 states)")
    path = FIREFIGHTING if name == "firefighting" else SLUGS / f"{name}.slugsin"
    spec = read(path)
    plain = backends.solver.solve(spec, strategy=strategy)
    raced = solve_portfolio(spec, strategy=strategy, head_start=0.0, small_spec=0, idle_cores=0.0)
    assert type(raced) is type(plain)
    if isinstance(plain, Realizable):
        assert raced.automaton == plain.automaton  # type: ignore[union-attr]
    else:
        assert raced.reason == plain.reason  # type: ignore[union-attr]
    assert children_of(os.getpid()) == set()


def test_random_games_agree_with_the_plain_solver() -> None:
    for seed, spec in seeded_specs(90, 8):
        plain = backends.solver.solve(spec)
        raced = solve_portfolio(spec, head_start=0.0, small_spec=0, idle_cores=0.0)
        assert type(raced) is type(plain), seed
        if isinstance(plain, Realizable):
            assert raced.automaton == plain.automaton, seed  # type: ignore[union-attr]
    assert children_of(os.getpid()) == set()


FORKS: list[int] = []  # fork() calls while a test listens (os.register_at_fork cannot be undone)
LISTENING: list[bool] = []
os.register_at_fork(before=lambda: FORKS.append(1) if LISTENING else None)


def test_a_small_spec_is_solved_in_this_process() -> None:
    spec = read(FIREFIGHTING)
    assert len(spec.variables) <= SMALL_SPEC
    LISTENING.append(True)
    try:
        assert isinstance(solve_portfolio(spec, strategy=False), Realizable)
        assert FORKS == []
        assert isinstance(solve_portfolio(spec, strategy=False, small_spec=0), Realizable)
        assert FORKS == [1]  # one child: the verdict came within the head start
    finally:
        LISTENING.clear()
        FORKS.clear()


def test_a_timeout_ends_both_children_and_says_how_far(tmp_path: Path) -> None:
    spec = read_slugsin(exponential_slugsin(18), "big")  # minutes of encoding for both orders
    started = time.monotonic()
    with pytest.raises(LimitExceeded) as stopped:
        solve_portfolio(spec, strategy=False, limits=Limits(timeout=0.6), head_start=0.2, idle_cores=0.0)
    assert time.monotonic() - started < 0.6 + 1.5
    assert stopped.value.limit == "timeout" and stopped.value.bound == 0.6
    assert str(stopped.value).startswith("stopped at the timeout of 0.6 s: ")
    assert "while encoding the spec" in str(stopped.value)
    assert children_of(os.getpid()) == set()


def test_the_second_configuration_waits_for_an_idle_processor() -> None:
    spec = read(FIREFIGHTING)
    LISTENING.append(True)
    try:
        solve_portfolio(
            spec, strategy=False, head_start=0.0, small_spec=0, idle_cores=len(os.sched_getaffinity(0)) + 1
        )
        assert FORKS == [1]  # never that many processors idle: B never started
    finally:
        LISTENING.clear()
        FORKS.clear()


def test_the_status_line_follows_the_configuration_ahead() -> None:
    spec = read(FIREFIGHTING)
    seen: list[Progress] = []
    solve_portfolio(spec, strategy=False, head_start=0.0, small_spec=0, idle_cores=0.0, progress=seen.append)
    assert seen, "no progress came up the pipes"
    assert all(later.elapsed >= earlier.elapsed for earlier, later in itertools.pairwise(seen))
    cpre = [progress.cpre_calls for progress in seen if progress.phase == "fixpoint"]
    assert cpre == sorted(cpre)  # the furthest of the two, so it never goes back


def test_a_memory_bound_holds_for_both_children_together() -> None:
    from hindsight.backends.solver.limits import MB, resident_bytes

    spec = read_slugsin(exponential_slugsin(24), "big")  # 2^24 nodes: about 600 MB
    bound = resident_bytes() // MB + 2  # each child gets CUDD's floor of 8 MB
    with pytest.raises(LimitExceeded) as stopped:
        solve_portfolio(spec, strategy=False, limits=Limits(max_memory=bound), head_start=0.0, idle_cores=0.0)
    assert stopped.value.limit == "memory" and stopped.value.bound == bound
    assert str(stopped.value).startswith(f"stopped at the memory limit of {bound} MB: ")
    assert children_of(os.getpid()) == set()


def padded_firefighting(extra: int) -> str:
    """firefighting.slugsin with `extra` more outputs, each false at the start and false for ever."""
    text = FIREFIGHTING.read_text()
    names = [f"pad{i}" for i in range(extra)]
    text = text.replace("[OUTPUT]\n", "[OUTPUT]\n" + "".join(f"{name}\n" for name in names), 1)
    text = text.replace("[SYS_INIT]\n", "[SYS_INIT]\n" + "".join(f"! {name}\n" for name in names), 1)
    return text.replace("[SYS_TRANS]\n", "[SYS_TRANS]\n" + "".join(f"! {name}'\n" for name in names), 1)


def test_a_raced_synthesis_writes_the_same_files(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from hindsight.backends.solver import portfolio

    path = tmp_path / "padded.slugsin"
    path.write_text(padded_firefighting(SMALL_SPEC))
    assert len(read(path).variables) > SMALL_SPEC
    monkeypatch.setattr(portfolio, "HEAD_START", 0.0)
    monkeypatch.setattr(portfolio, "IDLE_CORES", 0.0)  # both configurations run
    outputs = []
    for choice in ("--portfolio", "--no-portfolio"):
        out = tmp_path / choice.strip("-")
        assert main(["synth", str(path), "-o", str(out), choice]) == 0
        outputs.append({file.name: file.read_bytes() for file in sorted(out.iterdir())})
    assert capsys.readouterr().out == "realizable\nrealizable\n"
    assert outputs[0] == outputs[1] and "padded.json" in outputs[0]
    assert children_of(os.getpid()) == set()


def test_nothing_is_written_at_a_limit(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    big = tmp_path / "big.slugsin"
    big.write_text(exponential_slugsin(18))
    out = tmp_path / "out"
    assert main(["synth", str(big), "-o", str(out), "--portfolio", "--timeout", "0.5"]) == LIMIT
    captured = capsys.readouterr()
    (line,) = captured.err.splitlines()
    assert captured.out == "" and line.startswith("hindsight synth: stopped at the timeout of 0.5 s: ")
    assert not out.exists()
    assert children_of(os.getpid()) == set()


def test_a_chosen_order_and_the_portfolio_contradict(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["synth", str(FIREFIGHTING), "--declared-order", "--portfolio"]) == USAGE
    assert "--portfolio races two" in capsys.readouterr().err


# `hindsight synth --portfolio` as a real command line (its SIGTERM handler included), with the second
# configuration started at 0.1 s whether or not a processor is idle (the test machine is busy)
_COMMAND_LINE = """
import sys
from hindsight.backends.solver import portfolio
portfolio.HEAD_START, portfolio.IDLE_CORES = 0.1, 0.0
from hindsight.cli import main
sys.argv = ["hindsight", "synth", sys.argv[1], "--only-realizability", "--portfolio"]
raise SystemExit(main())
"""


def _coordinator(big: Path) -> tuple[subprocess.Popen[str], set[int]]:
    """Start `hindsight synth --portfolio` on a long spec; return it once both children run."""
    process = subprocess.Popen(
        [sys.executable, "-c", _COMMAND_LINE, str(big)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=ROOT,
    )
    assert wait_until(lambda: len(children_of(process.pid)) == 2, 4.0), "the second child never started"
    return process, children_of(process.pid)


def test_sigterm_to_the_coordinator_ends_both_children(tmp_path: Path) -> None:
    big = tmp_path / "big.slugsin"
    big.write_text(exponential_slugsin(18))
    process, children = _coordinator(big)
    process.send_signal(signal.SIGTERM)
    _, err = process.communicate(timeout=5)
    assert process.returncode == 130 and err == "hindsight: interrupted\n"  # as without the portfolio
    assert not any(alive(pid) for pid in children)


def test_sigkill_to_the_coordinator_leaves_no_orphan(tmp_path: Path) -> None:
    big = tmp_path / "big.slugsin"
    big.write_text(exponential_slugsin(18))
    process, children = _coordinator(big)
    process.kill()
    process.wait(timeout=5)
    assert wait_until(lambda: not any(alive(pid) for pid in children), 2.0)  # PR_SET_PDEATHSIG
