"""`hindsight run`: a scenario simulated end to end, re-synthesizing when the robot finds a region.

The search-and-rescue scenario (thesis Example 1) discovers danger1 from r2 and safe1 from r3: each
re-synthesis is written out, its automaton re-read and verified against the rewritten mission read back
from its GR(1) text, and the goals follow Algorithm 3's depth-first order.
"""

from __future__ import annotations

import contextlib
import io
import itertools
import json
import math
from pathlib import Path

import pytest

from hindsight.backends.automaton_json import read_automaton_json
from hindsight.backends.gr1_text import read_gr1
from hindsight.backends.solver import Realizable, solve
from hindsight.backends.verifier.verify import verify
from hindsight.cli import main
from hindsight.compiler import maps
from hindsight.compiler.resynthesis import Discovery, Snapshot
from hindsight.compiler.source import Span
from hindsight.runtime.prepare import open_scenario
from hindsight.runtime.resynthesizer import Resynthesizer
from hindsight.runtime.run import Refusal, Request, run

ROOT = Path(__file__).resolve().parent.parent
RESCUE = ROOT / "specs" / "search_and_rescue.scenario.yaml"
FILES = {
    "search_and_rescue.trace.json",
    "search_and_rescue.png",
    "search_and_rescue.picture.json",
    "search_and_rescue.json",
    "search_and_rescue.step1.gr1",
    "search_and_rescue.step1.json",
    "search_and_rescue.step2.gr1",
    "search_and_rescue.step2.json",
    "search_and_rescue.summary.json",
}


@pytest.fixture(scope="module")
def rescue_run(tmp_path_factory: pytest.TempPathFactory) -> tuple[int, str, Path]:
    out = tmp_path_factory.mktemp("run") / "rescue"
    stdout = io.StringIO()
    with contextlib.redirect_stdout(stdout):
        code = main(["run", str(RESCUE), "-o", str(out)])
    return code, stdout.getvalue(), out


def test_example1_guides_the_person_it_finds_to_a_safe_room(rescue_run: tuple[int, str, Path]) -> None:
    """The flagship demo: the person sensed at 30 s is guided to a safe room. guide rises with the
    person, the robot drives to safe1 with it on (no waiting at a doorway for the person to go away),
    guide stays on there while the person is sensed; the summary counts the Safe goal met, and the
    picture draws guide along the path into safe1."""
    code, stdout, out = rescue_run
    assert code == 0
    events = json.loads((out / "search_and_rescue.trace.json").read_text())["events"]
    seen = next(e["t"] for e in events if e["kind"] == "sensor" and e["detail"]["sensor"] == "person")
    guiding = [e for e in events if e["kind"] == "state" and "guide" in e["detail"]["outputs"]]
    assert guiding and guiding[0]["t"] == seen
    safe = next(e for e in guiding if e["detail"]["region"] in ("r0", "r1", "safe1"))
    assert safe["t"] - seen < 6.0, "the robot drives the person to safety at once"
    poses = json.loads((out / "search_and_rescue.trace.json").read_text())["poses"]
    moving = [p for p in poses if seen + 1.0 <= p[0] <= safe["t"]]
    assert all(math.dist(a[1:], b[1:]) > 0.2 for a, b in itertools.pairwise(moving)), "it never stands still"
    summary = json.loads((out / "search_and_rescue.summary.json").read_text())
    met = {goal["text"]: goal["met"] for goal in summary["goals"]}
    assert met["If you are activating guide then visit any Safe"] >= 1
    assert any(
        line.startswith("       1  If you are activating guide then visit any Safe")
        for line in stdout.splitlines()
    )
    picture = json.loads((out / "search_and_rescue.picture.json").read_text())
    spans = [span for span in picture["spans"] if span.get("action") == "guide"]
    assert len(spans) == 1 and spans[0]["to"][1] > 8.0, "drawn along the path into safe1 (y > 8)"


def test_the_run_writes_every_file_and_summarizes(rescue_run: tuple[int, str, Path]) -> None:
    code, stdout, out = rescue_run
    assert code == 0
    assert {path.name for path in out.iterdir()} == FILES
    lines = stdout.splitlines()
    assert lines[0].startswith("search_and_rescue: 90 simulated s, ") and lines[0].endswith(
        "ended by duration"
    )
    found = [line for line in lines if ": found " in line]
    assert len(found) == 2
    assert "found danger1 (dangerous_new_region): re-synthesized" in found[0]
    assert "found safe1 (safe_new_region): re-synthesized" in found[1]
    # Algorithm 3, depth-first: the new room's goal comes first
    first = lines.index(found[0])
    assert (
        lines[first + 1]
        == "    0. If you are not activating guide then visit all Dangerous (all Dangerous = danger1)"
    )


def test_every_written_automaton_verifies_against_its_written_mission(
    rescue_run: tuple[int, str, Path],
) -> None:
    _, _, out = rescue_run
    for step in (1, 2):
        spec = read_gr1((out / f"search_and_rescue.step{step}.gr1").read_text(), f"step{step}.gr1")
        automaton = read_automaton_json((out / f"search_and_rescue.step{step}.json").read_text())
        assert verify(automaton, spec).ok
        # the mission resumes where the robot was: one initial state
        assert len(automaton.initial) == 1
    step2 = read_gr1((out / "search_and_rescue.step2.gr1").read_text(), "step2.gr1")
    assert step2.regions is not None and set(step2.regions.regions) == {
        "r0",
        "r1",
        "r2",
        "r3",
        "danger1",
        "safe1",
    }
    assert dict(step2.groups)["Safe"] == ("r0", "r1", "safe1")
    assert dict(step2.groups)["Dangerous"] == ("r2", "r3", "danger1")


def test_the_trace_records_both_discoveries_in_order(rescue_run: tuple[int, str, Path]) -> None:
    _, _, out = rescue_run
    trace = json.loads((out / "search_and_rescue.trace.json").read_text())
    kinds = [
        (e["kind"], e["detail"]["region"])
        for e in trace["events"]
        if e["kind"] in ("discovery", "resynthesis")
    ]
    assert kinds == [
        ("discovery", "danger1"),
        ("resynthesis", "danger1"),
        ("discovery", "safe1"),
        ("resynthesis", "safe1"),
    ]


def test_each_state_entered_after_a_resynthesis_belongs_to_the_new_automaton() -> None:
    scenario = open_scenario(RESCUE)
    result = solve(scenario.compilation.spec)
    assert isinstance(result, Realizable) and result.automaton is not None
    hook = Resynthesizer(scenario.compilation, scenario.source)
    trace = run(scenario, result.automaton, scenario.compilation.spec, resynthesize=hook)
    automata = [result.automaton] + [step.automaton for step in hook.steps]
    assert all(automaton is not None for automaton in automata)
    current, previous_id = 0, None
    for event in trace.events:
        if event.kind == "resynthesis":
            current, previous_id = current + 1, None
        if event.kind != "state":
            continue
        automaton = automata[current]
        assert automaton is not None
        state = automaton.states[int(event.detail["state"])]
        if previous_id is not None:
            assert state.id in automaton.states[previous_id].successors
        previous_id = state.id
    assert current == 2


def test_runs_are_byte_identical(rescue_run: tuple[int, str, Path], tmp_path: Path) -> None:
    _, _, out = rescue_run
    again = tmp_path / "again"
    assert main(["run", str(RESCUE), "-o", str(again), "--no-picture"]) == 0
    for name in FILES - {"search_and_rescue.png", "search_and_rescue.picture.json"}:
        assert (again / name).read_bytes() == (out / name).read_bytes(), name


def test_a_bad_scenario_is_a_diagnostic_and_writes_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "bad.scenario.yaml"
    bad.write_text(
        RESCUE.read_text()
        .replace("duration: 90", "duratoin: 90")
        .replace("spec: search_and_rescue.spec", f"spec: {ROOT / 'specs' / 'search_and_rescue.spec'}")
    )
    out = tmp_path / "out"
    assert main(["run", str(bad), "-o", str(out)]) == 1
    err = capsys.readouterr().err
    assert f"{bad}:" in err and "duratoin" in err and "Traceback" not in err
    assert not out.exists()


def test_a_hidden_region_overlapping_the_map_is_refused_up_front(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = RESCUE.read_text().replace("[[6, 3], [8, 3], [8, 5], [6, 5]]", "[[5, 3], [8, 3], [8, 5], [5, 5]]")
    scenario = tmp_path / "overlap.scenario.yaml"
    scenario.write_text(
        text.replace("spec: search_and_rescue.spec", f"spec: {ROOT / 'specs' / 'search_and_rescue.spec'}")
    )
    assert main(["run", str(scenario), "-o", str(tmp_path / "out"), "--no-picture"]) == 1
    err = capsys.readouterr().err
    assert "error: hidden region 'danger1' overlaps 'r2'" in err and "[overlapping-regions]" in err
    assert not (tmp_path / "out").exists()


def test_a_region_beyond_a_hidden_one_is_seen_once_that_one_is_known(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """safe1 borders only danger1; both are seen from r2, safe1 listed first: danger1 must come first."""
    spec = ROOT / "specs" / "search_and_rescue.spec"
    text = RESCUE.read_text().replace("spec: search_and_rescue.spec", f"spec: {spec}")
    head = text[: text.index("hidden:")]
    scenario = tmp_path / "chain.scenario.yaml"
    scenario.write_text(
        head
        + "hidden:\n"
        + "  - {name: safe1, points: [[8, 3], [10, 3], [10, 5], [8, 5]],\n"
        + "     sensor: safe_new_region, seen_from: [r2]}\n"
        + "  - {name: danger1, points: [[6, 3], [8, 3], [8, 5], [6, 5]],\n"
        + "     sensor: dangerous_new_region, seen_from: [r2]}\n"
    )
    out = tmp_path / "out"
    assert main(["run", str(scenario), "-o", str(out), "--no-picture"]) == 0
    stdout = capsys.readouterr().out
    found = [line.split(": found ")[1].split(" ")[0] for line in stdout.splitlines() if ": found " in line]
    assert found == ["danger1", "safe1"]
    step2 = read_gr1((out / "chain.step2.gr1").read_text(), "step2.gr1")
    assert step2.regions is not None
    assert dict(zip(step2.regions.regions, step2.regions.adjacency, strict=True))["safe1"] == ("danger1",)


def test_the_hook_refuses_a_region_that_cannot_join_the_map() -> None:
    """Called directly with a region bordering nothing known, the hook says why (a `Refusal`)."""
    scenario = open_scenario(RESCUE)
    spec = scenario.compilation.spec
    result = solve(spec)
    assert isinstance(result, Realizable) and result.automaton is not None
    hook = Resynthesizer(scenario.compilation, scenario.source)
    far = maps.Region("safe1", ((20.0, 20.0), (22.0, 20.0), (22.0, 22.0), (20.0, 22.0)), Span(0, 0))
    outputs = {name: False for name in result.automaton.outputs if not name.startswith("bit")}
    snapshot = Snapshot(region="r2", outputs=outputs, sensors={name: False for name in spec.inputs}, goal=0)
    discovery = Discovery(far, "safe_new_region", scenario.source)
    refusal = hook(Request(snapshot, discovery, spec, scenario.world, 3.0))
    assert isinstance(refusal, Refusal) and "[isolated-region]" in refusal.explanation
    (step,) = hook.steps
    assert step.automaton is None and step.failure is not None and "[isolated-region]" in step.failure
    assert hook.compilation is scenario.compilation  # the mission is unchanged


def test_the_classroom_assistant_files_each_new_room_by_its_size(tmp_path: Path) -> None:
    """Thesis Example 2 (Listing 2): each discovery joins its size class's group, the first goal."""
    scenario = ROOT / "specs" / "thesis" / "listing2_classroom.scenario.yaml"
    stdout = io.StringIO()
    with contextlib.redirect_stdout(stdout):
        assert main(["run", str(scenario), "-o", str(tmp_path / "out"), "--no-picture"]) == 0
    lines = stdout.getvalue().splitlines()
    found = [k for k, line in enumerate(lines) if ": found " in line]
    assert [lines[k].split(": found ")[1].split(" ")[0] for k in found] == ["new1", "new2", "new3", "new4"]
    assert lines[found[0] + 1].endswith("(all Classrooms = new1)")
    assert lines[found[2] + 1].endswith("(all Offices = new3)")
    step4 = read_gr1((tmp_path / "out" / "listing2_classroom.step4.gr1").read_text(), "step4.gr1")
    assert dict(step4.groups) == {
        "Classrooms": ("classroom1", "new1", "new2"),
        "Offices": ("office1", "new3", "new4"),
    }
    for step in (1, 2, 3, 4):
        automaton = read_automaton_json(
            (tmp_path / "out" / f"listing2_classroom.step{step}.json").read_text()
        )
        spec = read_gr1((tmp_path / "out" / f"listing2_classroom.step{step}.gr1").read_text(), "step.gr1")
        assert verify(automaton, spec).ok


def test_an_automaton_from_slugs_runs_after_it_is_verified(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """slugs' JSON layout (written here by `synth --json-slugs`, as slugs would) drives the same run."""
    monkeypatch.setenv("HINDSIGHT_DOT", "none")  # laying out its 424-transition picture takes minutes
    built = tmp_path / "built"
    assert (
        main(
            ["compile", str(ROOT / "specs" / "search_and_rescue.spec"), "-o", str(built), "--emit", "slugsin"]
        )
        == 0
    )
    slugsin = str(built / "search_and_rescue.slugsin")
    assert main(["synth", slugsin, "--sys-init-robotics", "--json-slugs", "-o", str(built)]) == 0
    capsys.readouterr()
    out = tmp_path / "out"
    given = str(built / "search_and_rescue.slugs.json")
    assert (
        main(["run", str(RESCUE), "--automaton", given, "--slugs-json", "-o", str(out), "--no-picture"]) == 0
    )
    assert "found danger1" in capsys.readouterr().out
    automaton = read_automaton_json((out / "search_and_rescue.json").read_text())
    assert automaton.semantics == "robotics"


def test_an_automaton_for_another_mission_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    other = tmp_path / "firefighting"
    assert main(["compile", str(ROOT / "specs" / "firefighting.spec"), "-o", str(other), "--synth"]) == 0
    capsys.readouterr()
    out = tmp_path / "out"
    code = main(["run", str(RESCUE), "--automaton", str(other / "firefighting.json"), "-o", str(out)])
    assert code == 1
    err = capsys.readouterr().err
    assert "the automaton does not realize the mission" in err and "Traceback" not in err
    assert not out.exists()


def test_an_unreadable_automaton_is_a_usage_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    broken = tmp_path / "broken.json"
    broken.write_text("{ not json")
    assert main(["run", str(RESCUE), "--automaton", str(broken), "-o", str(tmp_path / "out")]) == 2
    assert "hindsight run: error:" in capsys.readouterr().err


def test_an_unrealizable_mission_is_explained_and_nothing_is_written(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    scenario = tmp_path / "broken.scenario.yaml"
    spec = ROOT / "specs" / "firefighting_unrealizable.spec"
    scenario.write_text(f"spec: {spec}\nstart: porch\nduration: 10\n")
    out = tmp_path / "out"
    assert main(["run", str(scenario), "-o", str(out)]) == 1
    captured = capsys.readouterr()
    assert "the mission is unrealizable, nothing to run" in captured.out
    assert "unrealizable" in captured.err and "Traceback" not in captured.err
    assert not out.exists()


BLOCKED_MAP = """regions:
  - name: a
    points: [[0, 0], [4, 0], [4, 4], [0, 4]]
  - name: b
    points: [[4, 0], [8, 0], [8, 4], [4, 4]]
obstacles:
  - name: wall
    points: [[3.6, 0], [4.4, 0], [4.4, 4], [3.6, 4]]
"""
BLOCKED_SPEC = """map: blocked.map.yaml
sensors: []
actions: []
dialect: classic
---
Robot starts in a
Visit b
Visit a
"""


def test_a_robot_that_cannot_get_through_is_reported_stuck(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """An obstacle fills the door between a and b: the run stops with a `stuck` event, not a silent wait."""
    (tmp_path / "blocked.map.yaml").write_text(BLOCKED_MAP)
    (tmp_path / "blocked.spec").write_text(BLOCKED_SPEC)
    scenario = tmp_path / "blocked.scenario.yaml"
    scenario.write_text("spec: blocked.spec\nstart: a\nduration: 300\n")
    out = tmp_path / "out"
    assert main(["run", str(scenario), "-o", str(out), "--no-picture"]) == 1
    assert "ended by stuck" in capsys.readouterr().out
    trace = json.loads((out / "blocked.trace.json").read_text())
    stuck = [e for e in trace["events"] if e["kind"] == "stuck"]
    assert len(stuck) == 1 and stuck[0]["detail"]["from"] == "a" and stuck[0]["detail"]["to"] == "b"
    assert stuck[0]["t"] < 300  # it gave up well before the duration
