"""Source texts and spans: offsets into a file, turned into line and column only when printed.

Every text is read with `\n` line ends: `normalized` turns Windows (CRLF) and old Mac (lone CR) line
ends into `\n` and drops a leading UTF-8 byte-order mark, once, where a file is decoded
(compiler/files.py) and where a `Source` is made from text that came another way (Studio's editor).
Offsets, lines and columns are those of the normalized text: the same line and column an editor shows,
since a CR only ever ends a line.
"""

from __future__ import annotations

import bisect
import re
from dataclasses import dataclass, field

BOM = "\ufeff"
QUOTED_MAX = 100  # characters of a quoted piece of input shown in a message; longer ones are cut
MESSAGE_MAX = 2000  # characters of a whole message shown
_LONG_QUOTE = re.compile(rf"(?<!\w)'([^'\n]{{{QUOTED_MAX + 1},}})'(?!\w)")  # not an apostrophe


def normalized(text: str) -> str:
    """Return `text` with CRLF and lone CR line ends as LF, and without a leading byte-order mark."""
    if text.startswith(BOM):
        text = text[1:]
    if "\r" in text:
        text = text.replace("\r\n", "\n").replace("\r", "\n")
    return text


def printable(text: str) -> str:
    """Return a message as it may reach a terminal: control and invisible characters escaped (`\\x1b`,
    `\\u202e`; line ends and tabs kept), each quoted piece of input longer than QUOTED_MAX characters
    cut with an ellipsis, and the whole at most MESSAGE_MAX characters.

    Messages quote what the user wrote (a name, a key, a path), which may hold escape codes that
    would drive the terminal, or a megabyte of one name.
    """
    if len(text) > QUOTED_MAX and "'" in text:
        text = _LONG_QUOTE.sub(lambda found: f"'{found[1][:QUOTED_MAX]}...'", text)
    if not text.replace("\n", "").replace("\t", "").isprintable():
        text = "".join(char if char in "\n\t" or char.isprintable() else _escaped(char) for char in text)
    if len(text) > MESSAGE_MAX:
        text = text[:MESSAGE_MAX] + "..."
    return text


def _escaped(char: str) -> str:
    point = ord(char)
    return f"\\x{point:02x}" if point < 0x100 else f"\\u{point:04x}" if point < 0x10000 else f"\\U{point:08x}"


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
