"""`hindsight explain SPEC [--json]`: each sentence of a mission beside the GR(1) it became.

In: a .spec file. Out: the explanation report (the `explain` target, or `explain-json`) on stdout;
errors as `compile` reports them.
"""

from __future__ import annotations

import argparse
import sys

from hindsight.common import OK, add_root_option, compile_or_fail, read_spec


def add_parser(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the `explain` subcommand and its options."""
    parser = subparsers.add_parser("explain", help="print each sentence beside the GR(1) it became")
    add_root_option(parser)
    parser.add_argument("spec", metavar="SPEC", help="the mission, a .spec file")
    parser.add_argument("--json", action="store_true", help="print the report as JSON")


def run(args: argparse.Namespace) -> int:
    """Print the explanation report of a spec (text, or JSON with --json)."""
    from hindsight.backends import REPORTS
    from hindsight.backends.vacuity import find_vacuous_goals

    compilation = compile_or_fail(read_spec(args.spec))
    report, _ = REPORTS["explain-json" if args.json else "explain"]
    sys.stdout.write(report(compilation.spec, find_vacuous_goals(compilation.spec)))
    return OK
