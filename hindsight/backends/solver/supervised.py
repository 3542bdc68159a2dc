"""Where a solve runs: in this process, or in a child process that is killed at its limits.

In: a solve's `body`, its `Limits` and a progress callback. Out: what the body returns, or
`LimitExceeded`.

`watched` runs a solve in process (`limits.run_watched`), where capi reaches CUDD's manager. Where
capi's layout check fails (another dd version), nothing can interrupt CUDD inside one long operation:
the solve checks its clock only between operations. Then a bounded solve runs in a child instead
(`run_supervised`). The child is forked, so the body and its spec are not copied or pickled; it
runs the body under its own `Watch` (which stops it between operations, as in process) and sends the
result back. The parent watches the clock and the child's resident memory: past the deadline plus
`GRACE`, or past the memory bound, it kills the child and raises `LimitExceeded` with the last
progress the child sent. Progress callbacks run in the child (a status line still reaches the
terminal), throttled copies of the snapshots reach the parent.
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Callable
from dataclasses import replace
from typing import TYPE_CHECKING, Any, TypeVar, cast

from hindsight.backends.solver import capi
from hindsight.backends.solver.limits import (
    MB,
    LimitExceeded,
    Limits,
    Progress,
    ProgressCallback,
    Watch,
    resident_bytes,
    run_watched,
)

if TYPE_CHECKING:
    from multiprocessing.connection import Connection

T = TypeVar("T")


def watched(limits: Limits | None, progress: ProgressCallback | None, body: Callable[[Watch], T]) -> T:
    """Run a solve's `body` under a `Watch` of `limits` and `progress`; return what it returns.

    Raises `LimitExceeded` (and only that of the limits) when a limit stops it, including when CUDD gave
    up an operation at one (dd raises on its NULL, which `Watch.stopped` tells from other errors).
    Where capi cannot reach CUDD's manager (`capi.unavailable_reason`), a bounded solve runs in a child
    process that is killed at the deadline or past the memory bound (`run_supervised`); the user is
    told once.
    """
    if limits is not None and limits.max_memory is not None:
        held = resident_bytes()
        if held >= limits.max_memory * MB:
            detail = f"the process holds {held / MB:.0f} MB before it solves (give --max-memory more)"
            raise LimitExceeded("memory", limits.max_memory, Progress("encoding", 0.0), detail)
    if (
        limits is not None
        and (limits.timeout is not None or limits.max_memory is not None)
        and not _in_supervised_child
    ):
        reason = capi.unavailable_reason()
        if reason is not None:
            _notice_once(reason)
            return run_supervised(limits, progress, body)
    return run_watched(limits, progress, body)


_in_supervised_child = False  # set in the child `run_supervised` forks: it solves in process
_noticed = False


def _notice_once(reason: str) -> None:
    global _noticed
    if not _noticed:
        _noticed = True
        print(
            f"hindsight: note: CUDD cannot be interrupted from inside ({reason}); "
            "the limits stop the solve from outside, in a child process",
            file=sys.stderr,
        )


GRACE = 0.5  # seconds past the deadline the child has to stop by itself before it is killed
POLL = 0.05  # seconds between two looks at the child
PROGRESS_EVERY = 0.1  # seconds between two progress snapshots sent to the parent


def run_supervised(limits: Limits, progress: ProgressCallback | None, body: Callable[[Watch], T]) -> T:
    """Run `body` under `limits` in a forked child process; return its result or raise its error."""
    import multiprocessing  # only where capi cannot reach CUDD: not on every solve's path

    context = multiprocessing.get_context("fork")
    receiver, sender = context.Pipe(duplex=False)
    started = time.monotonic()
    child = context.Process(target=_child, args=(sender, limits, progress, body), daemon=True)
    child.start()
    sender.close()
    deadline = None if limits.timeout is None else started + limits.timeout + GRACE
    bound = None if limits.max_memory is None else limits.max_memory * MB
    last = Progress("encoding", 0.0)
    try:
        while True:
            if receiver.poll(POLL):
                try:
                    message = receiver.recv()
                except EOFError:  # the child ended without a word: killed from outside, or crashed
                    raise _ended(child, limits, last, started) from None
                kind, payload = message
                if kind == "progress":
                    last = payload
                    continue
                return cast(T, _outcome(kind, payload))
            elapsed = time.monotonic() - started
            if deadline is not None and time.monotonic() > deadline:
                assert limits.timeout is not None
                raise LimitExceeded("timeout", limits.timeout, replace(last, elapsed=elapsed))
            if bound is not None and child.pid is not None and _resident(child.pid) > bound:
                assert limits.max_memory is not None
                raise LimitExceeded("memory", limits.max_memory, replace(last, elapsed=elapsed))
    finally:
        receiver.close()
        if child.is_alive():
            child.kill()
        child.join()


def _child(
    sender: Connection, limits: Limits, progress: ProgressCallback | None, body: Callable[[Watch], Any]
) -> None:
    """The child's side: run the body, send ("result", value), ("limit", ...) or ("error", ...)."""
    global _in_supervised_child
    _in_supervised_child = True
    sent = [0.0]

    def report(snapshot: Progress) -> None:
        if progress is not None:
            progress(snapshot)
        now = time.monotonic()
        if now - sent[0] >= PROGRESS_EVERY:
            sent[0] = now
            sender.send(("progress", snapshot))

    code = 0
    try:
        result = run_watched(limits, report, body)
        sender.send(("result", result))
    except LimitExceeded as stopped:
        sender.send(("limit", (stopped.limit, stopped.bound, stopped.progress)))
    except BaseException as error:  # every error goes back to the parent, as in process
        sender.send(("error", _portable(error)))
        code = 1
    finally:
        sender.close()
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)  # no atexit handlers, no second flush of the parent's buffers


def _outcome(kind: str, payload: Any) -> Any:
    if kind == "result":
        return payload
    if kind == "limit":
        limit, bound, snapshot = payload
        raise LimitExceeded(limit, bound, snapshot)
    raise payload


def _portable(error: BaseException) -> BaseException:
    """Return the error as it can cross the pipe: itself when it pickles, else a RuntimeError saying it."""
    import pickle

    try:
        pickle.loads(pickle.dumps(error))
    except Exception:  # any failure to round-trip: send a plain copy
        return RuntimeError(f"{type(error).__name__}: {error}")
    return error


def _ended(child: Any, limits: Limits, last: Progress, started: float) -> BaseException:
    """Return the error for a child that ended without sending its result."""
    child.join()
    elapsed = time.monotonic() - started
    if child.exitcode == -9 and limits.max_memory is not None:  # the kernel's OOM killer, most likely
        return LimitExceeded("memory", limits.max_memory, replace(last, elapsed=elapsed))
    return MemoryError(f"the solving process ended unexpectedly (exit code {child.exitcode})")


def _resident(pid: int) -> int:
    """Return a process's resident memory in bytes (0 where /proc cannot be read)."""
    try:
        with open(f"/proc/{pid}/statm", "rb") as statm:
            return int(statm.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, IndexError):
        return 0
