"""`hindsight export-ltlmop MISSION.spec -o DIR`: our mission as an LTLMoP project (.spec + .regions).

In: a mission (compiled first: its errors are reported as `compile` reports them). Out: DIR/<name>.spec
and DIR/<name>.regions, written all at once, that LTLMoP's SpecEditor opens: the sentences, or the
compiled spec as raw LTL where LTLMoP's structured English cannot say them (`--form`); notes on
stderr. The logic is compiler/ltlmop/exporter.py.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from hindsight.common import (
    OK,
    USAGE,
    Failure,
    compile_or_fail,
    default_output,
    output_folder,
    read_spec,
    staging,
    write_text,
)


def add_parser(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the `export-ltlmop` subcommand and its options."""
    parser = subparsers.add_parser("export-ltlmop", help="write a mission as an LTLMoP project")
    parser.add_argument("spec", metavar="MISSION.spec", help="the mission")
    parser.add_argument(
        "-o",
        "--output",
        metavar="DIR",
        type=output_folder,
        help="output directory (default: build/<name>-ltlmop)",
    )
    parser.add_argument("--scale", type=float, metavar="M", help="metres per pixel (default 0.01)")
    parser.add_argument(
        "--form",
        choices=("auto", "structured", "ltl"),
        default="auto",
        help="the Spec section: the sentences (structured), the compiled GR(1) spec as raw LTL (ltl), or "
        "the sentences where LTLMoP's structured English says what they say here, else raw LTL (auto, "
        "the default)",
    )


def run(args: argparse.Namespace) -> int:
    """Export a mission; write the project's two files atomically into DIR."""
    from hindsight.compiler.ltlmop.exporter import export_mission
    from hindsight.compiler.ltlmop.units import DEFAULT_SCALE, scale_problem

    scale = DEFAULT_SCALE if args.scale is None else args.scale
    problem = scale_problem(scale)
    if problem is not None:
        raise Failure(f"hindsight export-ltlmop: error: {problem}", USAGE)
    compilation = compile_or_fail(read_spec(args.spec))
    stem = Path(args.spec).stem
    output = Path(args.output) if args.output is not None else default_output(args.spec, stem, "-ltlmop")
    exported = export_mission(compilation, stem, scale, args.form)
    for note in exported.notes:
        sys.stderr.write(f"hindsight: note: {note}\n")
    with staging(output) as stage:
        write_text(stage / f"{stem}.spec", exported.spec)
        write_text(stage / f"{stem}.regions", exported.regions)
    sys.stdout.write(f"{args.spec} -> {output}/{stem}.spec, {stem}.regions\n")
    return OK
