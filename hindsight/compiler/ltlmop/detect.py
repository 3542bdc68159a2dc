"""Which kind of `.spec` a text is: an LTLMoP project or a Hindsight mission.

Both are `.spec` files; an LTLMoP project has a title line `======== SETTINGS ========`. Kept apart
from the project reader (`spec_file.py`) so that compiling or running a mission asks this without
loading LTLMoP's readers.
"""

from __future__ import annotations

import re

_SETTINGS_LINE = re.compile(r"^=+[ \t]*SETTINGS[ \t]*=+[ \t]*$", re.MULTILINE)


def is_ltlmop_spec(text: str) -> bool:
    """Tell whether a .spec file is an LTLMoP project (it has a SETTINGS title line)."""
    return _SETTINGS_LINE.search(text) is not None
