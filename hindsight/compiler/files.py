"""Reading a user's file: a regular file, within a size cap, UTF-8 text, and inside the root if one is set.

In: a path, and the reading limits (`ReadLimits`: the size cap and the optional root).
Out: the file's text, or a `FileProblem` saying in one sentence what is wrong with it.

Every file Hindsight reads on a user's behalf (spec, map, scenario, slugsin, automaton) goes through
`read_text`, so `/dev/zero`, a FIFO, a directory or a 2 GB log named as a map gets a clear error instead
of filling memory or blocking. The cap is 16 MiB unless `HINDSIGHT_MAX_FILE_MB` says otherwise. A root
(`--root DIR` or `HINDSIGHT_ROOT`) confines the files a spec or scenario refers to: a path that leaves
it, through `..` or a symbolic link, is refused with `path-outside-root`. `FileProblem` is an `OSError`,
so callers that already report unreadable files report these the same way.
"""

from __future__ import annotations

import errno
import os
import stat
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, BinaryIO, Literal

from hindsight.compiler.text import normalized

if TYPE_CHECKING:
    from hindsight.compiler.diagnostics import Diagnostics
    from hindsight.compiler.errorcodes import ErrorCode
    from hindsight.compiler.source import Source

DEFAULT_MAX_MB = 16
MAX_FILE_ENV = "HINDSIGHT_MAX_FILE_MB"
ROOT_ENV = "HINDSIGHT_ROOT"
MAX_CAP_MB = 1024 * 1024  # a cap of a terabyte or more is a typo

Problem = Literal["file-not-regular", "file-too-large", "file-not-text", "path-outside-root"]


class FileProblem(OSError):
    """A file Hindsight will not read, with the diagnostic code that names why."""

    def __init__(self, code: Problem, path: str | Path, message: str) -> None:
        super().__init__(message)
        self.code: Problem = code
        self.path = str(path)
        self.message = message
        self.strerror = message  # what `cannot read 'x': <strerror>` messages print

    def __str__(self) -> str:
        return self.message


@dataclass(frozen=True, slots=True)
class ReadLimits:
    """How much one file may hold, and the folder referenced files must stay inside (None: anywhere)."""

    max_bytes: int = DEFAULT_MAX_MB * 1024 * 1024
    root: Path | None = None


_GIVEN_ROOT: ContextVar[str | Path | None] = ContextVar("given_root", default=None)


class LimitsError(ValueError):
    """A malformed HINDSIGHT_MAX_FILE_MB: a usage error, said in one sentence."""


@contextmanager
def root_given(root: str | Path | None) -> Iterator[None]:
    """Within the block, `root` (a command's `--root DIR`; None: none given) overrides HINDSIGHT_ROOT.

    The size cap is checked on entry, so a malformed HINDSIGHT_MAX_FILE_MB stops a command before it
    reads anything: `hindsight: error: ...` on stderr and SystemExit(2), as argparse does for a usage
    error, wherever the command would later have read a file.
    """
    try:
        limits_from_environment(root)
    except LimitsError as error:
        print(f"hindsight: error: {error}", file=sys.stderr)
        raise SystemExit(2) from None
    token = _GIVEN_ROOT.set(root)
    try:
        yield
    finally:
        _GIVEN_ROOT.reset(token)


def limits_from_environment(root: str | Path | None = None) -> ReadLimits:
    """The limits in force: `root` if given, else a `root_given` one, else HINDSIGHT_ROOT; the cap from
    HINDSIGHT_MAX_FILE_MB.

    A malformed HINDSIGHT_MAX_FILE_MB raises LimitsError (a ValueError) with a sentence for the user.
    """
    cap = os.environ.get(MAX_FILE_ENV, "").strip()
    max_bytes = ReadLimits().max_bytes
    if cap:
        try:
            megabytes = float(cap)
        except ValueError:
            raise LimitsError(f"{MAX_FILE_ENV} must be a number of megabytes, not {cap!r}") from None
        if not 0 < megabytes < MAX_CAP_MB:  # also refuses nan and inf
            raise LimitsError(
                f"{MAX_FILE_ENV} must be a number of megabytes above 0 and below {MAX_CAP_MB}, not {cap!r}"
            )
        max_bytes = int(megabytes * 1024 * 1024)
    if root is None:
        root = _GIVEN_ROOT.get()
    chosen = root if root is not None else (os.environ.get(ROOT_ENV) or None)
    return ReadLimits(max_bytes, resolved(chosen) if chosen is not None else None)


def resolved(path: str | Path) -> Path:
    """Return the absolute path with its links resolved, as far as they go.

    os.path.realpath, not Path.resolve: the latter raises RuntimeError on a loop of symbolic links
    (Python 3.11, 3.12). A loop is left as it is, so that opening the file says why it cannot be
    read (ELOOP: too many levels of symbolic links), as for any other unreadable file.
    """
    if "\0" in str(path):  # realpath raises ValueError; no such file exists, and reading it says so
        return Path(path).absolute()
    return Path(os.path.realpath(path))


def confine(path: str | Path, root: Path | None) -> Path:
    """Return `path` with its links resolved; refuse it when it lies outside `root` (when one is set)."""
    target = resolved(path)
    if root is not None and not target.is_relative_to(resolved(root)):
        raise FileProblem(
            "path-outside-root",
            path,
            f"'{path}' is outside the folder files may be read from ({root})",
        )
    return target


def read_bytes(path: str | Path, limits: ReadLimits = ReadLimits(), *, confined: bool = False) -> bytes:
    """Read a regular file of at most `limits.max_bytes` bytes (`confined`: it must lie inside the root)."""
    if "\0" in str(path):  # os.open raises ValueError on one; to the user it is a file that is not there
        raise FileNotFoundError(errno.ENOENT, "a file name cannot hold a NUL character", str(path))
    target = confine(path, limits.root) if confined else Path(path)
    # O_NONBLOCK: opening a FIFO must not wait for a writer; the check below refuses it anyway
    descriptor = os.open(target, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_NOCTTY", 0))
    try:
        mode = os.fstat(descriptor).st_mode
        if not stat.S_ISREG(mode):
            raise FileProblem("file-not-regular", path, f"'{path}' is {_kind(mode)}, not a regular file")
        os.set_blocking(descriptor, True)
    except BaseException:
        os.close(descriptor)
        raise
    with open(descriptor, "rb", buffering=0) as handle:
        data = _read_at_most(handle, limits.max_bytes + 1)
    if len(data) > limits.max_bytes:
        raise FileProblem(
            "file-too-large",
            path,
            f"'{path}' is larger than {_size(limits.max_bytes)} (set {MAX_FILE_ENV} to read larger files)",
        )
    return data


def read_text(path: str | Path, limits: ReadLimits = ReadLimits(), *, confined: bool = False) -> str:
    """Read a file as UTF-8 text (see `read_bytes`); a file that is not text gets `file-not-text`.

    The text comes back `normalized`: LF line ends (from CRLF or a lone CR), no byte-order mark.
    """
    data = read_bytes(path, limits, confined=confined)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as error:
        raise FileProblem(
            "file-not-text",
            path,
            f"'{path}' is not UTF-8 text (byte 0x{data[error.start]:02x} at offset {error.start})",
        ) from None
    nul = text.find("\0")
    if nul >= 0:
        raise FileProblem("file-not-text", path, f"'{path}' is not text (a NUL byte at offset {nul})")
    return normalized(text)


def read_referenced(path: Path) -> str:
    """Read a file a spec or project refers to (a map, a region file): the limits in force, and inside
    the root when one is set. This is the reader the pipeline, `compile --check` and LTLMoP use."""
    return read_text(path, limits_from_environment(), confined=True)


def _read_at_most(handle: BinaryIO, count: int) -> bytes:
    chunks: list[bytes] = []
    remaining = count
    while remaining > 0:
        chunk = handle.read(min(remaining, 1 << 20))
        if not chunk:
            break
        chunks.append(chunk)
        remaining -= len(chunk)
    return b"".join(chunks)


def _kind(mode: int) -> str:
    if stat.S_ISDIR(mode):
        return "a directory"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISFIFO(mode):
        return "a pipe"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def _size(count: int) -> str:
    megabytes = count / (1024 * 1024)
    return f"{megabytes:g} MB" if megabytes >= 1 else f"{count} bytes"


def write_text(path: Path, text: str) -> None:
    """Write a UTF-8 text file; a failure names it (a full disk's ENOSPC names no file by itself)."""
    try:
        path.write_text(text, encoding="utf-8")
    except OSError as error:
        if error.filename is None:
            error.filename = str(path)
        raise


def read_source(
    path: str | Path, diagnostics: Diagnostics, what: str, unreadable: ErrorCode
) -> Source | None:
    """Return a user file's text as a Source, or None after reporting why it cannot be read.

    `what` names the kind of file in the message ("scenario", "campaign"); `unreadable` is the code of
    a file that cannot be opened or is not UTF-8 (a refused path keeps its own code)."""
    from hindsight.compiler.source import Source

    try:
        return Source(str(path), read_text(path, limits_from_environment()))
    except FileProblem as problem:
        diagnostics.error(problem.code, f"cannot read {what}: {problem.message}", None, None)
        return None
    except (OSError, UnicodeDecodeError) as error:
        reason = error.strerror if isinstance(error, OSError) else "it is not UTF-8 text"
        diagnostics.error(unreadable, f"cannot read {what} '{Path(path)}': {reason or error}", None, None)
        return None
