"""Every diagnostic code Hindsight reports, in one registry: the code, what it means, its category.

In: nothing (a data module). Out: one `ErrorCode` constant per code, `REGISTRY` (code -> ErrorCode),
`register` (for the LTLMoP importer's family, which registers itself from compiler/ltlmop/codes.py;
compiler/all_codes.py loads every family) and `lookup`. `compiler.diagnostics` accepts only codes found
here; docs/cli.md's table of codes and the test that demonstrates each code (tests/test_golden.py,
tests/test_errorcodes.py) iterate over `REGISTRY`. A new code is one constant here, a row in docs/cli.md,
and a file that shows it: a `specs/errors/<code>.spec` for the mission's categories, an example scenario
in tests/test_errorcodes.py for `scenario`, and a fixture of the LTLMoP importer for `ltlmop`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Final, Literal

Category = Literal[
    "spec",  # the spec file's layout and sentences (parse)
    "header",  # the YAML header
    "names",  # names and kinds (check_names, expand_groups)
    "memory",  # memory sentences (desugar_memory)
    "gr1",  # the GR(1) fragment (lower_to_gr1, validate_gr1)
    "map",  # the map file and its regions
    "file",  # a file that cannot be read as text (any reader)
    "limit",  # input beyond what Hindsight reads (nesting depth)
    "slugsin",  # a .slugsin file given to synth or verify (backends/slugsin.py)
    "scenario",  # a scenario of `hindsight run` (runtime/scenario.py)
    "campaign",  # a campaign of `hindsight campaign` (campaign/campaign_file.py)
    "ltlmop",  # the LTLMoP importer (compiler/ltlmop/codes.py registers them)
    "internal",  # a bug in Hindsight, never the user's input
]

# The categories whose every code has a broken mission `specs/errors/<code>.spec` (a golden each).
MISSION_CATEGORIES: Final = ("spec", "header", "names", "memory", "gr1", "map")


@dataclass(frozen=True, slots=True)
class ErrorCode:
    """A diagnostic code: the kebab-case name users see in brackets, what it means, and its category."""

    code: str
    description: str
    category: Category

    def __str__(self) -> str:
        return self.code


_CODES: list[ErrorCode] = []


def _code(code: str, description: str, category: Category) -> ErrorCode:
    entry = ErrorCode(code, description, category)
    _CODES.append(entry)
    return entry


# ---------------------------------------------------------------- the spec file

MISSING_SEPARATOR = _code("missing-separator", "no YAML header and '---' before the sentences", "spec")
SYNTAX_ERROR = _code("syntax-error", "a sentence the grammar does not accept (expected words listed)", "spec")
BAD_NAME = _code("bad-name", "a declared name that is not a word of letters, digits and '_'", "spec")
RESERVED_NAME = _code("reserved-name", "a declared name that is a word of the language", "spec")
EMPTY_MISSION = _code("empty-mission", "(warning) a mission with a header but no sentences", "spec")
TOO_DEEP = _code("too-deep", "a sentence or file nested (or chained) deeper than Hindsight reads", "limit")

# ---------------------------------------------------------------- the header

HEADER_SYNTAX = _code("header-syntax", "the header is not valid YAML", "header")
HEADER_SCHEMA = _code("header-schema", "a header setting with a value of the wrong shape", "header")
UNKNOWN_SETTING = _code("unknown-setting", "a header setting Hindsight does not know", "header")
BAD_SETTING = _code("bad-setting", "a header setting with a value outside its choices", "header")
DUPLICATE_SETTING = _code("duplicate-setting", "a header setting given twice", "header")
MAP_NOT_FOUND = _code("map-not-found", "the map the header names cannot be read", "header")

# ---------------------------------------------------------------- names

UNKNOWN_NAME = _code("unknown-name", "a name no declaration, map or group defines", "names")
DUPLICATE_NAME = _code(
    "duplicate-name", "a name declared twice (sensor, action, region, group, memory)", "names"
)
WRONG_KIND = _code("wrong-kind", "a name used where another kind is needed (an action as a sensor)", "names")
UNUSED_NAME = _code("unused-name", "(warning) a declared name no sentence uses", "names")
EMPTY_GROUP = _code("empty-group", "a quantifier over a group with no members", "names")
ADD_TO_NEEDS_SENSOR = _code("add-to-needs-sensor", "'add to' without a condition on its sensor", "names")
EMPTY_LOCATIVE = _code(
    "empty-locative", "'near A', 'within D of A' or 'between A and B' reaches no region", "names"
)

# ---------------------------------------------------------------- memory

MEMORY_NEEDS_SAFETY = _code("memory-needs-safety", "a memory sentence without a safety requirement", "memory")
MEMORY_NEEDS_LIVENESS = _code(
    "memory-needs-liveness", "a memory sentence without a liveness requirement", "memory"
)
MEMORY_NEEDS_PROPOSITION = _code(
    "memory-needs-proposition", "a memory sentence remembering what is not a proposition", "memory"
)
PERFECT_TENSE_MISPLACED = _code(
    "perfect-tense-misplaced",
    "perfect tense where it has no meaning (an initial condition, a memory sentence's requirement, 'while')",
    "memory",
)

# ---------------------------------------------------------------- the GR(1) fragment

EDGE_IN_ENV = _code("edge-in-env", "an assumption that reads a robot proposition's next value", "gr1")
EDGE_OUTSIDE_SAFETY = _code("edge-outside-safety", "'start of' / 'end of' outside a safety", "gr1")
ENV_READS_ROBOT_NOW = _code(
    "env-reads-robot-now", "(warning) an assumption reads a robot proposition at the current step", "gr1"
)
MIXED_SAFETY = _code("mixed-safety", "a robot proposition in a requirement about sensors", "gr1")
REGIONS_AT_ONCE = _code(
    "regions-at-once", "(warning) a sentence that needs the robot in two regions at one step", "gr1"
)
IFF_STAY = _code("iff-stay", "'stay there' as the requirement of 'if and only if'", "gr1")
VACUOUS_GOAL = _code("vacuous-goal", "(warning) a goal 'If C then R' met for ever by keeping C false", "gr1")
ASKS_NOTHING = _code("asks-nothing", "(warning) a sentence that is always true", "gr1")

# ---------------------------------------------------------------- maps

MAP_SYNTAX = _code("map-syntax", "the map file is not valid YAML", "map")
MAP_SCHEMA = _code("map-schema", "a map entry with an unknown key or a value of the wrong shape", "map")
EMPTY_MAP = _code("empty-map", "a map without regions", "map")
BAD_REGION_NAME = _code("bad-region-name", "a region name that is not a single word", "map")
DUPLICATE_REGION = _code("duplicate-region", "a region defined twice", "map")
TOO_FEW_POINTS = _code("too-few-points", "a region polygon with fewer than 3 distinct points", "map")
SELF_INTERSECTING_REGION = _code(
    "self-intersecting-region", "a region boundary that crosses or touches itself", "map"
)
OVERLAPPING_REGIONS = _code("overlapping-regions", "two regions that overlap", "map")
ISOLATED_REGION = _code("isolated-region", "(warning) a region that shares no edge with another", "map")

# ---------------------------------------------------------------- files (any reader)

FILE_NOT_REGULAR = _code("file-not-regular", "a named file that is a device, a FIFO or a directory", "file")
FILE_TOO_LARGE = _code("file-too-large", "a file above the size cap (HINDSIGHT_MAX_FILE_MB)", "file")
FILE_NOT_TEXT = _code("file-not-text", "a file that is not UTF-8 text", "file")
PATH_OUTSIDE_ROOT = _code("path-outside-root", "a referred file outside --root / HINDSIGHT_ROOT", "file")

# ---------------------------------------------------------------- slugsin files (synth, verify)

SLUGSIN_SYNTAX = _code(
    "slugsin-syntax", "a .slugsin line slugs does not read (a section, a declaration, a formula)", "slugsin"
)
SLUGSIN_NAME = _code(
    "slugsin-name", "a .slugsin variable name that slugs or Hindsight's writers cannot take", "slugsin"
)
SLUGSIN_VARIABLE = _code(
    "slugsin-variable",
    "a .slugsin formula with an undeclared variable, or one its section may not read",
    "slugsin",
)

# ---------------------------------------------------------------- scenarios (hindsight run)

SCENARIO_NOT_FOUND = _code("scenario-not-found", "the scenario file cannot be read", "scenario")
SPEC_NOT_FOUND = _code("spec-not-found", "the spec a scenario names cannot be read", "scenario")
SCENARIO_SYNTAX = _code("scenario-syntax", "the scenario file is not valid YAML", "scenario")
SCENARIO_SCHEMA = _code(
    "scenario-schema", "a scenario key unknown, repeated, missing, of the wrong type or range", "scenario"
)
HIDDEN_UNREACHABLE = _code(
    "hidden-unreachable", "a hidden region sharing no edge with the map, or seen from nowhere", "scenario"
)
NO_RESYNTHESIS = _code(
    "no-resynthesis", "(warning) no sentence re-synthesizes on a hidden region's sensor", "scenario"
)
COARSE_STEP = _code("coarse-step", "(warning) speed x dt above 0.25 m", "scenario")
IMMEDIATE_ACTIONS = _code(
    "immediate-actions", "(warning) 'actions: immediate' for a spec synthesized without fastslow", "scenario"
)

# ---------------------------------------------------------------- campaigns (hindsight campaign)

CAMPAIGN_NOT_FOUND = _code("campaign-not-found", "the campaign file cannot be read", "campaign")
CAMPAIGN_SYNTAX = _code("campaign-syntax", "the campaign file is not valid YAML", "campaign")
CAMPAIGN_SCHEMA = _code(
    "campaign-schema", "a campaign key unknown, repeated, missing, of the wrong type or range", "campaign"
)

# ---------------------------------------------------------------- bugs of Hindsight

INTERNAL_ERROR = _code("internal-error", "a pass met what an earlier pass should have ruled out", "internal")
INVALID_GR1 = _code("invalid-gr1", "a lowered formula outside the GR(1) fragment", "internal")

REGISTRY: Final[dict[str, ErrorCode]] = {entry.code: entry for entry in _CODES}
assert len(REGISTRY) == len(_CODES), "a code is registered twice"


def register(family: Sequence[ErrorCode]) -> tuple[ErrorCode, ...]:
    """Add a family of codes kept beside the readers that report them (compiler/ltlmop/codes.py)."""
    for entry in family:
        if REGISTRY.setdefault(entry.code, entry) != entry:
            raise ValueError(f"diagnostic code '{entry.code}' is registered twice")
    return tuple(family)


def lookup(code: str | ErrorCode) -> ErrorCode:
    """Return the registered code; a code missing from the registry is a bug in Hindsight."""
    name = code.code if isinstance(code, ErrorCode) else code
    entry = REGISTRY.get(name)
    if entry is None:
        raise ValueError(f"diagnostic code '{name}' is not in compiler/errorcodes.py's registry")
    return entry


def markdown_table() -> str:
    """Return the registry as docs/cli.md's table of codes (`python -m hindsight.compiler.all_codes`)."""
    rows = ["| code | category | meaning |", "|---|---|---|"]
    rows += [f"| `{entry.code}` | {entry.category} | {entry.description} |" for entry in REGISTRY.values()]
    return "\n".join(rows) + "\n"
