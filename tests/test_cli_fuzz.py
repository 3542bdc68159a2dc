"""The command line under random flag combinations and odd files or output paths (the fuzz campaign).

hypothesis picks a subcommand, a subset of its options with values, input files (a small mission, a
broken one, binary bytes, an empty file, a directory, a missing path, the mission's own slugsin and
automaton, garbage JSON, scenarios that stop before simulating) and output paths (new, existing, a
file, under /proc, under /dev/null). Every run must end with an exit code of the documented set and
no internal error or traceback. A quick slice runs in `make test`; under `make fuzz` these command
lines are the campaign's "command line" reader (tests/test_fuzz_campaign.py), which counts them.
"""

from __future__ import annotations

import contextlib
import io
import os
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hindsight import cli

DOCUMENTED_EXITS = {0, 1, 2, 4, 141}  # 4: a limit (--timeout, --max-memory) stopped a solve (docs/solver.md)

MISSION = (
    "sensors: [s]\nactions: [a]\ninitial: robotics\n---\n"
    "If you are sensing s then do a\nInfinitely often do a\n"
)
BROKEN = "sensors: [s]\nactions: [a]\n---\nIf you are sensing s then a\nVisit nowhere\n"
UNREALIZABLE = "sensors: [s]\nactions: [a]\n---\nAlways do a\nAlways not a\n"


def _workspace(root: Path) -> dict[str, str]:
    """Write the inputs once; return name -> path."""
    files = {
        "mission.spec": MISSION,
        "broken.spec": BROKEN,
        "unrealizable.spec": UNREALIZABLE,
        "empty.spec": "",
        "garbage.json": '{"states": [1, 2',
        "empty.slugsin": "",
        "broken.slugsin": "[INPUT]\ns\n[SYS_TRANS]\n& a\n",
        # scenarios that stop before a simulation starts (a real run takes seconds)
        "empty.scenario.yaml": "",
        "garbage.scenario.yaml": "spec: [mission.spec\n",
        "nospec.scenario.yaml": "spec: missing.spec\nstart: a\nduration: 1\n",
        "typo.scenario.yaml": "spec: mission.spec\nstart: a\nduraton: 1\n",
        "broken.scenario.yaml": "spec: broken.spec\nstart: a\nduration: 1\n",
    }
    for name, text in files.items():
        (root / name).write_text(text, encoding="utf-8")
    (root / "binary.spec").write_bytes(b"\xff\xfe\x00---\n\x81")
    (root / "binary.slugsin").write_bytes(b"[INPUT]\n\xff\n")
    (root / "folder.spec").mkdir()
    (root / "a-file").write_text("not a directory", encoding="utf-8")
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        assert cli.main(["compile", str(root / "mission.spec"), "-o", str(root / "built"), "--synth"]) == 0
    paths = {name: str(root / name) for name in [*files, "binary.spec", "binary.slugsin", "folder.spec"]}
    paths["mission.slugsin"] = str(root / "built" / "mission.slugsin")
    paths["mission.json"] = str(root / "built" / "mission.json")
    paths["mission.aut"] = str(root / "built" / "mission.aut")
    paths["missing.spec"] = str(root / "missing.spec")
    project = Path(__file__).resolve().parent.parent / "specs" / "ltlmop" / "compat"
    for name in ("compat.spec", "compat.regions"):
        (root / name).write_text((project / name).read_text(encoding="utf-8"), encoding="utf-8")
        paths[name] = str(root / name)
    return paths


def _outputs(root: Path) -> list[str]:
    return [
        str(root / "out"),
        str(root / "built"),
        str(root / "a-file"),
        str(root / "a-file" / "below"),
        "/proc/hindsight-fuzz/out",
        "/dev/null/out",
        str(root / "deep" / "er" / "out"),
        "/sys/hindsight-fuzz",  # a read-only file system, even for root
        "/dev/full",
        "",
        "-",
        str(root / ("x" * 300)),  # a name longer than the file system takes
        str(root / "new\nline out"),
        str(root / "nul\0byte"),
        str(root / "ünï çødé"),
    ]


@st.composite
def command_lines(draw: st.DrawFn, paths: dict[str, str], outputs: list[str]) -> list[str]:
    """Draw one command line."""
    specs = [p for n, p in paths.items() if n.endswith(".spec")]
    anything = sorted(paths.values())
    scenarios = [p for n, p in paths.items() if n.endswith(".scenario.yaml")] + [paths["binary.spec"]]
    command = draw(
        st.sampled_from(
            ["compile", "explain", "synth", "verify", "run", "import-ltlmop", "export-ltlmop", "bogus"]
        )
    )
    argv = [command]
    flags: list[list[str]] = []
    number = st.sampled_from(["0", "0.01", "5", "-1", "nan", "inf", "x", "1e400", ""])
    roots = st.sampled_from(
        [str(Path(paths["mission.spec"]).parent), "/", "/nonexistent", paths["mission.spec"]]
    )
    shared = [["--root", draw(roots)], ["--timeout", draw(number)], ["--max-memory", draw(number)]]
    match command:
        case "compile":
            argv.append(draw(st.sampled_from(specs)))
            flags = [
                ["-o", draw(st.sampled_from(outputs))],
                ["--emit", draw(st.sampled_from(["gr1", "slugsin,smv", "nope", ",", "explain-json"]))],
                ["--dump-after", draw(st.sampled_from(["parse", "encode_regions", "no_pass"]))],
                ["--check"],
                ["--synth"],
                *shared,
            ]
        case "explain":
            argv.append(draw(st.sampled_from(specs)))
            flags = [["--json"], shared[0]]
        case "synth":
            argv.append(draw(st.sampled_from(anything)))
            flags = [
                ["-o", draw(st.sampled_from(outputs))],
                ["--only-realizability"],
                ["--sys-init-robotics"],
                ["--json-slugs"],
                ["--no-reorder"],
                ["--semantics", draw(st.sampled_from(["robotics", "standard", "other"]))],
                ["--explain"],
                ["--no-explain"],
                ["--no-progress"],
                ["--counter-strategy", draw(st.sampled_from([*outputs, str(Path(outputs[0]) / "c.json")]))],
                *shared,
            ]
        case "verify":
            argv += [draw(st.sampled_from(anything)), draw(st.sampled_from(anything))]
            flags = [
                ["--slugs-json"],
                ["--semantics", draw(st.sampled_from(["robotics", "standard", "other"]))],
                ["--max-problems", draw(st.sampled_from(["0", "3", "-1", "x"]))],
                shared[0],
            ]
        case "run":
            argv.append(draw(st.sampled_from(scenarios)))
            flags = [
                ["-o", draw(st.sampled_from(outputs))],
                ["--no-picture"],
                ["--automaton", draw(st.sampled_from(anything))],
                ["--slugs-json"],
                ["--html"],
                *shared,
            ]
        case "import-ltlmop" | "export-ltlmop":
            argv.append(draw(st.sampled_from(anything)))
            flags = [["-o", draw(st.sampled_from(outputs))], ["--scale", draw(number)]]
        case _:
            flags = [["--help"], ["-x"]]
    chosen = draw(st.lists(st.sampled_from(range(len(flags))), unique=True, max_size=len(flags)))
    for index in chosen:
        argv += flags[index]
    return argv


def _run(argv: list[str]) -> tuple[int, str]:
    err = io.StringIO()
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
        try:
            code = cli.main(argv)
        except SystemExit as exit_:  # argparse: a usage error or --help
            code = exit_.code if isinstance(exit_.code, int) else 2
    return code, err.getvalue()


def _campaign(tmp_path: Path, examples: int) -> int:
    paths = _workspace(tmp_path)
    outputs = _outputs(tmp_path)
    tried = 0

    @settings(
        max_examples=examples,
        deadline=None,
        database=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
    )
    @given(command_lines(paths, outputs))
    def check(argv: list[str]) -> None:
        nonlocal tried
        tried += 1
        code, stderr = _run(argv)
        assert code in DOCUMENTED_EXITS, f"{argv}: exit {code}\n{stderr}"
        assert "internal error" not in stderr and "Traceback" not in stderr, f"{argv}:\n{stderr}"

    cwd = Path.cwd()
    os.chdir(tmp_path)  # a relative default output (build/...) lands in the sandbox
    try:
        check()
    finally:
        os.chdir(cwd)
    return tried


def test_random_command_lines_end_with_a_documented_exit(tmp_path: Path) -> None:
    assert _campaign(tmp_path, 30) >= 30
