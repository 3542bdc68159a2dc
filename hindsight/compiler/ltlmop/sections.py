"""LTLMoP's section/header text format (`fileMethods.readFromFile`), shared by .regions, .spec, .config.

In: a Source. Out: the `Section`s in file order, each a header name (`Regions:`), the span of the header
and its data lines with their offsets. A header is `Name:` alone on its line, optionally followed by a
`# comment`; `==== TITLE ====` lines open a titled part (the .spec's SETTINGS and SPECIFICATION, a
config's robot); lines starting with `#` outside data are comments.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from hindsight.compiler.source import Source, Span

_HEADER = re.compile(r"([A-Za-z][A-Za-z0-9_ ]*?):[ \t]*(?:#.*)?\Z")
_TITLE = re.compile(r"=+[ \t]*(.*?)[ \t]*=+\Z")


@dataclass(frozen=True, slots=True)
class Line:
    """One data line: its text without the newline and the offset where it starts."""

    text: str
    start: int

    @property
    def span(self) -> Span:
        return Span(self.start, self.start + max(1, len(self.text)))


@dataclass(frozen=True, slots=True)
class Section:
    """A header and the non-blank data lines under it, in the titled part it belongs to."""

    name: str
    title: str
    span: Span
    lines: tuple[Line, ...]

    def raw(self, source: Source) -> tuple[str, int]:
        """Return the data text from the first data line to the last (newlines kept) and its offset."""
        if not self.lines:
            return "", self.span.end
        first, last = self.lines[0], self.lines[-1]
        return source.text[first.start : last.start + len(last.text)], first.start


def read_sections(source: Source, *, keep_comments: frozenset[str] = frozenset()) -> tuple[Section, ...]:
    """Split a file into sections; data lines starting with '#' are dropped unless the header keeps them."""
    sections: list[Section] = []
    name, title, span, lines = "", "", Span(0, 0), list[Line]()
    offset = 0
    for raw in source.text.splitlines(keepends=True):
        text = raw.rstrip("\r\n")
        start, offset = offset, offset + len(raw)
        stripped = text.strip()
        title_match = _TITLE.fullmatch(stripped)
        header = _HEADER.fullmatch(text) if text[:1] not in (" ", "\t") else None
        if title_match is not None and stripped.startswith("="):
            if name or lines:
                sections.append(Section(name, title, span, tuple(lines)))
            name, title, span, lines = "", title_match[1], Span(start, start + len(text)), []
        elif header is not None and header[1].strip() and " " not in header[1].strip():
            if name or lines:
                sections.append(Section(name, title, span, tuple(lines)))
            name, span, lines = header[1].strip(), Span(start, start + len(header[1].strip()) + 1), []
        elif stripped and (not stripped.startswith("#") or name in keep_comments):
            lines.append(Line(text, start))
    if name or lines:
        sections.append(Section(name, title, span, tuple(lines)))
    return tuple(sections)
