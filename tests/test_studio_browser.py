"""Hindsight Studio in a real browser: Playwright drives Debian's Chromium against a real uvicorn server.

The flows: open the Studio; type a typo and see it underlined with its hint; complete a
name; fix it and synthesize; see the verdict and the automaton; click a region to find its sentences;
run search and rescue and scrub the replay to a discovery; set a sensor in play mode and see the
robot's answer; open an unrealizable mission and see its core highlighted; drag a map vertex and see
the map reader's verdict. Each test takes screenshots as it goes (build/studio-screenshots/<test>/);
they are kept when the test fails, or always with HINDSIGHT_STUDIO_SCREENSHOTS=DIR. Without Chromium
(or Playwright) every test here is skipped, saying so.
"""

from __future__ import annotations

import contextlib
import re
import shutil
import socket
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest

from tests.test_runtime_sim import CORRIDOR as DEAD_END_MAP
from tests.test_runtime_sim import DEAD_END

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser") or "/usr/bin/chromium"
ROOT = Path(__file__).resolve().parent.parent
SHOTS = ROOT / "build" / "studio-screenshots"
TOKEN = "browser-test-token-42"

try:
    from playwright.sync_api import Browser, Page, expect, sync_playwright
except ImportError:  # pragma: no cover - the test extra installs it
    sync_playwright = None

pytestmark = pytest.mark.skipif(
    sync_playwright is None or not Path(CHROMIUM).exists(),
    reason="Studio browser tests need Playwright and Chromium (apt-get install chromium; .ci/run does)",
)

PATROL = """\
map: maps/example1.map.yaml
sensors: [person]
actions: [radio]
---
Robot starts in r0
Do radio if and only if you are sensing person
Visit r1
"""


@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("studio-browser") / "missions"
    shutil.copytree(ROOT / "specs", root, ignore=shutil.ignore_patterns("errors", "table-5.1"))
    (root / "patrol.spec").write_text(PATROL, encoding="utf-8")
    shutil.copy(root / "maps" / "example1.map.yaml", root / "maps" / "edit.map.yaml")
    (root / "edit.spec").write_text(PATROL.replace("example1", "edit"), encoding="utf-8")
    return root


@pytest.fixture(scope="module")
def server(folder: Path) -> Iterator[str]:
    import uvicorn

    from hindsight.studio.files import Folder
    from hindsight.studio.jobs import Jobs
    from hindsight.studio.server import create_app

    jobs = Jobs(max_running=2, timeout=60)
    app = create_app(Folder.at(folder), TOKEN, jobs)
    listener = socket.socket()
    listener.bind(("127.0.0.1", 0))
    port = listener.getsockname()[1]
    instance = uvicorn.Server(uvicorn.Config(app, log_level="warning", lifespan="on"))
    thread = threading.Thread(target=instance.run, kwargs={"sockets": [listener]}, daemon=True)
    thread.start()
    deadline = time.monotonic() + 10
    while not instance.started and time.monotonic() < deadline:
        time.sleep(0.02)
    yield f"http://127.0.0.1:{port}"
    instance.should_exit = True
    thread.join(timeout=5)
    jobs.shutdown()


@pytest.fixture(scope="module")
def browser() -> Iterator[Browser]:
    assert sync_playwright is not None
    with sync_playwright() as playwright:
        launched = playwright.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
        yield launched
        launched.close()


@pytest.fixture
def page(browser: Browser, server: str) -> Iterator[Page]:
    context = browser.new_context(viewport={"width": 1360, "height": 860})
    opened = context.new_page()
    errors: list[str] = []
    opened.on("pageerror", lambda error: errors.append(str(error)))
    opened.base_url = server  # type: ignore[attr-defined]
    yield opened
    context.close()
    assert not errors, f"the page raised: {errors}"


@contextlib.contextmanager
def screenshots(page: Page, name: str) -> Iterator[Callable[[str], None]]:
    """Yield shot(step): a screenshot per step; kept on failure (or with HINDSIGHT_STUDIO_SCREENSHOTS)."""
    import os

    keep = os.environ.get("HINDSIGHT_STUDIO_SCREENSHOTS")
    directory = Path(keep) if keep else SHOTS / name
    directory.mkdir(parents=True, exist_ok=True)
    taken: list[Path] = []

    def shot(step: str) -> None:
        path = directory / (f"{name}-{step}.png" if keep else f"{len(taken):02d}-{step}.png")
        page.screenshot(path=str(path))
        taken.append(path)

    try:
        yield shot
    except BaseException:
        shot("failure")
        raise
    if not keep:
        for path in taken:
            path.unlink(missing_ok=True)
        with contextlib.suppress(OSError):
            directory.rmdir()


def open_studio(page: Page, mission: str) -> None:
    base = page.base_url  # type: ignore[attr-defined]
    page.goto(f"{base}/?token={TOKEN}#open={mission}")
    expect(page.locator("#status")).to_contain_text(f"opened {mission}")
    # the live check compiles the mission: allow for a loaded machine (2 cores shared by test suites)
    expect(page.locator("#problems")).not_to_be_empty(timeout=30_000)


def place_caret(page: Page, offset: int) -> None:
    page.locator("textarea.source").evaluate(
        f"(area) => {{ area.focus(); area.setSelectionRange({offset}, {offset}); }}"
    )


def hover_first(page: Page, selector: str) -> None:
    box: Any = page.locator(selector).first.bounding_box()
    page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)


def synthesize(page: Page, verdict: str) -> None:
    page.locator(".tab[data-tab=synth]").click()
    page.locator("#synthesize").click()
    expect(page.locator(f"#verdict.{verdict}")).to_be_visible(timeout=45_000)


# ---------------------------------------------------------------- the flows


def test_a_page_without_the_token_is_refused(page: Page) -> None:
    response = page.goto(page.base_url + "/")  # type: ignore[attr-defined]
    assert response is not None and response.status == 403
    assert "token" in page.content()


def test_typo_underlined_with_hint_then_fixed_completed_and_synthesized(page: Page, folder: Path) -> None:
    with screenshots(page, "editor") as shot:
        open_studio(page, "patrol.spec")
        expect(page.locator("#problems")).to_contain_text("no problems")
        shot("opened")
        area = page.locator("textarea.source")
        place_caret(page, len(PATROL))
        page.keyboard.type("Visit r33\n")
        underline = page.locator(".highlight .err")
        expect(underline).to_have_text("r33")
        hover_first(page, ".highlight .err")
        tip = page.locator(".tip.shown")
        expect(tip).to_contain_text("unknown name 'r33'")
        expect(tip).to_contain_text("hint: did you mean 'r3'?")
        expect(page.locator("#problems .problem")).to_contain_text("patrol.spec:8:7")
        shot("typo-underlined")
        # fix it with completion: delete the typo, type a prefix, take the offered name
        for _ in range(3):  # the newline and "33": "Visit r" is left
            page.keyboard.press("Backspace")
        expect(page.locator(".completion.shown")).to_contain_text("r3")
        page.locator(".completion li", has_text="r3").first.click()
        expect(area).to_have_value(PATROL + "Visit r3")
        expect(page.locator("#problems")).to_contain_text("no problems")
        expect(page.locator(".highlight .err")).to_have_count(0)
        shot("fixed")
        # the explanation of the sentence under the caret
        place_caret(page, PATROL.index("Visit r1") + 2)
        area.press("ArrowRight")
        expect(page.locator("#explain")).to_contain_text("sys liveness")
        synthesize(page, "realizable")
        expect(page.locator("#verdict")).to_contain_text("solved in")
        expect(page.locator("#synth-result img[alt=automaton]")).to_be_visible()
        expect(page.locator("#synth-result .strategy-map line.move")).to_have_count(4)
        expect(page.locator("#synth-result")).to_contain_text("goal 1: Visit r3")
        shot("synthesized")
        page.locator("#save").click()
        expect(page.locator("#status")).to_contain_text("saved patrol.spec")
        assert (folder / "patrol.spec").read_text(encoding="utf-8") == PATROL + "Visit r3"


def test_a_region_clicked_in_the_map_marks_its_sentences(page: Page) -> None:
    with screenshots(page, "map") as shot:
        open_studio(page, "search_and_rescue.spec")
        page.locator(".tab[data-tab=map]").click()
        page.locator("#map .region[data-region=r3]").click()
        expect(page.locator("#mentions li").first).to_contain_text("line")
        marked = page.locator(".gutter-line.mention, .line.mention")
        assert marked.count() >= 2
        expect(page.locator("#map .door").first).to_be_attached()
        shot("region-clicked")


def test_search_and_rescue_replay_scrubbed_to_a_discovery(page: Page) -> None:
    with screenshots(page, "replay") as shot:
        open_studio(page, "search_and_rescue.spec")
        page.locator(".tab[data-tab=simulate]").click()
        page.locator("#scenario").select_option("search_and_rescue.scenario.yaml")
        page.locator("#run").click()
        expect(page.locator(".replay .time-slider")).to_be_visible(timeout=45_000)
        shot("loaded")
        discovery = page.locator(".event.ev-discovery").first
        expect(discovery).to_contain_text("discovered danger1")
        discovery.click()
        expect(page.locator(".now-event.ev-discovery")).to_contain_text("discovered danger1")
        seconds = float(page.locator(".time-slider").input_value())
        assert 0 < seconds < 10
        # past the re-synthesis the hidden room is revealed on the map
        page.locator(".time-slider").fill("5")
        expect(page.locator(".hidden-region.revealed[data-region=danger1]")).to_be_attached()
        expect(page.locator(".hidden-region.revealed[data-region=safe1]")).to_have_count(0)
        expect(page.locator(".now-state")).to_contain_text("automaton state")
        expect(page.locator(".timeline .tl-bar.tl-sensors").first).to_be_attached()
        shot("scrubbed")


def run_scenario(page: Page, mission: str, scenario: str) -> None:
    open_studio(page, mission)
    page.locator(".tab[data-tab=simulate]").click()
    page.locator("#scenario").select_option(scenario)
    page.locator("#run").click()
    expect(page.locator(".replay .time-slider")).to_be_visible(timeout=120_000)


def test_the_classroom_replay_shows_the_door_the_timeline_and_the_goals(page: Page) -> None:
    """Thesis Example 2: the door to new4 opens during the run; the timeline and the summary follow."""
    with screenshots(page, "classroom") as shot:
        run_scenario(page, "thesis/listing2_classroom.spec", "thesis/listing2_classroom.scenario.yaml")
        shot("loaded")
        door_line = page.locator(".hidden-door[data-region=new4]").first
        expect(door_line).to_be_attached()
        expect(page.locator(".hidden-door.open")).to_have_count(0)  # shut at the start
        expect(page.locator(".hidden-label[data-region=new4]")).to_contain_text("door at")
        door = page.locator(".event.ev-door")
        expect(door).to_have_count(1)
        expect(door).to_contain_text("the door to new4 opened")
        door.click()
        expect(page.locator(".now-event.ev-door")).to_contain_text("the door to new4 opened")
        expect(page.locator(".hidden-door.open[data-region=new4]").first).to_be_attached()
        # seen through the door in the same tick: discovered and re-synthesized at once
        expect(page.locator(".hidden-label[data-region=new4]")).to_contain_text("revealed at")
        # the discovery that follows names the size class the area chose
        expect(page.locator(".event.ev-discovery", has_text="discovered new4").first).to_contain_text("m²")
        # the timeline (runtime/timeline.py's rows): the sensors, flag, and the door on the events row
        timeline = page.locator(".timeline")
        expect(timeline.locator(".tl-mark-door")).to_have_count(1)
        expect(timeline.locator("text.tl-label", has_text="assignment")).to_have_count(1)
        expect(timeline.locator(".tl-bar.tl-sensors").first).to_be_attached()
        expect(timeline.locator(".tl-bar.tl-actions").first).to_be_attached()
        # actions: immediate: the flag goes off when the hazard ends, before the robot arrives
        acting = page.locator(".event.ev-actions").first
        expect(acting).to_contain_text("actions at once, heading for state")
        acting.click()
        expect(page.locator(".now-actions")).to_contain_text("actions in effect (at once, for state")
        # the summary: four re-syntheses and the goals met, with the vacuous visits apart
        summary = page.locator(".run-summary")
        expect(summary.locator("ol.resyntheses > li.step-done")).to_have_count(4)
        expect(summary.locator("table.goals-met th").nth(1)).to_have_text("vacuously")
        expect(summary.locator("table.goals-met tbody tr")).to_have_count(7)
        expect(summary).to_contain_text("actions take effect at once")
        page.locator(".replay-controls").scroll_into_view_if_needed()
        shot("door-opened")
        page.locator(".replay .timeline-title").evaluate("(title) => title.scrollIntoView({block: 'start'})")
        shot("summary")


def test_the_restaurant_replay_draws_memory_spans(page: Page) -> None:
    """Thesis Example 3 (Fig. 5.2): each memory a dashed line beside the path, set and reset marked."""
    with screenshots(page, "restaurant") as shot:
        run_scenario(page, "thesis/listing3_restaurant.spec", "thesis/listing3_restaurant.scenario.yaml")
        expect(page.locator(".memory-span[data-memory=m_truck]")).to_have_count(1)
        assert page.locator(".memory-span[data-memory=m_customer_order]").count() == 2
        expect(page.locator(".memory-change.memory-set").first).to_be_attached()
        expect(page.locator(".memory-change.memory-reset").first).to_be_attached()
        expect(page.locator(".replay-legend")).to_contain_text("m_truck true")
        truck = page.locator(".memory-change title", has_text="truck on, m_truck set")
        expect(truck).to_have_count(1)
        shot("spans")


ATTIC = """spec: dead_end.spec
start: r0
duration: 20
hidden:
  - {name: attic, points: [[0, 4], [2, 4], [2, 6], [0, 6]], sensor: newRoom, seen_from: [r0]}
"""


def test_a_failed_resynthesis_shows_its_full_explanation(page: Page, folder: Path) -> None:
    (folder / "corridor.map.yaml").write_text(DEAD_END_MAP, encoding="utf-8")
    (folder / "dead_end.spec").write_text(DEAD_END, encoding="utf-8")
    (folder / "attic.scenario.yaml").write_text(ATTIC, encoding="utf-8")
    with screenshots(page, "failed") as shot:
        run_scenario(page, "dead_end.spec", "attic.scenario.yaml")
        failed = page.locator(".event.ev-resynthesis-failed")
        expect(failed).to_contain_text("re-synthesis failed for attic: unrealizable")
        failed.locator("summary").click()
        expect(failed.locator("pre.explanation")).to_contain_text("core: these sentences cannot all be met")
        failed.locator(".what").click()
        why = page.locator(".now pre.now-why")
        expect(why).to_contain_text("dead_end.spec:7: Always not r2")
        expect(why).to_contain_text("how the environment wins:")
        step = page.locator(".run-summary li.step-failed")
        expect(step).to_contain_text("re-synthesis failed: unrealizable")
        expect(step.locator("pre.step-why")).to_contain_text("how the environment wins:")
        shot("explained")


def test_a_scenario_made_from_the_map_runs(page: Page) -> None:
    with screenshots(page, "made") as shot:
        open_studio(page, "search_and_rescue.spec")
        page.locator(".tab[data-tab=simulate]").click()
        page.locator("#make summary").click()
        page.locator("#make-start").select_option("r0")
        page.locator("#make-duration").fill("15")
        page.locator("#make-add").click()
        page.locator("#make-events .ev-sensor").select_option("person")
        page.locator("#make-events .ev-at").fill("4")
        page.locator("#make-add-hidden").click()
        page.locator("#make-hidden .hid-name").fill("annex")
        page.locator("#make-hidden .hid-sensor").select_option("dangerous_new_region")
        page.locator("#make-hidden .hid-points").fill("[[6, 3], [8, 3], [8, 5], [6, 5]]")
        page.locator("#make-hidden .hid-seen").fill("r2")
        page.locator("#make-hidden .hid-opens").fill("2.5")  # behind a door until 2.5 s
        shot("made")
        page.locator("#make-run").click()
        expect(page.locator(".replay .time-slider")).to_be_visible(timeout=45_000)
        expect(page.locator(".event.ev-door")).to_contain_text("2.5 s")
        expect(page.locator(".event.ev-door")).to_contain_text("the door to annex opened")
        expect(page.locator(".event.ev-discovery").first).to_contain_text("discovered annex")
        expect(page.locator(".event.ev-sensor", has_text="person = true (at 4 s)")).to_have_count(1)
        shot("ran")


def test_play_mode_the_robot_answers_a_sensor(page: Page) -> None:
    with screenshots(page, "play") as shot:
        open_studio(page, "patrol.spec")
        synthesize(page, "realizable")
        page.locator(".tab[data-tab=play]").click()
        page.locator("#play-start").select_option("r0")
        page.locator("#play-begin").click()
        expect(page.locator("#play-answer")).to_contain_text("The robot goes to r0")
        page.locator(".sensor-box[data-sensor=person]").check()
        page.locator("#play-step").click()
        answer = page.locator("#play-answer")
        expect(answer).to_contain_text("true: radio")
        expect(page.locator(".play-log tbody tr")).to_have_count(2)
        expect(page.locator("#play .region.robot-here")).to_have_count(1)
        shot("answered")


def test_an_unrealizable_mission_has_its_core_highlighted(page: Page) -> None:
    with screenshots(page, "unrealizable") as shot:
        open_studio(page, "firefighting_unrealizable.spec")
        synthesize(page, "unrealizable")
        core = page.locator(".gutter-line.core")
        expect(core).to_have_count(3)
        assert [int(n) for n in core.all_inner_texts()] == [23, 33, 36]
        expect(page.locator("#synth-result")).to_contain_text("why: The environment can keep the robot")
        expect(page.locator("table.playout tbody tr").first).to_be_visible()
        shot("core")
        # play the robot against the environment's counter-strategy (mopsy)
        page.locator(".tab[data-tab=play]").click()
        expect(page.locator("#mopsy-blocking")).to_contain_text("keeps goal 0 out of reach: Visit deck")
        page.locator("#play .region[data-region=deck]").click()
        expect(page.locator("#mopsy-why")).to_contain_text("may not go to deck")
        expect(page.locator("#mopsy-why")).to_contain_text("from porch: stay or move to living")
        page.locator(".mopsy-move", has_text="living").first.click()
        expect(page.locator("#mopsy-deadlock")).to_contain_text("The environment wins")
        expect(page.locator("#mopsy-why li").first).to_contain_text("line")
        shot("mopsy")


def test_the_map_editor_checks_a_dragged_vertex(page: Page, folder: Path) -> None:
    with screenshots(page, "mapedit") as shot:
        open_studio(page, "edit.spec")
        page.locator(".tab[data-tab=map]").click()
        page.locator("#map-edit").click()
        expect(page.locator("#map-problems")).to_contain_text("without problems")
        page.locator("#map .region[data-region=r1]").click(position={"x": 20, "y": 20})
        vertex = page.locator("#map .vertex").first
        box: Any = vertex.bounding_box()
        # drag r1's first corner deep into r0: the regions now overlap
        page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
        page.mouse.down()
        page.mouse.move(box["x"] - 120, box["y"] - 60, steps=5)
        page.mouse.up()
        expect(page.locator("#map-problems")).to_contain_text(
            re.compile("overlapping-regions|self-intersecting")
        )
        shot("dragged")
        page.locator("#map-save").click()
        expect(page.locator("#map-note")).to_contain_text("saved maps/edit.map.yaml")
        saved = (folder / "maps" / "edit.map.yaml").read_text(encoding="utf-8")
        assert "edited in Hindsight Studio" in saved


def test_the_static_html_replay_plays_offline(page: Page, tmp_path: Path) -> None:
    from hindsight.cli import main
    from tests.test_studio_export import short_scenario

    assert main(["run", str(short_scenario(tmp_path)), "-o", str(tmp_path), "--no-picture", "--html"]) == 0
    with screenshots(page, "export") as shot:
        page.route(
            "**/*",
            lambda route: route.abort() if not route.request.url.startswith("file:") else route.continue_(),
        )
        page.goto((tmp_path / "search_and_rescue.html").as_uri())
        expect(page.locator(".replay .time-slider")).to_be_visible()
        page.locator(".event.ev-resynthesis").first.click()
        expect(page.locator(".hidden-region.revealed[data-region=danger1]")).to_be_attached()
        expect(page.locator(".timeline .tl-bar").first).to_be_attached()
        page.locator(".replay button.play").click()
        page.wait_for_timeout(300)
        assert float(page.locator(".time-slider").input_value()) > 1.7
        shot("replay")


def test_without_graphviz_the_page_draws_the_automaton_itself(page: Page) -> None:
    """A machine without dot: the job's result has no Graphviz pictures (as work.pictures returns there)."""
    import json

    def without_pictures(route: Any) -> None:
        response = route.fetch()
        view = response.json()
        if view.get("status") == "done" and view["result"].get("kind") == "realizable":
            view["result"]["pictures"] = {"note": "Graphviz's dot is not installed"}
        route.fulfill(response=response, body=json.dumps(view))

    with screenshots(page, "nodot") as shot:
        page.route("**/api/jobs/*", without_pictures)
        open_studio(page, "patrol.spec")
        synthesize(page, "realizable")
        expect(page.locator("#synth-result img")).to_have_count(0)
        expect(page.locator("#synth-result .picture-note")).to_contain_text("not installed")
        expect(page.locator("#synth-result .strategy-map line.move").first).to_be_attached()
        boxes = page.locator("#synth-result .automaton-svg rect.state-box")
        expect(boxes.first).to_be_attached()
        assert boxes.count() == len(page.evaluate("HS.app.synth.result.automaton.states"))
        shot("drawn")
