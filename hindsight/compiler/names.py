"""The words of the structured-English language and the rules for names, shared by spec and map readers.

RESYNTHESIZE is the name of the special action of thesis Section 4.2.1: the parser makes it of the
words `re-synthesize`, and check_names, lower_to_gr1 and re-synthesis know it by this name.

A proposition (sensor, action, custom) and a region share one name space in sentences, so the spec
parser (`parse.py`) and the map reader (`maps.py`) refuse the same words: a map cannot name a region
`visit` any more than a header can name a sensor so. Kept free of lark so that the map reader does not
load the parser.
"""

from __future__ import annotations

import re

RESERVED = frozenset(
    [
        "if",
        "then",
        "unless",
        "always",
        "do",
        "sense",
        "visit",
        "go",
        "to",
        "infinitely",
        "often",
        "and",
        "or",
        "not",
        "implies",
        "iff",
        "stay",
        "there",
        "with",
        "in",
        "group",
        "is",
        "are",
        "any",
        "all",
        "each",
        "true",
        "false",
        "start",
        "starts",
        "end",
        "beginning",
        "of",
        "you",
        "robot",
        "it",
        "the",
        "environment",
        "env",
        "were",
        "was",
        "sensing",
        "sensed",
        "activating",
        "activated",
        "did",
        "set",
        "reset",
        "toggled",
        "on",
        "when",
        "next",
    ]
)
RESYNTHESIZE = "resynthesize"  # the special action of thesis Section 4.2.1, written re-synthesize
BIT_PATTERN = re.compile(r"bit[0-9]+\Z")  # the binary region encoding's variable names
NAME_PATTERN = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
