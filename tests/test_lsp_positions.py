"""Offsets (code points, as the compiler's spans count) and LSP positions in each agreed encoding."""

from __future__ import annotations

import pytest
from lsprotocol import types

from hindsight.lsp.positions import offset, position

TEXT = "map: x\r\n# café, 😀 and 𝔤\nVisit kitchen 😀x\n\nlast"
ENCODINGS = (
    types.PositionEncodingKind.Utf16,
    types.PositionEncodingKind.Utf8,
    types.PositionEncodingKind.Utf32,
)


@pytest.mark.parametrize("encoding", ENCODINGS)
def test_every_offset_goes_there_and_back(encoding: str) -> None:
    for at in range(len(TEXT) + 1):
        assert offset(TEXT, position(TEXT, at, encoding), encoding) == at


def test_a_character_after_an_astral_one_counts_two_utf16_units() -> None:
    at = TEXT.index("x\n\n")
    line_start = TEXT.rindex("\n", 0, at) + 1
    prefix = TEXT[line_start:at]  # "Visit kitchen 😀"
    assert position(TEXT, at, types.PositionEncodingKind.Utf16) == types.Position(2, len(prefix) + 1)
    assert position(TEXT, at, types.PositionEncodingKind.Utf8) == types.Position(2, len(prefix.encode()))
    assert position(TEXT, at, types.PositionEncodingKind.Utf32) == types.Position(2, len(prefix))


def test_positions_past_a_line_or_the_text_are_clamped() -> None:
    utf16 = types.PositionEncodingKind.Utf16
    assert offset(TEXT, types.Position(0, 99), utf16) == TEXT.index("\n")  # the '\r' counts on its line
    assert offset(TEXT, types.Position(3, 5), utf16) == TEXT.index("\n\nlast") + 1
    assert offset(TEXT, types.Position(99, 0), utf16) == len(TEXT)
