"""`hindsight run SCENARIO --html`: one self-contained HTML replay (studio/export.py).

The page holds the map, the path, the events and the timeline with the data inlined; it names no
other file or host; it is a pure function of its data; no text of the data can end its script block.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from hindsight.cli import main
from hindsight.studio.export import replay_page

ROOT = Path(__file__).resolve().parent.parent
SCENARIO = ROOT / "specs" / "search_and_rescue.scenario.yaml"


def short_scenario(directory: Path) -> Path:
    """Return search and rescue cut to 12 simulated s (both discoveries and re-syntheses), with its spec."""
    for name in ("search_and_rescue.spec", "maps/example1.map.yaml"):
        (directory / name).parent.mkdir(parents=True, exist_ok=True)
        (directory / name).write_text((SCENARIO.parent / name).read_text(encoding="utf-8"), encoding="utf-8")
    text = SCENARIO.read_text(encoding="utf-8").replace("duration: 90", "duration: 12")
    assert "duration: 12" in text
    path = directory / "search_and_rescue.scenario.yaml"
    path.write_text(text, encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def written(tmp_path_factory: pytest.TempPathFactory) -> Path:
    work = tmp_path_factory.mktemp("html")
    out = work / "out"
    assert main(["run", str(short_scenario(work)), "-o", str(out), "--no-picture", "--html"]) == 0
    return out / "search_and_rescue.html"


def data_of(page: str) -> dict[str, object]:
    found = re.search(r'<script type="application/json" id="replay-data">(.*?)</script>', page, re.S)
    assert found is not None
    loaded: dict[str, object] = json.loads(found.group(1))
    return loaded


def test_the_page_is_self_contained_and_holds_the_run(written: Path) -> None:
    page = written.read_text(encoding="utf-8")
    assert not re.search(r"""(src|href)\s*=\s*["'](?!#)""", page), "the page loads nothing from elsewhere"
    links = page.replace("http://www.w3.org/2000/svg", "")  # the SVG namespace is a name, not a fetch
    assert "http://" not in links and "https://" not in links
    data = data_of(page)
    trace = json.loads((written.parent / "search_and_rescue.trace.json").read_text(encoding="utf-8"))
    assert data["trace"] == trace
    assert [h["name"] for h in data["hidden"]] == ["danger1", "safe1"]  # type: ignore[attr-defined]
    summary: dict[str, object] = data["summary"]  # type: ignore[assignment]
    goals: list[dict[str, object]] = summary["goals"]  # type: ignore[assignment]
    assert goals and all(set(goal) == {"text", "met", "vacuous"} for goal in goals)
    rows: list[dict[str, object]] = data["timeline"]  # type: ignore[assignment]
    assert {row["group"] for row in rows} == {"sensors", "actions"}  # Example 1 keeps no memory
    assert "HS.Replay" in page and "HS.MapView" in page


def test_the_page_is_a_function_of_its_data(written: Path) -> None:
    """No clock, no randomness: the page is rebuilt byte for byte from the data it holds (the trace's
    own determinism is the golden scenario tests')."""
    page = written.read_text(encoding="utf-8")
    assert replay_page(data_of(page)) == page


def test_the_data_cannot_close_its_script_block() -> None:
    hostile = "</script><script>alert(1)</script><!--"
    page = replay_page(
        {
            "name": hostile,
            "duration": 1,
            "end": "duration",
            "map": {"regions": [], "obstacles": [], "doors": []},
            "hidden": [],
            "trace": {"events": [], "poses": [], "dt": 0.1},
            "timeline": [],
            "goals": [hostile],
        }
    )
    assert "alert(1)</script>" not in page
    assert page.count("<script") == page.count("</script>")
    assert data_of(page)["name"] == hostile
    assert "&lt;/script&gt;" in page  # the title and heading are escaped too
