"""Diagnostics: what users see when a spec or map is wrong, with one rendering for all of them.

A diagnostic has a severity, a stable kebab-case code, a message, a location and a hint. Passes add
diagnostics to a `Diagnostics` log; the pipeline stops before the next pass when the log has an error.
Codes come from the registry in compiler/errorcodes.py (an `ErrorCode`, or its name): a code missing
there is a bug in Hindsight, raised as ValueError when the diagnostic is made.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Literal

from hindsight.compiler.errorcodes import ErrorCode, lookup
from hindsight.compiler.source import Source, Span
from hindsight.compiler.text import printable

Severity = Literal["error", "warning"]


@dataclass(frozen=True, slots=True)
class Diagnostic:
    severity: Severity
    code: str
    message: str
    source: Source | None
    span: Span | None
    hint: str | None = None
    quote: bool = True  # False: the line is not shown (a file that is not what it should be)

    def __post_init__(self) -> None:
        lookup(self.code)  # only registered codes reach a user

    def sort_key(self) -> tuple[str, int, int, str]:
        path = self.source.path if self.source else ""
        start = self.span.start if self.span else -1
        end = self.span.end if self.span else -1
        return (path, start, end, self.code)


class Diagnostics:
    """An append-only log of the diagnostics a run produced."""

    def __init__(self) -> None:
        self._items: list[Diagnostic] = []

    def error(
        self,
        code: ErrorCode | str,
        message: str,
        source: Source | None,
        span: Span | None,
        hint: str | None = None,
        *,
        quote: bool = True,
    ) -> None:
        """Record an error (`quote`: show the source line under it; False for a file that is not what
        it should be, such as a map that is /etc/shadow, which is then named but never printed)."""
        self._items.append(Diagnostic("error", lookup(code).code, message, source, span, hint, quote))

    def warning(
        self,
        code: ErrorCode | str,
        message: str,
        source: Source | None,
        span: Span | None,
        hint: str | None = None,
    ) -> None:
        """Record a warning."""
        self._items.append(Diagnostic("warning", lookup(code).code, message, source, span, hint))

    def extend(self, items: Iterable[Diagnostic]) -> None:
        """Record diagnostics made elsewhere."""
        self._items.extend(items)

    @property
    def has_errors(self) -> bool:
        return any(item.severity == "error" for item in self._items)

    @property
    def items(self) -> tuple[Diagnostic, ...]:
        """Return the diagnostics in source order (stable for equal positions)."""
        return tuple(sorted(self._items, key=Diagnostic.sort_key))


class CompileError(Exception):
    """Raised by the pipeline when a pass reported errors; carries every diagnostic of the run."""

    def __init__(self, diagnostics: tuple[Diagnostic, ...]) -> None:
        super().__init__(f"{sum(d.severity == 'error' for d in diagnostics)} error(s)")
        self.diagnostics = diagnostics


def did_you_mean(word: str, candidates: Iterable[str]) -> str | None:
    """Return a 'did you mean' hint for a misspelt name, or None when nothing is close."""
    import difflib  # only for a misspelt name: not on a mission's path

    matches = difflib.get_close_matches(word, sorted(set(candidates)), n=1, cutoff=0.6)
    return f"did you mean '{matches[0]}'?" if matches else None


def offset_of(source: Source, line: int, column: int) -> int:
    """Return the offset of a 1-based line and column (for readers that count lines, as slugsin's does)."""
    lines = source.text.split("\n")
    line = max(1, min(line, len(lines)))
    return sum(len(text) + 1 for text in lines[: line - 1]) + max(0, column - 1)


def render(diagnostic: Diagnostic) -> str:
    """Render a diagnostic as `path:line:col: severity: message [code]`, the line, carets, hint.

    The message, hint and path are `printable`: control characters escaped, quoted input cut short.
    """
    source, span = diagnostic.source, diagnostic.span
    head = f"{diagnostic.severity}: {printable(diagnostic.message)} [{diagnostic.code}]"
    lines: list[str] = []
    if source is None:
        lines.append(f"hindsight: {head}")
    elif span is None:
        lines.append(f"{printable(source.path)}: {head}")
    elif not diagnostic.quote:
        line, col = source.line_col(span.start)
        lines.append(f"{printable(source.path)}:{line}:{col}: {head}")
    else:
        line, col = source.line_col(span.start)
        lines.append(f"{printable(source.path)}:{line}:{col}: {head}")
        end_line, end_col = source.line_col(max(span.start, span.end - 1))
        # only the first line of a span is shown: a file that is not what it should be (a map that is
        # /etc/passwd) is never printed beyond its first offending line
        raw = source.line_text(line)
        last = end_col if end_line == line else len(raw)
        shown, first, width = _shown_line(raw, col, max(col, last))
        lines.append(f"  {line:>4} | {shown}")
        lines.append(f"       | {' ' * (first - 1)}{'^' * width}")
    if diagnostic.hint:
        lines.append(f"  hint: {printable(diagnostic.hint)}")
    return "\n".join(lines)


SHOWN_LINE_MAX = 120  # characters of a source line shown under a diagnostic; longer ones are cut


def _shown_line(text: str, first: int, last: int) -> tuple[str, int, int]:
    """The line as shown (control and invisible characters escaped, cut at SHOWN_LINE_MAX with an
    ellipsis) and the 1-based column and width of the carets under columns `first`..`last`."""
    pieces = [_shown_char(char) for char in text]
    start = sum(len(piece) for piece in pieces[: first - 1]) + 1
    beyond = max(0, last - max(len(text), first - 1))  # columns past the line's end (its newline)
    width = max(1, sum(len(piece) for piece in pieces[first - 1 : last]) + beyond)
    shown = "".join(pieces)
    if len(shown) > SHOWN_LINE_MAX:
        shown = shown[:SHOWN_LINE_MAX] + "..."
        start = min(start, SHOWN_LINE_MAX + 1)
        width = max(1, min(width, SHOWN_LINE_MAX + 4 - start))
    return shown, start, width


def _shown_char(char: str) -> str:
    if char == "\t":
        return " "
    if char.isprintable() or char == " ":
        return char
    point = ord(char)
    return f"\\x{point:02x}" if point < 0x100 else f"\\u{point:04x}" if point < 0x10000 else f"\\U{point:08x}"


def render_all(diagnostics: Iterable[Diagnostic]) -> str:
    """Render diagnostics one after another, followed by a count line when there are errors."""
    items = list(diagnostics)
    parts = [render(item) for item in items]
    errors = sum(item.severity == "error" for item in items)
    warnings = len(items) - errors
    if items:
        summary = []
        if errors:
            summary.append(f"{errors} error{'s' if errors != 1 else ''}")
        if warnings:
            summary.append(f"{warnings} warning{'s' if warnings != 1 else ''}")
        parts.append(", ".join(summary))
    return "\n".join(parts) + ("\n" if parts else "")
