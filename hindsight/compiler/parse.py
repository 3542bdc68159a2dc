"""Parse a spec file: the YAML header, the `---` line, then one sentence per line, into `syntax.Spec`.

Only this module imports lark; the header is read by `compiler.header`. Each sentence is parsed on its
own, so a syntax error in one sentence is reported and parsing goes on with the next: three typos give
three errors in one run. (Past 400 lines: the tree builder has one small method per grammar rule.)
"""

from __future__ import annotations

import os
import re
import sys
import unicodedata
from dataclasses import dataclass
from functools import cache, lru_cache
from importlib import resources
from typing import Any, Literal

import lark
from lark import Token, Transformer_NonRecursive, v_args

from hindsight.compiler import syntax as s
from hindsight.compiler import walk
from hindsight.compiler.diagnostics import Diagnostics, did_you_mean
from hindsight.compiler.errorcodes import MISSING_SEPARATOR, SYNTAX_ERROR, TOO_DEEP
from hindsight.compiler.header import read_header
from hindsight.compiler.names import RESERVED, RESYNTHESIZE
from hindsight.compiler.source import Source, Span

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
    grammar = resources.files("hindsight.compiler").joinpath("grammar.lark").read_text(encoding="utf-8")
    return lark.Lark(
        grammar,
        parser="lalr",
        lexer="basic",
        propagate_positions=True,
        maybe_placeholders=False,
        cache=grammar_cache(),
    )


@lru_cache(maxsize=4096)
def _tree(text: str) -> lark.Tree[Token]:
    """Parse one sentence (positions relative to its start). Kept: an editor's live check, Studio and
    the resynthesis compile the same sentences again and again, and `_Build` only reads the tree."""
    return _parser().parse(text)


def grammar_cache() -> str | bool:
    """Where lark keeps its LALR tables between runs: a file in the user's cache directory, else nowhere.

    lark checks the grammar's hash on loading and rebuilds a stale or torn file. It unpickles the file,
    so the directory must be the user's own and writable by no one else.
    """
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    if not os.path.isabs(base):  # no home directory
        return False
    directory = os.path.join(base, "hindsight")
    try:
        os.makedirs(directory, mode=0o700, exist_ok=True)
        status = os.stat(directory)
    except OSError:
        return False
    owner = os.getuid() if hasattr(os, "getuid") else status.st_uid
    if status.st_uid != owner or status.st_mode & 0o022:
        return False
    version = f"lark{lark.__version__}-py{sys.version_info.major}.{sys.version_info.minor}"
    return os.path.join(directory, f"grammar-{version}.cache")


def parse(source: Source, diagnostics: Diagnostics) -> s.Spec:
    """Parse a spec's text; sentences with syntax errors are reported and left out."""
    separator = re.search(r"^---[ \t]*$", source.text, re.MULTILINE)
    if separator is None:
        diagnostics.error(
            MISSING_SEPARATOR,
            "a spec needs a YAML header, a line '---', then its sentences",
            source,
            Span(0, min(len(source.text), 1)),
            "put 'map: <file>', 'sensors: [...]' and 'actions: [...]' above a line '---'",
        )
        return s.Spec(source, s.Header(None, (), (), ()), ())
    header = read_header(source, separator.start(), diagnostics)
    sentences = tuple(_parse_sentences(source, separator.end(), diagnostics))
    return s.Spec(source, header, sentences)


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
            tree = _tree(text)
        except lark.exceptions.UnexpectedInput as error:
            _report_syntax_error(source, chunk.start, text, error, diagnostics)
            continue
        body = walk.map_body(_Build(chunk.start).transform(tree), walk.balance_chains, walk.balance_chains)
        depth = max((walk.depth(expr) for expr in walk.body_exprs(body)), default=0)
        if depth > MAX_NESTING:
            diagnostics.error(
                TOO_DEEP,
                f"this sentence nests {depth} levels deep; Hindsight reads at most {MAX_NESTING}",
                source,
                Span(chunk.start, end),
                "each 'not', each operator inside parentheses and each phrase is one level (a long "
                "'and'/'or' chain is not): split the sentence, or name a part with a custom proposition",
            )
            continue
        sentences.append(s.Sentence(len(sentences), words, body, Span(chunk.start, end)))
    return sentences


# Levels of a sentence's expressions (docs/language.md); the passes recurse over them. The tree is built
# without recursion and long and/or chains are balanced first (walk.balance_chains), so only real
# nesting counts.
MAX_NESTING = 200


def _blank_comments(text: str) -> str:
    """Replace each comment by spaces so offsets stay valid."""
    return re.sub(r"#[^\n]*", lambda m: " " * len(m.group()), text)


# Keywords are `_`-terminals (left out of the tree); they are listed and sorted by their name without it.
_TERMINAL_WORDS = {
    "_THEN": "'then'",
    "NAME": "a name",
    "LPAR": "'('",
    "RPAR": "')'",
    "_WITH": "'with'",
    "_IN": "'in'",
    "_AND": "'and'",
    "_OR": "'or'",
    "_AND_STAY": "'and stay there'",
    "_AND_RESET_ON": "'and reset on'",
    "_UNLESS": "'unless'",
    "_IFF_SENTENCE": "'if and only if'",
    "_IS_ARE": "'is'",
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
        message = f"unexpected {_shown_word(text[position : position + length])}"
    misspelt = _misspelt_start(text)
    if misspelt is not None:
        first, hint = misspelt
        start = len(text) - len(text.lstrip())
        span = Span(base + start, base + start + len(first))
        diagnostics.error(SYNTAX_ERROR, f"a sentence cannot start with '{first}'", source, span, hint)
        return
    offered = getattr(error, "expected", None) or getattr(error, "allowed", None) or ()
    expected = sorted(offered, key=lambda name: name.lstrip("_"))
    words = [_TERMINAL_WORDS[name] for name in expected if name in _TERMINAL_WORDS]
    if words and len(words) <= 4:
        message += f"; expected {' or '.join(words)}"
    found = word.group() if word else ""
    if "a name" in words and found.lower() in RESERVED:  # `Group All is ...`: a word of the language
        free = f"{found}_places" if text.lstrip().lower().startswith("group") else f"{found}_1"
        message = f"'{found}' is a reserved word of the language and cannot be a name"
        diagnostics.error(SYNTAX_ERROR, message, source, span, f"choose another name, e.g. '{free}'")
        return
    diagnostics.error(SYNTAX_ERROR, message, source, span, _hint(text, position))


def _shown_word(word: str) -> str:
    """A word of an error message in quotes; an invisible or control character by its code point."""
    if len(word) == 1 and (not word.isprintable() or unicodedata.category(word) in ("Cf", "Zs", "Zl", "Zp")):
        name = unicodedata.name(word, "a control character")
        return f"invisible character U+{ord(word):04X} ({name})"
    return f"'{word}'"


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


_parts = v_args(inline=True, meta=True)  # a rule's parts as arguments, after the span of the whole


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


class _Build(Transformer_NonRecursive[Token, Any]):
    """Turn lark's tree into syntax nodes, with spans shifted to file offsets.

    Keywords are `_`-terminals, which lark leaves out of the tree, so each method receives exactly the
    parts its rule names, as arguments (`v_args(inline=True)`): a grammar edit that adds or drops a
    part fails loudly here instead of shifting positions. `meta` spans the whole phrase, keywords too.
    """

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

    @_parts
    def start(self, meta: Any, sentence: s.Body) -> s.Body:
        return sentence

    # sentences
    @_parts
    def plain(self, meta: Any, requirement: s.Req) -> s.Requirement:
        return s.Requirement(requirement, self._span(meta))

    @_parts
    def if_then(self, meta: Any, condition: s.Expr, requirement: s.Req) -> s.IfThen:
        return s.IfThen(condition, requirement, self._span(meta))

    @_parts
    def unless(self, meta: Any, requirement: s.Req, condition: s.Expr) -> s.Unless:
        return s.Unless(requirement, condition, self._span(meta))

    @_parts
    def if_and_only_if(self, meta: Any, requirement: s.Req, condition: s.Expr) -> s.IfAndOnlyIf:
        return s.IfAndOnlyIf(requirement, condition, self._span(meta))

    @_parts
    def set_reset(self, meta: Any, name: Token, on: s.Expr, reset: s.Expr) -> s.SetReset:
        return s.SetReset(self._name(name), on, reset, self._span(meta))

    @_parts
    def toggle(self, meta: Any, name: Token, when: s.Expr) -> s.Toggle:
        return s.Toggle(self._name(name), when, self._span(meta))

    @_parts
    def group_def(self, meta: Any, name: Token, members: tuple[s.Name, ...]) -> s.GroupDef:
        return s.GroupDef(self._name(name), members, self._span(meta))

    @_parts
    def members(self, meta: Any, *members: Token | s.Locative) -> tuple[s.Name | s.Locative, ...]:
        built = tuple(self._name(m) if isinstance(m, Token) else m for m in members)
        # `Group G is empty` (LTLMoP): a group that re-synthesis will fill
        return () if [getattr(n, "name", "").lower() for n in built] == ["empty"] else built

    # locatives (LTLMoP): the derived regions `near A`, `within D of A`, `between A and B`
    @_parts
    def near(self, meta: Any, region: Token) -> s.Locative:
        return s.Locative("near", (self._name(region),), s.NEAR_DISTANCE, self._span(meta))

    @_parts
    def within(self, meta: Any, words: Token, region: Token) -> s.Locative:
        distance = float(re.findall(r"\d+(?:\.\d+)?", str(words))[0])
        return s.Locative("within", (self._name(region),), distance, self._span(meta))

    @_parts
    def between(self, meta: Any, first: Token, second: Token) -> s.Locative:
        return s.Locative("between", (self._name(first), self._name(second)), 0.0, self._span(meta))

    @_parts
    def env_init(self, meta: Any, condition: s.Expr) -> s.EnvInit:
        return s.EnvInit(condition, self._span(meta))

    @_parts
    def robot_init_in(self, meta: Any, where: s.Expr, actions: s.Expr | None = None) -> s.RobotInit:
        return s.RobotInit(where, actions, self._span(meta))

    @_parts
    def robot_init_with(self, meta: Any, actions: s.Expr) -> s.RobotInit:
        return s.RobotInit(None, actions, self._span(meta))

    # requirements
    @_parts
    def always(self, meta: Any, expr: s.Expr) -> s.Safety:
        return s.Safety(expr, "auto", self._span(meta))

    always_do = always
    do = always
    sense = always

    @_parts
    def do_all(self, meta: Any, first: s.Expr, *rest: s.Expr) -> s.Safety:
        result = first
        for expr in rest:
            result = s.And(result, expr, self._span(meta))
        return s.Safety(result, "auto", self._span(meta))

    @_parts
    def add_to_sentence(self, meta: Any, group: Token) -> s.Safety:
        return s.Safety(s.GroupEdit("add", self._name(group), self._span(meta)), "auto", self._span(meta))

    @_parts
    def remove_from_sentence(self, meta: Any, group: Token) -> s.Safety:
        return s.Safety(s.GroupEdit("remove", self._name(group), self._span(meta)), "auto", self._span(meta))

    @_parts
    def remove_from_group(self, meta: Any, group: Token) -> s.GroupEdit:
        return s.GroupEdit("remove", self._name(group), self._span(meta))

    @_parts
    def do_not_sense(self, meta: Any, expr: s.Expr) -> s.Safety:
        return s.Safety(s.Not(expr, expr.span), "auto", self._span(meta))

    @_parts
    def visit(self, meta: Any, expr: s.Expr) -> s.Liveness:
        return s.Liveness(expr, "auto", "visit", self._span(meta))

    @_parts
    def repeatedly(self, meta: Any, expr: s.Expr) -> s.Liveness:
        return s.Liveness(expr, "auto", "repeatedly", self._span(meta))

    @_parts
    def infinitely_often(self, meta: Any, expr: s.Expr) -> s.Liveness:
        return s.Liveness(expr, "auto", "infinitely", self._span(meta))

    infinitely_often_sense = infinitely_often

    # implicit memory (Table 5.1): each form's condition, requirement and until, as the grammar gives them
    def _when(form: s.MemoryForm) -> Any:  # type: ignore[misc]
        def build(self: _Build, meta: Any, condition: s.Expr, requirement: s.Req) -> s.Memory:
            return s.Memory(form, condition, requirement, None, self._span(meta))

        return _parts(build)

    def _alone(form: s.MemoryForm) -> Any:  # type: ignore[misc]
        def build(self: _Build, meta: Any, requirement: s.Req) -> s.Memory:
            return s.Memory(form, None, requirement, None, self._span(meta))

        return _parts(build)

    def _until(form: s.MemoryForm) -> Any:  # type: ignore[misc]
        def build(self: _Build, meta: Any, condition: s.Expr, requirement: s.Req, until: s.Expr) -> s.Memory:
            return s.Memory(form, condition, requirement, until, self._span(meta))

        return _parts(build)

    once_from_now_on = _when("once_from_now_on")
    after_repeatedly = _when("after_repeatedly")
    at_least_once = _alone("at_least_once")
    while_ = _when("while")
    until = _until("until")
    only_once_from_now_on = _when("only_once_from_now_on")
    only_after_repeatedly = _when("only_after_repeatedly")
    eventually_only_once = _alone("eventually_only_once")
    if_eventually_only_once = _when("if_eventually_only_once")
    if_only_once = _when("if_only_once")
    after_each_time = _when("after_each_time")
    after_first_time = _when("after_first_time")

    @_parts
    def go_to_and_stay(self, meta: Any, expr: s.Expr) -> s.GoToAndStay:
        return s.GoToAndStay(expr, self._span(meta))

    @_parts
    def stay(self, meta: Any) -> s.StayThere:
        return s.StayThere(self._span(meta))

    # expressions
    @_parts
    def name(self, meta: Any, name: Token) -> s.Name:
        return self._name(name)

    @_parts
    def true(self, meta: Any, word: Token) -> s.Bool:
        return s.Bool(True, self._tok(word))

    @_parts
    def false(self, meta: Any, word: Token) -> s.Bool:
        return s.Bool(False, self._tok(word))

    @_parts
    def not_(self, meta: Any, operand: s.Expr) -> s.Not:
        return s.Not(operand, self._span(meta))

    @_parts
    def phrase(self, meta: Any, words: Token, scope: s.Expr) -> s.Phrase:
        kind, tense, negated = _phrase_parts(str(words))
        return s.Phrase(kind, tense, negated, scope, self._span(meta))

    @_parts
    def perfect(self, meta: Any, words: Token, scope: s.Expr) -> s.Perfect:
        said = str(words).lower().split()
        kind: s.PhraseKind = "sensor" if "sensed" in said else "action" if "activated" in said else "region"
        return s.Perfect(kind, "not" in said, scope, self._span(meta))

    @_parts
    def resynthesize(self, meta: Any, word: Token) -> s.Name:
        return s.Name(RESYNTHESIZE, self._tok(word))

    @_parts
    def add_to(self, meta: Any, group: Token) -> s.AddTo:
        return s.AddTo(self._name(group), self._span(meta))

    @_parts
    def edge(self, meta: Any, words: Token, name: Token) -> s.Edge:
        edge: Literal["start", "end"] = "end" if str(words).lower().startswith("end") else "start"
        return s.Edge(edge, self._name(name), self._span(meta))

    @_parts
    def quantified(self, meta: Any, word: Token, group: Token) -> s.Quantified:
        quantifier = str(word).lower()
        assert quantifier in ("any", "all", "each")
        return s.Quantified(quantifier, self._name(group), self._span(meta))  # type: ignore[arg-type]

    @_parts
    def or_(self, meta: Any, left: s.Expr, right: s.Expr) -> s.Or:
        return s.Or(left, right, self._span(meta))

    @_parts
    def and_(self, meta: Any, left: s.Expr, right: s.Expr) -> s.And:
        return s.And(left, right, self._span(meta))

    @_parts
    def implies(self, meta: Any, left: s.Expr, right: s.Expr) -> s.Implies:
        return s.Implies(left, right, self._span(meta))

    @_parts
    def iff(self, meta: Any, first: s.Expr, *rest: s.Expr) -> s.Expr:
        result = first
        for operand in rest:
            result = s.Iff(result, operand, self._span(meta))
        return result
