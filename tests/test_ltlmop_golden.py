"""Goldens of the LTLMoP import: for each project under specs/ltlmop/, what import-ltlmop writes and what
compile, synth and run say; for each error project its stderr; the export of the bundled firefighting.

In: specs/ltlmop/**. Out: golden/ltlmop/<project>/ (the mission, map and report import-ltlmop writes,
the emitted .gr1, compile.txt with compile's exit code, stdout and stderr, and synth's verdict),
golden/ltlmop/errors/<name>.txt, golden/ltlmop/export/firefighting/ and golden/ltlmop/run/<name>.txt for
each <name>.run.yaml beside a project.
A missing golden is written and its test fails; `make golden` (tests/golden_update.py) rewrites them
with all others, `python -m tests.test_ltlmop_golden` these alone. Every code of compiler/ltlmop/codes.py
is shown by one.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import pytest

from hindsight.compiler.ltlmop.codes import CODES
from tests.golden_update import run_cli

REPO = Path(__file__).resolve().parent.parent
SPECS = REPO / "specs" / "ltlmop"
GOLDEN = REPO / "golden" / "ltlmop"
PROJECTS = sorted(p.parent.name for p in SPECS.glob("*/*.spec") if p.parent.name != "errors")
ERRORS = sorted(p.stem for p in (SPECS / "errors").glob("*.spec"))
RUNS = sorted(p.parent.name for p in SPECS.glob("*/*.run.yaml"))  # scenarios naming a project as it is


def project_files(name: str) -> dict[str, str]:
    """Return the goldens of one project: import-ltlmop's files, the .gr1 and compile.txt."""
    spec = f"specs/ltlmop/{name}/{name}.spec"
    with tempfile.TemporaryDirectory() as directory:
        imported = Path(directory) / "import"
        code, stdout, stderr = run_cli("import-ltlmop", spec, "-o", str(imported))
        assert code == 0, stderr
        files = {p.name: p.read_text(encoding="utf-8") for p in sorted(imported.iterdir())}
        compiled = Path(directory) / "compile"
        code, stdout, stderr = run_cli("compile", spec, "-o", str(compiled), "--emit", "gr1")
        files[f"{name}.gr1"] = (compiled / f"{name}.gr1").read_text(encoding="utf-8")
        solved = Path(directory) / "synth"
        synth_code, synth_stdout, _ = run_cli("synth", spec, "-o", str(solved), "--only-realizability")
    files["compile.txt"] = (
        f"exit: {code}\nstdout:\n{stdout}stderr:\n{stderr}"
        f"synth --only-realizability exit: {synth_code}\nstdout:\n{synth_stdout}"
    )
    return files


def error_text(name: str) -> str:
    with tempfile.TemporaryDirectory() as directory:
        code, _, stderr = run_cli(
            "compile", f"specs/ltlmop/errors/{name}.spec", "-o", str(Path(directory) / "o")
        )
    return f"exit: {code}\n{stderr}"


def export_files() -> dict[str, str]:
    with tempfile.TemporaryDirectory() as directory:
        output = Path(directory) / "out"
        code, _, stderr = run_cli("export-ltlmop", "specs/firefighting.spec", "-o", str(output))
        assert code == 0, stderr
        return {p.name: p.read_text(encoding="utf-8") for p in sorted(output.iterdir())}


def run_text(name: str) -> str:
    with tempfile.TemporaryDirectory() as directory:
        output = Path(directory) / "out"
        code, stdout, stderr = run_cli(
            "run", f"specs/ltlmop/{name}/{name}.run.yaml", "-o", str(output), "--no-picture"
        )
    return f"exit: {code}\nstdout:\n{stdout.replace(str(output), 'OUT')}stderr:\n{stderr}"


def expected() -> dict[Path, str]:
    """Return every golden file under golden/ltlmop/ by path."""
    goldens: dict[Path, str] = {}
    for name in PROJECTS:
        for file, text in project_files(name).items():
            goldens[GOLDEN / name / file] = text
    for name in ERRORS:
        goldens[GOLDEN / "errors" / f"{name}.txt"] = error_text(name)
    for file, text in export_files().items():
        goldens[GOLDEN / "export" / "firefighting" / file] = text
    for name in RUNS:
        goldens[GOLDEN / "run" / f"{name}.txt"] = run_text(name)
    return goldens


def _compare(path: Path, text: str) -> None:
    assert "internal error" not in text, (
        f"{path.relative_to(REPO)}: a run crashed, no golden written:\n{text}"
    )
    if not path.exists():
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
        pytest.fail(f"new golden {path.relative_to(REPO)} written: review and commit it")
    assert path.read_text(encoding="utf-8") == text, f"{path.relative_to(REPO)} differs"


@pytest.mark.parametrize("name", PROJECTS)
def test_project_matches_its_goldens(name: str) -> None:
    files = project_files(name)
    for file, text in files.items():
        _compare(GOLDEN / name / file, text)
    stale = sorted(p.name for p in (GOLDEN / name).iterdir() if p.name not in files)
    assert not stale, f"golden/ltlmop/{name} has files no run writes: {stale}"


@pytest.mark.parametrize("name", ERRORS)
def test_error_project_matches_its_golden_stderr(name: str) -> None:
    text = error_text(name)
    assert text.startswith(("exit: 0\n", "exit: 1\n")) and f"[ltlmop-{name}]" in text
    _compare(GOLDEN / "errors" / f"{name}.txt", text)


def test_export_of_the_bundled_firefighting_matches_its_goldens() -> None:
    for file, text in export_files().items():
        _compare(GOLDEN / "export" / "firefighting" / file, text)


@pytest.mark.parametrize("name", RUNS)
def test_a_run_of_the_ltlmop_project_matches_its_golden(name: str) -> None:
    _compare(GOLDEN / "run" / f"{name}.txt", run_text(name))


def test_every_ltlmop_code_is_shown_by_a_fixture() -> None:
    shown = {f"ltlmop-{name}" for name in ERRORS}
    texts = [p.read_text(encoding="utf-8") for p in GOLDEN.glob("*/compile.txt")]
    every = {entry.code for entry in CODES}
    shown |= {code for code in every if any(f"[{code}]" in text for text in texts)}
    assert shown >= every, sorted(every - shown)


def rewrite() -> list[str]:
    """Rewrite every golden under golden/ltlmop/, delete orphans there; return one line per change.

    Nothing is written when a run crashed: the one line then says which."""
    goldens = expected()
    crashed = [str(path.relative_to(REPO)) for path, text in goldens.items() if "internal error" in text]
    if crashed:
        return [f"not rewritten, a run crashed: {', '.join(crashed)}"]
    changes = []
    for path, text in sorted(goldens.items()):
        old = path.read_text(encoding="utf-8") if path.exists() else None
        if old != text:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text, encoding="utf-8")
            changes.append(f"{'new' if old is None else 'changed'}: {path.relative_to(REPO)}")
    for path in sorted(p for p in GOLDEN.rglob("*") if p.is_file() and p not in goldens):
        path.unlink()
        changes.append(f"deleted: {path.relative_to(REPO)}")
    return changes


def main() -> int:
    """Rewrite the goldens under golden/ltlmop/ only and print what changed (`make golden` does all)."""
    changes = rewrite()
    for line in changes:
        print(line)
    return 1 if any(line.startswith("not rewritten") for line in changes) else 0


if __name__ == "__main__":
    sys.exit(main())
