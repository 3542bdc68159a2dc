"""LTLMoP projects compiled as they are: fixture verdicts, parity with LTLMoP's own slugsin, rewrites."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from hindsight import backends
from hindsight.backends.slugsin import read_slugsin
from hindsight.compiler import gr1
from hindsight.compiler.diagnostics import CompileError, Diagnostics, render_all
from hindsight.compiler.ltlmop import codes
from hindsight.compiler.ltlmop.project import Translation, compile_project, translate_project
from hindsight.compiler.ltlmop.sentences import Context, rewrite_line
from hindsight.compiler.pipeline import Compilation
from hindsight.compiler.source import Source

REPO = Path(__file__).resolve().parent.parent
FIXTURES = REPO / "specs" / "ltlmop"
SLUGS = REPO.parent / "shared" / "bench" / "slugs"

# The verdict LTLMoP gives: firefighting's and two_customer_waiter's are its own (the slugsin files in
# ../shared/bench/slugs, realizable with --sysInitRoboticsSemantics); the others are the fixtures' design
# (LTLMoP's test set names a spec that must fail 'unreal').
VERDICTS = {
    "firefighting/firefighting.spec": "realizable",
    "two_customer_waiter/two_customer_waiter.spec": "realizable",
    "gaps/gaps.spec": "realizable",
    "walls/walls.spec": "realizable",
    "topology/topology.spec": "realizable",
    "compat/compat.spec": "realizable",
    "locatives/locatives.spec": "realizable",
    "groups/groups.spec": "realizable",
    "customs/customs.spec": "realizable",
    "conflict_unreal/conflict_unreal.spec": "unrealizable",
    "raw_ltl/raw_ltl.spec": "realizable",
    "raw_ltl_unreal/raw_ltl_unreal.spec": "unrealizable",
    "options/options.spec": "realizable",
    "nonconvex/nonconvex.spec": "realizable",
}
# Where Hindsight's verdict differs from LTLMoP's by design, with the report's reason: LTLMoP's, ours.
DIFFERENCES = {
    "fastslow_fallback/fastslow_fallback.spec": ("realizable", "unrealizable", "JTLV falls back"),
}


def read_file(path: Path) -> str:
    return Path(path).read_text(encoding="utf-8")


def translate(name: str, text: str | None = None) -> tuple[Translation | None, Diagnostics]:
    path = FIXTURES / name
    diagnostics = Diagnostics()
    source = Source(f"specs/ltlmop/{name}", text if text is not None else read_file(path))
    return translate_project(source, lambda p: read_file(REPO / p), diagnostics), diagnostics


def compiled(name: str, text: str | None = None) -> Compilation:
    path = FIXTURES / name
    source = Source(f"specs/ltlmop/{name}", text if text is not None else read_file(path))
    try:
        return compile_project(source, lambda p: read_file(REPO / p))
    except CompileError as error:
        raise AssertionError(render_all(error.diagnostics)) from None


def verdict(spec: gr1.Spec) -> str:
    result = backends.solver.solve(spec, strategy=False)
    return "realizable" if isinstance(result, backends.solver.Realizable) else "unrealizable"


@pytest.mark.parametrize("name", sorted(VERDICTS))
def test_every_fixture_compiles_and_gets_ltlmops_verdict(name: str) -> None:
    compilation = compiled(name)
    assert compilation.spec.initial == "robotics"
    assert verdict(compilation.spec) == VERDICTS[name]


@pytest.mark.parametrize("name", sorted(DIFFERENCES))
def test_a_fixture_whose_verdict_differs_from_ltlmops_says_why(name: str) -> None:
    ltlmops, ours, reason = DIFFERENCES[name]
    assert verdict(compiled(name).spec) == ours != ltlmops
    translation, _ = translate(name)
    assert translation is not None and reason in translation.imported.report


def test_each_compile_option_of_the_options_fixture_has_its_counterpart_in_the_report() -> None:
    translation, diagnostics = translate("options/options.spec")
    assert translation is not None, render_all(diagnostics.items)
    report = translation.imported.report
    assert "fastslow: True -> fastslow: true, Hindsight's immediate actions" in report
    assert "`actions: immediate`" in report and "falls back to the plain game" in report
    assert "fastslow: true" in translation.source.text.splitlines()[0]
    assert "symbolic: True -> NO COUNTERPART: no .bdd strategy file" in report
    assert "synthesizer: slugs -> Hindsight's own GR(1) solver" in report
    assert "slugs --sysInitRoboticsSemantics" in report
    assert "use_region_bit_encoding: False -> encoding: one-hot" in report
    assert "encoding: one-hot" in translation.source.text.splitlines()[0]
    assert "NO COUNTERPART: an option Hindsight does not know" not in report


def test_fastslow_is_the_fast_slow_game_and_its_fallback_the_plain_one() -> None:
    """Actions that read the region the robot was in win both games; actions that must switch exactly
    as the robot enters a region win only the plain game, which JTLV falls back to (LTLMoP's verdict)."""
    assert verdict(compiled("options/options.spec").spec) == "realizable"
    name = "fastslow_fallback/fastslow_fallback.spec"
    text = read_file(FIXTURES / name)
    assert verdict(compiled(name).spec) == "unrealizable"
    assert verdict(compiled(name, text.replace("fastslow: True", "fastslow: False")).spec) == "realizable"


def test_a_non_convex_region_is_kept_whole_without_convexify_and_cut_with_it() -> None:
    whole = compiled("nonconvex/nonconvex.spec")
    assert [d.code for d in whole.diagnostics] == []  # the planner crosses it: no warning
    assert whole.unit.world is not None and "hall" in whole.unit.world.names
    text = read_file(FIXTURES / "nonconvex/nonconvex.spec").replace("convexify: False", "convexify: True")
    cut = compiled("nonconvex/nonconvex.spec", text)
    assert cut.unit.world is not None and "hall" not in cut.unit.world.names
    assert verdict(cut.spec) == verdict(whole.spec) == "realizable"


def test_gaps_need_the_free_space_without_it_the_goals_are_unreachable() -> None:
    text = read_file(FIXTURES / "gaps/gaps.spec").replace("decompose: True", "decompose: False")
    assert verdict(compiled("gaps/gaps.spec", text).spec) == "unrealizable"


class _Bdd:
    """Formulas over now/next variables as BDDs (dd.autoref), to compare specs part by part."""

    def __init__(self, names: tuple[str, ...]) -> None:
        from dd import autoref

        self.bdd = autoref.BDD()
        self.bdd.declare(*[f"{name}{suffix}" for name in names for suffix in ("", "'")])

    def build(self, formula: gr1.Formula, primed: bool = False) -> Any:
        bdd = self.bdd
        match formula:
            case gr1.Const(value):
                return bdd.true if value else bdd.false
            case gr1.Var(name):
                return bdd.var(f"{name}'" if primed else name)
            case gr1.Next(arg):
                return self.build(arg, True)
            case gr1.Not(arg):
                return ~self.build(arg, primed)
            case gr1.And(args):
                result = bdd.true
                for arg in args:
                    result &= self.build(arg, primed)
                return result
            case gr1.Or(args):
                result = bdd.false
                for arg in args:
                    result |= self.build(arg, primed)
                return result
            case gr1.Implies(left, right):
                return ~self.build(left, primed) | self.build(right, primed)
            case gr1.Iff(left, right):
                return self.build(left, primed).equiv(self.build(right, primed))
        raise AssertionError(f"unexpected formula {formula!r}")

    def conjunction(self, conjuncts: tuple[gr1.Conjunct, ...], primed: bool = False) -> Any:
        result = self.bdd.true
        for conjunct in conjuncts:
            result &= self.build(conjunct.formula, primed)
        return result


@pytest.mark.skipif(not SLUGS.exists(), reason="../shared/bench/slugs is not beside the repository")
@pytest.mark.parametrize("name", ["firefighting", "two_customer_waiter"])
def test_the_project_compiles_to_the_formulas_ltlmop_wrote_for_slugs(name: str) -> None:
    ours = compiled(f"{name}/{name}.spec").spec
    theirs = read_slugsin(read_file(SLUGS / f"{name}.slugsin"), f"{name}.slugsin")
    assert set(ours.inputs) == set(theirs.inputs) and set(ours.outputs) == set(theirs.outputs)
    bdd = _Bdd(ours.inputs + ours.outputs)
    # LTLMoP's converter writes the system init into [ENV_INIT] (robotics semantics): compare the inits
    # together, then each other part as a whole.
    our_init = bdd.conjunction(ours.part("env_init")) & bdd.conjunction(ours.part("sys_init"))
    their_init = bdd.conjunction(theirs.part("env_init")) & bdd.conjunction(theirs.part("sys_init"))
    # Our encoding also says "the next region code is valid" as a safety; LTLMoP's slugsin leaves it
    # to the topology, which keeps a robot in valid codes: the safeties agree wherever the code is valid.
    assert ours.regions is not None
    valid = bdd.bdd.false
    for code in ours.regions.codes:
        cube = bdd.bdd.true
        for bit, value in zip(ours.regions.bits, code, strict=True):
            cube &= bdd.bdd.var(bit) if value else ~bdd.bdd.var(bit)
        valid |= cube
    assert our_init == their_init
    for part in ("env_safety", "sys_safety", "env_liveness"):
        assert bdd.conjunction(ours.part(part)) & valid == bdd.conjunction(theirs.part(part)) & valid, part
    # slugs primes system goals (read at the next state); ours are read now: the same goals, in order.
    our_goals = [bdd.build(c.formula, True) for c in ours.part("sys_liveness")]
    their_goals = [bdd.build(c.formula) for c in theirs.part("sys_liveness")]
    assert our_goals == their_goals
    assert verdict(ours) == "realizable"


def test_a_syntax_error_is_reported_on_the_line_of_the_ltlmop_file() -> None:
    text = read_file(FIXTURES / "customs/customs.spec").replace("Visit dock", "Visit dock dock")
    with pytest.raises(AssertionError) as raised:
        compiled("customs/customs.spec", text)
    line = text.splitlines().index("Visit dock dock") + 1
    assert str(raised.value).startswith(f"specs/ltlmop/customs/customs.spec:{line}:12: error:")


def test_slurp_projects_get_not_supported_at_the_parser_option() -> None:
    text = read_file(FIXTURES / "customs/customs.spec").replace("parser: structured", "parser: slurp")
    translation, diagnostics = translate("customs/customs.spec", text)
    assert translation is None
    (error,) = [d for d in diagnostics.items if d.severity == "error"]
    assert error.code == codes.UNSUPPORTED_PARSER.code and "'slurp' parser is not supported" in error.message
    assert render_all([error]).splitlines()[1].strip().endswith("parser: slurp")


def test_a_missing_region_file_is_reported_at_the_setting() -> None:
    text = read_file(FIXTURES / "customs/customs.spec").replace("customs.regions", "custom.regions")
    translation, diagnostics = translate("customs/customs.spec", text)
    assert translation is None and diagnostics.items[0].code == codes.REGION_FILE_MISSING.code
    assert "custom.regions" in render_all(diagnostics.items)


def test_disabled_propositions_are_left_out() -> None:
    spec = compiled("firefighting/firefighting.spec").spec
    assert "fire" not in spec.inputs and "extinguish" not in spec.outputs


def context(**kinds: str) -> Context:
    return Context(
        kinds=dict(kinds),
        renames={"start": "start_"},
        region_words={"living": "(living_1 or living_2)", "kitchen": "kitchen", "near_kitchen": "(k or n)"},
        region_pieces={
            "living": ("living_1", "living_2"),
            "kitchen": ("kitchen",),
            "near_kitchen": ("k", "n"),
        },
        singular={"Corner": "Corners"},
    )


@pytest.mark.parametrize(
    ("line", "expected"),
    [
        ("Visit living", "Visit (living_1 or living_2)"),
        ("If you were in near kitchen then do radio", "If you were in (k or n) then do radio"),
        ("Group Rooms is living, kitchen", "Group Rooms is living_1, living_2, kitchen"),
        ("If you are in any Corner then do radio", "If you are in any Corners then do radio"),
        (
            "Add to Corners if and only if you are sensing s",
            "Do _add_to_Corners if and only if you are sensing s",
        ),
        (
            "If you are sensing s then remove from group Corners",
            "If you are sensing s then do _remove_from_Corners",
        ),
        ("Always do radio and do not beep", "Do radio and do not beep"),
        ("If you are activating fire then do radio", "If you are sensing fire then do radio"),
        ("If you did not activate fire then do radio", "If you did not sense fire then do radio"),
        ("If you sensed radio then do beep", "If you activated radio then do beep"),
        ("Do radio if and only if you are sensing start", "Do radio if and only if you are sensing start_"),
        ("Visit kitchen  # the kitchen", "Visit kitchen"),
    ],
)
def test_rewrites(line: str, expected: str) -> None:
    rewrite = rewrite_line(line, context(fire="sensor", radio="action", beep="action", start_="sensor"))
    assert rewrite.text == expected
    assert bool(rewrite.notes) == (line.partition("#")[0].strip() != expected)


DETERMINISM = """
import hashlib, sys
from pathlib import Path
from hindsight.compiler.diagnostics import Diagnostics
from hindsight.compiler.ltlmop.importer import import_project
from hindsight.compiler.source import Source
for path in sorted(Path("specs/ltlmop").glob("*/*.spec")):
    if path.parent.name == "errors":
        continue
    found = import_project(Source(str(path), path.read_text()), lambda p: Path(p).read_text(), Diagnostics(),
                           map_name="x.map.yaml")
    text = found.mission + found.map_text + found.report
    print(path.parent.name, hashlib.sha256(text.encode()).hexdigest())
"""


def test_imports_are_byte_stable_across_hash_seeds() -> None:
    import os
    import subprocess
    import sys

    outputs = []
    for seed in ("0", "12345"):
        environment = {**os.environ, "PYTHONHASHSEED": seed}
        run = subprocess.run(
            [sys.executable, "-c", DETERMINISM],
            cwd=REPO,
            env=environment,
            capture_output=True,
            text=True,
            check=True,
        )
        outputs.append(run.stdout)
    assert outputs[0] == outputs[1] and outputs[0].count("\n") == len(VERDICTS) + len(DIFFERENCES)


CONFIG = """[General Config]
Name: basicsim

[Robot1 Config]
CalibrationMatrix: # 3x3 matrix for converting coordinates, stored as lab->map
array([[  50.,   0.,  100.],
       [   0., -50.,  300.],
       [   0.,   0.,    1.]])
InitHandler: basicSim.BasicSimInitHandler(init_region="dock")
"""


def test_a_configs_calibration_matrix_sets_the_scale(tmp_path: Path) -> None:
    for name in ("customs.spec", "customs.regions"):
        (tmp_path / name).write_text(read_file(FIXTURES / "customs" / name), encoding="utf-8")
    (tmp_path / "configs").mkdir()
    (tmp_path / "configs" / "basicsim.config").write_text(CONFIG, encoding="utf-8")
    diagnostics = Diagnostics()
    spec = tmp_path / "customs.spec"
    translation = translate_project(Source(str(spec), read_file(spec)), read_file, diagnostics)
    assert translation is not None
    # lab -> map is x_px = 50 x + 100, y_px = 300 - 50 y; inverted, the dock (0..100 px) is x -2..0, y 4..6.
    assert "points: [[-2, 4], [0, 4], [0, 6], [-2, 6]]" in translation.imported.map_text
    assert "CalibrationMatrix" in translation.imported.report
