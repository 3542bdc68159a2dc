"""Parse a spec file: the YAML header, the `---` line, then one sentence per line, into `syntax.Spec`.

Only this module imports lark. Each sentence is parsed on its own, so a syntax error in one sentence
is reported and parsing goes on with the next: three typos give three errors in one run.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import cache
from importlib import resources
from typing import Any

import lark
import yaml
from lark import Token, Transformer, v_args

from compiler import syntax as s
from compiler.diagnostics import Diagnostics, did_you_mean
from compiler.names import BIT_PATTERN, NAME_PATTERN, RESERVED, RESYNTHESIZE
from compiler.source import Source, Span

HEADER_KEYS = ("map", "sensors", "actions", "customs", "dialect", "initial", "encoding", "exploration")
CHOICES = {
    "dialect": ("memory", "classic"),
    "initial": ("robotics", "standard"),
    "encoding": ("binary", "one-hot"),
    "exploration": ("depth-first", "breadth-first"),
}
SENTENCE_WORDS = (
    "Always",
    "Do",
    "Sense",
    "Visit",
    "Go to",
    "Infinitely often",
    "If",
    "Robot starts",
    "Environment starts",
    "Group",
    "Stay there",
    "Once",
    "After",
    "While",
    "Eventually",
    "Repeatedly",
    "Only",
)


@cache
def _parser() -> lark.Lark:
    grammar = resources.files("compiler").joinpath("grammar.lark").read_text(encoding="utf-8")
    return lark.Lark(
        grammar, parser="lalr", lexer="basic", propagate_positions=True, maybe_placeholders=False
    )


def parse(source: Source, diagnostics: Diagnostics) -> s.Spec:
    """Parse a spec's text; sentences with syntax errors are reported and left out."""
    separator = re.search(r"^---[ \t]*$", source.text, re.MULTILINE)
    if separator is None:
        diagnostics.error(
            "missing-separator",
            "a spec needs a YAML header, a line '---', then its sentences",
            source,
            Span(0, min(len(source.text), 1)),
            "put 'map: <file>', 'sensors: [...]' and 'actions: [...]' above a line '---'",
        )
        return s.Spec(source, s.Header(None, (), (), ()), ())
    header = _parse_header(source, separator.start(), diagnostics)
    sentences = tuple(_parse_sentences(source, separator.end(), diagnostics))
    return s.Spec(source, header, sentences)


# ---------------------------------------------------------------- header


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


def _parse_header(source: Source, end: int, diagnostics: Diagnostics) -> s.Header:
    text = source.text[:end]
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        offset = mark.index if mark is not None else 0
        problem = getattr(error, "problem", None) or str(error)
        opened = _unclosed_bracket(error)
        if opened is not None:  # YAML notices a missing ']' or '}' only on a later line: point at the opening
            bracket = source.text[opened]
            closing = "]" if bracket == "[" else "}"
            diagnostics.error(
                "header-syntax",
                f"the header is not valid YAML: this '{bracket}' is never closed",
                source,
                Span(opened, opened + 1),
                f"close it with '{closing}' on the same line, e.g. 'sensors: [person, fire]'",
            )
            return s.Header(None, (), (), ())
        diagnostics.error(
            "header-syntax", f"the header is not valid YAML: {problem}", source, Span(offset, offset + 1)
        )
        return s.Header(None, (), (), ())
    if node is None:
        return s.Header(None, (), (), ())
    if not isinstance(node, yaml.MappingNode):
        diagnostics.error("header-schema", "the header must be 'key: value' lines", source, _node_span(node))
        return s.Header(None, (), (), ())
    values: dict[str, Any] = {}
    for key_node, value_node in node.value:
        key = key_node.value
        if key not in HEADER_KEYS:
            diagnostics.error(
                "unknown-setting",
                f"unknown header setting '{key}'",
                source,
                _node_span(key_node),
                did_you_mean(str(key), HEADER_KEYS) or f"the settings are {', '.join(HEADER_KEYS)}",
            )
            continue
        if key in values:
            diagnostics.error("duplicate-setting", f"'{key}' is set twice", source, _node_span(key_node))
            continue
        values[key] = _header_value(source, key, value_node, diagnostics)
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
    )


def _header_value(source: Source, key: str, node: yaml.Node, diagnostics: Diagnostics) -> Any:
    span = _node_span(node)
    if key == "map":
        if not isinstance(node, yaml.ScalarNode) or not node.value:
            diagnostics.error("header-schema", "'map' must be a file name", source, span)
            return None
        return s.Declared(node.value, span)
    if key in CHOICES:
        choices = CHOICES[key]
        if not isinstance(node, yaml.ScalarNode) or node.value not in choices:
            value = node.value if isinstance(node, yaml.ScalarNode) else "?"
            diagnostics.error(
                "bad-setting",
                f"'{key}' must be one of {', '.join(choices)}",
                source,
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
        diagnostics.error("header-schema", f"'{key}' must be a list of names", source, span)
        return ()
    names: list[s.Declared] = []
    for item in items:
        item_span = _node_span(item)
        if not isinstance(item, yaml.ScalarNode):
            diagnostics.error("header-schema", f"'{key}' must be a list of names", source, item_span)
            continue
        name = str(item.value)
        if not NAME_PATTERN.match(name):
            diagnostics.error(
                "bad-name",
                f"'{name}' is not a valid name",
                source,
                item_span,
                "names are letters, digits and '_', starting with a letter or '_'",
            )
        elif BIT_PATTERN.match(name):
            diagnostics.error(
                "reserved-name",
                f"'{name}' is the name of a region bit",
                source,
                item_span,
                "binary region encoding names its variables bit0, bit1, ...; choose another name",
            )
        elif name.lower() in RESERVED:
            diagnostics.error(
                "reserved-name",
                f"'{name}' is a word of the language and cannot name a proposition",
                source,
                item_span,
            )
        else:
            names.append(s.Declared(name, item_span))
    return tuple(names)


def _node_span(node: yaml.Node) -> Span:
    return Span(node.start_mark.index, max(node.end_mark.index, node.start_mark.index + 1))


# ---------------------------------------------------------------- sentences


@dataclass(frozen=True, slots=True)
class _Chunk:
    start: int
    end: int


def split_sentences(text: str, start: int) -> list[_Chunk]:
    """Split the body into sentences: one a line, indented lines continuing, comments dropped."""
    chunks: list[_Chunk] = []
    offset = start
    for raw in text[start:].splitlines(keepends=True):
        line_start, offset = offset, offset + len(raw)
        line = raw.rstrip("\r\n")
        hash_at = line.find("#")
        code = line if hash_at < 0 else line[:hash_at]
        if not code.strip():
            continue
        left = line_start + len(code) - len(code.lstrip())
        right = line_start + len(code.rstrip())
        if code[0] in " \t" and chunks:
            chunks[-1] = _Chunk(chunks[-1].start, right)
        else:
            chunks.append(_Chunk(left, right))
    return chunks


def _parse_sentences(source: Source, body_start: int, diagnostics: Diagnostics) -> list[s.Sentence]:
    blanked = _blank_comments(source.text)
    sentences: list[s.Sentence] = []
    for chunk in split_sentences(source.text, body_start):
        end = chunk.end
        if blanked[end - 1] == ".":
            end -= 1
        text = blanked[chunk.start : end]
        words = " ".join(text.split())
        try:
            tree = _parser().parse(text)
            body = _Build(chunk.start).transform(tree)
        except lark.exceptions.UnexpectedInput as error:
            _report_syntax_error(source, chunk.start, text, error, diagnostics)
            continue
        sentences.append(s.Sentence(len(sentences), words, body, Span(chunk.start, end)))
    return sentences


def _blank_comments(text: str) -> str:
    """Replace each comment by spaces so offsets stay valid."""
    return re.sub(r"#[^\n]*", lambda m: " " * len(m.group()), text)


_TERMINAL_WORDS = {
    "THEN": "'then'",
    "NAME": "a name",
    "LPAR": "'('",
    "RPAR": "')'",
    "WITH": "'with'",
    "IN": "'in'",
    "AND": "'and'",
    "OR": "'or'",
    "AND_STAY": "'and stay there'",
    "AND_RESET_ON": "'and reset on'",
    "UNLESS": "'unless'",
    "IFF_SENTENCE": "'if and only if'",
    "IS_ARE": "'is'",
    "$END": "the end of the sentence",
}


def _report_syntax_error(
    source: Source, base: int, text: str, error: lark.exceptions.UnexpectedInput, diagnostics: Diagnostics
) -> None:
    position = getattr(error, "pos_in_stream", None)
    token = getattr(error, "token", None)
    if isinstance(token, Token) and token.type == "$END":
        position = len(text.rstrip())
    elif isinstance(token, Token) and token.start_pos is not None:
        position = token.start_pos
    if position is None:
        position = 0
    word = re.match(r"[A-Za-z_][A-Za-z0-9_]*|\S", text[position:])
    length = len(word.group()) if word else 1
    span = Span(base + position, base + position + length)
    if position >= len(text.rstrip()):
        message = "the sentence ends too early"
        span = Span(base + max(0, position - 1), base + position)
    else:
        message = f"unexpected '{text[position : position + length]}'"
    misspelt = _misspelt_start(text)
    if misspelt is not None:
        word, hint = misspelt
        start = len(text) - len(text.lstrip())
        span = Span(base + start, base + start + len(word))
        diagnostics.error("syntax-error", f"a sentence cannot start with '{word}'", source, span, hint)
        return
    expected = sorted(getattr(error, "expected", None) or getattr(error, "allowed", None) or ())
    words = [_TERMINAL_WORDS[name] for name in expected if name in _TERMINAL_WORDS]
    if words and len(words) <= 4:
        message += f"; expected {' or '.join(words)}"
    diagnostics.error("syntax-error", message, source, span, _hint(text, position))


START_WORDS = frozenset(
    {w.split()[0].lower() for w in SENTENCE_WORDS}
    | {"environment", "env", "robot", "you", "the", "after", "once", "only", "while", "eventually"}
    | {"repeatedly", "start", "starts"}
)


def _misspelt_start(text: str) -> tuple[str, str] | None:
    """Return the first word and a hint when the sentence does not start with a keyword."""
    words = text.split()
    if not words or words[0].lower() in START_WORDS or re.search(r"\bis\s+(set|toggled)\b", text.lower()):
        return None
    close = did_you_mean(words[0].capitalize(), [w.split()[0] for w in SENTENCE_WORDS])
    return words[0], close or f"a sentence starts with one of: {', '.join(SENTENCE_WORDS)}"


def _hint(text: str, position: int) -> str | None:
    lowered = " ".join(text.lower().split())
    if lowered.startswith("if ") and " then " not in f" {lowered} ":
        return "a conditional reads 'If <condition> then <requirement>'"
    if re.match(r"after (each|the first) time\b", lowered):
        return "write 'After each time <condition>, <requirement>' (or 'After the first time ...')"
    if re.search(r"^(once|only once|only after)\b", lowered) and "from now on" not in lowered:
        return "this memory sentence reads 'Once <condition> then <safety> from now on' (or '... until ...')"
    if lowered.startswith("after ") and not re.search(
        r"\brepeatedly\b|\buntil\b|^after (each|the first) time", lowered
    ):
        return "write 'After <condition> then <goal> repeatedly' or '... until <condition>'"
    if position == 0:
        first = text.split()[0] if text.split() else ""
        close = did_you_mean(first, [w.split()[0] for w in SENTENCE_WORDS])
        return close or f"a sentence starts with one of: {', '.join(SENTENCE_WORDS)}"
    return None


# ---------------------------------------------------------------- tree -> syntax


def _phrase_parts(text: str) -> tuple[s.PhraseKind, s.Tense, bool]:
    words = text.lower().split()
    negated = "not" in words
    last = words[-1]
    if last == "in":
        kind: s.PhraseKind = "region"
    elif last.startswith("sens"):
        kind = "sensor"
    else:
        kind = "action"
    past = any(w in ("were", "was", "did", "sensed", "activated") for w in words)
    return kind, ("past" if past else "present"), negated


class _Build(Transformer[Token, Any]):
    """Turn lark's tree into syntax nodes, with spans shifted to file offsets."""

    def __init__(self, base: int) -> None:
        super().__init__()
        self.base = base

    def _span(self, meta: Any) -> Span:
        return Span(self.base + meta.start_pos, self.base + meta.end_pos)

    def _tok(self, token: Token) -> Span:
        assert token.start_pos is not None and token.end_pos is not None
        return Span(self.base + token.start_pos, self.base + token.end_pos)

    def _name(self, token: Token) -> s.Name:
        return s.Name(str(token), self._tok(token))

    def start(self, children: list[Any]) -> Any:
        return children[0]

    # sentences
    @v_args(meta=True)
    def plain(self, meta: Any, children: list[Any]) -> s.Requirement:
        return s.Requirement(children[0], self._span(meta))

    @v_args(meta=True)
    def if_then(self, meta: Any, children: list[Any]) -> s.IfThen:
        parts = [c for c in children if not isinstance(c, Token)]
        return s.IfThen(parts[0], parts[1], self._span(meta))

    @v_args(meta=True)
    def unless(self, meta: Any, children: list[Any]) -> s.Unless:
        return s.Unless(children[0], children[2], self._span(meta))

    @v_args(meta=True)
    def if_and_only_if(self, meta: Any, children: list[Any]) -> s.IfAndOnlyIf:
        return s.IfAndOnlyIf(children[0], children[2], self._span(meta))

    @v_args(meta=True)
    def set_reset(self, meta: Any, children: list[Any]) -> s.SetReset:
        return s.SetReset(self._name(children[0]), children[2], children[4], self._span(meta))

    @v_args(meta=True)
    def toggle(self, meta: Any, children: list[Any]) -> s.Toggle:
        return s.Toggle(self._name(children[0]), children[2], self._span(meta))

    @v_args(meta=True)
    def group_def(self, meta: Any, children: list[Any]) -> s.GroupDef:
        return s.GroupDef(self._name(children[1]), children[3], self._span(meta))

    def members(self, children: list[Token]) -> tuple[s.Name, ...]:
        names = tuple(self._name(c) for c in children if c.type == "NAME")
        # `Group G is empty` (LTLMoP): a group that re-synthesis will fill
        return () if [n.name.lower() for n in names] == ["empty"] else names

    @v_args(meta=True)
    def env_init(self, meta: Any, children: list[Any]) -> s.EnvInit:
        return s.EnvInit(children[2], self._span(meta))

    @v_args(meta=True)
    def robot_init_in(self, meta: Any, children: list[Any]) -> s.RobotInit:
        actions = children[4] if len(children) > 3 else None
        return s.RobotInit(children[2], actions, self._span(meta))

    @v_args(meta=True)
    def robot_init_with(self, meta: Any, children: list[Any]) -> s.RobotInit:
        return s.RobotInit(None, children[2], self._span(meta))

    # requirements
    @v_args(meta=True)
    def always(self, meta: Any, children: list[Any]) -> s.Safety:
        return s.Safety(children[-1], "auto", self._span(meta))

    always_do = always
    do = always

    sense = always

    @v_args(meta=True)
    def do_all(self, meta: Any, children: list[Any]) -> s.Safety:
        exprs = [c for c in children if not isinstance(c, Token)]
        result = exprs[0]
        for expr in exprs[1:]:
            result = s.And(result, expr, self._span(meta))
        return s.Safety(result, "auto", self._span(meta))

    @v_args(meta=True)
    def do_not_sense(self, meta: Any, children: list[Any]) -> s.Safety:
        return s.Safety(s.Not(children[-1], children[-1].span), "auto", self._span(meta))

    @v_args(meta=True)
    def visit(self, meta: Any, children: list[Any]) -> s.Liveness:
        keyword: s.Keyword = "infinitely" if children[0].type == "INFINITELY_OFTEN" else "visit"
        return s.Liveness(children[-1], "auto", keyword, self._span(meta))

    @v_args(meta=True)
    def repeatedly(self, meta: Any, children: list[Any]) -> s.Liveness:
        return s.Liveness(children[-1], "auto", "repeatedly", self._span(meta))

    @v_args(meta=True)
    def infinitely_often(self, meta: Any, children: list[Any]) -> s.Liveness:
        return s.Liveness(children[-1], "auto", "infinitely", self._span(meta))

    @v_args(meta=True)
    def infinitely_often_sense(self, meta: Any, children: list[Any]) -> s.Liveness:
        return s.Liveness(children[-1], "auto", "infinitely", self._span(meta))

    # implicit memory (Table 5.1): conditions and requirements in source order
    def _memory(self, form: s.MemoryForm, meta: Any, children: list[Any]) -> s.Memory:
        parts = [c for c in children if not isinstance(c, Token)]
        is_req = [isinstance(c, s.Safety | s.Liveness | s.StayThere | s.GoToAndStay) for c in parts]
        req = parts[is_req.index(True)]
        before = parts[: is_req.index(True)]
        after = parts[is_req.index(True) + 1 :]
        cond = before[0] if before else None
        until = after[0] if after else None
        return s.Memory(form, cond, req, until, self._span(meta))

    @v_args(meta=True)
    def memory(self, meta: Any, children: list[Any]) -> Any:
        return children[0]

    def _form(form: s.MemoryForm) -> Any:  # type: ignore[misc]
        def build(self: _Build, meta: Any, children: list[Any]) -> s.Memory:
            return self._memory(form, meta, children)

        return v_args(meta=True)(build)

    once_from_now_on = _form("once_from_now_on")
    after_repeatedly = _form("after_repeatedly")
    at_least_once = _form("at_least_once")
    while_ = _form("while")
    until = _form("until")
    only_once_from_now_on = _form("only_once_from_now_on")
    only_after_repeatedly = _form("only_after_repeatedly")
    eventually_only_once = _form("eventually_only_once")
    if_eventually_only_once = _form("if_eventually_only_once")
    if_only_once = _form("if_only_once")
    after_each_time = _form("after_each_time")
    after_first_time = _form("after_first_time")

    @v_args(meta=True)
    def go_to_and_stay(self, meta: Any, children: list[Any]) -> s.GoToAndStay:
        return s.GoToAndStay(children[1], self._span(meta))

    def scope(self, children: list[Any]) -> Any:
        return children[0]

    @v_args(meta=True)
    def stay(self, meta: Any, children: list[Any]) -> s.StayThere:
        return s.StayThere(self._span(meta))

    # expressions
    def name(self, children: list[Token]) -> s.Name:
        return self._name(children[0])

    def true(self, children: list[Token]) -> s.Bool:
        return s.Bool(True, self._tok(children[0]))

    def false(self, children: list[Token]) -> s.Bool:
        return s.Bool(False, self._tok(children[0]))

    @v_args(meta=True)
    def not_(self, meta: Any, children: list[Any]) -> s.Not:
        return s.Not(children[1], self._span(meta))

    @v_args(meta=True)
    def phrase(self, meta: Any, children: list[Any]) -> s.Phrase:
        kind, tense, negated = _phrase_parts(str(children[0]))
        return s.Phrase(kind, tense, negated, children[1], self._span(meta))

    @v_args(meta=True)
    def perfect(self, meta: Any, children: list[Any]) -> s.Perfect:
        words = str(children[0]).lower().split()
        kind: s.PhraseKind = "sensor" if "sensed" in words else "action" if "activated" in words else "region"
        return s.Perfect(kind, "not" in words, children[1], self._span(meta))

    def resynthesize(self, children: list[Token]) -> s.Name:
        return s.Name(RESYNTHESIZE, self._tok(children[0]))

    @v_args(meta=True)
    def add_to(self, meta: Any, children: list[Token]) -> s.AddTo:
        return s.AddTo(self._name(children[1]), self._span(meta))

    @v_args(meta=True)
    def edge(self, meta: Any, children: list[Any]) -> s.Edge:
        edge = "end" if str(children[0]).lower().startswith("end") else "start"
        return s.Edge(edge, self._name(children[1]), self._span(meta))

    @v_args(meta=True)
    def quantified(self, meta: Any, children: list[Any]) -> s.Quantified:
        quantifier = str(children[0]).lower()
        assert quantifier in ("any", "all", "each")
        return s.Quantified(quantifier, self._name(children[1]), self._span(meta))  # type: ignore[arg-type]

    @v_args(meta=True)
    def or_(self, meta: Any, children: list[Any]) -> s.Or:
        return s.Or(children[0], children[2], self._span(meta))

    @v_args(meta=True)
    def and_(self, meta: Any, children: list[Any]) -> s.And:
        return s.And(children[0], children[2], self._span(meta))

    @v_args(meta=True)
    def implies(self, meta: Any, children: list[Any]) -> s.Implies:
        return s.Implies(children[0], children[2], self._span(meta))

    @v_args(meta=True)
    def iff(self, meta: Any, children: list[Any]) -> s.Expr:
        operands = children[::2]
        result: s.Expr = operands[0]
        for operand in operands[1:]:
            result = s.Iff(result, operand, self._span(meta))
        return result
