"""Run `hindsight WORDS...` inside the test process, through the command line's own entry point.

`hindsight.cli.main(words)` is what the console script calls: the same parser, commands, messages and
exit codes, without starting an interpreter and importing the compiler and CUDD for every call (about
half a second of CPU each, across hundreds of calls). Tests of what only a real process has (closed
descriptors, signals, `python -m`, the memory bound of a whole process, hash seeds) start one instead.
"""

from __future__ import annotations

import contextlib
import io
import os
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

from hindsight.cli import main


@dataclass(frozen=True, slots=True)
class Ran:
    """What a call printed and returned, with the fields of subprocess.CompletedProcess that tests read."""

    args: tuple[str, ...]
    returncode: int
    stdout: str
    stderr: str


def hindsight(*words: str, cwd: Path | str | None = None, env: dict[str, str] | None = None) -> Ran:
    """Run the command line on `words` in `cwd` (default: here) with `env` as the whole environment."""
    saved_environment, saved_directory = dict(os.environ), os.getcwd()
    out, err = io.StringIO(), io.StringIO()
    try:
        if env is not None:
            os.environ.clear()
            os.environ.update(env)
        if cwd is not None:
            os.chdir(cwd)
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = main(list(words))
            except SystemExit as done:  # argparse's --help, --version and usage errors
                code = done.code if isinstance(done.code, int) else (0 if done.code is None else 1)
    finally:
        os.chdir(saved_directory)
        os.environ.clear()
        os.environ.update(saved_environment)
    return Ran(words, code, out.getvalue(), err.getvalue())


def hindsight_process(*words: str, **options: object) -> subprocess.CompletedProcess[str]:
    """Run `python -m hindsight WORDS...` as a process of its own, for what only a process has."""
    options = {"capture_output": True, "text": True, "timeout": 120} | options
    return subprocess.run([sys.executable, "-m", "hindsight", *words], **options)  # type: ignore[call-overload, no-any-return]
