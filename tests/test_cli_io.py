"""The command line when its surroundings fail: a closed pipe, a full disk, an unwritable or odd path,
a binary file, a staging folder left behind by a killed run.

The command runs in a fresh interpreter, as a user runs it, so that Python's own handling of stdout
at exit is part of what is tested.
"""

from __future__ import annotations

import io
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from hindsight import cli
from hindsight.common import LARGE_SPEC_LINES, PIPE_CLOSED, remove_stale_stages
from tests.golden_update import REPO, in_repo

SPEC = "specs/cafe.spec"  # a mission that compiles without warnings: its stderr is the output under test


def hindsight(*argv: str, stdout: int | None = subprocess.PIPE) -> subprocess.CompletedProcess[bytes]:
    """Run the command line in a new interpreter with unbuffered stdout (each print is a write)."""
    environment = {**os.environ, "PYTHONUNBUFFERED": "1", "PATH": ""}  # no Graphviz: faster, the same files
    return subprocess.run(
        [sys.executable, "-m", "hindsight", *argv],
        cwd=REPO,
        stdout=stdout,
        stderr=subprocess.PIPE,
        env=environment,
        timeout=300,
        check=False,
    )


def closed_pipe() -> int:
    """Return the write end of a pipe whose reader is already gone (`hindsight ... | true`)."""
    read, write = os.pipe()
    os.close(read)
    return write


# ---------------------------------------------------------------- defect 3: a closed pipe


@pytest.mark.parametrize("command", [("compile", SPEC, "--synth", "-o"), ("synth", SPEC, "-o")])
def test_a_closed_stdout_costs_no_file(command: tuple[str, ...], tmp_path: Path) -> None:
    out = tmp_path / "out"
    pipe = closed_pipe()
    try:
        done = hindsight(*command, str(out), stdout=pipe)
    finally:
        os.close(pipe)
    stderr = done.stderr.decode()
    assert done.returncode == PIPE_CLOSED, stderr
    assert "Traceback" not in stderr and "Exception ignored" not in stderr, stderr
    assert (out / "cafe.json").is_file() and (out / "cafe.aut").is_file()
    assert [p.name for p in tmp_path.iterdir()] == ["out"], "no staging directory is left behind"


def test_a_closed_stdout_after_a_report_is_exit_141(tmp_path: Path) -> None:
    pipe = closed_pipe()
    try:
        done = hindsight("explain", SPEC, stdout=pipe)
    finally:
        os.close(pipe)
    assert (done.returncode, done.stderr) == (PIPE_CLOSED, b"")


# ---------------------------------------------------------------- defect 5: cannot read or write


def test_stdout_on_a_full_disk_is_a_message_not_a_traceback() -> None:
    with open("/dev/full", "wb") as full:
        done = hindsight("explain", SPEC, stdout=full.fileno())
    stderr = done.stderr.decode()
    assert done.returncode == cli.SPEC_ERROR, stderr
    assert stderr == "hindsight: error: cannot write to stdout: No space left on device\n"


@pytest.mark.parametrize(
    "output", ["/proc/hindsight-cannot-be-here/out", "/proc/version/out", "/dev/null/out"]
)
def test_an_output_directory_that_cannot_be_made(output: str, capsys: pytest.CaptureFixture[str]) -> None:
    with in_repo():
        code = cli.main(["compile", SPEC, "--emit", "gr1", "-o", output])
    out, err = capsys.readouterr()
    assert code == cli.SPEC_ERROR and out == ""
    assert re.fullmatch(rf"hindsight: error: cannot write '{re.escape(output)}': [^\n]+\n", err), err


def test_a_binary_slugsin_cannot_be_read(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    binary = tmp_path / "x.slugsin"
    binary.write_bytes(b"[INPUT]\n\xff\xfe\x00\x81\n")
    for argv in (["synth", str(binary)], ["verify", str(tmp_path / "x.json"), str(binary)]):
        code = cli.main(argv)
        _, err = capsys.readouterr()
        assert code == cli.USAGE, err
        assert f"{binary}" in err and "UTF-8" in err and "Traceback" not in err, err


def test_a_binary_spec_cannot_be_read(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    binary = tmp_path / "x.spec"
    binary.write_bytes(b"\xff\xfe---\n\x00")
    assert cli.main(["compile", str(binary), "-o", str(tmp_path / "out")]) == cli.SPEC_ERROR
    _, err = capsys.readouterr()
    assert err.startswith(f"hindsight: error: spec '{binary}' is not UTF-8 text"), err
    assert not (tmp_path / "out").exists()


# ---------------------------------------------------------------- defect 10: stale staging


def dead_pid() -> int:
    """Return the PID of a process that has ended."""
    child = subprocess.Popen([sys.executable, "-c", "pass"])
    child.wait()
    return child.pid


def test_a_stale_staging_folder_is_removed_and_said(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out"
    stale = tmp_path / f".out.{dead_pid()}-k9x2.tmp"  # a run killed while writing
    stale.mkdir()
    (stale / "cafe.gr1").write_text("half written", encoding="utf-8")
    alive = tmp_path / f".out.{os.getppid()}-live.tmp"  # our parent runs: its staging stays
    alive.mkdir()
    other = tmp_path / f".other.{dead_pid()}-abcd.tmp"  # another output's: not ours to remove
    other.mkdir()
    with in_repo():
        code = cli.main(["compile", SPEC, "--emit", "gr1", "-o", str(out)])
    _, err = capsys.readouterr()
    assert code == cli.OK
    assert err.startswith(f"hindsight: removed '{stale}', left behind by an earlier run that was stopped")
    assert err.count("\n") == 1, err
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(["out", alive.name, other.name])


def test_a_killed_run_leaves_its_staging_folder_for_the_next_run(tmp_path: Path) -> None:
    out = tmp_path / "out"
    # A run that stops for ever inside `staging`, as `kill -9` finds one that writes a large output.
    script = (
        "import sys, time\n"
        "from pathlib import Path\n"
        "from hindsight.common import staging\n"
        "with staging(Path(sys.argv[1])) as stage:\n"
        "    (stage / 'x.txt').write_text('partial')\n"
        "    print(stage, flush=True)\n"
        "    time.sleep(600)\n"
    )
    child = subprocess.Popen(
        [sys.executable, "-c", script, str(out)], cwd=REPO, stdout=subprocess.PIPE, text=True
    )
    assert child.stdout is not None
    stage = Path(child.stdout.readline().strip())
    assert stage.is_dir() and stage.parent == tmp_path
    assert remove_stale_stages(out, sys.stderr) == [], "a running process's staging is left alone"
    child.kill()  # SIGKILL: no clean-up runs
    child.wait()
    child.stdout.close()
    assert stage.is_dir()
    done = hindsight("compile", SPEC, "--emit", "gr1", "-o", str(out))
    assert done.returncode == 0 and f"removed '{stage}'" in done.stderr.decode()
    assert [p.name for p in tmp_path.iterdir()] == ["out"]


def test_sigterm_during_a_write_removes_the_staging_folder_and_writes_nothing(tmp_path: Path) -> None:
    out = tmp_path / "out"
    # The real command line (`main()` reads sys.argv and turns SIGTERM into Ctrl-C), held inside its
    # first write to the staging folder until the signal comes.
    script = (
        "import sys, time\n"
        "from hindsight import cli, common\n"
        "real = common.write_text\n"
        "def held(path, text):\n"
        "    real(path, text)\n"
        "    sys.__stdout__.write(f'{path.parent}\\n')\n"
        "    sys.__stdout__.flush()\n"
        "    time.sleep(600)\n"
        "common.write_text = held\n"
        "sys.argv = ['hindsight', 'compile', sys.argv[1], '--emit', 'gr1', '-o', sys.argv[2]]\n"
        "sys.exit(cli.main())\n"
    )
    child = subprocess.Popen(
        [sys.executable, "-c", script, SPEC, str(out)],
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert child.stdout is not None and child.stderr is not None
    stage = Path(child.stdout.readline().strip())
    assert stage.is_dir() and stage.parent == tmp_path
    child.terminate()  # SIGTERM
    assert child.wait(timeout=60) == 130
    assert child.stderr.read() == "hindsight: interrupted\n"
    child.stdout.close()
    child.stderr.close()
    assert list(tmp_path.iterdir()) == []  # neither the staging folder nor a half-written output


# ---------------------------------------------------------------- defect 13: the docs list every option


def subcommand_options() -> dict[str, list[tuple[str, ...]]]:
    """Return each subcommand's options, as `--help` lists them (each with its spellings)."""
    options: dict[str, list[tuple[str, ...]]] = {}
    for entry in cli.COMMANDS:
        parser = cli.build_parser(entry.name)
        subparsers = next(a for a in parser._actions if a.dest == "command")
        sub = subparsers.choices[entry.name]  # type: ignore[attr-defined]
        options[entry.name] = [
            tuple(action.option_strings) for action in sub._actions if action.option_strings
        ]
    return options


def test_every_option_of_every_subcommand_is_in_docs_cli_md() -> None:
    text = (REPO / "docs" / "cli.md").read_text(encoding="utf-8")
    options = subcommand_options()
    assert ("--dump-after",) in options["compile"] and ("--max-problems",) in options["verify"]
    missing = [
        f"{command} {'/'.join(spellings)}"
        for command, listed in options.items()
        for spellings in listed
        if "--help" not in spellings
        and not any(re.search(rf"hindsight {command} [^\n]*{re.escape(s)}\b", text) for s in spellings)
    ]
    assert not missing, f"docs/cli.md's command list lacks: {missing}"


def test_every_subcommand_is_in_docs_cli_md() -> None:
    text = (REPO / "docs" / "cli.md").read_text(encoding="utf-8")
    missing = [entry.name for entry in cli.COMMANDS if f"\nhindsight {entry.name} " not in text]
    assert not missing, f"docs/cli.md's command list lacks: {missing}"


def test_synth_into_a_path_that_is_a_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # found by tests/test_cli_fuzz.py: synth makes its -o directory itself, and met the file
    taken = tmp_path / "taken"
    taken.write_text("a file", encoding="utf-8")
    mission = tmp_path / "m.spec"
    mission.write_text("sensors: [s]\nactions: [a]\n---\nInfinitely often do a\n", encoding="utf-8")
    code = cli.main(["synth", str(mission), "-o", str(taken)])
    _, err = capsys.readouterr()
    assert code == cli.SPEC_ERROR, err
    assert err.endswith(f"hindsight: error: cannot read or write '{taken}': File exists\n"), err
    assert taken.read_text(encoding="utf-8") == "a file"


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


@pytest.mark.parametrize("terminal", [True, False])
def test_a_large_spec_says_it_is_compiling_on_a_terminal(
    terminal: bool, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    spec = tmp_path / "long.spec"
    notes = "".join(f"# note {n}\n" for n in range(LARGE_SPEC_LINES))
    spec.write_text(f"actions: [a]\n---\n{notes}Infinitely often do a\n", encoding="utf-8")
    stderr = _Terminal() if terminal else io.StringIO()
    monkeypatch.setattr(sys, "stderr", stderr)
    assert cli.main(["compile", str(spec), "--emit", "gr1", "-o", str(tmp_path / "out")]) == cli.OK
    said = stderr.getvalue()
    if terminal:
        assert said.startswith(f"hindsight: compiling {spec} (2,003 lines)\nhindsight: compiled in "), said
    else:
        assert said == ""
