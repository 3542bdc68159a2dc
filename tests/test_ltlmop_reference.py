"""Against real LTLMoP: exported projects and imported ones get the verdict LTLMoP's compiler and JTLV give.

The reference is `ltlmop-verdict PROJECT.spec` (../shared/tools/ltlmop-reference beside the checkout, or
$HINDSIGHT_LTLMOP_VERDICT), found and run by compiler/ltlmop/reference.py: LTLMoP's own compiler and
JTLV, run by pyenv's Python 2.7 and Java. The tests skip, saying why, where it cannot run. Each
project here is small (a few regions: 2-4 s a verdict); the sweep over every fixture and mission is
bench/ltlmop_round_trip.py (make ltlmop-sweep).
"""

from __future__ import annotations

from pathlib import Path

import pytest

from hindsight.backends import solver
from hindsight.compiler.ltlmop import reference
from hindsight.compiler.ltlmop.exporter import export_mission
from hindsight.compiler.ltlmop.project import compile_project
from hindsight.compiler.pipeline import Compilation, compile_file
from hindsight.compiler.source import Source
from tests.test_ltlmop_faults import (
    YARD,
    compile_ltlmop,
    exported_l_shape,
    project_text,
    verdict,
    write_project,
)

REPO = Path(__file__).resolve().parent.parent
needs_ltlmop = pytest.mark.skipif(
    reference.why_not_runnable() is not None, reason=str(reference.why_not_runnable())
)


def ltlmop_verdict(spec: Path) -> str:
    found = reference.verdict(spec)
    if found not in reference.VERDICTS and not reference.prepared():
        # its first run installs numpy and Polygon2 for Python 2.7 from PyPI and compiles JTLV
        pytest.skip("ltlmop-verdict could not prepare its cache (numpy, Polygon2 from PyPI; javac)")
    assert found in reference.VERDICTS, f"ltlmop-verdict gave no verdict on {spec}: {found}"
    return found


def our_verdict(compilation: Compilation) -> str:
    result = solver.solve(compilation.spec, strategy=False)
    return "realizable" if isinstance(result, solver.Realizable) else "unrealizable"


def exported_project(compilation: Compilation, stem: str, directory: Path) -> Path:
    exported = export_mission(compilation, stem)
    directory.mkdir(parents=True, exist_ok=True)
    (directory / f"{stem}.spec").write_text(exported.spec, encoding="utf-8")
    (directory / f"{stem}.regions").write_text(exported.regions, encoding="utf-8")
    return directory / f"{stem}.spec"


# Two rooms joined by a hall, a pillar in the hall, the map from y = 1 (so the export's old bounding
# boundary had free space below the rooms). No start region: the robot may start in any region.
MAP = """regions:
  - name: west
    points: [[0, 1], [3, 1], [3, 4], [0, 4]]
  - name: hall
    points: [[3, 1], [7, 1], [7, 4], [3, 4]]
  - name: east
    points: [[7, 1], [10, 1], [10, 4], [7, 4]]
obstacles:
  - name: pillar
    points: [[4.5, 2], [5.5, 2], [5.5, 3], [4.5, 3]]
"""


def mission(directory: Path, header: str, sentences: str) -> Path:
    directory.mkdir(parents=True, exist_ok=True)
    (directory / "rooms.map.yaml").write_text(MAP, encoding="utf-8")
    spec = directory / "rooms.spec"
    spec.write_text(f"map: rooms.map.yaml\n{header}dialect: classic\n---\n{sentences}", encoding="utf-8")
    return spec


@needs_ltlmop
def test_an_export_with_obstacles_and_no_start_region_keeps_its_verdict(tmp_path: Path) -> None:
    # The robot may start anywhere: LTLMoP took the old export's boundary and obstacle for regions
    # (decompose: False) with no way out, so it said unrealizable where we say realizable.
    spec = mission(tmp_path / "m", "actions: [beep]\n", "Robot starts with false\nVisit west\nVisit east\n")
    compilation = compile_file(spec)
    project = exported_project(compilation, "rooms", tmp_path / "export")
    text = (tmp_path / "export" / "rooms.regions").read_text(encoding="utf-8")
    assert '"boundary"' not in text and '"pillar"' not in text
    assert our_verdict(compilation) == "realizable"
    assert ltlmop_verdict(project) == "realizable"


@needs_ltlmop
def test_a_fastslow_export_asks_for_jtlv_and_keeps_its_verdict(tmp_path: Path) -> None:
    spec = mission(
        tmp_path / "m",
        "sensors: [alarm]\nactions: [beep]\nfastslow: true\n",
        "Robot starts in west with false\nVisit east\nVisit west\n"
        "Do beep if and only if you are sensing alarm\n",
    )
    compilation = compile_file(spec)
    project = exported_project(compilation, "rooms", tmp_path / "export")
    settings = project.read_text(encoding="utf-8")
    # LTLMoP refuses slugs with fastslow ("Slugs does not currently support fast/slow")
    assert "fastslow: True" in settings and "synthesizer: jtlv" in settings
    assert our_verdict(compilation) == ltlmop_verdict(project) == "realizable"


LOCATIVE_OBSTACLE_SPEC = """======== SETTINGS ========

Actions:
beep, 1

CompileOptions:
convexify: True
decompose: True
parser: structured
synthesizer: jtlv
fastslow: False
symbolic: False
use_region_bit_encoding: True

Customs:

RegionFile:
yard.regions

Sensors:
alarm, 1

======== SPECIFICATION ========

Spec:
Robot starts in hall
Visit between pillar and store
Visit hall
Do beep if and only if you are sensing alarm
"""
LOCATIVE_OBSTACLE_REGIONS = YARD  # the pillar between hall and store is an obstacle


@needs_ltlmop
def test_a_locative_may_name_an_obstacle_as_in_ltlmop(tmp_path: Path) -> None:
    (tmp_path / "yard.spec").write_text(LOCATIVE_OBSTACLE_SPEC, encoding="utf-8")
    (tmp_path / "yard.regions").write_text(LOCATIVE_OBSTACLE_REGIONS, encoding="utf-8")
    source = Source(str(tmp_path / "yard.spec"), LOCATIVE_OBSTACLE_SPEC)
    compilation = compile_project(source, lambda p: Path(p).read_text(encoding="utf-8"))
    assert our_verdict(compilation) == ltlmop_verdict(tmp_path / "yard.spec") == "realizable"


@needs_ltlmop
def test_a_sensor_and_an_action_of_the_same_name_as_in_ltlmop(tmp_path: Path) -> None:
    # CKBot: None is a sensor and an action, the sentences do not name it (LTLMoP cannot read it there)
    spec = write_project(
        tmp_path,
        project_text(
            "Robot starts in hall with false\nVisit store\nVisit hall\n"
            "Do beep if and only if you are in store\n",
            sensors="None, 1",
            actions="None, 1\nbeep, 1",
        ),
    )
    assert verdict(compile_ltlmop(spec)) == ltlmop_verdict(spec) == "realizable"


def shared_map_project(tmp_path: Path) -> Path:
    """A project whose region file is in a sibling folder, as LTLMoP's unsynth examples share
    ../firefighting/floorplan.regions."""
    (tmp_path / "maps").mkdir()
    (tmp_path / "maps" / "yard.regions").write_text(YARD, encoding="utf-8")
    text = project_text("Visit store\nVisit hall\n", region_file="../maps/yard.regions")
    (tmp_path / "p").mkdir()
    (tmp_path / "p" / "p.spec").write_text(text, encoding="utf-8")
    return tmp_path / "p" / "p.spec"


def test_a_region_file_outside_the_project_folder_is_staged_beside_the_spec(tmp_path: Path) -> None:
    # ltlmop-verdict copies only the spec's folder: ../maps/yard.regions was missing there (exception)
    spec = shared_map_project(tmp_path)
    copied = reference.staged(spec, tmp_path / "stage")
    assert copied is not None and copied.parent != spec.parent
    assert (copied.parent / "yard.regions").read_text(encoding="utf-8") == YARD
    text = copied.read_text(encoding="utf-8")
    assert text == spec.read_text(encoding="utf-8").replace("../maps/yard.regions", "yard.regions")
    assert reference.staged(write_project(tmp_path / "q", project_text("Visit store\n")), tmp_path) is None


@needs_ltlmop
def test_ltlmop_gives_a_verdict_on_a_project_whose_region_file_is_in_another_folder(tmp_path: Path) -> None:
    spec = shared_map_project(tmp_path)
    assert verdict(compile_ltlmop(spec)) == ltlmop_verdict(spec) == "realizable"


@needs_ltlmop
def test_an_export_keeps_a_region_cut_for_convexify_whole_and_its_verdict(tmp_path: Path) -> None:
    original, exported = exported_l_shape(tmp_path)
    assert ltlmop_verdict(original) == ltlmop_verdict(exported) == verdict(compile_ltlmop(original))


@needs_ltlmop
@pytest.mark.parametrize("name", ["firefighting", "firefighting_unrealizable"])
def test_the_bundled_firefighting_missions_keep_their_verdicts_in_ltlmop(name: str, tmp_path: Path) -> None:
    compilation = compile_file(REPO / "specs" / f"{name}.spec")
    assert ltlmop_verdict(exported_project(compilation, name, tmp_path)) == our_verdict(compilation)


@needs_ltlmop
@pytest.mark.parametrize(
    "name", ["ltlmop_forms", pytest.param("thesis/listing3_restaurant", marks=pytest.mark.slow)]
)
def test_a_mission_its_english_cannot_say_goes_out_as_raw_ltl_and_keeps_its_verdict(
    name: str, tmp_path: Path
) -> None:
    # 'Visit each Room' (ltlmop_forms) and the memory dialect (listing3) are not LTLMoP's English
    compilation = compile_file(REPO / "specs" / f"{name}.spec")
    project = exported_project(compilation, Path(name).name, tmp_path)
    assert "\nparser: ltl\n" in project.read_text(encoding="utf-8")
    assert ltlmop_verdict(project) == our_verdict(compilation) == "realizable"
