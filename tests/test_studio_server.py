"""Hindsight Studio's HTTP API, called directly (Starlette's test client over httpx), with bad input.

Every endpoint gets: a missing and a wrong token, paths outside the folder (.., absolute, a symbolic
link out), wrong kinds, oversized and malformed bodies; solves run in real worker processes (a
realizable and an unrealizable mission, too many at once, a cancel, a timeout); a scenario runs.
"""

from __future__ import annotations

import json
import shutil
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from starlette.testclient import TestClient

from hindsight.compiler.diagnostics import CompileError, render
from hindsight.compiler.files import limits_from_environment
from hindsight.compiler.pipeline import compile_file
from hindsight.studio.files import Folder
from hindsight.studio.jobs import Jobs
from hindsight.studio.server import MAX_BODY, STALE, cookie_name, create_app

SPECS = Path(__file__).resolve().parent.parent / "specs"
TOKEN = "test-token-0123456789"
LOCAL = "http://127.0.0.1"  # the Studio answers to localhost names only
MAX_FILE_BYTES = limits_from_environment().max_bytes  # the cap of every command, and of the Studio


@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("studio") / "work"
    shutil.copytree(SPECS, root, ignore=shutil.ignore_patterns("errors", "table-5.1"))
    (root / "secret.txt").write_text("outside the kinds", encoding="utf-8")
    outside = root.parent / "outside.spec"
    outside.write_text("map: x\n---\nVisit x\n", encoding="utf-8")
    (root / "escape.spec").symlink_to(outside)
    (root / "big.spec").write_text("#" * (MAX_FILE_BYTES + 1), encoding="utf-8")
    (root / "latin1.spec").write_bytes(b"caf\xe9\n---\n")
    return root


@pytest.fixture(scope="module")
def jobs() -> Iterator[Jobs]:
    pool = Jobs(max_running=2, timeout=60)
    yield pool
    pool.shutdown()


@pytest.fixture(scope="module")
def client(folder: Path, jobs: Jobs) -> TestClient:
    app = create_app(Folder.at(folder), TOKEN, jobs)
    return TestClient(app, base_url=LOCAL, headers={"x-studio-token": TOKEN})


def anonymous(client: TestClient) -> TestClient:
    return TestClient(client.app, base_url=LOCAL)


def wait(client: TestClient, job: dict[str, Any], limit: float = 60) -> dict[str, Any]:
    deadline = time.monotonic() + limit
    while True:
        view: dict[str, Any] = client.get(f"/api/jobs/{job['id']}").json()
        if view["status"] != "running" or time.monotonic() > deadline:
            return view
        time.sleep(0.05)


# ---------------------------------------------------------------- the token


ENDPOINTS = [
    ("GET", "/", None),
    ("GET", "/static/app.js", None),
    ("GET", "/api/files", None),
    ("GET", "/api/file?path=firefighting.spec", None),
    ("PUT", "/api/file", {"path": "firefighting.spec", "text": ""}),
    ("POST", "/api/check", {"path": "firefighting.spec", "text": ""}),
    ("POST", "/api/synthesize", {"path": "firefighting.spec", "text": ""}),
    ("POST", "/api/simulate", {"path": "firefighting.scenario.yaml"}),
    ("GET", "/api/jobs/0", None),
    ("DELETE", "/api/jobs/0", None),
    ("POST", "/api/play", {"job": "0", "sensors": {}}),
    ("POST", "/api/counterplay", {"job": "0"}),
]


@pytest.mark.parametrize(("method", "url", "body"), ENDPOINTS)
def test_every_endpoint_needs_the_token(client: TestClient, method: str, url: str, body: Any) -> None:
    bare = anonymous(client)
    assert bare.request(method, url, json=body).status_code == 403
    wrong = TestClient(client.app, base_url=LOCAL, headers={"x-studio-token": TOKEN + "x"})
    assert wrong.request(method, url, json=body).status_code == 403
    bad_cookie = TestClient(client.app, base_url=LOCAL, cookies={cookie_name(TOKEN): "nope"})
    assert bad_cookie.request(method, url, json=body).status_code == 403


def test_the_url_token_becomes_a_cookie(client: TestClient, folder: Path) -> None:
    browser = anonymous(client)
    first = browser.get(f"/?token={TOKEN}", follow_redirects=False)
    assert first.status_code == 303 and first.headers["location"] == "/"
    cookie = first.headers["set-cookie"]
    assert "httponly" in cookie.lower() and "samesite=strict" in cookie.lower()
    page = browser.get("/")
    assert page.status_code == 200 and "Hindsight Studio" in page.text
    assert "script-src 'self'" in page.headers["content-security-policy"]
    assert browser.get("/api/files").status_code == 200
    assert anonymous(client).get("/?token=wrong").status_code == 403


def test_other_hosts_are_refused(client: TestClient) -> None:
    """A page on another site that resolves its name to 127.0.0.1 (DNS rebinding) gets nothing."""
    response = client.get("/api/files", headers={"host": "evil.example:8765"})
    assert response.status_code == 403
    assert client.get("/api/files", headers={"host": "testserver"}).status_code == 403
    assert client.get("/api/files", headers={"host": "localhost:8765"}).status_code == 200


# ---------------------------------------------------------------- files


def test_listing_holds_the_folder_kinds(client: TestClient) -> None:
    files = client.get("/api/files").json()["files"]
    assert "firefighting.spec" in files["spec"]
    assert "maps/firefighting.map.yaml" in files["map"]
    assert "search_and_rescue.scenario.yaml" in files["scenario"]
    assert not any("secret" in path for paths in files.values() for path in paths)


@pytest.mark.parametrize(
    "path",
    [
        "../outside.spec",
        "maps/../../outside.spec",
        "/etc/passwd.spec",
        "escape.spec",  # a symbolic link out of the folder
        "secret.txt",  # not a kind the Studio opens
        "",
        "a\\..\\b.spec",
        "nul\x00.spec",
        "big.spec",
        "latin1.spec",
        "missing.spec",
    ],
)
def test_bad_paths_are_refused_when_read(client: TestClient, path: str) -> None:
    response = client.get("/api/file", params={"path": path})
    assert response.status_code == 400, response.text
    assert "error" in response.json()
    assert "outside the kinds" not in response.text and "Visit x" not in response.text


@pytest.mark.parametrize(
    "path", ["../outside.spec", "escape.spec", "/tmp/x.spec", "secret.txt", "nowhere/x.spec"]
)
def test_bad_paths_are_refused_when_written(client: TestClient, folder: Path, path: str) -> None:
    before = (folder.parent / "outside.spec").read_text(encoding="utf-8")
    response = client.put("/api/file", json={"path": path, "text": "hacked"})
    assert response.status_code == 400
    assert (folder.parent / "outside.spec").read_text(encoding="utf-8") == before
    assert not Path("/tmp/x.spec").exists() or Path("/tmp/x.spec").read_text() != "hacked"


def test_saving_writes_the_file(client: TestClient, folder: Path) -> None:
    text = (folder / "firefighting.spec").read_text(encoding="utf-8") + "\n# saved by the Studio\n"
    response = client.put("/api/file", json={"path": "firefighting.spec", "text": text})
    assert response.status_code == 200
    assert (folder / "firefighting.spec").read_text(encoding="utf-8") == text
    assert client.get("/api/file", params={"path": "firefighting.spec"}).json()["text"] == text


def test_bodies_are_capped_and_checked(client: TestClient) -> None:
    huge = "x" * (MAX_BODY + 10)
    assert client.put("/api/file", json={"path": "firefighting.spec", "text": huge}).status_code == 413
    assert client.post("/api/check", json={"path": "firefighting.spec", "text": huge}).status_code == 413
    no_length = client.post(
        "/api/check",
        content=iter([b'{"path": "', b"x" * (MAX_BODY + 10), b'"}']),
        headers={"content-type": "application/json"},
    )
    assert no_length.status_code == 413
    assert (
        client.post(
            "/api/check", content=b"{not json", headers={"content-type": "application/json"}
        ).status_code
        == 400
    )
    assert (
        client.post("/api/check", content=b"[1, 2]", headers={"content-type": "application/json"}).status_code
        == 400
    )
    assert (
        client.post("/api/check", content=b'{"path": 1}', headers={"content-type": "text/plain"}).status_code
        == 415
    )
    assert client.post("/api/check", json={"path": 3, "text": "x"}).status_code == 400
    assert client.post("/api/check", json={"path": "firefighting.spec", "text": None}).status_code == 400
    # a file past the cap cannot be read (test_bad_paths_are_refused_when_read) nor, over the body cap, sent
    assert MAX_BODY < MAX_FILE_BYTES


def test_static_files_stay_in_the_static_folder(client: TestClient) -> None:
    assert client.get("/static/app.js").status_code == 200
    for name in ["..%2Fserver.py", "../server.py", "server.py", "nothere.js", "%2e%2e%2fjobs.py"]:
        assert client.get(f"/static/{name}").status_code == 404


# ---------------------------------------------------------------- live checks


def test_check_gives_the_command_line_diagnostics(client: TestClient, folder: Path) -> None:
    text = (folder / "firefighting.spec").read_text(encoding="utf-8").replace("Visit deck", "Visit dek")
    (folder / "typo.spec").write_text(text, encoding="utf-8")
    result = client.post("/api/check", json={"path": "typo.spec", "text": text}).json()
    assert not result["ok"]
    [diagnostic] = result["diagnostics"]
    assert diagnostic["code"] == "unknown-name" and diagnostic["hint"] == "did you mean 'deck'?"
    assert text[diagnostic["start"] : diagnostic["end"]] == "dek"
    with pytest.raises(CompileError) as caught:
        compile_file(folder / "typo.spec")
    assert [render(d).replace(str(folder / "typo.spec"), "typo.spec") for d in caught.value.diagnostics] == [
        diagnostic["rendered"]
    ]
    assert "deck" in result["names"]["regions"] and "fire" in result["names"]["sensors"]
    assert result["map"]["regions"][0]["name"] == "porch"


def test_check_of_a_good_mission_explains_it(client: TestClient, folder: Path) -> None:
    text = (folder / "search_and_rescue.spec").read_text(encoding="utf-8")
    result = client.post("/api/check", json={"path": "search_and_rescue.spec", "text": text}).json()
    assert result["ok"] and result["diagnostics"] == []
    sentence = next(s for s in result["explain"]["sentences"] if s["parts"])
    place = next(p for p in result["sentences"] if p["index"] == sentence["index"])
    assert text[place["start"] : place["end"]].startswith(sentence["text"].split()[0])
    assert len({p["index"] for p in result["sentences"]}) == len(result["sentences"])
    assert result["groups"] and result["map"]["doors"]


def test_a_map_outside_the_folder_is_not_read(client: TestClient, folder: Path) -> None:
    (folder.parent / "outside.map.yaml").write_text(
        "regions:\n  - name: a\n    points: [[0,0],[1,0],[1,1]]\n"
    )
    text = "map: ../outside.map.yaml\nsensors: []\nactions: []\n---\nVisit a\n"
    result = client.post("/api/check", json={"path": "sneaky.spec", "text": text}).json()
    assert not result["ok"]
    assert result["diagnostics"][0]["code"] == "path-outside-root"
    assert "outside the Studio's folder" in result["diagnostics"][0]["message"]
    assert str(folder.parent) not in json.dumps(result)


def test_check_of_a_map_uses_the_map_reader(client: TestClient) -> None:
    text = (
        "regions:\n  - name: a\n    points: [[0, 0], [2, 0], [2, 2], [0, 2]]\n"
        "  - name: b\n    points: [[1, 1], [3, 1], [3, 3], [1, 3]]\n"
    )
    result = client.post("/api/check", json={"path": "maps/new.map.yaml", "text": text}).json()
    assert not result["ok"] and result["diagnostics"][0]["code"] == "overlapping-regions"
    assert client.post("/api/check", json={"path": "x.scenario.yaml", "text": ""}).status_code == 400
    assert client.post("/api/check", json={"path": "../x.map.yaml", "text": ""}).status_code == 400


# ---------------------------------------------------------------- synthesis jobs


def test_synthesize_a_realizable_mission(client: TestClient, folder: Path) -> None:
    text = (folder / "search_and_rescue.spec").read_text(encoding="utf-8")
    job = client.post("/api/synthesize", json={"path": "search_and_rescue.spec", "text": text}).json()
    view = wait(client, job)
    assert view["status"] == "done", view
    result = view["result"]
    assert result["kind"] == "realizable" and result["verified"]
    assert result["automaton"]["format"] == "hindsight-automaton"
    assert sum(len(row["states"]) for row in result["by_goal"]) == len(result["automaton"]["states"])
    if shutil.which("dot"):
        assert result["pictures"]["regions"].lstrip().startswith("<?xml")
    # play on it: start, then a sensor step; an unknown sensor and state are refused
    start = client.post("/api/play", json={"job": view["id"], "sensors": {}, "region": "r0"}).json()
    assert start["moved"] and start["region"] == "r0"
    answer = client.post(
        "/api/play", json={"job": view["id"], "state": start["state"], "sensors": {"person": True}}
    )
    assert answer.status_code == 200 and "moved" in answer.json()
    bad = [
        {"job": view["id"], "state": 10**6, "sensors": {}},
        {"job": view["id"], "state": 0, "sensors": {"nosuch": True}},
        {"job": view["id"], "state": 0, "sensors": {"person": "yes"}},
        {"job": view["id"], "state": "0", "sensors": {}},
        {"job": view["id"], "sensors": {}, "region": "nowhere"},
    ]
    for body in bad:
        assert client.post("/api/play", json=body).status_code == 400, body
    assert client.post("/api/play", json={"job": "nosuchjob", "sensors": {}}).status_code == 404


def test_synthesize_an_unrealizable_mission_gives_its_core(client: TestClient, folder: Path) -> None:
    text = (folder / "firefighting_unrealizable.spec").read_text(encoding="utf-8")
    job = client.post("/api/synthesize", json={"path": "firefighting_unrealizable.spec", "text": text}).json()
    view = wait(client, job)
    assert view["status"] == "done", view
    result = view["result"]
    assert result["kind"] == "unrealizable"
    lines = [unit["line"] for unit in result["diagnosis"]["core"]["sentences"]]
    assert lines == [23, 33, 36]
    assert result["diagnosis"]["playout"]["steps"]
    assert client.post("/api/play", json={"job": view["id"], "sensors": {}}).status_code == 404
    # play the robot against the counter-strategy: the blocked goal, the moves, why a move is refused
    start = client.post("/api/counterplay", json={"job": view["id"]}).json()
    assert start["blocking"]["text"] == "Visit deck" and start["region"] == "porch" and start["moves"]
    why = client.post(
        "/api/counterplay", json={"job": view["id"], "state": start["state"], "why": "deck"}
    ).json()
    assert not why["allowed"] and why["because"][0]["origin"] == "topology"
    nxt = client.post("/api/counterplay", json={"job": view["id"], "state": start["moves"][0]["state"]})
    assert nxt.status_code == 200
    for body in [
        {"job": view["id"], "state": 10**6},
        {"job": view["id"], "state": 0, "why": "nowhere"},
        {"job": view["id"], "state": "0"},
    ]:
        assert client.post("/api/counterplay", json=body).status_code == 400, body
    assert client.post("/api/counterplay", json={"job": "nosuch"}).status_code == 404


def test_synthesize_refuses_bad_input(client: TestClient) -> None:
    for body in [{"path": "../x.spec", "text": ""}, {"path": "x.map.yaml", "text": ""}, {"path": "x.spec"}]:
        assert client.post("/api/synthesize", json=body).status_code == 400
    error = wait(client, client.post("/api/synthesize", json={"path": "x.spec", "text": "Visit\n"}).json())
    assert error["status"] == "done" and error["result"]["kind"] == "error"
    assert client.get("/api/jobs/nosuch").status_code == 404


def test_too_many_solves_at_once_are_refused_and_one_can_be_cancelled(folder: Path) -> None:
    pool = Jobs(max_running=1, timeout=60)
    client = TestClient(
        create_app(Folder.at(folder), TOKEN, pool), base_url=LOCAL, headers={"x-studio-token": TOKEN}
    )
    text = (folder / "firefighting.spec").read_text(encoding="utf-8")
    try:
        first = client.post("/api/synthesize", json={"path": "firefighting.spec", "text": text})
        assert first.status_code == 200
        second = client.post("/api/synthesize", json={"path": "firefighting.spec", "text": text})
        assert second.status_code == 429
        cancelled = client.delete(f"/api/jobs/{first.json()['id']}").json()
        assert cancelled["status"] == "cancelled"
        assert not pool.get(first.json()["id"]).process.is_alive()  # type: ignore[union-attr]
        third = client.post("/api/synthesize", json={"path": "firefighting.spec", "text": text})
        assert third.status_code == 200
    finally:
        pool.shutdown()


def test_a_solve_past_the_timeout_is_stopped(folder: Path) -> None:
    pool = Jobs(timeout=0.01)
    client = TestClient(
        create_app(Folder.at(folder), TOKEN, pool), base_url=LOCAL, headers={"x-studio-token": TOKEN}
    )
    text = (folder / "firefighting.spec").read_text(encoding="utf-8")
    try:
        view = wait(
            client, client.post("/api/synthesize", json={"path": "firefighting.spec", "text": text}).json()
        )
        # the solver's own limit stops it with a message; the watcher's kill is the backstop
        if view["status"] == "done":
            assert view["result"]["kind"] == "limit" and "timeout" in view["result"]["message"]
        else:
            assert view["status"] == "timeout" and "time limit" in view["error"]
    finally:
        pool.shutdown()


# ---------------------------------------------------------------- simulation


def test_simulate_search_and_rescue_gives_a_replay(client: TestClient) -> None:
    view = wait(client, client.post("/api/simulate", json={"path": "search_and_rescue.scenario.yaml"}).json())
    assert view["status"] == "done", view
    replay = view["result"]["replay"]
    kinds = [event["kind"] for event in replay["trace"]["events"]]
    assert kinds.count("discovery") == 2 and kinds.count("resynthesis") == 2
    assert [h["name"] for h in replay["hidden"]] == ["danger1", "safe1"]
    person = next(row for row in replay["timeline"] if row["name"] == "person")
    assert person["intervals"] == [[30.0, 38.0]]
    # the summary: hindsight run's goal counts, vacuous visits apart (the run's first automaton is known)
    summary = replay["summary"]
    assert summary["vacuous_known"] is True and summary["goals"]
    assert all(set(goal) == {"text", "met", "vacuous"} for goal in summary["goals"])
    assert sum(goal["met"] + goal["vacuous"] for goal in summary["goals"]) > 0
    steps = replay["resyntheses"]
    assert [step["region"] for step in steps] == ["danger1", "safe1"]
    assert all(step["goals"] and step["explanation"] is None for step in steps)


def test_a_refused_resynthesis_comes_with_its_full_explanation(client: TestClient, folder: Path) -> None:
    """The new room lies beyond r2, which the robot must avoid: the replay says why in full, naming the
    mission as the Studio does (relative to its folder)."""
    from tests.test_runtime_sim import CORRIDOR as DEAD_END_MAP
    from tests.test_runtime_sim import DEAD_END
    from tests.test_studio_browser import ATTIC

    (folder / "corridor.map.yaml").write_text(DEAD_END_MAP, encoding="utf-8")
    (folder / "dead_end.spec").write_text(DEAD_END, encoding="utf-8")
    (folder / "attic.scenario.yaml").write_text(ATTIC, encoding="utf-8")
    view = wait(client, client.post("/api/simulate", json={"path": "attic.scenario.yaml"}).json())
    assert view["status"] == "done", view
    replay = view["result"]["replay"]
    assert replay["end"] == "resynthesis failed"
    (failed,) = [e for e in replay["trace"]["events"] if e["kind"] == "resynthesis-failed"]
    explanation = failed["detail"]["explanation"]
    assert "core: these sentences cannot all be met" in explanation
    assert "how the environment wins:" in explanation
    assert "\n  dead_end.spec:7: Always not r2" in explanation
    (step,) = replay["resyntheses"]
    assert step["explanation"] == explanation and step["states"] is None and step["goals"] == []
    assert step["failure"].startswith("unrealizable")
    assert str(folder) not in json.dumps(replay)


def test_simulate_refuses_a_spec_outside_the_folder(client: TestClient, folder: Path) -> None:
    text = "spec: ../outside.spec\nstart: a\nduration: 5\n"
    view = wait(client, client.post("/api/simulate", json={"path": "x.scenario.yaml", "text": text}).json())
    assert view["status"] == "done" and view["result"]["kind"] == "error", view
    [diagnostic] = view["result"]["diagnostics"]
    assert diagnostic["code"] == "path-outside-root" and "Visit x" not in json.dumps(view)
    for body in [{"path": "../x.scenario.yaml"}, {"path": "x.spec"}, {"path": "x.scenario.yaml", "text": 5}]:
        assert client.post("/api/simulate", json=body).status_code == 400


def test_simulate_reports_scenario_errors(client: TestClient) -> None:
    text = "spec: firefighting.spec\nstart: porhc\nduraton: 5\n"
    view = wait(
        client, client.post("/api/simulate", json={"path": "made.scenario.yaml", "text": text}).json()
    )
    assert view["status"] == "done" and view["result"]["kind"] == "error"
    codes = {d["code"] for d in view["result"]["diagnostics"]}
    assert "scenario-schema" in codes
    assert all(not d["rendered"].startswith("/") for d in view["result"]["diagnostics"])


# ---------------------------------------------------------------- the command


def test_hindsight_studio_serves_the_folder_on_localhost(folder: Path) -> None:
    """The real command: it prints a 127.0.0.1 URL with a token, serves with it, solves, refuses without."""
    import re
    import subprocess
    import sys

    import httpx

    command = [sys.executable, "-m", "hindsight", "studio", str(folder), "--no-browser", "--port", "0"]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        assert process.stdout is not None
        url = None
        for line in process.stdout:
            found = re.search(r"(http://127\.0\.0\.1:\d+)/\?token=(\S+)", line)
            if found:
                url, token = found.groups()
                break
        assert url is not None, "no URL printed"
        assert httpx.get(f"{url}/api/files", timeout=10).status_code == 403
        with httpx.Client(base_url=url, headers={"x-studio-token": token}, timeout=30) as studio:
            assert "firefighting.spec" in studio.get("/api/files").json()["files"]["spec"]
            text = (folder / "search_and_rescue.spec").read_text(encoding="utf-8")
            job = studio.post("/api/synthesize", json={"path": "search_and_rescue.spec", "text": text}).json()
            deadline = time.monotonic() + 60
            while (view := studio.get(f"/api/jobs/{job['id']}").json())["status"] == "running":
                assert time.monotonic() < deadline
                time.sleep(0.1)
            assert view["status"] == "done" and view["result"]["kind"] == "realizable", view
    finally:
        process.terminate()
        process.wait(timeout=10)


def test_hindsight_studio_refuses_a_missing_folder(tmp_path: Path) -> None:
    from hindsight.cli import main

    assert main(["studio", str(tmp_path / "nowhere"), "--no-browser"]) == 2


# ---------------------------------------------------------------- one confinement


@pytest.mark.parametrize(
    "spelling", ['"map": ../outside.map.yaml', "{map: ../outside.map.yaml}", "map : ../outside.map.yaml"]
)
def test_every_spelling_of_a_map_outside_the_folder_is_refused(
    client: TestClient, folder: Path, spelling: str
) -> None:
    """The header reader accepts each spelling; the Studio's runs and checks read through compiler.files
    with the folder as the root, so none of them reaches the map outside."""
    (folder.parent / "outside.map.yaml").write_text(
        "# OUTSIDE-MAP\nregions:\n  - name: a\n    points: [[0,0],[1,0],[1,1]]\n", encoding="utf-8"
    )
    mission = f"{spelling}\n---\nRobot starts in a\nVisit a\n"
    (folder / "spelled.spec").write_text(mission, encoding="utf-8")
    checked = client.post("/api/check", json={"path": "spelled.spec", "text": mission}).json()
    assert [d["code"] for d in checked["diagnostics"]] == ["path-outside-root"], checked["diagnostics"]
    synthesized = wait(
        client, client.post("/api/synthesize", json={"path": "spelled.spec", "text": mission}).json()
    )
    assert synthesized["result"]["kind"] == "error", synthesized
    assert [d["code"] for d in synthesized["result"]["diagnostics"]] == ["path-outside-root"]
    scenario = "spec: spelled.spec\nstart: a\nduration: 5\n"
    ran = wait(
        client, client.post("/api/simulate", json={"path": "s.scenario.yaml", "text": scenario}).json()
    )
    assert ran["status"] == "done" and ran["result"]["kind"] == "error", ran
    assert "path-outside-root" in {d["code"] for d in ran["result"]["diagnostics"]}
    for view in (checked, synthesized, ran):
        assert "OUTSIDE-MAP" not in json.dumps(view) and str(folder.parent) not in json.dumps(view)


# ---------------------------------------------------------------- cross-origin and sessions


MUTATING = [
    ("PUT", "/api/file", {"path": "victim.spec", "text": "hacked"}),
    ("POST", "/api/files/new", {"path": "victim-new.spec"}),
    ("POST", "/api/files/rename", {"path": "victim.spec", "to": "victim-renamed.spec"}),
    ("POST", "/api/files/delete", {"path": "victim.spec"}),
    ("POST", "/api/check", {"path": "victim.spec", "text": ""}),
    ("POST", "/api/synthesize", {"path": "victim.spec", "text": ""}),
    ("POST", "/api/simulate", {"path": "firefighting.scenario.yaml"}),
    ("DELETE", "/api/jobs/0", None),
    ("POST", "/api/play", {"job": "0", "sensors": {}}),
    ("POST", "/api/counterplay", {"job": "0"}),
]
VICTIM = "map: maps/firefighting.map.yaml\n---\nVisit deck\n"


@pytest.mark.parametrize(("method", "url", "body"), MUTATING)
@pytest.mark.parametrize(
    "headers",
    [
        {"origin": "http://127.0.0.1:9"},  # a page on another port of the same host: same site
        {"origin": "null"},  # a sandboxed frame or a file:// page
        {"sec-fetch-site": "same-site"},
        {"sec-fetch-site": "cross-site", "origin": LOCAL},
    ],
)
def test_a_change_from_another_page_is_refused(
    client: TestClient, folder: Path, jobs: Jobs, method: str, url: str, body: Any, headers: dict[str, str]
) -> None:
    (folder / "victim.spec").write_text(VICTIM, encoding="utf-8")
    running = len([j for j in jobs._jobs.values()])
    response = client.request(method, url, json=body, headers=headers)
    assert response.status_code == 403, response.text
    assert "only the Studio's own page" in response.json()["error"]
    assert (folder / "victim.spec").read_text(encoding="utf-8") == VICTIM
    assert not (folder / "victim-new.spec").exists() and not (folder / "victim-renamed.spec").exists()
    assert len(jobs._jobs) == running


@pytest.mark.parametrize(("method", "url", "body"), [m for m in MUTATING if m[2] is not None])
@pytest.mark.parametrize("content_type", ["text/plain; application/json", "text/plain", "application/jsonx"])
def test_only_exactly_json_is_taken(
    client: TestClient, folder: Path, method: str, url: str, body: Any, content_type: str
) -> None:
    """A simple (unpreflighted) cross-origin request can only send text/plain and forms: refused."""
    (folder / "victim.spec").write_text(VICTIM, encoding="utf-8")
    response = client.request(method, url, content=json.dumps(body), headers={"content-type": content_type})
    assert response.status_code == 415, response.text
    assert (folder / "victim.spec").read_text(encoding="utf-8") == VICTIM


def test_the_own_page_may_change_things(client: TestClient, folder: Path) -> None:
    (folder / "victim.spec").write_text(VICTIM, encoding="utf-8")
    own = {
        "origin": LOCAL,
        "sec-fetch-site": "same-origin",
        "content-type": "application/json; charset=utf-8",
    }
    body = json.dumps({"path": "victim.spec", "text": VICTIM + "Visit porch\n"})
    assert client.put("/api/file", content=body, headers=own).status_code == 200
    assert (folder / "victim.spec").read_text(encoding="utf-8").endswith("Visit porch\n")


def test_each_studio_has_its_own_cookie_and_an_old_tab_is_told_in_words(folder: Path, jobs: Jobs) -> None:
    """Two Studios on one host (cookies ignore ports) keep their sessions; a restarted one explains."""
    first = TestClient(create_app(Folder.at(folder), "first-token-000", jobs), base_url=LOCAL)
    second = TestClient(create_app(Folder.at(folder), "second-token-11", jobs), base_url=LOCAL)
    assert cookie_name("first-token-000") != cookie_name("second-token-11")
    first.get("/?token=first-token-000", follow_redirects=False)
    second.get("/?token=second-token-11", follow_redirects=False)
    assert first.get("/api/files").status_code == 200 and second.get("/api/files").status_code == 200
    # the first Studio restarts (a new token): the tab still holds the old instance's cookie
    restarted = TestClient(create_app(Folder.at(folder), "third-token-222", jobs), base_url=LOCAL)
    restarted.cookies = first.cookies
    refused = restarted.get("/api/files")
    assert refused.status_code == 403 and refused.json() == {"error": STALE, "session": "ended"}
    assert "restarted" in STALE and "`hindsight studio` printed" in STALE
    page = restarted.get("/")
    assert page.status_code == 403 and page.text == STALE
    assert "token" in anonymous(restarted).get("/api/files").json()["error"]


# ---------------------------------------------------------------- new, save as, rename, delete


def test_new_files_start_from_templates_that_read_clean(client: TestClient, folder: Path) -> None:
    from hindsight.compiler.diagnostics import Diagnostics
    from hindsight.compiler.map_reader import load_map
    from hindsight.compiler.source import Source
    from hindsight.runtime.prepare import prepare_scenario

    made = client.post("/api/files/new", json={"path": "fresh.spec"})
    assert made.status_code == 200, made.text
    assert (folder / "fresh.spec").read_text(encoding="utf-8") == made.json()["text"]
    assert "\nmap: " in made.json()["text"]  # the nearest map of the folder
    compile_file(folder / "fresh.spec")  # compiles: raises CompileError otherwise
    assert client.post("/api/files/new", json={"path": "fresh.spec"}).status_code == 409
    mapped = client.post("/api/files/new", json={"path": "maps/fresh.map.yaml"}).json()
    diagnostics = Diagnostics()
    assert load_map(Source("fresh.map.yaml", mapped["text"]), diagnostics) is not None
    assert not diagnostics.items
    scenario = client.post("/api/files/new", json={"path": "fresh.scenario.yaml", "mission": "fresh.spec"})
    text = scenario.json()["text"]
    assert "spec: fresh.spec" in text
    diagnostics = Diagnostics()
    assert prepare_scenario(Source(str(folder / "fresh.scenario.yaml"), text), diagnostics) is not None
    assert not diagnostics.has_errors, diagnostics.items
    for body in [{"path": "../out.spec"}, {"path": "x.txt"}, {"path": "nowhere/x.spec"}]:
        assert client.post("/api/files/new", json=body).status_code == 400, body
    listed = client.get("/api/files").json()["files"]
    assert "fresh.spec" in listed["spec"] and "maps/fresh.map.yaml" in listed["map"]


def test_save_as_rename_and_delete_stay_in_the_folder(client: TestClient, folder: Path) -> None:
    (folder / "draft.spec").write_text(VICTIM, encoding="utf-8")
    as_new = client.put("/api/file", json={"path": "draft2.spec", "text": VICTIM, "exclusive": True})
    assert as_new.status_code == 200 and (folder / "draft2.spec").read_text(encoding="utf-8") == VICTIM
    again = client.put("/api/file", json={"path": "draft2.spec", "text": "other", "exclusive": True})
    assert again.status_code == 409 and again.json()["exists"] is True
    assert (folder / "draft2.spec").read_text(encoding="utf-8") == VICTIM
    # rename: same kind, never over a file, never out of the folder or through a link
    assert (
        client.post("/api/files/rename", json={"path": "draft2.spec", "to": "draft.spec"}).status_code == 409
    )
    for target in ["../draft3.spec", "draft3.map.yaml", "/tmp/draft3.spec", "nowhere/draft3.spec"]:
        refused = client.post("/api/files/rename", json={"path": "draft2.spec", "to": target})
        assert refused.status_code == 400, target
    assert client.post("/api/files/rename", json={"path": "escape.spec", "to": "e2.spec"}).status_code == 400
    moved = client.post("/api/files/rename", json={"path": "draft2.spec", "to": "draft3.spec"})
    assert moved.status_code == 200
    assert (
        not (folder / "draft2.spec").exists()
        and (folder / "draft3.spec").read_text(encoding="utf-8") == VICTIM
    )
    # delete: a file of the kinds, inside, not a link (the link's target outside stays)
    for path in ["escape.spec", "secret.txt", "../outside.spec", "maps", "missing.spec"]:
        assert client.post("/api/files/delete", json={"path": path}).status_code == 400, path
    assert (folder.parent / "outside.spec").exists() and (folder / "escape.spec").is_symlink()
    assert client.post("/api/files/delete", json={"path": "draft3.spec"}).status_code == 200
    assert not (folder / "draft3.spec").exists()
    assert "draft3.spec" not in client.get("/api/files").json()["files"]["spec"]


# ---------------------------------------------------------------- the scenario menu and the export


def test_the_listing_names_the_mission_each_scenario_runs(client: TestClient) -> None:
    runs = client.get("/api/files").json()["runs"]
    assert runs["search_and_rescue.scenario.yaml"] == "search_and_rescue.spec"
    assert runs["thesis/listing2_classroom.scenario.yaml"] == "thesis/listing2_classroom.spec"


def test_the_export_is_the_file_hindsight_run_html_writes(
    client: TestClient, folder: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from hindsight.cli import main
    from tests.test_studio_export import short_scenario

    short = short_scenario(tmp_path).read_text(encoding="utf-8")
    (folder / "short.scenario.yaml").write_text(short, encoding="utf-8")
    view = wait(client, client.post("/api/simulate", json={"path": "short.scenario.yaml"}).json(), 120)
    assert view["status"] == "done" and view["result"]["kind"] == "run", view.get("error")
    exported = view["result"]["html"]
    assert exported["name"] == "short.html"
    out = tmp_path / "out"
    monkeypatch.chdir(folder)  # run in the folder, as its user would: paths as the Studio names them
    assert main(["run", "short.scenario.yaml", "-o", str(out), "--no-picture", "--html"]) == 0
    assert exported["text"] == (out / "short.html").read_text(encoding="utf-8")


def test_a_refused_play_names_the_sentence_the_sensors_break(client: TestClient, folder: Path) -> None:
    text = (folder / "firefighting.spec").read_text(encoding="utf-8")
    view = wait(
        client, client.post("/api/synthesize", json={"path": "firefighting.spec", "text": text}).json()
    )
    assert view["status"] == "done" and view["result"]["kind"] == "realizable", view.get("error")
    job = view["id"]
    # at the start: "Environment starts with false" (line 12) forbids a sensor that is on
    start = client.post("/api/play", json={"job": job, "sensors": {"fire": True}}).json()
    assert not start["moved"]
    assert {"line": 12, "text": "Environment starts with false"}.items() <= start["because"][0].items()
    begun = client.post("/api/play", json={"job": job, "sensors": {}}).json()
    assert begun["moved"], begun
    both = {"fire": True, "hazardous_item": True}
    refused = client.post("/api/play", json={"job": job, "state": begun["state"], "sensors": both}).json()
    assert not refused["moved"]
    assert [(r["line"], r["text"]) for r in refused["because"]] == [
        (17, "Always not (fire and hazardous_item)"),
        (20, "If you are sensing fire then sense not hazardous_item"),
    ]
