"""Sentence templates of the language, for completion at the start of a sentence.

A template is a sentence with placeholders `${N:kind}` (LSP snippet syntax), where kind is region,
sensor, action, custom or group: the names an editor offers there. `classic` templates are LTLMoP's
forms (both dialects read them); `memory` templates are the thesis's Table 5.1 forms, which only the
memory dialect reads (docs/language.md, docs/memory.md). Each template compiles once its placeholders
are names of their kind (tests/test_analysis.py).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Literal

Dialect = Literal["classic", "memory"]
PLACEHOLDER = re.compile(r"\$\{(\d+):(\w+)\}")


@dataclass(frozen=True, slots=True)
class Template:
    label: str  # what the completion list shows
    snippet: str
    dialects: tuple[Dialect, ...]

    def plain(self, fill: dict[str, str]) -> str:
        """Return the sentence with each placeholder replaced by the name `fill` gives its kind."""
        return PLACEHOLDER.sub(lambda found: fill[found.group(2)], self.snippet)


_BOTH: tuple[Dialect, ...] = ("classic", "memory")
_MEMORY: tuple[Dialect, ...] = ("memory",)

TEMPLATES: tuple[Template, ...] = (
    Template("Environment starts with false", "Environment starts with ${1:false}", _BOTH),
    Template("Robot starts in REGION", "Robot starts in ${1:region}", _BOTH),
    Template("Robot starts in REGION with false", "Robot starts in ${1:region} with false", _BOTH),
    Template("Visit REGION", "Visit ${1:region}", _BOTH),
    Template("Go to REGION and stay there", "Go to ${1:region} and stay there", _BOTH),
    Template("Always not REGION", "Always not ${1:region}", _BOTH),
    Template("Always do ACTION", "Always do ${1:action}", _BOTH),
    Template("Always sense not SENSOR", "Always sense not ${1:sensor}", _BOTH),
    Template("Infinitely often sense not SENSOR", "Infinitely often sense not ${1:sensor}", _BOTH),
    Template("Infinitely often do ACTION", "Infinitely often do ${1:action}", _BOTH),
    Template(
        "If you are sensing SENSOR then do ACTION",
        "If you are sensing ${1:sensor} then do ${2:action}",
        _BOTH,
    ),
    Template(
        "If you are sensing SENSOR then visit REGION",
        "If you are sensing ${1:sensor} then visit ${2:region}",
        _BOTH,
    ),
    Template("If you sensed SENSOR then do ACTION", "If you sensed ${1:sensor} then do ${2:action}", _BOTH),
    Template(
        "If you are sensing SENSOR then stay there", "If you are sensing ${1:sensor} then stay there", _BOTH
    ),
    Template(
        "Do ACTION if and only if you are sensing SENSOR",
        "Do ${1:action} if and only if you are sensing ${2:sensor}",
        _BOTH,
    ),
    Template(
        "Do not ACTION unless you are sensing SENSOR",
        "Do not ${1:action} unless you are sensing ${2:sensor}",
        _BOTH,
    ),
    Template("If start of SENSOR then do ACTION", "If start of ${1:sensor} then do ${2:action}", _BOTH),
    Template(
        "CUSTOM is set on ACTION and reset on ACTION",
        "${1:custom} is set on ${2:action} and reset on ${3:action}",
        _BOTH,
    ),
    Template("CUSTOM is toggled on start of SENSOR", "${1:custom} is toggled on start of ${2:sensor}", _BOTH),
    Template("Group NAME is REGION, REGION", "Group ${1:Name} is ${2:region}, ${3:region}", _BOTH),
    Template("Visit all GROUP", "Visit all ${1:group}", _BOTH),
    Template(
        "Once you are sensing SENSOR then do ACTION from now on",
        "Once you are sensing ${1:sensor} then do ${2:action} from now on",
        _MEMORY,
    ),
    Template(
        "After you sensed SENSOR then visit REGION repeatedly",
        "After you sensed ${1:sensor} then visit ${2:region} repeatedly",
        _MEMORY,
    ),
    Template(
        "While you are sensing SENSOR then visit REGION",
        "While you are sensing ${1:sensor} then visit ${2:region}",
        _MEMORY,
    ),
    Template(
        "After you sensed SENSOR then visit REGION until you are sensing SENSOR",
        "After you sensed ${1:sensor} then visit ${2:region} until you are sensing ${3:sensor}",
        _MEMORY,
    ),
    Template(
        "After each time you sensed SENSOR, visit REGION",
        "After each time you sensed ${1:sensor}, visit ${2:region}",
        _MEMORY,
    ),
)


def templates_for(dialect: str) -> tuple[Template, ...]:
    """Return the templates a dialect reads."""
    return tuple(t for t in TEMPLATES if dialect in t.dialects)
