"""parse: spec text in, header and sentences (with spans) out; header errors and syntax errors with carets.

Sentence splitting (one a line, indented lines continue, comments blanked so offsets hold), every
header diagnostic, and where syntax errors point. Carets are checked through `render`, the one
rendering users see. Known bugs are strict xfails whose reason starts with "BUG:".
"""

from __future__ import annotations

import itertools
import re
from pathlib import Path

import pytest

from hindsight.compiler import syntax as s
from hindsight.compiler.diagnostics import CompileError, Diagnostic, Diagnostics, render
from hindsight.compiler.names import RESERVED
from hindsight.compiler.parse import parse, split_sentences
from hindsight.compiler.pipeline import compile_source
from hindsight.compiler.source import Source

HEADER = "map: house.map.yaml\nsensors: [person, fire]\nactions: [radio]\ndialect: classic\n---\n"
BODY_LINE = HEADER.count("\n") + 1  # the line number of the first sentence


def parsed(text: str) -> tuple[s.Spec, tuple[Diagnostic, ...]]:
    diagnostics = Diagnostics()
    spec = parse(Source("test.spec", text), diagnostics)
    return spec, diagnostics.items


def body(sentences: str) -> tuple[s.Spec, tuple[Diagnostic, ...]]:
    return parsed(HEADER + sentences)


def marked(diagnostic: Diagnostic) -> str:
    assert diagnostic.source is not None and diagnostic.span is not None
    return diagnostic.source.text[diagnostic.span.start : diagnostic.span.end]


def position(diagnostic: Diagnostic) -> tuple[int, int]:
    assert diagnostic.source is not None and diagnostic.span is not None
    return diagnostic.source.line_col(diagnostic.span.start)


def underlined(diagnostic: Diagnostic) -> str:
    """Return the text above the carets of a rendered diagnostic (what the user sees underlined)."""
    lines = render(diagnostic).split("\n")
    for above, below in itertools.pairwise(lines):
        carets = re.search(r"\^+", below)
        if carets and below.startswith("       | "):
            text = above.split(" | ", 1)[1]
            offset = len("       | ")
            return text[carets.start() - offset : carets.end() - offset]
    raise AssertionError(f"no carets in:\n{render(diagnostic)}")


def chunks(text: str) -> list[str]:
    return [text[c.start : c.end] for c in split_sentences(text, 0)]


# ---------------------------------------------------------------- sentence splitting


def test_one_sentence_a_line() -> None:
    assert chunks("Visit porch\nDo radio\n") == ["Visit porch", "Do radio"]


def test_blank_lines_and_comment_lines_are_skipped() -> None:
    assert chunks("\n# a comment\nVisit porch\n\n   \n  # indented comment\nDo radio") == [
        "Visit porch",
        "Do radio",
    ]


def test_indented_lines_continue_the_sentence_above() -> None:
    text = "If you are sensing fire\n  then do radio\n\tand not porch\nVisit porch"
    assert chunks(text) == ["If you are sensing fire\n  then do radio\n\tand not porch", "Visit porch"]


def test_an_inline_comment_ends_the_chunk_before_the_hash() -> None:
    assert chunks("Visit porch   # the first room\nDo radio # loud") == ["Visit porch", "Do radio"]


def test_a_comment_inside_a_continued_sentence_is_spanned_over() -> None:
    text = "Always not porch # why\n  # more\n  and not radio"
    assert chunks(text) == [text]


def test_an_indented_first_line_starts_a_sentence() -> None:
    assert chunks("   Visit porch\nDo radio") == ["Visit porch", "Do radio"]


def test_splitting_starts_at_the_given_offset() -> None:
    text = "map: x\n---\nVisit porch\n"
    (chunk,) = split_sentences(text, text.index("---") + 3)
    assert text[chunk.start : chunk.end] == "Visit porch"


def test_carriage_returns_are_not_part_of_a_sentence() -> None:
    assert chunks("Visit porch\r\nDo radio\r\n") == ["Visit porch", "Do radio"]


def test_sentence_text_spans_and_indices() -> None:
    spec, diagnostics = body("Visit porch.\n# note\nIf you are sensing fire  # why\n    then do radio\n")
    assert diagnostics == ()
    text = spec.source.text
    assert [(x.index, x.text) for x in spec.sentences] == [
        (0, "Visit porch"),
        (1, "If you are sensing fire then do radio"),
    ]
    # the span leaves out the period; over a continued sentence it covers the blanked comment
    assert [text[x.span.start : x.span.end] for x in spec.sentences] == [
        "Visit porch",
        "If you are sensing fire  # why\n    then do radio",
    ]


def test_name_spans_are_file_offsets_even_after_a_comment() -> None:
    spec, _ = body("Always not porch # why\n  or radio\n")
    (sentence,) = spec.sentences
    assert isinstance(sentence.body, s.Requirement) and isinstance(sentence.body.req, s.Safety)
    expr = sentence.body.req.expr
    assert isinstance(expr, s.Or) and isinstance(expr.right, s.Name)
    assert spec.source.text[expr.right.span.start : expr.right.span.end] == "radio"
    assert spec.source.line_col(expr.right.span.start) == (BODY_LINE + 1, 6)


def test_a_period_inside_the_sentence_is_not_stripped() -> None:
    _, diagnostics = body("Visit porch. Do radio\n")
    assert [d.code for d in diagnostics] == ["syntax-error"]


# ---------------------------------------------------------------- sentences parse to syntax


@pytest.mark.parametrize(
    ("sentence", "kind"),
    [
        ("Environment starts with false", s.EnvInit),
        ("Robot starts in porch with false", s.RobotInit),
        ("Always not porch", s.Requirement),
        ("If fire then do radio", s.IfThen),
        ("Do radio unless you are sensing fire", s.Unless),
        ("Do radio if and only if you are sensing fire", s.IfAndOnlyIf),
        ("carrying is set on fire and reset on person", s.SetReset),
        ("carrying is toggled on fire", s.Toggle),
        ("carrying is toggled when fire", s.Toggle),
    ],
)
def test_each_sentence_form_has_its_node(sentence: str, kind: type) -> None:
    spec, diagnostics = body(sentence)
    assert diagnostics == ()
    assert isinstance(spec.sentences[0].body, kind)


@pytest.mark.parametrize(
    ("condition", "kind", "tense", "negated"),
    [
        ("you are in porch", "region", "present", False),
        ("the robot is not in porch", "region", "present", True),
        ("it was in porch", "region", "past", False),
        ("you were not in porch", "region", "past", True),
        ("you are sensing fire", "sensor", "present", False),
        ("you sensed fire", "sensor", "past", False),
        ("sensed fire", "sensor", "past", False),
        ("you did not sense fire", "sensor", "past", True),
        ("you were not sensing fire", "sensor", "past", True),
        ("you are activating radio", "action", "present", False),
        ("the robot is not activating radio", "action", "present", True),
        ("you activated radio", "action", "past", False),
        ("you did not activate radio", "action", "past", True),
        ("you were activating radio", "action", "past", False),
        ("YOU WERE NOT ACTIVATING radio", "action", "past", True),
    ],
)
def test_phrases(condition: str, kind: str, tense: str, negated: bool) -> None:
    spec, diagnostics = body(f"If {condition} then do radio")
    assert diagnostics == ()
    sentence = spec.sentences[0].body
    assert isinstance(sentence, s.IfThen)
    phrase = sentence.cond
    assert isinstance(phrase, s.Phrase)
    assert (phrase.kind, phrase.tense, phrase.negated) == (kind, tense, negated)
    assert spec.source.text[phrase.span.start : phrase.span.end] == condition


@pytest.mark.parametrize(
    ("words", "edge"), [("start of", "start"), ("beginning of", "start"), ("end of", "end")]
)
def test_edges(words: str, edge: str) -> None:
    spec, _ = body(f"If {words} fire then do radio")
    sentence = spec.sentences[0].body
    assert isinstance(sentence, s.IfThen)
    assert sentence.cond == s.Edge(edge, s.Name("fire"))  # type: ignore[arg-type]


# ---------------------------------------------------------------- the header


def test_header_values_and_defaults() -> None:
    spec, diagnostics = parsed("map: a.map.yaml\nsensors: fire\nactions:\n---\n")
    assert diagnostics == ()
    header = spec.header
    assert header.map is not None and header.map.name == "a.map.yaml"
    assert [d.name for d in header.sensors] == ["fire"]
    assert (header.actions, header.customs) == ((), ())
    assert (header.dialect, header.initial, header.encoding, header.exploration) == (
        "memory",
        "robotics",
        "binary",
        "depth-first",
    )


def test_header_choices_are_read() -> None:
    text = "dialect: classic\ninitial: standard\nencoding: one-hot\nexploration: breadth-first\n---\n"
    header = parsed(text)[0].header
    assert (header.dialect, header.initial, header.encoding, header.exploration) == (
        "classic",
        "standard",
        "one-hot",
        "breadth-first",
    )


def test_declared_name_spans_point_into_the_header() -> None:
    spec, _ = parsed("sensors: [person, fire]\n---\n")
    assert [spec.source.text[d.span.start : d.span.end] for d in spec.header.sensors] == ["person", "fire"]


@pytest.mark.parametrize(
    ("line", "word", "hint"),
    [
        ("sensor: [fire]", "sensor", "did you mean 'sensors'?"),
        ("action: [radio]", "action", "did you mean 'actions'?"),
        ("encodng: binary", "encodng", "did you mean 'encoding'?"),
        ("maps: a.map.yaml", "maps", "did you mean 'map'?"),
    ],
)
def test_unknown_setting_with_did_you_mean(line: str, word: str, hint: str) -> None:
    _, diagnostics = parsed(line + "\n---\n")
    (error,) = diagnostics
    assert (error.code, underlined(error), error.hint) == ("unknown-setting", word, hint)
    assert error.message == f"unknown header setting '{word}'"


def test_unknown_setting_far_from_all_lists_the_settings() -> None:
    (error,) = parsed("zzz: 1\n---\n")[1]
    assert error.code == "unknown-setting"
    assert error.hint is not None and "map, sensors, actions, customs, dialect" in error.hint


@pytest.mark.parametrize(
    ("line", "value", "hint"),
    [
        ("dialect: clasic", "clasic", "did you mean 'classic'?"),
        ("initial: robotic", "robotic", "did you mean 'robotics'?"),
        ("encoding: onehot", "onehot", "did you mean 'one-hot'?"),
        ("exploration: depth_first", "depth_first", "did you mean 'depth-first'?"),
        ("encoding: gray", "gray", None),
    ],
)
def test_bad_choice(line: str, value: str, hint: str | None) -> None:
    (error,) = parsed(line + "\n---\n")[1]
    assert (error.code, underlined(error), error.hint) == ("bad-setting", value, hint)
    assert error.message.startswith(f"'{line.split(':')[0]}' must be one of ")


@pytest.mark.parametrize("word", ["visit", "Always", "you", "then", "next", "ENV", "stay", "toggled"])
@pytest.mark.parametrize("key", ["sensors", "actions", "customs"])
def test_reserved_names(key: str, word: str) -> None:
    (error,) = parsed(f"{key}: [ok, {word}]\n---\n")[1]
    assert (error.code, underlined(error)) == ("reserved-name", word)


def test_reserved_words_cover_the_sentence_keywords() -> None:
    for word in (
        "if",
        "then",
        "unless",
        "always",
        "do",
        "sense",
        "visit",
        "go",
        "infinitely",
        "often",
        "stay",
    ):
        assert word in RESERVED
    for word in ("start", "end", "beginning", "of", "set", "reset", "toggled", "were", "sensed", "activated"):
        assert word in RESERVED


def test_the_language_reference_lists_exactly_the_reserved_words() -> None:
    doc = (Path(__file__).resolve().parent.parent / "docs" / "language.md").read_text(encoding="utf-8")
    listed = re.search(r"Reserved words[^`]*`([^`]*)`", doc)
    assert listed is not None
    assert sorted(listed.group(1).split()) == sorted(RESERVED)


@pytest.mark.parametrize("name", ["9lives", "two words", "a-b", "fire!"])
def test_bad_names(name: str) -> None:
    (error,) = parsed(f"sensors: [{name}]\n---\n")[1]
    assert (error.code, underlined(error)) == ("bad-name", name)


def test_duplicate_setting() -> None:
    (error,) = parsed("actions: [radio]\nsensors: [fire]\nactions: [drop]\n---\n")[1]
    assert (error.code, position(error), underlined(error)) == ("duplicate-setting", (3, 1), "actions")


@pytest.mark.parametrize(
    ("text", "word"),
    [
        ("sensors: {fire: 1}\n---\n", "{fire: 1}"),
        ("sensors: [[fire]]\n---\n", "[fire]"),
        ("map: [a, b]\n---\n", "[a, b]"),
        ("- map\n- sensors\n---\n", "- map"),
    ],
)
def test_header_schema(text: str, word: str) -> None:
    (error,) = parsed(text)[1]
    assert error.code == "header-schema"
    assert marked(error).startswith(word)


def test_header_syntax_points_at_an_unclosed_bracket_not_where_yaml_noticed() -> None:
    (error,) = parsed("sensors: [fire\nactions: [radio]\n---\n")[1]
    assert error.code == "header-syntax"
    assert error.message == "the header is not valid YAML: this '[' is never closed"
    assert position(error) == (1, 10)
    assert error.hint is not None and "']'" in error.hint


def test_header_syntax_points_at_the_problem() -> None:
    (error,) = parsed("sensors: [fire]\nactions: radio: pump\n---\n")[1]
    assert error.code == "header-syntax"
    assert error.message.startswith("the header is not valid YAML: mapping values are not allowed")
    assert position(error)[0] == 2


def test_missing_separator() -> None:
    spec, diagnostics = parsed("map: a.map.yaml\nVisit porch\n")
    (error,) = diagnostics
    assert (error.code, position(error)) == ("missing-separator", (1, 1))
    assert spec.sentences == ()


def test_an_empty_header_is_allowed() -> None:
    spec, diagnostics = parsed("---\n")
    assert diagnostics == () and spec.header.map is None


def test_all_header_errors_are_reported_in_one_run() -> None:
    text = "sensor: [a]\nactions: [radio, do, 9x]\nencoding: onehot\ndialect: clasic\n---\n"
    codes = [d.code for d in parsed(text)[1]]
    assert codes == ["unknown-setting", "reserved-name", "bad-name", "bad-setting", "bad-setting"]


HOUSE_MAP = """regions:
  - name: porch
    points: [[0, 0], [1, 0], [1, 1], [0, 1]]
  - name: living
    points: [[1, 0], [2, 0], [2, 1], [1, 1]]
"""


def compile_errors(text: str) -> list[Diagnostic]:
    try:
        compilation = compile_source(Source("test.spec", text), lambda _path: HOUSE_MAP)
    except CompileError as error:
        return [d for d in error.diagnostics if d.severity == "error"]
    return [d for d in compilation.diagnostics if d.severity == "error"]


def test_duplicate_names_across_kinds_and_with_regions() -> None:
    header = "map: h.map.yaml\nsensors: [fire, radio]\nactions: [radio, porch]\ncustoms: [fire]\n"
    text = header + "---\nVisit porch\n"
    found = compile_errors(text)
    assert [(e.code, position(e), e.message) for e in found] == [
        ("duplicate-name", (3, 11), "'radio' is already a sensor"),
        ("duplicate-name", (3, 18), "'porch' is already a region"),
        ("duplicate-name", (4, 11), "'fire' is already a sensor"),
    ]


def test_a_name_listed_twice_is_a_duplicate() -> None:
    found = compile_errors("map: h.map.yaml\nsensors: [fire, fire]\n---\nIf fire then visit porch\n")
    assert [(e.code, position(e), e.message) for e in found] == [
        ("duplicate-name", (2, 17), "'fire' is already a sensor")
    ]


def test_a_declared_name_that_is_a_region_bit_is_an_error() -> None:
    found = compile_errors("map: h.map.yaml\nsensors: [bit0]\nactions: [radio]\n---\nIf bit0 then do radio\n")
    assert [underlined(e) for e in found] == ["bit0"]


@pytest.mark.parametrize("key", ["sensors", "actions", "customs"])
def test_a_declared_name_that_is_the_generated_resynthesize_action_is_an_error(key: str) -> None:
    # the compiler declares `resynthesize` itself (the action `re-synthesize` names): declared by the
    # user as well, it was emitted twice in .slugsin and .smv and compile --check ended in exit 3
    found = compile_errors(f"map: h.map.yaml\n{key}: [resynthesize]\n---\nVisit porch\n")
    where = [(e.code, position(e), underlined(e)) for e in found]
    assert where == [("reserved-name", (2, len(key) + 4), "resynthesize")]


def test_a_region_named_resynthesize_is_an_error() -> None:
    house = HOUSE_MAP.replace("name: living", "name: resynthesize")
    with pytest.raises(CompileError) as raised:
        compile_source(Source("test.spec", "map: h.map.yaml\n---\nVisit porch\n"), lambda _path: house)
    messages = [d.message for d in raised.value.diagnostics if d.severity == "error"]
    assert len(messages) == 1 and "re-synthesize action" in messages[0]


def test_re_synthesize_without_a_declaration_still_compiles_once() -> None:
    sentences = "If you are sensing fire then do re-synthesize\nVisit porch\n"
    text = "map: h.map.yaml\nsensors: [fire]\n---\n" + sentences
    compilation = compile_source(Source("test.spec", text), lambda _path: HOUSE_MAP)
    assert list(compilation.spec.outputs).count("resynthesize") == 1


def test_a_missing_map_is_reported_at_the_map_setting() -> None:
    def missing(_path: object) -> str:
        raise FileNotFoundError(2, "No such file or directory")

    with pytest.raises(CompileError) as raised:
        compile_source(Source("test.spec", "map: nowhere.map.yaml\n---\nVisit porch\n"), missing)
    (error,) = raised.value.diagnostics
    assert (error.code, underlined(error)) == ("map-not-found", "nowhere.map.yaml")


# ---------------------------------------------------------------- syntax errors


def syntax_error(sentences: str) -> Diagnostic:
    _, diagnostics = body(sentences)
    (error,) = diagnostics
    assert error.code == "syntax-error"
    return error


@pytest.mark.parametrize(
    ("sentence", "column", "word", "message"),
    [
        ("If fire do radio", 9, "do", "unexpected 'do'; expected 'then'"),
        ("Always radio radio", 14, "radio", "unexpected 'radio'"),
        ("Always porch)", 13, ")", "unexpected ')'"),
        ("Robot starts porch", 14, "porch", "unexpected 'porch'; expected 'in' or 'with'"),
        ("Environment starts fire", 20, "fire", "unexpected 'fire'; expected 'with'"),
        ("Visit porch and stay here", 22, "here", "unexpected 'here'"),
        ("Visit porch or", 14, "r", "the sentence ends too early; expected '(' or a name"),
        ("Always (porch or radio", 22, "o", "the sentence ends too early; expected ')'"),
        ("carrying is set on fire", 23, "e", "the sentence ends too early; expected 'and reset on'"),
        ("If you are sensing fire then", 28, "n", "the sentence ends too early"),
        ("Go to", 5, "o", "the sentence ends too early"),
    ],
)
def test_syntax_errors_point_at_the_first_word_that_does_not_fit(
    sentence: str, column: int, word: str, message: str
) -> None:
    error = syntax_error(sentence)
    assert position(error) == (BODY_LINE, column)
    assert underlined(error) == word
    assert error.message.startswith(message)


def test_a_conditional_without_then_gets_a_hint() -> None:
    error = syntax_error("If you are sensing fire do radio")
    assert error.hint == "a conditional reads 'If <condition> then <requirement>'"


def test_a_syntax_error_on_a_continuation_line_points_at_that_line() -> None:
    error = syntax_error("Visit porch\nIf you are sensing fire # why\n  do radio")
    assert position(error) == (BODY_LINE + 2, 3)
    assert underlined(error) == "do"


def test_a_syntax_error_after_an_inline_comment_keeps_its_column() -> None:
    error = syntax_error("Always porch) # a comment (with parentheses")
    assert position(error) == (BODY_LINE, 13)


def test_a_sentence_with_an_error_is_left_out_and_the_rest_parse() -> None:
    spec, diagnostics = body("Visit porch\nIf fire do radio\nAlways radio radio\nDo radio\nVisit porch or\n")
    assert [x.text for x in spec.sentences] == ["Visit porch", "Do radio"]
    assert [x.index for x in spec.sentences] == [0, 1]
    assert [(d.code, position(d)[0]) for d in diagnostics] == [
        ("syntax-error", BODY_LINE + 1),
        ("syntax-error", BODY_LINE + 2),
        ("syntax-error", BODY_LINE + 4),
    ]


def test_a_misspelt_first_keyword_is_underlined_with_did_you_mean() -> None:
    error = syntax_error("Vist porch")
    assert (position(error), underlined(error), error.hint) == (
        (BODY_LINE, 1),
        "Vist",
        "did you mean 'Visit'?",
    )


def test_a_keyword_where_a_name_belongs_is_underlined() -> None:
    error = syntax_error("Visit porch and visit kitchen")
    assert (position(error), underlined(error)) == ((BODY_LINE, 17), "visit")


def test_a_doubled_connective_is_underlined() -> None:
    error = syntax_error("Always not porch\n  and and radio")
    assert (position(error), underlined(error)) == ((BODY_LINE + 1, 7), "and")


def test_do_repeated_inside_a_requirement() -> None:
    _, diagnostics = body("If you are sensing fire then do radio and do pick_up")
    assert diagnostics == ()


# ---------------------------------------------------------------- named children (the tree the builder gets)

# The only tokens that stay in lark's tree: the ones whose text the builder reads. Every other keyword is
# a `_`-terminal that lark leaves out, so a builder method receives exactly the parts its rule names.
KEPT_TOKENS = {"NAME", "PHRASE", "PERFECT", "EDGE", "QUANTIFIER", "TRUE", "FALSE", "RESYNTHESIZE", "WITHIN"}


def _spec_sentences() -> list[str]:
    sentences = ["Environment starts with true"]
    for path in sorted((Path(__file__).resolve().parent.parent / "specs").rglob("*.spec")):
        text = path.read_text(encoding="utf-8")
        if "\n---" in text and not text.startswith("="):  # LTLMoP projects are read by compiler/ltlmop
            sentences.extend(_parts_of(text))
    return sentences


def _parts_of(text: str) -> list[str]:
    from hindsight.compiler.parse import _blank_comments

    start = text.index("\n---") + 4
    blanked = _blank_comments(text)
    return [blanked[chunk.start : chunk.end].rstrip(".") for chunk in split_sentences(text, start)]


def test_the_tree_keeps_only_the_tokens_the_builder_reads() -> None:
    from lark import Token, Tree

    from hindsight.compiler.parse import _parser

    kept: set[str] = set()
    for sentence in _spec_sentences():
        try:
            tree = _parser().parse(sentence)
        except Exception:  # a spec of specs/errors with a syntax error on purpose
            continue
        for node in tree.iter_subtrees():
            for child in node.children:
                assert not isinstance(child, Token) or child.type in KEPT_TOKENS, (sentence, node.data, child)
                if isinstance(child, Token):
                    kept.add(child.type)
        assert isinstance(tree, Tree)
    assert kept == KEPT_TOKENS  # the specs use every kind, so the check above saw each


def test_every_rule_of_the_grammar_has_a_builder() -> None:
    from hindsight.compiler.parse import _Build, _parser

    built = {str(rule.alias or rule.origin.name) for rule in _parser().rules if not rule.options.expand1}
    missing = sorted(name for name in built if not name.startswith("_") and not hasattr(_Build, name))
    assert missing == []
