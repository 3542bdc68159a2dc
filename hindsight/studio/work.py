"""The Studio's long work, run in a worker process: synthesize a mission, simulate a scenario.

In: the folder's root, a path inside it and (for a mission) the editor's text, plus a `report(fraction,
text)` callback for the progress bar. Out: plain JSON-ready data for the page. The calls are the
project's own: the pipeline, `backends.solver.solve` (its `progress`/`limits` keywords when the solver
has them), the independent verifier, `backends.diagnosis_report` for an unrealizable mission, Graphviz
through `backends.automaton_dot`, and the runtime (`runtime.run`, `runtime.resynthesizer`) for a run.
"""

from __future__ import annotations

import inspect
import json
import subprocess
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import yaml

from hindsight.compiler.diagnostics import Diagnostics
from hindsight.compiler.source import Source
from hindsight.studio.analysis import compile_text, diagnostic_data, relative_diagnostics
from hindsight.studio.files import FileRefused, Folder

Report = Callable[[float, str], None]
Budget = dict[str, Any]  # "timeout" (seconds) and "max_memory" (MB) for the solver's limits
# Graphviz took over 100 s on search_and_rescue's 424 transitions on a loaded 2-core machine, so the page
# draws the full automaton only when small, and gives `dot` a time limit.
RENDER_LIMIT = 150
DOT_SECONDS = 20.0
COUNTER_STATES = 20_000  # a counter-strategy larger than this is not offered for play


def synthesize(root: str, path: str, text: str, limits: Budget, report: Report) -> dict[str, Any]:
    """Compile and solve a mission; the verdict, the time, and the verified automaton or the explanation."""
    from hindsight.backends.synthesis import Verified, synthesize_verified

    folder = Folder.at(root)
    report(0.02, "compiling")
    compilation, diagnostics = compile_text(folder, path, text)
    if compilation is None:
        return {"kind": "error", "diagnostics": [diagnostic_data(d, path) for d in diagnostics]}
    spec = compilation.spec
    report(0.1, "solving")
    started = time.perf_counter()
    try:
        result = synthesize_verified(spec, source_path=path, **_solver_options(limits, report))
    except Exception as error:
        if type(error).__name__ != "LimitExceeded":
            raise
        return {"kind": "limit", "message": str(error)}
    solved = time.perf_counter() - started  # with the diagnosis of an unrealizable mission
    if not isinstance(result, Verified) or result.automaton is None:
        explanation = getattr(result, "explanation", None)
        return {
            "kind": "unrealizable",
            "seconds": round(solved, 3),
            "reason": getattr(result, "reason", "unrealizable"),
            "diagnosis": json.loads(explanation.json) if explanation is not None else None,
            "text": explanation.text if explanation is not None else "",
            "counter": _counter_strategy(spec, report),
        }
    automaton = result.automaton
    report(0.8, "drawing")
    return {
        "kind": "realizable",
        "seconds": round(solved, 3),
        "verified": True,  # synthesize_verified raises when the independent verifier disagrees
        "automaton": json.loads(_automaton_json(automaton, spec)),
        "variables": [{"name": v.name, "kind": v.kind} for v in spec.variables],
        "by_goal": states_by_goal(automaton, spec),
        "pictures": pictures(automaton, spec),
        "warnings": _assumption_warnings(spec),
    }


def _solver_options(limits: Budget, report: Report) -> dict[str, Any]:
    """Return the solver's `progress` and `limits` keywords (those its signature takes)."""
    from hindsight.backends.solver import solve

    parameters = inspect.signature(solve).parameters
    options: dict[str, Any] = {}
    if "progress" in parameters:
        options["progress"] = _progress_adapter(report)
    if "limits" in parameters:
        from hindsight.backends.solver.limits import Limits

        options["limits"] = Limits(timeout=limits.get("timeout"), max_memory=limits.get("max_memory"))
    return options


def _progress_adapter(report: Report) -> Callable[[Any], None]:
    """Map the solver's `Progress` snapshots onto the bar's 0.1..0.6, at most ten reports a second."""
    last = [0.0]

    def progress(snapshot: Any) -> None:
        now = time.monotonic()
        if now - last[0] < 0.1:
            return
        last[0] = now
        phase = getattr(snapshot, "phase", "fixpoint")
        if phase == "encoding":
            fraction = 0.12
        elif phase == "strategy":
            fraction = 0.55
        else:  # the number of Z iterations is not known ahead: each one fills half of what is left
            goals = max(1, getattr(snapshot, "goals", 1))
            z = max(1, getattr(snapshot, "z_iteration", 1))
            within = (getattr(snapshot, "goal", 0) + 1) / goals
            fraction = 0.15 + 0.35 * (1 - 0.5 ** (z - 1 + within))
        describe = getattr(snapshot, "describe", None)
        report(fraction, describe() if callable(describe) else f"solving ({phase})")

    return progress


def _counter_strategy(spec: Any, report: Report) -> dict[str, Any] | None:
    """Return the environment's winning strategy (Hindsight's JSON as data) for play, or None if too big."""
    from hindsight.backends.counter_strategy import emit_counter_json
    from hindsight.backends.solver.counterstrategy import extract_counter_strategy

    report(0.85, "extracting the environment's counter-strategy")
    strategy = extract_counter_strategy(spec, max_states=COUNTER_STATES)
    return json.loads(emit_counter_json(strategy)) if strategy is not None else None


def _automaton_json(automaton: Any, spec: Any) -> str:
    from hindsight.backends.automaton_json import emit_automaton_json

    return emit_automaton_json(automaton, spec)


def _assumption_warnings(spec: Any) -> list[str]:
    from hindsight.backends.explain import vacuity_diagnostics  # what `hindsight compile` warns of too
    from hindsight.backends.solver.diagnosis import check_assumptions

    vacuity = [f"{d.message} [{d.code}]" for d in vacuity_diagnostics(spec, None)]
    return [f"{w.message} [{w.kind}]" for w in check_assumptions(spec)] + vacuity


def states_by_goal(automaton: Any, spec: Any) -> list[dict[str, Any]]:
    """Return, for each system goal, its text and the states that pursue it (id, region, actions)."""
    decode_region = _region_decoder()
    hidden = set(spec.regions.bits) if spec.regions is not None else set()
    texts = list(automaton.goals)
    rows: list[dict[str, Any]] = [{"goal": j, "text": t, "states": []} for j, t in enumerate(texts)]
    for state in automaton.states:
        values = automaton.valuation(state)
        region = decode_region(spec.regions, values) if spec.regions is not None else None
        actions = [n for n in automaton.outputs if values[n] and n not in hidden]
        sensors = [n for n in automaton.inputs if values[n]]
        if 0 <= state.goal < len(rows):
            rows[state.goal]["states"].append(
                {"id": state.id, "region": region, "actions": actions, "sensors": sensors}
            )
    return rows


def _region_decoder() -> Callable[..., str | None]:
    """Return the function that names the region a valuation's bits encode (it is moving modules)."""
    try:
        from hindsight.compiler.maps import decode

        return decode
    except ImportError:  # pragma: no cover - the older layout
        from hindsight.backends.automaton_json import decode_region  # type: ignore[attr-defined]

        return decode_region  # type: ignore[no-any-return]


def pictures(automaton: Any, spec: Any) -> dict[str, Any]:
    """Return the region-level picture and the automaton as SVG text, or why one is missing."""
    from hindsight.backends.automaton_dot import can_render, emit_automaton_dot, emit_region_dot

    if not can_render():
        return {"note": "Graphviz's dot is not installed: no region-level picture and no automaton picture"}
    out: dict[str, Any] = {}
    notes = []
    regions = emit_region_dot(automaton, spec)
    if regions is not None:
        out["regions"] = _svg(regions)
        if out["regions"] is None:
            notes.append(f"the region picture took over {DOT_SECONDS:g} s to lay out")
    transitions = sum(len(s.successors) for s in automaton.states)
    if transitions <= RENDER_LIMIT:
        out["automaton"] = _svg(emit_automaton_dot(automaton, spec))
        if out["automaton"] is None:
            notes.append(f"the automaton took over {DOT_SECONDS:g} s to lay out")
    else:
        notes.append(
            f"{len(automaton.states)} states, {transitions} transitions: too many to draw here"
            " (`hindsight synth` writes the .dot; the lists below hold every state)"
        )
    if notes:
        out["note"] = "; ".join(notes)
    return out


def _svg(dot: str) -> str | None:
    """Lay out DOT source with Graphviz's `dot` as SVG; None when it takes longer than DOT_SECONDS."""
    try:
        done = subprocess.run(
            ["dot", "-Tsvg"], input=dot.encode("utf-8"), capture_output=True, timeout=DOT_SECONDS, check=True
        )
    except (subprocess.TimeoutExpired, subprocess.CalledProcessError, OSError):
        return None
    return done.stdout.decode("utf-8")


# ---------------------------------------------------------------- simulation


def simulate(root: str, path: str, text: str | None, limits: Budget, report: Report) -> dict[str, Any]:
    """Run a scenario (the file at `path`, or `text` as if it were that file); the replay's data."""
    from hindsight.backends.synthesis import Verified, synthesize_verified
    from hindsight.runtime.prepare import prepare_scenario
    from hindsight.runtime.resynthesizer import Resynthesizer
    from hindsight.runtime.run import run
    from hindsight.studio.replay import relative_to, replay_data

    folder = Folder.at(root)
    where = folder.resolve(path, kind="scenario")
    if text is None:
        text = folder.read(path, kind="scenario")
    report(0.05, "checking the scenario")
    confine_scenario(folder, where, text)
    diagnostics = Diagnostics()
    scenario = prepare_scenario(Source(str(where), text), diagnostics)
    if scenario is None or diagnostics.has_errors:
        items = relative_diagnostics(diagnostics.items, folder)
        return {"kind": "error", "diagnostics": [diagnostic_data(d, path) for d in items]}
    spec = scenario.compilation.spec
    report(0.2, "solving")
    try:  # verified as `hindsight run` does; a wrong automaton raises VerificationError
        result = synthesize_verified(
            spec, explain=False, **_solver_options(limits, lambda fraction, stage: report(0.2, stage))
        )
    except Exception as error:
        if type(error).__name__ != "LimitExceeded":
            raise
        return {"kind": "limit", "message": str(error)}
    if not isinstance(result, Verified) or result.automaton is None:
        return {"kind": "unrealizable", "message": "the mission is unrealizable: nothing to run"}
    report(0.4, "simulating")
    hook = Resynthesizer(scenario.compilation, scenario.source)
    trace = run(scenario, result.automaton, spec, resynthesize=hook)
    report(0.9, "preparing the replay")
    data = replay_data(scenario, trace, hook.steps, name=Path(path).name, automaton=result.automaton)
    return {"kind": "run", "replay": relative_to(data, str(folder.root))}


def confine_scenario(folder: Folder, where: Path, text: str) -> None:
    """Refuse a scenario whose spec, or that spec's map, lies outside the folder (before reading them)."""
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError:
        return  # the scenario reader reports it, with its position
    if not isinstance(data, dict) or not isinstance(data.get("spec"), str):
        return
    spec_path = (where.parent / data["spec"]).resolve()
    if not folder.contains(spec_path):
        raise FileRefused(f"the scenario's spec '{data['spec'][:80]}' is outside the Studio's folder")
    try:
        spec_text = folder.read_path(spec_path)
    except FileRefused:
        return  # reported by the scenario reader as spec-not-found
    header = spec_text.split("\n---", 1)[0]
    for line in header.splitlines():
        if line.startswith("map:"):
            target = line[4:].split("#", 1)[0].strip().strip("'\"")
            if target and not folder.contains(spec_path.parent / target):
                raise FileRefused(f"the spec's map '{target[:80]}' is outside the Studio's folder")


TASKS: dict[str, Callable[..., dict[str, Any]]] = {"synthesize": synthesize, "simulate": simulate}
