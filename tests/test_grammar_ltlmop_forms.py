"""LTLMoP's forms in our grammar (docs/ltlmop.md): locatives, singular and plural group names, `Add to G` /
`remove from G`, `Always do X and do not Y`, and the `kinds: lenient` header setting for imported specs.

Each form is compiled through the pipeline on a map of five unit squares in a row, a b c d e, and the
GR(1) it becomes (after lower_to_gr1, regions one variable each) is compared with the formula written
out by hand.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from hindsight.compiler import gr1, lowered
from hindsight.compiler import syntax as s
from hindsight.compiler.diagnostics import CompileError, Diagnostic
from hindsight.compiler.locative_regions import locative_regions
from hindsight.compiler.pipeline import Compilation, Expanded, compile_source
from hindsight.compiler.source import Source

SQUARES = "regions:\n" + "".join(
    f"  - name: {name}\n    points: [[{i}, 0], [{i + 1}, 0], [{i + 1}, 1], [{i}, 1]]\n"
    for i, name in enumerate("abcde")
)
HEADER = "map: row.map.yaml\nsensors: [alarm, new_corner]\nactions: [beep, flash]\ndialect: classic\n"


def _compile(tmp_path: Path, sentences: str, header: str = HEADER) -> Compilation:
    (tmp_path / "row.map.yaml").write_text(SQUARES, encoding="utf-8")
    path = tmp_path / "mission.spec"
    text = f"{header}---\n{sentences}\n"
    path.write_text(text, encoding="utf-8")
    return compile_source(Source(str(path), text))


def _shown(compilation: Compilation, part: str) -> list[str]:
    return [lowered.show(c.formula) for c in compilation.lowered.part(part)]  # type: ignore[arg-type]


def _errors(tmp_path: Path, sentences: str, header: str = HEADER) -> list[Diagnostic]:
    with pytest.raises(CompileError) as raised:
        _compile(tmp_path, sentences, header)
    return [d for d in raised.value.diagnostics if d.severity == "error"]


# ---------------------------------------------------------------- locatives


@pytest.mark.parametrize(
    ("sentence", "formula"),
    [
        ("Always not near a", "!(a' | b')"),  # near: 0.5 m, a included
        ("Always not within 1.5 of a", "!(a' | b' | c')"),
        ("Always not within 1 from c", "!(b' | c' | d')"),
        ("Always not between a and c", "!b'"),
        ("Always not between a and e", "!(b' | c' | d')"),
    ],
)
def test_a_locative_is_the_regions_it_reaches(tmp_path: Path, sentence: str, formula: str) -> None:
    assert _shown(_compile(tmp_path, f"Visit e\n{sentence}"), "sys_safety")[0] == formula


def test_a_locative_stands_where_a_region_does(tmp_path: Path) -> None:
    compilation = _compile(
        tmp_path,
        "Robot starts in near a\nIf you are in between a and c then do beep\nVisit within 2 of e\n"
        "Always not flash",
    )
    assert _shown(compilation, "sys_init") == ["a | b"]
    assert _shown(compilation, "sys_safety")[0] == "b' -> beep'"  # the phrase's tense reaches the regions
    assert _shown(compilation, "sys_liveness") == ["c | d | e"]


def test_a_locative_in_a_group_list_is_one_member(tmp_path: Path) -> None:
    compilation = _compile(
        tmp_path,
        "Group Spots is e, near a, between b and d\nVisit each Spots\nIf you are in any Spots then do beep\n"
        "Always not flash",
    )
    assert _shown(compilation, "sys_liveness") == ["e", "a | b", "c"]
    assert _shown(compilation, "sys_safety")[0] == "e' | a' | b' | c' -> beep'"
    # the sentence keeps the user's words; the copies say which member each stands for
    sentences = compilation.stage(Expanded).spec.sentences
    assert [x.instance for x in sentences if x.instance.startswith("each")] == [
        "each Spots = e",
        "each Spots = near_a",
        "each Spots = between_b_and_d",
    ]
    assert {x.text for x in sentences if x.instance.startswith("each")} == {"Visit each Spots"}


def test_locative_names_are_deterministic() -> None:
    near = s.Locative("near", (s.Name("a"),), s.NEAR_DISTANCE)
    within = s.Locative("within", (s.Name("a"),), 2.5)
    between = s.Locative("between", (s.Name("a"), s.Name("b")), 0.0)
    assert [near.name, within.name, between.name] == ["near_a", "within_2_5_of_a", "between_a_and_b"]
    assert s.Locative("within", (s.Name("a"),), 3.0).name == "within_3_of_a"


def test_near_within_and_between_stay_names_elsewhere() -> None:
    from hindsight.compiler.diagnostics import Diagnostics
    from hindsight.compiler.parse import parse

    text = "sensors: [near, within, between]\n---\nAlways near or within or between\n"
    diagnostics = Diagnostics()
    spec = parse(Source("x.spec", text), diagnostics)
    assert not diagnostics.items
    assert s.dump(spec.sentences[0].body) == "Requirement(Safety(Or(Or(near, within), between), auto))"


def test_a_locative_that_reaches_no_region_is_a_located_error(tmp_path: Path) -> None:
    (error,) = _errors(tmp_path, "Visit e\nAlways not between a and b")
    assert error.code == "empty-locative" and "'between a and b' reaches no region" in error.message
    assert error.span.end - error.span.start == len("between a and b")


@pytest.mark.parametrize(
    ("sentence", "code"),
    [("Always not near kitchen", "unknown-name"), ("Always not near alarm", "wrong-kind")],
)
def test_a_locative_names_regions(tmp_path: Path, sentence: str, code: str) -> None:
    (error,) = _errors(tmp_path, f"Visit e\n{sentence}")
    assert error.code == code


def test_locative_regions_on_its_own(tmp_path: Path) -> None:
    from hindsight.compiler.diagnostics import Diagnostics
    from hindsight.compiler.map_reader import load_map

    world = load_map(Source("row.map.yaml", SQUARES), Diagnostics())
    assert world is not None
    near = s.Locative("near", (s.Name("c"),), 0.01)
    assert locative_regions(near, world) == ("b", "c", "d")


# ---------------------------------------------------------------- groups: singular and plural


@pytest.mark.parametrize("word", ["Corner", "corner", "Corners", "CORNERS"])
def test_a_quantifier_may_name_a_group_in_the_singular(tmp_path: Path, word: str) -> None:
    compilation = _compile(
        tmp_path,
        f"Group Corners is a, e\nVisit each {word}\nIf you are in any {word} then do beep\nAlways not flash",
    )
    assert _shown(compilation, "sys_liveness") == ["a", "e"]
    assert _shown(compilation, "sys_safety")[0] == "a' | e' -> beep'"


def test_a_singular_group_name_gives_its_plural(tmp_path: Path) -> None:
    compilation = _compile(tmp_path, "Group Corner is a, e\nVisit all Corners\nAlways not flash or beep")
    assert _shown(compilation, "sys_liveness") == ["a", "e"]


def test_an_unknown_group_word_is_still_an_error(tmp_path: Path) -> None:
    (error,) = _errors(tmp_path, "Group Corners is a, e\nVisit any Cornr\nAlways not flash or beep")
    assert error.code == "unknown-name"


# ---------------------------------------------------------------- add to / remove from


def test_add_to_and_remove_from_are_lt_lmops_group_editing_outputs(tmp_path: Path) -> None:
    compilation = _compile(
        tmp_path,
        "Group Corners is a, e\nVisit all Corners\nAdd to Corners if and only if you are sensing new_corner\n"
        "If you are sensing alarm then remove from Corners\nDo beep and do remove from group Corners\n"
        "Always not flash",
    )
    assert _shown(compilation, "sys_safety")[:3] == [
        "new_corner' <-> _add_to_Corners'",
        "alarm' -> _remove_from_Corners'",
        "beep' & _remove_from_Corners'",
    ]
    customs = [d.name for d in compilation.stage(Expanded).spec.header.customs]
    assert customs == ["_add_to_Corners", "_remove_from_Corners"]
    kinds = {v.name: v.kind for v in compilation.spec.variables}
    assert kinds["_add_to_Corners"] == kinds["_remove_from_Corners"] == "custom"


def test_add_to_needs_a_group(tmp_path: Path) -> None:
    (error,) = _errors(
        tmp_path, "Add to beep if and only if you are sensing alarm\nVisit a\nAlways not flash"
    )
    assert error.code == "wrong-kind" and "'add to' takes a group" in error.message


def test_the_thesis_add_to_is_unchanged(tmp_path: Path) -> None:
    compilation = _compile(
        tmp_path,
        "Group Corners is a\nIf you are sensing new_corner then do re-synthesize and add to Corners\n"
        "Visit e\nAlways not flash or beep\nIf you are sensing alarm then do not re-synthesize",
    )
    assert compilation.lowered.resynthesis[0].group == "Corners"


# ---------------------------------------------------------------- always do X and do not Y


@pytest.mark.parametrize(
    "sentence",
    ["Always do flash and do not beep", "Always flash and do not beep", "Do flash and do not beep"],
)
def test_always_do_x_and_do_not_y(tmp_path: Path, sentence: str) -> None:
    compilation = _compile(tmp_path, f"Visit a\n{sentence}")
    assert _shown(compilation, "sys_safety")[0] == "flash' & !beep'"


def test_always_do_and_do_under_a_condition(tmp_path: Path) -> None:
    compilation = _compile(
        tmp_path,
        "Visit a\nIf you are activating alarm then always do flash and do not beep",
        HEADER + "kinds: lenient\n",
    )
    assert _shown(compilation, "sys_safety")[0] == "alarm' -> flash' & !beep'"


# ---------------------------------------------------------------- kinds: lenient


def test_a_phrase_of_the_wrong_kind_is_an_error_by_default(tmp_path: Path) -> None:
    (error,) = _errors(tmp_path, "Visit a\nIf you are activating alarm then do beep\nAlways not flash")
    assert error.code == "wrong-kind"


def test_lenient_kinds_warn_at_the_name_and_keep_the_tense(tmp_path: Path) -> None:
    compilation = _compile(
        tmp_path,
        "Visit a\nIf you are activating alarm then do beep\nIf you were activating alarm then do flash\n"
        "If you are sensing beep then do not flash",
        HEADER + "kinds: lenient\n",
    )
    assert _shown(compilation, "sys_safety")[:3] == ["alarm' -> beep'", "alarm -> flash'", "beep' -> !flash'"]
    warnings = [d for d in compilation.diagnostics if d.code == "wrong-kind"]
    assert [d.severity for d in warnings] == ["warning"] * 3
    text = (Path(compilation.unit.source.path)).read_text(encoding="utf-8")
    assert [text[d.span.start : d.span.end] for d in warnings] == ["alarm", "alarm", "beep"]
    assert "read as the sensor it is" in warnings[0].message and "kinds: lenient" in warnings[0].message
    assert warnings[0].hint == "write the phrase of its kind, 'you are sensing alarm'"


def test_lenient_kinds_do_not_excuse_other_misuse(tmp_path: Path) -> None:
    errors = _errors(
        tmp_path, "Robot starts in alarm\nVisit a\nAlways not flash or beep", HEADER + "kinds: lenient\n"
    )
    assert [e.code for e in errors] == ["wrong-kind"]


def test_the_kinds_setting_is_checked(tmp_path: Path) -> None:
    (error,) = _errors(tmp_path, "Visit a\nAlways not flash or beep", HEADER + "kinds: lenien\n")
    assert error.code == "bad-setting" and error.hint == "did you mean 'lenient'?"


# ---------------------------------------------------------------- parity with the importer's rewrites

LTLMOP_LINES = [
    "Group Corners is a, b, c",
    "Robot starts in a with false",
    "Environment starts with false",
    "Visit all Corners",
    "If you are in any Corner then do flash",
    "Add to Corners if and only if you are sensing new_corner",
    "If you are sensing alarm then remove from Corners",
    "If you are activating alarm then always do flash and do not beep",
    "Infinitely often not alarm",
]


def test_the_native_forms_compile_as_the_importers_rewrites_do(tmp_path: Path) -> None:
    from hindsight.compiler.ltlmop.sentences import Context, rewrite_line

    def mission(native: bool) -> list[tuple[str, list[str]]]:
        kinds = {"alarm": "sensor", "new_corner": "sensor", "beep": "action", "flash": "action"}
        kinds |= {region: "region" for region in "abcde"} | {"Corners": "group"}
        context = Context(kinds, {}, {}, {}, {"Corner": "Corners"}, lenient_kinds=native, native_forms=native)
        texts = [rewrite_line(line, context).text for line in LTLMOP_LINES]
        customs = "" if native else "customs: [_add_to_Corners, _remove_from_Corners]\n"
        header = HEADER + customs + ("kinds: lenient\n" if native else "")
        folder = tmp_path / ("native" if native else "rewritten")
        folder.mkdir()
        compilation = _compile(folder, "\n".join(texts), header)
        if native:
            assert texts == LTLMOP_LINES  # nothing rewritten
        parts = ("env_init", "env_safety", "env_liveness", "sys_init", "sys_safety", "sys_liveness")
        return [(part, [gr1.show(c.formula) for c in compilation.spec.part(part)]) for part in parts]  # type: ignore[arg-type]

    assert mission(native=True) == mission(native=False)
