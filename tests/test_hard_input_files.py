"""Files that are not what they seem, and where output goes.

A file that does not read as the expected kind (a map that is /etc/shadow) is refused once, named
and never printed; a loop of symbolic links is a file that cannot be read (exit 1), not RuntimeError
(exit 3); `-o ''` is a usage error; a spec named `...spec` writes inside build/; a write that fails
(a full disk, a file-size limit) names the file it was writing and leaves nothing behind.
"""

from __future__ import annotations

import os
import resource
import signal
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest
from starlette.testclient import TestClient

from hindsight.studio.files import Folder
from hindsight.studio.jobs import Jobs
from hindsight.studio.server import create_app
from tests.in_process import hindsight, hindsight_process

SPECS = Path(__file__).resolve().parent.parent / "specs"
TOKEN = "test-token-0123456789"
# Lines in the manner of /etc/shadow: each ends in ':', so YAML reads every line as a key.
SHADOW = "".join(f"user{k}:$6$secret{k}$hash:20228:0:99999:7:::\n" for k in range(25))


def mission(folder: Path, map_line: str) -> Path:
    spec = folder / "m.spec"
    spec.write_text(f"map: {map_line}\nactions: [beep]\n---\nAlways beep.\n", encoding="utf-8")
    return spec


# ---------------------------------------------------------------- not what they seem


@pytest.mark.parametrize("text", [SHADOW, "root:x:0:0:root:/root:/bin/bash\n" * 30, "- a\n- b\n"])
def test_a_map_that_is_not_a_map_is_refused_once_without_printing_it(tmp_path: Path, text: str) -> None:
    (tmp_path / "shadow").write_text(text, encoding="utf-8")
    done = hindsight("explain", str(mission(tmp_path, "shadow")))
    assert done.returncode == 1 and "Traceback" not in done.stderr, done.stderr
    assert done.stderr.count("error:") == 1, done.stderr
    assert "shadow:1:1: error: the file is not a map:" in done.stderr and "[map-schema]" in done.stderr
    assert "secret" not in done.stderr and "root:x" not in done.stderr and "|" not in done.stderr


def test_a_map_with_a_misspelt_key_is_still_read_as_a_map(tmp_path: Path) -> None:
    (tmp_path / "m.map.yaml").write_text("regoins:\n  - name: a\n    points: [[0,0],[1,0],[1,1]]\n")
    done = hindsight("explain", str(mission(tmp_path, "m.map.yaml")))
    assert done.returncode == 1 and "unknown key 'regoins' in the map" in done.stderr, done.stderr
    assert "did you mean 'regions'?" in done.stderr


def test_a_scenario_that_is_not_a_scenario_is_refused_once_without_printing_it(tmp_path: Path) -> None:
    (tmp_path / "shadow").write_text(SHADOW, encoding="utf-8")
    done = hindsight("run", str(tmp_path / "shadow"), "-o", str(tmp_path / "out"))
    assert done.returncode == 1 and done.stderr.count("error:") == 1, done.stderr
    assert "the file is not a scenario" in done.stderr and "secret" not in done.stderr


def test_a_regions_file_that_is_not_one_is_refused_without_printing_it(tmp_path: Path) -> None:
    (tmp_path / "shadow").write_text(SHADOW, encoding="utf-8")
    project = (SPECS / "ltlmop" / "compat" / "compat.spec").read_text(encoding="utf-8")
    spec = tmp_path / "compat.spec"
    spec.write_text(project.replace("\ncompat.regions\n", f"\n{tmp_path / 'shadow'}\n"), encoding="utf-8")
    for words in (["explain", str(spec)], ["import-ltlmop", str(spec), "-o", str(tmp_path / "out")]):
        done = hindsight(*words)
        assert done.returncode == 1 and done.stderr.count("error:") == 1, done.stderr
        assert "not an LTLMoP .regions file" in done.stderr and "secret" not in done.stderr


def loop(folder: Path, name: str) -> Path:
    first, second = folder / name, folder / f"other-{name}"
    first.symlink_to(second)
    second.symlink_to(first)
    return first


@pytest.mark.parametrize("command", ["explain", "compile", "synth", "import-ltlmop", "export-ltlmop"])
def test_a_spec_that_is_a_symlink_loop_cannot_be_read(tmp_path: Path, command: str) -> None:
    done = hindsight(command, str(loop(tmp_path, "x.spec")), "-o", str(tmp_path / "out"))
    if command == "explain":
        done = hindsight(command, str(tmp_path / "x.spec"))
    assert done.returncode == 1, done.stderr
    assert "Too many levels of symbolic links" in done.stderr and "internal error" not in done.stderr


def test_a_map_or_scenario_that_is_a_symlink_loop_is_a_located_error(tmp_path: Path) -> None:
    loop(tmp_path, "m.map.yaml")
    done = hindsight("explain", str(mission(tmp_path, "m.map.yaml")))
    assert done.returncode == 1 and "m.spec:1:6:" in done.stderr, done.stderr
    assert "Too many levels of symbolic links" in done.stderr
    done = hindsight("run", str(loop(tmp_path, "s.scenario.yaml")))
    assert done.returncode == 1 and "Too many levels of symbolic links" in done.stderr, done.stderr
    done = hindsight("verify", str(loop(tmp_path, "a.aut")), str(tmp_path / "m.spec"))
    assert done.returncode == 2 and "Too many levels of symbolic links" in done.stderr, done.stderr


def test_a_root_with_a_symlink_loop_inside_still_refuses_and_reads(tmp_path: Path) -> None:
    loop(tmp_path, "m.map.yaml")
    done = hindsight("explain", "--root", str(tmp_path), str(mission(tmp_path, "m.map.yaml")))
    assert done.returncode == 1 and "Too many levels of symbolic links" in done.stderr, done.stderr


@pytest.fixture()
def studio(tmp_path: Path) -> Iterator[TestClient]:
    jobs = Jobs(max_running=1, timeout=60)
    yield TestClient(
        create_app(Folder.at(tmp_path), TOKEN, jobs),
        base_url="http://127.0.0.1",
        headers={"x-studio-token": TOKEN},
        raise_server_exceptions=False,
    )
    jobs.shutdown()


def test_studio_lists_reads_and_checks_around_a_symlink_loop(tmp_path: Path, studio: TestClient) -> None:
    loop(tmp_path, "a.spec")
    loop(tmp_path, "a.map.yaml")
    assert studio.get("/api/files").status_code == 200
    read = studio.get("/api/file", params={"path": "a.spec"})
    assert read.status_code == 400 and "error" in read.json()
    checked = studio.post(
        "/api/check", json={"path": "m.spec", "text": "map: a.map.yaml\nactions: [beep]\n---\nAlways beep.\n"}
    )
    assert checked.status_code == 200, checked.text
    assert [d["code"] for d in checked.json()["diagnostics"]] == ["map-not-found"]


# ---------------------------------------------------------------- output paths


def test_a_spec_named_dots_writes_inside_build(tmp_path: Path) -> None:
    (tmp_path / "maps").mkdir()
    (tmp_path / "maps" / "example1.map.yaml").write_bytes((SPECS / "maps" / "example1.map.yaml").read_bytes())
    (tmp_path / "...spec").write_text(
        "map: maps/example1.map.yaml\nactions: [beep]\n---\nAlways beep.\n", encoding="utf-8"
    )
    before = sorted(path.name for path in tmp_path.iterdir())
    for command in ("compile", "export-ltlmop"):
        done = hindsight(command, "...spec", cwd=tmp_path)
        assert done.returncode == 0, done.stderr
    assert sorted(path.name for path in tmp_path.iterdir()) == sorted([*before, "build"])
    assert (tmp_path / "build" / "...spec" / "...gr1").is_file()
    assert (tmp_path / "build" / "...spec-ltlmop" / "...spec").is_file()


def test_a_scenario_named_only_by_its_suffix_writes_inside_build(tmp_path: Path) -> None:
    scenario = (SPECS / "firefighting.scenario.yaml").read_text(encoding="utf-8")
    (tmp_path / ".scenario.yaml").write_text(
        scenario.replace("spec: firefighting.spec", f"spec: {SPECS / 'firefighting.spec'}"), encoding="utf-8"
    )
    done = hindsight("run", ".scenario.yaml", "--no-picture", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "build" / ".scenario.yaml").is_dir()
    assert sorted(path.name for path in tmp_path.iterdir()) == [".scenario.yaml", "build"]


@pytest.mark.parametrize(
    "words",
    [
        ["compile", "firefighting.spec"],
        ["synth", "firefighting.spec"],
        ["export-ltlmop", "firefighting.spec"],
        ["run", "firefighting.scenario.yaml"],
        ["import-ltlmop", "ltlmop/compat/compat.spec"],
    ],
)
@pytest.mark.parametrize("empty", ["", " "])
def test_an_empty_output_folder_is_a_usage_error(tmp_path: Path, words: list[str], empty: str) -> None:
    done = hindsight(words[0], str(SPECS / words[1]), "-o", empty, cwd=tmp_path)
    assert done.returncode == 2, done.stderr
    assert "argument -o/--output: expected a folder to write into, not an empty name" in done.stderr
    assert list(tmp_path.iterdir()) == []


def _small_file_limit() -> None:  # in the child: writes past 2,000 bytes fail with EFBIG, as on a full disk
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (2000, 2000))


@pytest.mark.parametrize(
    ("words", "written"),
    [
        (["compile", "firefighting.spec"], "firefighting.gr1"),
        (["export-ltlmop", "firefighting.spec"], "firefighting.spec"),
        (["run", "firefighting.scenario.yaml", "--no-picture"], "firefighting.trace.json"),
        (["import-ltlmop", "ltlmop/firefighting/firefighting.spec"], "firefighting.import.txt"),
        (["synth", "firefighting.spec"], "firefighting.json"),
    ],
)
def test_a_write_that_fails_names_the_file(tmp_path: Path, words: list[str], written: str) -> None:
    out = tmp_path / "out"
    done = hindsight_process(
        words[0], str(SPECS / words[1]), *words[2:], "-o", str(out), preexec_fn=_small_file_limit
    )
    assert done.returncode == 1, done.stderr
    assert f" '{out / written}': File too large" in done.stderr, done.stderr
    if words[0] != "synth":  # written whole or not at all
        assert not out.exists() and "nothing was written" in done.stderr
    assert [path.name for path in tmp_path.iterdir() if path.name != "out"] == []


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="no /dev/full")
def test_a_report_to_a_full_stdout_is_an_error_that_says_so(tmp_path: Path) -> None:
    with open("/dev/full", "w") as full:
        done = subprocess.run(
            [sys.executable, "-m", "hindsight", "explain", str(SPECS / "firefighting.spec")],
            stdout=full,
            stderr=subprocess.PIPE,
            text=True,
            timeout=120,
        )
    assert done.returncode == 1 and "cannot write to stdout: No space left on device" in done.stderr
    assert os.path.exists("/dev/full")


@pytest.mark.parametrize(
    ("words", "code"),
    [
        (["import-ltlmop", str(SPECS / "ltlmop" / "compat" / "compat.spec"), "-o", "out\x00put"], 2),
        (["explain", "x\x00.spec"], 1),
        (["run", "x\x00.scenario.yaml"], 1),
        (["verify", "a\x00.aut", str(SPECS / "firefighting.spec")], 2),
        (["explain", str(SPECS / "firefighting.spec"), "--root", "/tmp\x00x"], 1),
        # found by test_cli_fuzz: the counter-strategy's file name reached open() (ValueError, exit 3)
        (["synth", str(SPECS / "firefighting_unrealizable.spec"), "--counter-strategy", "c\x00s.json"], 2),
    ],
)
def test_a_nul_character_in_a_path_is_an_error_not_a_crash(
    tmp_path: Path,
    words: list[str],
    code: int,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    """A NUL cannot reach a real command line, but it reaches main() (the fuzz campaign's find)."""
    from hindsight.cli import main

    monkeypatch.chdir(tmp_path)
    try:
        status = main(words)
    except SystemExit as exit_:
        status = exit_.code
    err = capsys.readouterr().err
    assert status == code and "internal error" not in err, err
    assert "\x00" not in err and list(tmp_path.iterdir()) == []
