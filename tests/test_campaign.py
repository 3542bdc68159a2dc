"""`hindsight campaign` on a real Dask `LocalCluster` (worker processes, never a mock): the three
outputs, resuming, the same table on 1 worker or 2, a raising run as an error row, and the bundled
campaigns' reports on a few runs each, their worst run replayed alone by its scenario file.

The runs are short (a 40 s restaurant) so the module stays within seconds of CPU; the campaign against
separately started `dask scheduler` and `dask worker` processes, one killed mid-campaign, is in
tests/test_campaign_cluster.py.
"""

from __future__ import annotations

import dataclasses
import html
import io
import itertools
import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pyarrow.parquet as pq  # type: ignore[import-untyped]
import pytest

from hindsight.campaign import driver, missions, table
from hindsight.campaign.campaign_file import Campaign, open_campaign
from hindsight.campaign.report import figures, report_html, summary_json
from hindsight.compiler.diagnostics import Diagnostics
from hindsight.runtime.scenario import Named
from tests.in_process import Ran, hindsight  # in this process: its cluster's workers fork from it

REPO = Path(__file__).resolve().parent.parent
RESTAURANT = REPO / "specs" / "thesis" / "listing3_restaurant.scenario.yaml"


def small_campaign(runs: int, seed: int) -> str:
    """A short restaurant campaign: `runs` runs from `seed`, the speed and three sensors varied."""
    return f"""\
scenario: {RESTAURANT}
runs: {runs}
seed: {seed}
duration: 40
vary:
  speed: [0.8, 1.3]
  sensors:
    truck: {{count: 1, within: [0, 30], for: [0.5, 3]}}
    customer: {{rate: 0.05, for: [1, 4]}}
    order: {{rate: 0.05, for: [0.5, 2]}}
"""


SMALL = small_campaign(runs=6, seed=3)


def load(path: Path) -> tuple[Campaign, tuple[missions.Mission, ...]]:
    campaign = open_campaign(path)
    found = missions.load(campaign, Diagnostics())
    assert found is not None
    return campaign, found


@pytest.fixture(scope="module")
def small(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("campaign") / "small.campaign.yaml"
    path.write_text(SMALL, encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def cluster() -> Iterator[str]:
    """One real single-worker LocalCluster (a forked worker process), shared by the in-process tests."""
    local: Any = driver._local_cluster(1)
    try:
        yield local.scheduler_address
    finally:
        local.close()


@pytest.fixture(scope="module")
def two_workers(small: Path) -> tuple[Path, Ran]:
    """The command on the embedded cluster of two worker processes."""
    out = small.parent / "out2"
    return out, hindsight("campaign", str(small), "-o", str(out), "--workers", "2")


def test_the_command_writes_the_table_the_report_and_the_summary(
    two_workers: tuple[Path, Ran],
) -> None:
    out, done = two_workers
    assert "Traceback" not in done.stderr
    rows = pq.read_table(out / "results.parquet").to_pylist()
    assert [(row["scenario"], row["run"]) for row in rows] == [("listing3_restaurant", k) for k in range(6)]
    assert done.returncode == (0 if all(row["ok"] for row in rows) else 1), done.stderr
    assert all(row["end"] == "duration" and row["error"] is None for row in rows)
    assert {goal["goal"] for goal in rows[0]["goals"]} >= {"Go to check_in_desk"}
    assert all(row["wall_time_s"] > 0 for row in rows)
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert summary["runs"] == 6 and summary["wall"]["threads"] == 2
    assert summary["ok"] == sum(row["ok"] for row in rows)
    (scenario,) = summary["scenarios"]
    goal = next(g for g in scenario["goals"] if g["goal"] == "Go to check_in_desk")
    met = sum(1 for row in rows for g in row["goals"] if g["goal"] == goal["goal"] and g["met"])
    assert goal["met_runs"] == met and goal["success_rate"] == round(met / 6, 4)
    page = (out / "report.html").read_text(encoding="utf-8")
    assert "<svg" in page and "Success rate per goal" in page and "Worst runs" in page
    assert "<script" not in page and "http" not in page.replace("http://www.w3.org", "")  # nothing fetched
    assert f"hindsight run {out}/replay/listing3_restaurant-run" in page
    assert "6 runs:" in done.stdout and f"wrote {out}/" in done.stdout


def test_the_same_command_again_resumes(small: Path, two_workers: tuple[Path, Ran]) -> None:
    out, _ = two_workers
    before = table.deterministic_bytes(pq.read_table(out / "results.parquet"))
    again = hindsight("campaign", str(small), "-o", str(out), "--workers", "2")
    assert "resuming: 6 of 6 runs already done, skipped" in again.stderr
    assert "0 done now" in again.stdout and "6 found done before" in again.stdout
    assert table.deterministic_bytes(pq.read_table(out / "results.parquet")) == before
    other = small.with_name("other.campaign.yaml")  # another campaign: the folder is refused
    other.write_text(SMALL.replace("seed: 3", "seed: 4"), encoding="utf-8")
    campaign, found = load(other)
    with pytest.raises(driver.Mismatch, match="holds the runs of another campaign"):
        driver.run_campaign(campaign, found, out, stderr=io.StringIO())


def test_one_worker_or_two_give_the_same_table_and_more_runs_resume(
    small: Path, two_workers: tuple[Path, Ran], cluster: str
) -> None:
    out2, _ = two_workers
    campaign, found = load(small)
    out1 = small.parent / "out1"
    log = io.StringIO()
    first = driver.run_campaign(campaign, found, out1, scheduler=cluster, runs=4, stderr=log)
    assert first.ran == 4 and first.skipped == 0 and log.getvalue() == ""
    rest = driver.run_campaign(campaign, found, out1, scheduler=cluster, stderr=log)  # in the file: 6
    assert rest.ran == 2 and rest.skipped == 4
    assert "resuming: 4 of 6 runs already done, skipped" in log.getvalue()
    one = table.deterministic_bytes(pq.read_table(out1 / "results.parquet"))
    two = table.deterministic_bytes(pq.read_table(out2 / "results.parquet"))
    assert one == two
    assert not (out1 / table.PARTS).exists()
    from distributed import Client

    with Client(cluster) as client:  # type: ignore[no-untyped-call]
        cached = client.run(_missions_cached)  # type: ignore[no-untyped-call]
    assert list(cached.values()) == [1]  # its 6 runs in two calls: the mission synthesized once


def _missions_cached() -> int:
    from hindsight.campaign import worker

    return len(worker._MISSIONS)


def test_runs_carried_several_to_a_task_give_the_same_table(
    small: Path,
    two_workers: tuple[Path, Ran],
    cluster: str,
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    out2, _ = two_workers
    monkeypatch.setattr(driver, "TASK_SECONDS", 1000.0)  # after the first rows: the rest in one task
    monkeypatch.setattr(driver, "FLUSH_SECONDS", 0.0)  # the runs per task set again at every row
    monkeypatch.setattr(driver, "MIN_WINDOW", 1)  # one task in flight: the first run goes alone
    monkeypatch.setattr(driver, "WINDOW_PER_THREAD", 1)
    sizes: list[int] = []

    def counted(runs: Iterator[Any], count: int) -> Iterator[Any]:  # how the driver cuts its tasks
        batch = list(itertools.islice(runs, count))
        sizes.append(len(batch))
        return iter(batch)

    monkeypatch.setattr(driver, "islice", counted)
    campaign, found = load(small)
    out = small.parent / "batched"
    driver.run_campaign(campaign, found, out, scheduler=cluster, stderr=io.StringIO())
    assert max(sizes) > 1 and sum(sizes) == 6
    batched = table.deterministic_bytes(pq.read_table(out / "results.parquet"))
    assert batched == table.deterministic_bytes(pq.read_table(out2 / "results.parquet"))


def test_a_run_that_raises_is_an_error_row_and_the_campaign_goes_on(small: Path, cluster: str) -> None:
    campaign, found = load(small)
    nowhere = Named("nowhere", campaign.scenarios[0].span)  # past the checks: the run itself raises
    broken = dataclasses.replace(campaign, start=(nowhere, Named("entrance", nowhere.span)))
    out = small.parent / "broken"
    finished = driver.run_campaign(broken, found, out, scheduler=cluster, runs=4, stderr=io.StringIO())
    ends = {row["run"]: (row["start"], row["end"], row["error"]) for row in finished.rows}
    assert len(ends) == 4
    raised = [run for run, (start, _, _) in ends.items() if start == "nowhere"]
    assert raised and len(raised) < 4  # some runs raise, the others run
    for start, end, error in ends.values():
        if start == "nowhere":
            assert end == "error" and "nowhere" in error
        else:
            assert end == "duration" and error is None
    shown = figures(finished.rows, found, (), out, "broken", seconds=1.0, threads=1, skipped=0)
    assert shown["errors"] == len(raised) and shown["worst"][0]["why"].startswith("error: ")
    assert "error: " in report_html(shown)


@pytest.mark.parametrize(("name", "runs"), [("restaurant", 2), ("example1", 2), ("classroom", 1)])
def test_a_bundled_campaign_reports_and_its_worst_run_replays_alone(
    name: str, runs: int, cluster: str, tmp_path: Path
) -> None:
    from hindsight.backends.synthesis import synthesize_verified
    from hindsight.campaign.outcome import summarize
    from hindsight.runtime.prepare import open_scenario
    from hindsight.runtime.resynthesizer import Resynthesizer
    from hindsight.runtime.run import run

    path = REPO / "specs" / f"{name}.campaign.yaml"
    campaign, found = load(path)
    finished = driver.run_campaign(
        campaign, found, tmp_path, scheduler=cluster, runs=runs, stderr=io.StringIO()
    )
    replaced = tuple(p.sensor.text for p in campaign.sensors if not p.keep)
    shown = figures(finished.rows, found, replaced, tmp_path, str(path), seconds=1.0, threads=1, skipped=0)
    summary = json.loads(summary_json(shown))
    assert summary["runs"] == runs and summary["errors"] == 0
    (scenario,) = summary["scenarios"]
    assert scenario["goals"] and all(0 <= g["success_rate"] <= 1 for g in scenario["goals"])
    page = report_html(shown)
    assert page.count("<svg") >= 2 and all(html.escape(g["goal"]) in page for g in scenario["goals"])
    worst = shown["worst"][0]
    replay = Path(worst["replay"].removeprefix("hindsight run "))
    assert replay.is_file()
    row = next(r for r in finished.rows if r["run"] == worst["run"])
    alone = open_scenario(replay)  # the run alone, from its file
    spec = alone.compilation.spec
    solved = synthesize_verified(spec, source_path=alone.compilation.unit.source.path)
    automaton = getattr(solved, "automaton", None)
    assert automaton is not None
    hook = Resynthesizer(alone.compilation, alone.source)
    trace = run(alone, automaton, spec, resynthesize=hook)
    done = [s for s in hook.steps if s.compilation is not None and s.automaton is not None]
    outcome = summarize(
        trace,
        [spec, *(s.compilation.spec for s in done if s.compilation is not None)],
        [automaton, *(s.automaton for s in done if s.automaton is not None)],
    )
    assert outcome.end == row["end"] and outcome.violations == row["violations"]
    assert [(g.text, g.met, g.vacuous, g.first) for g in outcome.goals] == [
        (g["goal"], g["met"], g["vacuous"], g["first_s"]) for g in row["goals"]
    ]


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_a_progress_bar_shows_runs_done_failures_and_the_rate(small: Path, cluster: str) -> None:
    campaign, found = load(small)
    terminal = _Terminal()
    driver.run_campaign(
        campaign, found, small.parent / "bar", scheduler=cluster, runs=3, progress=True, stderr=terminal
    )
    shown = terminal.getvalue()
    assert "3/3" in shown and "failed=" in shown and ("run/s" in shown or "s/run" in shown)
