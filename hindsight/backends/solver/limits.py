"""Limits and progress for one solve: a wall-clock timeout, a memory bound, a state budget, and what the
solve has done.

In: `Limits` (seconds, MB, states; None is no limit) and an optional callback taking a `Progress` snapshot.
Out: a `Watch` that the encoding, the fixpoint and the strategy extraction tick as they go; it calls
the callback, and raises `LimitExceeded` (which limit, and the last `Progress`) once a limit is passed.

`max_memory` bounds the resident memory of the whole solving process, while it solves: a solve that
starts above it stops at once, every tick compares the process's resident memory with it, and CUDD
gets the rest of it (the bound minus what the process holds when the manager is made) as its own hard
limit (`Cudd_SetMaxMemory`, through dd's `configure`), so that a single CUDD operation cannot pass it
between two ticks. Without `--max-memory` CUDD still gets a bound (most of the memory available when
the solve starts), so that the solve stops with a message instead of being killed by the kernel.

`max_states` bounds the explicit strategy extraction: it stops as soon as the number of states found
passes the budget (compared at every new state, not only every `STATE_CHECK`).
There is no default budget: the memory bound already stops an extraction that outgrows the machine
(docs/decisions/0109-no-default-state-budget.md).

Inside CUDD a single operation can run for minutes, so the timeout reaches into it too (`capi.py`): a
termination callback CUDD polls while it allocates nodes and while it reorders makes the operation give
up (dd then raises on the NULL result), and `Watch.stopped` turns that into `LimitExceeded`. Where capi
cannot reach the manager, the solve runs in a child process that `supervised.py` kills at the deadline
or past the memory bound.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any, Literal, TypeVar

from hindsight.backends.solver import capi

MB = 2**20
STATE_CHECK = 256  # strategy states between two looks at the clock and the resident memory
AVAILABLE_SHARE = 0.9  # without --max-memory, CUDD may use this share of the memory available at the start


@dataclass(frozen=True, slots=True)
class Limits:
    """The bounds of one solve: wall-clock seconds, megabytes and strategy states (None: unbounded)."""

    timeout: float | None = None  # wall-clock seconds for the whole solve
    max_memory: int | None = None  # MB of resident memory for the whole process while it solves
    max_states: int | None = None  # states of the explicit strategy (the extraction stops past it)


@dataclass(frozen=True, slots=True)
class Progress:
    """How far a solve got. `goal` is 0-based; `states` counts the strategy states found so far."""

    phase: Literal["encoding", "fixpoint", "strategy"]
    elapsed: float  # seconds since the solve started
    z_iteration: int = 0
    goal: int = 0
    goals: int = 0
    cpre_calls: int = 0
    live_nodes: int = 0
    states: int = 0

    def describe(self) -> str:
        """Return a short English account, as the limit message and the status line show it."""
        parts = [f"{self.elapsed:.1f} s"]
        if self.phase == "encoding":
            parts.append("while encoding the spec")
        else:
            parts.append(f"Z iteration {self.z_iteration}, goal {self.goal} of 0-{self.goals - 1}")
            parts.append(f"{self.cpre_calls} cpre calls")
        if self.phase == "strategy":
            parts.append(f"extracting the strategy: {self.states} states found")
        parts.append(f"{self.live_nodes:,} live BDD nodes")
        return ", ".join(parts)


Limit = Literal["timeout", "memory", "states"]


class LimitExceeded(Exception):
    """The solve passed a limit; nothing was returned. `limit` is "timeout", "memory" or "states".

    Past "timeout" or "memory" nothing was decided; past "states" the spec is realizable (the explicit
    extraction runs only then) and its automaton has more states than the budget."""

    def __init__(self, limit: Limit, bound: float, progress: Progress, detail: str = "") -> None:
        self.limit, self.bound, self.progress = limit, bound, progress
        if limit == "states":
            super().__init__(
                f"stopped at the state budget of {bound:,.0f} states: the spec is realizable, and its"
                f" automaton has more states ({progress.states:,} found in {progress.elapsed:.1f} s):"
                " raise --max-states, or write the strategy as BDDs: synth --ranks (the fixpoint's"
                " iterates) or synth --symbolic (the moves)"
            )
            return
        what = f"the timeout of {bound:g} s" if limit == "timeout" else f"the memory limit of {bound:g} MB"
        super().__init__(f"stopped at {what}: {detail or progress.describe()}")


ProgressCallback = Callable[[Progress], None]


class Watch:
    """One solve's clock, memory bound and progress reports (see the module docstring)."""

    def __init__(self, limits: Limits | None = None, progress: ProgressCallback | None = None) -> None:
        self.limits = limits or Limits()
        self.callback = progress
        self.started = time.monotonic()
        self.deadline = None if self.limits.timeout is None else self.started + self.limits.timeout
        self.snapshot = Progress("encoding", 0.0)
        self.bdd: Any = None
        self.process_bound: int | None = None  # bytes the whole process may hold (set by `attach`)
        self.states_seen = -STATE_CHECK  # the first state found is reported

    # ------------------------------------------------------------ the manager

    def attach(self, bdd: Any) -> None:
        """Give the limits to a fresh manager (CUDD's memory bound and termination callback).

        A manager attached before (the solver's, when the symbolic checker's follows) loses its deadline:
        the limits watch one manager at a time."""
        if self.bdd is not None and self.bdd is not bdd:
            self.detach()
        self.bdd = bdd
        budget = self._cudd_budget()
        if budget is not None:
            capi.set_max_memory(bdd, budget)
            if self.limits.max_memory is not None:
                self.process_bound = self.limits.max_memory * MB
            else:
                self.process_bound = budget + resident_bytes()
        if self.deadline is not None:
            capi.set_deadline(bdd, self.deadline)

    def detach(self) -> None:
        """Take the deadline off the manager (CUDD must not give up on the caller's later operations)."""
        if self.bdd is not None and self.deadline is not None:
            capi.set_deadline(self.bdd, None)

    def _cudd_budget(self) -> int | None:
        """Return the bytes CUDD may use: the bound minus what the process holds already."""
        resident = resident_bytes()
        if self.limits.max_memory is not None:
            return max(self.limits.max_memory * MB - resident, 8 * MB)
        available = available_bytes()
        return None if available is None else int(available * AVAILABLE_SHARE)

    # ------------------------------------------------------------ ticks

    def fixpoint(self, z_iteration: int, goal: int, goals: int, cpre_calls: int) -> None:
        """Note one step of the fixpoint, report it, and stop if a limit is passed."""
        self.snapshot = Progress(
            "fixpoint", self._elapsed(), z_iteration, goal, goals, cpre_calls, self._watched_nodes()
        )
        self._check()

    def strategy(self, states: int) -> None:
        """Note the strategy states found so far: stop past the state budget (compared at every call), and
        look at the clock and the memory every `STATE_CHECK` states."""
        budget = self.limits.max_states
        if budget is not None and states > budget:
            self.snapshot = replace(self.snapshot, phase="strategy", elapsed=self._elapsed(), states=states)
            raise LimitExceeded("states", budget, self.snapshot)
        if states - self.states_seen < STATE_CHECK:
            return
        self.states_seen = states
        self.snapshot = replace(
            self.snapshot,
            phase="strategy",
            elapsed=self._elapsed(),
            states=states,
            live_nodes=self._watched_nodes(),
        )
        self._check()

    def encoding(self) -> None:
        """Note progress while encoding (one conjunct)."""
        self.snapshot = replace(self.snapshot, elapsed=self._elapsed(), live_nodes=self._watched_nodes())
        self._check()

    def _check(self) -> None:
        if self.callback is not None:
            self.callback(self.snapshot)
        if self.deadline is not None and time.monotonic() > self.deadline:
            assert self.limits.timeout is not None
            raise LimitExceeded("timeout", self.limits.timeout, self.snapshot)
        # what lives outside CUDD (the encoding's Python objects, the explicit strategy) is bounded here
        if self.process_bound is not None and resident_bytes() > self.process_bound:
            bound = self.limits.max_memory or round(self.process_bound / MB)
            raise LimitExceeded("memory", bound, replace(self.snapshot, live_nodes=self._live_nodes()))

    def stopped(self, error: BaseException) -> LimitExceeded | None:
        """Return the limit behind an error from a BDD operation (CUDD gave up), or None if it is not one."""
        if isinstance(error, LimitExceeded):
            return error
        if self.bdd is None:
            return None
        cause = capi.error_cause(self.bdd)
        self.snapshot = replace(self.snapshot, elapsed=self._elapsed(), live_nodes=self._live_nodes())
        if cause == "timeout" and self.limits.timeout is not None:
            return LimitExceeded("timeout", self.limits.timeout, self.snapshot)
        if cause == "memory" or (cause is None and self._cudd_gave_up_blind(error)):
            bound = self.limits.max_memory
            if bound is None:
                bound = round((self._cudd_budget() or 0) / MB)
            return LimitExceeded("memory", bound, self.snapshot)
        return None

    def _cudd_gave_up_blind(self, error: BaseException) -> bool:
        """Whether a dd error under a memory bound is CUDD's bound, where capi cannot read CUDD's error code.

        dd raises on CUDD's NULL result without saying why; under `max_memory`, with no timeout inside
        CUDD (there is none without capi), running out of the bound is the one way CUDD gives up."""
        null = isinstance(error, ValueError) and "NULL" in str(error)  # dd's words for CUDD's NULL result
        return (
            self.limits.max_memory is not None
            and capi.unavailable_reason() is not None
            and (null or isinstance(error, (RuntimeError, MemoryError)))
        )

    def _elapsed(self) -> float:
        return time.monotonic() - self.started

    def _live_nodes(self) -> int:
        return capi.live_nodes(self.bdd) if self.bdd is not None else 0

    def _watched_nodes(self) -> int:
        """Return the live nodes when someone will read them (a progress callback or a timeout's message).

        Without capi, counting walks CUDD's whole unique table (dd's `len`, `Cudd_CheckZeroRef`); at
        every cpre call of a small solve that was half its time. Unwatched, the last count is kept;
        `stopped` counts afresh."""
        if self.callback is None and self.deadline is None:
            return self.snapshot.live_nodes
        return self._live_nodes()


T = TypeVar("T")


def run_watched(limits: Limits | None, progress: ProgressCallback | None, body: Callable[[Watch], T]) -> T:
    """Run `body` under a `Watch` in this process (`supervised.watched` decides where a solve runs)."""
    watch = Watch(limits, progress)
    limit: LimitExceeded
    try:
        return body(watch)
    except (ValueError, RuntimeError, MemoryError, LimitExceeded) as error:
        stopped = watch.stopped(error)
        if stopped is None:
            raise
        limit = stopped
    finally:
        watch.detach()
    # raised out here, without the frames that hold the solve's BDDs: they are freed now, before the
    # manager (dd asserts that no node is referenced when a manager goes away)
    raise limit.with_traceback(None) from None


# /proc/self/statm, kept open by the process that opened it: a solve reads it at every tick (hundreds of
# times for a small one), and reading it again at offset 0 costs 3 us of CPU where opening it costs 20.
_statm: tuple[int, int] | None = None  # (pid, file descriptor)


def resident_bytes() -> int:
    """Return this process's resident memory (Linux's /proc; 0 where it cannot be read)."""
    global _statm
    try:
        pid = os.getpid()
        if _statm is None or _statm[0] != pid:  # a forked child reads its own, not its parent's
            _statm = (pid, os.open("/proc/self/statm", os.O_RDONLY | os.O_CLOEXEC))
        return int(os.pread(_statm[1], 256, 0).split()[1]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, IndexError):
        return 0


def available_bytes() -> int | None:
    """Return the memory the kernel says is available (MemAvailable), or None where it cannot be read."""
    try:
        with open("/proc/meminfo", "rb") as meminfo:
            for line in meminfo:
                if line.startswith(b"MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        return None
    return None
