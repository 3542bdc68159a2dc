"""The import report: what each LTLMoP setting, region and sentence became, and why.

In: the project, its regions file, the pixel transform, the decomposition and the sentence rewrites.
Out: plain text, byte-stable: the settings (each with its counterpart, or "no counterpart" and what
that means), the map (scale, pieces of each region, every repair and cut), then each sentence beside
the sentence it became, with one line per change.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

from hindsight.compiler import lowered
from hindsight.compiler.ltlmop.decompose import Decomposition
from hindsight.compiler.ltlmop.ltl_spec import Formula
from hindsight.compiler.ltlmop.regions_file import RegionsFile
from hindsight.compiler.ltlmop.sections import Line
from hindsight.compiler.ltlmop.sentences import Rewrite
from hindsight.compiler.ltlmop.spec_file import DEFAULT_OPTIONS, Project
from hindsight.compiler.ltlmop.units import PixelTransform

_OPTION_MEANING: dict[tuple[str, str], str] = {
    ("decompose", "true"): "the map is decomposed: free space 'others' = boundary - regions - obstacles, "
    "overlaps split into pieces",
    ("decompose", "false"): "regions are used as drawn (the boundary and obstacles are not regions)",
    ("convexify", "true"): "non-convex pieces are cut into convex parts (triangles merged, Hertel-Mehlhorn)",
    ("convexify", "false"): "pieces are kept as they are (the map loader warns about non-convex ones)",
    ("use_region_bit_encoding", "true"): "encoding: binary (bit0 the most significant bit, as LTLMoP)",
    ("use_region_bit_encoding", "false"): "encoding: one-hot (one variable per region, mutual exclusion)",
    ("fastslow", "false"): "nothing to do (actions and motion change in the same step)",
    ("fastslow", "true"): "fastslow: true, Hindsight's immediate actions: synthesis adds the moment between "
    "a transition's actions and its motion (JTLV's --fastslow game) and `hindsight run` switches actions "
    "before the motion (the scenario's `actions: immediate`)",
    ("symbolic", "false"): "the explicit automaton (our .json and LTLMoP's .aut)",
    ("symbolic", "true"): "NO COUNTERPART: no .bdd strategy file (JTLV's DDDMP dump); Hindsight solves "
    "symbolically too (BDDs) and writes the explicit automaton (.json, and LTLMoP's .aut)",
    ("parser", "structured"): "dialect: classic (LTLMoP's structured English)",
    ("parser", "ltl"): "raw LTL: each formula becomes GR(1) as JTLV sorts it ([]<> goal, [] safety, else "
    "initial); there are no sentences, so no mission: the GR(1) is written as .gr1",
}


def _option_meaning(key: str, value: str) -> str:
    lowered = value.strip().lower()
    if key == "synthesizer":
        flag = " and slugs --sysInitRoboticsSemantics" if lowered == "slugs" else ""
        return (
            f"Hindsight's own GR(1) solver instead of {value}, with robotics initial semantics "
            f"(initial: robotics, as LTLMoP{flag}: every state both inits allow must be winning)"
        )
    if (key, lowered) in _OPTION_MEANING:
        return _OPTION_MEANING[(key, lowered)]
    if (key, "true" if lowered in ("1", "yes") else lowered) in _OPTION_MEANING:
        return _OPTION_MEANING[(key, "true")]
    return "NO COUNTERPART: an option Hindsight does not know (ignored)"


def write_report(
    project: Project,
    regions: RegionsFile,
    transform: PixelTransform,
    decomposition: Decomposition,
    rewrites: Sequence[tuple[Line, Rewrite]],
    renames: Mapping[str, str],
) -> str:
    """Return the import report."""
    out = _settings_and_map(project, regions, transform, decomposition, renames)
    out += ["", "Sentences", "---------"]
    changed = 0
    for line, rewrite in rewrites:
        if not rewrite.text:
            continue
        number = project.source.line_col(line.start)[0]
        out.append(f"{number:>4}: {line.text.strip()}")
        if rewrite.text == line.text.partition("#")[0].strip():
            out.append("   =  (unchanged)")
        else:
            changed += 1
            out.append(f"   -> {rewrite.text}")
        out.extend(f"      * {note}" for note in rewrite.notes)
    total = sum(1 for _, rewrite in rewrites if rewrite.text)
    out += ["", "Verdict", "-------"]
    out.extend(f"- {reason}" for reason in _verdict_notes(project, decomposition, rewrites))
    out += ["", f"{total} sentences, {changed} rewritten, {total - changed} unchanged"]
    return "\n".join(out) + "\n"


def _settings_and_map(
    project: Project,
    regions: RegionsFile,
    transform: PixelTransform,
    decomposition: Decomposition,
    renames: Mapping[str, str],
) -> list[str]:
    """Return the report's first two parts: each setting and its counterpart, then the map."""
    out: list[str] = [f"Import of the LTLMoP project {Path(project.source.path).name}", ""]
    out += ["Settings", "--------"]
    for label, props in (("Sensors", project.sensors), ("Actions", project.actions)):
        enabled = [p.name for p in props if p.enabled]
        disabled = [p.name for p in props if not p.enabled]
        out.append(f"{label}: {', '.join(enabled) or '(none)'} -> {label.lower()}")
        if disabled:
            out.append(
                f"  disabled in LTLMoP, left out (a sentence naming one is an error): {', '.join(disabled)}"
            )
    out.append(f"Customs: {', '.join(c.name for c in project.customs) or '(none)'} -> customs")
    if project.region_file is not None:
        out.append(f"RegionFile: {project.region_file.value} -> the map ({regions.layout} layout)")
    if project.config_name is not None:
        out.append(
            f"CurrentConfigName: {project.config_name.value} -> NO COUNTERPART: robot handlers are not "
            "imported (a CalibrationMatrix in the config sets the map's scale)"
        )
    out.append("CompileOptions:")
    written = {s.key: s.value for s in project.options}
    for key in sorted(set(DEFAULT_OPTIONS) | set(written)):
        value = written.get(key, DEFAULT_OPTIONS.get(key, ""))
        origin = "" if key in written else " (LTLMoP's default)"
        out.append(f"  {key}: {value}{origin} -> {_option_meaning(key, value)}")
    if project.region_mapping:
        listed = "; ".join(f"{name} = {', '.join(pieces)}" for name, pieces, _ in project.region_mapping)
        out.append(f"RegionMapping: recomputed by our decomposition (LTLMoP's: {listed})")
    for experiment in project.experiments:
        out.append(f"{experiment.title}:")
        for setting in experiment.settings:
            meaning = {
                "Calibration": "the map's scale (pixels -> metres) unless --scale is given",
                "InitialRegion": "NO COUNTERPART: where the simulated robot starts; "
                "write 'Robot starts in ...' to make it part of the mission",
                "InitialTruths": "NO COUNTERPART: the executor's initial outputs",
            }.get(setting.key, "NO COUNTERPART: execution settings are not imported")
            value = setting.value.replace("\n", ", ")
            out.append(f"  {setting.key}: {value} -> {meaning}")
    for setting in project.unknown:
        if setting.key == "currentExperimentName":
            out.append(
                f"{setting.key}: {setting.value} -> the EXPERIMENT CONFIG whose Calibration sets the scale"
            )
        else:
            out.append(f"{setting.key}: {setting.value} -> NO COUNTERPART: a section Hindsight does not know")
    if renames:
        out.append("Renamed (keywords or names our language refuses):")
        out.extend(f"  {old} -> {new}" for old, new in sorted(renames.items()))
    out += ["", "Map", "---"]
    boundary = any(r.is_boundary for r in regions.regions)
    users = [r for r in regions.regions if not r.is_boundary]
    out.append(
        f"{regions.source.path}: {len(users)} regions{' and a boundary' if boundary else ''}, "
        f"{len(regions.obstacles)} obstacles, {len(regions.transitions)} transitions"
    )
    out.append(f"pixels -> metres: {transform.description}")
    out.append(f"pieces (the regions of our map): {len(decomposition.pieces)}")
    for region, pieces in decomposition.mapping:
        out.append(f"  {region} = {', '.join(pieces) if pieces else '(nothing: written false)'}")
    if decomposition.notes:
        out.append("changes:")
        out.extend(f"  - {note}" for note in decomposition.notes)
    return out


def write_ltl_report(
    project: Project,
    regions: RegionsFile,
    transform: PixelTransform,
    decomposition: Decomposition,
    formulas: Sequence[Formula],
    renames: Mapping[str, str],
) -> str:
    """Return the import report of a raw LTL project: each formula line beside the GR(1) it became."""
    out = _settings_and_map(project, regions, transform, decomposition, renames)
    out += ["", "Formulas", "--------"]
    lines: dict[int, list[Formula]] = {}
    for formula in formulas:
        lines.setdefault(formula.line.start, []).append(formula)
    for found in lines.values():
        line = found[0].line
        out.append(f"{project.source.line_col(line.start)[0]:>4}: {line.text.strip()}")
        out.extend(f"   -> {f.part}: {lowered.show(f.formula)}" for f in found)
    out += ["", "Verdict", "-------"]
    out.append(
        "- robotics initial semantics and LTLMoP's bit encoding (bit0 most significant); each line is "
        "sorted as JTLV sorts an LTLSPEC conjunct ([]<> goal, [] safety, else initial), so the same "
        "verdict as LTLMoP with JTLV or slugs"
    )
    out.extend(f"- {note}" for note in _verdict_notes(project, decomposition, ())[1:])
    out += ["", f"{len(lines)} formula lines, {len(formulas)} GR(1) conjuncts"]
    return "\n".join(out) + "\n"


def _verdict_notes(
    project: Project, decomposition: Decomposition, rewrites: Sequence[tuple[Line, Rewrite]]
) -> list[str]:
    """Say where Hindsight's verdict may differ from LTLMoP's for this project, and why."""
    notes = [
        "robotics initial semantics and LTLMoP's bit encoding (bit0 most significant), so the same verdict "
        "as LTLMoP with JTLV or slugs unless a point below applies"
    ]
    if project.flag("fastslow"):
        notes.append(
            "fastslow is on: Hindsight's verdict is the fast/slow game's; where that game is lost and the "
            "plain one won, JTLV falls back to the plain game and LTLMoP says realizable (not under "
            "fast/slow) where Hindsight says unrealizable and explains; 'fastslow: False' asks for the plain "
            "game"
        )
    periods = [line for line, rewrite in rewrites if rewrite.text.rstrip().endswith(".")]
    if periods:
        number = project.source.line_col(periods[0].start)[0]
        notes.append(
            f"{len(periods)} sentence(s) end with a period (first on line {number}): LTLMoP's parser makes "
            "it part of the last name and rejects the sentence; Hindsight reads it"
        )
    if any("cut at x" in note for note in decomposition.notes):
        notes.append(
            "pieces with holes were cut (map regions have none), so a region may have more pieces than "
            "in LTLMoP: moving through it can take more steps, and 'stay there' keeps the robot in its piece"
        )
    return notes
