"""Source texts and spans: offsets into a file, turned into line and column only when printed.

Every text is read with `\n` line ends: `normalized` turns Windows (CRLF) and old Mac (lone CR) line
ends into `\n` and drops a leading UTF-8 byte-order mark, once, where a file is decoded
(compiler/files.py) and where a `Source` is made from text that came another way (Studio's editor).
Offsets, lines and columns are those of the normalized text: the same line and column an editor shows,
since a CR only ever ends a line.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass, field

from hindsight.compiler.text import (  # noqa: F401 (where readers have them from)
    BOM,
    MESSAGE_MAX,
    QUOTED_MAX,
    normalized,
    printable,
)


@dataclass(frozen=True, slots=True)
class Span:
    """A half-open range [start, end) of character offsets into one source text."""

    start: int
    end: int

    def cover(self, other: Span) -> Span:
        """Return the smallest span containing both spans."""
        return Span(min(self.start, other.start), max(self.end, other.end))


@dataclass(frozen=True, slots=True)
class Source:
    """A named text (a spec or map file) with a line index for printing positions.

    The text is kept `normalized` (LF line ends, no byte-order mark), whoever made the Source.
    """

    path: str
    text: str
    _line_starts: tuple[int, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.text.startswith(BOM) or "\r" in self.text:
            object.__setattr__(self, "text", normalized(self.text))
        starts = [0]
        starts.extend(i + 1 for i, char in enumerate(self.text) if char == "\n")
        object.__setattr__(self, "_line_starts", tuple(starts))

    def line_col(self, offset: int) -> tuple[int, int]:
        """Return the 1-based line and column of an offset."""
        offset = max(0, min(offset, len(self.text)))
        line = bisect.bisect_right(self._line_starts, offset) - 1
        return line + 1, offset - self._line_starts[line] + 1

    def line_text(self, line: int) -> str:
        """Return the text of a 1-based line, without its newline."""
        start = self._line_starts[line - 1]
        end = self.text.find("\n", start)
        return self.text[start : len(self.text) if end < 0 else end]

    @property
    def line_count(self) -> int:
        return len(self._line_starts)
