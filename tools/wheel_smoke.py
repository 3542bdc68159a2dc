"""Build Hindsight's wheel and try it as a user would, in a fresh virtualenv away from the checkout.

`python tools/wheel_smoke.py [--uv UV] [--keep]` (`make wheel-smoke`, and a step of .ci/run):

1. `uv build --wheel` makes the wheel in a temporary folder.
2. A fresh virtualenv gets the runtime dependencies at exactly their locked versions (`uv export
   --locked --no-dev`, installed hash-checked), then the wheel with `--no-deps`.
3. The wheel and the virtualenv's site-packages hold nothing of ours but `hindsight` and its
   dist-info.
4. From a folder outside the checkout: `hindsight --version` prints the project's version;
   `hindsight compile` synthesizes a bundled spec copied out of the tree; `hindsight studio
   --no-browser` serves the page and app.js.

Prints each step and the wheel's size; exit 0 when every check holds, 1 with the failed check.
Only the standard library is used.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import tomllib
import urllib.error
import urllib.request
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SPEC = ROOT / "specs" / "firefighting.spec"
MAP = "firefighting.map.yaml"
NEEDED = (
    "hindsight/compiler/grammar.lark",
    "hindsight/studio/static/index.html",
    "hindsight/studio/static/app.js",
    "hindsight/studio/static/studio.css",
)
OURS = re.compile(r"^hindsight(-[^/]+\.dist-info)?$")


class SmokeFailed(Exception):
    """A check of the installed wheel that did not hold."""


def _run(argv: list[str | Path], cwd: Path, env: dict[str, str] | None = None) -> str:
    done = subprocess.run(
        [str(a) for a in argv], cwd=cwd, env=env, capture_output=True, text=True, timeout=600
    )
    if done.returncode != 0:
        raise SmokeFailed(f"{' '.join(map(str, argv))} exited {done.returncode}:\n{done.stderr[-2000:]}")
    return done.stdout


def _version() -> str:
    text = (ROOT / "hindsight" / "__init__.py").read_text(encoding="utf-8")
    found = re.search(r'^__version__ = "([^"]+)"$', text, re.MULTILINE)
    if found is None:
        raise SmokeFailed("hindsight/__init__.py has no __version__ line")
    return found.group(1)


def build(uv: str, out: Path) -> Path:
    _run([uv, "build", "--wheel", "--quiet", "--out-dir", out, ROOT], cwd=ROOT)
    (wheel,) = out.glob("hindsight-*.whl")
    tops = {name.split("/", 1)[0] for name in zipfile.ZipFile(wheel).namelist()}
    strangers = sorted(t for t in tops if not OURS.match(t))
    if strangers:
        raise SmokeFailed(f"the wheel holds more than hindsight: {', '.join(strangers)}")
    names = set(zipfile.ZipFile(wheel).namelist())
    for needed in NEEDED:
        if needed not in names:
            raise SmokeFailed(f"the wheel lacks {needed}")
    return wheel


def install(uv: str, wheel: Path, venv: Path, scratch: Path) -> Path:
    python = sys.executable
    _run([uv, "venv", "--quiet", "--python", python, venv], cwd=scratch)
    target = venv / "bin" / "python"
    requirements = scratch / "requirements.txt"
    exported = _run(
        [uv, "export", "--locked", "--no-dev", "--no-emit-project", "--format", "requirements-txt"], cwd=ROOT
    )
    requirements.write_text(exported, encoding="utf-8")
    _run(
        [uv, "pip", "install", "--quiet", "--python", target, "--require-hashes", "-r", requirements], scratch
    )
    _run([uv, "pip", "install", "--quiet", "--python", target, "--no-deps", wheel], cwd=scratch)
    return target


def check_site_packages(python: Path, wheel: Path, scratch: Path) -> None:
    """Everything the wheel installed sits under hindsight/ or its dist-info, and both are there."""
    site = Path(
        _run([python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"], scratch).strip()
    )
    tops = {name.split("/", 1)[0] for name in zipfile.ZipFile(wheel).namelist()}
    present = {entry.name for entry in site.iterdir()}
    if not tops <= present:
        raise SmokeFailed(f"site-packages lacks {', '.join(sorted(tops - present))}")
    record = next(site.glob("hindsight-*.dist-info")) / "RECORD"
    paths = [line.rsplit(",", 2)[0] for line in record.read_text().splitlines() if line]
    outside = sorted(p for p in paths if p.startswith("../") and Path(p).parts[-2:] != ("bin", "hindsight"))
    if outside:
        raise SmokeFailed(f"the install wrote outside site-packages: {', '.join(outside)}")
    strangers = sorted(
        {p.split("/", 1)[0] for p in paths if not p.startswith("../")} - {*filter(OURS.match, tops)}
    )
    if strangers:
        raise SmokeFailed(f"the install put more than hindsight into site-packages: {', '.join(strangers)}")


def check_commands(venv: Path, work: Path, version: str) -> None:
    hindsight = venv / "bin" / "hindsight"
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    printed = _run([hindsight, "--version"], cwd=work, env=env).strip()
    if printed != f"hindsight {version}":
        raise SmokeFailed(f"hindsight --version printed {printed!r}, not 'hindsight {version}'")
    shutil.copy(SPEC, work / SPEC.name)
    (work / "maps").mkdir()
    shutil.copy(SPEC.parent / "maps" / MAP, work / "maps" / MAP)
    _run([hindsight, "compile", SPEC.name, "-o", "out", "--synth"], cwd=work, env=env)
    made = sorted(p.name for p in (work / "out").iterdir())
    if not any(name.endswith(".slugsin") for name in made) or not any(
        name.endswith(".json") for name in made
    ):
        raise SmokeFailed(f"hindsight compile wrote only {made}")
    studio = subprocess.Popen(
        [str(hindsight), "studio", "--no-browser", "--port", "0", str(work)],
        cwd=work,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    try:
        url = _studio_url(studio)
        base, token = url.split("/?token=", 1)
        page = _fetch(f"{base}/", token).decode("utf-8")
        if "app.js" not in page:
            raise SmokeFailed("Studio's page does not load app.js")
        base = url.split("/?", 1)[0]
        request = urllib.request.Request(
            f"{base}/static/app.js", headers={"x-studio-token": url.split("=", 1)[1]}
        )
        script = urllib.request.urlopen(request, timeout=20).read()
        if len(script) < 1000:
            raise SmokeFailed(f"Studio served an app.js of {len(script)} bytes")
    finally:
        os.killpg(studio.pid, signal.SIGTERM)
        studio.wait(timeout=20)


def _fetch(url: str, token: str) -> bytes:
    """GET url with the session token, waiting up to a minute for the server to listen."""
    headers = {"x-studio-token": token}
    deadline = time.monotonic() + 60
    while True:
        try:
            with urllib.request.urlopen(urllib.request.Request(url, headers=headers), timeout=20) as answer:
                body: bytes = answer.read()
                return body
        except urllib.error.HTTPError as refused:
            raise SmokeFailed(f"Studio answered {url.split('?', 1)[0]} with {refused}") from None
        except urllib.error.URLError as refused:
            if time.monotonic() > deadline:
                raise SmokeFailed(f"Studio did not answer {url.split('?', 1)[0]}: {refused}") from None
            time.sleep(0.2)


def _studio_url(studio: subprocess.Popen[str]) -> str:
    assert studio.stdout is not None
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        line = studio.stdout.readline()
        if not line:
            break
        found = re.search(r"(http://127\.0\.0\.1:\d+/\?token=\S+)", line)
        if found:
            return found.group(1)
    raise SmokeFailed(f"hindsight studio printed no URL: {studio.stderr.read() if studio.stderr else ''}")


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="wheel_smoke", description=__doc__.split("\n\n", 1)[0])
    parser.add_argument("--uv", default=str(ROOT / ".venv-uv" / "bin" / "uv"), help="the uv to build with")
    parser.add_argument("--keep", action="store_true", help="keep the temporary folder and print it")
    args = parser.parse_args(argv)
    if "/" in args.uv:  # a path, relative to where we were started: the steps run elsewhere
        args.uv = str(Path(args.uv).resolve())
    scratch = Path(tempfile.mkdtemp(prefix="hindsight-wheel-"))
    try:
        started = time.monotonic()
        wheel = build(args.uv, scratch / "dist")
        print(f"wheel-smoke: built {wheel.name}, {wheel.stat().st_size / 1024:.0f} KiB", flush=True)
        venv = scratch / "venv"
        python = install(args.uv, wheel, venv, scratch)
        check_site_packages(python, wheel, scratch)
        print("wheel-smoke: installed at the locked versions; site-packages holds only hindsight of ours")
        work = scratch / "elsewhere"
        work.mkdir()
        version = _version()
        if tomllib.loads((ROOT / "pyproject.toml").read_text())["project"].get("version") not in (
            None,
            version,
        ):
            raise SmokeFailed("pyproject.toml states a version of its own")
        check_commands(venv, work, version)
        print(f"wheel-smoke: hindsight {version} --version, compile and studio work outside the checkout")
        print(f"wheel-smoke: passed in {time.monotonic() - started:.1f} s")
        return 0
    except SmokeFailed as failed:
        print(f"wheel-smoke: FAILED: {failed}", file=sys.stderr)
        return 1
    finally:
        if args.keep:
            print(f"wheel-smoke: kept {scratch}")
        else:
            shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
