"""One run on a worker: a `Task` (a scenario's path and digest, the run's parameters) in, its row out.

A worker process compiles and synthesizes each distinct mission once (`_MISSIONS`, keyed by the
scenario's path and digest) and reuses the verified automaton for every run of it; only the
re-syntheses of a run are solved during the run, as `hindsight run` does. Runs in one process take a
lock: the solver's BDD manager (CUDD) is not made for threads, so a `dask worker` with several threads
runs one at a time (start workers with `--nthreads 1`). A run that raises becomes a row with its
error, so the campaign goes on.
"""

from __future__ import annotations

import json
import threading
import time
import traceback
from dataclasses import dataclass
from typing import Any

from hindsight.campaign.sampling import RunParams

Row = dict[str, Any]


@dataclass(frozen=True, slots=True)
class Task:
    """A run to do: which scenario (its absolute path and the digest its runs were drawn for), the run."""

    path: str
    digest: str
    params: RunParams


@dataclass(frozen=True, slots=True)
class _Ready:
    scenario: Any  # runtime.scenario.Scenario
    automaton: Any  # backends.automaton.Automaton


_MISSIONS: dict[tuple[str, str], _Ready | str] = {}  # (path, digest) -> mission, or why it cannot run
_LOCK = threading.Lock()


def execute_all(tasks: tuple[Task, ...]) -> list[Row]:
    """Run the tasks of one Dask task one after another; return their rows, in order."""
    return [execute(task) for task in tasks]


def execute(task: Task) -> Row:
    """Run one task; return its row (an error row when the run raised)."""
    with _LOCK:
        began = time.perf_counter()
        latencies: list[float] = []
        try:
            ready = _mission(task)
            if isinstance(ready, str):
                return error_row(task.params, ready, time.perf_counter() - began)
            return _simulate(ready, task.params, began, latencies)
        except Exception as error:  # a bug in a run must not stop the campaign: it is its row
            last = traceback.extract_tb(error.__traceback__)[-1:]
            where = f" ({last[0].filename.rsplit('/', 1)[-1]}:{last[0].lineno})" if last else ""
            message = f"{type(error).__name__}: {error}{where}"
            return error_row(task.params, message, time.perf_counter() - began, latencies)


def _mission(task: Task) -> _Ready | str:
    """Return the task's mission compiled and synthesized, from this process's cache when it can."""
    key = (task.path, task.digest)
    if key not in _MISSIONS:
        _MISSIONS[key] = _prepare(task)
    return _MISSIONS[key]


def _prepare(task: Task) -> _Ready | str:
    from hindsight.backends.synthesis import Unrealized, synthesize_verified
    from hindsight.campaign.missions import digest_of
    from hindsight.compiler.diagnostics import CompileError, render_all
    from hindsight.runtime.prepare import open_scenario

    try:
        scenario = open_scenario(task.path)
    except CompileError as error:
        return "the scenario does not load on this worker:\n" + render_all(error.diagnostics)
    if digest_of(scenario) != task.digest:
        return f"{task.path} on this worker is not the file the campaign was drawn for (its digest differs)"
    result = synthesize_verified(scenario.compilation.spec, source_path=scenario.compilation.unit.source.path)
    if isinstance(result, Unrealized) or result.automaton is None:
        return "the mission is unrealizable"
    return _Ready(scenario, result.automaton)


def _simulate(ready: _Ready, params: RunParams, began: float, latencies: list[float]) -> Row:
    from hindsight.campaign.missions import variant
    from hindsight.campaign.outcome import summarize
    from hindsight.runtime.resynthesizer import Resynthesizer
    from hindsight.runtime.run import run

    scenario = variant(ready.scenario, params)
    hook = Resynthesizer(scenario.compilation, scenario.source)

    def timed(request: Any) -> Any:
        started = time.perf_counter()
        try:
            return hook(request)
        finally:
            latencies.append(time.perf_counter() - started)

    trace = run(scenario, ready.automaton, scenario.compilation.spec, resynthesize=timed)
    done = [step for step in hook.steps if step.compilation is not None and step.automaton is not None]
    specs = [scenario.compilation.spec, *(s.compilation.spec for s in done if s.compilation is not None)]
    automata = [ready.automaton, *(s.automaton for s in done if s.automaton is not None)]
    outcome = summarize(trace, specs, automata)
    row = base_row(params, scenario.start, scenario.speed, scenario.noise, scenario.duration)
    row.update(
        end=outcome.end,
        ok=outcome.end == "duration" and not outcome.violations and not outcome.stuck,
        error=None,
        violations=outcome.violations,
        stuck=outcome.stuck,
        resyntheses=outcome.resyntheses,
        refused=outcome.refused,
        discoveries=outcome.discoveries,
        goals=[
            {"goal": g.text, "met": g.met, "vacuous": g.vacuous, "first_s": g.first} for g in outcome.goals
        ],
        wall_time_s=time.perf_counter() - began,
        wall_resynthesis_s=list(latencies),
    )
    return row


def base_row(
    params: RunParams, start: str | None, speed: float | None, noise: float | None, duration: float | None
) -> Row:
    """Return the columns a row has from its parameters alone."""
    return {
        "scenario": params.scenario,
        "run": params.run,
        "seed": params.seed,
        "start": start,
        "speed": speed,
        "noise": noise,
        "duration": duration,
        "pulses": json.dumps([[p.sensor, p.at, p.hold] for p in params.pulses]),
        "hidden": json.dumps(
            [[s.name, list(s.seen_from) if s.seen_from else None, s.opens_at] for s in params.hidden]
        ),
    }


def error_row(params: RunParams, message: str, seconds: float, latencies: list[float] | None = None) -> Row:
    """Return the row of a run that could not be done, with why."""
    row = base_row(params, params.start, params.speed, params.noise, params.duration)
    row.update(
        end="error",
        ok=False,
        error=message,
        violations=0,
        stuck=False,
        resyntheses=0,
        refused=0,
        discoveries=0,
        goals=[],
        wall_time_s=seconds,
        wall_resynthesis_s=list(latencies or ()),
    )
    return row
