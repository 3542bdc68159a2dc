"""`hindsight run SCENARIO --html`: one self-contained HTML replay (studio/export.py).

The page holds the map, the path, the events and the timeline with the data inlined; it names no
other file or host; it is the same bytes on every run; no text of the data can end its script block.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from hindsight.cli import main
from studio.export import replay_page

ROOT = Path(__file__).resolve().parent.parent
SCENARIO = ROOT / "specs" / "search_and_rescue.scenario.yaml"


@pytest.fixture(scope="module")
def written(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    first, second = tmp_path_factory.mktemp("html1"), tmp_path_factory.mktemp("html2")
    for out in (first, second):
        assert main(["run", str(SCENARIO), "-o", str(out), "--no-picture", "--html"]) == 0
    return first / "search_and_rescue.html", second / "search_and_rescue.html"


def data_of(page: str) -> dict[str, object]:
    found = re.search(r'<script type="application/json" id="replay-data">(.*?)</script>', page, re.S)
    assert found is not None
    loaded: dict[str, object] = json.loads(found.group(1))
    return loaded


def test_the_page_is_self_contained_and_holds_the_run(written: tuple[Path, Path]) -> None:
    page = written[0].read_text(encoding="utf-8")
    assert not re.search(r"""(src|href)\s*=\s*["'](?!#)""", page), "the page loads nothing from elsewhere"
    links = page.replace("http://www.w3.org/2000/svg", "")  # the SVG namespace is a name, not a fetch
    assert "http://" not in links and "https://" not in links
    data = data_of(page)
    trace = json.loads((written[0].parent / "search_and_rescue.trace.json").read_text(encoding="utf-8"))
    assert data["trace"] == trace
    assert [h["name"] for h in data["hidden"]] == ["danger1", "safe1"]  # type: ignore[attr-defined,index]
    assert "HS.Replay" in page and "HS.MapView" in page


def test_the_page_is_deterministic(written: tuple[Path, Path]) -> None:
    assert written[0].read_bytes() == written[1].read_bytes()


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
