"""The lock file's two small jobs that uv itself does not do: bootstrap uv, and compare a venv with the lock.

`python tools/uvlock.py uv-requirement` prints a pip requirement for the uv that uv.lock pins, with
every hash the lock records for it, so that `make` installs the locking tool itself hash-checked
(pip's `--require-hashes`) before uv installs everything else from the same lock.

`python tools/uvlock.py installed [PYTHON]` compares the distributions installed in PYTHON's
environment (default: this interpreter) with uv.lock: every installed distribution is in the lock at
the locked version, and nothing else is installed. Exit 0 when they agree, 1 with the differences.
Only the standard library is used: this runs before any virtualenv exists.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
import tomllib
from pathlib import Path

LOCK = Path(__file__).resolve().parent.parent / "uv.lock"
PROJECT = "hindsight"


def _normal(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def locked_versions(lock: Path = LOCK) -> dict[str, set[str]]:
    """Each locked package's normalized name and the versions the lock holds for it (one per fork)."""
    data = tomllib.loads(lock.read_text(encoding="utf-8"))
    found: dict[str, set[str]] = {}
    for package in data["package"]:
        found.setdefault(_normal(package["name"]), set()).add(str(package.get("version", "")))
    return found


def uv_requirement(lock: Path = LOCK) -> str:
    data = tomllib.loads(lock.read_text(encoding="utf-8"))
    (uv,) = [p for p in data["package"] if p["name"] == "uv"]
    files = [*uv.get("wheels", []), *([uv["sdist"]] if "sdist" in uv else [])]
    hashes = sorted({f["hash"] for f in files})
    return f"uv=={uv['version']} " + " ".join(f"--hash={h}" for h in hashes)


_LIST = (
    "import importlib.metadata as m, json\n"
    "print(json.dumps(sorted({(d.metadata['Name'], d.version) for d in m.distributions()})))"
)


def installed(python: str) -> list[tuple[str, str]]:
    done = subprocess.run([python, "-c", _LIST], capture_output=True, text=True, check=True)
    return [(name, version) for name, version in json.loads(done.stdout)]


def compare(python: str, lock: Path = LOCK) -> list[str]:
    """The differences between PYTHON's environment and the lock, one line each (none: they agree)."""
    locked = locked_versions(lock)
    problems = []
    for name, version in installed(python):
        key = _normal(name)
        if key not in locked:
            problems.append(f"{name} {version} is installed but not in uv.lock")
        elif key != PROJECT and version not in locked[key]:
            problems.append(f"{name} {version} is installed; uv.lock has {', '.join(sorted(locked[key]))}")
    return problems


def main(argv: list[str]) -> int:
    if argv[:1] == ["uv-requirement"]:
        print(uv_requirement())
        return 0
    if argv[:1] == ["installed"]:
        problems = compare(argv[1] if len(argv) > 1 else sys.executable)
        for line in problems:
            print(f"uvlock: {line}", file=sys.stderr)
        return 1 if problems else 0
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
