"""LTLMoP projects as users wrote them, that the import once refused or got wrong.

Each project is written here, small: a locative naming an obstacle, a sensor and an action of the same
name, a map at 1 m per pixel, a mission that does not compile, names that clash with generated ones.
The same projects opened in real LTLMoP are in test_ltlmop_reference.py.
"""

from __future__ import annotations

from pathlib import Path

from hindsight.backends import solver
from hindsight.compiler.diagnostics import Diagnostic, Diagnostics
from hindsight.compiler.ltlmop.project import compile_project, relocate, translate_project
from hindsight.compiler.pipeline import Compilation
from hindsight.compiler.source import Source, Span
from tests.golden_update import run_cli


def project_text(
    sentences: str,
    *,
    sensors: str = "alarm, 1",
    actions: str = "beep, 1",
    customs: str = "",
    region_file: str = "yard.regions",
) -> str:
    """Return an LTLMoP .spec with the given propositions and sentences (decompose and convexify on)."""
    return (
        "======== SETTINGS ========\n\nActions:\n"
        f"{actions}\n\nCompileOptions:\nconvexify: True\ndecompose: True\nparser: structured\n"
        "synthesizer: jtlv\nfastslow: False\nsymbolic: False\nuse_region_bit_encoding: True\n\n"
        f"Customs:\n{customs}\n\nRegionFile:\n{region_file}\n\nSensors:\n{sensors}\n\n"
        f"======== SPECIFICATION ========\n\nSpec:\n{sentences}"
    )


# A yard 400 x 200 pixels: hall on the left, store on the right, a pillar (an obstacle) between them.
YARD = """Background:
None

Obstacles:
pillar

Regions:
boundary\trect\t0\t0\t400\t200\t255\t255\t255
hall\trect\t0\t0\t100\t200\t255\t0\t0
pillar\trect\t180\t80\t40\t40\t0\t0\t255
store\trect\t300\t0\t100\t200\t0\t255\t0

Transitions:
"""


def write_project(directory: Path, spec: str, regions: str = YARD, stem: str = "yard") -> Path:
    directory.mkdir(parents=True, exist_ok=True)
    (directory / f"{stem}.spec").write_text(spec, encoding="utf-8")
    (directory / f"{stem}.regions").write_text(regions, encoding="utf-8")
    return directory / f"{stem}.spec"


def compile_ltlmop(spec: Path) -> Compilation:
    source = Source(str(spec), spec.read_text(encoding="utf-8"))
    return compile_project(source, lambda p: Path(p).read_text(encoding="utf-8"))


def verdict(compilation: Compilation) -> str:
    result = solver.solve(compilation.spec, strategy=False)
    return "realizable" if isinstance(result, solver.Realizable) else "unrealizable"


def test_a_locative_may_name_an_obstacle(tmp_path: Path) -> None:
    spec = write_project(
        tmp_path,
        project_text("Robot starts in hall\nVisit between pillar and store\nVisit hall\n"),
    )
    compilation = compile_ltlmop(spec)
    world = compilation.unit.world
    assert world is not None
    # the region between the pillar and the store: left of the store, right of the pillar, no pillar
    between = [r for r in world.regions if "between" in r.name]
    assert between and all(
        not r.polygon.intersects(o.polygon.buffer(-1e-6)) for r in between for o in world.obstacles
    )
    assert verdict(compilation) == "realizable"


def test_a_sensor_and_an_action_of_the_same_name_are_kept_apart(tmp_path: Path) -> None:
    # CKBot declares None as a sensor and as an action; LTLMoP keeps them apart (e.None and s.None)
    spec = write_project(
        tmp_path,
        project_text(
            "Robot starts in hall with false\nVisit store\nVisit hall\n"
            "Do None if and only if you are sensing None\n",
            sensors="None, 1",
            actions="None, 1\nbeep, 1",
        ),
    )
    compilation = compile_ltlmop(spec)
    inputs = set(compilation.spec.inputs)
    outputs = set(compilation.spec.outputs)
    assert "None" in inputs and "None_action" in outputs and "None" not in outputs
    assert verdict(compilation) == "realizable"
    code, _, stderr = run_cli("import-ltlmop", str(spec), "-o", str(tmp_path / "imported"))
    assert code == 0, stderr
    report = (tmp_path / "imported" / "yard.import.txt").read_text(encoding="utf-8")
    assert "None (the output; the sensor keeps None) -> None_action" in report


def test_an_action_named_resynthesize_is_renamed_and_compile_check_agrees(tmp_path: Path) -> None:
    # `resynthesize` is the name of our generated special action: declared by the user as well, it was
    # emitted twice in .slugsin and .smv (compile --check: exit 3)
    spec = write_project(
        tmp_path / "p",
        project_text(
            "Robot starts in hall with false\nVisit store\nVisit hall\n"
            "Do resynthesize if and only if you are sensing alarm\n",
            actions="resynthesize, 1",
        ),
    )
    code, _, stderr = run_cli(
        "compile", "--check", str(spec), "-o", str(tmp_path / "out"), "--emit", "slugsin"
    )
    assert code == 0, stderr
    slugsin = (tmp_path / "out" / "yard.slugsin").read_text(encoding="utf-8")
    assert slugsin.split("[OUTPUT]")[1].split("[")[0].split().count("resynthesize_") == 1
    assert "resynthesize\n" not in slugsin
    code, _, stderr = run_cli("import-ltlmop", str(spec), "-o", str(tmp_path / "imported"))
    assert code == 0, stderr
    report = (tmp_path / "imported" / "yard.import.txt").read_text(encoding="utf-8")
    assert "resynthesize -> resynthesize_" in report


def test_an_import_whose_mission_would_not_compile_exits_1_and_writes_nothing(tmp_path: Path) -> None:
    spec = write_project(
        tmp_path / "p",
        project_text(
            "Robot starts in hall\nVisit store\nIf you are sensing alarm then stay put in the corner\n"
        ),
    )
    output = tmp_path / "imported"
    code, stdout, stderr = run_cli("import-ltlmop", str(spec), "-o", str(output))
    assert code == 1 and not output.exists() and not stdout
    # located on the line of the LTLMoP project the user wrote
    assert f"{spec}:" in stderr and "[syntax-error]" in stderr and "would not compile" in stderr
    line = (
        spec.read_text(encoding="utf-8")
        .splitlines()
        .index("If you are sensing alarm then stay put in the corner")
    )
    assert f"{spec}:{line + 1}:" in stderr


# At 1 m per pixel: a triangle with long slanted edges in a 1000 x 700 m boundary. The overlay's
# micrometre grid put a corner of the free space beside the triangle's edge, not on it: slivers of
# about 8e-6 m² that the map reader took for overlaps.
LARGE = """Background:
None

Obstacles:

Regions:
boundary\trect\t0\t0\t1000\t700\t255\t255\t255
hall\tpoly\t436\t472\t138\t113\t255\t0\t0\t0\t113\t65\t0\t138\t111
store\trect\t503\t100\t150\t300\t0\t255\t0

Transitions:
"""


def test_a_map_at_one_metre_per_pixel_decomposes_into_pieces_that_do_not_overlap(tmp_path: Path) -> None:
    spec = write_project(
        tmp_path / "p", project_text("Robot starts in hall\nVisit store\nVisit hall\n"), LARGE
    )
    code, _, stderr = run_cli("import-ltlmop", str(spec), "-o", str(tmp_path / "out"), "--scale", "1")
    assert code == 0, stderr
    code, _, stderr = run_cli("compile", str(tmp_path / "out" / "yard.spec"), "-o", str(tmp_path / "c"))
    assert code == 0 and "overlap" not in stderr, stderr


# An L-shaped hall: convexify cuts it into two pieces, which the export makes whole again.
L_SHAPED = """Background:
None

Obstacles:

Regions:
boundary\trect\t0\t0\t400\t200\t255\t255\t255
hall\tpoly\t0\t0\t200\t200\t255\t0\t0\t0\t0\t100\t0\t100\t100\t200\t100\t200\t200\t0\t200
store\trect\t300\t0\t100\t200\t0\t255\t0

Transitions:
"""
L_SENTENCES = (
    "Robot starts in hall with false\nVisit store\nVisit hall\nDo beep if and only if you are in hall\n"
)


def exported_l_shape(tmp_path: Path) -> tuple[Path, Path]:
    """Import the L-shaped project, export its mission; return the original and the export's .spec."""
    spec = write_project(tmp_path / "p", project_text(L_SENTENCES), L_SHAPED)
    code, _, stderr = run_cli("import-ltlmop", str(spec), "-o", str(tmp_path / "imported"))
    assert code == 0, stderr
    code, _, stderr = run_cli(
        "export-ltlmop", str(tmp_path / "imported" / "yard.spec"), "-o", str(tmp_path / "exported")
    )
    assert code == 0, stderr
    return spec, tmp_path / "exported" / "yard.spec"


def test_a_region_cut_for_convexify_is_exported_whole_under_its_name(tmp_path: Path) -> None:
    _, exported = exported_l_shape(tmp_path)
    mission = (tmp_path / "imported" / "yard.spec").read_text(encoding="utf-8")
    assert "(hall_only_1 or hall_only_2)" in mission  # the import names the pieces
    text = exported.read_text(encoding="utf-8")
    assert text.split("Spec: # Specification in structured English\n")[1] == L_SENTENCES
    regions = (tmp_path / "exported" / "yard.regions").read_text(encoding="utf-8")
    assert '"name": "hall"' in regions and "hall_only" not in regions
    # hall is whole: its neighbours are the neighbours of its pieces
    transitions = regions.split("Transitions:")[1].splitlines()[1:]
    assert {line.split("\t")[0] for line in transitions} >= {"hall"}
    again = compile_ltlmop(exported)
    world = again.unit.world
    assert world is not None and "hall" in world.names
    assert verdict(again) == verdict(compile_ltlmop(tmp_path / "p" / "yard.spec")) == "realizable"


def test_an_error_on_a_piece_of_the_map_points_at_its_region_in_the_regions_file(tmp_path: Path) -> None:
    # the overlap the map reader reports between two pieces, as it said it before snapping
    spec = write_project(tmp_path, project_text(L_SENTENCES), L_SHAPED)
    translation = translate_project(
        Source(str(spec), spec.read_text(encoding="utf-8")),
        lambda p: Path(p).read_text(encoding="utf-8"),
        Diagnostics(),
    )
    assert translation is not None
    imported = translation.imported
    map_source = Source(str(tmp_path / imported.map_name), imported.map_text)
    at = imported.map_text.index("name: others_1") + len("name: ")
    found = Diagnostic(
        "error",
        "overlapping-regions",
        "regions 'hall_only_1' and 'others_1' overlap (0 m²)",
        map_source,
        Span(at, at + len("others_1")),
        "'hall_only_1' is on line 5; regions may share edges but not area",
    )
    (moved,) = relocate((found,), translation)
    regions = (tmp_path / "yard.regions").read_text(encoding="utf-8").splitlines()
    assert moved.source is not None and moved.source.path.endswith("yard.regions")
    assert moved.span is not None
    line = moved.source.line_col(moved.span.start)[0]
    assert regions[line - 1].startswith("boundary\t")  # the free space: the boundary's line
    hall = next(i for i, text in enumerate(regions, 1) if text.startswith("hall\t"))
    assert (
        moved.hint
        == f"'hall_only_1' is a piece of the region on line {hall}; regions may share edges but not area"
    )
