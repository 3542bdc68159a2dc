"""Determinism (STYLE 16): every bundled spec compiles to the same bytes twice, and under any hash seed."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from tests import golden_update as golden

SPECS = golden.spec_paths()
# make test compiles these twice in one process (memories, re-synthesis, an unrealizable core, LTLMoP's
# forms, an error); make fuzz every bundled spec
TWICE = {
    "specs/firefighting_unrealizable.spec",
    "specs/thesis/listing2_classroom.spec",
    "specs/thesis/listing3_restaurant.spec",
    "specs/ltlmop_forms.spec",
}
SYNTH = ("--synth",)
# One process compiles every bundled spec through the command line (with --synth when the solver is
# installed), each into its own directory, and saves the exit code and stderr beside the files.
SCRIPT = """
import contextlib, io, pathlib, sys
from hindsight import cli
root, synth = pathlib.Path(sys.argv[1]), sys.argv[2:3] if sys.argv[2] == "--synth" else []
for index, spec in enumerate(sys.argv[2 + len(synth):]):
    out = root / str(index)
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        code = cli.main(["compile", spec, "-o", str(out / "files"), *synth])
    out.mkdir(parents=True, exist_ok=True)
    (out / "status.txt").write_text(f"exit: {code}\\n{err.getvalue()}")
"""


def snapshot(directory: Path) -> dict[str, bytes]:
    return {p.relative_to(directory).as_posix(): p.read_bytes() for p in directory.rglob("*") if p.is_file()}


@pytest.mark.parametrize(
    "spec",
    [s if s in TWICE or golden.is_error_spec(s) else pytest.param(s, marks=pytest.mark.slow) for s in SPECS],
)
def test_compiling_twice_gives_the_same_output(spec: str) -> None:
    """The goldens' own run (computed once per process, shared with test_golden) against a second one."""
    if golden.is_error_spec(spec):
        assert golden.cached_expected_error(spec) == golden.expected_error(spec)
    else:
        assert golden.cached_expected_files(spec) == golden.expected_files(spec)


@pytest.mark.slow  # two processes compile every bundled spec
def test_outputs_do_not_depend_on_the_hash_seed(tmp_path: Path) -> None:
    outputs = []
    for seed in ("0", "12345"):
        root = tmp_path / seed
        # Pictures are not compared, and drawing them takes seconds: hide Graphviz.
        path = golden.path_without_graphviz(os.environ.get("PATH", ""))
        environment = {**os.environ, "PYTHONHASHSEED": seed, "PATH": path, "HINDSIGHT_DOT": "none"}
        subprocess.run(
            [sys.executable, "-c", SCRIPT, str(root), *SYNTH, *SPECS],
            cwd=golden.REPO,
            env=environment,
            check=True,
        )
        outputs.append(snapshot(root))
    first, second = outputs
    assert sorted(first) == sorted(second)
    assert len([name for name in first if name.endswith("status.txt")]) == len(SPECS)
    different = sorted(name for name in first if first[name] != second[name])
    assert not different, f"these outputs depend on PYTHONHASHSEED: {different}"
    assert any(name.endswith(".slugsin") for name in first), "the compiled files are compared, not just logs"
