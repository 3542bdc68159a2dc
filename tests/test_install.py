"""The install is what the lock says, and the version has one source (hindsight/__init__.py)."""

from __future__ import annotations

import importlib.metadata
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

import hindsight

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
import uvlock  # noqa: E402


def test_version_is_stated_once_and_printed() -> None:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    assert "version" not in project["project"]
    assert project["project"]["dynamic"] == ["version"]
    assert project["tool"]["setuptools"]["dynamic"]["version"] == {"attr": "hindsight.__version__"}
    printed = subprocess.run(
        [sys.executable, "-m", "hindsight", "--version"], capture_output=True, text=True, check=True
    ).stdout
    assert printed == f"hindsight {hindsight.__version__}\n"
    assert importlib.metadata.version("hindsight") == hindsight.__version__


@pytest.mark.skipif(
    Path(sys.prefix).resolve() != (ROOT / ".venv").resolve(),
    reason="checks the project's own .venv, the one `make` builds from uv.lock",
)
def test_the_virtualenv_holds_exactly_the_locked_versions() -> None:
    assert uvlock.compare(sys.executable) == []


def test_a_version_the_lock_does_not_hold_is_reported(tmp_path: Path) -> None:
    lock = (ROOT / "uv.lock").read_text(encoding="utf-8")
    pinned = importlib.metadata.version("lark")
    assert f'name = "lark"\nversion = "{pinned}"' in lock
    moved = tmp_path / "uv.lock"
    moved.write_text(lock.replace(f'name = "lark"\nversion = "{pinned}"', 'name = "lark"\nversion = "0.0.1"'))
    assert uvlock.compare(sys.executable, moved) == [f"lark {pinned} is installed; uv.lock has 0.0.1"]


def test_the_bootstrap_requirement_pins_uv_with_hashes() -> None:
    requirement = uvlock.uv_requirement()
    assert requirement.startswith("uv==0.13.15 --hash=sha256:")
    assert requirement.count("--hash=") >= 10


def test_every_runtime_dependency_has_its_licence_in_the_docs() -> None:
    import re

    table = (ROOT / "docs" / "dependencies.md").read_text(encoding="utf-8")
    rows = {
        name.strip(): set(re.findall(r"[0-9][0-9.]*[0-9]", versions))
        for names, versions in re.findall(r"^\| ([a-z][^|]*?) \| ([0-9][^|]*?) \|", table, re.MULTILINE)
        for name in names.split(",")
    }
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    locked = uvlock.locked_versions()
    for requirement in project["project"]["dependencies"]:
        name = re.split(r"[<>=!~ ]", requirement, maxsplit=1)[0]
        assert name in rows, f"docs/dependencies.md does not list {name}"
        listed, pinned = rows[name], locked[name]
        assert listed == pinned, f"docs/dependencies.md: {name} {listed}, uv.lock {pinned}"
        assert importlib.metadata.version(name) in rows[name]


def test_the_files_hindsight_writes_name_its_version() -> None:
    from hindsight.backends.explain import GENERATOR

    assert f"hindsight {hindsight.__version__}" == GENERATOR
