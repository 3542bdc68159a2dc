"""The Studio's long work, run in a worker process: synthesize a mission, simulate a scenario.

In: the folder's root, a path inside it and (for a mission) the editor's text, plus a `report(fraction,
text)` callback for the progress bar. Out: plain JSON-ready data for the page. The calls are the
project's own: the pipeline, `backends.solver.solve` (with its `progress` and `limits`), the
independent verifier, `backends.diagnosis_report` for an unrealizable mission, Graphviz through
`backends.automaton_dot`, and the runtime (`runtime.run`, `runtime.resynthesizer`) for a run.
"""

from __future__ import annotations

import json
import subprocess
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from hindsight.compiler.diagnostics import Diagnostics
from hindsight.compiler.source import Source
from hindsight.studio.analysis import compile_text, diagnostic_data, relative_diagnostics
from hindsight.studio.files import Folder

Report = Callable[[float, str], None]
Budget = dict[str, Any]  # "timeout" (seconds) and "max_memory" (MB) for the solver's limits
# The page draws the full automaton only when small (controller_files.RENDER_LIMIT), and gives `dot` a
# time limit.
DOT_SECONDS = 20.0
COUNTER_STATES = 20_000  # a counter-strategy larger than this is not offered for play


def synthesize(root: str, path: str, text: str, limits: Budget, report: Report) -> dict[str, Any]:
    """Compile and solve a mission; the verdict, the time, and the verified automaton or the explanation."""
    from hindsight.backends.solver.limits import LimitExceeded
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
    except LimitExceeded as error:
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
        "warnings": _assumption_warnings(spec, limits),
    }


def _solver_options(limits: Budget, report: Report) -> dict[str, Any]:
    """Return the solver's `progress` and `limits` keywords."""
    from hindsight.backends.solver.limits import Limits

    bounds = Limits(timeout=limits.get("timeout"), max_memory=limits.get("max_memory"))
    return {"progress": _progress_adapter(report), "limits": bounds}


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


def _assumption_warnings(spec: Any, limits: Budget) -> list[str]:
    from hindsight.backends.solver.diagnosis import check_assumptions
    from hindsight.backends.solver.limits import Limits
    from hindsight.backends.vacuity_warnings import (
        vacuity_diagnostics,
    )  # what `hindsight compile` warns of too

    bounds = Limits(timeout=limits.get("timeout"), max_memory=limits.get("max_memory"))
    vacuity = [f"{d.message} [{d.code}]" for d in vacuity_diagnostics(spec, None, bounds)]
    return [f"{w.message} [{w.kind}]" for w in check_assumptions(spec)] + vacuity


def states_by_goal(automaton: Any, spec: Any) -> list[dict[str, Any]]:
    """Return, for each system goal, its text and the states that pursue it (id, region, actions)."""
    hidden = set(spec.regions.bits) if spec.regions is not None else set()
    texts = list(automaton.goals)
    rows: list[dict[str, Any]] = [{"goal": j, "text": t, "states": []} for j, t in enumerate(texts)]
    for state in automaton.states:
        values = automaton.valuation(state)
        region = spec.regions.decode(values) if spec.regions is not None else None
        actions = [n for n in automaton.outputs if values[n] and n not in hidden]
        sensors = [n for n in automaton.inputs if values[n]]
        if 0 <= state.goal < len(rows):
            rows[state.goal]["states"].append(
                {"id": state.id, "region": region, "actions": actions, "sensors": sensors}
            )
    return rows


def pictures(automaton: Any, spec: Any) -> dict[str, Any]:
    """Return the region-level picture and the automaton as SVG text, or why one is missing."""
    from hindsight.backends.automaton_dot import emit_automaton_dot, emit_region_dot, renderer
    from hindsight.backends.controller_files import drawable, transition_count

    program = renderer()
    if program is None:
        return {"note": "Graphviz's dot is not installed: no region-level picture and no automaton picture"}
    out: dict[str, Any] = {}
    notes = []
    regions = emit_region_dot(automaton, spec)
    if regions is not None:
        out["regions"], problem = _svg(program, regions)
        if out["regions"] is None:
            notes.append(f"the region picture {problem}")
    if drawable(automaton):
        out["automaton"], problem = _svg(program, emit_automaton_dot(automaton, spec))
        if out["automaton"] is None:
            notes.append(f"the automaton {problem}")
    else:
        notes.append(
            f"{len(automaton.states)} states, {transition_count(automaton)} transitions: too many to draw"
            " here (`hindsight synth` writes the .dot; the lists below hold every state)"
        )
    if notes:
        out["note"] = "; ".join(notes)
    return out


def _svg(program: str, dot: str) -> tuple[str | None, str]:
    """Lay out DOT source as SVG with the renderer `automaton_dot.renderer()` found; (None, what went
    wrong) when it fails or takes longer than DOT_SECONDS."""
    try:
        done = subprocess.run(
            [program, "-Tsvg"],
            input=dot.encode("utf-8"),
            capture_output=True,
            timeout=DOT_SECONDS,
            check=True,
        )
    except subprocess.TimeoutExpired:
        return None, f"took over {DOT_SECONDS:g} s to lay out"
    except (subprocess.CalledProcessError, OSError) as error:
        return None, f"could not be laid out ({Path(program).name}: {error})"
    return done.stdout.decode("utf-8", "replace"), ""


# ---------------------------------------------------------------- simulation


def simulate(root: str, path: str, text: str | None, limits: Budget, report: Report) -> dict[str, Any]:
    """Run a scenario (the file at `path`, or `text` as if it were that file); the replay's data."""
    from hindsight.backends.solver.limits import LimitExceeded
    from hindsight.backends.synthesis import Verified, synthesize_verified
    from hindsight.runtime.prepare import prepare_scenario
    from hindsight.runtime.resynthesizer import Resynthesizer
    from hindsight.runtime.run import run
    from hindsight.studio.export import replay_page
    from hindsight.studio.replay import relative_to, replay_data

    folder = Folder.at(root)
    where = folder.resolve(path, kind="scenario")
    if text is None:
        text = folder.read(path, kind="scenario")
    report(0.05, "checking the scenario")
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
    except LimitExceeded as error:
        return {"kind": "limit", "message": str(error)}
    if not isinstance(result, Verified) or result.automaton is None:
        return {"kind": "unrealizable", "message": "the mission is unrealizable: nothing to run"}
    report(0.4, "simulating")
    hook = Resynthesizer(scenario.compilation, scenario.source)
    trace = run(scenario, result.automaton, spec, resynthesize=hook)
    report(0.9, "preparing the replay")
    data = replay_data(scenario, trace, hook.steps, name=Path(path).name, automaton=result.automaton)
    # the Export button's file: what `hindsight run --html` writes as NAME.html for this run
    name = Path(path).name.removesuffix(".yaml").removesuffix(".scenario")
    exported = {**data, "name": name, "groups": [[g, list(m)] for g, m in spec.groups]}
    return {
        "kind": "run",
        "replay": relative_to(data, str(folder.root)),
        "html": {"name": f"{name}.html", "text": replay_page(relative_to(exported, str(folder.root)))},
    }


TASKS: dict[str, Callable[..., dict[str, Any]]] = {"synthesize": synthesize, "simulate": simulate}
