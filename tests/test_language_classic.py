"""The classic sentences (LTLMoP's structured English): spec text in, the exact GR(1) of lower_to_gr1 out.

Every sentence form of LTLMoP's grammar is compiled in memory against one small house (sensors
person, fire; actions radio, pick_up; custom carrying; regions porch, living, kitchen in a row) and
compared with the formula LTLMoP produces. Deviations from LTLMoP are strict xfails whose reason
starts with "BUG:". The last tests compile every example of docs/language.md, so the reference
cannot drift from the compiler.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hindsight.compiler import gr1
from hindsight.compiler import lowered as lowered_gr1
from hindsight.compiler.diagnostics import CompileError, Diagnostic
from hindsight.compiler.pipeline import Compilation, compile_source
from hindsight.compiler.source import Source

ROOT = Path(__file__).resolve().parent.parent
LANGUAGE_DOC = ROOT / "docs" / "language.md"

# Three unit squares in a row: porch - living - kitchen.
HOUSE_MAP = """regions:
  - name: porch
    points: [[0, 0], [1, 0], [1, 1], [0, 1]]
  - name: living
    points: [[1, 0], [2, 0], [2, 1], [1, 1]]
  - name: kitchen
    points: [[2, 0], [3, 0], [3, 1], [2, 1]]
"""
HEADER = """map: house.map.yaml
sensors: [person, fire]
actions: [radio, pick_up]
customs: [carrying]
dialect: classic
encoding: {encoding}
---
"""


def compile_body(
    body: str, *, header: str | None = None, encoding: str = "binary", full: bool = False
) -> Compilation:
    """Compile sentences after the house header, stopping after lower_to_gr1 unless `full`."""
    text = (header if header is not None else HEADER.format(encoding=encoding)) + body + "\n"
    return compile_source(
        Source("test.spec", text),
        lambda _path: HOUSE_MAP,
        stop_after=None if full else "lower_to_gr1",
    )


def parts_of(spec: gr1.Spec | lowered_gr1.Spec) -> dict[gr1.Part, list[str]]:
    return {part: [lowered_gr1.show(c.formula) for c in spec.part(part)] for part in gr1.PARTS}


def lowered(body: str, **options: object) -> dict[gr1.Part, list[str]]:
    """Return each part of the lowered spec as gr1.show text."""
    return parts_of(compile_body(body, **options).lowered)  # type: ignore[arg-type]


def only(body: str) -> tuple[gr1.Part, str]:
    """Return the one (part, formula) a single-conjunct sentence lowers to."""
    found = [(part, text) for part, texts in lowered(body).items() for text in texts]
    assert len(found) == 1, found
    return found[0]


def diagnostics_of(body: str, **options: object) -> tuple[Diagnostic, ...]:
    """Return every diagnostic of a run (errors raise CompileError, which carries them all)."""
    try:
        return compile_body(body, **options).diagnostics  # type: ignore[arg-type]
    except CompileError as error:
        return error.diagnostics


def errors(body: str, **options: object) -> list[Diagnostic]:
    return [d for d in diagnostics_of(body, **options) if d.severity == "error"]


def warnings(body: str) -> list[Diagnostic]:
    return [d for d in diagnostics_of(body) if d.severity == "warning" and d.code != "unused-name"]


def marked(diagnostic: Diagnostic) -> str:
    """Return the source text a diagnostic's span covers."""
    assert diagnostic.source is not None and diagnostic.span is not None
    return diagnostic.source.text[diagnostic.span.start : diagnostic.span.end]


def one_error(body: str) -> Diagnostic:
    found = errors(body)
    assert len(found) == 1, found
    return found[0]


# ---------------------------------------------------------------- initial conditions

INITIAL = [
    ("Environment starts with false", "env_init", "!person & !fire"),
    ("Env starts with false", "env_init", "!person & !fire"),
    ("Environment starts with true", "env_init", "person & fire"),
    ("Env starts with fire and not person", "env_init", "fire & !person"),
    ("Environment starts with person or fire", "env_init", "person | fire"),
    ("Robot starts in porch", "sys_init", "porch"),
    ("You start in kitchen", "sys_init", "kitchen"),
    ("The robot starts in living", "sys_init", "living"),
    ("Robot starts in porch or living", "sys_init", "porch | living"),
    ("Robot starts with false", "sys_init", "!radio & !pick_up & !carrying"),
    ("Robot starts with true", "sys_init", "radio & pick_up & carrying"),
    ("Robot starts with radio and not carrying", "sys_init", "radio & !carrying"),
    ("Robot starts in porch with false", "sys_init", "porch & !radio & !pick_up & !carrying"),
    ("You start in porch with true", "sys_init", "porch & radio & pick_up & carrying"),
    ("Robot starts in porch or living with radio", "sys_init", "(porch | living) & radio"),
]


@pytest.mark.parametrize(("sentence", "part", "formula"), INITIAL)
def test_initial_conditions(sentence: str, part: str, formula: str) -> None:
    assert only(sentence) == (part, formula)


def test_starts_with_false_covers_every_sensor_and_no_region() -> None:
    spec = compile_body("Environment starts with false\nRobot starts with false").lowered
    (env,) = spec.env_init
    (sys,) = spec.sys_init
    assert sorted(name for name, _ in gr1.atoms(env.formula)) == ["fire", "person"]
    assert sorted(name for name, _ in gr1.atoms(sys.formula)) == ["carrying", "pick_up", "radio"]


def test_environment_starts_with_false_without_sensors_is_true() -> None:
    header = "map: house.map.yaml\nactions: [radio]\ndialect: classic\n---\n"
    spec = compile_body("Environment starts with false\nDo radio", header=header).lowered
    assert [c.formula for c in spec.env_init] == [gr1.TRUE]


# ---------------------------------------------------------------- safety and liveness

SAFETY = [
    ("Always not porch", "sys_safety", "!porch'"),
    ("Always do radio", "sys_safety", "radio'"),
    ("Do radio", "sys_safety", "radio'"),
    ("Do not porch", "sys_safety", "!porch'"),
    ("Always porch or living", "sys_safety", "porch' | living'"),
    ("Always carrying implies not radio", "sys_safety", "carrying' -> !radio'"),
    ("Always sense not fire", "env_safety", "!fire'"),
    ("Sense not fire and not person", "env_safety", "!fire' & !person'"),
    ("Always not (fire and person)", "env_safety", "!(fire' & person')"),
    ("Do not person", "env_safety", "!person'"),
    ("Always fire implies person", "env_safety", "fire' -> person'"),
]

LIVENESS = [
    ("Visit porch", "sys_liveness", "porch"),
    ("Go to kitchen", "sys_liveness", "kitchen"),
    ("Infinitely often radio", "sys_liveness", "radio"),
    ("Infinitely often do not radio", "sys_liveness", "!radio"),
    ("Infinitely often sense fire", "env_liveness", "fire"),
    ("Infinitely often sense not fire", "env_liveness", "!fire"),
    ("Infinitely often fire", "env_liveness", "fire"),
    ("Infinitely often (you were in living or you were in kitchen)", "sys_liveness", "living | kitchen"),
    ("Infinitely often (you are in living or you are in kitchen)", "sys_liveness", "living | kitchen"),
    ("Visit porch or kitchen", "sys_liveness", "porch | kitchen"),
    # LTLMoP tolerates mixed liveness (ERROR(5) is commented out): the first proposition decides.
    ("Infinitely often fire or radio", "env_liveness", "fire | radio"),
    ("Infinitely often radio or fire", "sys_liveness", "radio | fire"),
]


@pytest.mark.parametrize(("sentence", "part", "formula"), SAFETY)
def test_safety_reads_every_proposition_at_the_next_step(sentence: str, part: str, formula: str) -> None:
    assert only(sentence) == (part, formula)


@pytest.mark.parametrize(("sentence", "part", "formula"), LIVENESS)
def test_liveness_never_reads_the_next_step(sentence: str, part: str, formula: str) -> None:
    assert only(sentence) == (part, formula)


def test_safety_next_sits_on_each_atom() -> None:
    (conjunct,) = compile_body("Always not (porch and radio)").lowered.sys_safety
    porch, radio = gr1.Next(gr1.Var("porch")), gr1.Next(gr1.Var("radio"))
    assert conjunct.formula == gr1.Not(gr1.And((porch, radio)))


# ---------------------------------------------------------------- go to ... and stay there, stay there

STAY = [
    ("Go to porch and stay there", {"sys_safety": ["porch -> STAY"], "sys_liveness": ["porch"]}),
    ("Visit kitchen and stay there", {"sys_safety": ["kitchen -> STAY"], "sys_liveness": ["kitchen"]}),
    ("Go to porch and stay", {"sys_safety": ["porch -> STAY"], "sys_liveness": ["porch"]}),
    (
        "If you are sensing fire then go to porch and stay there",
        {"sys_safety": ["fire -> porch -> STAY"], "sys_liveness": ["fire -> porch"]},
    ),
    (
        "If you are activating carrying then go to porch and stay there",
        {"sys_safety": ["carrying -> porch -> STAY"], "sys_liveness": ["carrying -> porch"]},
    ),
    ("Stay there", {"sys_safety": ["STAY"]}),
    ("If you are sensing fire then stay there", {"sys_safety": ["fire' -> STAY"]}),
    ("If you sensed fire then stay", {"sys_safety": ["fire -> STAY"]}),
    ("Stay there unless you are sensing fire", {"sys_safety": ["STAY | fire'"]}),
    ("Stay there if and only if you are sensing fire", {"sys_safety": ["fire' <-> STAY"]}),
    (
        "Go to porch or kitchen and stay there",
        {"sys_safety": ["porch | kitchen -> STAY"], "sys_liveness": ["porch | kitchen"]},
    ),
    (
        "Go to porch and stay there unless you are sensing fire",
        {"sys_safety": ["(porch -> STAY) | fire"], "sys_liveness": ["porch | fire"]},
    ),
]


@pytest.mark.parametrize(("sentence", "expected"), STAY)
def test_stay_there(sentence: str, expected: dict[str, list[str]]) -> None:
    found = {part: texts for part, texts in lowered(sentence).items() if texts}
    assert found == expected


def test_stay_there_expands_to_every_one_hot_variable_keeping_its_value() -> None:
    spec = compile_body("If you are sensing fire then stay there", encoding="one-hot", full=True).spec
    sentence = [c for c in spec.sys_safety if c.provenance.origin == "sentence"]
    assert [gr1.show(c.formula) for c in sentence] == [
        "fire' -> (porch' <-> porch) & (living' <-> living) & (kitchen' <-> kitchen)"
    ]


def test_stay_there_expands_to_every_bit_keeping_its_value() -> None:
    spec = compile_body("Go to kitchen and stay there", full=True).spec
    sentence = [c for c in spec.sys_safety if c.provenance.origin == "sentence"]
    # kitchen is region 2 of 3: code 10 with bit0 the most significant bit.
    assert [gr1.show(c.formula) for c in sentence] == ["bit0 & !bit1 -> (bit0' <-> bit0) & (bit1' <-> bit1)"]
    assert [gr1.show(c.formula) for c in spec.sys_liveness] == ["bit0 & !bit1"]


def test_go_to_and_stay_there_is_not_allowed_with_if_and_only_if() -> None:
    error = one_error("Go to porch and stay there if and only if you are sensing fire")
    assert error.code == "iff-stay"


def test_go_to_a_sensor_and_stay_there_is_an_error() -> None:
    assert errors("Go to person and stay there")


# ---------------------------------------------------------------- conditionals

CONDITIONALS = [
    ("If you are sensing fire then do not living", "sys_safety", "fire' -> !living'"),
    ("If you were in porch then do not person", "env_safety", "porch -> !person'"),
    ("If you are sensing fire then sense not person", "env_safety", "fire' -> !person'"),
    ("If you are not activating radio then visit kitchen", "sys_liveness", "!radio -> kitchen"),
    ("If you sensed person then go to living", "sys_liveness", "person -> living"),
    ("If you were in porch then infinitely often sense fire", "env_liveness", "porch -> fire"),
    ("If fire then do radio", "sys_safety", "fire -> radio'"),
    ("If you are sensing fire, then do radio", "sys_safety", "fire' -> radio'"),
    ("If you are sensing fire then always do radio", "sys_safety", "fire' -> radio'"),
    ("Always not living unless you are sensing person", "sys_safety", "!living' | person'"),
    ("Do radio unless you are sensing fire", "sys_safety", "radio' | fire'"),
    ("Visit porch unless you are sensing fire", "sys_liveness", "porch | fire"),
    ("Sense not person unless you were in porch", "env_safety", "!person' | porch"),
    ("Do radio if and only if you are sensing person", "sys_safety", "person' <-> radio'"),
    ("Visit porch if and only if you are sensing fire", "sys_liveness", "fire <-> porch"),
    ("Sense fire if and only if you were activating radio", "env_safety", "radio <-> fire'"),
    # the condition of 'unless' / 'if and only if' comes after the requirement, and starts with no tense
    ("Do radio unless fire", "sys_safety", "radio' | fire"),
    ("Do radio if and only if fire", "sys_safety", "fire <-> radio'"),
    ("If you were activating radio then infinitely often sense fire", "env_liveness", "radio -> fire"),
]


@pytest.mark.parametrize(("sentence", "part", "formula"), CONDITIONALS)
def test_conditionals(sentence: str, part: str, formula: str) -> None:
    assert only(sentence) == (part, formula)


def test_if_then_builds_the_implication_with_next_on_atoms() -> None:
    (conjunct,) = compile_body("If you are sensing fire then do not living").lowered.sys_safety
    fire, living = gr1.Next(gr1.Var("fire")), gr1.Next(gr1.Var("living"))
    assert conjunct.formula == gr1.Implies(fire, gr1.Not(living))


# ---------------------------------------------------------------- condition phrases and tense

# (condition, formula of "If <condition> then do pick_up")
PHRASES = [
    # region, present: next in a safety
    ("you are in porch", "porch' -> pick_up'"),
    ("the robot is in porch", "porch' -> pick_up'"),
    ("it is in porch", "porch' -> pick_up'"),
    ("the robot is not in porch", "!porch' -> pick_up'"),
    ("you are not in porch", "!porch' -> pick_up'"),
    ("is in porch", "porch' -> pick_up'"),
    ("are in porch", "porch' -> pick_up'"),
    # region, past: now
    ("was in porch", "porch -> pick_up'"),
    ("you were in porch", "porch -> pick_up'"),
    ("the robot was in porch", "porch -> pick_up'"),
    ("it was not in porch", "!porch -> pick_up'"),
    ("you were not in porch", "!porch -> pick_up'"),
    # sensor, present
    ("you are sensing fire", "fire' -> pick_up'"),
    ("the robot is sensing fire", "fire' -> pick_up'"),
    ("it is not sensing fire", "!fire' -> pick_up'"),
    ("you are not sensing fire", "!fire' -> pick_up'"),
    # sensor, past
    ("you sensed fire", "fire -> pick_up'"),
    ("the robot sensed fire", "fire -> pick_up'"),
    ("sensed fire", "fire -> pick_up'"),
    ("you did not sense fire", "!fire -> pick_up'"),
    ("the robot did not sense fire", "!fire -> pick_up'"),
    ("you were sensing fire", "fire -> pick_up'"),
    ("you were not sensing fire", "!fire -> pick_up'"),
    # action, present
    ("you are activating radio", "radio' -> pick_up'"),
    ("the robot is activating carrying", "carrying' -> pick_up'"),
    ("it is not activating radio", "!radio' -> pick_up'"),
    ("you are not activating radio", "!radio' -> pick_up'"),
    # action, past
    ("you activated radio", "radio -> pick_up'"),
    ("activated radio", "radio -> pick_up'"),
    ("did not sense fire", "!fire -> pick_up'"),
    ("the robot activated radio", "radio -> pick_up'"),
    ("you did not activate radio", "!radio -> pick_up'"),
    ("the robot did not activate radio", "!radio -> pick_up'"),
    ("you were activating radio", "radio -> pick_up'"),
    ("you were not activating radio", "!radio -> pick_up'"),
    # no phrase: the current step
    ("fire", "fire -> pick_up'"),
    ("not porch", "!porch -> pick_up'"),
]


@pytest.mark.parametrize(("condition", "formula"), PHRASES)
def test_condition_phrase_tense_in_a_safety(condition: str, formula: str) -> None:
    assert only(f"If {condition} then do pick_up") == ("sys_safety", formula)


@pytest.mark.parametrize(("condition", "formula"), PHRASES)
def test_condition_phrase_in_a_liveness_never_reads_next(condition: str, formula: str) -> None:
    expected = formula.replace("'", "").replace(" -> pick_up", " -> kitchen")
    assert only(f"If {condition} then visit kitchen") == ("sys_liveness", expected)


STICKY_TENSE = [
    # a bare name takes the tense of the phrase before it
    ("If you are sensing fire and person then do radio", "fire' & person' -> radio'"),
    ("If you sensed fire and person then do radio", "fire & person -> radio'"),
    ("If you are sensing fire and not person then do radio", "fire' & !person' -> radio'"),
    ("If you were in porch and you are sensing fire then do radio", "porch & fire' -> radio'"),
    ("If you are sensing fire and you were in porch then do radio", "fire' & porch -> radio'"),
    ("If fire and you are sensing person then do radio", "fire & person' -> radio'"),
    ("If you were in porch and (fire or person) then do radio", "porch & (fire | person) -> radio'"),
    ("If you are in porch or you are in living then do radio", "porch' | living' -> radio'"),
    (
        "If you are sensing fire and you are in porch or you are in kitchen then do radio",
        "fire' & porch' | kitchen' -> radio'",
    ),
]


@pytest.mark.parametrize(("sentence", "formula"), STICKY_TENSE)
def test_bare_names_take_the_tense_of_the_phrase_before_them(sentence: str, formula: str) -> None:
    assert only(sentence) == ("sys_safety", formula)


# LTLMoP's parseCond splits the condition at each phrase; the text up to the next phrase (minus a
# trailing and/or) is one parenthesized sub-condition, and a negated phrase negates all of it.
def test_negated_phrase_negates_its_whole_sub_condition() -> None:
    assert only("If you are not sensing fire or person then do radio") == (
        "sys_safety",
        "!(fire' | person') -> radio'",
    )


def test_negated_phrase_negates_a_conjunction() -> None:
    assert only("If you are not sensing fire and person then do radio") == (
        "sys_safety",
        "!(fire' & person') -> radio'",
    )


def test_phrase_groups_the_text_up_to_the_next_phrase() -> None:
    assert only("If you are sensing fire or person and you were in porch then do radio") == (
        "sys_safety",
        "(fire' | person') & porch -> radio'",
    )


def test_a_phrase_governs_a_disjunction_of_regions() -> None:
    assert only("If you are sensing fire and you are in porch or living or kitchen then do radio") == (
        "sys_safety",
        "fire' & (porch' | living' | kitchen') -> radio'",
    )


def test_a_negated_phrase_in_a_goal_negates_the_conjunction() -> None:
    sentence = (
        "If you are activating radio and you are not activating carrying and pick_up then visit kitchen"
    )
    assert only(sentence) == ("sys_liveness", "radio & !(carrying & pick_up) -> kitchen")


def test_not_after_a_phrase() -> None:
    assert only("If you are sensing not fire then do radio") == ("sys_safety", "!fire' -> radio'")


# Patterns from LTLMoP's example specs (hide-and-seek, robot waiter, taxi), restated in the house.
USAGE = [
    (
        "If you were activating start of carrying then stay there",
        "sys_safety",
        "!carrying & carrying' -> STAY",
    ),
    (
        "Do radio if and only if you were not activating pick_up and you are activating pick_up",
        "sys_safety",
        "!pick_up & pick_up' <-> radio'",
    ),
    (
        "If you were activating carrying and you are not activating carrying and you were activating radio "
        "then do not radio",
        "sys_safety",
        "carrying & !carrying' & radio -> !radio'",
    ),
    (
        "Do pick_up if and only if you are not activating carrying and you are in (porch or kitchen)",
        "sys_safety",
        "!carrying' & (porch' | kitchen') <-> pick_up'",
    ),
    (
        "If you were in porch or living or kitchen then do not person",
        "env_safety",
        "porch | living | kitchen -> !person'",
    ),
    (
        "If you activated carrying and you are not in porch then do carrying",
        "sys_safety",
        "carrying & !porch' -> carrying'",
    ),
    ("robot starts with false", "sys_init", "!radio & !pick_up & !carrying"),
    ("infinitely often person", "env_liveness", "person"),
]


@pytest.mark.parametrize(("sentence", "part", "formula"), USAGE)
def test_usage_patterns_of_ltlmop_examples(sentence: str, part: str, formula: str) -> None:
    assert only(sentence) == (part, formula)


def test_set_reset_with_nested_parentheses() -> None:
    sentence = "carrying is set on ((radio and fire) or (not radio and person)) and reset on (radio and fire)"
    assert lowered(sentence)["sys_safety"] == [
        "(radio & fire' | !radio & person') & !(radio & fire') -> carrying'",
        "radio & fire' -> !carrying'",
        "carrying & !(radio & fire') -> carrying'",
        "!carrying & !(radio & fire' | !radio & person') -> !carrying'",
    ]


# Sentences LTLMoP accepts (its parser deletes commas and, in its original regexes, every safety keyword)
@pytest.mark.parametrize(
    ("sentence", "expected"),
    [
        ("If you were in porch then do not sense person", {"env_safety": ["porch -> !person'"]}),
        ("Do radio, unless you are sensing fire", {"sys_safety": ["radio' | fire'"]}),
        ("Go to porch, and stay there", {"sys_safety": ["porch -> STAY"], "sys_liveness": ["porch"]}),
        (
            "carrying is set on pick_up, and reset on radio",
            {
                "sys_safety": [
                    "pick_up & !radio -> carrying'",
                    "radio -> !carrying'",
                    "carrying & !radio -> carrying'",
                    "!carrying & !pick_up -> !carrying'",
                ]
            },
        ),
    ],
)
def test_sentences_ltlmop_accepts(sentence: str, expected: dict[str, list[str]]) -> None:
    found = {part: texts for part, texts in lowered(sentence).items() if texts}
    assert found == expected


# ---------------------------------------------------------------- the environment safety rule


def test_env_safety_reads_robot_propositions_now() -> None:
    assert only("If you were in porch then do not person") == ("env_safety", "porch -> !person'")
    assert warnings("If you were in porch then do not person") == []


@pytest.mark.parametrize(
    ("sentence", "formula", "name"),
    [
        ("If you are in porch then do not person", "porch -> !person'", "porch"),
        ("If you are activating radio then sense fire", "radio -> fire'", "radio"),
        ("If you are sensing fire and radio then do not person", "fire' & radio -> !person'", "radio"),
    ],
)
def test_env_safety_present_tense_robot_name_warns_and_stays_now(
    sentence: str, formula: str, name: str
) -> None:
    assert only(sentence) == ("env_safety", formula)
    (warning,) = warnings(sentence)
    assert warning.code == "env-reads-robot-now"
    assert marked(warning) == name
    assert warning.hint is not None and "past tense" in warning.hint


def test_sys_safety_present_tense_robot_name_reads_next_without_warning() -> None:
    assert only("If you are in porch then do radio") == ("sys_safety", "porch' -> radio'")
    assert warnings("If you are in porch then do radio") == []


# ---------------------------------------------------------------- the bucket rule


@pytest.mark.parametrize(
    ("sentence", "part"),
    [
        ("Always not (fire and person)", "env_safety"),  # first proposition a sensor
        ("Do not person", "env_safety"),  # 'do' does not force the robot
        (
            "If you were in porch then do not person",
            "env_safety",
        ),  # the requirement decides, not the condition
        ("If you are sensing fire then do radio", "sys_safety"),
        ("Always not (radio and fire)", "sys_safety"),  # LTLMoP: ERROR(3); GR(1) allows it, we accept
        ("Infinitely often fire", "env_liveness"),
        ("If you sensed fire then visit porch", "sys_liveness"),
        ("If you were in porch then infinitely often sense fire", "env_liveness"),
        ("Infinitely often sense fire", "env_liveness"),
        ("Always sense fire", "env_safety"),
    ],
)
def test_the_first_proposition_of_the_requirement_decides_the_player(sentence: str, part: str) -> None:
    assert only(sentence)[0] == part


def test_visit_a_sensor_is_an_environment_goal() -> None:
    assert only("Visit person") == ("env_liveness", "person")


def test_infinitely_often_do_a_sensor_is_an_environment_goal() -> None:
    assert only("Infinitely often do person") == ("env_liveness", "person")


def test_infinitely_often_sense_a_robot_proposition_is_a_system_goal() -> None:
    assert only("Infinitely often sense radio") == ("sys_liveness", "radio")


def test_sense_a_robot_proposition_is_a_system_safety() -> None:
    assert only("Sense radio") == ("sys_safety", "radio'")


# ---------------------------------------------------------------- edges


@pytest.mark.parametrize(
    ("sentence", "part", "formula"),
    [
        ("If start of fire then do radio", "sys_safety", "!fire & fire' -> radio'"),
        ("If beginning of fire then do radio", "sys_safety", "!fire & fire' -> radio'"),
        ("If end of fire then do radio", "sys_safety", "fire & !fire' -> radio'"),
        ("If start of radio then do pick_up", "sys_safety", "!radio & radio' -> pick_up'"),
        ("If end of porch then do radio", "sys_safety", "porch & !porch' -> radio'"),
        ("If start of fire then sense person", "env_safety", "!fire & fire' -> person'"),
        (
            "If start of fire and you are sensing person then do radio",
            "sys_safety",
            "!fire & fire' & person' -> radio'",
        ),
        (
            "If start of fire or end of fire then do radio",
            "sys_safety",
            "!fire & fire' | fire & !fire' -> radio'",
        ),
    ],
)
def test_edges(sentence: str, part: str, formula: str) -> None:
    assert only(sentence) == (part, formula)


@pytest.mark.parametrize(
    "sentence",
    [
        "If start of fire then visit porch",
        "If end of radio then go to kitchen",
        "Visit porch unless start of fire",
    ],
)
def test_edge_in_a_liveness_is_an_error(sentence: str) -> None:
    error = one_error(sentence)
    assert error.code == "edge-outside-safety"
    assert re.fullmatch(r"(start|end) of \w+", marked(error))


def test_edge_on_a_robot_proposition_in_an_env_safety_is_an_error() -> None:
    error = one_error("If start of radio then do not person")
    assert error.code == "edge-in-env"
    assert marked(error) == "start of radio"


# ---------------------------------------------------------------- set / reset and toggle


def test_set_reset_reads_robot_names_now() -> None:
    assert lowered("carrying is set on pick_up and reset on radio")["sys_safety"] == [
        "pick_up & !radio -> carrying'",
        "radio -> !carrying'",
        "carrying & !radio -> carrying'",
        "!carrying & !pick_up -> !carrying'",
    ]


def test_set_reset_reads_bare_sensors_next() -> None:
    assert lowered("carrying is set on fire and reset on person")["sys_safety"] == [
        "fire' & !person' -> carrying'",
        "person' -> !carrying'",
        "carrying & !person' -> carrying'",
        "!carrying & !fire' -> !carrying'",
    ]


def test_set_reset_mixes_the_two_and_regions_stay_now() -> None:
    assert lowered("radio is set on fire and porch and reset on kitchen or person")["sys_safety"] == [
        "fire' & porch & !(kitchen | person') -> radio'",
        "kitchen | person' -> !radio'",
        "radio & !(kitchen | person') -> radio'",
        "!radio & !(fire' & porch) -> !radio'",
    ]


def test_phrases_inside_set_and_reset_follow_the_condition_tense() -> None:
    assert lowered("carrying is set on you are in porch and reset on you were in kitchen")["sys_safety"] == [
        "porch' & !kitchen -> carrying'",
        "kitchen -> !carrying'",
        "carrying & !kitchen -> carrying'",
        "!carrying & !porch' -> !carrying'",
    ]


def test_reset_on_false_latches() -> None:
    conjuncts = compile_body("carrying is set on pick_up and reset on false").lowered.sys_safety
    x, on = gr1.Var("carrying"), gr1.Var("pick_up")
    assert [c.formula for c in conjuncts] == [
        gr1.Implies(on, gr1.Next(x)),
        gr1.Implies(gr1.FALSE, gr1.Not(gr1.Next(x))),
        gr1.Implies(x, gr1.Next(x)),
        gr1.Implies(gr1.And((gr1.Not(x), gr1.Not(on))), gr1.Not(gr1.Next(x))),
    ]


TOGGLES = [
    ("carrying is toggled on fire", "fire", "fire"),
    ("carrying is toggled when fire", "fire", "fire"),
    ("carrying is toggled when you are sensing fire", "fire'", "fire'"),
    ("carrying is toggled on you sensed fire", "fire", "fire"),
    ("carrying is toggled on start of fire", "!fire & fire'", "(!fire & fire')"),
    (
        "carrying is toggled on start of fire or end of fire",
        "(!fire & fire' | fire & !fire')",
        "(!fire & fire' | fire & !fire')",
    ),
]


@pytest.mark.parametrize(("sentence", "trigger", "negated"), TOGGLES)
def test_toggle(sentence: str, trigger: str, negated: str) -> None:
    """`X is toggled on T`: flip when T holds now, keep otherwise (T read with the condition tense)."""
    assert lowered(sentence)["sys_safety"] == [
        f"carrying & {trigger} -> !carrying'",
        f"!carrying & {trigger} -> carrying'",
        f"carrying & !{negated} -> carrying'",
        f"!carrying & !{negated} -> !carrying'",
    ]


@pytest.mark.parametrize(
    ("sentence", "name", "kind"),
    [
        ("fire is set on radio and reset on pick_up", "fire", "a sensor"),
        ("person is toggled on fire", "person", "a sensor"),
        ("porch is set on fire and reset on person", "porch", "a region"),
    ],
)
def test_only_a_robot_proposition_can_be_set_or_toggled(sentence: str, name: str, kind: str) -> None:
    error = one_error(sentence)
    assert error.code == "wrong-kind"
    assert marked(error) == name
    assert error.message.startswith(f"'{name}' is {kind}")
    assert "only an action or a custom proposition" in error.message


def test_unknown_set_target_is_an_unknown_name() -> None:
    error = one_error("carying is set on fire and reset on person")
    assert (error.code, marked(error), error.hint) == ("unknown-name", "carying", "did you mean 'carrying'?")


# ---------------------------------------------------------------- connectives and parentheses

CONNECTIVES = [
    ("Always porch or living and not radio", "porch' | living' & !radio'"),
    ("Always (porch or living) and radio", "(porch' | living') & radio'"),
    ("Always not porch or radio", "!porch' | radio'"),
    ("Always not (porch or radio)", "!(porch' | radio')"),
    ("Always porch implies radio implies pick_up", "porch' -> radio' -> pick_up'"),
    ("Always (porch implies radio) implies pick_up", "(porch' -> radio') -> pick_up'"),
    ("Always porch iff radio", "porch' <-> radio'"),
    ("Always porch or living implies radio iff pick_up", "porch' | living' -> radio' <-> pick_up'"),
    ("Always porch & radio | pick_up", "porch' & radio' | pick_up'"),
    ("Always !porch -> radio", "!porch' -> radio'"),
    ("Always porch <-> !radio", "porch' <-> !radio'"),
    ("Always ((porch))", "porch'"),
    ("Always true", "true"),
    ("Always not false", "!false"),
    ("Always not not porch", "!!porch'"),
]


@pytest.mark.parametrize(("sentence", "formula"), CONNECTIVES)
def test_connectives_and_precedence(sentence: str, formula: str) -> None:
    assert only(sentence) == ("sys_safety", formula)


# ---------------------------------------------------------------- comments, periods, lines, case


@pytest.mark.parametrize(
    "body",
    [
        "Always not porch",
        "Always not porch.",
        "Always not porch .",
        "Always not porch # the porch is wet",
        "Always not porch. # the porch is wet",
        "# first a comment\nAlways not porch",
        "Always not porch\n# a comment after",
        "\n\nAlways not porch\n\n",
        "   # indented comment\nAlways not porch",
        "Always not porch\r",
        "Always\n  not\n  porch",
        "Always\n\tnot porch",
        "Always not # not a comment ending the sentence\n  porch",
    ],
)
def test_comments_periods_and_continuation_lines(body: str) -> None:
    assert only(body) == ("sys_safety", "!porch'")


def test_a_continued_sentence_is_one_sentence() -> None:
    spec = compile_body("If you are sensing fire\n    then do not living\nVisit porch").lowered
    assert [s.text for s in spec.sentences] == ["If you are sensing fire then do not living", "Visit porch"]
    assert [gr1.show(c.formula) for c in spec.sys_safety] == ["fire' -> !living'"]


@pytest.mark.parametrize(
    ("sentence", "part", "formula"),
    [
        ("ALWAYS NOT porch", "sys_safety", "!porch'"),
        ("IF You Are Sensing fire THEN Do radio", "sys_safety", "fire' -> radio'"),
        ("if YOU WERE IN porch then DO NOT person", "env_safety", "porch -> !person'"),
        ("VISIT porch", "sys_liveness", "porch"),
        ("Go To porch", "sys_liveness", "porch"),
        ("INFINITELY OFTEN SENSE fire", "env_liveness", "fire"),
        ("ENVIRONMENT STARTS WITH TRUE", "env_init", "person & fire"),
        ("ROBOT STARTS IN porch WITH FALSE", "sys_init", "porch & !radio & !pick_up & !carrying"),
        ("Do radio IF AND ONLY IF you are sensing person", "sys_safety", "person' <-> radio'"),
        ("Do radio UNLESS you are sensing person", "sys_safety", "radio' | person'"),
        ("If START OF fire then do radio", "sys_safety", "!fire & fire' -> radio'"),
        ("Always porch OR living AND NOT radio", "sys_safety", "porch' | living' & !radio'"),
        ("If you are sensing fire then STAY THERE", "sys_safety", "fire' -> STAY"),
    ],
)
def test_keywords_are_case_insensitive(sentence: str, part: str, formula: str) -> None:
    assert only(sentence) == (part, formula)


def test_case_insensitive_set_and_toggle() -> None:
    assert lowered("carrying IS SET ON pick_up AND RESET ON radio") == lowered(
        "carrying is set on pick_up and reset on radio"
    )
    assert lowered("carrying Is Toggled When fire") == lowered("carrying is toggled when fire")


def test_names_are_case_sensitive() -> None:
    error = one_error("Always not Porch")
    assert (error.code, marked(error), error.hint) == ("unknown-name", "Porch", "did you mean 'porch'?")


# ---------------------------------------------------------------- names that begin with keywords

PREFIX_MAP = "".join(
    f"  - name: {name}\n    points: [[{i}, 0], [{i + 1}, 0], [{i + 1}, 1], [{i}, 1]]\n"
    for i, name in enumerate(("dock", "island", "inbox", "ending"))
)
PREFIX_HEADER = """map: prefix.map.yaml
sensors: [doors, override, tonight, starting]
actions: [android, always_on, visitor, iffy, notify, orbit]
customs: [withdrawn, staying, sensed_it, is_in]
dialect: classic
---
"""
PREFIX_SENTENCES = [
    ("Do android", "sys_safety", "android'"),
    ("Visit dock", "sys_liveness", "dock"),
    ("Go to island", "sys_liveness", "island"),
    ("If you are in inbox then do android", "sys_safety", "inbox' -> android'"),
    ("Always not island", "sys_safety", "!island'"),
    ("If doors then do not android", "sys_safety", "doors -> !android'"),
    (
        "If you are sensing override or tonight then visit island",
        "sys_liveness",
        "override | tonight -> island",
    ),
    ("Always do always_on", "sys_safety", "always_on'"),
    ("Visit visitor", "sys_liveness", "visitor"),
    ("If iffy then do notify", "sys_safety", "iffy -> notify'"),
    ("Always orbit or android", "sys_safety", "orbit' | android'"),
    ("Infinitely often sense doors", "env_liveness", "doors"),
    ("If you were in island then do not override", "env_safety", "island -> !override'"),
    ("Robot starts in dock with android", "sys_init", "dock & android"),
    ("Environment starts with doors and not tonight", "env_init", "doors & !tonight"),
    ("Visit dock unless you are sensing override", "sys_liveness", "dock | override"),
    ("Visit ending", "sys_liveness", "ending"),
    ("If starting then do withdrawn", "sys_safety", "starting -> withdrawn'"),
    ("Always staying or sensed_it or is_in", "sys_safety", "staying' | sensed_it' | is_in'"),
    ("Do notify if and only if you are sensing doors", "sys_safety", "doors' <-> notify'"),
]


@pytest.mark.parametrize(("sentence", "part", "formula"), PREFIX_SENTENCES)
def test_names_that_begin_with_keywords(sentence: str, part: str, formula: str) -> None:
    compilation = compile_source(
        Source("prefix.spec", PREFIX_HEADER + sentence + "\n"),
        lambda _path: "regions:\n" + PREFIX_MAP,
        stop_after="lower_to_gr1",
    )
    found = [(p, text) for p, texts in parts_of(compilation.lowered).items() for text in texts]
    assert found == [(part, formula)]


def test_set_and_toggle_targets_that_begin_with_keywords() -> None:
    body = "android is set on doors and reset on tonight\niffy is toggled on override\n"
    compilation = compile_source(
        Source("prefix.spec", PREFIX_HEADER + body),
        lambda _path: "regions:\n" + PREFIX_MAP,
        stop_after="lower_to_gr1",
    )
    assert parts_of(compilation.lowered)["sys_safety"] == [
        "doors' & !tonight' -> android'",
        "tonight' -> !android'",
        "android & !tonight' -> android'",
        "!android & !doors' -> !android'",
        "iffy & override -> !iffy'",
        "!iffy & override -> iffy'",
        "iffy & !override -> iffy'",
        "!iffy & !override -> !iffy'",
    ]


# ---------------------------------------------------------------- diagnostics for misuse


@pytest.mark.parametrize(
    ("sentence", "name", "message"),
    [
        (
            "If you are sensing porch then do radio",
            "porch",
            "'porch' is a region; 'you are sensing' takes a sensor",
        ),
        ("If you were sensing radio then do pick_up", "radio", "'radio' is a"),
        ("If you are in fire then do radio", "fire", "'fire' is a sensor; 'you are in' takes a region"),
        (
            "If you activated person then do radio",
            "person",
            "'person' is a sensor; 'you are activating' takes a",
        ),
        ("Robot starts in radio", "radio", "'radio' is a"),
        (
            "Robot starts in porch with living",
            "living",
            "'living' is a region; 'Robot starts with' takes actions",
        ),
        ("Robot starts with fire", "fire", "'fire' is a sensor; 'Robot starts with' takes actions"),
        ("Environment starts with radio", "radio", "'radio' is a"),
        (
            "Environment starts with porch",
            "porch",
            "'porch' is a region; 'Environment starts with' takes sensors",
        ),
    ],
)
def test_wrong_kind(sentence: str, name: str, message: str) -> None:
    error = one_error(sentence)
    assert error.code == "wrong-kind"
    assert marked(error) == name
    assert error.message.startswith(message)


def test_a_phrase_checks_the_kind_of_its_first_name_only() -> None:
    # As LTLMoP (its iRobotCreate example writes "you are sensing (abort and confirmationmode)" with a
    # custom inside): the phrase fixes the kind of the name after it; the rest of its scope takes its tense.
    assert lowered("If you are sensing (fire and carrying) then stay there")["sys_safety"] == [
        "fire' & carrying' -> STAY"
    ]
    error = one_error("If you are sensing (carrying and fire) then stay there")
    assert (error.code, marked(error)) == ("wrong-kind", "carrying")


def test_wrong_kind_message_uses_the_right_article() -> None:
    error = one_error("If you are in radio then do pick_up")
    assert error.message.startswith("'radio' is an action;")


@pytest.mark.parametrize(
    ("sentence", "name", "hint"),
    [
        ("Visit kitchn", "kitchn", "did you mean 'kitchen'?"),
        ("If you are sensing fier then do radio", "fier", "did you mean 'fire'?"),
        ("If you were in porhc then do radio", "porhc", "did you mean 'porch'?"),
        ("Do raido", "raido", "did you mean 'radio'?"),
        ("Robot starts with carying", "carying", "did you mean 'carrying'?"),
        ("If start of fier then do radio", "fier", "did you mean 'fire'?"),
    ],
)
def test_unknown_name_with_did_you_mean(sentence: str, name: str, hint: str) -> None:
    error = one_error(sentence)
    assert (error.code, marked(error), error.hint) == ("unknown-name", name, hint)


def test_unknown_name_far_from_everything_says_where_to_declare() -> None:
    error = one_error("Visit zzzzqqq")
    assert error.code == "unknown-name"
    assert error.hint is not None and "declare it" in error.hint


def test_mixed_env_safety_is_an_error_at_the_robot_name() -> None:
    found = errors("Always not (fire and radio)")
    assert [(e.code, marked(e)) for e in found] == [("mixed-safety", "radio")]


def test_three_broken_sentences_give_three_errors() -> None:
    body = "If you are sensing fire do radio\nVisit porch and\nAlways radio radio\nVisit kitchen"
    found = errors(body)
    assert [e.code for e in found] == ["syntax-error"] * 3
    assert [e.source.line_col(e.span.start)[0] for e in found if e.source and e.span] == [8, 9, 10]


def test_three_misnamed_sentences_give_three_errors() -> None:
    found = errors("Visit kitchn\nIf you are sensing porch then do radio\nRobot starts in radio")
    assert [e.code for e in found] == ["unknown-name", "wrong-kind", "wrong-kind"]


def test_diagnostics_are_in_source_order_with_lines() -> None:
    found = errors("Visit kitchn\nDo raido")
    assert [(e.source.line_col(e.span.start) if e.source and e.span else None) for e in found] == [
        (8, 7),
        (9, 4),
    ]


def test_unused_declarations_warn() -> None:
    found = [d for d in diagnostics_of("Visit porch") if d.code == "unused-name"]
    assert sorted(marked(d) for d in found) == ["carrying", "fire", "person", "pick_up", "radio"]


# ---------------------------------------------------------------- invariants over every table

ALL_SENTENCES = (
    [sentence for sentence, _, _ in INITIAL + SAFETY + LIVENESS + CONDITIONALS]
    + [sentence for sentence, _ in STAY + STICKY_TENSE]
    + [f"If {condition} then do pick_up" for condition, _ in PHRASES]
    + [sentence for sentence, _, _ in TOGGLES]
)


def test_initial_and_liveness_parts_never_read_next() -> None:
    spec = compile_body("\n".join(ALL_SENTENCES)).lowered
    for part in ("env_init", "sys_init", "env_liveness", "sys_liveness"):
        for conjunct in spec.part(part):
            assert lowered_gr1.next_depth(conjunct.formula) == 0, (part, lowered_gr1.show(conjunct.formula))
    for part in ("env_safety", "sys_safety"):
        for conjunct in spec.part(part):
            assert lowered_gr1.next_depth(conjunct.formula) <= 1, (part, lowered_gr1.show(conjunct.formula))


def test_env_safety_primes_only_sensors() -> None:
    spec = compile_body("\n".join(ALL_SENTENCES)).lowered
    primed = {
        name for conjunct in spec.env_safety for name, is_primed in gr1.atoms(conjunct.formula) if is_primed
    }
    assert primed <= {"person", "fire"}


@pytest.mark.parametrize("encoding", ["binary", "one-hot"])
def test_every_sentence_survives_the_whole_pipeline(encoding: str) -> None:
    compilation = compile_body("\n".join(ALL_SENTENCES), encoding=encoding, full=True)
    assert [name for name, _ in compilation.dumps][-1] == "validate_gr1"
    assert not [d for d in compilation.diagnostics if d.severity == "error"]


def test_each_conjunct_points_back_to_its_sentence() -> None:
    body = (
        "Visit porch\nIf you are sensing fire\n  then do radio\ncarrying is set on pick_up and reset on radio"
    )
    compilation = compile_body(body)
    text = compilation.unit.source.text
    seen = []
    for part in gr1.PARTS:
        for conjunct in compilation.lowered.part(part):
            provenance = conjunct.provenance
            assert provenance.origin == "sentence" and provenance.span is not None
            seen.append((provenance.sentence, text[provenance.span.start : provenance.span.end]))
    assert sorted(set(seen)) == [
        (0, "Visit porch"),
        (1, "If you are sensing fire\n  then do radio"),
        (2, "carrying is set on pick_up and reset on radio"),
    ]


def test_the_spec_keeps_its_sentences_lines_and_initial_semantics() -> None:
    header = HEADER.format(encoding="binary").replace(
        "dialect: classic", "dialect: classic\ninitial: standard"
    )
    spec = compile_body("Visit porch\n# a comment\nIf fire\n  then do radio", header=header).lowered
    assert spec.sentences == (
        gr1.Sentence(0, 9, "Visit porch"),
        gr1.Sentence(1, 11, "If fire then do radio"),
    )
    assert spec.initial == "standard"
    assert [(v.name, v.kind) for v in spec.variables] == [
        ("person", "sensor"),
        ("fire", "sensor"),
        ("radio", "action"),
        ("pick_up", "action"),
        ("carrying", "custom"),
        ("porch", "region"),
        ("living", "region"),
        ("kitchen", "region"),
    ]


def test_binary_encoding_replaces_a_region_by_its_code() -> None:
    spec = compile_body("If you are in living then do radio\nVisit kitchen", full=True).spec
    sentence = [c for c in spec.sys_safety if c.provenance.origin == "sentence"]
    # living is region 1 of 3: code 01, kitchen region 2: code 10 (bit0 most significant).
    assert [gr1.show(c.formula) for c in sentence] == ["!bit0' & bit1' -> radio'"]
    assert [gr1.show(c.formula) for c in spec.sys_liveness] == ["bit0 & !bit1"]


def test_the_firefighting_example_compiles_without_warnings_but_unused() -> None:
    from hindsight.compiler.pipeline import compile_file

    compilation = compile_file(ROOT / "specs" / "firefighting.spec")
    assert [d.code for d in compilation.diagnostics if d.code != "unused-name"] == []


# ---------------------------------------------------------------- docs/language.md examples


@dataclass(frozen=True, slots=True)
class Example:
    """One ```hindsight-example block: a sentence and the formulas (or error code) it must give."""

    line: int
    sentence: str
    expected: tuple[tuple[str, str], ...]  # (part, formula)
    error: str | None


EXAMPLE_FENCE = re.compile(r"^```hindsight-example[ \t]*\n(.*?)^```[ \t]*$", re.MULTILINE | re.DOTALL)


def read_examples(text: str) -> list[Example]:
    """Return the examples of a Markdown text; each `gr1:` line belongs to the `part:` above it."""
    examples = []
    for match in EXAMPLE_FENCE.finditer(text):
        line = text.count("\n", 0, match.start()) + 1
        sentence, part, error = None, None, None
        expected: list[tuple[str, str]] = []
        for raw in match.group(1).splitlines():
            key, _, value = raw.partition(":")
            key, value = key.strip(), value.strip()
            if key == "sentence":
                sentence = value
            elif key == "part":
                assert value in gr1.PARTS, f"docs/language.md:{line}: unknown part {value!r}"
                part = value
            elif key == "gr1":
                assert part is not None, f"docs/language.md:{line}: 'gr1:' before 'part:'"
                expected.append((part, value))
            elif key == "error":
                error = value
            else:
                raise AssertionError(f"docs/language.md:{line}: unknown line {raw!r}")
        assert sentence, f"docs/language.md:{line}: an example needs 'sentence:'"
        assert expected or error, f"docs/language.md:{line}: an example needs 'gr1:' or 'error:'"
        examples.append(Example(line, sentence, tuple(expected), error))
    return examples


TABLE_HEADER = "| sentence | part | GR(1) |"


def read_table_rows(text: str) -> list[Example]:
    """Return the rows of every `| sentence | part | GR(1) |` table; `<br>` separates several conjuncts."""
    rows = []
    in_table = False
    for number, line in enumerate(text.splitlines(), start=1):
        if line.strip() == TABLE_HEADER:
            in_table = True
            continue
        if not in_table or re.fullmatch(r"\|(-+\|)+", line.strip()):
            continue
        if not line.startswith("|"):
            in_table = False
            continue
        cells = [cell.strip() for cell in re.split(r"(?<!\\)\|", line.strip())[1:-1]]
        assert len(cells) == 3, f"docs/language.md:{number}: a row needs three cells"
        sentence, parts, formulas = (re.findall(r"`([^`]*)`", cell) for cell in cells)
        assert len(sentence) == 1 and len(parts) == len(formulas), f"docs/language.md:{number}: bad row"
        expected = tuple(
            (part, formula.replace("\\|", "|")) for part, formula in zip(parts, formulas, strict=True)
        )
        rows.append(Example(number, sentence[0], expected, None))
    return rows


def dumped_parts(dump: str) -> dict[str, list[str]]:
    """Split a lower_to_gr1 dump into its parts, each formula without its provenance comment."""
    parts: dict[str, list[str]] = {}
    current = None
    for line in dump.splitlines():
        header = re.fullmatch(r"\[(\w+)\]", line)
        if header:
            current = parts.setdefault(header.group(1), [])
        elif current is not None and line.startswith("  "):
            current.append(line.strip().rsplit("    # ", 1)[0])
    return parts


DOC_TEXT = LANGUAGE_DOC.read_text(encoding="utf-8") if LANGUAGE_DOC.exists() else ""
DOC_EXAMPLES = read_examples(DOC_TEXT)
DOC_TABLE_ROWS = read_table_rows(DOC_TEXT)


def test_the_language_reference_has_examples() -> None:
    assert len(DOC_EXAMPLES) >= 40
    assert len({e.sentence for e in DOC_EXAMPLES}) == len(DOC_EXAMPLES), "each example sentence once"
    assert len(DOC_TABLE_ROWS) >= 25
    for heading in (
        "## Classic sentences (LTLMoP)",
        "## Groups and quantifiers",
        "## Implicit memory (thesis Table 5.1)",
    ):
        assert heading in DOC_TEXT


def test_read_examples_pairs_formulas_with_parts() -> None:
    text = "x\n```hindsight-example\nsentence: Go to porch and stay there\npart: sys_liveness\ngr1: porch\n"
    text += "part: sys_safety\ngr1: porch -> STAY\n```\n"
    assert read_examples(text) == [
        Example(
            2,
            "Go to porch and stay there",
            (("sys_liveness", "porch"), ("sys_safety", "porch -> STAY")),
            None,
        )
    ]


def test_read_table_rows_unescapes_pipes_and_splits_conjuncts() -> None:
    row = "| `Go to a and stay` | `sys_liveness`<br>`sys_safety` | `a \\| b`<br>`c` |"
    text = f"{TABLE_HEADER}\n|---|---|---|\n{row}\n"
    assert read_table_rows(text) == [
        Example(3, "Go to a and stay", (("sys_liveness", "a | b"), ("sys_safety", "c")), None)
    ]


@pytest.mark.parametrize("example", DOC_EXAMPLES + DOC_TABLE_ROWS, ids=lambda e: f"line{e.line}")
def test_language_reference_example(example: Example) -> None:
    if example.error is not None:
        assert example.error in [e.code for e in errors(example.sentence)]
        return
    dump = dict(compile_body(example.sentence).dumps)["lower_to_gr1"]
    parts = dumped_parts(dump)
    for part, formula in example.expected:
        assert formula in parts.get(part, []), f"docs/language.md:{example.line}: {part} is {parts.get(part)}"


# ---------------------------------------------------------------- properties: connectives and tense

ROBOT_NAMES = ("radio", "pick_up", "carrying", "porch", "living", "kitchen")
ALL_NAMES = ("person", "fire", *ROBOT_NAMES)
SPELLINGS = {
    "not": ("not ", "!"),
    "and": ("and", "&"),
    "or": ("or", "|"),
    "implies": ("implies", "->"),
    "iff": ("iff", "<->"),
}
PRECEDENCE = {"iff": 1, "implies": 2, "or": 3, "and": 4, "not": 5, "leaf": 6}


@dataclass(frozen=True, slots=True)
class Tree:
    """A Boolean expression to render as a sentence; a leaf holds the text and how to evaluate it."""

    op: str
    args: tuple[Tree, ...] = ()
    leaf: tuple[str, str, bool, bool] = ("", "", False, False)  # (text, name, next step, negated)


def leaves(names: tuple[str, ...]) -> st.SearchStrategy[Tree]:
    return st.sampled_from(names).map(lambda name: Tree("leaf", leaf=(name, name, False, False)))


# kind: (phrase, read at the next step in a safety, negated)
PHRASE_FORMS: dict[str, list[tuple[str, bool, bool]]] = {
    "region": [
        ("you are in", True, False),
        ("you are not in", True, True),
        ("you were in", False, False),
        ("the robot was not in", False, True),
        ("it is in", True, False),
    ],
    "sensor": [
        ("you are sensing", True, False),
        ("you sensed", False, False),
        ("you did not sense", False, True),
        ("you were not sensing", False, True),
        ("the robot is not sensing", True, True),
    ],
    "action": [
        ("you are activating", True, False),
        ("you activated", False, False),
        ("you did not activate", False, True),
        ("you were activating", False, False),
    ],
}
PHRASE_NAMES = {
    "region": ("porch", "living", "kitchen"),
    "sensor": ("person", "fire"),
    "action": ("radio", "carrying"),
}


@st.composite
def phrase_leaf(draw: st.DrawFn) -> Tree:
    kind = draw(st.sampled_from(sorted(PHRASE_FORMS)))
    phrase, next_step, negated = draw(st.sampled_from(PHRASE_FORMS[kind]))
    name = draw(st.sampled_from(PHRASE_NAMES[kind]))
    return Tree("leaf", leaf=(f"{phrase} {name}", name, next_step, negated))


def trees(leaf: st.SearchStrategy[Tree]) -> st.SearchStrategy[Tree]:
    def extend(children: st.SearchStrategy[Tree]) -> st.SearchStrategy[Tree]:
        unary = children.map(lambda child: Tree("not", (child,)))
        binary = st.tuples(st.sampled_from(["and", "or", "implies", "iff"]), children, children)
        return unary | binary.map(lambda t: Tree(t[0], (t[1], t[2])))

    return st.recursive(leaf, extend, max_leaves=6)


@st.composite
def rendered(draw: st.DrawFn, tree: Tree) -> str:
    """Render a tree with random spellings and the parentheses its precedence needs, sometimes more."""
    if tree.op == "leaf":
        return tree.leaf[0]
    level = PRECEDENCE[tree.op]
    parts = []
    for child in tree.args:
        text = draw(rendered(child))
        needs = child.op != "leaf" and PRECEDENCE[child.op] <= level and child.op != "not"
        if needs or (child.op != "leaf" and draw(st.booleans())):
            text = f"({text})"
        parts.append(text)
    word = draw(st.sampled_from(SPELLINGS[tree.op]))
    return f"{word}{parts[0]}" if tree.op == "not" else f"{parts[0]} {word} {parts[1]}"


def value(tree: Tree, now: dict[str, bool], after: dict[str, bool], *, all_next: bool) -> bool:
    match tree.op:
        case "leaf":
            _, name, next_step, negated = tree.leaf
            result = (after if next_step or all_next else now)[name]
            return not result if negated else result
        case "not":
            return not value(tree.args[0], now, after, all_next=all_next)
        case _:
            left, right = (value(arg, now, after, all_next=all_next) for arg in tree.args)
            return {
                "and": left and right,
                "or": left or right,
                "implies": not left or right,
                "iff": left == right,
            }[tree.op]


def assignments(seed: int) -> list[tuple[dict[str, bool], dict[str, bool]]]:
    """Return 64 (now, next) pairs of values for every name, fixed by the seed."""
    import random

    generator = random.Random(seed)
    return [
        ({n: generator.random() < 0.5 for n in ALL_NAMES}, {n: generator.random() < 0.5 for n in ALL_NAMES})
        for _ in range(64)
    ]


@settings(max_examples=60, deadline=None)
@given(st.data())
def test_a_safety_means_its_boolean_expression_at_the_next_step(data: st.DataObject) -> None:
    tree = data.draw(trees(leaves(ALL_NAMES)))
    text = data.draw(rendered(tree))
    (conjunct,) = compile_body(f"Always radio and ({text})").lowered.sys_safety
    for now, after in assignments(len(text)):
        expected = after["radio"] and value(tree, now, after, all_next=True)
        assert gr1.evaluate(conjunct.formula, now, after) == expected, text


@settings(max_examples=60, deadline=None)
@given(st.data())
def test_each_phrase_sets_the_step_its_name_is_read_at(data: st.DataObject) -> None:
    tree = data.draw(trees(phrase_leaf()))
    text = data.draw(rendered(tree))
    safety = compile_body(f"If {text} then do pick_up").lowered.sys_safety
    liveness = compile_body(f"If {text} then visit kitchen").lowered.sys_liveness
    for now, after in assignments(len(text)):
        cond = value(tree, now, after, all_next=False)
        assert gr1.evaluate(safety[0].formula, now, after) == (not cond or after["pick_up"]), text
        cond_now = value(tree, now, now, all_next=False)
        assert gr1.evaluate(liveness[0].formula, now, after) == (not cond_now or now["kitchen"]), text
