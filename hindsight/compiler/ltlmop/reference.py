"""LTLMoP's own verdict on an LTLMoP project, for the tests and the round-trip benchmark.

In: a project's .spec path. Out: `realizable`, `unrealizable`, `compile-failed`, `exception`,
`timeout` or `no-verdict`, from `ltlmop-verdict` (LTLMoP's compiler and its JTLV synthesizer, run by
Python 2.7 and Java; a reference to test against, never imported). The script is
$HINDSIGHT_LTLMOP_VERDICT, else ../shared/tools/ltlmop-reference/ltlmop-verdict beside the checkout.
`why_not_runnable` says what is missing where it cannot run. Its first run installs numpy and Polygon2
for Python 2.7 and compiles JTLV's classes into a cache; `verdict` holds a file lock around a run until
that cache exists, so parallel test workers do not install it twice at once.

The tool runs on a copy of the project's folder, so a region file outside it (LTLMoP's examples share
`../firefighting/floorplan.regions`) would be missing there: `staged` copies such a project's folder
with the region file beside the spec, and the RegionFile setting names it there; nothing else changes.
"""

from __future__ import annotations

import fcntl
import os
import re
import shutil
import subprocess
import tempfile
from pathlib import Path

REPOSITORY = Path(__file__).resolve().parents[3]
DEFAULT_TOOL = REPOSITORY.parent / "shared" / "tools" / "ltlmop-reference" / "ltlmop-verdict"
VERDICTS = ("realizable", "unrealizable", "compile-failed", "exception")


def tool() -> Path:
    """Return the ltlmop-verdict script: the environment's override, else the one beside the checkout."""
    override = os.environ.get("HINDSIGHT_LTLMOP_VERDICT")
    return Path(override) if override else DEFAULT_TOOL


def _python2() -> Path:
    default = Path.home() / ".pyenv" / "versions" / "2.7.18" / "bin" / "python"
    return Path(os.environ.get("LTLMOP_PY2", str(default)))


def _cache() -> Path:
    return Path(os.environ.get("LTLMOP_PY2_SITE", str(Path.home() / ".cache" / "ltlmop-py2")))


def why_not_runnable() -> str | None:
    """Return why ltlmop-verdict cannot run here, or None when it can."""
    if not tool().is_file():
        return f"no ltlmop-verdict at {tool()} (set HINDSIGHT_LTLMOP_VERDICT)"
    if not os.access(_python2(), os.X_OK):
        return f"ltlmop-verdict needs Python 2.7 at {_python2()} (set LTLMOP_PY2)"
    if shutil.which("java") is None or shutil.which("javac") is None:
        return "ltlmop-verdict needs Java for JTLV (java and javac on PATH)"
    return None


def prepared() -> bool:
    """Whether the first run's cache is there: numpy and Polygon2 for Python 2.7, JTLV compiled."""
    cache = _cache()
    compiled = cache / "ltlmop" / "src" / "etc" / "jtlv" / "GROne" / "GROneMain.class"
    return (cache / "numpy").is_dir() and (cache / "Polygon").is_dir() and compiled.is_file()


def verdict(spec: Path, timeout: float = 300.0) -> str:
    """Return LTLMoP's verdict on a project (its .regions beside it)."""
    if prepared():
        return _run(spec, timeout)
    lock = Path(tempfile.gettempdir()) / "hindsight-ltlmop-verdict.lock"
    with lock.open("w") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)  # the first run installs the cache: one at a time
        return _run(spec, timeout)


REGION_FILE = re.compile(r"^(RegionFile:[^\r\n]*\r?\n)([^\r\n]*)", re.MULTILINE)


def staged(spec: Path, into: Path) -> Path | None:
    """Copy a project whose region file lies outside its folder into `into`, the region file beside the
    spec and the setting naming it there; return the copied spec, or None when nothing needs staging."""
    text = spec.read_bytes().decode("utf-8", errors="surrogateescape")
    found = REGION_FILE.search(text)
    if found is None:
        return None
    named = found[2].strip().replace("\\", "/")
    source = (spec.parent / named).resolve()
    if not named or source.parent == spec.parent.resolve() or not source.is_file():
        return None
    folder = into / spec.parent.name
    shutil.copytree(spec.parent, folder)
    shutil.copyfile(source, folder / source.name)
    text = text[: found.start(2)] + source.name + text[found.end(2) :]
    copied = folder / spec.name
    copied.write_bytes(text.encode("utf-8", errors="surrogateescape"))
    return copied


def _run(spec: Path, timeout: float) -> str:
    with tempfile.TemporaryDirectory() as scratch:
        run = staged(spec, Path(scratch)) or spec
        try:
            done = subprocess.run(
                [str(tool()), str(run)], capture_output=True, text=True, timeout=timeout, check=False
            )
        except subprocess.TimeoutExpired:
            return "timeout"
    found = re.findall(r"^VERDICT (\S+)", done.stdout, re.MULTILINE)
    return str(found[-1]) if found else "no-verdict"
