"""Input hardening: hostile or odd files get a short, located error and never a traceback."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from hindsight.compiler.diagnostics import Diagnostic, render
from hindsight.compiler.source import Source, Span
from tests.in_process import Ran, hindsight


def _rendered(text: str, start: int, end: int) -> str:
    source = Source("x.yaml", text)
    return render(Diagnostic("error", "map-syntax", "bad", source, Span(start, end)))


def test_a_span_over_many_lines_shows_only_its_first_line() -> None:
    text = "root:x:0:0:root:/root:/bin/bash\nsecret:x:1:1::/:/bin/sh\nmore:x\n"
    shown = _rendered(text, 0, len(text))
    assert "secret" not in shown and "more" not in shown
    assert "     1 | root:x:0:0:root:/root:/bin/bash\n" in shown


def test_a_long_line_is_cut_short_with_an_ellipsis() -> None:
    text = "k: " + "v" * 5000 + "\n"
    shown = _rendered(text, 0, len(text) - 1)
    source_line = shown.splitlines()[1]
    assert source_line.endswith("...") and len(source_line) < 140


def test_control_bytes_are_shown_escaped_with_carets_under_them() -> None:
    text = "PATH=/bin\0HOME=/root\0\n"
    start = text.index("HOME")
    shown = _rendered(text, start, start + 4)
    assert "\0" not in shown
    assert "     1 | PATH=/bin\\x00HOME=/root\\x00\n" in shown
    assert shown.splitlines()[2] == "       | " + " " * len("PATH=/bin\\x00") + "^^^^"


# ---------------------------------------------------------------- defects 1-2: what a spec may read

MAPS = Path(__file__).resolve().parent.parent / "specs" / "maps"


def _hindsight(*words: str, env: dict[str, str] | None = None) -> Ran:
    environment = {key: value for key, value in os.environ.items() if key != "HINDSIGHT_ROOT"}
    environment.update(env or {})
    return hindsight(*words, env=environment)


def _spec(folder: Path, map_line: str) -> Path:
    spec = folder / "m.spec"
    spec.write_text(f"map: {map_line}\nactions: [beep]\n---\nAlways beep.\n", encoding="utf-8")
    return spec


def test_a_map_that_is_a_device_is_refused_at_the_map_value(tmp_path: Path) -> None:
    result = _hindsight("explain", str(_spec(tmp_path, "/dev/zero")))
    assert result.returncode == 1, result.stderr
    assert "[file-not-regular]" in result.stderr and "m.spec:1:6:" in result.stderr


def test_a_map_that_is_not_a_map_prints_one_line_at_most(tmp_path: Path) -> None:
    secret = tmp_path / "passwd"
    secret.write_text("root:x:0:0:root:/root:/bin/bash\nsecret:x:1:1::/:/bin/sh\n" * 50, encoding="utf-8")
    result = _hindsight("explain", str(_spec(tmp_path, str(secret))))
    assert result.returncode == 1 and "Traceback" not in result.stderr
    assert "secret:x" not in result.stderr


def test_a_map_outside_the_root_is_refused(tmp_path: Path) -> None:
    inside = tmp_path / "inside"
    inside.mkdir()
    (tmp_path / "maps").mkdir()
    shutil.copy(MAPS / "firefighting.map.yaml", tmp_path / "maps" / "house.map.yaml")
    spec = _spec(inside, "../maps/house.map.yaml")
    assert _hindsight("explain", str(spec)).returncode == 0  # no root: the ../maps/ reference works
    for words, env in (
        (("--root", str(inside)), None),
        ((), {"HINDSIGHT_ROOT": str(inside)}),
    ):
        result = _hindsight("explain", *words, str(spec), env=env)
        assert result.returncode == 1 and "[path-outside-root]" in result.stderr, result.stderr
    (inside / "link.map.yaml").symlink_to(tmp_path / "maps" / "house.map.yaml")
    result = _hindsight("explain", "--root", str(inside), str(_spec(inside, "link.map.yaml")))
    assert "[path-outside-root]" in result.stderr
    assert _hindsight("explain", "--root", str(tmp_path), str(spec)).returncode == 0


def test_a_spec_that_is_a_device_is_refused(tmp_path: Path) -> None:
    (tmp_path / "z.spec").symlink_to("/dev/zero")
    result = _hindsight("compile", str(tmp_path / "z.spec"), "-o", str(tmp_path / "out"))
    assert result.returncode == 1 and "[file-not-regular]" in result.stderr, result.stderr


# ---------------------------------------------------------------- defect 4: deep and long input


@pytest.mark.parametrize(
    "sentence",
    ["Always " + " or ".join(["siren"] * 400), "Always " + "not " * 1200 + "siren"],
)
def test_a_sentence_nested_deep_works_or_is_a_located_error(tmp_path: Path, sentence: str) -> None:
    spec = tmp_path / "deep.spec"
    spec.write_text(f"actions: [siren]\n---\n{sentence}.\n", encoding="utf-8")
    result = _hindsight("explain", str(spec))
    # deep or long input either works or is refused where it is (the passes are being made iterative)
    assert result.returncode in (0, 1) and "Traceback" not in result.stderr, result.stderr
    if result.returncode == 1:
        assert "deep.spec:3:1: error: this sentence nests" in result.stderr and "[too-deep]" in result.stderr


def test_a_chain_within_the_limit_goes_through_every_backend(tmp_path: Path) -> None:
    spec = tmp_path / "long.spec"
    chain = " or ".join(["siren"] * 190)
    spec.write_text(
        f"actions: [siren]\n---\nAlways {chain}.\nAlways {'not ' * 190}siren.\n", encoding="utf-8"
    )
    result = _hindsight("compile", str(spec), "-o", str(tmp_path / "out"), "--synth", "--check")
    assert result.returncode == 0, result.stderr


def test_the_dump_of_a_deep_tree_does_not_recurse() -> None:
    from hindsight.compiler import syntax

    node: object = syntax.Name("siren")
    for _ in range(5000):
        node = syntax.Not(node)
    assert syntax.dump(node).count("Not(") == 5000


@pytest.mark.parametrize(
    "points",
    ["[" * 100_000 + "]" * 100_000, "[" * 300 + "]" * 300],
)
def test_a_map_nested_too_deep_is_a_located_error(tmp_path: Path, points: str) -> None:
    (tmp_path / "deep.map.yaml").write_text(f"regions: {points}\n", encoding="utf-8")
    result = _hindsight("explain", str(_spec(tmp_path, "deep.map.yaml")))
    assert result.returncode == 1, result.stderr
    assert "deep.map.yaml:1:" in result.stderr and "[too-deep]" in result.stderr


def test_a_json_automaton_nested_too_deep_is_refused(tmp_path: Path) -> None:
    (tmp_path / "deep.json").write_text("[" * 100_000 + "]" * 100_000, encoding="utf-8")
    spec = _spec(tmp_path, "x")
    spec.write_text("actions: [beep]\n---\nAlways beep.\n", encoding="utf-8")
    result = _hindsight("verify", str(tmp_path / "deep.json"), str(spec))
    assert result.returncode == 2 and "nested more than 50 levels deep" in result.stderr, result.stderr
    from hindsight.backends.automaton_json import read_automaton_json

    text = '{"a": "[[[[' + "[" * 80 + '", "format": 1}'  # brackets inside a string do not count
    with pytest.raises(Exception, match="not a hindsight"):
        read_automaton_json(text)


# ---------------------------------------------------------------- defect 11: messages


def test_an_invisible_character_is_named_by_its_code_point(tmp_path: Path) -> None:
    spec = tmp_path / "zw.spec"
    spec.write_text("actions: [a]\n---\nAlways \u200ba.\n", encoding="utf-8")
    result = _hindsight("explain", str(spec))
    assert result.returncode == 1
    assert "unexpected invisible character U+200B (ZERO WIDTH SPACE)" in result.stderr, result.stderr
    assert "\u200b" not in result.stderr and "Always \\u200ba." in result.stderr


def test_a_reserved_word_as_a_group_name_says_so(tmp_path: Path) -> None:
    spec = tmp_path / "all.spec"
    spec.write_text("actions: [a]\n---\nGroup All is a\nAlways a.\n", encoding="utf-8")
    result = _hindsight("explain", str(spec))
    assert result.returncode == 1
    assert "all.spec:3:7: error: 'All' is a reserved word of the language" in result.stderr, result.stderr
    assert "e.g. 'All_places'" in result.stderr


def test_a_library_log_line_does_not_reach_the_user() -> None:
    spec = Path(__file__).resolve().parent.parent / "specs" / "firefighting.spec"
    script = (
        "import contextlib, io, logging, sys\n"
        "from hindsight import cli\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        f"    code = cli.main(['explain', {str(spec)!r}])\n"
        "logging.getLogger('dd.cudd').warning('Call to `BDD.let` with no effect: `defs` is empty.')\n"
        "sys.exit(code)\n"
    )
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0 and "BDD.let" not in result.stderr, result.stderr


@pytest.mark.parametrize("suffix", [".slugsin", ".json", ".aut"])
def test_a_slugsin_or_automaton_linked_to_a_device_is_refused(tmp_path: Path, suffix: str) -> None:
    (tmp_path / f"z{suffix}").symlink_to("/dev/zero")
    spec = _spec(tmp_path, "x")
    spec.write_text("actions: [beep]\n---\nAlways beep.\n", encoding="utf-8")
    words = (
        ["synth", str(tmp_path / "z.slugsin")]
        if suffix == ".slugsin"
        else ["verify", str(tmp_path / f"z{suffix}"), str(spec)]
    )
    result = _hindsight(*words)
    assert result.returncode == 2 and "is a device, not a regular file" in result.stderr, result.stderr


# ---------------------------------------------------------------- defect 9: coordinates


def test_a_point_far_outside_the_range_is_a_located_error(tmp_path: Path) -> None:
    far = "[[0, 0], [1e300, 0], [1e300, 1e300], [0, 1e300]]"
    (tmp_path / "big.map.yaml").write_text(f"regions:\n  - name: a\n    points: {far}\n", encoding="utf-8")
    result = _hindsight("explain", str(_spec(tmp_path, "big.map.yaml")))
    assert result.returncode == 1 and "RuntimeWarning" not in result.stderr, result.stderr
    assert "big.map.yaml:3:22: error: a point of region 'a' lies outside the map's range" in result.stderr


# ---------------------------------------------------------------- defect 7: empty input


def test_an_empty_slugsin_is_an_error_and_one_without_formulas_a_warning(tmp_path: Path) -> None:
    (tmp_path / "e.slugsin").write_text(" \n\n", encoding="utf-8")
    result = _hindsight("synth", str(tmp_path / "e.slugsin"), "-o", str(tmp_path / "e"))
    assert result.returncode == 1 and "is empty" in result.stderr, result.stderr
    (tmp_path / "n.slugsin").write_text("[INPUT]\na\n[OUTPUT]\nb\n", encoding="utf-8")
    result = _hindsight("synth", str(tmp_path / "n.slugsin"), "-o", str(tmp_path / "n"))
    assert result.returncode == 0 and "warning: " in result.stderr and "has no formulas" in result.stderr


# ---------------------------------------------------------------- defect 1: every reader, the cap itself

REPO = MAPS.parent.parent


@pytest.mark.parametrize("cap", ["lots", "0", "-1", "nan", "inf", "1e30"])
def test_a_malformed_size_cap_is_a_usage_error_before_anything_is_read(
    cap: str, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    from hindsight.cli import main

    monkeypatch.setenv("HINDSIGHT_MAX_FILE_MB", cap)
    with pytest.raises(SystemExit) as stopped:
        main(["compile", str(REPO / "specs" / "firefighting.spec")])
    assert stopped.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("hindsight: error: HINDSIGHT_MAX_FILE_MB must be a number of megabytes") and (
        "internal error" not in err
    ), err


@pytest.mark.parametrize(
    "words",
    [
        ["run", "specs/firefighting.scenario.yaml"],
        ["explain", "specs/firefighting.spec"],
        ["synth", "bench/slugs/unrealizable1.slugsin"],
        ["import-ltlmop", "specs/ltlmop/compat/compat.spec"],
        ["verify", "x.json", "specs/firefighting.spec"],
    ],
)
def test_every_command_refuses_a_malformed_cap_with_exit_2(words: list[str]) -> None:
    result = hindsight(*words, cwd=REPO, env={**os.environ, "HINDSIGHT_MAX_FILE_MB": "twelve"})
    assert result.returncode == 2 and "HINDSIGHT_MAX_FILE_MB" in result.stderr, result.stderr
    assert "internal error" not in result.stderr


def test_compile_check_reads_the_map_within_the_cap(monkeypatch: pytest.MonkeyPatch) -> None:
    from hindsight.compiler.pipeline import compile_file
    from hindsight.compiler.recheck import recheck_passes

    path = REPO / "specs" / "firefighting.spec"
    compilation = compile_file(path)
    source = Source(str(path), path.read_text(encoding="utf-8"))
    assert recheck_passes(source, compilation) == []
    monkeypatch.setenv("HINDSIGHT_MAX_FILE_MB", "0.0005")  # 524 bytes: the spec's map is larger
    assert recheck_passes(source, compilation) == [
        "after parse: the second run reported errors the first did not"
    ]


def test_an_ltlmop_region_file_that_is_a_device_is_a_located_error(tmp_path: Path) -> None:
    project = REPO / "specs" / "ltlmop" / "compat"
    shutil.copy(project / "compat.spec", tmp_path / "compat.spec")
    (tmp_path / "compat.regions").symlink_to("/dev/zero")
    result = _hindsight("explain", str(tmp_path / "compat.spec"))
    assert result.returncode == 1, result.stderr
    assert "is a device, not a regular file [ltlmop-region-file-missing]" in result.stderr, result.stderr
    assert f"{tmp_path / 'compat.spec'}:" in result.stderr  # located at the RegionFile line


# ---------------------------------------------------------------- defect 7: an empty mission


def test_a_mission_without_sentences_compiles_with_a_warning(tmp_path: Path) -> None:
    spec = tmp_path / "e.spec"
    spec.write_text("actions: [beep]\n---\n# nothing yet\n", encoding="utf-8")
    result = _hindsight("compile", str(spec), "-o", str(tmp_path / "out"))
    assert result.returncode == 0, result.stderr
    assert f"{spec}:2:1: warning: the mission has no sentences" in result.stderr
    assert "[empty-mission]" in result.stderr and "     2 | ---\n       | ^^^\n" in result.stderr


def test_an_empty_spec_file_is_an_error(tmp_path: Path) -> None:
    spec = tmp_path / "e.spec"
    spec.write_text("", encoding="utf-8")
    result = _hindsight("compile", str(spec), "-o", str(tmp_path / "out"))
    assert result.returncode == 1 and f"{spec}:1:1: error:" in result.stderr, result.stderr
    assert not (tmp_path / "out").exists()


# ---------------------------------------------------------------- defect 8: semantics between commands


def test_synth_of_a_compiled_slugsin_keeps_the_mission_semantics(tmp_path: Path) -> None:
    mission = REPO / "specs" / "firefighting.spec"
    env = {"HINDSIGHT_DOT": "none"}
    assert _hindsight("compile", str(mission), "-o", str(tmp_path / "c"), env=env).returncode == 0
    slugsin = tmp_path / "c" / "firefighting.slugsin"
    result = _hindsight("synth", str(slugsin), "-o", str(tmp_path / "s"), env=env)
    assert result.returncode == 0, result.stderr
    assert f"hindsight synth: {slugsin}: robotics initial semantics (as its header says)\n" in result.stderr
    verified = _hindsight("verify", str(tmp_path / "s" / "firefighting.json"), str(mission))
    assert verified.returncode == 0 and "(robotics semantics)" in verified.stdout, verified.stdout
    # the flag overrides the header; the result is then (rightly) not the mission's controller
    result = _hindsight("synth", str(slugsin), "--semantics", "standard", "-o", str(tmp_path / "t"), env=env)
    assert "standard initial semantics (as asked; the header says robotics)" in result.stderr
    verified = _hindsight("verify", str(tmp_path / "t" / "firefighting.json"), str(mission))
    assert verified.returncode == 1 and "built for standard initial semantics" in verified.stdout


def test_synth_refuses_contradicting_semantics_flags(tmp_path: Path) -> None:
    slugsin = tmp_path / "x.slugsin"
    slugsin.write_text("[INPUT]\na\n[OUTPUT]\nb\n[SYS_TRANS]\n| ! a b'\n", encoding="utf-8")
    result = _hindsight("synth", str(slugsin), "--sys-init-robotics", "--semantics", "standard")
    assert result.returncode == 2 and "contradicts --semantics standard" in result.stderr
