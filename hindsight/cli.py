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
import gc
import importlib
import importlib.util
import io
import os
import signal
import sys
from collections.abc import Sequence
from types import ModuleType
from typing import Any, NamedTuple, TextIO

from hindsight.compiler.deferred_imports import deferring

# Loaded on first use (compiler/deferred_imports.py; docs/solver.md, "Start-up (session 5)"): inspect
# (with ast, dis and tokenize), which dataclasses imports to write a signature into the docstring of a
# class that has none (and copy, for asdict and astuple), and traceback (linecache, tokenize,
# textwrap), which logging imports to format exceptions. A command that needs none of them starts
# 10-15 ms sooner. dataclasses and logging are imported here, before any module of ours needs them,
# so that the deferral holds whichever module comes first.
STARTUP_DEFERRED = ("inspect", "traceback", "copy")
with deferring(STARTUP_DEFERRED):
    import dataclasses  # noqa: F401 (imported under the deferral)
    import logging

    import hindsight
    from hindsight.common import INTERNAL, OK, PIPE_CLOSED, REPORT, SPEC_ERROR, USAGE, Failure
    from hindsight.compiler.files import root_given

__all__ = ["COMMANDS", "INTERNAL", "OK", "SPEC_ERROR", "USAGE", "Command", "build_parser", "main"]


class Command(NamedTuple):  # a named tuple: created in 0.2 ms at start-up, a dataclass in 0.9 ms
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
    Command(
        "studio", "hindsight.studio.command", "write, check, solve, simulate and play missions in the browser"
    ),
    Command("import-ltlmop", "hindsight.import_ltlmop_command", "an LTLMoP project as our mission and map"),
    Command("export-ltlmop", "hindsight.export_ltlmop_command", "write a mission as an LTLMoP project"),
)
PLUGINS = COMMANDS  # the name tests/golden_update.py looks the solver up by


# ---------------------------------------------------------------- parser


class _HelpFormatter(argparse.HelpFormatter):
    """argparse's help layout, at the terminal's width read without importing shutil.

    argparse makes a formatter at every `add_argument` (to check the metavar), and the default one
    takes its width from shutil.get_terminal_size: shutil imports bz2 and lzma with their C libraries,
    3-5 ms of a verdict's start-up (docs/solver.md, "Start-up (session 5)"). The width is shutil's.
    """

    def __init__(
        self, prog: str, indent_increment: int = 2, max_help_position: int = 24, width: int | None = None
    ) -> None:
        super().__init__(
            prog, indent_increment, max_help_position, _columns() - 2 if width is None else width
        )


def _columns() -> int:
    """The terminal width as shutil.get_terminal_size gives it: $COLUMNS, else stdout's terminal, else 80."""
    try:
        columns = int(os.environ["COLUMNS"])
    except (KeyError, ValueError):
        columns = 0
    if columns > 0:
        return columns
    try:
        columns = os.get_terminal_size(sys.__stdout__.fileno()).columns  # type: ignore[union-attr]
    except (AttributeError, ValueError, OSError):
        columns = 0
    return columns or 80


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose help formatter is `_HelpFormatter` unless told; its subparsers are too."""

    def __init__(
        self, *args: Any, formatter_class: type[argparse.HelpFormatter] = _HelpFormatter, **kwargs: Any
    ):
        super().__init__(*args, formatter_class=formatter_class, **kwargs)


def build_parser(command: str | None = None, *, others: bool = True) -> argparse.ArgumentParser:
    """Return the argument parser; the subcommand named `command` (if any) is imported to add its options.

    The other subcommands are listed (for the help and for the error on an unknown one) unless
    `others` is false and `command` is one: `hindsight synth ...` shows only synth's usage, so it
    skips seven parsers and the search for their modules (start-up, docs/solver.md).
    """
    parser = _Parser(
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
        elif (chosen is None or others) and plugin_available(entry):
            # Listed in the help only; its real options are added when it is the command.
            subparsers.add_parser(entry.name, help=entry.summary, add_help=False)
    return parser


def plugin_available(entry: Command) -> bool:
    """Tell whether a subcommand's module is installed."""
    try:
        return importlib.util.find_spec(entry.module) is not None
    except ImportError:
        return False


def command_module(entry: Command) -> ModuleType:
    """Import a subcommand's module, or fail with a usage error when it is not installed."""
    if not plugin_available(entry):
        raise Failure(f"hindsight: error: '{entry.name}' is not available in this installation", USAGE)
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
    guard = _GuardedStdout(saved if saved is not None else _ClosedStream(raises=True))
    sys.stdout = guard
    try:
        return _stdout_status(guard, _run(words), real)
    finally:
        sys.stdout, sys.stderr = saved, saved_stderr
        if real:
            # The process ends next. Its shutdown runs three full garbage collections over every
            # object the command made, 6% of a small verdict's instructions (docs/solver.md, "Start-up
            # (session 5)"); frozen, they skip them. Exit handlers still run, and what reference
            # counting frees is still freed; only objects kept alive by cycles are left to the OS.
            gc.freeze()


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
