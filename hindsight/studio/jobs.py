"""Long work in worker processes: started, watched, timed out and cancelled from the server.

In: a task name of `studio.work.TASKS` and its arguments, the first of which is the Studio's folder:
the task runs with `compiler.files`' root set to it, so every file it reads is confined there.
Out: a `Job` whose status the page polls: running (with the task's progress), done (its result),
failed (a message), timed out or cancelled.
Each job is one process from a fork server that has the solver imported already; its address space is
capped (`max_memory`), and it is killed at the timeout or on cancel. At most `max_running` run at once;
more are refused, so a page cannot start solves without end.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import secrets
import signal
import threading
import time
from dataclasses import dataclass, field
from multiprocessing.connection import Connection
from typing import Any

_CONTEXT = multiprocessing.get_context("forkserver")
_CONTEXT.set_forkserver_preload(
    ["hindsight.studio.work", "hindsight.backends.solver", "hindsight.runtime.run"]
)
KEPT = 32  # finished jobs remembered (their results are fetched once or twice)


@dataclass
class Job:
    """One task in one process; `status` is running, done, failed, timeout or cancelled."""

    id: str
    task: str
    started: float
    status: str = "running"
    progress: float = 0.0
    stage: str = "starting"
    result: dict[str, Any] | None = None
    error: str | None = None
    finished: float | None = None
    process: Any = field(default=None, repr=False)
    args: tuple[Any, ...] = field(default=(), repr=False)  # what the task was given (a mission's text)

    def view(self) -> dict[str, Any]:
        """Return what the page sees of the job."""
        end = self.finished if self.finished is not None else time.monotonic()
        return {
            "id": self.id,
            "task": self.task,
            "status": self.status,
            "progress": round(self.progress, 3),
            "stage": self.stage,
            "elapsed": round(end - self.started, 3),
            "result": self.result,
            "error": self.error,
        }


class Jobs:
    """The server's jobs: start, look up, cancel; a watcher thread per running job."""

    def __init__(self, *, max_running: int = 2, timeout: float = 120.0, max_memory: int = 4096) -> None:
        self.max_running = max_running
        self.timeout = timeout  # seconds: the solver's limit, and the kill a little after it
        self.max_memory = max_memory  # MB: the solver's limit; the address space gets headroom above it
        self._jobs: dict[str, Job] = {}
        self._lock = threading.Lock()

    def start(self, task: str, *args: Any) -> Job | None:
        """Start a task in a new worker process; None when `max_running` jobs run already."""
        from hindsight.studio.work import TASKS

        if task not in TASKS:
            raise KeyError(task)
        with self._lock:
            if sum(job.status == "running" for job in self._jobs.values()) >= self.max_running:
                return None
            job = Job(secrets.token_hex(8), task, time.monotonic(), args=args)
            self._jobs[job.id] = job
            self._forget_old()
        receive, send = _CONTEXT.Pipe(duplex=False)
        process = _CONTEXT.Process(
            target=_child, args=(send, task, args, self.timeout, self.max_memory), daemon=True
        )
        process.start()
        send.close()
        job.process = process
        threading.Thread(target=self._watch, args=(job, receive), daemon=True).start()
        return job

    def warm(self) -> None:
        """Start the fork server now, in the background (it imports the solver): the first solve is quick."""
        from multiprocessing import forkserver

        threading.Thread(target=forkserver.ensure_running, daemon=True).start()

    def get(self, job_id: str) -> Job | None:
        """Return a job by id, or None."""
        with self._lock:
            return self._jobs.get(job_id)

    def cancel(self, job_id: str) -> Job | None:
        """Kill a running job's process; return the job (None when unknown)."""
        job = self.get(job_id)
        if job is not None and job.status == "running":
            self._end(job, "cancelled", error="cancelled by the user")
        return job

    def shutdown(self) -> None:
        """Kill every running job (the server is stopping)."""
        with self._lock:
            running = [job for job in self._jobs.values() if job.status == "running"]
        for job in running:
            self._end(job, "cancelled", error="the Studio stopped")

    def _watch(self, job: Job, receive: Connection) -> None:
        deadline = job.started + self.timeout + 1.0  # the solver's own limit stops it first, politely
        try:
            while job.status == "running":
                if time.monotonic() > deadline:
                    self._end(job, "timeout", error=f"stopped after the time limit of {self.timeout:g} s")
                    return
                if not receive.poll(0.05):
                    if job.process is not None and not job.process.is_alive() and not receive.poll(0.2):
                        code = job.process.exitcode
                        self._end(
                            job, "failed", error=f"the worker stopped (exit code {code}; out of memory?)"
                        )
                        return
                    continue
                try:
                    message = receive.recv()
                except EOFError:
                    continue
                kind = message[0]
                if kind == "progress":
                    job.progress, job.stage = float(message[1]), str(message[2])
                elif kind == "done":
                    self._end(job, "done", result=message[1])
                elif kind == "failed":
                    self._end(job, "failed", error=str(message[1]))
        finally:
            receive.close()

    def _end(
        self, job: Job, status: str, *, result: dict[str, Any] | None = None, error: str | None = None
    ) -> None:
        with self._lock:
            if job.status != "running":
                return
            job.status, job.result, job.error = status, result, error
            job.finished = time.monotonic()
            if status == "done":
                job.progress, job.stage = 1.0, "done"
        process = job.process
        if process is not None and process.pid is not None:
            # the worker leads its own process group, so a `dot` it started dies with it
            with contextlib.suppress(ProcessLookupError, PermissionError):
                os.killpg(process.pid, signal.SIGKILL)
        if process is not None and process.is_alive():
            process.kill()
        if process is not None:
            process.join(timeout=2)

    def _forget_old(self) -> None:
        finished = [job for job in self._jobs.values() if job.status != "running"]
        for job in sorted(finished, key=lambda j: j.started)[: max(0, len(finished) - KEPT)]:
            del self._jobs[job.id]


def _child(send: Connection, task: str, args: tuple[Any, ...], timeout: float, max_memory: int) -> None:
    """Run one task in the worker process; send its progress, then its result or its failure."""
    import resource

    with contextlib.suppress(OSError):
        os.setpgid(0, 0)  # a group of its own: cancelling kills the worker and whatever it started
    space = (max_memory + 1024) << 20  # headroom over the solver's own bound for Python and dot
    with contextlib.suppress(ValueError, OSError):  # a lower hard limit is already in place
        resource.setrlimit(resource.RLIMIT_AS, (space, space))
    from hindsight.compiler.files import root_given
    from hindsight.studio.files import FileRefused
    from hindsight.studio.work import TASKS

    def report(fraction: float, stage: str) -> None:
        send.send(("progress", fraction, stage))

    try:
        limits = {"timeout": timeout, "max_memory": max_memory}
        with root_given(args[0]):  # every file the task reads goes through compiler.files, in the folder
            send.send(("done", TASKS[task](*args, limits, report)))
    except FileRefused as refused:
        send.send(("failed", str(refused)))
    except MemoryError:
        send.send(("failed", "the worker ran out of memory (the Studio's --max-memory)"))
    except Exception as error:  # a bug: the page shows it instead of hanging
        send.send(("failed", f"internal error: {type(error).__name__}: {error}"))
    finally:
        send.close()
