"""Rank strategies on the shared bench files: `synth --ranks` (solve, export, check, write) and `verify`.

In: file names of `../shared/bench/slugs/` (default: every file whose recorded verdict is not
unrealizable). Each runs as two whole processes, `hindsight synth FILE -o DIR --ranks --timeout LIMIT`
and, when a file was written, `hindsight verify DIR/NAME.ranks.json FILE` (the check alone, in a
process of its own). Out: a Markdown table on stdout: CPU seconds (user + sys of the child) of each,
the verdict, the ranks per goal and the file's size.

    .venv/bin/python bench/rank_strategies.py [--limit 600] [FILE ...]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from bench.against_slugs import CHILD_ENVIRONMENT, ROOT, SHARED, _children_cpu_since_last, recorded_times

COMMAND = [sys.executable, "-m", "hindsight"]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("files", nargs="*", help="file names in the shared bench directory")
    parser.add_argument("--limit", type=float, default=600, help="--timeout of each synth (s)")
    args = parser.parse_args(argv)
    names = args.files or [
        row.name for row in recorded_times(SHARED / "README.md") if row.verdict != "unrealizable"
    ]
    print("| file | verdict | synth --ranks CPU s | verify CPU s | ranks per goal | file bytes |")
    print("|---|---|---|---|---|---|")
    for name in names:
        path = SHARED / name
        with tempfile.TemporaryDirectory() as scratch:
            out = Path(scratch) / "out"
            synth = [*COMMAND, "synth", str(path), "-o", str(out), "--ranks", "--timeout", str(args.limit)]
            code, said, synth_cpu = _run(synth, args.limit)
            written = sorted(out.glob("*.ranks.json")) if out.is_dir() else []
            verdict = said.splitlines()[0] if code in (0, 1) and said else f"exit {code}: {said[-80:]}"
            if not written:
                print(f"| {path.stem} | {verdict} | {synth_cpu:.2f} | - | - | - |", flush=True)
                continue
            text = written[0].read_text(encoding="utf-8")
            code, said, verify_cpu = _run([*COMMAND, "verify", str(written[0]), str(path)], args.limit)
            checked = "checked" if code == 0 and said.startswith("ok:") else f"NOT CHECKED: {said[:80]}"
            print(
                f"| {path.stem} | {verdict}, {checked} | {synth_cpu:.2f} | {verify_cpu:.2f} |"
                f" {_ranks(text)} | {len(text.encode()):,} |",
                flush=True,
            )
    return 0


def _run(command: list[str], limit: float) -> tuple[int, str, float]:
    """Run a command; return its exit code, stdout then stderr, and its CPU seconds."""
    _children_cpu_since_last()
    environment = {**CHILD_ENVIRONMENT, "HINDSIGHT_MAX_FILE_MB": "2000"}  # verify reads large files
    try:
        done = subprocess.run(
            command, capture_output=True, text=True, cwd=ROOT, env=environment, timeout=limit + 60
        )
    except subprocess.TimeoutExpired:
        return -9, "killed past the limit", _children_cpu_since_last()
    return done.returncode, (done.stdout + done.stderr).strip(), _children_cpu_since_last()


def _ranks(text: str) -> str:
    roots = json.loads(text)["roots"]
    counts: dict[int, int] = {}
    for name in roots:
        if name.startswith("x."):
            j, r = (int(part) for part in name.split(".")[1:3])
            counts[j] = max(counts.get(j, 0), r + 1)
    return ", ".join(str(counts[j]) for j in sorted(counts))


if __name__ == "__main__":
    raise SystemExit(main())
