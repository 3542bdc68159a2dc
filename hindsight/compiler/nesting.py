"""How deep a YAML or JSON text nests, measured without recursion, before a recursive reader sees it.

In: a text. Out: the offset of the first bracket (or block) that opens past `MAX_NESTING` levels, or
None. PyYAML's composer and Python's json module recurse once per level, so a text of 100,000 `[` ends
in RecursionError; every reader of a user's YAML (spec header, map, scenario) or JSON (an LTLMoP
`.regions` Regions section, a Studio request body) asks here first and reports `too-deep` at the
offset. Mission files need a handful of levels: a map 4, a scenario 5, a region's hole list 4.
"""

from __future__ import annotations

import re

import yaml

MAX_NESTING = 50  # collections inside one another

_OPENING: tuple[type[yaml.Token], ...] = (
    yaml.FlowSequenceStartToken,
    yaml.FlowMappingStartToken,
    yaml.BlockSequenceStartToken,
    yaml.BlockMappingStartToken,
)
_CLOSING: tuple[type[yaml.Token], ...] = (
    yaml.FlowSequenceEndToken,
    yaml.FlowMappingEndToken,
    yaml.BlockEndToken,
)
_BRACKET_OR_STRING = re.compile(r'"(?:[^"\\]|\\.)*"|[\[\]{}]')


def yaml_too_deep(text: str, limit: int = MAX_NESTING) -> int | None:
    """The offset where the YAML's collections nest past `limit`, or None (the text is scanned, not composed).

    A text that does not scan is left to the reader, which reports it as a syntax error; libyaml's
    own depth cap (1,000 levels) stopping the scan counts as too deep, at its position.
    """
    if text.count("[") + text.count("{") + text.count(":") + text.count("-") + text.count("?") <= limit:
        return None  # too few collections to nest that deep
    try:
        return _deepest_token(text, limit, getattr(yaml, "CSafeLoader", yaml.SafeLoader))
    except yaml.MarkedYAMLError as error:
        mark = error.problem_mark or error.context_mark
        if "nesting depth" not in str(error) or mark is None:
            return None
        # libyaml stops at its own cap (1,000 levels) before it hands out the tokens below it: the
        # pure-Python scanner finds the level past `limit` in the text up to there
        try:
            return _deepest_token(text[: mark.index], limit, yaml.SafeLoader)
        except yaml.YAMLError:
            return int(mark.index)
    except yaml.YAMLError:
        return None


def _deepest_token(text: str, limit: int, loader: type[yaml.SafeLoader]) -> int | None:
    depth = 0
    for token in yaml.scan(text, Loader=loader):
        if isinstance(token, _OPENING):
            depth += 1
            if depth > limit:
                return int(token.start_mark.index)
        elif isinstance(token, _CLOSING):
            depth -= 1
    return None


def json_too_deep(text: str, limit: int = MAX_NESTING) -> int | None:
    """The offset of the first `[` or `{` outside strings that opens past `limit` levels, or None."""
    if text.count("[") + text.count("{") <= limit:
        return None
    depth = 0
    for match in _BRACKET_OR_STRING.finditer(text):
        token = match.group()
        if token in "[{":
            depth += 1
            if depth > limit:
                return match.start()
        elif token in "]}":
            depth -= 1
    return None
