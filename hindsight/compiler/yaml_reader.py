"""The YAML reader with diagnostics that the header, map and scenario readers share.

In: a YAML text as a `Source`, and the `Diagnostics` log. Out: the composed node tree (PyYAML nodes,
not Python values, so every diagnostic can point at the node it is about), values read from nodes
(numbers, points, booleans, text, mapping keys) and each problem recorded as a located diagnostic.
`YamlReader` holds the file and counts its errors; each reader words its own messages and codes.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import yaml
from yaml.constructor import SafeConstructor

from hindsight.compiler.diagnostics import Diagnostics, did_you_mean
from hindsight.compiler.errorcodes import TOO_DEEP, ErrorCode
from hindsight.compiler.nesting import MAX_NESTING, yaml_too_deep
from hindsight.compiler.source import Source, Span

Point = tuple[float, float]
Report = Callable[[str, Span, str | None], None]  # (message, span, hint): an error of the reader's code

_CONSTRUCTOR = SafeConstructor()
# libyaml when PyYAML was built with it (ten times faster on big maps); its marks count characters too.
_FAST_LOADER: type[yaml.SafeLoader] = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class YamlReader:
    """One YAML file being read: its diagnostics go to the log with the file filled in, errors counted."""

    def __init__(
        self, source: Source, diagnostics: Diagnostics, schema_code: str, end: int | None = None
    ) -> None:
        self.source = source
        self.diagnostics = diagnostics
        self.schema_code = schema_code  # the code of "this value has the wrong shape"
        self.end = end  # the YAML is the source's text up to here (a spec's header), else all of it
        self.errors = 0  # errors of this file (the log may hold others)

    def compose(self, *, fast: bool = False) -> yaml.Node | None:
        """Return the text's node tree (None for an empty text); raise yaml.YAMLError when it is not YAML.

        `fast` tries libyaml first; its errors are worded differently, so a failure is read again by
        the pure-Python reader, which words them the same on every machine.
        """
        if fast:
            try:
                return yaml.compose(self.source.text[: self.end], Loader=_FAST_LOADER)
            except yaml.YAMLError:
                pass
        return yaml.compose(self.source.text[: self.end], Loader=yaml.SafeLoader)

    def too_deep(self, what: str, hint: str) -> bool:
        """Report `too-deep` when the text nests past MAX_NESTING levels (YAML's composer recurses)."""
        deep = yaml_too_deep(self.source.text[: self.end])
        if deep is None:
            return False
        self.error(TOO_DEEP, f"{what} nests more than {MAX_NESTING} levels deep", Span(deep, deep + 1), hint)
        return True

    def error(
        self, code: ErrorCode | str, message: str, span: Span, hint: str | None = None, *, quote: bool = True
    ) -> None:
        self.errors += 1
        self.diagnostics.error(code, message, self.source, span, hint, quote=quote)

    def not_this_kind(self, code: ErrorCode | str, kind: str, why: str, hint: str) -> None:
        """Refuse the whole file once, at its start, without printing any of its lines: it is not a
        `kind` at all (a map that is /etc/shadow), and its lines are not the user's to be shown."""
        self.error(code, f"the file is not {kind}: {why}", Span(0, 1), hint, quote=False)

    def knows_no_key(self, node: yaml.MappingNode, allowed: tuple[str, ...]) -> bool:
        """Tell whether a mapping has none of the `allowed` keys, nor one close to them: not this kind."""
        written = [word for key, _ in node.value if (word := scalar(key)) is not None]
        return not any(word in allowed or did_you_mean(word, allowed) for word in written)

    def warning(
        self, code: ErrorCode | str, message: str, span: Span | None, hint: str | None = None
    ) -> None:
        self.diagnostics.warning(code, message, self.source, span, hint)

    def schema(self, message: str, span: Span, hint: str | None = None) -> None:
        """Report a value of the wrong shape."""
        self.error(self.schema_code, message, span, hint)

    def line(self, span: Span) -> int:
        return self.source.line_col(span.start)[0]

    def keys(self, node: yaml.MappingNode, allowed: tuple[str, ...], where: str) -> dict[str, yaml.Node]:
        """Return a mapping's values by key; report unknown and repeated keys as schema errors."""
        return read_keys(node, allowed, where, self.schema)

    def misspelt(self, node: yaml.MappingNode, key: str) -> bool:
        """Tell whether the mapping has an unknown key close to `key` (already reported with a hint)."""
        return has_misspelt_key(node, key)


def node_span(node: yaml.Node) -> Span:
    """Return the node's place in the text (at least one character, for the carets)."""
    return Span(node.start_mark.index, max(node.start_mark.index + 1, node.end_mark.index))


def is_empty(node: yaml.Node, collection: type[yaml.CollectionNode] = yaml.CollectionNode) -> bool:
    """Return whether a node is null (no value at all) or a `collection` node without items."""
    if isinstance(node, yaml.ScalarNode):
        return bool(node.tag == "tag:yaml.org,2002:null")
    return isinstance(node, collection) and not node.value


def scalar(node: yaml.Node) -> str | None:
    """Return a scalar node's text, or None for a list or mapping."""
    return str(node.value) if isinstance(node, yaml.ScalarNode) else None


def read_number(node: yaml.Node) -> float | None:
    """Return the value of a finite number scalar, including plain 1e3 (which YAML 1.1 reads as text).

    None for anything else: text, a list, nan, inf, and an integer too large for a float (400 digits).
    """
    if not isinstance(node, yaml.ScalarNode):
        return None
    value: float
    try:
        match node.tag:
            case "tag:yaml.org,2002:int":
                value = float(_CONSTRUCTOR.construct_yaml_int(node))
            case "tag:yaml.org,2002:float":
                value = float(_CONSTRUCTOR.construct_yaml_float(node))
            case "tag:yaml.org,2002:str" if not node.style:  # plain, not quoted
                value = float(node.value)
            case _:
                return None
    except (ValueError, OverflowError):  # not a number; or an integer of more digits than a float holds
        return None  # (OverflowError) or than int() reads (ValueError, sys.get_int_max_str_digits)
    return value if math.isfinite(value) else None


def read_point(node: yaml.Node) -> Point | None:
    """Return an [x, y] pair of finite numbers, or None."""
    if not isinstance(node, yaml.SequenceNode) or len(node.value) != 2:
        return None
    x, y = (read_number(item) for item in node.value)
    return (x, y) if x is not None and y is not None else None


def read_boolean(node: yaml.Node) -> bool | None:
    """Return a YAML boolean's value (true, false, yes, no, ...), or None for anything else."""
    if isinstance(node, yaml.ScalarNode) and node.tag == "tag:yaml.org,2002:bool":
        return bool(_CONSTRUCTOR.construct_yaml_bool(node))
    return None


def error_offset(error: yaml.YAMLError) -> int:
    """Return where the YAML reader gave up: the problem's position, else the context's, else 0."""
    if isinstance(error, yaml.MarkedYAMLError):
        mark = error.problem_mark or error.context_mark
        return mark.index if mark is not None else 0
    position = getattr(error, "position", 0)  # yaml.reader.ReaderError: a character it cannot read
    return position if isinstance(position, int) else 0


def read_keys(
    node: yaml.MappingNode, allowed: tuple[str, ...], where: str, report: Report
) -> dict[str, yaml.Node]:
    """Return a mapping's values by key; report unknown keys (with a close one) and repeated keys."""
    values: dict[str, yaml.Node] = {}
    for key_node, value_node in node.value:
        key = scalar(key_node)
        if key not in allowed:
            shown = key if key is not None else "a non-text key"
            hint = did_you_mean(key, allowed) if key is not None else None
            report(
                f"unknown key '{shown}' in {where}",
                node_span(key_node),
                hint or f"the keys of {where} are {', '.join(repr(k) for k in allowed)}",
            )
        elif key in values:
            report(f"key '{key}' appears twice in {where}", node_span(key_node), None)
        else:
            values[key] = value_node
    return values


def has_misspelt_key(node: yaml.MappingNode, key: str) -> bool:
    """Tell whether the mapping has an unknown key close to `key` (which read_keys reported with a hint)."""
    written = (word for k, _ in node.value if (word := scalar(k)) is not None)
    return any(word != key and did_you_mean(word, (key,)) for word in written)
