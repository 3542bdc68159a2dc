"""What every subcommand shares: exit codes, failures, reading a spec, compiling it, atomic output.

In: paths and sources from a subcommand. Out: a `Source`, a `Compilation` (warnings rendered to
stderr), a staging directory whose files move into place only when the command succeeds, or a
`Failure` (a message and an exit code). This module sits below every `*_command` module and
hindsight/cli.py, and imports none of them.
"""

from __future__ import annotations

import argparse
import errno
import os
import re
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, TextIO

from hindsight.compiler.files import write_text as write_text  # the commands write through it

if TYPE_CHECKING:  # the pipeline (lark, shapely) is imported only by the commands that compile; the
    # diagnostics and the staging helpers (tempfile, shutil) only where they are used (start-up)
    from hindsight.compiler import files
    from hindsight.compiler.diagnostics import Diagnostic
    from hindsight.compiler.pipeline import Compilation
    from hindsight.compiler.source import Source

OK, SPEC_ERROR, USAGE, INTERNAL = 0, 1, 2, 3
PIPE_CLOSED = 128 + 13  # what a shell reports for a program ended by SIGPIPE
LARGE_SPEC_LINES = 2000  # from this size on, a terminal is told that the compiler is at work
REPORT = "please report it, with the spec and this message, to the Hindsight maintainers"


class Failure(Exception):
    """A run that ends with a message on stderr and an exit code, not a traceback."""

    def __init__(self, message: str, code: int = SPEC_ERROR) -> None:
        super().__init__(message)
        self.code = code


def read_text(path: Path, what: str) -> str:
    """Read a UTF-8 text file within the size cap, or fail with `cannot read WHAT 'PATH': why` (exit 1)."""
    from hindsight.compiler import files

    try:
        return files.read_text(path, limits_of_environment())
    except files.FileProblem as problem:
        raise Failure(f"hindsight: error: {what} {problem.message} [{problem.code}]") from None
    except OSError as error:
        raise Failure(f"hindsight: error: cannot read {what} '{path}': {error.strerror or error}") from None
    except UnicodeDecodeError as error:
        raise Failure(f"hindsight: error: {what} '{path}' is not UTF-8 text: {error.reason}") from None


def limits_of_environment() -> files.ReadLimits:
    """The reading limits in force (compiler/files.py), or fail on a malformed HINDSIGHT_MAX_FILE_MB."""
    from hindsight.compiler import files

    try:
        return files.limits_from_environment()
    except ValueError as error:
        raise Failure(f"hindsight: error: {error}", USAGE) from None


def add_root_option(parser: argparse.ArgumentParser) -> None:
    """`--root DIR`: the files a spec or scenario refers to must lie inside DIR (HINDSIGHT_ROOT too)."""
    parser.add_argument(
        "--root",
        metavar="DIR",
        help="read the files a spec or scenario refers to only from inside DIR (default: $HINDSIGHT_ROOT)",
    )


def output_folder(text: str) -> str:
    """argparse's type of `-o DIR`: a folder name, not empty (`-o ''` would write into the working folder)."""
    return _output_name(text, "folder")


def output_file(text: str) -> str:
    """argparse's type of an option naming a file to write (`--counter-strategy FILE`): the same rules."""
    return _output_name(text, "file")


def _output_name(text: str, kind: str) -> str:
    if not text.strip():
        raise argparse.ArgumentTypeError(f"expected a {kind} to write into, not an empty name")
    if "\0" in text:  # no file system takes one (os.mkdir and open raise ValueError)
        raise argparse.ArgumentTypeError(f"a {kind} name cannot hold a NUL character")
    return text


def default_output(path: str | Path, stem: str, suffix: str = "") -> Path:
    """The default output folder of a command given the file `path`: build/<stem><suffix>.

    A stem that names no folder of its own (a spec named '...spec' has the stem '..', a scenario
    named '.scenario.yaml' none) gives way to the file's whole name, so the output stays inside build/.
    """
    if stem in ("", ".", ".."):
        stem = Path(path).name
    if stem in ("", ".", ".."):
        stem = "output"
    return Path("build") / f"{stem}{suffix}"


def read_spec(path: str) -> Source:
    """Read a spec file, or fail with a one-line message."""
    from hindsight.compiler.source import Source

    return Source(path, read_text(Path(path), "spec"))


def compile_or_fail(
    source: Source,
    stop_after: str | None = None,
    more: Callable[[Compilation], Sequence[Diagnostic]] | None = None,
) -> Compilation:
    """Compile a source; render warnings to stderr (and those `more` finds in a Hindsight mission), or
    every diagnostic and fail on an error."""
    from hindsight.compiler.diagnostics import CompileError, render_all
    from hindsight.compiler.ltlmop.detect import is_ltlmop_spec
    from hindsight.compiler.pipeline import compile_source

    compile_ = compile_source
    if is_ltlmop_spec(source.text):  # translated by compiler/ltlmop, then the pipeline
        from hindsight.compiler.ltlmop.project import compile_project

        compile_ = compile_project
    started = time.perf_counter()
    large = sys.stderr.isatty() and source.text.count("\n") >= LARGE_SPEC_LINES
    if large:  # some seconds of silence otherwise (20,000 sentences take about 14 s)
        print(f"hindsight: compiling {source.path} ({source.text.count(chr(10)):,} lines)", file=sys.stderr)
    try:
        compilation = compile_(source, stop_after=stop_after)
    except CompileError as error:
        raise Failure(render_all(error.diagnostics).rstrip("\n")) from None
    if large:
        print(f"hindsight: compiled in {time.perf_counter() - started:.1f} s", file=sys.stderr)
    extra = more(compilation) if more is not None and compile_ is compile_source else ()
    report((*compilation.diagnostics, *extra), sys.stderr)
    return compilation


def report(diagnostics: Sequence[Diagnostic], stream: TextIO) -> None:
    """Write rendered diagnostics (warnings of a successful run) to a stream."""
    if diagnostics:
        from hindsight.compiler.diagnostics import render_all

        stream.write(render_all(diagnostics))


# ---------------------------------------------------------------- atomic output

# A staging directory is named `.NAME.PID-XXXX.tmp`: the process that made it, so that a later run
# can tell one left behind by a killed process (its PID is gone) from one still being written.
_STAGE = re.compile(r"\.(?P<pid>[0-9]+)-[^.]+\.tmp")


@contextmanager
def closing_status(status: object) -> Iterator[None]:
    """Run a solve showing `status` (a status line, or None), and close it when the solve ends, however."""
    try:
        yield
    finally:
        close = getattr(status, "close", None)
        if close is not None:
            close()


@contextmanager
def staging(output: Path) -> Iterator[Path]:
    """Yield a temporary directory next to `output`; its files move into place only if the block succeeds.

    A new output directory is the staging directory renamed (one atomic step). Into an existing one,
    each file moves with os.replace (atomic per file, on one file system) after every file was written;
    files of earlier runs that this run does not write stay, and nothing else in it is touched. Staging
    directories of the same output left by a process that no longer runs are removed first, saying so.
    """
    import shutil
    import tempfile

    parent = output.absolute().parent
    try:
        parent.mkdir(parents=True, exist_ok=True)
        remove_stale_stages(output, sys.stderr)
        stage = Path(tempfile.mkdtemp(prefix=f".{output.name}.{os.getpid()}-", suffix=".tmp", dir=parent))
    except OSError as error:
        raise _cannot_write(output, error) from None
    try:
        try:
            yield stage
        except OSError as error:  # a full disk, a quota, a read-only file system: name the file
            target = _written_file(error, stage, output)
            if target is None:
                raise
            raise _cannot_write(target, error, "; nothing was written") from None
        _move_into_place(stage, output)
    finally:
        shutil.rmtree(stage, ignore_errors=True)


# The errors of a write that stop a command, whichever file it was writing.
_WRITE_ERRORS = frozenset({errno.ENOSPC, errno.EFBIG, errno.EDQUOT, errno.EROFS, errno.EIO})


def _written_file(error: OSError, stage: Path, output: Path) -> Path | None:
    """The output file a failed write was for (its place in `output`), `output` itself when the error
    does not say which; None when the error is not about writing the output (reading a file)."""
    if error.filename is not None:
        written = Path(os.fsdecode(error.filename))
        if written.is_relative_to(stage):
            return output / written.relative_to(stage)
        return None
    return output if error.errno in _WRITE_ERRORS else None


def _move_into_place(stage: Path, output: Path) -> None:
    try:
        if not output.exists():
            umask = os.umask(0)
            os.umask(umask)
            stage.chmod(0o777 & ~umask)  # mkdtemp made it private
            os.replace(stage, output)
            return
        if not output.is_dir():
            raise Failure(f"hindsight: error: cannot write into '{output}': it is not a directory")
        for item in sorted(stage.iterdir()):
            if (output / item.name).is_dir():
                raise Failure(f"hindsight: error: cannot write '{output / item.name}': it is a directory")
        for item in sorted(stage.iterdir()):
            os.replace(item, output / item.name)
    except OSError as error:
        raise _cannot_write(output, error) from None


def _cannot_write(output: Path, error: OSError, after: str = "") -> Failure:
    return Failure(f"hindsight: error: cannot write '{output}': {error.strerror or error}{after}")


def remove_stale_stages(output: Path, stream: TextIO) -> list[Path]:
    """Remove the staging directories of `output` whose process has ended; say so on `stream`."""
    import shutil

    parent = output.absolute().parent
    prefix = f".{output.name}"
    removed = []
    for path in sorted(parent.glob(f"{glob_escape(prefix)}.*.tmp")):
        match = _STAGE.fullmatch(path.name[len(prefix) :])
        if match is None or not path.is_dir() or path.is_symlink() or _running(int(match["pid"])):
            continue
        shutil.rmtree(path, ignore_errors=True)
        if not path.exists():
            removed.append(path)
            print(
                f"hindsight: removed '{path}', left behind by an earlier run that was stopped"
                f" (process {match['pid']})",
                file=stream,
            )
    return removed


def glob_escape(text: str) -> str:
    """Escape glob's special characters in a file name."""
    return re.sub(r"([*?\[])", r"[\1]", text)


def _running(pid: int) -> bool:
    if pid <= 0 or pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process: alive
        return True
    except OSError as error:
        return error.errno != errno.ESRCH
    return True
