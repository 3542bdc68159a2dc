"""`hindsight compile SPEC`: compile a mission and write every emitted file, all at once.

In: a .spec file and the targets to emit (`backends.TARGETS` and `backends.REPORTS`). Out: one file
per target in DIR (default `build/<spec name>`), moved into place only when everything was written;
with `--dump-after PASS` the program after that pass on stdout and nothing written; with `--check` the
compiler checked against itself first (a disagreement is exit 3); with `--synth` also the automaton
files. `--timeout` and `--max-memory` bound the reports' analysis and the solve, `--max-states` the
automaton of `--synth` (a usage error without it).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from hindsight.common import (
    INTERNAL,
    OK,
    REPORT,
    USAGE,
    Failure,
    add_root_option,
    compile_or_fail,
    default_output,
    output_folder,
    read_spec,
    staging,
    write_text,
)
from hindsight.compiler.errorcodes import ASKS_NOTHING, REGIONS_AT_ONCE
from hindsight.synth_command import add_limit_options, limits_of

if TYPE_CHECKING:
    from hindsight.backends.solver.limits import Limits
    from hindsight.backends.vacuity import VacuousGoal
    from hindsight.compiler import gr1
    from hindsight.compiler.diagnostics import Diagnostic
    from hindsight.compiler.pipeline import Compilation


def targets() -> dict[str, str]:
    """Return every target's name and file suffix: the text targets, then the reports."""
    from hindsight.backends import REPORTS, TARGETS

    return {name: suffix for table in (TARGETS, REPORTS) for name, (_, suffix) in table.items()}


def add_parser(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the `compile` subcommand and its options."""
    parser = subparsers.add_parser("compile", help="compile a spec and write every emitted file")
    add_root_option(parser)
    parser.add_argument("spec", metavar="SPEC", help="the mission, a .spec file")
    parser.add_argument(
        "-o",
        "--output",
        metavar="DIR",
        type=output_folder,
        help="output directory (default: build/<spec name>)",
    )
    parser.add_argument(
        "--emit",
        metavar="TARGETS",
        type=_target_list,
        default=tuple(targets()),
        help=f"comma-separated targets to write (default: all of {', '.join(targets())})",
    )
    parser.add_argument(
        "--dump-after",
        metavar="PASS",
        type=_pass_name,
        help="print the program after this pass and write nothing (a pass of compiler/pipeline.py)",
    )
    parser.add_argument("--check", action="store_true", help="also check every pass and re-read the outputs")
    parser.add_argument("--synth", action="store_true", help="also synthesize the controller and draw it")
    add_limit_options(parser)  # --timeout, --max-memory: the analysis and --synth; --max-states: --synth


def _target_list(text: str) -> tuple[str, ...]:
    table = targets()
    chosen = tuple(dict.fromkeys(word.strip() for word in text.split(",") if word.strip()))
    unknown = [word for word in chosen if word not in table]
    if unknown or not chosen:
        raise argparse.ArgumentTypeError(
            f"unknown target {', '.join(map(repr, unknown)) or repr(text)}; choose from {', '.join(table)}"
        )
    return chosen


def _pass_name(text: str) -> str:
    """Accept a pass name of the pipeline."""
    from hindsight.compiler.pipeline import PASS_NAMES

    if text not in PASS_NAMES:
        raise argparse.ArgumentTypeError(f"invalid choice: '{text}' (choose from {', '.join(PASS_NAMES)})")
    return text


# Goals met by doing nothing are found by solving a game per conditional goal: only for missions of at
# most this many variables (every bundled one), so that a large mission compiles without solving.
VACUITY_VARIABLES = 40


def _vacuity(
    compilation: Compilation, limits: Limits | None, analysed: list[tuple[VacuousGoal, ...]]
) -> Sequence[Diagnostic]:
    """Return the warnings of goals met by doing nothing and sentences that ask nothing (`vacuous-goal`,
    `asks-nothing`; backends/vacuity.py, within `limits`) when the mission is small; the vacuous goals
    found go into `analysed`, for the explain reports."""
    if len(compilation.spec.variables) > VACUITY_VARIABLES:
        return ()
    from hindsight.backends.vacuity import find_vacuous_goals
    from hindsight.backends.vacuity_warnings import vacuity_diagnostics

    vacuous = find_vacuous_goals(compilation.spec, limits)
    analysed.append(vacuous)
    # a sentence that needs two regions at once already has its warning (regions-at-once)
    told = {d.span for d in compilation.diagnostics if d.code == REGIONS_AT_ONCE.code}
    found = vacuity_diagnostics(compilation.spec, compilation.unit.source, vacuous=vacuous)
    return [d for d in found if not (d.code == ASKS_NOTHING.code and d.span in told)]


def run(args: argparse.Namespace) -> int:
    """Compile a spec; write its emitted files (and the automaton with --synth) atomically into DIR."""
    if args.max_states is not None and not args.synth:
        print(
            "hindsight compile: error: --max-states bounds the automaton of --synth: it needs --synth",
            file=sys.stderr,
        )
        return USAGE
    source = read_spec(args.spec)
    limits = limits_of(args)
    analysed: list[tuple[VacuousGoal, ...]] = []  # the analysis runs once: for the warnings and the reports

    def more(compilation: Compilation) -> Sequence[Diagnostic]:
        return _vacuity(compilation, limits, analysed)

    compilation = compile_or_fail(
        source, stop_after=args.dump_after, more=more if args.dump_after is None else None
    )
    if args.dump_after is not None:
        sys.stdout.write(dict(compilation.dumps)[args.dump_after])
        return OK
    if args.check:
        from hindsight.check import check_compilation

        problems = check_compilation(source, compilation)
        if problems:
            lines = [f"hindsight: internal error: --check found a disagreement: {p}" for p in problems]
            raise Failure("\n".join([*lines, f"hindsight: this is a bug in Hindsight; {REPORT}"]), INTERNAL)
    stem = Path(args.spec).stem
    output = Path(args.output) if args.output is not None else default_output(args.spec, stem)
    status = OK
    with staging(output) as stage:
        vacuous = analysed[0] if analysed else None
        for name, text in emitted(compilation.spec, args.emit, limits, vacuous).items():
            write_text(stage / f"{stem}{name}", text)
        if args.synth:
            from hindsight.synth_command import LIMIT, synthesize_to

            status = synthesize_to(compilation.spec, stage, compilation.unit.source.path, limits=limits)
            if status == LIMIT:  # the solve was stopped: no output at all rather than some of it
                raise Failure("hindsight compile: nothing written", LIMIT)
    return status


def emitted(
    spec: gr1.Spec,
    chosen: Sequence[str],
    limits: Limits | None = None,
    vacuous: Sequence[VacuousGoal] | None = None,
) -> dict[str, str]:
    """Return each chosen target's text by its file suffix; the reports' analysis (`vacuous`, when
    compile's warnings already found it) runs once, within limits."""
    from hindsight.backends import REPORTS, TARGETS
    from hindsight.backends.vacuity import find_vacuous_goals

    reports = [name for name in chosen if name in REPORTS]
    if vacuous is None:
        vacuous = find_vacuous_goals(spec, limits) if reports else ()
    texts = {}
    for name in chosen:
        if name in REPORTS:
            report, suffix = REPORTS[name]
            texts[suffix] = report(spec, vacuous)
        else:
            emit, suffix = TARGETS[name]
            texts[suffix] = emit(spec)
    return texts
