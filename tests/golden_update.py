"""The golden files: what every bundled spec compiles to, computed here, and `make golden` to rewrite them.

In: `specs/**/*.spec` and `specs/**/*.scenario.yaml`. Out: for a spec `specs/X.spec`, `golden/X/` with
`<pass>.txt` (the dump after each pass), every file `hindsight compile --synth` writes (text targets and
automaton files; never pictures, which are not drawn here) and `run.txt` (its exit code, stdout and
stderr). For `specs/errors/Y.spec`, `golden/errors/Y.txt`: the line `exit: N`, then the exact stderr.
For a scenario `specs/Z.scenario.yaml`, `golden/scenarios/Z/`: every file `hindsight run` writes but
the PNG (the trace, what the picture shows as `NAME.picture.json`, the first automaton, each
re-synthesis's mission and automaton) and `run.txt`.
`python -m tests.golden_update` rewrites every golden, deletes orphans and prints what changed;
tests/test_golden.py compares. The LTLMoP projects' goldens (golden/ltlmop/) are rewritten too, by
tests/test_ltlmop_golden.py's writer, which also compares them.
"""

from __future__ import annotations

import contextlib
import functools
import os
import shutil
import sys
import tempfile
from collections.abc import Iterator
from pathlib import Path

from hindsight import cli
from hindsight.backends.automaton_dot import RENDERER_ENV
from hindsight.compiler.pipeline import PASS_NAMES, compile_file
from tests.in_process import hindsight

REPO = Path(__file__).resolve().parent.parent
SPECS = REPO / "specs"
GOLDEN = REPO / "golden"
ERRORS = "errors"
PICTURES = (".png", ".svg", ".pdf")


# specs/ltlmop/ holds LTLMoP projects, golden/ltlmop/ their goldens (tests/test_ltlmop_golden.py).
LTLMOP = "ltlmop"


def spec_paths() -> list[str]:
    """Return every bundled spec (not the LTLMoP projects), relative to the repository, in sorted order."""
    paths = (path for path in SPECS.rglob("*.spec") if not path.is_relative_to(SPECS / LTLMOP))
    return sorted(path.relative_to(REPO).as_posix() for path in paths)


def scenario_paths() -> list[str]:
    """Return every bundled scenario, relative to the repository, in sorted order."""
    return sorted(path.relative_to(REPO).as_posix() for path in SPECS.rglob("*.scenario.yaml"))


def scenario_golden_path(scenario: str) -> Path:
    """Return the golden directory of a scenario: golden/scenarios/<its path under specs/, no suffix>."""
    relative = Path(scenario).relative_to("specs").as_posix().removesuffix(".scenario.yaml")
    return GOLDEN / "scenarios" / relative


def expected_scenario_files(scenario: str) -> dict[str, str]:
    """Return the golden files of a scenario: what `hindsight run` writes (the picture's data, not its
    pixels), and run.txt."""
    with tempfile.TemporaryDirectory() as directory:
        output = Path(directory) / "out"
        code, stdout, stderr = run_cli("run", scenario, "-o", str(output))
        files = {
            path.relative_to(output).as_posix(): path.read_text(encoding="utf-8")
            for path in sorted(output.rglob("*"))
            if path.is_file() and path.suffix not in PICTURES
        }
    stdout = stdout.replace(str(output), "OUT")
    files["run.txt"] = f"exit: {code}\nstdout:\n{stdout}stderr:\n{stderr}"
    return files


cached_expected_scenario_files = functools.cache(expected_scenario_files)


def is_error_spec(spec: str) -> bool:
    """Tell whether a spec is an error case (`specs/errors/*.spec`), whose golden is its stderr."""
    return Path(spec).parent.as_posix() == f"specs/{ERRORS}"


def golden_path(spec: str) -> Path:
    """Return the golden directory of a spec, or the golden file of an error spec."""
    relative = Path(spec).relative_to("specs").with_suffix("")
    return GOLDEN / (relative.as_posix() + ".txt" if is_error_spec(spec) else relative)


@contextlib.contextmanager
def in_repo() -> Iterator[None]:
    """Run with the repository as working directory, so paths in messages are relative to it."""
    before = Path.cwd()
    os.chdir(REPO)
    try:
        yield
    finally:
        os.chdir(before)


def run_cli(*argv: str) -> tuple[int, str, str]:
    """Run the command line in this process, drawing no pictures; return (exit code, stdout, stderr)."""
    with no_pictures():
        ran = hindsight(*argv, cwd=REPO)
    return ran.returncode, ran.stdout, ran.stderr


def path_without_graphviz(path: str) -> str:
    """Return a PATH without the directories that hold Graphviz's `dot`."""
    return os.pathsep.join(d for d in path.split(os.pathsep) if d and not shutil.which("dot", path=d))


@contextlib.contextmanager
def no_pictures() -> Iterator[None]:
    """Draw no pictures for a while: pictures are no goldens, and laying them out takes seconds."""
    before = os.environ.get("PATH", "")
    renderer = os.environ.get(RENDERER_ENV)
    os.environ["PATH"] = path_without_graphviz(before)
    os.environ[RENDERER_ENV] = "none"
    try:
        yield
    finally:
        os.environ["PATH"] = before
        if renderer is None:
            del os.environ[RENDERER_ENV]
        else:
            os.environ[RENDERER_ENV] = renderer


def expected_error(spec: str) -> str:
    """Return the golden text of an error spec: `exit: N`, then the stderr of `hindsight compile`."""
    with tempfile.TemporaryDirectory() as directory:
        code, _, stderr = run_cli("compile", spec, "-o", str(Path(directory) / "out"))
    return f"exit: {code}\n{stderr}"


def expected_files(spec: str) -> dict[str, str]:
    """Return the golden files of a spec: pass dumps, every written file, and stderr if not empty."""
    with in_repo():
        compilation = compile_file(spec)
    files = {f"{name}.txt": dump for name, dump in compilation.dumps}
    assert tuple(name for name, _ in compilation.dumps) == PASS_NAMES
    with tempfile.TemporaryDirectory() as directory:
        output = Path(directory) / "out"
        code, stdout, stderr = run_cli("compile", spec, "-o", str(output), "--synth")
        unrealizable = code == cli.SPEC_ERROR and stdout.startswith("unrealizable")
        assert code == cli.OK or unrealizable, f"{spec} does not compile (exit {code}):\n{stderr}"
        for path in sorted(output.rglob("*")):
            if path.is_file() and path.suffix not in PICTURES:
                files[path.relative_to(output).as_posix()] = path.read_text(encoding="utf-8")
    files["run.txt"] = f"exit: {code}\nstdout:\n{stdout}stderr:\n{stderr}"
    return files


cached_expected_files = functools.cache(expected_files)
cached_expected_error = functools.cache(expected_error)


def expected_goldens() -> dict[Path, str]:
    """Return every golden file the bundled specs produce, by absolute path."""
    goldens: dict[Path, str] = {}
    for spec in spec_paths():
        if is_error_spec(spec):
            goldens[golden_path(spec)] = expected_error(spec)
        else:
            directory = golden_path(spec)
            for name, text in cached_expected_files(spec).items():
                goldens[directory / name] = text
    for scenario in scenario_paths():
        directory = scenario_golden_path(scenario)
        for name, text in cached_expected_scenario_files(scenario).items():
            goldens[directory / name] = text
    return goldens


def golden_files() -> list[Path]:
    """Return every file now under golden/ (but golden/ltlmop/, which tests/test_ltlmop_golden.py checks)."""
    return sorted(
        path for path in GOLDEN.rglob("*") if path.is_file() and not path.is_relative_to(GOLDEN / LTLMOP)
    )


def orphans(expected: set[Path]) -> list[Path]:
    """Return the golden files that no spec produces any more."""
    return [path for path in golden_files() if path not in expected]


def update() -> list[str]:
    """Rewrite every golden and delete orphans; return one line per change."""
    changes = []
    expected = expected_goldens()
    for path, text in sorted(expected.items()):
        old = path.read_text(encoding="utf-8") if path.exists() else None
        if old == text:
            continue
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
        changes.append(f"{'new' if old is None else 'changed'}: {path.relative_to(REPO)}")
    for path in orphans(set(expected)):
        path.unlink()
        changes.append(f"deleted: {path.relative_to(REPO)}")
    from tests.test_ltlmop_golden import rewrite  # golden/ltlmop/ (imported here: it imports this module)

    changes += rewrite()
    for directory in sorted((p for p in GOLDEN.rglob("*") if p.is_dir()), reverse=True):
        if not any(directory.iterdir()):
            shutil.rmtree(directory)
    return changes


def main() -> int:
    """Rewrite the goldens and print what changed."""
    changes = update()
    for line in changes:
        print(line)
    print(f"golden: {len(changes)} change{'s' if len(changes) != 1 else ''}; review with `git diff golden/`")
    return 0


if __name__ == "__main__":
    sys.exit(main())
