"""The command line on LTLMoP projects: import-ltlmop, export-ltlmop, and compile taking a project as is."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest

from tests.golden_update import run_cli

REPO = Path(__file__).resolve().parent.parent
PROJECT = "specs/ltlmop/customs/customs.spec"


def test_import_writes_the_mission_its_map_and_the_report(tmp_path: Path) -> None:
    code, stdout, stderr = run_cli("import-ltlmop", PROJECT, "-o", str(tmp_path / "out"))
    assert code == 0 and stderr == ""
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == [
        "customs.import.txt",
        "customs.map.yaml",
        "customs.spec",
    ]
    assert "9 sentences, 0 rewritten, 9 unchanged" in stdout
    code, _, stderr = run_cli(
        "compile", str(tmp_path / "out" / "customs.spec"), "-o", str(tmp_path / "mission")
    )
    assert code == 0, stderr


def test_compiling_the_project_and_its_imported_mission_gives_the_same_slugsin(tmp_path: Path) -> None:
    run_cli("import-ltlmop", PROJECT, "-o", str(tmp_path / "imported"))
    run_cli(
        "compile", str(tmp_path / "imported" / "customs.spec"), "-o", str(tmp_path / "a"), "--emit", "slugsin"
    )
    code, _, _ = run_cli("compile", PROJECT, "-o", str(tmp_path / "b"), "--emit", "slugsin")
    assert code == 0

    def formulas(path: Path) -> list[str]:  # comments name each sentence's line, which differs
        return [line for line in path.read_text().splitlines() if not line.startswith("#")]

    assert formulas(tmp_path / "a" / "customs.slugsin") == formulas(tmp_path / "b" / "customs.slugsin")


def test_an_error_writes_nothing_and_exits_1(tmp_path: Path) -> None:
    output = tmp_path / "out"
    code, _, stderr = run_cli("import-ltlmop", "specs/ltlmop/errors/regions-syntax.spec", "-o", str(output))
    assert code == 1 and not output.exists()
    assert stderr.startswith("specs/ltlmop/errors/regions-syntax.regions:48:23: error:")


def test_a_mission_is_not_a_project(tmp_path: Path) -> None:
    code, _, stderr = run_cli("import-ltlmop", "specs/firefighting.spec", "-o", str(tmp_path / "out"))
    assert code == 1 and "is not an LTLMoP project" in stderr


def test_scale_sets_metres_per_pixel(tmp_path: Path) -> None:
    code, _, _ = run_cli("import-ltlmop", PROJECT, "-o", str(tmp_path / "out"), "--scale", "0.02")
    assert code == 0
    assert "points: [[0, 0], [2, 0], [2, 2], [0, 2]]" in (tmp_path / "out" / "customs.map.yaml").read_text()
    code, _, stderr = run_cli("import-ltlmop", PROJECT, "-o", str(tmp_path / "bad"), "--scale", "0")
    assert code == 2 and "--scale" in stderr


@pytest.mark.parametrize("command", ["import-ltlmop", "export-ltlmop"])
@pytest.mark.parametrize("scale", ["inf", "nan", "1e300", "-1", "101"])
def test_a_scale_that_is_not_a_sensible_number_is_a_usage_error(
    tmp_path: Path, command: str, scale: str
) -> None:
    """The fuzz campaign's find: --scale inf reached shapely and ended in a GEOS exception (exit 3)."""
    spec = PROJECT if command == "import-ltlmop" else "specs/thesis/listing2_classroom.spec"
    code, _, stderr = run_cli(command, spec, "-o", str(tmp_path / "out"), "--scale", scale)
    assert code == 2, stderr
    assert "--scale must be a number of metres per pixel from 1e-06 to 100" in stderr
    assert not (tmp_path / "out").exists()


def test_export_writes_a_project_that_compiles_as_it_is(tmp_path: Path) -> None:
    code, stdout, stderr = run_cli(
        "export-ltlmop", "specs/thesis/listing2_classroom.spec", "-o", str(tmp_path / "x")
    )
    assert code == 0, stderr
    code, stdout, stderr = run_cli(
        "synth", str(tmp_path / "x" / "listing2_classroom.spec"), "-o", str(tmp_path / "s")
    )
    assert code in (0, 1) and stdout.split()[-1] in ("realizable", "unrealizable"), stderr


def test_export_of_a_broken_mission_writes_nothing(tmp_path: Path) -> None:
    code, _, stderr = run_cli("export-ltlmop", "specs/errors/unknown-name.spec", "-o", str(tmp_path / "x"))
    assert code == 1 and not (tmp_path / "x").exists() and "[unknown-name]" in stderr


FIXTURES = sorted(p.relative_to(REPO).as_posix() for p in (REPO / "specs" / "ltlmop").glob("*/*.spec"))


@pytest.mark.parametrize("spec", [s for s in FIXTURES if "/errors/" not in s])
def test_compile_check_accepts_every_fixture_as_it_is(spec: str) -> None:
    """compile --check on a project: one translation twice, the passes again, the readers' round trips."""
    from hindsight.check import check_compilation
    from hindsight.compiler.ltlmop.project import compile_project
    from hindsight.compiler.source import Source
    from tests.golden_update import in_repo

    with in_repo():
        source = Source(spec, (REPO / spec).read_text(encoding="utf-8"))
        assert check_compilation(source, compile_project(source)) == []


@pytest.mark.parametrize("fixture", ["customs/customs", "topology/topology"])
def test_a_project_whose_regions_are_all_obstacles_gets_an_empty_map_error(
    tmp_path: Path, fixture: str
) -> None:
    # found by make fuzz: a topology-only map with no region left for the robot ended in a ValueError
    project = tmp_path / "project"
    shutil.copytree(REPO / "specs" / "ltlmop" / fixture.split("/")[0], project)
    regions = project / f"{fixture.split('/')[1]}.regions"
    text = regions.read_text(encoding="utf-8")
    names = [n for n in re.findall(r'"name": "([^"]+)"', text) if n.lower() != "boundary"]
    heading = "Obstacles: # Names of regions to treat as obstacles\n"
    regions.write_text(text.replace(heading, heading + "".join(f"{n}\n" for n in names)), encoding="utf-8")
    spec = str(project / f"{fixture.split('/')[1]}.spec")
    compile_it = ("compile", spec, "-o", str(tmp_path / "out"))
    for words in (compile_it, ("import-ltlmop", spec, "-o", str(tmp_path / "in"))):
        code, _, stderr = run_cli(*words)
        assert code == 1 and "[empty-map]" in stderr and "internal error" not in stderr, stderr
    assert not (tmp_path / "out").exists() and not (tmp_path / "in").exists()
