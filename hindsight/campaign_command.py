"""`hindsight campaign CAMPAIGN.yaml [-o DIR] [--workers N] [--scheduler ADDRESS] [--runs N]`.

In: a campaign file (docs/campaigns.md): scenarios, what varies, how many runs, a base seed. Out, in DIR
(default `build/<campaign name>`): `results.parquet` (a row per run, written as runs finish),
`report.html`, `summary.json` and `replay/` (a scenario file per worst run). The runs go to an embedded
Dask `LocalCluster`, or to the cluster at `--scheduler`. Running the same command again skips the
runs already in DIR. Exit code 0 when every run lasted its duration without a violation, getting
stuck or an error; 1 when one did not, or the campaign or a scenario is wrong; 2 for a usage error
(DIR holds another campaign's runs).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from hindsight.common import add_root_option

if TYPE_CHECKING:  # Dask, pyarrow and the runtime load only when a campaign starts
    from hindsight.campaign.missions import Mission

OK, FAILED, USAGE = 0, 1, 2


def add_parser(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the `campaign` subcommand and its options."""
    parser = subparsers.add_parser("campaign", help="thousands of randomized runs of a mission, on Dask")
    add_root_option(parser)
    parser.add_argument("campaign", metavar="CAMPAIGN", help="the campaign, a .campaign.yaml file")
    parser.add_argument("-o", "--output", metavar="DIR", help="write the results into DIR")
    parser.add_argument(
        "--workers",
        type=_positive,
        metavar="N",
        help="worker processes of the local cluster (default: cores)",
    )
    parser.add_argument(
        "--scheduler", metavar="ADDRESS", help="run on the Dask cluster at ADDRESS (tcp://HOST:8786)"
    )
    parser.add_argument(
        "--runs", type=_positive, metavar="N", help="runs of each scenario (default: the file's)"
    )


def _positive(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a whole number") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"{value} is not 1 or more")
    return value


def run(args: argparse.Namespace) -> int:
    """Run `hindsight campaign` on parsed arguments; return the exit code."""
    from hindsight.campaign import missions as mission_files
    from hindsight.campaign.campaign_file import read_campaign_file
    from hindsight.campaign.driver import Mismatch, run_campaign
    from hindsight.campaign.report import figures, report_html, summary_json
    from hindsight.common import report
    from hindsight.compiler.diagnostics import Diagnostics

    if args.workers is not None and args.scheduler is not None:
        print(
            "hindsight campaign: error: --workers is for the local cluster, not --scheduler", file=sys.stderr
        )
        return USAGE
    if args.scheduler is not None and (problem := _bad_address(args.scheduler)) is not None:
        print(f"hindsight campaign: error: --scheduler {args.scheduler!r}: {problem}", file=sys.stderr)
        return USAGE
    path = Path(args.campaign)
    name = path.name.removesuffix(".yaml").removesuffix(".campaign")
    output = Path(args.output) if args.output else Path("build") / name
    diagnostics = Diagnostics()
    campaign = read_campaign_file(path, diagnostics)
    missions = mission_files.load(campaign, diagnostics) if campaign is not None else None
    report(diagnostics.items, sys.stderr)
    if campaign is None or missions is None:
        return FAILED
    from hindsight.campaign.campaign_file import MAX_RUNS

    if args.runs is not None and args.runs * len(missions) > MAX_RUNS:
        print(
            f"hindsight campaign: error: --runs {args.runs:,} of {len(missions)} scenarios is more than"
            f" {MAX_RUNS:,} runs; split the campaign",
            file=sys.stderr,
        )
        return USAGE
    unrealizable = _unrealizable(missions)
    if unrealizable:
        print(
            f"hindsight campaign: {unrealizable}: the mission is unrealizable, nothing to run",
            file=sys.stderr,
        )
        return FAILED
    try:
        finished = run_campaign(
            campaign,
            missions,
            output,
            workers=args.workers,
            scheduler=args.scheduler,
            runs=args.runs,
            progress=sys.stderr.isatty(),
            stderr=sys.stderr,
        )
    except Mismatch as mismatch:
        print(f"hindsight campaign: error: {mismatch}; give another -o DIR or remove it", file=sys.stderr)
        return USAGE
    except OSError as error:  # the scheduler cannot be reached, or DIR cannot be written
        print(f"hindsight campaign: error: {error}", file=sys.stderr)
        return FAILED
    except KeyboardInterrupt:
        print(
            f"hindsight campaign: stopped; the runs done are in {output}: run again to resume",
            file=sys.stderr,
        )
        return 130
    replaced = tuple(p.sensor.text for p in campaign.sensors if not p.keep)
    shown = figures(
        finished.rows,
        missions,
        replaced,
        output,
        str(path),
        seconds=finished.seconds,
        threads=finished.threads,
        skipped=finished.skipped,
    )
    _write(output / "summary.json", summary_json(shown))
    _write(output / "report.html", report_html(shown))
    _print_summary(shown, output)
    return OK if shown["failed"] == 0 else FAILED


def _bad_address(address: str) -> str | None:
    """Return why a scheduler address cannot be one (Dask's own parser), or None."""
    from distributed.comm.addressing import parse_address, parse_host_port

    try:
        protocol, location = parse_address(address)
        if protocol in ("tcp", "tls"):
            parse_host_port(location, 8786)
    except ValueError as error:
        return f"{error} (write tcp://HOST:PORT)"
    return None


def _unrealizable(missions: Sequence[Mission]) -> str | None:
    """Return the name of the first mission that has no controller (checked before any run goes out)."""
    from hindsight.backends.synthesis import Unrealized, synthesize_verified

    for mission in missions:
        scenario = mission.scenario
        result = synthesize_verified(
            scenario.compilation.spec, source_path=scenario.compilation.unit.source.path
        )
        if isinstance(result, Unrealized):
            if result.explanation is not None:
                sys.stderr.write(result.explanation.text)
            return mission.name
    return None


def _write(path: Path, text: str) -> None:
    temporary = path.with_name(f".{path.name}.tmp")
    temporary.write_text(text, encoding="utf-8")
    temporary.replace(path)


def _print_summary(shown: dict[str, object], output: Path) -> None:
    wall = shown["wall"]
    assert isinstance(wall, dict)
    rate = f", {wall['runs_per_second']:.2f} runs/s" if wall["runs_per_second"] else ""
    print(
        f"{shown['runs']} runs: {shown['ok']} ok, {shown['failed']} failed ({shown['errors']} errors);"
        f" {wall['runs_done']} done now in {wall['seconds']:.1f} s{rate}, {wall['skipped']} found done before"
    )
    for scenario in shown["scenarios"]:  # type: ignore[attr-defined]
        print(f"  {scenario['name']}: {scenario['ok']} of {scenario['runs']} ok")
        for goal in scenario["goals"]:
            vacuous = goal["vacuous_only_runs"]
            only = f" ({vacuous} runs only vacuously)" if vacuous else ""
            print(f"    {100 * goal['success_rate']:5.1f}% met  {goal['goal']}{only}")
    worst = shown["worst"]
    assert isinstance(worst, list)
    if worst:
        print(f"  worst: {worst[0]['scenario']} run {worst[0]['run']}: {worst[0]['why']}")
        print(f"    {worst[0]['replay']}")
    print(f"wrote {output}/")
