"""Scaling curves: each family of the shared bench files at growing sizes until a time limit, and a plot.

In: the shared bench directory (`../shared/bench/slugs/`: the files and the README's table of slugs'
verdicts and times). The files of a family (moving_obstacle, cinderella_stepmother, factory_assembly)
are run smallest first, by their number of variables (inputs + outputs), as whole processes
`hindsight synth FILE --only-realizability --timeout LIMIT` (median CPU seconds of `--runs` runs; a
file above `--single` seconds runs once). The first file of a family that is not decided within the
limit ends that family: larger ones are not run. When `slugs` is on PATH it runs on the same files,
alternating with ours; otherwise its times are the README's (files slugs did not decide are drawn
as lower bounds).

Out: a Markdown table on stdout and a PNG (`--png`): per family, CPU seconds (log scale) against
variables, ours and slugs'; a file not decided within the limit is drawn at the limit, open.

    .venv/bin/python bench/scaling.py [--limit 300] [--runs 3] [--single 10] [--png FILE] [FAMILY ...]
    .venv/bin/python bench/scaling.py --replot TABLE --png FILE   # redraw from a printed table
"""

from __future__ import annotations

import argparse
import re
import shutil
import statistics
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from bench.against_slugs import HINDSIGHT, SHARED, Recorded, Run, recorded_times, run_once

FAMILIES = ("moving_obstacle", "cinderella_stepmother", "factory_assembly")
DECIDED = ("realizable", "unrealizable")


@dataclass(frozen=True, slots=True)
class Point:
    """One file's outcome: CPU seconds when decided, else the limit it was stopped at."""

    row: Recorded
    seconds: float
    verdict: str  # realizable, unrealizable, stopped, error, or "not run"
    slugs_seconds: float
    slugs_decided: bool

    @property
    def size(self) -> int:
        return size(self.row)


def size(row: Recorded) -> int:
    """Return a file's size: the grid's side for moving_obstacle (NxN), else its inputs + outputs."""
    grid = re.match(r"moving_obstacle_(\d+)x\d+_", row.name)
    return int(grid.group(1)) if grid else row.inputs + row.outputs


def size_label(family: str) -> str:
    return "grid side N (N x N)" if family == "moving_obstacle" else "variables (inputs + outputs)"


def family_rows(rows: list[Recorded], family: str) -> list[Recorded]:
    """Return a family's files, smallest first (by `size`, then by the numbers in the name)."""

    def key(row: Recorded) -> tuple[int, list[int]]:
        return size(row), [int(n) for n in re.findall(r"\d+", row.name)]

    return sorted((r for r in rows if r.name.startswith(family)), key=key)


def measure(
    path: Path, limit: float, runs: int, single: float, slugs: str | None
) -> tuple[list[Run], list[Run]]:
    """Run ours (and slugs, when installed) on one file, alternating; stop early for slow files."""
    ours: list[Run] = []
    theirs: list[Run] = []
    for _ in range(runs):
        if slugs is not None:
            theirs.append(run_once([slugs, str(path)], limit))
        ours.append(run_once([*HINDSIGHT, str(path), "--only-realizability", "--timeout", str(limit)], limit))
        if ours[-1].verdict not in DECIDED or ours[-1].cpu > single:
            break
    return ours, theirs


def run_family(
    rows: list[Recorded], directory: Path, limit: float, runs: int, single: float, slugs: str | None
) -> list[Point]:
    points: list[Point] = []
    stopped = False
    for row in rows:
        if stopped:
            points.append(Point(row, limit, "not run", row.seconds, row.verdict in DECIDED))
            continue
        ours, theirs = measure(directory / row.name, limit, runs, single, slugs)
        verdicts = {r.verdict for r in ours}
        verdict = verdicts.pop() if len(verdicts) == 1 else "/".join(sorted(verdicts))
        if verdict in DECIDED and row.verdict in DECIDED and verdict != row.verdict:
            verdict += " (DISAGREES with slugs)"
        seconds = statistics.median(r.cpu for r in ours) if verdict in DECIDED else limit
        if theirs:
            decided = [r for r in theirs if r.verdict in DECIDED]
            slugs_seconds = statistics.median(r.cpu for r in decided) if decided else limit
            slugs_decided = bool(decided)
        else:
            slugs_seconds, slugs_decided = row.seconds, row.verdict in DECIDED
        points.append(Point(row, seconds, verdict, slugs_seconds, slugs_decided))
        print(
            f"| {row.name.removesuffix('.slugsin')} | {point_size(points[-1])} | {verdict} "
            f"| {seconds_text(points[-1])} | {'' if slugs_decided else '> '}{slugs_seconds:g} |",
            flush=True,
        )
        stopped = verdict not in DECIDED
    return points


def point_size(point: Point) -> str:
    return f"{point.row.inputs + point.row.outputs} ({point.row.inputs} + {point.row.outputs})"


def seconds_text(point: Point) -> str:
    return f"{point.seconds:.2f}" if point.verdict in DECIDED else f"> {point.seconds:g} ({point.verdict})"


def plot(curves: dict[str, list[Point]], png: Path, limit: float, slugs_measured: bool) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(1, len(curves), figsize=(5 * len(curves), 4.2), squeeze=False)
    for axis, (family, points) in zip(axes[0], curves.items(), strict=True):
        ran = [p for p in points if p.verdict != "not run"]
        for label, chosen, marker, colour in (
            ("ours", [(p.size, p.seconds, p.verdict in DECIDED) for p in ran], "o", "tab:blue"),
            (
                "slugs" + ("" if slugs_measured else " (recorded)"),
                [(p.size, p.slugs_seconds, p.slugs_decided) for p in points],
                "s",
                "tab:orange",
            ),
        ):
            decided = [(x, y) for x, y, ok in chosen if ok]  # already by size
            if decided:
                axis.plot(*zip(*decided, strict=True), marker=marker, color=colour, label=label)
            bounds = [(x, y) for x, y, ok in chosen if not ok]
            if bounds:  # ours drawn larger, so that both show where they fall on one spot
                axis.scatter(
                    *zip(*bounds, strict=True),
                    marker="^",
                    facecolors="none",
                    edgecolors=colour,
                    s=130 if label == "ours" else 45,
                    linewidths=1.5,
                    label=f"{label}: not decided in (lower bound)",
                )
        axis.axhline(limit, color="grey", linestyle=":", linewidth=1)
        axis.set_yscale("log")
        axis.set_title(family)
        axis.set_xlabel(size_label(family))
        axis.set_ylabel("whole-process CPU s (realizability)")
        axis.grid(True, which="both", alpha=0.3)
    legend: dict[str, object] = {}
    for axis in axes[0]:
        for handle, label in zip(*axis.get_legend_handles_labels(), strict=True):
            legend.setdefault(label, handle)
    figure.legend(legend.values(), legend.keys(), loc="lower center", ncol=len(legend), fontsize=8)
    figure.suptitle(f"hindsight synth --only-realizability against slugs, limit {limit:g} s", fontsize=10)
    figure.tight_layout(rect=(0, 0.07, 1, 1))
    figure.savefig(png, dpi=110)


def read_table(
    text: str, rows: list[Recorded], families: Sequence[str]
) -> tuple[dict[str, list[Point]], float]:
    """Return the points (and the limit) of a table this script printed, for `--replot`."""
    limit = float(re.search(r"limit ([\d.]+) s", text).group(1))  # type: ignore[union-attr]
    found: dict[str, tuple[str, float, float, bool]] = {}
    for line in text.splitlines():
        cells = [cell.strip() for cell in line.strip().strip("|").split("|")]
        if len(cells) != 5 or not cells[0].startswith(FAMILIES):
            continue
        name, _, verdict, ours, theirs = cells
        seconds = float(ours) if verdict in DECIDED else limit
        found[name + ".slugsin"] = (verdict, seconds, float(theirs.lstrip("> ")), not theirs.startswith(">"))
    curves = {}
    for family in families:
        points = []
        for row in family_rows(rows, family):
            verdict, seconds, slugs_seconds, decided = found.get(
                row.name, ("not run", limit, row.seconds, row.verdict in DECIDED)
            )
            points.append(Point(row, seconds, verdict, slugs_seconds, decided))
        curves[family] = points
    return curves, limit


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("families", nargs="*", help=f"families to run (default: {', '.join(FAMILIES)})")
    parser.add_argument("--dir", type=Path, default=SHARED, help=f"the bench directory (default {SHARED})")
    parser.add_argument(
        "--limit", type=float, default=300, help="seconds per file before a family ends (300)"
    )
    parser.add_argument("--runs", type=int, default=3, help="runs per file, median reported (default 3)")
    parser.add_argument("--single", type=float, default=10, help="a file slower than this runs once (10)")
    parser.add_argument("--png", type=Path, help="where to write the plot (default: no plot)")
    parser.add_argument(
        "--replot",
        type=Path,
        metavar="TABLE",
        help="draw --png from a table this script printed, running nothing",
    )
    args = parser.parse_args()
    rows = recorded_times(args.dir / "README.md")
    if args.replot is not None:
        curves, limit = read_table(args.replot.read_text(encoding="utf-8"), rows, args.families or FAMILIES)
        plot(curves, args.png, limit, "measured (" in args.replot.read_text(encoding="utf-8"))
        print(f"plot: {args.png}")
        return
    slugs = shutil.which("slugs")
    source = f"measured ({slugs})" if slugs else "times recorded in README.md"
    print(f"slugs: {source}; limit {args.limit:g} s")
    print()
    print("| file | variables | ours | ours CPU s | slugs s |")
    print("|---|---|---|---|---|")
    curves = {
        family: run_family(family_rows(rows, family), args.dir, args.limit, args.runs, args.single, slugs)
        for family in (args.families or FAMILIES)
    }
    for family, points in curves.items():
        skipped = [p.row.name.removesuffix(".slugsin") for p in points if p.verdict == "not run"]
        if skipped:
            print(f"\n{family}: not run after the first file over the limit: {', '.join(skipped)}")
    if args.png is not None:
        plot(curves, args.png, args.limit, slugs is not None)
        print(f"\nplot: {args.png}")


if __name__ == "__main__":
    main()
