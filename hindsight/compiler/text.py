"""Text as Hindsight reads it and as it prints it back: line ends on the way in, escapes on the way out.

In: a decoded file's text, or a message about it. Out: `normalized` text (LF line ends, no byte-order
mark), the form every reader sees (compiler/files.py, compiler/source.py), and `printable` messages,
the form every message reaches a terminal in (compiler/diagnostics.py, hindsight/cli.py). A module of
its own, with nothing but `re`, so that reading a file costs no more imports than it did.
"""

from __future__ import annotations

import re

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
