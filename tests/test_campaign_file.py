"""The campaign file reader and its checks against the scenarios (no cluster): every problem of a
campaign is a located diagnostic (path:line:col, the line, a caret, a code, a hint), never a traceback;
a run's parameters depend only on the campaign's seed, the scenario and the run's number; and a run's
replay scenario holds exactly the run."""

from __future__ import annotations

import dataclasses
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from hindsight.campaign import missions
from hindsight.campaign.campaign_file import Campaign, read_campaign
from hindsight.campaign.driver import tasks
from hindsight.campaign.sampling import draw
from hindsight.compiler.diagnostics import Diagnostics, render_all
from hindsight.compiler.source import Source

REPO = Path(__file__).resolve().parent.parent
RESTAURANT = REPO / "specs" / "thesis" / "listing3_restaurant.scenario.yaml"
CLASSROOM = REPO / "specs" / "thesis" / "listing2_classroom.scenario.yaml"


def check(text: str, name: str = "t.campaign.yaml") -> str:
    """Read a campaign text and check it against its scenarios; return the rendered diagnostics."""
    diagnostics = Diagnostics()
    campaign = read_campaign(Source(name, text), diagnostics)
    if campaign is not None and not diagnostics.has_errors:
        missions.load(campaign, diagnostics)
    return render_all(diagnostics.items)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        (
            f"scenario: {RESTAURANT}\nrunz: 3\nseed: 1\n",
            "t.campaign.yaml:2:1: error: unknown key 'runz' in the campaign [campaign-schema]\n"
            "     2 | runz: 3\n       | ^^^^\n  hint: did you mean 'runs'?\n",
        ),
        (
            f"scenario: {RESTAURANT}\nruns: 3\n",
            "error: the campaign has no 'seed' [campaign-schema]",
        ),
        ("runs: 3\nseed: 1\n", "error: the campaign has no 'scenario' [campaign-schema]"),
        (f"scenario: {RESTAURANT}\nruns: 0\nseed: 1\n", "2:7: error: 'runs' must be a whole number from 1"),
        (f"scenario: {RESTAURANT}\nruns: 2.5\nseed: 1\n", "2:7: error: 'runs' must be a whole number"),
        (
            f"scenarios: [{RESTAURANT}, {CLASSROOM}]\nruns: 600000\nseed: 1\n",
            "2:7: error: 600,000 runs of 2 scenarios is more than 1,000,000 runs [campaign-schema]",
        ),
        ("scenario: [a\n", "error: the campaign is not YAML: expected ',' or ']'"),
        ("- 1\n", "1:1: error: a campaign is a mapping [campaign-schema]"),
        (
            f"scenario: {RESTAURANT}\nruns: 3\nseed: 1\nvary:\n  speed: [2, 1]\n",
            "5:10: error: 'speed': the low end 2 is above the high end 1 [campaign-schema]",
        ),
        (
            f"scenario: {RESTAURANT}\nruns: 3\nseed: 1\nvary:\n  sensors:\n    order: {{rate: 0, for: 1}}\n",
            "6:19: error: 'rate' must be a number, pulses per simulated second, above 0",
        ),
        (
            f"scenario: {RESTAURANT}\nruns: 3\nseed: 1\nvary:\n  sensors:\n    order: {{count: 1}}\n",
            "error: the pulses of 'order' have no 'for' [campaign-schema]",
        ),
        (
            f"scenario: {RESTAURANT}\nruns: 3\nseed: 1\nvary:\n  sensors:\n"
            "    order: {rate: 1, count: 1, for: 1}\n",
            "error: the pulses of 'order' need 'rate' or 'count', one of them",
        ),
        (
            f"scenario: {RESTAURANT}\nruns: 3\nseed: 1\nvary:\n  sensors:\n"
            "    order: {rate: 100, for: 1, within: [0, 100]}\n",
            "is more than 1,000",
        ),
        (
            f"scenario: {RESTAURANT}\nruns: 3\nseed: 1\nvary:\n  start: [entrance, kitchn]\n",
            "5:21: error: scenario 'listing3_restaurant' has no region 'kitchn' [unknown-name]\n"
            "     5 |   start: [entrance, kitchn]\n       |                     ^^^^^^\n"
            "  hint: did you mean 'kitchen'?\n",
        ),
        (
            f"scenario: {RESTAURANT}\nruns: 3\nseed: 1\nvary:\n  sensors:\n    truk: {{count: 1, for: 1}}\n",
            "6:5: error: scenario 'listing3_restaurant' has no sensor 'truk' [unknown-name]",
        ),
        (
            f"scenario: {RESTAURANT}\nruns: 3\nseed: 1\nvary:\n  hidden: {{x: {{opens_at: 3}}}}\n",
            "hint: it has no hidden regions",
        ),
        (
            f"scenario: {CLASSROOM}\nruns: 3\nseed: 1\nvary:\n  sensors:\n"
            "    newOffice: {count: 1, for: 2}\n",
            "6:5: error: 'newOffice' is a new-region sensor of scenario 'listing2_classroom'",
        ),
        (
            f"scenario: {CLASSROOM}\nruns: 3\nseed: 1\nvary:\n  hidden:\n"
            "    new4: {seen_from: [[hall9]]}\n",
            "6:25: error: scenario 'listing2_classroom' has no region 'hall9' [unknown-name]",
        ),
        (
            "scenario: nothere.scenario.yaml\nruns: 3\nseed: 1\n",
            "1:11: error: cannot read scenario 'nothere.scenario.yaml': no such file [scenario-not-found]",
        ),
        (
            f"scenarios: [{RESTAURANT}, {RESTAURANT}]\nruns: 3\nseed: 1\n",
            "error: two scenarios are named 'listing3_restaurant' [campaign-schema]",
        ),
    ],
)
def test_a_wrong_campaign_is_a_located_diagnostic(text: str, expected: str) -> None:
    assert expected in check(text)


def test_the_bundled_campaigns_are_clean() -> None:
    for path in sorted((REPO / "specs").glob("*.campaign.yaml")):
        assert check(path.read_text(encoding="utf-8"), str(path)) == "", path


def test_the_command_reports_a_wrong_campaign_without_a_traceback(tmp_path: Path) -> None:
    bad = tmp_path / "bad.campaign.yaml"
    bad.write_text(f"scenario: {RESTAURANT}\nruns: -1\nseed: 1\n", encoding="utf-8")
    done = subprocess.run(
        [sys.executable, "-m", "hindsight", "campaign", str(bad), "-o", str(tmp_path / "out")],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 1, done.stderr
    assert f"{bad}:2:7: error: 'runs' must be a whole number" in done.stderr
    assert "Traceback" not in done.stderr and not (tmp_path / "out").exists()


def _campaign(text: str) -> tuple[Campaign, tuple[missions.Mission, ...]]:
    diagnostics = Diagnostics()
    campaign = read_campaign(Source("t.campaign.yaml", text), diagnostics)
    assert campaign is not None
    found = missions.load(campaign, diagnostics)
    assert found is not None, render_all(diagnostics.items)
    return campaign, found


VARIED = (
    f"scenario: {CLASSROOM}\nruns: 50\nseed: 7\nvary:\n  start: [classroom1, hall1]\n  speed: [0.8, 1.2]\n"
    "  noise: [0, 0.05]\n  sensors:\n    hazardous: {rate: 0.02, for: [1, 5], within: [10, 170]}\n"
    "    assignment: {count: 2, for: [3, 9]}\n  hidden:\n"
    "    new4: {opens_at: [10, 90], seen_from: [[hall1], [hall2]]}\n"
)


def test_a_run_is_drawn_from_the_seed_the_scenario_and_its_number_alone() -> None:
    campaign, found = _campaign(VARIED)
    mission = found[0]
    every = tasks(campaign, found)
    assert [t.params.run for t in every] == list(range(50))
    again = draw(campaign, mission.name, 31, mission.scenario.duration, mission.initial)
    assert again == every[31].params  # alone, out of order: the same run
    assert len({t.params for t in every}) == 50  # and the runs differ
    for task in every:
        params = task.params
        assert params.start in ("classroom1", "hall1")
        assert params.speed is not None and 0.8 <= params.speed <= 1.2
        assert all(10 <= p.at < 170 for p in params.pulses if p.sensor == "hazardous")
        assert sum(p.sensor == "assignment" for p in params.pulses) == 2
        assert params.hidden[0].seen_from in (("hall1",), ("hall2",))
    other = dataclasses.replace(campaign, seed=8)
    assert tasks(other, found)[31].params != every[31].params


def test_a_replay_scenario_is_the_run(tmp_path: Path) -> None:
    """The scenario file written for a run reads back as the scenario the run ran (runtime's reader)."""
    from hindsight.runtime.prepare import open_scenario

    campaign, found = _campaign(VARIED)
    mission = found[0]
    params = tasks(campaign, found)[12].params
    folder = tmp_path / "replay"
    folder.mkdir()
    path = folder / missions.replay_name(params)
    path.write_text(missions.replay_text(mission, params, folder, "t.campaign.yaml"), encoding="utf-8")
    replayed = open_scenario(path)
    ran = missions.variant(mission.scenario, params)
    for key in ("start", "seed", "speed", "noise", "duration", "sensors", "events", "hidden", "size_classes"):
        assert getattr(replayed, key) == getattr(ran, key), key
    assert ran.events != mission.scenario.events and ran.hidden != mission.scenario.hidden
    spec = yaml.safe_load(path.read_text(encoding="utf-8"))["spec"]
    assert (folder / spec).resolve() == REPO / "specs/thesis/listing2_classroom.spec"


@pytest.mark.parametrize(
    ("options", "expected"),
    [
        (["--scheduler", "http//x::"], "error: --scheduler 'http//x::': invalid address"),
        (["--scheduler", "tcp://127.0.0.1:8786", "--workers", "2"], "--workers is for the local cluster"),
        (["--runs", "1000001"], "error: --runs 1,000,001 of 1 scenarios is more than 1,000,000 runs"),
    ],
)
def test_a_wrong_option_is_a_usage_error(
    options: list[str], expected: str, capsys: pytest.CaptureFixture[str]
) -> None:
    from hindsight import cli

    assert cli.main(["campaign", str(REPO / "specs" / "restaurant.campaign.yaml"), *options]) == 2
    assert expected in capsys.readouterr().err
