"""An LTLMoP project in, our mission + map + an import report out (`hindsight import-ltlmop`).

In: the project's Source, a reader for the files it names (RegionFile, the config), and an optional
scale. Out: an `Imported`: the mission text (`map:` header and the sentences in our grammar), the same
sentences on the project's own line numbers (so `hindsight compile lab.spec` reports errors on the
lines the user wrote), the map YAML text of the decomposed map, and the report: each setting and what
it became (or that it has none), every change made to the map, and each sentence beside the one it
became with the reasons. Returns None after an error, reported with its location.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from hindsight.compiler import gr1, lowered
from hindsight.compiler.diagnostics import Diagnostics
from hindsight.compiler.ltlmop import codes
from hindsight.compiler.ltlmop.decompose import Decomposition, Shape, decompose, to_shapes
from hindsight.compiler.ltlmop.locatives import build_locatives
from hindsight.compiler.ltlmop.ltl_spec import Names, translate_ltl
from hindsight.compiler.ltlmop.mapping import adjacency_notes, map_yaml, topology_only_shapes
from hindsight.compiler.ltlmop.regions_file import RegionsFile, read_regions
from hindsight.compiler.ltlmop.report import write_ltl_report, write_report
from hindsight.compiler.ltlmop.sections import Line
from hindsight.compiler.ltlmop.sentences import Context, Locative, Rewrite, find_locatives, rewrite_line
from hindsight.compiler.ltlmop.spec_file import Project, Proposition, read_project
from hindsight.compiler.ltlmop.units import (
    DEFAULT_SCALE,
    PixelTransform,
    from_lab_to_map,
    from_old_calibration,
    scaled,
)
from hindsight.compiler.names import BIT_PATTERN, NAME_PATTERN, RESERVED, RESYNTHESIZE
from hindsight.compiler.source import Source, Span

ReadFile = Callable[[Path], str]
SUPPORTED_PARSERS = ("structured", "ltl")


@dataclass(frozen=True, slots=True)
class Imported:
    project: Project
    mission: str
    aligned: str
    map_name: str
    map_text: str
    report: str
    decomposition: Decomposition
    regions: RegionsFile
    formulas: lowered.Spec | None = None  # a raw LTL project (parser: ltl): its GR(1), no sentences


def import_project(
    source: Source,
    read: ReadFile,
    diagnostics: Diagnostics,
    *,
    map_name: str,
    scale: float | None = None,
) -> Imported | None:
    """Import an LTLMoP project; `map_name` is the file name the mission's `map:` header gives."""
    project = read_project(source, diagnostics)
    if project is None:
        return None
    parser = project.option("parser").strip()
    if parser not in SUPPORTED_PARSERS:
        span = next((s.span for s in project.options if s.key == "parser"), Span(0, 1))
        diagnostics.error(
            codes.UNSUPPORTED_PARSER,
            f"LTLMoP's '{parser}' parser is not supported: Hindsight reads structured English and raw LTL",
            source,
            span,
            {
                "slurp": "SLURP parsed free English with a statistical parser; "
                "rewrite the spec in structured English",
                "nltk": "the NLTK grammar (a 2013 branch) is close to structured English: "
                "set 'parser: structured' and fix the sentences it reports",
            }.get(parser, "set 'parser: structured' (or 'ltl' for raw LTL formulas)"),
        )
        return None
    regions = _read_regions_file(project, read, diagnostics)
    if regions is None:
        return None
    notes: list[str] = []
    transform = _transform(project, regions, read, scale, notes)
    renames = _renames(project, regions)
    outputs = _output_renames(project, regions, renames)
    locatives = _collect_locatives(project) if parser == "structured" else []
    decomposition = _decompose(project, regions, transform, locatives, renames, diagnostics, notes)
    if decomposition is None:
        return None
    context = _context(project, regions, decomposition, renames, outputs)
    if parser == "ltl":
        return _import_ltl(project, regions, transform, decomposition, context, map_name, diagnostics)
    rewrites = [(line, rewrite_line(line.text, context)) for line in project.spec]
    customs = [outputs.get(c.name, c.name) for c in project.customs] + [
        f"_{verb}_{group}" for group in sorted(context.edited_groups) for verb in ("add_to", "remove_from")
    ]
    customs = [c for c in customs if any(re.search(rf"\b{re.escape(c)}\b", r.text) for _, r in rewrites)] or [
        c.name for c in project.customs
    ]
    header = _header(project, map_name, renames, customs, outputs)
    mission = _mission(project, header, rewrites)
    aligned = _aligned(project, header, rewrites)
    units = "topology only: synthetic geometry in metres" if regions.topology_only else transform.description
    origin = f"{Path(regions.source.path).name} ({regions.layout} layout), {units}"
    map_text = map_yaml(decomposition, origin)
    # an output that shares a sensor's name is listed with the renames
    named = {
        **renames,
        **{f"{old} (the output; the sensor keeps {old})": new for old, new in outputs.items()},
    }
    report = write_report(project, regions, transform, decomposition, rewrites, named)
    return Imported(project, mission, aligned, map_name, map_text, report, decomposition, regions)


def _import_ltl(
    project: Project,
    regions: RegionsFile,
    transform: PixelTransform,
    decomposition: Decomposition,
    context: Context,
    map_name: str,
    diagnostics: Diagnostics,
) -> Imported | None:
    """Import a raw LTL project: its formulas become GR(1) directly (there are no sentences to rewrite)."""
    enabled = {context.renames.get(p.name, p.name) for p in (*project.sensors, *project.actions) if p.enabled}
    enabled |= {context.renames.get(p.name, p.name) for p in project.customs}
    names = Names(context.kinds, frozenset(enabled), context.renames, context.region_pieces)

    def declared(props: Sequence[Proposition], kind: gr1.VariableKind) -> tuple[gr1.Variable, ...]:
        return tuple(gr1.Variable(context.renames.get(p.name, p.name), kind) for p in props if p.enabled)

    variables = (
        declared(project.sensors, "sensor")
        + declared(project.actions, "action")
        + declared(project.customs, "custom")
        + tuple(gr1.Variable(piece.name, "region") for piece in decomposition.pieces)
    )
    translated = translate_ltl(project.source, project.spec, names, variables, diagnostics)
    if translated is None:
        return None
    spec, formulas = translated
    units = "topology only: synthetic geometry in metres" if regions.topology_only else transform.description
    map_text = map_yaml(decomposition, f"{Path(regions.source.path).name} ({regions.layout} layout), {units}")
    report = write_ltl_report(project, regions, transform, decomposition, formulas, context.renames)
    return Imported(project, "", "", map_name, map_text, report, decomposition, regions, spec)


# ---------------------------------------------------------------- files


def _read_regions_file(project: Project, read: ReadFile, diagnostics: Diagnostics) -> RegionsFile | None:
    setting = project.region_file
    if setting is None:
        diagnostics.error(
            codes.REGION_FILE_MISSING,
            "the project names no RegionFile",
            project.source,
            Span(0, min(1, len(project.source.text))),
            "add 'RegionFile:' with the .regions file's path under SETTINGS",
        )
        return None
    path = Path(project.source.path).parent / setting.value
    try:
        text = read(path)
    except (OSError, UnicodeDecodeError) as error:
        reason = error.strerror if isinstance(error, OSError) and error.strerror else str(error)
        diagnostics.error(
            codes.REGION_FILE_MISSING,
            f"cannot read the region file '{setting.value}': {reason}",
            project.source,
            setting.span,
            "the RegionFile path is relative to the .spec file",
        )
        return None
    return read_regions(Source(str(path), text), diagnostics)


def _transform(
    project: Project, regions: RegionsFile, read: ReadFile, scale: float | None, notes: list[str]
) -> PixelTransform:
    points = [p for region in regions.regions for p in region.points]
    if scale is not None:
        return scaled(scale, points)
    for experiment in project.experiments:
        setting = experiment.get("Calibration")
        numbers = _numbers(setting.value) if setting is not None else ()
        if len(numbers) >= 4:
            notes.append(f"pixels -> metres from {experiment.title}'s Calibration {numbers[:4]}")
            return from_old_calibration(numbers)
    if project.config_name is not None:
        path = Path(project.source.path).parent / "configs" / f"{project.config_name.value}.config"
        try:
            text = read(path)
        except (OSError, UnicodeDecodeError):
            text = ""
        found = re.search(r"CalibrationMatrix:[^\n]*\n((?:[ \t]*\S[^\n]*\n?)+)", text)  # to a blank line
        numbers = _numbers(found[1]) if found is not None else ()
        if len(numbers) >= 6:
            transform = from_lab_to_map(numbers)
            if transform is not None:
                notes.append(f"pixels -> metres from the CalibrationMatrix of {path.name}")
                return transform
    return scaled(DEFAULT_SCALE, points)


def _numbers(text: str) -> tuple[float, ...]:
    return tuple(float(n) for n in re.findall(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?", text))


# ---------------------------------------------------------------- names


def _renames(project: Project, regions: RegionsFile) -> dict[str, str]:
    """Give each name our language refuses (a keyword, bitN, not an identifier) a name it takes.

    `resynthesize` is refused too: it is the name of our special action (the one `re-synthesize` makes),
    which the compiler generates; LTLMoP's `resynthesize` is a plain action (its handler decides)."""
    names = [p.name for p in (*project.sensors, *project.actions, *project.customs)] + list(regions.names)
    renames: dict[str, str] = {}
    taken = set(names)
    for name in names:
        fixed = re.sub(r"\W", "_", name)
        if not NAME_PATTERN.match(fixed):
            fixed = f"_{fixed}"
        if fixed.lower() in RESERVED or BIT_PATTERN.match(fixed) or fixed.lower() == RESYNTHESIZE:
            fixed = f"{fixed}_"
        while fixed != name and fixed in taken:
            fixed += "_"
        if fixed != name:
            renames[name] = fixed
            taken.add(fixed)
    return renames


def _output_renames(project: Project, regions: RegionsFile, renames: dict[str, str]) -> dict[str, str]:
    """Name apart an action or custom declared with a sensor's name (CKBot's `None`, both a sensor and an
    action): LTLMoP keeps them apart as `e.None` and `s.None`; the output gets `<name>_action` (or
    `_custom`) and the sensor keeps its name."""
    sensors = {renames.get(p.name, p.name) for p in project.sensors}
    taken = sensors | {renames.get(n, n) for n in (*regions.names, *(p.name for p in project.actions))}
    taken |= {renames.get(p.name, p.name) for p in project.customs}
    outputs: dict[str, str] = {}
    for kind, props in (("action", project.actions), ("custom", project.customs)):
        for prop in props:
            name = renames.get(prop.name, prop.name)
            if name in sensors and prop.name not in outputs:
                fixed = f"{name}_{kind}"
                while fixed in taken:
                    fixed += "_"
                outputs[prop.name] = fixed
                taken.add(fixed)
    return outputs


def _collect_locatives(project: Project) -> list[tuple[Span, Locative]]:
    found: list[tuple[Span, Locative]] = []
    seen: set[str] = set()
    for line in project.spec:
        body = line.text.partition("#")[0]
        for match, locative in find_locatives(body):
            if locative.name not in seen:
                seen.add(locative.name)
                found.append((Span(line.start + match.start(), line.start + match.end()), locative))
    return found


# ---------------------------------------------------------------- the map


def _decompose(
    project: Project,
    regions: RegionsFile,
    transform: PixelTransform,
    locatives: list[tuple[Span, Locative]],
    renames: dict[str, str],
    diagnostics: Diagnostics,
    notes: list[str],
) -> Decomposition | None:
    obstacle_names = {name for name, _ in regions.obstacles}
    if regions.topology_only:
        shapes = topology_only_shapes(regions, diagnostics, notes)
        if shapes is None:
            return None
        boundary = None
    else:
        shapes = to_shapes(regions, transform, diagnostics, notes)
        if shapes is None:  # a region outside the map's range (reported)
            return None
        boundary = next((s for s in shapes if s.name.lower() == "boundary"), None)
        adjacency_notes(regions, shapes, diagnostics, notes)
    users = [s for s in shapes if s.name.lower() != "boundary" and s.name not in obstacle_names]
    obstacles = [s for s in shapes if s.name in obstacle_names]
    extra = build_locatives(
        locatives, users, boundary, transform, project.source, diagnostics, notes, obstacles=obstacles
    )
    if extra is None:
        return None
    wanted = project.flag("decompose") and not regions.topology_only
    if extra and not wanted:
        notes.append("locatives need the decomposition: the map is decomposed although decompose is False")
        wanted = True
    if wanted and boundary is None:
        notes.append("no region 'boundary': there is no free space 'others'")
    renamed = [Shape(renames.get(s.name, s.name), s.geometry, s.span) for s in [*users, *extra]]
    return decompose(
        renamed,
        boundary if wanted else None,
        [Shape(renames.get(o.name, o.name), o.geometry, o.span) for o in obstacles],
        decompose_map=wanted,
        convexify=project.flag("convexify") and not regions.topology_only,
        notes=notes,
    )


def _context(
    project: Project,
    regions: RegionsFile,
    decomposition: Decomposition,
    renames: dict[str, str],
    outputs: dict[str, str],
) -> Context:
    kinds: dict[str, str] = {}
    for kind, props in (
        ("sensor", project.sensors),
        ("action", project.actions),
        ("custom", project.customs),
    ):
        for prop in props:
            if kind == "sensor" or prop.name not in outputs:
                kinds[renames.get(prop.name, prop.name)] = kind
            else:
                kinds[outputs[prop.name]] = kind
    obstacle_names = {renames.get(name, name) for name, _ in regions.obstacles}
    words: dict[str, str] = {}
    pieces_of: dict[str, tuple[str, ...]] = {}
    for region, pieces in decomposition.mapping:
        kinds[region] = "region"
        pieces_of[region] = pieces
        words[region] = (
            "false" if not pieces else pieces[0] if len(pieces) == 1 else "(" + " or ".join(pieces) + ")"
        )
    for name in obstacle_names:
        kinds[name] = "obstacle"
        words[name] = "false"
        pieces_of[name] = ()
    for line in project.spec:
        found = re.match(r"\s*group\s+([A-Za-z_]\w*)\s+(?:is|are)\b", line.text, re.IGNORECASE)
        if found is not None:
            kinds[found[1]] = "group"
    # Our grammar reads LTLMoP's wrong-kind phrases (kinds: lenient, in the header), singular group
    # names, Add to / remove from and 'Always do X and do Y': those sentences pass through as written,
    # so no singular names are needed.
    return Context(
        kinds, renames, words, pieces_of, {}, lenient_kinds=True, native_forms=True, output_renames=outputs
    )


# ---------------------------------------------------------------- texts


def _header(
    project: Project, map_name: str, renames: dict[str, str], customs: list[str], outputs: dict[str, str]
) -> dict[str, str]:
    def names(items: list[str]) -> str:
        return "[" + ", ".join(renames.get(n, n) for n in items) + "]"

    return {
        "map": map_name,
        "sensors": names([p.name for p in project.sensors if p.enabled]),
        "actions": names([outputs.get(p.name, p.name) for p in project.actions if p.enabled]),
        "customs": names(customs),
        "dialect": "classic",
        "initial": "robotics",
        "encoding": "binary" if project.flag("use_region_bit_encoding") else "one-hot",
        "kinds": "lenient",  # LTLMoP never checked a phrase's kind: a mismatch warns, in the phrase's tense
        **({"fastslow": "true"} if project.flag("fastslow") else {}),  # synthesis for immediate actions
    }


def _mission(project: Project, header: dict[str, str], rewrites: Sequence[tuple[Line, Rewrite]]) -> str:
    lines = [
        f"# Imported from the LTLMoP project {Path(project.source.path).name} by hindsight import-ltlmop."
    ]
    lines.append("# Each sentence's origin and every change: the import report beside this file.")
    lines.extend(f"{key}: {value}" for key, value in header.items())
    lines.append("---")
    for _, rewrite in rewrites:
        if rewrite.text and rewrite.comment:
            lines.append(f"{rewrite.text}  # {rewrite.comment}")
        elif rewrite.text:
            lines.append(rewrite.text)
        elif rewrite.comment:
            lines.append(f"# {rewrite.comment}")
    return "\n".join(lines) + "\n"


def _aligned(project: Project, header: dict[str, str], rewrites: Sequence[tuple[Line, Rewrite]]) -> str:
    """Return the mission with each sentence on its line of the project file (header on line 1)."""
    count = project.source.line_count
    lines = [""] * (count + 1)
    lines[0] = "{" + ", ".join(f"{key}: {value}" for key, value in header.items()) + "}"
    lines[1] = "---"
    for line, rewrite in rewrites:
        number = project.source.line_col(line.start)[0]
        if rewrite.text and number >= 3:
            lines[number - 1] = rewrite.text
    return "\n".join(lines).rstrip("\n") + "\n"
