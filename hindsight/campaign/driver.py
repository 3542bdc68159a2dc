"""Running a campaign on Dask: the checked campaign in, every run's row out, written as runs finish.

The runs are tasks on `dask.distributed`: an embedded `LocalCluster` (one single-threaded worker
process per core, or `workers`) unless a scheduler's address is given. A task carries one run at
first, then as many consecutive runs as last about `TASK_SECONDS` (from the wall times of the rows so
far), so that short runs do not leave the workers waiting on the scheduler. The tasks go out in a
window a few times the cluster's threads wide (counted again as rows are written, so workers that
join are used), so a campaign of 100,000 runs never holds 100,000 futures. A task's key names the
campaign and its runs, and a row is taken once per run: a worker that dies has its tasks run again
elsewhere by the scheduler, and a row that arrives twice counts once. Rows are
written to the output folder every few seconds (`table.write_part`); a run already in the folder is
skipped, so the same command resumes a stopped campaign. `DIR/campaign.json` records which campaign
the folder holds.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from itertools import islice
from pathlib import Path
from typing import Any, TextIO

from hindsight.campaign import table
from hindsight.campaign.campaign_file import Campaign
from hindsight.campaign.missions import Mission
from hindsight.campaign.sampling import draw
from hindsight.campaign.worker import Row, Task, error_row, execute_all

STATE = "campaign.json"
FLUSH_SECONDS = 2.0  # finished rows are written at least this often
FLUSH_ROWS = 500
TASK_SECONDS = 1.0  # a task carries as many runs as last about this long (measured as rows come)
MAX_PER_TASK = 64
MIN_WINDOW, WINDOW_PER_THREAD = 8, 4  # tasks in flight: at least 8, else 4 per worker thread


class Mismatch(Exception):
    """The output folder holds the runs of another campaign."""


@dataclass(frozen=True, slots=True)
class Finished:
    """A campaign's rows (every run, in table order), how many were found done, how it went."""

    table: object  # pyarrow.Table of every run
    rows: tuple[Row, ...]
    skipped: int
    ran: int
    seconds: float  # wall time of the runs done now
    threads: int  # the cluster's worker threads at the start


def tasks(campaign: Campaign, missions: Sequence[Mission], runs: int | None = None) -> list[Task]:
    """Return every run of the campaign, scenario by scenario, each drawn from the campaign's seed."""
    return list(_drawn(campaign, missions, runs, set()))


def _keys(campaign: Campaign, missions: Sequence[Mission], runs: int | None) -> list[str]:
    """Return every run's key (`SCENARIO/k`), in table order, without drawing the runs."""
    count = campaign.runs if runs is None else runs
    return [f"{mission.name}/{number}" for mission in missions for number in range(count)]


def _drawn(
    campaign: Campaign, missions: Sequence[Mission], runs: int | None, skip: set[str] | dict[str, Row]
) -> Iterator[Task]:
    """Yield the runs not in `skip`, drawn one at a time (a long campaign is never held drawn)."""
    count = campaign.runs if runs is None else runs
    for mission in missions:
        for number in range(count):
            if f"{mission.name}/{number}" in skip:
                continue
            params = draw(campaign, mission.name, number, mission.scenario.duration, mission.initial)
            yield Task(mission.path, mission.digest, params)


def identity(campaign: Campaign, missions: Sequence[Mission]) -> str:
    """Return a digest of what the campaign's runs depend on (not how many there are)."""
    described = {
        "seed": campaign.seed,
        "duration": campaign.duration,
        "start": [s.text for s in campaign.start],
        "speed": campaign.speed,
        "noise": campaign.noise,
        "sensors": [[p.sensor.text, p.rate, p.count, p.hold, p.within, p.keep] for p in campaign.sensors],
        "hidden": [
            [h.name.text, h.opens_at, [[r.text for r in c] for c in h.seen_from or ()]]
            for h in campaign.hidden
        ],
        "missions": [[m.name, m.digest] for m in missions],
    }
    return hashlib.sha256(json.dumps(described, sort_keys=True).encode()).hexdigest()


def claim(output: Path, digest: str) -> None:
    """Make the output folder this campaign's, or raise Mismatch when it holds another's runs."""
    state = output / STATE
    if state.is_file():
        try:
            written = json.loads(state.read_text(encoding="utf-8")).get("campaign")
        except (ValueError, AttributeError):
            written = None
        if written != digest:
            raise Mismatch(
                f"{output} holds the runs of another campaign (or of this one before its file or a"
                " scenario changed)"
            )
        return
    if (output / table.RESULTS).exists() or (output / table.PARTS).exists():
        raise Mismatch(f"{output} holds runs of a campaign it does not name ({STATE} is missing)")
    output.mkdir(parents=True, exist_ok=True)
    temporary = output / f".{STATE}.{os.getpid()}.tmp"
    temporary.write_text(
        json.dumps({"format": "hindsight-campaign-state", "version": 1, "campaign": digest}) + "\n",
        encoding="utf-8",
    )
    os.replace(temporary, state)


def run_campaign(
    campaign: Campaign,
    missions: Sequence[Mission],
    output: Path,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    runs: int | None = None,
    progress: bool = False,
    stderr: TextIO,
    on_row: Callable[[int], None] | None = None,
) -> Finished:
    """Run every run of the campaign not yet in `output`; return every row. Raises Mismatch.

    `on_row(n)` is called after the n-th row of this call arrives (the tests kill a worker there)."""
    keys = _keys(campaign, missions, runs)
    digest = identity(campaign, missions)
    claim(output, digest)
    wanted = set(keys)
    done = {key: row for key, row in table.read_done(output).items() if key in wanted}
    skipped = len(done)
    if done:
        print(f"resuming: {len(done)} of {len(keys)} runs already done, skipped", file=stderr)
    began = time.perf_counter()
    threads = 0
    if skipped < len(keys):
        todo = _drawn(campaign, missions, runs, dict(done))
        threads = _run_tasks(
            todo, done, output, digest, workers, scheduler, progress, stderr, on_row, len(keys), skipped
        )
    seconds = time.perf_counter() - began
    rows = [done[key] for key in keys]
    written = table.write_results(output, rows, [m.name for m in missions])
    ordered = tuple(written.to_pylist())
    return Finished(written, ordered, skipped, len(keys) - skipped, seconds, threads)


def _local_cluster(workers: int) -> Any:
    """Start the embedded cluster: single-threaded worker processes, forked on Linux, else spawned.

    A forked worker starts with the modules this process has loaded (the runtime, the solver): two
    workers ready in 1.2-1.8 s against 30-32 s spawned, on a loaded 2-core machine
    (docs/decisions/0081-local-cluster-forks.md)."""
    import multiprocessing

    import dask
    from distributed import LocalCluster

    linux = sys.platform.startswith("linux")  # macOS offers fork, but forking its frameworks is unsafe
    method = "fork" if linux and "fork" in multiprocessing.get_all_start_methods() else "spawn"
    with dask.config.set({"distributed.worker.multiprocessing-method": method}):
        return LocalCluster(  # type: ignore[no-untyped-call]
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            dashboard_address=":0",  # none is served without bokeh; any free port, never a warning
            silence_logs=logging.CRITICAL,
        )


def _per_task(walls: Sequence[float]) -> int:
    """Return how many runs a task should carry so that it lasts about TASK_SECONDS (runs much shorter
    than the scheduler's round trip would otherwise leave the workers waiting on it)."""
    if not walls:
        return 1
    mean = sum(walls) / len(walls)
    return max(1, min(MAX_PER_TASK, int(TASK_SECONDS / mean))) if mean > 0 else MAX_PER_TASK


def _run_tasks(
    todo: Iterator[Task],
    done: dict[str, Row],
    output: Path,
    digest: str,
    workers: int | None,
    scheduler: str | None,
    progress: bool,
    stderr: TextIO,
    on_row: Callable[[int], None] | None,
    total: int,
    skipped: int,
) -> int:
    """Send the tasks to the cluster, keep each run's first row in `done`; return the cluster's threads."""
    from distributed import Client, as_completed
    from tqdm import tqdm  # type: ignore[import-untyped]

    cluster = None
    if scheduler is not None:
        client = Client(scheduler, timeout="20s")  # type: ignore[no-untyped-call]
    else:
        cluster = _local_cluster(workers or os.cpu_count() or 1)
        client = Client(cluster)  # type: ignore[no-untyped-call]
    bar = tqdm(
        total=total,
        initial=skipped,
        unit="run",
        disable=not progress,
        file=stderr,
        dynamic_ncols=True,
    )
    failures = sum(not row["ok"] for row in done.values())
    buffer: list[Row] = []
    number = table.next_part(output)
    flushed = time.monotonic()
    try:
        threads = sum(client.nthreads().values())  # type: ignore[no-untyped-call]
        window = max(MIN_WINDOW, WINDOW_PER_THREAD * threads)
        per_task = 1  # runs a task carries: grows so that a task lasts about TASK_SECONDS
        walls: list[float] = []
        by_key: dict[str, tuple[Task, ...]] = {}
        stream = as_completed()  # type: ignore[no-untyped-call]

        def submit() -> None:
            while len(by_key) < window:
                batch = tuple(islice(todo, per_task))
                if not batch:
                    return
                first = batch[0].params
                key = f"hindsight-runs-{digest[:16]}-{first.scenario}-{first.run}-{len(batch)}"
                by_key[key] = batch
                stream.add(client.submit(execute_all, batch, key=key, pure=False, retries=0))  # type: ignore[no-untyped-call]

        submit()
        arrived = 0
        for future in stream:
            batch = by_key.pop(future.key, ())
            try:
                rows = future.result()
            except Exception as error:  # the cluster gave up on the task (a worker died on it repeatedly)
                rows = [error_row(t.params, f"{type(error).__name__}: {error}", 0.0) for t in batch]
            future.release()
            for task, row in zip(batch, rows, strict=True):
                if task.params.key in done:  # a result already taken: never counted twice
                    continue
                done[task.params.key] = row
                buffer.append(row)
                walls.append(row["wall_time_s"])
                failures += not row["ok"]
                arrived += 1
                bar.update(1)
                bar.set_postfix(failed=failures, refresh=False)
                if on_row is not None:
                    on_row(arrived)
            if len(buffer) >= FLUSH_ROWS or time.monotonic() - flushed >= FLUSH_SECONDS:
                table.write_part(output, buffer, number)
                number, buffer, flushed = number + 1, [], time.monotonic()
                now = sum(client.nthreads().values())  # type: ignore[no-untyped-call]
                window = max(MIN_WINDOW, WINDOW_PER_THREAD * now)  # workers that joined or left
                per_task = _per_task(walls)
            submit()
        return threads
    finally:
        if buffer:  # what finished is kept, also when the campaign was stopped
            table.write_part(output, buffer, number)
        bar.close()
        client.close()  # type: ignore[no-untyped-call]
        if cluster is not None:
            cluster.close()
