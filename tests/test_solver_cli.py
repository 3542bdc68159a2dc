"""`hindsight synth`: verdicts on stdout, exit codes, and the automaton files it writes."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from hindsight.backends.automaton_dot import can_render
from hindsight.cli import main
from hindsight.synth_command import LIMIT

ROOT = Path(__file__).resolve().parent.parent
SLUGS = ROOT / "bench" / "slugs"

# The robot copies a sensor; its goal is to be 1 on some step.
COPY = """[INPUT]
x
[OUTPUT]
y
[SYS_INIT]
! y
[SYS_TRANS]
| & x' y' & ! x' ! y'
[SYS_LIVENESS]
y'
[ENV_LIVENESS]
x
"""


@pytest.fixture
def copy_file(tmp_path: Path) -> Path:
    path = tmp_path / "copy.slugsin"
    path.write_text(COPY)
    return path


def test_realizable_writes_every_file(
    copy_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out"
    assert main(["synth", str(copy_file), "-o", str(out), "--json-slugs"]) == 0
    assert capsys.readouterr().out == "realizable\n"
    names = {path.name for path in out.iterdir()}
    expected = {"copy.json", "copy.slugs.json", "copy.aut", "copy.dot"}
    assert expected | ({"copy.svg", "copy.png"} if can_render() else set()) == names
    automaton = json.loads((out / "copy.json").read_text())
    assert automaton["semantics"] == "standard"
    assert automaton["inputs"] == ["x"] and automaton["outputs"] == ["y"]


def test_robotics_semantics_option(copy_file: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    assert main(["synth", str(copy_file), "-o", str(out), "--sys-init-robotics", "--no-reorder"]) == 0
    assert json.loads((out / "copy.json").read_text())["semantics"] == "robotics"


def test_only_realizability_writes_nothing(
    copy_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out"
    assert main(["synth", str(copy_file), "-o", str(out), "--only-realizability"]) == 0
    assert capsys.readouterr().out == "realizable\n"
    assert not out.exists()


def test_unrealizable_exits_1(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["synth", str(SLUGS / "unrealizable1.slugsin")]) == 1
    assert capsys.readouterr().out == "unrealizable\n"


def test_usage_errors_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["synth", str(tmp_path / "missing.slugsin")]) == 2
    assert main(["synth", str(tmp_path / "wrong.txt")]) == 2
    assert "expected a .slugsin file" in capsys.readouterr().err


def test_malformed_slugsin_exits_1(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "bad.slugsin"
    path.write_text("[INPUT]\nx\n[SYS_TRANS]\n& x\n")
    assert main(["synth", str(path)]) == 1
    assert "bad.slugsin:" in capsys.readouterr().err


def test_a_vacuous_assumption_is_warned_about(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # The environment promises fire infinitely often but may never raise it: realizable, but only vacuously.
    root = Path(__file__).resolve().parent.parent
    (tmp_path / "map.yaml").write_text((root / "specs" / "maps" / "example1.map.yaml").read_text())
    spec = tmp_path / "vacuous.spec"
    spec.write_text(
        "map: map.yaml\nsensors: [fire]\n---\nEnvironment starts with false\nAlways not fire\n"
        "Infinitely often sense fire\nVisit r3\n"
    )
    assert main(["compile", str(spec), "-o", str(tmp_path / "out"), "--synth"]) == 0
    captured = capsys.readouterr()
    assert captured.out.strip().endswith("realizable")
    assert "warning:" in captured.err and "[env-goal-preventable]" in captured.err
    assert '"Infinitely often sense fire" (line 6)' in captured.err


MISSIONS = ROOT / "specs"


def test_synth_on_a_mission_compiles_then_writes_the_automaton(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("HINDSIGHT_DOT", "none")  # laying out its 424-transition picture takes minutes
    out = tmp_path / "out"
    assert main(["synth", str(MISSIONS / "search_and_rescue.spec"), "-o", str(out)]) == 0
    assert capsys.readouterr().out == "realizable\n"
    automaton = json.loads((out / "search_and_rescue.json").read_text())
    assert automaton["semantics"] == "robotics"  # the mission's header, not slugs' default
    assert {"search_and_rescue.json", "search_and_rescue.aut", "search_and_rescue.dot"} <= {
        path.name for path in out.iterdir()
    }


def test_synth_on_an_unrealizable_mission_explains_it(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["synth", str(MISSIONS / "firefighting_unrealizable.spec")]) == 1
    captured = capsys.readouterr()
    assert captured.out == "unrealizable\n"
    assert "core:" in captured.err and "Traceback" not in captured.err


def test_synth_on_a_mission_with_errors_shows_the_diagnostics(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["synth", str(MISSIONS / "errors" / "unknown-name.spec")]) == 1
    err = capsys.readouterr().err
    assert "error: unknown name 'kitchn' [unknown-name]" in err and "did you mean 'kitchen'?" in err


def test_synth_robotics_flag_is_for_slugsin_only(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["synth", str(MISSIONS / "search_and_rescue.spec"), "--sys-init-robotics"]) == 2
    assert "--sys-init-robotics is for .slugsin files" in capsys.readouterr().err


def test_synth_on_another_suffix_is_a_usage_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    other = tmp_path / "game.txt"
    other.write_text("x")
    assert main(["synth", str(other)]) == 2
    assert "expected a .slugsin file or a .spec mission" in capsys.readouterr().err


# ---------------------------------------------------------------- verdict alone, explanation, limits


def test_only_realizability_prints_the_verdict_alone(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["synth", str(SLUGS / "unrealizable1.slugsin"), "--only-realizability"]) == 1
    captured = capsys.readouterr()
    assert (captured.out, captured.err) == ("unrealizable\n", "")
    assert main(["synth", str(MISSIONS / "firefighting_unrealizable.spec"), "--only-realizability"]) == 1
    assert capsys.readouterr().out == "unrealizable\n"


def test_explain_asks_for_the_explanation(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["synth", str(SLUGS / "unrealizable1.slugsin"), "--explain"]) == 1
    captured = capsys.readouterr()
    assert captured.out == "unrealizable\n" and "hindsight synth:" in captured.err
    assert main(["synth", str(MISSIONS / "firefighting_unrealizable.spec"), "--no-explain"]) == 1
    assert capsys.readouterr().err == ""


def exponential_slugsin(n: int) -> str:
    """A safety rule whose BDD has 2^n nodes in our variable order (x_i' = y_i' for every i, one line)."""
    xs, ys = [f"x{i}" for i in range(n)], [f"y{i}" for i in range(n)]
    formula = "1"
    for x, y in zip(xs, ys, strict=True):
        formula = f"& ! ^ {x}' {y}' {formula}"
    return "[INPUT]\n" + "\n".join(xs) + "\n[OUTPUT]\n" + "\n".join(ys) + f"\n[SYS_TRANS]\n{formula}\n"


def test_a_timeout_stops_the_solve_with_one_line_and_writes_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    spec = tmp_path / "big.slugsin"
    spec.write_text(exponential_slugsin(24))  # minutes of work without a limit
    out = tmp_path / "out"
    assert main(["synth", str(spec), "-o", str(out), "--timeout", "0.5"]) == LIMIT
    captured = capsys.readouterr()
    assert captured.out == ""
    (line,) = captured.err.splitlines()
    assert line.startswith("hindsight synth: stopped at the timeout of 0.5 s: ")
    assert "live BDD nodes" in line
    assert not out.exists()


def test_a_memory_limit_stops_the_solve_inside_cudd(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from hindsight.backends.solver.limits import MB, resident_bytes

    spec = tmp_path / "big.slugsin"
    spec.write_text(exponential_slugsin(24))  # 2^24 nodes: about 600 MB
    bound = resident_bytes() // MB + 24
    assert main(["synth", str(spec), "--only-realizability", "--max-memory", str(bound)]) == LIMIT
    (line,) = capsys.readouterr().err.splitlines()
    assert line.startswith(f"hindsight synth: stopped at the memory limit of {bound} MB: ")
    assert "while encoding the spec" in line


def test_limits_that_are_not_reached_change_nothing(
    copy_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    plain, limited = tmp_path / "plain", tmp_path / "limited"
    assert main(["synth", str(copy_file), "-o", str(plain)]) == 0
    assert (
        main(["synth", str(copy_file), "-o", str(limited), "--timeout", "600", "--max-memory", "4000"]) == 0
    )
    assert (plain / "copy.json").read_text() == (limited / "copy.json").read_text()


@pytest.mark.parametrize("value", ["0", "-1", "soon"])
def test_limits_must_be_positive_numbers(
    value: str, copy_file: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as exit_:
        main(["synth", str(copy_file), "--timeout", value])
    assert exit_.value.code == 2
    assert "expected a positive number" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("limit", "stopped", "run_starts"),
    [
        (
            ("--timeout", "0.000001"),
            "stopped at the timeout of 1e-06 s",
            "stopped at the timeout of 1e-06 s: ",
        ),
        (
            ("--max-states", "2"),
            "stopped at the state budget of 2 states: the spec is realizable",
            "stopped at the state budget of 2 states: ",
        ),
    ],
    ids=["timeout", "state budget"],
)
def test_compile_synth_and_run_take_the_limits_too(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    limit: tuple[str, str],
    stopped: str,
    run_starts: str,
) -> None:
    out = tmp_path / "compiled"
    mission = MISSIONS / "search_and_rescue.spec"
    assert main(["compile", str(mission), "-o", str(out), "--synth", *limit]) == LIMIT
    assert stopped in capsys.readouterr().err
    assert not out.exists()  # not even the compiled files: nothing is half-written
    ran = tmp_path / "ran"
    scenario = MISSIONS / "search_and_rescue.scenario.yaml"
    assert main(["run", str(scenario), "-o", str(ran), *limit]) == LIMIT
    (line,) = [line for line in capsys.readouterr().err.splitlines() if "stopped" in line]
    assert line.startswith(f"hindsight run: {run_starts}")
    assert not ran.exists()


FIREFIGHTING = SLUGS / "firefighting.slugsin"  # realizable: 53 states, 1 initial


def test_a_state_budget_stops_the_extraction_with_one_line_and_writes_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    fresh, kept = tmp_path / "fresh", tmp_path / "kept"
    assert main(["synth", str(FIREFIGHTING), "-o", str(fresh), "--max-states", "10"]) == LIMIT
    captured = capsys.readouterr()
    assert captured.out == ""
    (line,) = captured.err.splitlines()
    assert line.startswith(
        "hindsight synth: stopped at the state budget of 10 states: the spec is realizable, and its"
        " automaton has more states (11 found in "
    )  # 11: the extraction stops at the first state past the budget, not at the next STATE_CHECK
    assert line.endswith(
        "raise --max-states, or write the strategy as BDDs: synth --ranks (the fixpoint's iterates)"
        " or synth --symbolic (the moves)"
    )
    assert not fresh.exists()
    kept.mkdir()
    (kept / "old.txt").write_text("old")
    assert main(["synth", str(FIREFIGHTING), "-o", str(kept), "--max-states", "52"]) == LIMIT
    assert "(53 found in " in capsys.readouterr().err
    assert [path.name for path in kept.iterdir()] == ["old.txt"]


def test_a_state_budget_at_or_above_the_automaton_changes_nothing(tmp_path: Path) -> None:
    plain = tmp_path / "plain"
    assert main(["synth", str(FIREFIGHTING), "-o", str(plain)]) == 0
    assert len(json.loads((plain / "firefighting.json").read_text())["states"]) == 53
    for budget in ("53", "1000000"):
        limited = tmp_path / budget
        assert main(["synth", str(FIREFIGHTING), "-o", str(limited), "--max-states", budget]) == 0
        assert sorted(p.name for p in plain.iterdir()) == sorted(p.name for p in limited.iterdir())
        for name in ("firefighting.json", "firefighting.aut", "firefighting.dot"):
            assert (plain / name).read_text() == (limited / name).read_text()


@pytest.mark.parametrize("value", ["0", "-3", "1.5", "many", str(10**12 + 1)])
def test_a_state_budget_must_be_a_positive_integer(
    value: str, copy_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as exit_:
        main(["synth", str(copy_file), "-o", str(tmp_path / "out"), "--max-states", value])
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert "usage: hindsight synth" in err
    wanted = "expected a positive number of states, at most 1,000,000,000,000"
    assert f"argument --max-states: {wanted}, got '{value}'" in err


@pytest.mark.parametrize(
    ("extra", "needs"),
    [
        (["--only-realizability", "-o", "OUT"], "no --only-realizability"),
        (["--symbolic", "-o", "OUT"], "no --symbolic"),
        ([], "-o DIR"),
    ],
)
def test_a_state_budget_where_no_automaton_is_made_is_a_usage_error(
    extra: list[str], needs: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out"
    args = [str(out) if word == "OUT" else word for word in extra]
    assert main(["synth", str(FIREFIGHTING), "--max-states", "10", *args]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err == (
        f"hindsight synth: error: --max-states bounds the automaton written to -o DIR: it needs {needs}\n"
    )
    assert not out.exists()


def test_compile_takes_the_state_budget_only_with_synth(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "compiled"
    mission = MISSIONS / "search_and_rescue.spec"
    assert main(["compile", str(mission), "-o", str(out), "--max-states", "2"]) == 2
    assert capsys.readouterr().err == (
        "hindsight compile: error: --max-states bounds the automaton of --synth: it needs --synth\n"
    )
    assert not out.exists()
