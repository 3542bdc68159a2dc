"""Raw LTL projects (`parser: ltl`): LTLMoP's formulas sorted into GR(1) as JTLV does, or located errors."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hindsight.compiler import gr1
from hindsight.compiler.diagnostics import CompileError, Diagnostics, render_all
from hindsight.compiler.ltlmop.ltl_spec import Names, translate_ltl
from hindsight.compiler.ltlmop.project import compile_project
from hindsight.compiler.ltlmop.sections import Line
from hindsight.compiler.source import Source
from tests.golden_update import run_cli

REPO = Path(__file__).resolve().parent.parent
FIXTURE = REPO / "specs" / "ltlmop" / "raw_ltl" / "raw_ltl.spec"


def project(tmp_path: Path, spec: str, *, regions: str = "raw_ltl/raw_ltl.regions") -> Path:
    """Write the raw_ltl fixture with another Spec: section (and another fixture's regions) into tmp_path."""
    text = FIXTURE.read_text(encoding="utf-8")
    head = text[: text.index("Spec:")]
    path = tmp_path / "raw_ltl.spec"
    path.write_text(f"{head}Spec: # Specification in structured English\n{spec}", encoding="utf-8")
    drawn = (REPO / "specs" / "ltlmop" / regions).read_text(encoding="utf-8")
    (tmp_path / "raw_ltl.regions").write_text(drawn, encoding="utf-8")
    return path


def compile_text(path: Path) -> gr1.Spec:
    return compile_project(Source(str(path), path.read_text(encoding="utf-8"))).spec


def errors(path: Path) -> str:
    with pytest.raises(CompileError) as raised:
        compile_text(path)
    return render_all(raised.value.diagnostics)


def shown(spec: gr1.Spec, part: gr1.Part) -> list[str]:
    return [gr1.show(c.formula) for c in spec.part(part)]


def test_each_conjunct_goes_to_the_part_jtlv_gives_it(tmp_path: Path) -> None:
    path = project(
        tmp_path,
        "!e.order & [](e.order -> next(e.order))\n[]<>(!e.order)\n---\n"
        "s.dock & !s.grab\n[](next(s.grab) -> next(shelf))\n[](<>(s.aisle))\n[] <> (s.dock)\n",
    )
    spec = compile_text(path)
    assert shown(spec, "env_init") == ["!order"]
    assert shown(spec, "env_safety") == ["order -> order'"]
    assert shown(spec, "env_liveness") == ["!order"]
    assert shown(spec, "sys_init")[:2] == ["!bit0 & !bit1", "!grab"]  # the dock's code, then the action
    assert shown(spec, "sys_safety")[0] == "grab' -> bit0' & !bit1'"
    assert shown(spec, "sys_liveness") == ["!bit0 & bit1", "!bit0 & !bit1"]  # aisle, dock
    # each line is a sentence (0-based, on its line of the project), and its conjuncts point at it
    assert [c.provenance.sentence for c in spec.sys_liveness] == [4, 5]
    lines = path.read_text(encoding="utf-8").splitlines()
    assert spec.sentences[1] == gr1.Sentence(1, lines.index("[]<>(!e.order)") + 1, "[]<>(!e.order)")


def test_formulas_outside_gr1_are_located_at_the_operator(tmp_path: Path) -> None:
    path = project(
        tmp_path, "TRUE\n--\n[](s.grab -> <>s.shelf)\ns.dock U s.shelf\n<>s.dock\n[](next(next(s.grab)))\n"
    )
    text = errors(path)
    lines = path.read_text().splitlines()
    row = {formula: lines.index(formula) + 1 for formula in lines}
    assert f":{row['[](s.grab -> <>s.shelf)']}:14: error: '<>' inside another temporal operator" in text
    assert f":{row['s.dock U s.shelf']}:8: error: 'U' is not GR(1)" in text
    assert f":{row['<>s.dock']}:1: error: '<>' alone (eventually, once) is not GR(1)" in text
    assert f":{row['[](next(next(s.grab)))']}:8: error: next inside next is not GR(1)" in text
    assert text.count("[ltlmop-ltl-not-gr1]") == 4


def test_an_assumption_cannot_read_the_robots_next_step(tmp_path: Path) -> None:
    text = errors(project(tmp_path, "[](next(s.grab) -> e.order)\n--\ns.dock\n"))
    assert "an assumption cannot read the robot's next step ('grab' in next) [ltlmop-ltl-not-gr1]" in text


def test_names_are_checked_against_the_project(tmp_path: Path) -> None:
    text = errors(project(tmp_path, "e.grab\n--\ns.order\ns.beep\ns.docks\ns.bit0\n"))
    assert "'grab' is a robot proposition (action); 'e.' marks sensors [wrong-kind]" in text
    assert "'order' is a sensor; 's.' marks outputs [wrong-kind]" in text
    assert "'beep' is disabled in the project (beep, 0) [unknown-name]" in text
    assert "unknown name 'docks' in an LTL formula [unknown-name]" in text and "did you mean 'dock'?" in text
    assert "'s.bit0' is a bit of LTLMoP's region encoding" in text


def test_ltlmops_follow_macro_is_named_when_refused(tmp_path: Path) -> None:
    text = errors(project(tmp_path, "FOLLOW_SENSOR_CONSTRAINTS\n--\ns.dock\n"))
    assert "LTLMoP's FOLLOW_SENSOR_CONSTRAINTS macro" in text and "[ltlmop-ltl-not-gr1]" in text


def test_a_spec_without_its_line_of_dashes_is_an_error(tmp_path: Path) -> None:
    assert "no line of dashes between the assumptions and the guarantees [ltlmop-ltl-syntax]" in errors(
        project(tmp_path, "s.dock\n[]<>(s.shelf)\n")
    )


def test_syntax_errors_are_located(tmp_path: Path) -> None:
    text = errors(project(tmp_path, "--\ns.dock &\n[](s.dock -> )\n[](s.dock) s.shelf\ns.dock $\n"))
    assert "the formula ends too early [ltlmop-ltl-syntax]" in text
    assert "expected a name, TRUE, FALSE or '(' and found ')'" in text
    assert "unexpected 's.shelf' after a complete formula" in text
    assert "unexpected character '$' in an LTL formula" in text


def test_a_region_split_by_the_decomposition_reads_as_its_pieces_and_an_obstacle_as_false(
    tmp_path: Path,
) -> None:
    path = project(tmp_path, "--\ns.office\n[]<>(others)\n[](!next(s.pillar))\n", regions="gaps/gaps.regions")
    spec = compile_text(path)
    assert spec.regions is not None and len(spec.regions.regions) == 12  # others is 9 pieces
    assert shown(spec, "sys_safety")[0] == "true"  # the pillar is an obstacle: !next(false)
    # 'others' is the disjunction of its 9 pieces' codes
    assert shown(spec, "sys_liveness")[0].count("|") == 8


def test_the_fixture_checks_imports_and_dumps_from_the_command_line(tmp_path: Path) -> None:
    spec = "specs/ltlmop/raw_ltl/raw_ltl.spec"
    assert run_cli("compile", spec, "-o", str(tmp_path / "c"), "--check")[0] == 0
    code, stdout, _ = run_cli("compile", spec, "--dump-after", "parse")
    assert code == 0 and "has no sentences" in stdout
    code, stdout, _ = run_cli("compile", spec, "--dump-after", "lower_to_gr1")
    assert code == 0 and "grab' <-> order' & shelf' & !carrying" in stdout
    code, stdout, stderr = run_cli("import-ltlmop", spec, "-o", str(tmp_path / "i"))
    assert code == 0, stderr
    assert sorted(p.name for p in (tmp_path / "i").iterdir()) == [
        "raw_ltl.gr1",
        "raw_ltl.import.txt",
        "raw_ltl.map.yaml",
    ]
    report = (tmp_path / "i" / "raw_ltl.import.txt").read_text(encoding="utf-8")
    assert "-> sys_liveness: shelf" in report


def test_synth_names_the_conflicting_lines_of_the_unrealizable_fixture() -> None:
    code, stdout, stderr = run_cli(
        "synth", "specs/ltlmop/raw_ltl_unreal/raw_ltl_unreal.spec", "-o", "/dev/null/x"
    )
    assert (code, stdout) == (1, "unrealizable\n")
    assert "raw_ltl_unreal.spec:46: [](!next(s.shelf))" in stderr
    assert "raw_ltl_unreal.spec:47: []<>(s.shelf)" in stderr


def test_ltlmops_own_construct_example_compiles(tmp_path: Path) -> None:
    """LTLMoP's examples write regions with s. and their own topology as formulas (construct.spec)."""
    path = project(
        tmp_path,
        "--\ns.dock\n\n[](s.dock ->(next(s.dock) | next(s.aisle)))\n"
        "[](s.shelf ->(next(s.shelf) | next(s.aisle)))\n\n[]<> (s.dock)\n[]<> (s.shelf)\n",
    )
    spec = compile_text(path)
    assert len(spec.sys_liveness) == 2 and len(spec.env_init) == 0


@pytest.mark.parametrize(
    ("parser", "hint"),
    [("slurp", "SLURP parsed free English"), ("nltk", "set 'parser: structured' and fix the sentences")],
)
def test_slurp_and_nltk_projects_are_refused_at_the_setting(tmp_path: Path, parser: str, hint: str) -> None:
    path = project(tmp_path, "--\ns.dock\n")
    path.write_text(
        path.read_text(encoding="utf-8").replace("parser: ltl", f"parser: {parser}"), encoding="utf-8"
    )
    text = errors(path)
    line = path.read_text(encoding="utf-8").splitlines().index(f"parser: {parser}") + 1
    assert f"raw_ltl.spec:{line}:1: error: LTLMoP's '{parser}' parser is not supported" in text
    assert "[ltlmop-unsupported-parser]" in text and hint in text


# ---------------------------------------------------------------- fuzzing the formula reader

TOKENS = st.sampled_from(
    ["[]", "<>", "[]<>", "next", "(", ")", "!", "&", "|", "->", "<->", "U", "W", "TRUE", "false", "e.order",
     "s.grab", "s.dock", "shelf", "others", "s.bit0", "nowhere", "e.grab", "$", "--", "\n"]
)  # fmt: skip
NAMES = Names(
    kinds={"order": "sensor", "grab": "action", "dock": "region", "shelf": "region", "others": "region"},
    enabled=frozenset({"order", "grab"}),
    renames={},
    pieces={"dock": ("dock",), "shelf": ("shelf_1", "shelf_2"), "others": ()},
)
VARIABLES = tuple(
    gr1.Variable(name, kind)  # type: ignore[arg-type]
    for name, kind in (("order", "sensor"), ("grab", "action"), ("dock", "region"), ("shelf_1", "region"))
)


def check_reader(tokens: list[str]) -> None:
    """Read random token strings as a Spec section: a GR(1) spec or located diagnostics, never a traceback."""
    text = " ".join(tokens)
    source = Source("fuzz.spec", text)
    lines, offset = [], 0
    for raw in text.splitlines(keepends=True):
        lines.append(Line(raw.rstrip("\n"), offset))
        offset += len(raw)
    diagnostics = Diagnostics()
    result = translate_ltl(source, lines, NAMES, VARIABLES, diagnostics)
    assert (result is None) == diagnostics.has_errors
    for item in diagnostics.items:
        assert item.span is not None and 0 <= item.span.start <= item.span.end <= len(text) + 1
        render_all([item])


@settings(max_examples=150, deadline=None)
@given(st.lists(TOKENS, max_size=24))
def test_the_formula_reader_never_raises(tokens: list[str]) -> None:
    check_reader(tokens)


@pytest.mark.fuzz
@settings(max_examples=5000, deadline=None)
@given(st.lists(TOKENS, max_size=40))
def test_the_formula_reader_never_raises_fuzz(tokens: list[str]) -> None:
    check_reader(tokens)


def test_a_run_of_the_raw_ltl_project_grabs_at_the_shelf_and_releases_at_the_dock(tmp_path: Path) -> None:
    import json

    code, _, stderr = run_cli(
        "run", "specs/ltlmop/raw_ltl/raw_ltl.run.yaml", "-o", str(tmp_path), "--no-picture"
    )
    assert code == 0, stderr
    trace = json.loads((tmp_path / "raw_ltl.run.trace.json").read_text(encoding="utf-8"))
    acts = [
        (e["detail"]["region"], a)
        for e in trace["events"]
        if e["kind"] == "state"
        for a in e["detail"]["outputs"]
    ]
    assert ("shelf", "grab") in acts and ("dock", "release") in acts
    assert acts.index(("shelf", "grab")) < acts.index(("dock", "release"))
