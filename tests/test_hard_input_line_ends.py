"""Windows (CRLF) and old Mac (lone CR) line ends and a UTF-8 byte-order mark, in every reader.

A lone CR is a line end, as YAML and Python's universal newlines read it: line numbers are those of
an editor, which also breaks lines there (docs/decisions/0050-line-ends.md).
"""

from __future__ import annotations

import shutil
from collections.abc import Callable
from pathlib import Path

import pytest
from starlette.testclient import TestClient

from hindsight.compiler.source import Source, normalized
from hindsight.studio.files import Folder
from hindsight.studio.jobs import Jobs
from hindsight.studio.server import create_app
from tests.in_process import hindsight

SPECS = Path(__file__).resolve().parent.parent / "specs"
TOKEN = "test-token-0123456789"

Convert = Callable[[str], bytes]
CONVERSIONS: dict[str, Convert] = {
    "crlf": lambda text: text.replace("\n", "\r\n").encode(),
    "cr": lambda text: text.replace("\n", "\r").encode(),
    "bom": lambda text: b"\xef\xbb\xbf" + text.encode(),
    "bom-crlf": lambda text: b"\xef\xbb\xbf" + text.replace("\n", "\r\n").encode(),
}


def converted_copy(source: Path, target: Path, convert: Convert) -> None:
    """Copy a folder, every text file of it written with the other line ends."""
    shutil.copytree(source, target)
    for path in target.rglob("*"):
        if path.is_file() and path.suffix in (".spec", ".yaml", ".regions"):
            path.write_bytes(convert(path.read_text(encoding="utf-8")))


def test_normalized_turns_every_line_end_into_lf_and_drops_a_bom() -> None:
    assert normalized("\ufeffa\r\nb\rc\n\r\n") == "a\nb\nc\n\n"
    assert normalized("a\ufeffb") == "a\ufeffb"  # only a leading mark is one
    source = Source("x", "one\r\ntwo\rthree")
    assert source.text == "one\ntwo\nthree"
    assert source.line_col(source.text.index("three")) == (3, 1)
    assert source.line_text(2) == "two"


@pytest.mark.parametrize("kind", sorted(CONVERSIONS))
def test_a_mission_and_its_map_compile_whatever_their_line_ends(tmp_path: Path, kind: str) -> None:
    converted_copy(SPECS / "maps", tmp_path / "maps", CONVERSIONS[kind])
    spec = tmp_path / "firefighting.spec"
    spec.write_bytes(CONVERSIONS[kind]((SPECS / "firefighting.spec").read_text(encoding="utf-8")))
    reference = hindsight("compile", str(SPECS / "firefighting.spec"), "-o", str(tmp_path / "want"))
    done = hindsight("compile", str(spec), "-o", str(tmp_path / "got"))
    assert reference.returncode == 0, reference.stderr
    assert done.returncode == 0, done.stderr
    for made in sorted((tmp_path / "want").iterdir()):
        if made.suffix != ".json":  # the JSON names the spec's path
            assert (tmp_path / "got" / made.name).read_bytes() == made.read_bytes(), made.name


@pytest.mark.parametrize("kind", ["crlf", "cr", "bom-crlf"])
def test_an_error_in_a_windows_file_points_at_its_line_and_column(tmp_path: Path, kind: str) -> None:
    text = "sensors: [person]\nactions: [radio]\n---\n"
    text += "If you are sensing person then do radio\nAlways not rado\n"
    spec = tmp_path / "w.spec"
    spec.write_bytes(CONVERSIONS[kind](text))
    done = hindsight("compile", str(spec), "-o", str(tmp_path / "out"))
    assert done.returncode == 1, done.stderr
    assert f"{spec}:5:12: error:" in done.stderr, done.stderr
    assert "\\x0d" not in done.stderr and "\r" not in done.stderr
    assert "   5 | Always not rado\n" in done.stderr
    assert "Traceback" not in done.stderr


@pytest.mark.parametrize("kind", ["crlf", "cr", "bom"])
def test_an_ltlmop_project_with_windows_line_ends_compiles(tmp_path: Path, kind: str) -> None:
    converted_copy(SPECS / "ltlmop" / "firefighting", tmp_path / "p", CONVERSIONS[kind])
    done = hindsight("compile", str(tmp_path / "p" / "firefighting.spec"), "-o", str(tmp_path / "out"))
    assert done.returncode == 0, done.stderr
    imported = hindsight(
        "import-ltlmop", str(tmp_path / "p" / "firefighting.spec"), "-o", str(tmp_path / "mission")
    )
    assert imported.returncode == 0, imported.stderr


@pytest.mark.parametrize("kind", ["crlf", "cr"])
def test_a_scenario_with_windows_line_ends_runs(tmp_path: Path, kind: str) -> None:
    converted_copy(SPECS, tmp_path / "specs", CONVERSIONS[kind])
    scenario = tmp_path / "specs" / "firefighting.scenario.yaml"
    done = hindsight("run", str(scenario), "-o", str(tmp_path / "out"), "--no-picture")
    assert done.returncode == 0, done.stderr


def test_studio_checks_a_mission_and_a_map_sent_with_windows_line_ends(tmp_path: Path) -> None:
    shutil.copytree(SPECS / "maps", tmp_path / "maps")
    shutil.copy(SPECS / "firefighting.spec", tmp_path)
    jobs = Jobs(max_running=1, timeout=60)
    try:
        client = TestClient(
            create_app(Folder.at(tmp_path), TOKEN, jobs),
            base_url="http://127.0.0.1",
            headers={"x-studio-token": TOKEN},
        )
        spec = (SPECS / "firefighting.spec").read_text(encoding="utf-8")
        checked = client.post(
            "/api/check", json={"path": "firefighting.spec", "text": "\ufeff" + spec.replace("\n", "\r\n")}
        ).json()
        assert checked["ok"], checked["diagnostics"]
        broken = spec.replace("Visit", "Vist", 1).replace("\n", "\r\n")
        wrong = client.post("/api/check", json={"path": "firefighting.spec", "text": broken}).json()
        line = spec[: spec.index("Visit")].count("\n") + 1
        assert not wrong["ok"] and wrong["diagnostics"][0]["line"] == line, wrong["diagnostics"]
        map_text = (SPECS / "maps" / "firefighting.map.yaml").read_text(encoding="utf-8")
        mapped = client.post(
            "/api/check", json={"path": "maps/firefighting.map.yaml", "text": map_text.replace("\n", "\r")}
        ).json()
        assert mapped["ok"], mapped["diagnostics"]
    finally:
        jobs.shutdown()
