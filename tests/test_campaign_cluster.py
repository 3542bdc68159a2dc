"""A campaign on a separately started Dask cluster: a real `dask scheduler` and `dask worker`
processes (`--scheduler`), never a mock. Its results table, leaving out the wall times, is the same
bytes as the runs done one after another in this process; and a worker killed mid-campaign costs
nothing: its runs are done elsewhere, none is lost or counted twice.

The worker processes start afresh (they import the runtime and the solver, and synthesize the mission
once each), so this module takes a minute of wall time on a loaded 2-core machine; it runs with
HINDSIGHT_SLOW=1 (as `make bench` sets it) and is skipped otherwise.
"""

from __future__ import annotations

import io
import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pyarrow.parquet as pq  # type: ignore[import-untyped]
import pytest

from hindsight.campaign import driver, missions, table, worker
from hindsight.campaign.campaign_file import open_campaign
from hindsight.compiler.diagnostics import Diagnostics
from tests.test_campaign import small_campaign

pytestmark = pytest.mark.skipif(
    os.environ.get("HINDSIGHT_SLOW") != "1",
    reason="starts dask scheduler and worker processes (a minute): set HINDSIGHT_SLOW=1 (make bench)",
)

REPO = Path(__file__).resolve().parent.parent
DASK = Path(sys.executable).with_name("dask")
SMALL = small_campaign(runs=10, seed=11)


class Cluster:
    """A `dask scheduler` process and the `dask worker` processes started on it (single-threaded,
    without a nanny: killing a worker's process kills the worker)."""

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        self.file = folder / "scheduler.json"
        self.processes: list[subprocess.Popen[bytes]] = []
        self.scheduler = self._start("scheduler", "--scheduler-file", str(self.file), "--port", "0")
        deadline = time.monotonic() + 120
        while not self.file.is_file() and time.monotonic() < deadline:
            time.sleep(0.2)
        self.address = str(json.loads(self.file.read_text(encoding="utf-8"))["address"])

    def _start(self, *args: str) -> subprocess.Popen[bytes]:
        log = (self.folder / f"{args[0]}-{len(self.processes)}.log").open("wb")
        process = subprocess.Popen(
            [str(DASK), *args, "--no-dashboard"], stdout=log, stderr=subprocess.STDOUT, cwd=REPO
        )
        self.processes.append(process)
        return process

    def worker(self, name: str) -> subprocess.Popen[bytes]:
        return self._start("worker", self.address, "--nthreads", "1", "--no-nanny", "--name", name)

    def wait_for(self, count: int) -> None:
        from distributed import Client

        with Client(self.address, timeout="60s") as client:  # type: ignore[no-untyped-call]
            client.wait_for_workers(count, timeout=180)

    def close(self) -> None:
        for process in reversed(self.processes):
            if process.poll() is None:
                process.terminate()
        for process in self.processes:
            try:
                process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()


@pytest.fixture(scope="module")
def cluster(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Cluster]:
    started = Cluster(tmp_path_factory.mktemp("dask"))
    try:
        started.worker("a")
        started.worker("b")
        started.wait_for(2)
        yield started
    finally:
        started.close()


@pytest.fixture(scope="module")
def small(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("campaign") / "small.campaign.yaml"
    path.write_text(SMALL, encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def expected(small: Path) -> bytes:
    """The table of the campaign's runs done one after another in this process, without a cluster."""
    campaign = open_campaign(small)
    found = missions.load(campaign, Diagnostics())
    assert found is not None
    rows = [worker.execute(task) for task in driver.tasks(campaign, found)]
    return table.deterministic_bytes(table.to_table(rows))


def test_the_scheduler_option_gives_the_same_table(cluster: Cluster, small: Path, expected: bytes) -> None:
    out = small.parent / "on-scheduler"
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "hindsight",
            "campaign",
            str(small),
            "-o",
            str(out),
            "--scheduler",
            cluster.address,
        ],
        capture_output=True,
        text=True,
        check=False,
        cwd=REPO,
    )
    assert "Traceback" not in done.stderr and "10 runs:" in done.stdout, done.stderr
    written = pq.read_table(out / "results.parquet")
    assert written.num_rows == 10
    assert table.deterministic_bytes(written) == expected
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert summary["wall"]["threads"] == 2


def test_a_worker_killed_mid_campaign_costs_nothing(cluster: Cluster, small: Path, expected: bytes) -> None:
    from distributed import Client

    doomed = cluster.worker("doomed")
    cluster.wait_for(3)
    campaign = open_campaign(small)
    found = missions.load(campaign, Diagnostics())
    assert found is not None
    held: list[int] = []
    with Client(cluster.address, timeout="60s") as watcher:  # type: ignore[no-untyped-call]

        def kill_when_busy(arrived: int) -> None:
            if held or doomed.poll() is not None:
                return
            info = watcher.scheduler_info()
            address = next(a for a, w in info["workers"].items() if w["name"] == "doomed")
            busy = watcher.processing(workers=[address])[address]
            if busy:  # it is running a run (or holds one): kill it now
                held.append(len(busy))
                doomed.send_signal(signal.SIGKILL)
                doomed.wait()

        out = small.parent / "killed"
        finished = driver.run_campaign(
            campaign, found, out, scheduler=cluster.address, stderr=io.StringIO(), on_row=kill_when_busy
        )
    assert held, "the worker to kill never held a run"
    assert doomed.returncode == -signal.SIGKILL
    assert finished.ran == 10 and len(finished.rows) == 10
    assert [row["run"] for row in finished.rows] == list(range(10))  # each once
    assert all(row["error"] is None for row in finished.rows)
    assert table.deterministic_bytes(pq.read_table(out / "results.parquet")) == expected
