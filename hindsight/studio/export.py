"""The static replay: one self-contained HTML file of a run, for a bug report or a paper's supplement.

In: a checked `Scenario`, the `Trace` of its run and its re-synthesis steps (`hindsight run --html`).
Out: HTML with the Studio's own stylesheet and replay scripts (`studio/static/`) and the replay data
(`studio.replay.replay_data`) inlined: the map, the path coloured by time, the events and the
timeline, with a time slider and play/pause. No network, no server; deterministic bytes. The data is
JSON inside a `<script type="application/json">` block with every `<` escaped, so no text from the
spec or scenario can close it or become markup.
"""

from __future__ import annotations

import html
import json
from collections.abc import Sequence
from importlib import resources
from typing import Any

from hindsight.studio.replay import replay_data

_SCRIPTS = ("map.js", "replay.js")
_BOOT = """
(function () {
  var data = JSON.parse(document.getElementById("replay-data").textContent);
  new HS.Replay(document.getElementById("replay"), data);
})();
"""


def _asset(name: str) -> str:
    return resources.files("hindsight.studio").joinpath("static", name).read_text(encoding="utf-8")


def _inline_script(text: str) -> str:
    """Return script text that cannot end its <script> element early."""
    return text.replace("</", "<\\/")


def replay_page(data: dict[str, Any]) -> str:
    """Return the self-contained HTML page of a replay's data."""
    payload = json.dumps(data, sort_keys=True, separators=(",", ":"))
    payload = payload.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")
    title = html.escape(f"Hindsight replay: {data.get('name', 'run')}")
    scripts = "\n".join(f"<script>\n{_inline_script(_asset(name))}\n</script>" for name in _SCRIPTS)
    summary = html.escape(
        f"{data.get('name', 'run')}: {data.get('duration', 0):g} simulated s, ended by {data.get('end', '?')}"
    )
    return (
        "<!doctype html>\n"
        '<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        f"<title>{title}</title>\n"
        f"<style>\n{_asset('studio.css')}\nbody {{ padding: 12px; }}\n</style>\n"
        "</head>\n<body>\n"
        f'<h3 class="export-title">{summary}</h3>\n'
        '<p class="muted">Written by <code>hindsight run --html</code>: drag the slider or press Play; '
        "click an event to jump to it.</p>\n"
        '<div id="replay"></div>\n'
        f'<script type="application/json" id="replay-data">{payload}</script>\n'
        f"{scripts}\n<script>{_BOOT}</script>\n"
        "</body>\n</html>\n"
    )


def replay_html(scenario: Any, trace: Any, steps: Sequence[Any], name: str, automaton: Any = None) -> str:
    """Return the static replay page of one run (what `hindsight run --html` writes as NAME.html).

    `automaton`, the one the run started with, lets the goals summary tell vacuous visits apart."""
    data = replay_data(scenario, trace, steps, name=name, automaton=automaton)
    data["groups"] = [[group, list(members)] for group, members in scenario.compilation.spec.groups]
    return replay_page(data)
