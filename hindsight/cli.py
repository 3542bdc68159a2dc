"""The command line: `hindsight COMMAND ...`, a thin layer over the pipeline, the solver and the runtime.

In: argv. Out: files in the output directory, reports on stdout, diagnostics on stderr, and an exit
code (0 ok, 1 the spec is wrong or unrealizable or a file cannot be read or written, 2 usage, 3 a bug
in Hindsight, 141 stdout was closed early, after every file was written). Each subcommand lives in its
own module (`add_parser(subparsers)` and `run(args) -> int`), listed in `COMMANDS` and imported only
when it runs, so a missing or slow solver never breaks `compile`. Shared pieces are in
hindsight/common.py.
"""

from __future__ import annotations

import argparse
import errno
import importlib
import io
import logging
import os
import signal
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from types import ModuleType
from typing import TextIO, cast

import hindsight
from hindsight.common import INTERNAL, OK, PIPE_CLOSED, REPORT, SPEC_ERROR, USAGE, Failure
from hindsight.compiler.files import root_given

__all__ = ["COMMANDS", "INTERNAL", "OK", "SPEC_ERROR", "USAGE", "Command", "build_parser", "main"]


@dataclass(frozen=True, slots=True)
class Command:
    """A subcommand: its name, the module that adds its parser and runs it, and its line in `--help`."""

    name: str
    module: str
    summary: str


# A new subcommand is one module and one line here.
COMMANDS = (
    Command("compile", "hindsight.compile_command", "compile a spec and write every emitted file"),
    Command("explain", "hindsight.explain_command", "print each sentence beside the GR(1) it became"),
    Command("synth", "hindsight.synth_command", "synthesize a controller (automaton .json .dot .aut)"),
    Command("verify", "hindsight.verify_command", "check a synthesized automaton against its spec"),
    Command("run", "hindsight.run_command", "simulate a mission on its scenario, re-synthesizing on the way"),
    Command("campaign", "hindsight.campaign_command", "thousands of randomized runs of a mission, on Dask"),
    Command(
        "studio", "hindsight.studio_command", "write, check, solve, simulate and play missions in the browser"
    ),
    Command("lsp", "hindsight.lsp.command", "the language server (LSP over stdio) for editors"),
    Command("import-ltlmop", "hindsight.import_ltlmop_command", "an LTLMoP project as our mission and map"),
    Command("export-ltlmop", "hindsight.export_ltlmop_command", "write a mission as an LTLMoP project"),
)


# ---------------------------------------------------------------- parser


def build_parser(command: str | None = None, *, others: bool = True) -> argparse.ArgumentParser:
    """Return the argument parser; the subcommand named `command` (if any) is imported to add its options.

    The other subcommands are listed (for the help and for the error on an unknown one) unless
    `others` is false and `command` is one: `hindsight synth ...` shows only synth's usage, so it
    skips seven parsers and the search for their modules (start-up, docs/solver.md).
    """
    parser = argparse.ArgumentParser(
        prog="hindsight",
        description="Compile structured-English robot missions to GR(1), synthesize and check controllers.",
    )
    parser.add_argument("--version", action="version", version=f"hindsight {hindsight.__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    chosen = next((entry for entry in COMMANDS if entry.name == command), None)
    for entry in COMMANDS:
        if entry is chosen:
            module = command_module(entry)
            module.add_parser(subparsers)
            subparsers.choices[entry.name].set_defaults(run=module.run)
        elif chosen is None or others:
            # Listed in the help only; its real options are added when it is the command.
            subparsers.add_parser(entry.name, help=entry.summary, add_help=False)
    return parser


def command_module(entry: Command) -> ModuleType:
    """Import a subcommand's module."""
    return importlib.import_module(entry.module)


def _command_word(argv: Sequence[str]) -> str | None:
    """Return the subcommand named in argv: its first word that is not an option."""
    return next((word for word in argv if not word.startswith("-")), None)


# ---------------------------------------------------------------- stdout


class _GuardedStdout(io.TextIOBase):
    """stdout that never raises: a closed pipe or a full disk is noted, and what follows is dropped.

    A reader that goes away (`hindsight run S | head -1`) must not cost the files the command is
    writing; `main` reports what happened once the command has finished.
    """

    def __init__(self, inner: TextIO) -> None:
        super().__init__()
        self.inner = inner
        self.error: OSError | None = None

    @property
    def encoding(self) -> str:  # type: ignore[override]
        return getattr(self.inner, "encoding", "utf-8")

    def isatty(self) -> bool:
        return self.inner.isatty()

    def fileno(self) -> int:
        return self.inner.fileno()

    def writable(self) -> bool:
        return True

    def write(self, text: str) -> int:
        if self.error is None:
            try:
                self.inner.write(text)
            except OSError as error:
                self.error = error
        return len(text)

    def flush(self) -> None:
        if self.error is None:
            try:
                self.inner.flush()
            except OSError as error:
                self.error = error


class _ClosedStream(io.TextIOBase):
    """What stands for stdout or stderr when the process started with that descriptor closed
    (`hindsight ... >&-`): Python then gives None, and every print would be an AttributeError.
    Writing fails as a closed descriptor does (EBADF); for stderr the failure is dropped."""

    def __init__(self, raises: bool) -> None:
        super().__init__()
        self.raises = raises

    @property
    def encoding(self) -> str:  # type: ignore[override]
        return "utf-8"

    def writable(self) -> bool:
        return True

    def isatty(self) -> bool:
        return False

    def fileno(self) -> int:
        raise OSError(errno.EBADF, "the stream was closed when hindsight started")

    def write(self, text: str) -> int:
        if self.raises:
            raise OSError(errno.EBADF, "it was closed when hindsight started")
        return len(text)


def _reserve_closed_descriptors() -> None:
    """Hold descriptors 1 and 2 open on /dev/null when they started closed, so that no file this
    process opens later becomes its stdout or stderr (and a child's, such as dot's)."""
    for descriptor in (1, 2):
        try:
            os.fstat(descriptor)
        except OSError:
            try:
                spare = os.open(os.devnull, os.O_WRONLY)
                if spare != descriptor:
                    os.dup2(spare, descriptor)
                    os.close(spare)
            except OSError:
                pass


def _stdout_status(guard: _GuardedStdout, status: int, real: bool) -> int:
    """Flush stdout; return the exit code, saying so when stdout could not take the report."""
    guard.flush()
    error = guard.error
    if error is None:
        return status
    if real:  # stop Python's own flush at exit from failing again on the same descriptor
        try:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, guard.fileno())
        except (OSError, ValueError):
            pass
    if isinstance(error, BrokenPipeError) or error.errno == errno.EPIPE:
        return status if status != OK else PIPE_CLOSED
    print(f"hindsight: error: cannot write to stdout: {error.strerror or error}", file=sys.stderr)
    return status if status != OK else SPEC_ERROR


# ---------------------------------------------------------------- entry point


def _interrupt(signum: int, frame: object) -> None:
    """Turn SIGTERM into KeyboardInterrupt, so that staging directories are removed on the way out."""
    raise KeyboardInterrupt


LIBRARY_LOGGERS = ("dd", "omega", "lark", "matplotlib", "PIL")  # their log lines are not Hindsight's


def quiet_libraries() -> None:
    """Keep libraries' log records off stderr: dd logs 'Call to `BDD.let` with no effect' on some
    unrealizable specs, and Python prints an unhandled WARNING record (logging.lastResort)."""
    for name in LIBRARY_LOGGERS:
        logger = logging.getLogger(name)
        if not any(isinstance(handler, logging.NullHandler) for handler in logger.handlers):
            logger.addHandler(logging.NullHandler())
        logger.propagate = False


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code."""
    words = list(sys.argv[1:] if argv is None else argv)
    real = argv is None  # a real command line, not a test
    quiet_libraries()
    if real:  # let `kill` clean up like Ctrl-C
        signal.signal(signal.SIGTERM, _interrupt)
    saved, saved_stderr = sys.stdout, sys.stderr
    if saved is None or saved_stderr is None:  # started with a closed descriptor
        if real:
            _reserve_closed_descriptors()
        if saved_stderr is None:
            sys.stderr = _ClosedStream(raises=False)
    guard = _GuardedStdout(saved if saved is not None else cast(TextIO, _ClosedStream(raises=True)))
    sys.stdout = guard
    try:
        return _stdout_status(guard, _run(words), real)
    finally:
        sys.stdout, sys.stderr = saved, saved_stderr


def _run(words: list[str]) -> int:
    try:
        command = _command_word(words)
        # `hindsight --help synth` lists every subcommand; `hindsight synth ...` needs only its own
        args = build_parser(command, others=words[:1] != [command]).parse_args(words)
        with root_given(getattr(args, "root", None)):  # --root DIR (compiler/files.py)
            status: int | None = args.run(args)
        return OK if status is None else int(status)
    except Failure as failure:
        print(_printable(str(failure)), file=sys.stderr)
        return failure.code
    except KeyboardInterrupt:
        print("hindsight: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # a pipe closed under stderr, or a library's own write to stdout
        return PIPE_CLOSED
    except OSError as error:  # the file system refused (a path through a file, a full disk): not a bug
        where = f" '{os.fsdecode(error.filename)}'" if error.filename else ""
        message = f"hindsight: error: cannot read or write{where}: {error.strerror or error}"
        print(_printable(message), file=sys.stderr)
        return SPEC_ERROR
    except Exception as error:
        print(
            _printable(f"hindsight: internal error: {type(error).__name__}: {error}\nhindsight: {REPORT}"),
            file=sys.stderr,
        )
        return INTERNAL


def _printable(message: str) -> str:
    """A message as it may reach the terminal: what the user wrote in it, escaped and cut short."""
    from hindsight.compiler.text import printable

    return printable(message)
