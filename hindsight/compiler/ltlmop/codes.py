"""The diagnostic codes of the LTLMoP readers and importer, registered here beside the readers.

Kept apart from the mission compiler's codes (compiler/errorcodes.py holds the registry and the
`ErrorCode` type, and imports nothing of compiler/ltlmop): this module adds its family to the
registry when it is loaded, which every LTLMoP reader does before it reports. Each code is shown by a
fixture under `specs/ltlmop/errors/` named after it (an LTLMoP project, not a mission; the two
warnings of the decomposition by `specs/ltlmop/walls` and `specs/ltlmop/gaps`), whose output
`tests/test_ltlmop_golden.py` checks.
"""

from __future__ import annotations

from typing import Final

from hindsight.compiler.errorcodes import ErrorCode, register


def _code(code: str, description: str) -> ErrorCode:
    return ErrorCode(code, description, "ltlmop")


REGIONS_SYNTAX = _code(
    "ltlmop-regions-syntax",
    "a .regions file that is not in either layout (bad JSON, a bad number, a short line)",
)
REGIONS_SCHEMA = _code(
    "ltlmop-regions-schema",
    "a region entry without its fields, or fields of the wrong shape",
)
UNKNOWN_REGION = _code(
    "ltlmop-unknown-region",
    "Obstacles, Transitions or RegionMapping name a region the file does not have",
)
TRANSITION_MISMATCH = _code(
    "ltlmop-transition-mismatch",
    "(warning) Transitions disagrees with the adjacency computed from the polygons",
)
REPAIRED_POLYGON = _code(
    "ltlmop-repaired-polygon",
    "(warning) a polygon that touches or crosses itself, repaired with make_valid",
)
EMPTY_REGION = _code(
    "ltlmop-empty-region",
    "(warning) a region with no area left (empty polygon, or covered by obstacles)",
)
NOT_PLANAR = _code(
    "ltlmop-topology-not-planar",
    "a topology-only map whose Transitions cannot be drawn as a floor plan",
)
SPEC_SYNTAX = _code(
    "ltlmop-spec-syntax",
    "an LTLMoP .spec whose sections or settings cannot be read",
)
UNSUPPORTED_PARSER = _code(
    "ltlmop-unsupported-parser",
    "a project written for LTLMoP's slurp (free English) or nltk parser",
)
UNKNOWN_SETTING = _code(
    "ltlmop-unknown-setting",
    "(warning) a setting or compile option Hindsight does not know",
)
REGION_FILE_MISSING = _code(
    "ltlmop-region-file-missing",
    "the RegionFile of a project cannot be read",
)
LTL_SYNTAX = _code(
    "ltlmop-ltl-syntax",
    "a raw LTL spec (parser: ltl) with a formula that cannot be read, or no line of dashes",
)
LTL_NOT_GR1 = _code(
    "ltlmop-ltl-not-gr1",
    "a raw LTL formula not in GR(1) (<> alone, U, W, nested temporal operators, misplaced next)",
)

CODES: Final = register(
    (
        REGIONS_SYNTAX,
        REGIONS_SCHEMA,
        UNKNOWN_REGION,
        TRANSITION_MISMATCH,
        REPAIRED_POLYGON,
        EMPTY_REGION,
        NOT_PLANAR,
        SPEC_SYNTAX,
        UNSUPPORTED_PARSER,
        UNKNOWN_SETTING,
        REGION_FILE_MISSING,
        LTL_SYNTAX,
        LTL_NOT_GR1,
    )
)
