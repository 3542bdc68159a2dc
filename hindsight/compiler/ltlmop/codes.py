"""The diagnostic codes of the LTLMoP readers and importer, one table (code -> when it is reported).

Kept apart from the mission compiler's codes: each is shown by a fixture under `specs/ltlmop/errors/`
named after it (an LTLMoP project, not a mission; the two warnings of the decomposition by
`specs/ltlmop/walls` and `specs/ltlmop/gaps`), whose output `tests/test_ltlmop_golden.py` checks.
"""

from __future__ import annotations

REGIONS_SYNTAX = "ltlmop-regions-syntax"
REGIONS_SCHEMA = "ltlmop-regions-schema"
UNKNOWN_REGION = "ltlmop-unknown-region"
TRANSITION_MISMATCH = "ltlmop-transition-mismatch"
REPAIRED_POLYGON = "ltlmop-repaired-polygon"
EMPTY_REGION = "ltlmop-empty-region"
NOT_PLANAR = "ltlmop-topology-not-planar"
SPEC_SYNTAX = "ltlmop-spec-syntax"
UNSUPPORTED_PARSER = "ltlmop-unsupported-parser"
UNKNOWN_SETTING = "ltlmop-unknown-setting"
REGION_FILE_MISSING = "ltlmop-region-file-missing"
LTL_SYNTAX = "ltlmop-ltl-syntax"
LTL_NOT_GR1 = "ltlmop-ltl-not-gr1"

CODES: dict[str, str] = {
    REGIONS_SYNTAX: "a .regions file that is not in either layout (bad JSON, a bad number, a short line)",
    REGIONS_SCHEMA: "a region entry without its fields, or fields of the wrong shape",
    UNKNOWN_REGION: "Obstacles, Transitions or RegionMapping name a region the file does not have",
    TRANSITION_MISMATCH: "(warning) Transitions disagrees with the adjacency computed from the polygons",
    REPAIRED_POLYGON: "(warning) a polygon that touches or crosses itself, repaired with make_valid",
    EMPTY_REGION: "(warning) a region with no area left (empty polygon, or covered by obstacles)",
    NOT_PLANAR: "a topology-only map whose Transitions cannot be drawn as a floor plan",
    SPEC_SYNTAX: "an LTLMoP .spec whose sections or settings cannot be read",
    UNSUPPORTED_PARSER: "a project written for LTLMoP's slurp (free English) or nltk parser",
    UNKNOWN_SETTING: "(warning) a setting or compile option Hindsight does not know",
    REGION_FILE_MISSING: "the RegionFile of a project cannot be read",
    LTL_SYNTAX: "a raw LTL spec (parser: ltl) with a formula that cannot be read, or no line of dashes",
    LTL_NOT_GR1: "a raw LTL formula not in GR(1) (<> alone, U, W, nested temporal operators, misplaced next)",
}
