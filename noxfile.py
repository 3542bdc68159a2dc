"""The suite on each supported Python, each in its own virtualenv built from uv.lock (`make nox`).

`nox` lists the sessions; `nox -s tests-3.12` runs one. Each session makes `.nox/tests-3-12` hold
exactly the locked versions (`uv sync --locked`, the same command `make` runs), then runs the suite
there. The interpreters come from the machine (pyenv's, or python3.X on PATH): uv downloads none.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import nox

ROOT = Path(__file__).resolve().parent
PYTHONS = ["3.11", "3.12", "3.13"]

nox.options.sessions = [f"tests-{version}" for version in PYTHONS]


def _interpreter(session: nox.Session, version: str) -> str:
    """pyenv's Python of this version if there is one (its shims run the active one only), else PATH's."""
    pyenv = Path(os.environ.get("PYENV_ROOT", Path.home() / ".pyenv")) / "versions"
    for found in sorted(pyenv.glob(f"{version}.*/bin/python{version}"), reverse=True):
        return str(found)
    on_path = shutil.which(f"python{version}")
    if on_path is None:
        session.skip(f"no Python {version} on this machine")
    return str(on_path)


def _tests(session: nox.Session, version: str) -> None:
    environment = ROOT / ".nox" / f"tests-{version.replace('.', '-')}"
    env = {"UV_PROJECT_ENVIRONMENT": str(environment), "UV_PYTHON_DOWNLOADS": "never"}
    uv = str(ROOT / ".venv-uv" / "bin" / "uv")
    session.run(
        uv,
        "sync",
        "--locked",
        "--compile-bytecode",
        "--quiet",
        "--python",
        _interpreter(session, version),
        env=env,
        external=True,
    )
    python = str(environment / "bin" / "python")
    workers = os.environ.get("NOX_WORKERS", "auto")
    path = f"{environment / 'bin'}:{os.environ['PATH']}"
    session.run(
        python,
        "-m",
        "pytest",
        "-n",
        workers,
        "--dist",
        "worksteal",
        *session.posargs,
        external=True,
        env={"PATH": path},
    )


for _version in PYTHONS:

    def _session(session: nox.Session, version: str = _version) -> None:
        """uv sync --locked for this Python, then the suite (pytest -n auto, as make test runs it)."""
        _tests(session, version)

    nox.session(name=f"tests-{_version}", venv_backend="none")(_session)
