"""Render a diagnosis of an unrealizable spec for users: plain text and JSON.

Entry point for the command line: `explain_unrealizable(spec, path=None) -> (text, json)` diagnoses a
`gr1.Spec` the solver found unrealizable (`backends.solver.diagnosis.diagnose`, which never raises) and
returns what to print (the category in one sentence, the core sentences as `path:line: text`, the losing
run as a table) and the JSON for `<stem>.diagnosis.json`. `path` names the spec file in the core lines
(default: the spec's name). Both are deterministic: no timings, sorted JSON keys.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from hindsight.backends.solver.counterplay import Playout, Step
from hindsight.backends.solver.diagnosis import AssumptionWarning, Diagnosis, diagnose
from hindsight.backends.solver.diagnosis_core import Core, Unit
from hindsight.compiler import gr1

ENV_PARTS = frozenset({"env_init", "env_safety", "env_liveness"})


def explain_unrealizable(spec: gr1.Spec, path: str | None = None) -> tuple[str, str]:
    """Diagnose an unrealizable spec; return (text for the user, JSON for the .diagnosis.json file)."""
    diagnosis = diagnose(spec)
    try:
        text = render_diagnosis_text(diagnosis, path) + _fastslow_note(spec, path)
        return text, diagnosis_json(diagnosis, path)
    except Exception as error:  # the command line prints this instead of a traceback
        problem = f"{type(error).__name__}: {error}"
        text = f"{path or spec.name}: unrealizable\nnote: the diagnosis could not be rendered: {problem}\n"
        return text, json.dumps({"version": 1, "spec": spec.name, "problems": [problem]}, indent=2) + "\n"


# ---------------------------------------------------------------- text

FASTSLOW_NOTE = "fastslow:"  # how compiler/passes/fastslow.py marks the copies it adds


def _fastslow_note(spec: gr1.Spec, path: str | None) -> str:
    """Say so when the header's `fastslow: true` is what makes the spec unrealizable: without the
    copies it added (a next action tied to the next region, read while the robot is still in the old
    one), the spec is realizable. Names the header line when the file can be read."""
    import dataclasses

    from hindsight.backends.solver import Realizable, solve

    copies = [c for c in spec.sys_safety if FASTSLOW_NOTE in c.provenance.note]
    if not copies:
        return ""
    plain = tuple(c for c in spec.sys_safety if FASTSLOW_NOTE not in c.provenance.note)
    try:
        if not isinstance(solve(dataclasses.replace(spec, sys_safety=plain), strategy=False), Realizable):
            return ""
    except Exception:  # a note, never a reason to fail the diagnosis
        return ""
    where = path or spec.name or "spec"
    line = _header_line(path, "fastslow")
    head = f"{where}:{line}: " if line is not None else f"{where}: "
    return (
        f"{head}'fastslow: true' makes the spec unrealizable: with actions on arrival it is realizable. "
        "Immediate actions switch before the robot moves, so an action tied to a region must also hold "
        "while the robot is still in its old region (docs/runtime.md, Immediate actions)\n"
    )


def _header_line(path: str | None, key: str) -> int | None:
    """Return the line of `key:` in the spec file's header, if the file can be read."""
    if path is None:
        return None
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return None
    for number, line in enumerate(text.splitlines(), start=1):
        if line.strip() == "---":
            return None
        if line.split(":", 1)[0].strip() == key:
            return number
    return None


def render_diagnosis_text(diagnosis: Diagnosis, path: str | None = None) -> str:
    """Return the diagnosis as a user reads it: why, which sentences, and a run the robot loses."""
    where = path or diagnosis.spec or "spec"
    lines = [f"{where}: unrealizable" if diagnosis.category.kind != "realizable" else f"{where}: realizable"]
    lines.append(f"why: {diagnosis.category.message}")
    if diagnosis.core is not None:
        lines.extend(_core_text(diagnosis.core, where))
    if diagnosis.playout is not None:
        lines.extend(_playout_text(diagnosis.playout))
    for warning in diagnosis.warnings:
        lines.append(f"warning: {warning.message}")
    for problem in diagnosis.problems:
        lines.append(f"note: the diagnosis is incomplete: {problem}")
    return "\n".join(lines) + "\n"


def _core_text(core: Core, where: str) -> list[str]:
    lines = [""]
    if not core.units:
        lines.append("core: the assumptions and the map alone make the spec unrealizable")
    else:
        proven = "without any one of them, the others can be" if core.minimal else "maybe not minimal"
        lines.append(f"core: these sentences cannot all be met ({proven}):")
        lines.extend(f"  {_located(unit, where)}" for unit in core.units)
    context = _context(core.fixed, core.has_map)
    if context:
        lines.append(f"  given {context}.")
    if core.alternatives:
        lines.append("other cores (the spec stays unrealizable until every core is broken):")
        lines.extend(f"  {_lines_of(alternative)}" for alternative in core.alternatives)
        if core.shared:
            shared = "; ".join(f"{_line_word(unit)} {_quoted(unit)}" for unit in core.shared)
            if core.complete:
                lines.append(f"in every core: {shared}: changing it may fix them all")
            else:  # a core not found may not contain it
                lines.append(f"in every core found: {shared}: changing it may fix those")
        if not core.complete:
            lines.append(f"  (there may be more cores: the search stopped at {core.stopped or 'its limits'})")
    elif core.minimal and not core.complete:
        lines.append(f"other cores: there may be some (the search stopped at {core.stopped or 'its limits'})")
    lines.append(f"  ({core.solver_calls} realizability checks)")
    return lines


def _located(unit: Unit, where: str) -> str:
    return f"{where}:{unit.line}: {unit.text}" if unit.line is not None else f"{where}: {unit.text}"


def _quoted(unit: Unit) -> str:
    return f'"{unit.text}"'


def _line_word(unit: Unit) -> str:
    return f"line {unit.line}" if unit.line is not None else "(no line)"


def _lines_of(units: Sequence[Unit]) -> str:
    """Return a core in one line: its line numbers, then its sentences (file lines are not repeated)."""
    numbers = [str(unit.line) for unit in units if unit.line is not None]
    if len(numbers) == len(units) and all(unit.sentence is None for unit in units):
        return f"lines {', '.join(numbers)}"
    texts = "; ".join(_quoted(unit) for unit in units)
    return f"lines {', '.join(numbers)}: {texts}" if numbers else texts


def _context(fixed: Sequence[Unit], has_map: bool) -> str:
    """Return what was kept throughout in words: the environment assumptions, the robot's start, the map."""
    assumptions = [u.line for u in fixed if u.line is not None and u.conjuncts[0][0] in ENV_PARTS]
    start = [u.line for u in fixed if u.line is not None and u.conjuncts[0][0] == "sys_init"]
    parts = []
    if assumptions:
        parts.append(f"the environment assumptions ({_ranges(assumptions)})")
    if start:
        parts.append(f"the robot's start ({_ranges(start)})")
    if has_map:
        parts.append("the map")
    if len(parts) < 2:
        return "".join(parts)
    return ", ".join(parts[:-1]) + " and " + parts[-1]


def _ranges(numbers: Sequence[int]) -> str:
    """Return line numbers as `line 3` or `lines 3, 5-7`."""
    spans: list[tuple[int, int]] = []
    for n in sorted(set(numbers)):
        if spans and n == spans[-1][1] + 1:
            spans[-1] = (spans[-1][0], n)
        else:
            spans.append((n, n))
    text = ", ".join(f"{a}" if a == b else f"{a}-{b}" for a, b in spans)
    return f"line {text}" if len(numbers) == 1 else f"lines {text}"


def _playout_text(playout: Playout) -> list[str]:
    header = ("step", "sensors", "region", "actions", "what happens")
    rows = [header, *(_row(step) for step in playout.steps)]
    widths = [max(len(row[k]) for row in rows) for k in range(len(header) - 1)]
    lines = ["", "how the environment wins:"]
    for row in rows:
        cells = [cell.ljust(width) for cell, width in zip(row[:-1], widths, strict=True)]
        lines.append(("  " + "  ".join(cells) + "  " + row[-1]).rstrip())
    lines.append(playout.summary)
    return lines


def _row(step: Step) -> tuple[str, str, str, str, str]:
    region = step.region or "-"
    return (
        f"{step.index}",
        ", ".join(step.sensors) or "-",
        f"({region})" if step.stuck and step.region else region,
        "-" if step.stuck else ", ".join(step.actions) or "-",
        step.note,
    )


# ---------------------------------------------------------------- JSON


def diagnosis_json(diagnosis: Diagnosis, path: str | None = None) -> str:
    """Return the diagnosis as JSON (sorted keys, indent 2, no timings)."""
    return json.dumps(diagnosis_data(diagnosis, path), sort_keys=True, indent=2) + "\n"


def diagnosis_data(diagnosis: Diagnosis, path: str | None = None) -> dict[str, Any]:
    """Return the diagnosis as plain data (what `diagnosis_json` prints)."""
    category = diagnosis.category
    return {
        "version": 1,
        "spec": diagnosis.spec,
        "path": path,
        "initial": diagnosis.initial,
        "category": {"kind": category.kind, "message": category.message, "goal": category.goal},
        "core": _core_data(diagnosis.core) if diagnosis.core is not None else None,
        "playout": _playout_data(diagnosis.playout) if diagnosis.playout is not None else None,
        "warnings": [_warning_data(w) for w in diagnosis.warnings],
        "problems": list(diagnosis.problems),
    }


def _unit_data(unit: Unit) -> dict[str, Any]:
    return {"line": unit.line, "sentence": unit.sentence, "text": unit.text}


def _core_data(core: Core) -> dict[str, Any]:
    return {
        "sentences": [_unit_data(u) for u in core.units],
        "alternatives": [[_unit_data(u) for u in alternative] for alternative in core.alternatives],
        "shared": [_unit_data(u) for u in core.shared],
        "fixed": [_unit_data(u) for u in core.fixed],
        "has_map": core.has_map,
        "minimal": core.minimal,
        "complete": core.complete,
        "solver_calls": core.solver_calls,
    }


def _playout_data(playout: Playout) -> dict[str, Any]:
    return {
        "ending": playout.ending,
        "loop_start": playout.loop_start,
        "goal": playout.goal,
        "summary": playout.summary,
        "steps": [
            {
                "index": step.index,
                "sensors": list(step.sensors),
                "region": step.region,
                "actions": list(step.actions),
                "note": step.note,
                "stuck": step.stuck,
                "values": dict(step.values),
            }
            for step in playout.steps
        ],
    }


def _warning_data(warning: AssumptionWarning) -> dict[str, Any]:
    return {"kind": warning.kind, "message": warning.message, "assumption": warning.assumption}
