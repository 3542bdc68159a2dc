"""Deep nesting in every reader of a user's YAML or JSON: a located `too-deep` error, never RecursionError.

The spec header, a map, a scenario, an LTLMoP `.regions` file and a Studio request body are measured
before a recursive reader sees them (compiler/nesting.py): past 50 levels the command exits 1 with
`path:line:col` and `[too-deep]`, and the Studio answers HTTP 400 with a message.
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path

import pytest
from starlette.testclient import TestClient

from hindsight.compiler.nesting import MAX_NESTING, json_too_deep, yaml_too_deep
from hindsight.studio.files import Folder
from hindsight.studio.jobs import Jobs
from hindsight.studio.server import create_app
from tests.in_process import Ran, hindsight

SPECS = Path(__file__).resolve().parent.parent / "specs"
TOKEN = "test-token-0123456789"
DEPTHS = [MAX_NESTING + 1, 300, 100_000]  # just past the limit, past Python's recursion, past libyaml's cap


def refused_as_too_deep(done: Ran, where: str) -> None:
    assert done.returncode == 1, done.stderr
    assert "Traceback" not in done.stderr and "internal error" not in done.stderr, done.stderr
    assert where in done.stderr and "[too-deep]" in done.stderr, done.stderr
    assert f"nests more than {MAX_NESTING} levels deep" in done.stderr


def brackets(depth: int) -> str:
    return "[" * depth + "]" * depth


def test_the_measures_find_the_first_level_past_the_limit() -> None:
    text = "a: " + brackets(100)
    assert yaml_too_deep(text) == text.index("[") + MAX_NESTING - 1  # the mapping is the first level
    assert yaml_too_deep("a: " + brackets(MAX_NESTING - 1)) is None
    assert yaml_too_deep("a: [" + "[" * 5000) is not None  # unclosed: still measured
    assert json_too_deep(brackets(MAX_NESTING)) is None
    assert json_too_deep(brackets(MAX_NESTING + 1)) == MAX_NESTING
    assert json_too_deep('["' + "[" * 200 + '"]') is None  # brackets inside a string do not count
    blocks = "".join("  " * level + "- \n" for level in range(MAX_NESTING + 5))
    assert yaml_too_deep(blocks) is not None  # block lists nest too


@pytest.mark.parametrize("depth", DEPTHS)
def test_a_header_nested_too_deep_is_a_located_error(tmp_path: Path, depth: int) -> None:
    spec = tmp_path / "deep.spec"
    spec.write_text(f"actions: [beep]\nsensors: {brackets(depth)}\n---\nAlways beep.\n", encoding="utf-8")
    refused_as_too_deep(hindsight("compile", str(spec), "-o", str(tmp_path / "out")), f"{spec}:2:")
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("depth", DEPTHS)
def test_a_map_nested_too_deep_is_a_located_error(tmp_path: Path, depth: int) -> None:
    (tmp_path / "deep.map.yaml").write_text(f"regions:\n  - name: a\n    points: {brackets(depth)}\n")
    spec = tmp_path / "m.spec"
    spec.write_text("map: deep.map.yaml\nactions: [beep]\n---\nAlways beep.\n", encoding="utf-8")
    refused_as_too_deep(hindsight("explain", str(spec)), "deep.map.yaml:3:")


@pytest.mark.parametrize("depth", DEPTHS)
def test_a_scenario_nested_too_deep_is_a_located_error(tmp_path: Path, depth: int) -> None:
    scenario = tmp_path / "deep.scenario.yaml"
    scenario.write_text(
        f"spec: {SPECS / 'search_and_rescue.spec'}\nstart: r0\nduration: 5\nevents: {brackets(depth)}\n",
        encoding="utf-8",
    )
    done = hindsight("run", str(scenario), "-o", str(tmp_path / "out"), "--no-picture")
    refused_as_too_deep(done, f"{scenario}:4:")


def ltlmop_project(folder: Path, regions: str) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    source = SPECS / "ltlmop" / "compat" / "compat.spec"
    (folder / "compat.spec").write_text(source.read_text(encoding="utf-8"), encoding="utf-8")
    (folder / "compat.regions").write_text(regions, encoding="utf-8")
    return folder / "compat.spec"


@pytest.mark.parametrize("depth", DEPTHS)
def test_a_regions_file_nested_too_deep_is_a_located_error(tmp_path: Path, depth: int) -> None:
    region = {"name": "r1", "type": "poly", "position": [0, 0], "size": [1, 1], "points": []}
    text = json.dumps([region]).replace('"points": []', f'"points": {brackets(depth)}')
    project = ltlmop_project(tmp_path / "p", f"Regions:\n{text}\n")
    for words in (["import-ltlmop", str(project), "-o", str(tmp_path / "out")], ["explain", str(project)]):
        refused_as_too_deep(hindsight(*words), "compat.regions:2:")


@pytest.fixture()
def studio(tmp_path: Path) -> Iterator[TestClient]:
    (tmp_path / "maps").mkdir()
    (tmp_path / "maps" / "example1.map.yaml").write_text(
        (SPECS / "maps" / "example1.map.yaml").read_text(encoding="utf-8"), encoding="utf-8"
    )
    jobs = Jobs(max_running=1, timeout=60)
    client = TestClient(
        create_app(Folder.at(tmp_path), TOKEN, jobs),
        base_url="http://127.0.0.1",
        headers={"x-studio-token": TOKEN},
    )
    yield client
    jobs.shutdown()


@pytest.mark.parametrize("url", ["/api/check", "/api/synthesize", "/api/simulate", "/api/play"])
@pytest.mark.parametrize("depth", [MAX_NESTING + 1, 100_000])
def test_a_studio_request_body_nested_too_deep_is_refused_with_400(
    studio: TestClient, url: str, depth: int
) -> None:
    body = '{"path": "m.spec", "text": "x", "sensors": ' + brackets(depth) + "}"
    answer = studio.post(url, content=body.encode(), headers={"content-type": "application/json"})
    assert answer.status_code == 400, answer.text
    assert f"nests more than {MAX_NESTING} levels deep" in answer.json()["error"]


def test_a_studio_request_body_with_a_huge_integer_is_refused_with_400(studio: TestClient) -> None:
    body = '{"path": "m.spec", "text": "x", "state": ' + "9" * 5000 + "}"
    answer = studio.post("/api/play", content=body.encode(), headers={"content-type": "application/json"})
    assert answer.status_code == 400 and answer.json()["error"] == "the request body is not JSON"


@pytest.mark.parametrize("kind", ["mission", "map"])
def test_studio_checks_a_deep_text_with_a_located_too_deep_diagnostic(studio: TestClient, kind: str) -> None:
    if kind == "mission":
        path, text = "m.spec", f"sensors: {brackets(5000)}\n---\nAlways beep.\n"
    else:
        path, text = "maps/deep.map.yaml", f"regions: {brackets(5000)}\n"
    answer = studio.post("/api/check", json={"path": path, "text": text})
    assert answer.status_code == 200, answer.text
    diagnostics = answer.json()["diagnostics"]
    assert [d["code"] for d in diagnostics if d["severity"] == "error"] == ["too-deep"], diagnostics
    assert diagnostics[0]["line"] == 1
