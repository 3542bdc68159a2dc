"""Huge, infinite and out-of-range numbers: checked where they are read, with a located error.

A 400-digit integer in a map or a scenario gave OverflowError; a `1e308` coordinate in a `.regions`
file reached shapely and ended in a GEOSException; `export-ltlmop --scale 1e-300` wrote a map that
`compile` then refused. Each is now refused at the reader, with `path:line:col` and a code.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from hindsight.compiler.diagnostics import Diagnostics, render_all
from hindsight.compiler.ltlmop.regions_file import read_regions
from hindsight.compiler.ltlmop.units import MAX_METRES, MAX_PIXEL, MIN_SCALE
from hindsight.compiler.map_reader import MAX_COORDINATE
from hindsight.compiler.source import Source
from tests.fuzz_readers import check_ltlmop_regions
from tests.in_process import Ran, hindsight

SPECS = Path(__file__).resolve().parent.parent / "specs"
HUGE = "9" * 400  # past a float
LONGER = "9" * 5000  # past int()'s digit limit
COMPAT = SPECS / "ltlmop" / "compat"


def refused_at(done: Ran, where: str, code: str) -> None:
    assert done.returncode == 1, done.stderr
    assert "Traceback" not in done.stderr and "internal error" not in done.stderr, done.stderr
    assert where in done.stderr and f"[{code}]" in done.stderr, done.stderr


def test_the_pixel_range_is_the_map_range_at_the_finest_scale() -> None:
    assert MAX_METRES == MAX_COORDINATE and MAX_PIXEL == MAX_METRES / MIN_SCALE


@pytest.mark.parametrize("number", [HUGE, f"-{HUGE}", LONGER, "1e400", ".inf", "1e308"])
def test_a_huge_number_in_a_map_is_a_located_error(tmp_path: Path, number: str) -> None:
    (tmp_path / "m.map.yaml").write_text(
        f"regions:\n  - name: a\n    points: [[0, 0], [{number}, 0], [1, 1]]\n", encoding="utf-8"
    )
    spec = tmp_path / "m.spec"
    spec.write_text("map: m.map.yaml\nactions: [beep]\n---\nAlways beep.\n", encoding="utf-8")
    refused_at(hindsight("explain", str(spec)), "m.map.yaml:3:", "map-schema")


@pytest.mark.parametrize("key", ["duration", "seed", "dt", "speed"])
@pytest.mark.parametrize("number", [HUGE, LONGER])
def test_a_huge_number_in_a_scenario_is_a_located_error(tmp_path: Path, key: str, number: str) -> None:
    values = {"duration": "5", "dt": "0.1", "seed": "1", "speed": "1"} | {key: number}
    scenario = tmp_path / "s.scenario.yaml"
    lines = [f"spec: {SPECS / 'search_and_rescue.spec'}", "start: r0"]
    lines += [f"{name}: {value}" for name, value in values.items()]
    scenario.write_text("\n".join(lines) + "\n", encoding="utf-8")
    done = hindsight("run", str(scenario), "-o", str(tmp_path / "out"), "--no-picture")
    line = 3 + list(values).index(key)
    refused_at(done, f"s.scenario.yaml:{line}:", "scenario-schema")
    assert f"'{key}' must be" in done.stderr


def test_a_hidden_region_far_outside_the_map_is_a_located_error(tmp_path: Path) -> None:
    scenario = tmp_path / "s.scenario.yaml"
    scenario.write_text(
        f"spec: {SPECS / 'search_and_rescue.spec'}\nstart: r0\nduration: 40\n"
        "hidden:\n  - {name: far, points: [[1e300, 0], [2e300, 0], [2e300, 1e300]],"
        " sensor: safe_new_region, seen_from: [r0]}\n",
        encoding="utf-8",
    )
    done = hindsight("run", str(scenario), "-o", str(tmp_path / "out"), "--no-picture")
    assert done.returncode == 1 and "Traceback" not in done.stderr, done.stderr
    assert "outside the map's range" in done.stderr and "s.scenario.yaml:5:" in done.stderr, done.stderr


def project_with(tmp_path: Path, regions: str) -> Path:
    folder = tmp_path / "p"
    folder.mkdir()
    (folder / "compat.spec").write_text((COMPAT / "compat.spec").read_text(encoding="utf-8"))
    (folder / "compat.regions").write_text(regions, encoding="utf-8")
    return folder / "compat.spec"


def tab_regions(coordinate: str) -> str:
    text = (COMPAT / "compat.regions").read_text(encoding="utf-8")
    return text.replace("r2\trect\t200\t0\t100", f"r2\trect\t{coordinate}\t0\t100", 1)


@pytest.mark.parametrize("coordinate", ["1e308", "-1e308", "2e12", HUGE])
def test_a_tab_separated_regions_coordinate_out_of_range_is_a_located_error(
    tmp_path: Path, coordinate: str
) -> None:
    project = project_with(tmp_path, tab_regions(coordinate))
    line = (
        tab_regions(coordinate)
        .splitlines()
        .index(next(x for x in tab_regions(coordinate).splitlines() if x.startswith("r2")))
        + 1
    )
    for words in (["import-ltlmop", str(project), "-o", str(tmp_path / "out")], ["explain", str(project)]):
        refused_at(hindsight(*words), f"compat.regions:{line}:", "ltlmop-regions-schema")
    assert not (tmp_path / "out").exists()


def json_regions(points: str) -> str:
    region = {"name": "r1", "type": "poly", "position": [0, 0], "size": [10, 10], "points": []}
    boundary = {"name": "boundary", "type": "rect", "position": [0, 0], "size": [400, 400], "points": []}
    text = json.dumps([boundary, region], indent=1).replace(
        '"points": []\n }\n]', f'"points": {points}\n }}\n]'
    )
    return f"Regions:\n{text}\n"


@pytest.mark.parametrize(
    "points",
    [
        "[[0, 0], [1e308, 0], [0, 1e308]]",
        f"[[0, 0], [{HUGE}, 0], [0, 5]]",
        f"[[0, 0], [{LONGER}, 0], [0, 5]]",
    ],
)
def test_a_json_regions_coordinate_out_of_range_is_a_located_error(tmp_path: Path, points: str) -> None:
    project = project_with(tmp_path, json_regions(points))
    done = hindsight("import-ltlmop", str(project), "-o", str(tmp_path / "out"))
    assert done.returncode == 1 and "Traceback" not in done.stderr, done.stderr
    assert "compat.regions:" in done.stderr and "[ltlmop-regions-s" in done.stderr, done.stderr


def test_the_fuzz_finding_a_1e308_regions_coordinate_is_refused_not_a_geos_exception() -> None:
    project = SPECS / "ltlmop" / "compat" / "compat.spec"
    assert check_ltlmop_regions((project, tab_regions("1e308"))) == "refused"
    text = (COMPAT / "compat.regions").read_text(encoding="utf-8").replace("\t400\t200\t", "\t1e308\t200\t")
    assert check_ltlmop_regions((project, text)) == "refused"


def test_a_region_within_pixels_but_outside_the_metre_range_is_refused_at_the_region(tmp_path: Path) -> None:
    # 1e11 pixels is a drawing coordinate the reader takes; at 0.01 m per pixel it is 1e9 m
    diagnostics = Diagnostics()
    assert read_regions(Source("x.regions", tab_regions("1e11")), diagnostics) is not None
    project = project_with(tmp_path, tab_regions("1e11"))
    done = hindsight("import-ltlmop", str(project), "-o", str(tmp_path / "out"))
    refused_at(done, "compat.regions:", "ltlmop-regions-schema")
    assert "outside the map's range" in done.stderr, done.stderr
    # at 1e-6 m per pixel the region is in range; the rest of the drawing shrinks to specks, which the
    # import's own compile then refuses with located errors (import-ltlmop writes only what compiles)
    fine = hindsight("import-ltlmop", str(project), "-o", str(tmp_path / "fine"), "--scale", "1e-6")
    assert "outside the map's range" not in fine.stderr, fine.stderr
    assert fine.returncode in (0, 1) and "Traceback" not in fine.stderr, fine.stderr


def test_a_transition_face_out_of_range_is_a_located_error() -> None:
    text = (
        (COMPAT / "compat.regions").read_text(encoding="utf-8").replace("r1\tr2\t200\t0", "r1\tr2\t1e999\t0")
    )
    diagnostics = Diagnostics()
    assert read_regions(Source("x.regions", text), diagnostics) is None
    assert "[ltlmop-regions-syntax]" in render_all(diagnostics.items)


@pytest.mark.parametrize("command", ["import-ltlmop", "export-ltlmop"])
@pytest.mark.parametrize("scale", ["1e-300", "1e-7", "5e-324"])
def test_a_scale_too_fine_is_a_usage_error_on_import_and_export(
    tmp_path: Path, command: str, scale: str
) -> None:
    spec = (
        COMPAT / "compat.spec" if command == "import-ltlmop" else SPECS / "thesis" / "listing2_classroom.spec"
    )
    done = hindsight(command, str(spec), "-o", str(tmp_path / "out"), "--scale", scale)
    assert done.returncode == 2, done.stderr
    assert "--scale must be a number of metres per pixel from 1e-06 to 100" in done.stderr
    assert not (tmp_path / "out").exists()


def test_an_export_at_the_finest_scale_imports_and_compiles(tmp_path: Path) -> None:
    spec = SPECS / "thesis" / "listing2_classroom.spec"
    # as sentences, so that the import gives a mission to compile (a raw LTL export imports as GR(1))
    words = ("export-ltlmop", str(spec), "-o", str(tmp_path / "x"), "--scale", "1e-6", "--form", "structured")
    exported = hindsight(*words)
    assert exported.returncode == 0, exported.stderr
    project = tmp_path / "x" / "listing2_classroom.spec"
    imported = hindsight("import-ltlmop", str(project), "-o", str(tmp_path / "m"), "--scale", "1e-6")
    assert imported.returncode == 0, imported.stderr
    compiled = hindsight(
        "compile", str(tmp_path / "m" / "listing2_classroom.spec"), "-o", str(tmp_path / "c")
    )
    assert compiled.returncode == 0, compiled.stderr
