"""Explanation report: a GR(1) spec (after region encoding) in, text or JSON out.

Each source sentence is listed with the GR(1) conjuncts it produced, grouped by part; then the
conjuncts no sentence produced (topology, encoding, ...) grouped by origin; then the system goals
in goal order with the sentence of each; then a warning for each vacuous goal the analysis found
(`backends/vacuity.py`: a conditional goal `[]<>(C -> R)` whose condition C the environment can keep
false for ever, or whose condition names the robot's own propositions and which never makes the robot
meet R: it keeps C false, or waits for C to become false). The emitter is pure: it solves nothing;
`goal_warnings` is the text of each warning, which compile's located warnings print too
(`backends/vacuity_warnings.py`).
`describe_provenance` is the one-line provenance comment that the other text backends write beside
each conjunct.
"""

from __future__ import annotations

import json
import re
from collections.abc import Mapping, Sequence
from typing import Any

from hindsight.backends.vacuity import MEMORY_KINDS, VacuousGoal
from hindsight.compiler import gr1

GENERATOR = "hindsight 0.2.0"

PART_TITLES: dict[gr1.Part, str] = {
    "env_init": "env init",
    "env_safety": "env safety",
    "env_liveness": "env liveness",
    "sys_init": "sys init",
    "sys_safety": "sys safety",
    "sys_liveness": "sys liveness",
}


def one_line(text: str) -> str:
    """Return text with its line breaks replaced by spaces, for a comment."""
    return " ".join(text.splitlines())


def sentence_label(sentence: gr1.Sentence) -> str:
    """Return how every backend names a sentence: its 1-based number and source line."""
    return f"s{sentence.index + 1} (line {sentence.line})"


def describe_provenance(provenance: gr1.Provenance, sentences: Mapping[int, gr1.Sentence]) -> str:
    """Return a one-line description: origin, sentence number and line, note, sentence text."""
    sentence = None if provenance.sentence is None else sentences.get(provenance.sentence)
    # A plain sentence conjunct is named by its sentence alone; every other one says its origin first.
    head: list[str] = [] if provenance.origin == "sentence" and sentence is not None else [provenance.origin]
    if sentence is not None:
        head.append(sentence_label(sentence))
    elif provenance.sentence is not None:
        head.append(f"s{provenance.sentence + 1}")
    details = [one_line(text) for text in (provenance.note, sentence.text if sentence else "") if text]
    text = " ".join(head)
    return f"{text}: {' -- '.join(details)}" if details else text


Located = tuple[gr1.Part, gr1.Conjunct]


def _by_sentence(spec: gr1.Spec) -> dict[int | None, list[Located]]:
    """Group every conjunct (with its part) by the sentence it came from, once, in spec order."""
    groups: dict[int | None, list[Located]] = {}
    for part in gr1.PARTS:
        for conjunct in spec.part(part):
            groups.setdefault(conjunct.provenance.sentence, []).append((part, conjunct))
    return groups


def _memory_variables(spec: gr1.Spec, located: list[Located]) -> tuple[str, ...]:
    notes = [c.provenance.note for _, c in located if c.provenance.origin == "memory"]
    if not notes:
        return ()
    return tuple(
        variable.name
        for variable in spec.variables
        if variable.kind in MEMORY_KINDS
        and any(re.search(rf"(?<![\w@.]){re.escape(variable.name)}(?![\w@.])", note) for note in notes)
    )


# ---------------------------------------------------------------- the report as data


def explain(spec: gr1.Spec, vacuous: Sequence[VacuousGoal] = ()) -> dict[str, Any]:
    """Return the explanation as plain data, warning of the `vacuous` goals; both renderings print this."""
    known = {sentence.index for sentence in spec.sentences}
    grouped = _by_sentence(spec)
    sentences = [
        {
            "number": sentence.index + 1,
            "index": sentence.index,
            "line": sentence.line,
            "text": sentence.text,
            "memory": list(_memory_variables(spec, grouped.get(sentence.index, []))),
            "parts": _parts(grouped.get(sentence.index, [])),
        }
        for sentence in spec.sentences
    ]
    unplaced = [item for index, items in grouped.items() if index not in known for item in items]
    unplaced.sort(key=lambda item: gr1.PARTS.index(item[0]))
    origins = list(dict.fromkeys(conjunct.provenance.origin for _, conjunct in unplaced))
    others = [
        {
            "origin": origin,
            "parts": _parts([item for item in unplaced if item[1].provenance.origin == origin]),
        }
        for origin in origins
    ]
    by_index = {sentence.index: sentence for sentence in spec.sentences}
    goals = []
    for number, conjunct in enumerate(spec.sys_liveness):
        provenance = conjunct.provenance
        sentence = by_index.get(provenance.sentence) if provenance.sentence is not None else None
        goals.append(
            {
                "goal": number,
                "formula": gr1.show(conjunct.formula),
                "origin": provenance.origin,
                "sentence": sentence.index + 1 if sentence else None,
                "line": sentence.line if sentence else None,
                "text": sentence.text if sentence else None,
                "note": provenance.note,
            }
        )
    report: dict[str, Any] = {
        "generator": f"{GENERATOR}: explanation of {spec.name or 'a GR(1) spec'}",
        "name": spec.name,
        "initial": spec.initial,
        "sentences": sentences,
        "other": others,
        "goals": goals,
    }
    warnings = goal_warnings(spec, vacuous)
    if warnings:  # only then, so that a report without warnings keeps its shape
        report["warnings"] = warnings
    return report


# ---------------------------------------------------------------- goals met by doing nothing


def goal_warnings(spec: gr1.Spec, vacuous: Sequence[VacuousGoal]) -> list[dict[str, Any]]:
    """Return a warning for each vacuous goal, with its sentence and a hint: a rewording when the
    environment keeps the condition false, what the robot may leave undone when it is the robot's."""
    by_index = {sentence.index: sentence for sentence in spec.sentences}
    warnings: list[dict[str, Any]] = []
    for found in vacuous:
        provenance = spec.sys_liveness[found.goal].provenance
        sentence = by_index.get(provenance.sentence) if provenance.sentence is not None else None
        shown = gr1.show(found.condition)
        by_environment = found.kind == "environment"
        who = (
            "the environment can keep it false for ever"
            if by_environment
            else "the robot can meet all its goals without ever meeting this one's requirement, keeping "
            "the condition false or waiting until it is"
        )
        warnings.append(
            {
                "goal": found.goal,
                "sentence": sentence.index + 1 if sentence else None,
                "line": sentence.line if sentence else None,
                "text": sentence.text if sentence else None,
                "message": f"goal {found.goal} is met whenever '{shown}' is false, and {who}: then the robot "
                "never has to do anything for it",
                "hint": _after_form(sentence.text if sentence else None)
                if by_environment
                else _robot_hint(spec, found.condition),
            }
        )
    return warnings


def _robot_hint(spec: gr1.Spec, condition: gr1.Formula) -> str:
    kinds = {v.name: v.kind for v in spec.variables}
    names = [name for name, _ in dict.fromkeys(gr1.atoms(condition)) if kinds.get(name) != "sensor"]
    shown = ", ".join(repr(name) for name in names)
    if all(kinds.get(name) in MEMORY_KINDS for name in names):
        return (
            f"nothing makes the robot set {shown}: it need never do what sets it; make that a goal of its "
            "own, or drop the condition"
        )
    return (
        f"the robot may never make {shown} true, or wait for the condition to turn false: say when it must "
        "hold and keep it until the goal is met, as Example 1 does: Do guide if and only if you are sensing "
        "person or (you were activating guide and you are not in any Safe)"
    )


# The classic condition's present tense, and the perfect tense of the memory dialect's "after each time".
_PERFECT = (
    (r"\b(?:you|the robot|it)\s+(?:are|is|were|was)\s+sensing\b", "you have sensed"),
    (r"\b(?:you|the robot|it)\s+sensed\b", "you have sensed"),
    (r"\b(?:you|the robot|it)\s+(?:are|is|were|was)\s+activating\b", "you have activated"),
    (r"\b(?:you|the robot|it)\s+activated\b", "you have activated"),
    (r"\b(?:you|the robot|it)\s+(?:are|is|were|was)\s+in\b", "you have visited"),
)


def _after_form(text: str | None) -> str:
    """Suggest the memory dialect's rewording of `If C then visit R`: R each time C has happened."""
    generic = (
        "to send the robot each time the condition happens, write 'After each time you have sensed ..., "
        "go to ...' (Table 5.1 *4, docs/memory.md)"
    )
    match = re.fullmatch(
        r"\s*if\s+(.+?)\s*,?\s*then\s+(?:visit|go\s+to)\s+(.+?)\s*", one_line(text or ""), re.I
    )
    if match is None or re.search(r"\bnot\b|\bdid\b", match.group(1), re.I):
        return generic
    condition = match.group(1)
    for pattern, perfect in _PERFECT:
        condition = re.sub(pattern, perfect, condition, flags=re.I)
    if "you have" not in condition:
        condition = f"you have sensed {condition}"
    return (
        f"to send the robot each time it happens, write 'After each time {condition}, go to "
        f"{match.group(2)}' (Table 5.1 *4, docs/memory.md)"
    )


def _parts(located: list[Located]) -> list[dict[str, Any]]:
    """Return the conjuncts grouped by part, parts in GR(1) order, conjuncts in spec order."""
    parts = []
    for part in gr1.PARTS:
        conjuncts = [
            {
                "formula": gr1.show(conjunct.formula),
                "origin": conjunct.provenance.origin,
                "note": conjunct.provenance.note,
            }
            for where, conjunct in located
            if where == part
        ]
        if conjuncts:
            parts.append({"part": part, "conjuncts": conjuncts})
    return parts


# ---------------------------------------------------------------- renderings


def emit_explain_json(spec: gr1.Spec, vacuous: Sequence[VacuousGoal] = ()) -> str:
    """Return the explanation as JSON with sorted keys."""
    return json.dumps(explain(spec, vacuous), sort_keys=True, indent=2, ensure_ascii=False) + "\n"


def emit_explain(spec: gr1.Spec, vacuous: Sequence[VacuousGoal] = ()) -> str:
    """Return the explanation as text: sentences, other conjuncts by origin, goals, warnings."""
    report = explain(spec, vacuous)
    lines = [f"# generated by {report['generator']}", f"initial: {spec.initial}", ""]
    for sentence in report["sentences"]:
        lines.append(f"s{sentence['number']} (line {sentence['line']}): {one_line(sentence['text'])}")
        if sentence["memory"]:
            lines.append(f"  memory: {', '.join(sentence['memory'])}")
        lines.extend(_render_parts(sentence["parts"], with_origin=True) or ["  (no GR(1) conjuncts)"])
        lines.append("")
    for other in report["other"]:
        lines.append(f"{other['origin']} (no sentence):")
        lines.extend(_render_parts(other["parts"], with_origin=False))
        lines.append("")
    lines.append("goals (system liveness, in goal order):")
    for goal in report["goals"]:
        if goal["sentence"] is not None:
            note = f" [{one_line(goal['note'])}]" if goal["origin"] == "quantifier" else ""
            source = f"s{goal['sentence']} (line {goal['line']}): {one_line(goal['text'])}{note}"
        else:
            source = goal["origin"] + (f": {one_line(goal['note'])}" if goal["note"] else "")
        lines.append(f"  {goal['goal']}: {goal['formula']}    <- {source}")
    if not report["goals"]:
        lines.append("  (none: the goal is true)")
    for warning in report.get("warnings", []):
        where = f"s{warning['sentence']} (line {warning['line']})" if warning["sentence"] else "a goal"
        lines.extend(("", f"warning: {where}: {warning['message']}", f"  hint: {warning['hint']}"))
    return "\n".join(lines) + "\n"


def _render_parts(parts: list[dict[str, Any]], with_origin: bool) -> list[str]:
    # Inside a sentence a derived conjunct names its origin (memory, quantifier, stay) and its note.
    lines = []
    for part in parts:
        lines.append(f"  {PART_TITLES[part['part']]}:")
        for conjunct in part["conjuncts"]:
            tags = [conjunct["origin"]] if with_origin and conjunct["origin"] != "sentence" else []
            tags += [one_line(conjunct["note"])] if conjunct["note"] else []
            suffix = f"    [{': '.join(tags)}]" if tags else ""
            lines.append(f"    {conjunct['formula']}{suffix}")
    return lines
