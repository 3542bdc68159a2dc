"""LTLMoP project files (`.spec`): the SETTINGS and SPECIFICATION parts, and pre-2012 EXPERIMENT CONFIGs.

In: a Source. Out: a `Project` with every setting and its span (Sensors/Actions with their enabled
flags, Customs, RegionFile, CurrentConfigName, CompileOptions, RegionMapping, the Spec lines), or None
after located diagnostics. `detect.is_ltlmop_spec` tells an LTLMoP project from a Hindsight
mission (both are `.spec` files) by its content: a line `======== SETTINGS ========`.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from hindsight.compiler.diagnostics import Diagnostics, did_you_mean
from hindsight.compiler.ltlmop import codes
from hindsight.compiler.ltlmop.sections import Line, Section, read_sections
from hindsight.compiler.source import Source, Span

SETTING_HEADERS = ("Actions", "Sensors", "Customs", "RegionFile", "CurrentConfigName", "CompileOptions")
SPEC_HEADERS = ("RegionMapping", "Spec")
OLD_HEADERS = ("currentExperimentName",)  # before 2012: which EXPERIMENT CONFIG is in use
EXPERIMENT_HEADERS = ("Calibration", "InitialRegion", "InitialTruths", "Lab", "RobotFile", "Name")
COMPILE_OPTIONS = (
    "convexify",
    "decompose",
    "fastslow",
    "parser",
    "symbolic",
    "synthesizer",
    "use_region_bit_encoding",
)
DEFAULT_OPTIONS = {
    "convexify": "True",
    "decompose": "True",
    "fastslow": "False",
    "parser": "structured",
    "symbolic": "False",
    "synthesizer": "jtlv",
    "use_region_bit_encoding": "True",
}


@dataclass(frozen=True, slots=True)
class Proposition:
    name: str
    enabled: bool
    span: Span


@dataclass(frozen=True, slots=True)
class Setting:
    key: str
    value: str
    span: Span


@dataclass(frozen=True, slots=True)
class Experiment:
    """A pre-2012 `EXPERIMENT CONFIG n` part: its settings by header."""

    title: str
    settings: tuple[Setting, ...]

    def get(self, key: str) -> Setting | None:
        return next((s for s in self.settings if s.key == key), None)


@dataclass(frozen=True, slots=True)
class Project:
    source: Source
    sensors: tuple[Proposition, ...]
    actions: tuple[Proposition, ...]
    customs: tuple[Proposition, ...]
    region_file: Setting | None
    config_name: Setting | None
    options: tuple[Setting, ...]  # as written, in file order
    region_mapping: tuple[tuple[str, tuple[str, ...], Span], ...]
    spec: tuple[Line, ...]  # the Spec lines, comments included
    experiments: tuple[Experiment, ...]
    unknown: tuple[Setting, ...]  # sections Hindsight does not know (kept for the report)

    def option(self, key: str) -> str:
        """Return a compile option as written, or LTLMoP's default."""
        written = next((s.value for s in self.options if s.key == key), None)
        return written if written is not None else DEFAULT_OPTIONS[key]

    def flag(self, key: str) -> bool:
        return self.option(key).strip().lower() in ("true", "1", "yes")


def read_project(source: Source, diagnostics: Diagnostics) -> Project | None:
    """Read an LTLMoP .spec; report what cannot be read; return None after an error."""
    errors_before = sum(d.severity == "error" for d in diagnostics.items)
    sections = read_sections(source, keep_comments=frozenset({"Spec"}))
    by_name: dict[str, Section] = {}
    experiments: list[Experiment] = []
    unknown: list[Setting] = []
    for section in sections:
        if not section.name:
            continue
        if section.title.upper().startswith("EXPERIMENT CONFIG"):
            continue
        if section.name in SETTING_HEADERS or section.name in SPEC_HEADERS:
            by_name.setdefault(section.name, section)
        elif section.name in OLD_HEADERS:
            value = " ".join(line.text.strip() for line in section.lines)
            unknown.append(Setting(section.name, value, section.span))
        else:
            value = " ".join(line.text.strip() for line in section.lines)
            unknown.append(Setting(section.name, value, section.span))
            diagnostics.warning(
                codes.UNKNOWN_SETTING,
                f"unknown LTLMoP section '{section.name}:' (listed in the import report, otherwise ignored)",
                source,
                section.span,
                did_you_mean(section.name, (*SETTING_HEADERS, *SPEC_HEADERS))
                or "LTLMoP's sections are " + ", ".join(h + ":" for h in (*SETTING_HEADERS, *SPEC_HEADERS)),
            )
    experiments = _experiments(sections)
    sensors = _propositions(by_name.get("Sensors"), source, diagnostics)
    actions = _propositions(by_name.get("Actions"), source, diagnostics)
    customs = tuple(
        Proposition(value, True, span)
        for line in (by_name["Customs"].lines if "Customs" in by_name else ())
        for value, span in _comma_fields(line)
    )
    options = _options(by_name.get("CompileOptions"), source, diagnostics)
    mapping = _mapping(by_name.get("RegionMapping"), source, diagnostics)
    spec = by_name["Spec"].lines if "Spec" in by_name else ()
    if "Spec" not in by_name:
        diagnostics.error(
            codes.SPEC_SYNTAX,
            "the project has no 'Spec:' section",
            source,
            Span(0, min(1, len(source.text))),
            "an LTLMoP project lists its sentences under a line 'Spec:' in the SPECIFICATION part",
        )
    if sum(d.severity == "error" for d in diagnostics.items) > errors_before:
        return None
    return Project(
        source,
        sensors,
        actions,
        customs,
        _single(by_name.get("RegionFile")),
        _single(by_name.get("CurrentConfigName")),
        options,
        mapping,
        tuple(spec),
        tuple(experiments),
        tuple(unknown),
    )


def _single(section: Section | None) -> Setting | None:
    if section is None or not section.lines:
        return None
    line = section.lines[0]
    stripped = line.text.strip()
    start = line.start + line.text.index(stripped)
    return Setting(section.name, stripped, Span(start, start + len(stripped)))


def _comma_fields(line: Line) -> list[tuple[str, Span]]:
    fields = []
    for found in re.finditer(r"[^,]+", line.text):
        value = found[0].strip()
        if value:
            start = line.start + found.start() + found[0].index(value)
            fields.append((value, Span(start, start + len(value))))
    return fields


def _propositions(
    section: Section | None, source: Source, diagnostics: Diagnostics
) -> tuple[Proposition, ...]:
    """Read `name, 0|1` lines (a bare name, as in old files, is enabled)."""
    if section is None:
        return ()
    found: list[Proposition] = []
    for line in section.lines:
        fields = _comma_fields(line)
        if not fields:
            continue
        name, span = fields[0]
        enabled = True
        if len(fields) >= 2:
            flag = fields[1][0]
            if flag not in ("0", "1"):
                diagnostics.error(
                    codes.SPEC_SYNTAX,
                    f"the enabled flag of '{name}' is '{flag}', not 0 or 1",
                    source,
                    fields[1][1],
                    f"write '{name}, 1' (enabled) or '{name}, 0' (disabled)",
                )
                continue
            enabled = flag == "1"
        if len(fields) > 2 or not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", name):
            diagnostics.error(
                codes.SPEC_SYNTAX,
                f"'{line.text.strip()}' is not 'name, 0|1'",
                source,
                line.span,
                f"each line of {section.name}: is a name, a comma, and 1 (enabled) or 0 (disabled)",
            )
            continue
        found.append(Proposition(name, enabled, span))
    return tuple(found)


def _options(section: Section | None, source: Source, diagnostics: Diagnostics) -> tuple[Setting, ...]:
    if section is None:
        return ()
    options: list[Setting] = []
    for line in section.lines:
        key, colon, value = line.text.partition(":")
        key = key.strip()
        if not colon or not key:
            diagnostics.error(
                codes.SPEC_SYNTAX,
                f"compile option '{line.text.strip()}' is not 'key: value'",
                source,
                line.span,
                "for example 'decompose: True'",
            )
            continue
        start = line.start + line.text.index(key)
        span = Span(start, start + len(key))
        if key not in COMPILE_OPTIONS:
            diagnostics.warning(
                codes.UNKNOWN_SETTING,
                f"unknown compile option '{key}' (listed in the import report, otherwise ignored)",
                source,
                span,
                did_you_mean(key, COMPILE_OPTIONS) or "the options are " + ", ".join(COMPILE_OPTIONS),
            )
        options.append(Setting(key, value.strip(), span))
    return tuple(options)


def _mapping(
    section: Section | None, source: Source, diagnostics: Diagnostics
) -> tuple[tuple[str, tuple[str, ...], Span], ...]:
    if section is None:
        return ()
    found: list[tuple[str, tuple[str, ...], Span]] = []
    for line in section.lines:
        name, equals, pieces = line.text.partition("=")
        if not equals or not name.strip():
            diagnostics.error(
                codes.SPEC_SYNTAX,
                f"region mapping '{line.text.strip()}' is not 'region = p1, p2'",
                source,
                line.span,
                "RegionMapping lines are 'name = piece, piece, ...' (LTLMoP writes them when it decomposes)",
            )
            continue
        start = line.start + line.text.index(name.strip())
        parts = tuple(p.strip() for p in pieces.split(",") if p.strip())
        found.append((name.strip(), parts, Span(start, start + len(name.strip()))))
    return tuple(found)


def _experiments(sections: tuple[Section, ...]) -> list[Experiment]:
    parts: dict[str, list[Setting]] = {}
    for section in sections:
        if not section.title.upper().startswith("EXPERIMENT CONFIG") or not section.name:
            continue
        value = "\n".join(line.text.strip() for line in section.lines)
        parts.setdefault(section.title, []).append(Setting(section.name, value, section.span))
    return [Experiment(title, tuple(settings)) for title, settings in parts.items()]
