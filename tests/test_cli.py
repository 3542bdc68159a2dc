"""The command line: files written by `compile`, nothing written on an error, exit codes, dumps, explain."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from hindsight import cli
from hindsight.backends import REPORTS, TARGETS
from hindsight.backends.vacuity import find_vacuous_goals
from hindsight.check import _Equivalence, check_compilation
from hindsight.compiler import gr1
from hindsight.compiler.pipeline import PASS_NAMES, Unit, Validated, compile_file
from hindsight.compiler.recheck import validate_stage
from hindsight.compiler.source import Source, Span
from tests.golden_update import REPO, in_repo

SPEC = "specs/firefighting.spec"
BROKEN = "specs/errors/syntax-error.spec"


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    with in_repo():
        code = cli.main(list(argv))
    out, err = capsys.readouterr()
    assert code != cli.INTERNAL, f"internal error:\n{err}"
    return code, out, err


def only_vacuity(stderr: str) -> bool:
    """Tell whether stderr holds nothing but the bundled spec's goals met by doing nothing (vacuous-goal)."""
    heads = [line for line in stderr.splitlines() if ": warning: " in line or ": error: " in line]
    return all(line.endswith("[vacuous-goal]") for line in heads) and "error" not in stderr


def snapshot(directory: Path) -> dict[str, bytes]:
    return {p.relative_to(directory).as_posix(): p.read_bytes() for p in directory.rglob("*") if p.is_file()}


def test_compile_writes_one_file_per_target(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out = tmp_path / "out"
    code, stdout, stderr = run(capsys, "compile", SPEC, "-o", str(out))
    assert (code, stdout, only_vacuity(stderr)) == (0, "", True)
    suffixes = [suffix for table in (TARGETS, REPORTS) for _, suffix in table.values()]
    assert sorted(snapshot(out)) == sorted(f"firefighting{suffix}" for suffix in suffixes)
    spec = compile_file(REPO / SPEC).spec
    vacuous = find_vacuous_goals(spec)
    for emit, suffix in TARGETS.values():
        assert (out / f"firefighting{suffix}").read_text(encoding="utf-8") == emit(spec)
    for report, suffix in REPORTS.values():
        assert (out / f"firefighting{suffix}").read_text(encoding="utf-8") == report(spec, vacuous)
    assert [p.name for p in tmp_path.iterdir()] == ["out"], "no staging directory is left behind"


def test_compile_defaults_to_build_slash_the_spec_name(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    shutil.copytree(REPO / "specs", tmp_path / "specs")
    monkeypatch.chdir(tmp_path)
    assert cli.main(["compile", SPEC, "--emit", "gr1"]) == 0
    capsys.readouterr()
    assert sorted(snapshot(tmp_path / "build")) == ["firefighting/firefighting.gr1"]


def test_emit_chooses_the_targets(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    code, _, _ = run(capsys, "compile", SPEC, "-o", str(tmp_path), "--emit", "slugsin,smv")
    assert code == 0
    assert sorted(snapshot(tmp_path)) == ["firefighting.slugsin", "firefighting.smv"]


@pytest.mark.parametrize("emit", ["nonsense", "gr1,nonsense", ","])
def test_an_unknown_target_is_a_usage_error(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, emit: str
) -> None:
    with pytest.raises(SystemExit) as exit_:
        run(capsys, "compile", SPEC, "-o", str(tmp_path / "out"), "--emit", emit)
    assert exit_.value.code == cli.USAGE
    assert "choose from gr1, slugsin" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_an_error_creates_no_output_directory(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    code, stdout, stderr = run(capsys, "compile", BROKEN, "-o", str(tmp_path / "out"))
    assert code == cli.SPEC_ERROR and stdout == ""
    assert stderr.count("error: ") == 3 and stderr.endswith("3 errors\n")
    assert list(tmp_path.iterdir()) == []


def test_an_error_leaves_an_existing_output_unchanged(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    out = tmp_path / "out"
    assert run(capsys, "compile", SPEC, "-o", str(out))[0] == 0
    before = snapshot(out)
    broken = tmp_path / "firefighting.spec"  # same name, so the same files would be overwritten
    broken.write_text((REPO / SPEC).read_text(encoding="utf-8").replace("Visit deck", "Visit dekc"))
    shutil.copytree(REPO / "specs" / "maps", tmp_path / "maps")
    code, _, stderr = run(capsys, "compile", str(broken), "-o", str(out))
    assert code == cli.SPEC_ERROR
    assert "unknown name 'dekc'" in stderr and "did you mean 'deck'?" in stderr
    assert snapshot(out) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["firefighting.spec", "maps", "out"]


def test_an_output_that_is_a_file_is_refused(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    (tmp_path / "out").write_text("mine")
    code, _, stderr = run(capsys, "compile", SPEC, "-o", str(tmp_path / "out"))
    assert code == cli.SPEC_ERROR and "it is not a directory" in stderr
    assert (tmp_path / "out").read_text() == "mine"
    assert [p.name for p in tmp_path.iterdir()] == ["out"]


def test_warnings_are_printed_and_do_not_fail(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    code, _, stderr = run(capsys, "compile", "specs/errors/unused-name.spec", "-o", str(tmp_path))
    assert code == 0
    assert "warning: sensor 'smoke' is declared but no sentence uses it [unused-name]" in stderr
    assert (tmp_path / "unused-name.gr1").exists()


def test_a_missing_spec_is_one_line(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    code, _, stderr = run(capsys, "compile", "specs/no-such.spec", "-o", str(tmp_path / "out"))
    assert code == cli.SPEC_ERROR
    assert stderr == "hindsight: error: cannot read spec 'specs/no-such.spec': No such file or directory\n"
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize(
    "argv",
    [[], ["compile"], ["frobnicate", SPEC], ["compile", SPEC, "--dump-after", "nonsense"], ["explain"]],
)
def test_usage_errors_exit_2(capsys: pytest.CaptureFixture[str], argv: list[str]) -> None:
    with pytest.raises(SystemExit) as exit_:
        run(capsys, *argv)
    assert exit_.value.code == cli.USAGE
    assert "usage: hindsight" in capsys.readouterr().err


@pytest.mark.parametrize("name", PASS_NAMES)
def test_dump_after_prints_that_pass_and_writes_nothing(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, name: str
) -> None:
    code, stdout, _ = run(capsys, "compile", SPEC, "-o", str(tmp_path / "out"), "--dump-after", name)
    assert code == 0
    with in_repo():
        assert stdout == dict(compile_file(SPEC).dumps)[name]
    assert not (tmp_path / "out").exists()


def test_dump_after_parse_works_on_a_spec_that_fails_later(capsys: pytest.CaptureFixture[str]) -> None:
    code, stdout, _ = run(capsys, "compile", "specs/errors/unknown-name.spec", "--dump-after", "parse")
    assert code == 0 and "Visit kitchn" in stdout


def test_explain_shows_every_sentence(capsys: pytest.CaptureFixture[str]) -> None:
    code, stdout, _ = run(capsys, "explain", SPEC)
    assert code == 0
    with in_repo():
        sentences = compile_file(SPEC).spec.sentences
    assert sentences
    for sentence in sentences:
        assert sentence.text in stdout


def test_explain_json_is_json_with_every_sentence(capsys: pytest.CaptureFixture[str]) -> None:
    code, stdout, _ = run(capsys, "explain", SPEC, "--json")
    assert code == 0
    report = json.dumps(json.loads(stdout))
    with in_repo():
        for sentence in compile_file(SPEC).spec.sentences:
            assert json.dumps(sentence.text) in report


def test_explain_of_a_broken_spec_fails_like_compile(capsys: pytest.CaptureFixture[str]) -> None:
    code, stdout, stderr = run(capsys, "explain", BROKEN)
    assert (code, stdout) == (cli.SPEC_ERROR, "")
    assert stderr.endswith("3 errors\n")


def test_check_accepts_the_bundled_spec(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    code, stdout, stderr = run(capsys, "compile", SPEC, "-o", str(tmp_path), "--check")
    assert (code, stdout, only_vacuity(stderr)) == (0, "", True)
    with in_repo():
        source = Source(SPEC, Path(SPEC).read_text(encoding="utf-8"))
        assert check_compilation(source, compile_file(SPEC)) == []


def test_check_finds_a_next_in_an_initial_condition() -> None:
    x = gr1.Var("x")
    bad = gr1.Spec(
        (gr1.Variable("x", "action"),),
        sys_init=(gr1.Conjunct(gr1.Next(x), gr1.Provenance("sentence", 0, Span(0, 1))),),
    )
    problems = validate_stage(Validated(Unit(Source("t.spec", ""), None), bad))
    assert problems == ["sys_init: an initial condition reads the next step in 'x''"]


def test_equivalence_on_bdds_tells_formulas_apart() -> None:
    a, b = gr1.Var("a"), gr1.Var("b")
    same = _Equivalence(("a", "b"))
    assert same(gr1.Implies(a, b), gr1.Or((gr1.Not(a), b)))
    assert same(gr1.And((a, gr1.And((b, a)))), gr1.And((b, a)))
    assert not same(a, gr1.Next(a))
    assert not same(gr1.Iff(a, b), gr1.Implies(a, b))


def test_python_dash_m_and_the_console_script_agree(tmp_path: Path) -> None:
    script = Path(sys.executable).with_name("hindsight")
    first = subprocess.run(
        [sys.executable, "-m", "hindsight", "compile", SPEC, "-o", str(tmp_path / "m")],
        cwd=REPO,
        capture_output=True,
        text=True,
        check=False,
    )
    assert (first.returncode, only_vacuity(first.stderr)) == (0, True)
    if script.exists():
        second = subprocess.run(
            [str(script), "compile", SPEC, "-o", str(tmp_path / "script")], cwd=REPO, check=False
        )
        assert second.returncode == 0
        assert snapshot(tmp_path / "m") == snapshot(tmp_path / "script")


def test_help_lists_the_commands(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exit_:
        run(capsys, "--help")
    assert exit_.value.code == 0
    out = capsys.readouterr().out
    assert "compile" in out and "explain" in out


def test_synth_writes_the_automaton_and_its_picture(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    spec = "specs/table-5.1/type2_at_least_once.spec"
    code, stdout, stderr = run(capsys, "compile", spec, "-o", str(tmp_path), "--synth", "--emit", "gr1")
    assert (code, stdout, stderr) == (0, "realizable\n", "")
    names = sorted(snapshot(tmp_path))
    assert {"type2_at_least_once.gr1", "type2_at_least_once.json", "type2_at_least_once.aut"} <= set(names)
    assert "type2_at_least_once.dot" in names
    if shutil.which("dot"):
        assert "type2_at_least_once.png" in names
    automaton = json.loads((tmp_path / "type2_at_least_once.json").read_text(encoding="utf-8"))
    assert automaton["states"], "a realizable spec has a strategy with states"


def test_synth_subcommand_is_wired_in(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    code, stdout, _ = run(capsys, "synth", "bench/slugs/unrealizable1.slugsin", "-o", str(tmp_path))
    assert (code, stdout) == (cli.SPEC_ERROR, "unrealizable\n")


def test_check_passes_a_mission_with_empty_parts(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    # no map, no initial condition, no assumption: the slugsin writes those parts as the conjunct `1`
    spec = tmp_path / "bare.spec"
    spec.write_text(
        "sensors: [s]\nactions: [a]\n---\nIf you are sensing s then do a\nInfinitely often do a\n",
        encoding="utf-8",
    )
    code, _, err = run(capsys, "compile", str(spec), "-o", str(tmp_path / "out"), "--check")
    assert (code, err) == (0, "")
