"""Issue 12's input hardening: hostile or odd files get a short, located error and never a traceback."""

from __future__ import annotations

from compiler.diagnostics import Diagnostic, render
from compiler.source import Source, Span


def _rendered(text: str, start: int, end: int) -> str:
    source = Source("x.yaml", text)
    return render(Diagnostic("error", "map-syntax", "bad", source, Span(start, end)))


def test_a_span_over_many_lines_shows_only_its_first_line() -> None:
    text = "root:x:0:0:root:/root:/bin/bash\nsecret:x:1:1::/:/bin/sh\nmore:x\n"
    shown = _rendered(text, 0, len(text))
    assert "secret" not in shown and "more" not in shown
    assert "     1 | root:x:0:0:root:/root:/bin/bash\n" in shown


def test_a_long_line_is_cut_short_with_an_ellipsis() -> None:
    text = "k: " + "v" * 5000 + "\n"
    shown = _rendered(text, 0, len(text) - 1)
    source_line = shown.splitlines()[1]
    assert source_line.endswith("...") and len(source_line) < 140


def test_control_bytes_are_shown_escaped_with_carets_under_them() -> None:
    text = "PATH=/bin\0HOME=/root\0\n"
    start = text.index("HOME")
    shown = _rendered(text, start, start + 4)
    assert "\0" not in shown
    assert "     1 | PATH=/bin\\x00HOME=/root\\x00\n" in shown
    assert shown.splitlines()[2] == "       | " + " " * len("PATH=/bin\\x00") + "^^^^"
