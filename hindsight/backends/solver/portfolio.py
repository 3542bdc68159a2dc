"""Decide a spec with two solver configurations racing in two processes; the first verdict wins.

In: a `compiler.gr1.Spec` and the options of `backends.solver.solve` (strategy, reorder, limits,
progress). Out: what `solve` returns (`Realizable` / `Unrealizable`, or `LimitExceeded` raised), from
whichever configuration answers first. Why: the static variable order decides the solve time, and no
rule tells the families apart (docs/solver.md, "Portfolio"): moving_obstacle 24x24_8 takes
12 s in the support order and 4.4 s in the declared order, the cinderella files 1.5-2.4x the other way.

How. The calling process (the coordinator) does no BDD work. It forks configuration A (the default,
support order) at once (a spec of at most `SMALL_SPEC` variables is solved in this process instead,
without a race), and configuration B (the declared order) only if A has not answered after
`HEAD_START` seconds, so a small spec pays one fork and nothing else. Each child runs `solve` and sends
its outcome, pickled, up a pipe (the automaton too: the coordinator writes the files, after the race,
so nothing is half-written and only one process ever writes). The first verdict wins; every child is
then killed (SIGKILL) and reaped. Both configurations give the same verdict and the same automaton
(its tie-breaks follow the spec's declared order, not the BDD's: tests/test_solver_order.py).

Processes. Children get PR_SET_PDEATHSIG = SIGKILL (Linux), so a coordinator killed with -9 leaves no
orphan; they ignore SIGINT (Ctrl-C reaches the whole process group: the coordinator decides) and die
on SIGTERM; they leave through `os._exit`, so neither dd's manager destructors nor the caller's atexit
handlers or buffered output run on copied state. A signal that stops the coordinator (KeyboardInterrupt,
which `hindsight`'s SIGTERM handler raises too) kills and reaps the children on the way out.

Limits. `timeout` is the coordinator's wall clock: each child gets what is left of it when it starts,
stops itself at the same deadline and reports how far it got; a child that has not reported `GRACE`
seconds later is killed; the one limit line names the configuration that got furthest. `max_memory`
(or, without it, 90% of the memory available at the start, as `solve` takes) holds for the whole
portfolio: what the coordinator holds at the start (shared, copy-on-write, by the children) is counted
once, and the rest is split evenly between the two configurations, from the start (a child's CUDD
limit cannot be raised later). A spec that needs more than half of the bound therefore stops where one
solve alone would not: `--no-portfolio` gives one configuration all of it.
"""

from __future__ import annotations

import contextlib
import gc
import os
import pickle
import signal
import struct
import sys
import time
from collections.abc import Mapping
from dataclasses import replace
from typing import Any

from hindsight.backends.solver.limits import (
    AVAILABLE_SHARE,
    MB,
    LimitExceeded,
    Limits,
    Progress,
    ProgressCallback,
    available_bytes,
    resident_bytes,
)

# With this many variables (inputs and outputs) or fewer, a spec is solved in this process, without a
# race: its state space is at most 2^20, its BDDs small in any order, and a fork costs 5-15 ms (docs).
SMALL_SPEC = 20
HEAD_START = 0.5  # seconds configuration A runs alone before B may start (docs/solver.md: measured)
# B starts only when at least this many processors were idle, on average, since the last look (every
# RECHECK seconds after the head start): on a busy machine the two would share one process's CPU share
# (the scheduler's autogroups) and A would take twice as long (docs/solver.md, "Portfolio").
IDLE_CORES = 0.5
RECHECK = 0.5
GRACE = 1.0  # seconds past the deadline a child has to report its own timeout before it is killed
PROGRESS_INTERVAL = 0.1  # seconds between two progress snapshots a child sends
PR_SET_PDEATHSIG = 1  # from <linux/prctl.h>

# A: the default configuration (support order); B: the declared order (the order slugs uses)
CONFIGURATIONS: tuple[Mapping[str, Any], ...] = ({"static_order": True}, {"static_order": False})
NAMES = ("support order", "declared order")

_HEADER = struct.Struct("!Q")  # each message: its length, then the pickle
_PHASES = {"encoding": 0, "fixpoint": 1, "strategy": 2}


class _NoFork(Exception):
    """The first configuration's process could not be started: the solve runs in this process."""


class PortfolioError(RuntimeError):
    """A solver process failed other than at a limit (a bug in Hindsight) or died unexpectedly."""


def available() -> bool:
    """Return whether a portfolio can help here: fork exists and this process may use two cores or more."""
    if not hasattr(os, "fork") or not hasattr(os, "sched_getaffinity"):
        return False
    return len(os.sched_getaffinity(0)) >= 2


def solve_portfolio(
    spec: Any,
    *,
    strategy: bool = True,
    reorder: bool = True,
    recycle: bool = True,
    early_exit: bool | None = None,
    limits: Limits | None = None,
    progress: ProgressCallback | None = None,
    head_start: float | None = None,
    small_spec: int | None = None,
    idle_cores: float | None = None,
    configurations: tuple[Mapping[str, Any], ...] = CONFIGURATIONS,
) -> Any:
    """Race `configurations` (each a dict of `solve` options) in child processes; return the first verdict.

    The same contract as `backends.solver.solve`: a `Realizable` or `Unrealizable`, or `LimitExceeded`
    raised when the limits stop every configuration. `PortfolioError` if a child fails otherwise. A spec
    of at most `small_spec` variables is solved here, in this process, with the first configuration.
    `head_start`, `small_spec` and `idle_cores` default to the module's `HEAD_START`, `SMALL_SPEC` and
    `IDLE_CORES` (read at the call).
    """
    head_start = HEAD_START if head_start is None else head_start
    small_spec = SMALL_SPEC if small_spec is None else small_spec
    idle_cores = IDLE_CORES if idle_cores is None else idle_cores
    options: dict[str, Any] = {
        "strategy": strategy,
        "reorder": reorder,
        "recycle": recycle,
        "early_exit": early_exit,
    }
    if len(spec.variables) > small_spec:
        race = _Race(spec, options, limits or Limits(), progress, configurations, head_start, idle_cores)
        try:
            return race.run()
        except _NoFork:
            pass
    import hindsight.backends.solver as solver  # looked up now: tests wrap `solve` to verify every automaton

    return solver.solve(spec, limits=limits, progress=progress, **options, **configurations[0])


class _Child:
    """One configuration's process: its pid (0 once reaped), the read end of its pipe, what it sent."""

    __slots__ = ("buffer", "fd", "finished", "index", "pid", "progress", "started", "stopped")

    def __init__(self, index: int, pid: int, fd: int, started: float) -> None:
        self.index, self.pid, self.fd, self.started = index, pid, fd, started  # index: the configuration
        self.buffer = bytearray()
        self.progress: Progress | None = None
        self.stopped: LimitExceeded | None = None
        self.finished = False


class _Race:
    def __init__(
        self,
        spec: Any,
        options: dict[str, Any],
        limits: Limits,
        progress: ProgressCallback | None,
        configurations: tuple[Mapping[str, Any], ...],
        head_start: float,
        idle_cores: float,
    ) -> None:
        self.spec, self.options, self.limits, self.callback = spec, options, limits, progress
        self.configurations = configurations
        self.started = time.monotonic()
        self.next_look = self.started + head_start  # when the next configuration may start
        self.idle_cores = idle_cores
        self.cpus = _processors()
        self.ticks = _idle_ticks(self.cpus) if idle_cores > 0 else None
        self.deadline = None if limits.timeout is None else self.started + limits.timeout
        self.memory = _memory_shares(limits, len(configurations))
        # snapshots are wanted by a status line, and by a timeout's message (a child killed at GRACE)
        self.report_progress = progress is not None or limits.timeout is not None
        self.children: list[_Child] = []

    # ------------------------------------------------------------ the race

    def run(self) -> Any:
        try:
            self._start(0)
            while True:
                outcome = self._step()
                if outcome is not None:
                    return outcome
                now = time.monotonic()
                late = self.deadline is not None and now >= self.deadline
                if all(child.finished for child in self.children) and (late or not self._pending()):
                    return self._stopped()
                if self.deadline is not None and now >= self.deadline + GRACE:
                    return self._stopped()
        finally:
            self._end_all()

    def _pending(self) -> bool:
        return len(self.children) < len(self.configurations)

    def _step(self) -> Any:
        """Wait for messages (or the next start, or the deadline); return a verdict once one arrives."""
        now = time.monotonic()
        starting = self._pending() and (self.deadline is None or now < self.deadline)
        if starting:
            alone = all(child.finished for child in self.children)  # A stopped at its memory share
            if alone or (now >= self.next_look and self._idle()):
                self._start(len(self.children))
                return None
            if now >= self.next_look:
                self.next_look = now + RECHECK
        wake: list[float] = []
        if starting:
            wake.append(self.next_look)
        if self.deadline is not None:
            wake.append(self.deadline + GRACE)
        running = [child for child in self.children if not child.finished]
        if not running:
            return None
        timeout = max(0.0, min(wake) - now) if wake else None
        import select  # here: a small spec never races (start-up)

        ready, _, _ = select.select([child.fd for child in running], [], [], timeout)
        for child in running:
            if child.fd in ready:
                verdict = self._read(child)
                if verdict is not None:
                    return verdict
        return None

    def _idle(self) -> bool:
        """Return whether a processor was free since the last look (always, with `idle_cores` 0)."""
        if self.ticks is None:
            return True
        ticks = _idle_ticks(self.cpus)
        (idle, total), (idle_before, total_before) = ticks, self.ticks
        self.ticks = ticks
        if total <= total_before:
            return False
        return len(self.cpus) * (idle - idle_before) / (total - total_before) >= self.idle_cores

    def _read(self, child: _Child) -> Any:
        chunk = os.read(child.fd, 1 << 20)
        if not chunk:
            child.finished = True
            if child.stopped is None:
                _, status = os.waitpid(child.pid, 0)
                child.pid = 0
                if not self._others_running(child):
                    raise PortfolioError(
                        f"the solver process ({NAMES[child.index]}) ended without a verdict"
                        f" ({_describe_status(status)})"
                    )
            return None
        child.buffer += chunk
        while len(child.buffer) >= _HEADER.size:
            (length,) = _HEADER.unpack_from(child.buffer)
            if len(child.buffer) < _HEADER.size + length:
                break
            message = pickle.loads(bytes(child.buffer[_HEADER.size : _HEADER.size + length]))
            del child.buffer[: _HEADER.size + length]
            kind = message[0]
            if kind == "result":
                return message[1]
            if kind == "progress":
                child.progress = message[1]
                self._show()
            elif kind == "limit":
                limit, bound, snapshot = message[1]
                child.stopped = LimitExceeded(limit, bound, snapshot)
                child.progress = snapshot
            elif kind == "error":
                raise PortfolioError(f"the solver ({NAMES[child.index]}) failed: {message[1]}\n{message[2]}")
        return None

    def _others_running(self, child: _Child) -> bool:
        return self._pending() or any(not other.finished for other in self.children if other is not child)

    def _show(self) -> None:
        """Give the status line the snapshot of the configuration that got furthest (it only moves on)."""
        if self.callback is None:
            return
        leader = self._furthest()
        if leader is None:
            return
        self.callback(replace(leader, elapsed=time.monotonic() - self.started))

    def _furthest(self) -> Progress | None:
        snapshots = [child.progress for child in self.children if child.progress is not None]
        if not snapshots:
            return None
        return max(snapshots, key=_how_far)

    def _stopped(self) -> Any:
        """Every configuration stopped at a limit (or the deadline passed): raise the one clear line."""
        elapsed = time.monotonic() - self.started
        furthest = replace(self._furthest() or Progress("encoding", elapsed), elapsed=elapsed)
        timed_out = self.deadline is not None and time.monotonic() >= self.deadline
        reasons = {child.stopped.limit for child in self.children if child.stopped is not None}
        if timed_out or reasons == {"timeout"}:
            assert self.limits.timeout is not None
            raise LimitExceeded("timeout", self.limits.timeout, furthest)
        bound = self.limits.max_memory
        if bound is None:
            bound = round(self.memory[1] / MB) if self.memory is not None else 0
        raise LimitExceeded("memory", bound, furthest)

    # ------------------------------------------------------------ processes

    def _start(self, index: int) -> None:
        read_end, write_end = os.pipe()
        now = time.monotonic()
        limits = Limits(
            timeout=None if self.deadline is None else max(self.deadline - now, 1e-3),
            max_memory=None if self.memory is None else self.memory[0],
        )
        options = {**self.options, **self.configurations[index]}
        coordinator = os.getpid()
        for stream in (sys.stdout, sys.stderr):
            with contextlib.suppress(OSError, ValueError):
                stream.flush()  # a child never writes what the coordinator had buffered
        gc.freeze()  # the children's garbage collector leaves the coordinator's objects (and pages) alone
        try:
            pid = os.fork()
        except OSError:  # no process to be had (EAGAIN, ENOMEM): race with those running, or none
            os.close(read_end)
            os.close(write_end)
            if index == 0:
                raise _NoFork from None
            self.configurations = self.configurations[:index]
            return
        finally:
            if os.getpid() == coordinator:
                gc.unfreeze()
        if pid == 0:  # the child: never returns
            os.close(read_end)
            _child(write_end, coordinator, self.spec, options, limits, self.report_progress)
        os.close(write_end)
        self.children.append(_Child(index, pid, read_end, now))

    def _end_all(self) -> None:
        for child in self.children:
            if child.pid:
                with contextlib.suppress(ProcessLookupError):
                    os.kill(child.pid, signal.SIGKILL)
                with contextlib.suppress(ChildProcessError):
                    os.waitpid(child.pid, 0)
                child.pid = 0
            if child.fd >= 0:
                os.close(child.fd)
                child.fd = -1


def _processors() -> frozenset[int]:
    return frozenset(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else frozenset()


def _idle_ticks(cpus: frozenset[int]) -> tuple[int, int]:
    """Return (idle, all) clock ticks of these processors so far, from /proc/stat ((0, 0) elsewhere)."""
    idle = total = 0
    try:
        with open("/proc/stat", "rb") as stat:
            for line in stat:
                name, *fields = line.split()
                if not name.startswith(b"cpu") or name == b"cpu":
                    continue
                if int(name[3:]) not in cpus:
                    continue
                ticks = [int(field) for field in fields[:8]]  # user nice system idle iowait irq softirq steal
                idle += ticks[3] + ticks[4]
                total += sum(ticks)
    except (OSError, ValueError):
        return 0, 0
    return idle, total


def _how_far(progress: Progress) -> tuple[int, int, int, int]:
    """Order snapshots of different configurations (the same fixpoint: its counts compare)."""
    return (_PHASES[progress.phase], progress.cpre_calls, progress.states, progress.z_iteration)


def _memory_shares(limits: Limits, configurations: int) -> tuple[int, int] | None:
    """Return (each child's `max_memory` in MB, the whole bound in bytes), or None without a bound.

    What the coordinator holds now is shared by every child (copy-on-write) and counted once; the rest
    of the bound is split evenly. Without `max_memory` the bound is `solve`'s own default: the
    coordinator's memory plus 90% of what the kernel says is available."""
    resident = resident_bytes()
    if limits.max_memory is not None:
        whole = limits.max_memory * MB
    else:
        free = available_bytes()
        if free is None:
            return None
        whole = resident + int(free * AVAILABLE_SHARE)
    share = resident + max(whole - resident, 0) // configurations
    return max(share // MB, 1), whole


def _describe_status(status: int) -> str:
    if os.WIFSIGNALED(status):
        number = os.WTERMSIG(status)
        try:
            return f"killed by {signal.Signals(number).name}"
        except ValueError:
            return f"killed by signal {number}"
    return f"exit status {os.waitstatus_to_exitcode(status)}"


# ---------------------------------------------------------------- in the child


def _child(
    fd: int,
    coordinator: int,
    spec: Any,
    options: dict[str, Any],
    limits: Limits,
    report_progress: bool,
) -> None:
    """Solve in a forked child, send the outcome up `fd`, and leave by `os._exit` (never returns)."""
    code = 0
    try:
        _die_with_parent()
        if os.getppid() != coordinator:  # the coordinator died before the death signal was set
            os._exit(1)
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        # looked up now: tests wrap `solve` to verify every automaton
        import hindsight.backends.solver as solver

        callback = _Sender(fd) if report_progress else None
        try:
            result = solver.solve(spec, limits=limits, progress=callback, **options)
            message: tuple[Any, ...] = ("result", result)
        except LimitExceeded as stopped:
            message = ("limit", (stopped.limit, stopped.bound, stopped.progress))
        except BaseException as error:  # a bug: the coordinator raises it with this traceback
            import traceback  # only here: 3 ms at start-up

            message = ("error", f"{type(error).__name__}: {error}", traceback.format_exc())
        _send(fd, message)
    except BaseException:
        code = 1
    finally:
        os._exit(code)


class _Sender:
    """The child's progress callback: sends a snapshot up the pipe at most every `PROGRESS_INTERVAL`."""

    def __init__(self, fd: int) -> None:
        self.fd = fd
        self.last = -PROGRESS_INTERVAL

    def __call__(self, progress: Progress) -> None:
        now = time.monotonic()
        if now - self.last >= PROGRESS_INTERVAL:
            self.last = now
            _send(self.fd, ("progress", progress))


def _send(fd: int, message: tuple[Any, ...]) -> None:
    data = pickle.dumps(message, protocol=pickle.HIGHEST_PROTOCOL)
    view = memoryview(_HEADER.pack(len(data)) + data)
    while view:
        written = os.write(fd, view)
        view = view[written:]


def _die_with_parent() -> None:
    """Ask Linux to SIGKILL this process when its parent dies (PR_SET_PDEATHSIG); elsewhere nothing."""
    if not sys.platform.startswith("linux"):
        return
    import ctypes

    libc = ctypes.CDLL(None, use_errno=True)
    if libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0) != 0:
        raise OSError(ctypes.get_errno(), "prctl(PR_SET_PDEATHSIG) failed")
