"""The spec header: the YAML lines above `---` in, `syntax.Header` (map, names, settings) out.

Every problem is a located diagnostic (header-syntax, header-schema, unknown-setting, duplicate-setting,
bad-setting, bad-name, reserved-name); a setting that cannot be read takes its default, so the sentences
below are still checked. Read with the shared `yaml_reader`, as map files and scenarios are.
"""

from __future__ import annotations

from typing import Any

import yaml

from hindsight.compiler import syntax as s
from hindsight.compiler.diagnostics import Diagnostics, did_you_mean
from hindsight.compiler.errorcodes import (
    BAD_NAME,
    BAD_SETTING,
    DUPLICATE_SETTING,
    HEADER_SCHEMA,
    HEADER_SYNTAX,
    RESERVED_NAME,
    UNKNOWN_SETTING,
)
from hindsight.compiler.names import BIT_PATTERN, NAME_PATTERN, RESERVED, RESYNTHESIZE
from hindsight.compiler.source import Source, Span
from hindsight.compiler.yaml_reader import YamlReader, node_span, read_boolean

HEADER_KEYS = (
    "map",
    "sensors",
    "actions",
    "customs",
    "dialect",
    "initial",
    "encoding",
    "exploration",
    "kinds",
    "fastslow",
)
CHOICES = {
    "dialect": ("memory", "classic"),
    "initial": ("robotics", "standard"),
    "encoding": ("binary", "one-hot"),
    "exploration": ("depth-first", "breadth-first"),
    "kinds": ("strict", "lenient"),
}


def _unclosed_bracket(error: yaml.YAMLError) -> int | None:
    """Return where a flow list or mapping opened when YAML's complaint is that it never closed."""
    context, where, found = (
        getattr(error, name, None) for name in ("context", "context_mark", "problem_mark")
    )
    if not isinstance(context, str) or where is None or found is None:
        return None
    if not context.startswith(("while parsing a flow sequence", "while parsing a flow mapping")):
        return None
    return int(where.index) if where.line < found.line else None


def read_header(source: Source, end: int, diagnostics: Diagnostics) -> s.Header:
    """Read the header, the text before `end` (the `---` line); report each problem; defaults stand in."""
    reader = YamlReader(source, diagnostics, HEADER_SCHEMA.code, end)
    if reader.too_deep("the header", "the header is 'key: value' lines, e.g. 'sensors: [person, fire]'"):
        return s.Header(None, (), (), ())
    try:
        node = reader.compose()
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        offset = mark.index if mark is not None else 0
        problem = getattr(error, "problem", None) or str(error)
        opened = _unclosed_bracket(error)
        if opened is not None:  # YAML notices a missing ']' or '}' only on a later line: point at the opening
            bracket = source.text[opened]
            closing = "]" if bracket == "[" else "}"
            reader.error(
                HEADER_SYNTAX,
                f"the header is not valid YAML: this '{bracket}' is never closed",
                Span(opened, opened + 1),
                f"close it with '{closing}' on the same line, e.g. 'sensors: [person, fire]'",
            )
            return s.Header(None, (), (), ())
        reader.error(HEADER_SYNTAX, f"the header is not valid YAML: {problem}", Span(offset, offset + 1))
        return s.Header(None, (), (), ())
    if node is None:
        return s.Header(None, (), (), ())
    if not isinstance(node, yaml.MappingNode):
        reader.schema("the header must be 'key: value' lines", node_span(node))
        return s.Header(None, (), (), ())
    values: dict[str, Any] = {}
    for key_node, value_node in node.value:
        key = key_node.value
        if key not in HEADER_KEYS:
            reader.error(
                UNKNOWN_SETTING,
                f"unknown header setting '{key}'",
                node_span(key_node),
                did_you_mean(str(key), HEADER_KEYS) or f"the settings are {', '.join(HEADER_KEYS)}",
            )
            continue
        if key in values:
            reader.error(DUPLICATE_SETTING, f"'{key}' is set twice", node_span(key_node))
            continue
        values[key] = _header_value(reader, key, value_node)
    map_path = values.get("map")
    return s.Header(
        map=map_path if isinstance(map_path, s.Declared) else None,
        sensors=values.get("sensors", ()),
        actions=values.get("actions", ()),
        customs=values.get("customs", ()),
        dialect=values.get("dialect", "memory"),
        initial=values.get("initial", "robotics"),
        encoding=values.get("encoding", "binary"),
        exploration=values.get("exploration", "depth-first"),
        kinds=values.get("kinds", "strict"),
        fastslow=values.get("fastslow", False),
    )


def _header_value(reader: YamlReader, key: str, node: yaml.Node) -> Any:
    """Return a setting's value: the map as declared, a choice, or a tuple of declared names."""
    span = node_span(node)
    if key == "map":
        if not isinstance(node, yaml.ScalarNode) or not node.value:
            reader.schema("'map' must be a file name", span)
            return None
        return s.Declared(node.value, span)
    if key == "fastslow":  # LTLMoP's compile option: synthesize for immediate actions
        flag = read_boolean(node)
        if flag is None:
            reader.error(BAD_SETTING, "'fastslow' must be true or false", span)
            return False
        return flag
    if key in CHOICES:
        choices = CHOICES[key]
        if not isinstance(node, yaml.ScalarNode) or node.value not in choices:
            value = node.value if isinstance(node, yaml.ScalarNode) else "?"
            reader.error(
                BAD_SETTING,
                f"'{key}' must be one of {', '.join(choices)}",
                span,
                did_you_mean(str(value), choices),
            )
            return choices[0]
        return node.value
    # sensors, actions, customs: a list of names (or one name, or empty)
    items: list[yaml.Node]
    if isinstance(node, yaml.SequenceNode):
        items = list(node.value)
    elif isinstance(node, yaml.ScalarNode) and node.value in ("", "null", "~"):
        items = []
    elif isinstance(node, yaml.ScalarNode):
        items = [node]
    else:
        reader.schema(f"'{key}' must be a list of names", span)
        return ()
    names: list[s.Declared] = []
    for item in items:
        item_span = node_span(item)
        if not isinstance(item, yaml.ScalarNode):
            reader.schema(f"'{key}' must be a list of names", item_span)
            continue
        name = str(item.value)
        if not NAME_PATTERN.match(name):
            reader.error(
                BAD_NAME,
                f"'{name}' is not a valid name",
                item_span,
                "names are letters, digits and '_', starting with a letter or '_'",
            )
        elif BIT_PATTERN.match(name):
            reader.error(
                RESERVED_NAME,
                f"'{name}' is the name of a region bit",
                item_span,
                "binary region encoding names its variables bit0, bit1, ...; choose another name",
            )
        elif name.lower() in RESERVED:
            reader.error(
                RESERVED_NAME,
                f"'{name}' is a word of the language and cannot name a proposition",
                item_span,
            )
        elif name.lower() == RESYNTHESIZE:
            reader.error(
                RESERVED_NAME,
                f"'{name}' is the name of the re-synthesize action, which the compiler declares itself",
                item_span,
                "write 're-synthesize' in a sentence without declaring it, or choose another name",
            )
        else:
            names.append(s.Declared(name, item_span))
    return tuple(names)
