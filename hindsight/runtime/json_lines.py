"""The runtime's JSON files (trace, picture data) as people read them: one item per line, 3 decimals.

`json_items` indents a list's items (already JSON) and puts the commas; `round3` rounds a metre or a second
to 3 places, without a "-0.0". Pure.
"""

from __future__ import annotations

from collections.abc import Sequence


def json_items(lines: Sequence[str]) -> list[str]:
    """Return the JSON items of a list, one per line, indented under their key, comma-separated."""
    return [f"    {line}{',' if i < len(lines) - 1 else ''}" for i, line in enumerate(lines)]


def round3(value: float) -> float:
    """Return value rounded to 3 places; a rounded zero is 0.0, never -0.0."""
    rounded = round(value, 3)
    return 0.0 if rounded == 0 else rounded
