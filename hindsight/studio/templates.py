"""What a new file of the Studio starts from: a mission, a map or a scenario that already reads clean.

In: the folder, the new file's path and (for a scenario) the mission it runs. Out: the text to write.
A new mission uses a map of the folder (the nearest one) and two of its regions, and is compiled
before it is offered; when no map of the folder compiles with it, the mission has no map. A new
scenario runs the mission given (or the folder's first) from that mission's first region.
"""

from __future__ import annotations

import os
from pathlib import PurePosixPath

from hindsight.studio.analysis import compile_text
from hindsight.studio.files import FileRefused, Folder, kind_of

MAP = """\
# A new map: each region a polygon of [x, y] corners in metres; regions that share an edge are joined.
regions:
  - name: room1
    points: [[0, 0], [3, 0], [3, 3], [0, 3]]
  - name: room2
    points: [[3, 0], [6, 0], [6, 3], [3, 3]]
"""

_WITHOUT_MAP = """\
# A new mission: the header (sensors, actions, and `map:` for a map file) above ---, sentences below.
sensors: [person]
actions: [camera]
---
Do camera if and only if you are sensing person
"""


def template(folder: Folder, path: str, mission: str | None = None) -> str:
    """Return the text a new file at `path` starts with (by its kind)."""
    kind = kind_of(path)
    if kind == "map":
        return MAP
    if kind == "spec":
        return _mission(folder, path)
    return _scenario(folder, path, mission)


def _mission(folder: Folder, path: str) -> str:
    here = PurePosixPath(path).parent
    maps = sorted(folder.listing()["map"], key=lambda m: (PurePosixPath(m).parent != here, m))
    for candidate in maps[:5]:
        name = os.path.relpath(candidate, here.as_posix() or ".").replace(os.sep, "/")
        for regions in _two_regions(folder, path, name):
            text = (
                "# A new mission: the header (map, sensors, actions) above ---, the sentences below.\n"
                f"map: {name}\nsensors: [person]\nactions: [camera]\n---\n"
                f"Robot starts in {regions[0]}\n"
                "Do camera if and only if you are sensing person\n"
                f"Visit {regions[-1]}\n"
            )
            if compile_text(folder, path, text)[0] is not None:
                return text
    return _WITHOUT_MAP


def _two_regions(folder: Folder, path: str, map_name: str) -> list[list[str]]:
    probe = f"map: {map_name}\n---\n"
    compilation, _ = compile_text(folder, path, probe)
    world = compilation.unit.world if compilation is not None else None
    if world is None or not world.names:
        return []
    return [list(world.names)[:2]]


def _scenario(folder: Folder, path: str, mission: str | None) -> str:
    missions = folder.listing()["spec"]
    chosen = mission if mission in missions else (missions[0] if missions else None)
    if chosen is None:
        raise FileRefused("a scenario runs a mission: make a mission first")
    compilation, _ = compile_text(folder, chosen, folder.read(chosen, kind="spec"))
    world = compilation.unit.world if compilation is not None else None
    if world is None or not world.names:
        raise FileRefused(f"a scenario runs a mission with a map, and '{chosen}' has none that compiles")
    spec = os.path.relpath(chosen, PurePosixPath(path).parent.as_posix() or ".").replace(os.sep, "/")
    return (
        "# A new scenario: the mission it runs, where the robot starts, and for how long (seconds).\n"
        f"spec: {spec}\nstart: {world.names[0]}\nduration: 30\n"
        "# events:\n#   - {sensor: person, value: true, at: 10, for: 5}\n"
    )
