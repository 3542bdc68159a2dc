"""Benchmark campaigns on Dask: throughput with 1 and 2 worker processes, and the scheduler's overhead
per task. Prints a markdown table; bench/results/campaigns.md records the figures.

    .venv/bin/python bench/campaign.py [--campaign specs/restaurant.campaign.yaml] [--runs 24] [--noop 1000]
    .venv/bin/python bench/campaign.py --cpu [--runs 3]

`--cpu`: for each bundled campaign, the CPU seconds of its mission's one synthesis and of a run (its
first runs, in this process): what a worker spends, whatever the machine's load.

- `in-process`: the campaign's runs one after another in this process, no Dask (the peer).
- `1 worker`, `2 workers`: the same runs on an embedded LocalCluster (`hindsight.campaign.driver`), each
  in a fresh output folder. `steady` is the rate between the first and the last row (cluster start-up
  and each worker's one synthesis excluded); `total` includes them.
- `overhead`: `--noop` tasks that do nothing, sent through the same windowed submit / as_completed loop
  on a 1-worker LocalCluster: the wall seconds per task are what the scheduler and the transport add;
  the CPU seconds of this process (client and scheduler) per task bound one scheduler's rate.
"""

from __future__ import annotations

import argparse
import io
import os
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from hindsight.campaign import driver, missions, worker  # noqa: E402
from hindsight.campaign.campaign_file import open_campaign  # noqa: E402
from hindsight.compiler.diagnostics import Diagnostics  # noqa: E402


def _noop(k: int) -> int:
    return k


def cluster_rate(campaign: Any, found: Any, workers: int, runs: int) -> tuple[float, float]:
    """Return (steady runs/s, total runs/s) of the campaign on a LocalCluster of `workers`."""
    stamps: list[float] = []
    with tempfile.TemporaryDirectory() as folder:
        began = time.perf_counter()
        driver.run_campaign(
            campaign,
            found,
            Path(folder),
            workers=workers,
            runs=runs,
            stderr=io.StringIO(),
            on_row=lambda _: stamps.append(time.perf_counter()),
        )
        total = time.perf_counter() - began
    steady = (len(stamps) - 1) / (stamps[-1] - stamps[0]) if len(stamps) > 1 else float("nan")
    return steady, runs / total


def overhead(tasks: int) -> tuple[float, float]:
    """Return the wall seconds and this process's CPU seconds (the client and the LocalCluster's
    scheduler, which runs in it) per no-op task on a 1-worker LocalCluster, submitted in a window."""
    from distributed import Client, as_completed

    cluster = driver._local_cluster(1)
    client = Client(cluster)  # type: ignore[no-untyped-call]
    try:
        client.submit(_noop, -1).result()  # warm: the function is sent once
        window = 8
        began, cpu = time.perf_counter(), time.process_time()
        queue = iter(range(tasks))
        stream = as_completed([client.submit(_noop, next(queue), pure=False) for _ in range(window)])  # type: ignore[no-untyped-call]
        for _ in stream:
            k = next(queue, None)
            if k is not None:
                stream.add(client.submit(_noop, k, pure=False))  # type: ignore[no-untyped-call]
        return (time.perf_counter() - began) / tasks, (time.process_time() - cpu) / tasks
    finally:
        client.close()  # type: ignore[no-untyped-call]
        cluster.close()


def cpu_table(runs: int) -> None:
    print("| campaign | synthesis CPU s | CPU s per run |")
    print("|---|---|---|")
    for path in sorted((ROOT / "specs").glob("*.campaign.yaml")):
        campaign = open_campaign(path)
        found = missions.load(campaign, Diagnostics())
        assert found is not None
        tasks = driver.tasks(campaign, found, runs)
        began = time.process_time()
        worker._mission(tasks[0])
        synthesis = time.process_time() - began
        began = time.process_time()
        for task in tasks:
            worker.execute(task)
        print(f"| {path.name} | {synthesis:.2f} | {(time.process_time() - began) / runs:.2f} |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--campaign", default=str(ROOT / "specs" / "restaurant.campaign.yaml"))
    parser.add_argument("--runs", type=int, default=24)
    parser.add_argument("--noop", type=int, default=1000)
    parser.add_argument("--cpu", action="store_true", help="CPU seconds per run of each bundled campaign")
    args = parser.parse_args()
    if args.cpu:
        cpu_table(args.runs)
        return
    campaign = open_campaign(args.campaign)
    found = missions.load(campaign, Diagnostics())
    assert found is not None
    tasks = driver.tasks(campaign, found, args.runs)
    worker._mission(tasks[0])  # the one synthesis, outside the timing
    began, cpu = time.perf_counter(), time.process_time()
    for task in tasks:
        worker.execute(task)
    alone = args.runs / (time.perf_counter() - began)
    cpu_per_run = (time.process_time() - cpu) / args.runs
    one = cluster_rate(campaign, found, 1, args.runs)
    two = cluster_rate(campaign, found, 2, args.runs)
    per_task, cpu_task = overhead(args.noop)
    load = os.getloadavg()[0]
    print(f"campaign {args.campaign}, {args.runs} runs; {os.cpu_count()} cores, load average {load:.1f}\n")
    print("| where | steady runs/s | total runs/s (with start-up) |")
    print("|---|---|---|")
    print(f"| in-process, no Dask | {alone:.2f} | - |")
    print(f"| LocalCluster, 1 worker | {one[0]:.2f} | {one[1]:.2f} |")
    print(f"| LocalCluster, 2 workers | {two[0]:.2f} | {two[1]:.2f} |")
    print(f"\nscaling 2 workers / 1 worker (steady): {two[0] / one[0]:.2f}")
    print(f"CPU seconds per run in-process: {cpu_per_run:.3f}")
    print(f"scheduler overhead per no-op task ({args.noop} tasks, window 8): {1000 * per_task:.2f} ms wall,")
    print(f"  {1000 * cpu_task:.2f} ms CPU of the client and scheduler process")


if __name__ == "__main__":
    main()
