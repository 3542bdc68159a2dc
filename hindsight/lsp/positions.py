"""Offsets and LSP positions: code-point offsets into a text in, (line, character) in the client's units out.

The compiler's spans count code points; LSP positions count a line's characters in the encoding the
client and server agreed on at initialize (UTF-16 unless it said otherwise). Lines end at '\\n' (a
'\\r' before it is part of the line's last character count, as LSP clients count it).
"""

from __future__ import annotations

from lsprotocol import types

from hindsight.compiler.source import Span


def _units(text: str, encoding: str) -> int:
    if encoding == types.PositionEncodingKind.Utf8:
        return len(text.encode("utf-8", "surrogatepass"))
    if encoding == types.PositionEncodingKind.Utf32:
        return len(text)
    return len(text) + sum(1 for char in text if ord(char) > 0xFFFF)


def position(text: str, offset: int, encoding: str) -> types.Position:
    """Return the LSP position of an offset."""
    offset = max(0, min(offset, len(text)))
    line_start = text.rfind("\n", 0, offset) + 1
    return types.Position(text.count("\n", 0, offset), _units(text[line_start:offset], encoding))


def span_range(text: str, span: Span, encoding: str) -> types.Range:
    """Return the LSP range of a span."""
    return types.Range(position(text, span.start, encoding), position(text, span.end, encoding))


def offset(text: str, where: types.Position, encoding: str) -> int:
    """Return the offset of an LSP position (clamped to its line, and to the text)."""
    start = 0
    for _ in range(where.line):
        newline = text.find("\n", start)
        if newline < 0:
            return len(text)
        start = newline + 1
    end = text.find("\n", start)
    end = len(text) if end < 0 else end
    counted = 0
    for index in range(start, end):
        if counted >= where.character:
            return index
        counted += _units(text[index], encoding)
    return end
