"""What reaches the terminal, and what the command line does with odd streams and options.

Escape codes a user wrote are printed escaped in messages; a megabyte of one name is cut to a readable
length; a closed stdout or stderr ends in no traceback; `verify` of an empty `.aut` is a malformed file
(exit 2); every numeric option (`--timeout`, `--max-memory`, of synth, compile, run and studio) is read
by one function that refuses nan, inf, zero, negatives and values past its range.
"""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import pytest

from hindsight.compiler.diagnostics import Diagnostic, render
from hindsight.compiler.options import MAX_MEMORY_MB, MAX_TIMEOUT, memory_option, timeout_option
from hindsight.compiler.source import MESSAGE_MAX, QUOTED_MAX, Source, Span, printable
from tests.in_process import hindsight, hindsight_process

SPECS = Path(__file__).resolve().parent.parent / "specs"
ESCAPES = ["\x1b[2J", "\x1b]0;owned\x07", "\x9b31m", "\u202e", "\r"]


def raw_controls(text: str) -> list[str]:
    return [char for char in text if not (char.isprintable() or char in "\n\t")]


# ---------------------------------------------------------------- escape codes and long input


@pytest.mark.parametrize("escape", ESCAPES)
def test_printable_escapes_control_characters_and_keeps_line_ends(escape: str) -> None:
    shown = printable(f"unknown name 'a{escape}b'\n  hint: x\ty")
    assert not raw_controls(shown) and "\n  hint: x\ty" in shown
    assert shown.startswith("unknown name 'a\\")


def test_printable_cuts_long_quoted_input_and_long_messages() -> None:
    shown = printable(f"unknown name '{'x' * 1_000_000}' in the map's sentence")
    assert shown == f"unknown name '{'x' * QUOTED_MAX}...' in the map's sentence"
    assert printable("the map's " + "y" * 300 + " 'a'") == "the map's " + "y" * 300 + " 'a'"  # an apostrophe
    assert len(printable("z" * 10_000)) == MESSAGE_MAX + 3


# The same codes as YAML writes them in a double-quoted string: the header reader decodes them.
YAML_ESCAPES = ["\\e[2J", "\\e]0;owned\\a", "\\x9b31m", "\\u202e", "\\r", "\\x00"]


@pytest.mark.parametrize("escape", YAML_ESCAPES)
def test_escape_codes_in_a_header_reach_the_terminal_escaped(tmp_path: Path, escape: str) -> None:
    spec = tmp_path / "e.spec"
    spec.write_text(f'actions: ["a{escape}b"]\n"k{escape}": 1\n---\nAlways beep.\n', encoding="utf-8")
    done = hindsight("explain", str(spec))
    assert done.returncode == 1 and "Traceback" not in done.stderr, done.stderr
    assert not raw_controls(done.stderr), repr(done.stderr)
    assert "[bad-name]" in done.stderr and "[unknown-setting]" in done.stderr, done.stderr
    assert "error: 'a\\" in done.stderr and "unknown header setting 'k\\" in done.stderr


def test_a_rendered_diagnostic_escapes_its_message_hint_and_path() -> None:
    source = Source("m\x1b[31m.spec", "sensors: [x]\n")
    shown = render(Diagnostic("error", "bad-name", "'\x1b[2J' is bad", source, Span(0, 1), "try '\x07'"))
    assert not raw_controls(shown) and "'\\x1b[2J' is bad" in shown and "try '\\x07'" in shown


def test_an_unknown_name_of_a_megabyte_is_cut_to_a_readable_length(tmp_path: Path) -> None:
    spec = tmp_path / "long.spec"
    (tmp_path / "m.map.yaml").write_text(
        (SPECS / "maps" / "example1.map.yaml").read_text(encoding="utf-8"), encoding="utf-8"
    )
    spec.write_text(f"map: m.map.yaml\nactions: [beep]\n---\nAlways {'x' * (1 << 20)}.\n", encoding="utf-8")
    done = hindsight("explain", str(spec))
    assert done.returncode == 1 and "unknown name 'xxxx" in done.stderr, done.stderr[:500]
    assert len(done.stderr) < 2_000


def test_a_path_with_escape_codes_is_printed_escaped() -> None:
    for words in (["explain", "\x1b[2Jx.spec"], ["verify", "\x1b[2Jx.aut", "\x1b[2Jx.spec"]):
        done = hindsight(*words)
        assert done.returncode in (1, 2) and "\\x1b[2Jx" in done.stderr, done.stderr
        assert not raw_controls(done.stderr)
    done = hindsight("explain", "n" * 100_000 + ".spec")
    assert done.returncode == 1 and len(done.stderr) < 500, done.stderr[:300]


# ---------------------------------------------------------------- closed streams


def _close(*descriptors: int) -> Callable[[], None]:
    def close() -> None:
        for descriptor in descriptors:
            os.close(descriptor)

    return close


def test_a_closed_stdout_is_an_error_not_a_traceback() -> None:
    done = hindsight_process("explain", str(SPECS / "firefighting.spec"), stdout=None, preexec_fn=_close(1))
    assert done.returncode == 1 and "Traceback" not in done.stderr, done.stderr
    assert done.stderr == "hindsight: error: cannot write to stdout: it was closed when hindsight started\n"


def test_a_command_that_prints_nothing_runs_with_stdout_closed(tmp_path: Path) -> None:
    out = tmp_path / "out"
    done = hindsight_process(
        "compile", str(SPECS / "cafe.spec"), "-o", str(out), stdout=None, preexec_fn=_close(1)
    )  # the cafe: a mission that compiles without warnings
    assert done.returncode == 0 and done.stderr == "", done.stderr
    assert (out / "cafe.gr1").is_file()


def test_closed_stdout_and_stderr_end_quietly_with_the_exit_code(tmp_path: Path) -> None:
    done = subprocess.run(
        [sys.executable, "-m", "hindsight", "explain", str(tmp_path / "missing.spec")],
        preexec_fn=_close(1, 2),
        timeout=120,
    )
    assert done.returncode == 1
    done = subprocess.run(
        [sys.executable, "-m", "hindsight", "explain", str(SPECS / "firefighting.spec")],
        stdout=subprocess.DEVNULL,
        preexec_fn=_close(2),
        timeout=120,
    )
    assert done.returncode == 0


# ---------------------------------------------------------------- verify of an empty automaton


@pytest.mark.parametrize("text", ["", "\n\n", "WARNING: nothing here\n"])
def test_verify_of_an_aut_without_states_is_a_malformed_file(tmp_path: Path, text: str) -> None:
    aut = tmp_path / "empty.aut"
    aut.write_text(text, encoding="utf-8")
    done = hindsight("verify", str(aut), str(SPECS / "firefighting.spec"))
    assert done.returncode == 2, done.stdout + done.stderr
    assert f"{aut}:1:1: the file holds no automaton" in done.stderr and done.stdout == ""
    run = hindsight(
        "run",
        str(SPECS / "firefighting.scenario.yaml"),
        "--automaton",
        str(aut),
        "--no-picture",
        "-o",
        str(tmp_path / "out"),
    )
    assert run.returncode != 0 and "the file holds no automaton" in run.stderr, run.stderr
    assert "Traceback" not in run.stderr


# ---------------------------------------------------------------- numeric options


BAD_TIMEOUTS = ["-5", "0", "nan", "inf", "-inf", "1e400", "soon", str(MAX_TIMEOUT * 2)]
BAD_MEMORY = ["-1", "0", "1.5", "nan", "1e9", str(MAX_MEMORY_MB + 1), "9" * 30]


@pytest.mark.parametrize("text", BAD_TIMEOUTS)
def test_the_timeout_option_refuses_what_is_no_time_limit(text: str) -> None:
    import argparse

    with pytest.raises(argparse.ArgumentTypeError, match="expected a positive number of seconds"):
        timeout_option(text)


@pytest.mark.parametrize("text", BAD_MEMORY)
def test_the_memory_option_refuses_what_is_no_memory_limit(text: str) -> None:
    import argparse

    with pytest.raises(argparse.ArgumentTypeError, match="expected a positive number of megabytes"):
        memory_option(text)


def test_the_options_take_sensible_values() -> None:
    assert timeout_option("0.5") == 0.5 and timeout_option("120") == 120.0
    assert memory_option("4096") == 4096 and memory_option(str(MAX_MEMORY_MB)) == MAX_MEMORY_MB


@pytest.mark.parametrize(
    ("option", "value"),
    [("--timeout", "-5"), ("--timeout", "nan"), ("--max-memory", "0"), ("--max-memory", "9" * 30)],
)
@pytest.mark.parametrize("command", ["studio", "synth", "compile", "run"])
def test_every_command_refuses_a_bad_numeric_option_with_exit_2(
    tmp_path: Path, command: str, option: str, value: str
) -> None:
    target = {
        "studio": str(tmp_path),
        "synth": str(SPECS / "firefighting.spec"),
        "compile": str(SPECS / "firefighting.spec"),
        "run": str(SPECS / "firefighting.scenario.yaml"),
    }[command]
    done = hindsight_process(  # a process: were the option taken, studio would serve until the timeout
        command,
        target,
        f"{option}={value}",
        "--no-browser" if command == "studio" else "-o",
        *([] if command == "studio" else [str(tmp_path / "out")]),
        timeout=30,
    )
    assert done.returncode == 2, done.stderr
    assert f"argument {option}: expected a positive number of" in done.stderr
    assert "Traceback" not in done.stderr and not (tmp_path / "out").exists()
