"""compiler/parse.py keeps lark's tables in the user's cache directory, and parses without one."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from hindsight.compiler.parse import grammar_cache

ROOT = Path(__file__).resolve().parent.parent
SPEC = ROOT / "specs" / "cafe.spec"  # compiles without warnings


def _compile(cache_home: str, tmp_path: Path) -> subprocess.CompletedProcess[str]:
    environment = {**os.environ, "XDG_CACHE_HOME": cache_home}
    out = tmp_path / f"out{len(list(tmp_path.iterdir()))}"
    return subprocess.run(
        [sys.executable, "-m", "hindsight", "compile", str(SPEC), "-o", str(out)],
        capture_output=True,
        text=True,
        env=environment,
        cwd=ROOT,
    )


def test_the_cache_is_written_once_and_reused(tmp_path: Path) -> None:
    home = tmp_path / "cache"
    first = _compile(str(home), tmp_path)
    assert (first.returncode, first.stderr) == (0, "")
    (written,) = (home / "hindsight").iterdir()
    stamp = written.stat().st_mtime_ns
    second = _compile(str(home), tmp_path)
    assert (second.returncode, second.stderr) == (0, "")
    assert written.stat().st_mtime_ns == stamp
    assert (home / "hindsight").stat().st_mode & 0o077 == 0


def test_an_unusable_cache_directory_means_no_cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    blocked = tmp_path / "file"
    blocked.write_text("not a directory\n")
    shared = tmp_path / "shared"
    (shared / "hindsight").mkdir(parents=True)
    (shared / "hindsight").chmod(0o777)  # lark unpickles the file: another user could plant one
    for home in (str(blocked), "relative/cache", str(shared)):
        monkeypatch.setenv("XDG_CACHE_HOME", home)
        assert grammar_cache() is False, home
    done = _compile(str(blocked), tmp_path)
    assert (done.returncode, done.stderr) == (0, "")
    assert list((shared / "hindsight").iterdir()) == []
