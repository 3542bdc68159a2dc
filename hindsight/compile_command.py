"""`hindsight compile SPEC`: compile a mission and write every emitted file, all at once.

In: a .spec file and the targets to emit (`backends.TARGETS`). Out: one file per target in DIR
(default `build/<spec name>`), moved into place only when everything was written; with `--dump-after
PASS` the program after that pass on stdout and nothing written; with `--check` the compiler checked
against itself first (a disagreement is exit 3); with `--synth` also the automaton files.
"""

from __future__ import annotations

import argparse
import importlib.util
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from hindsight.common import (
    INTERNAL,
    OK,
    REPORT,
    Failure,
    add_root_option,
    compile_or_fail,
    read_spec,
    staging,
)

if TYPE_CHECKING:
    from hindsight.compiler.diagnostics import Diagnostic
    from hindsight.compiler.pipeline import Compilation


def targets() -> dict[str, tuple[Callable[..., str], str]]:
    """Return the backend table: target name -> (emitter, file suffix)."""
    from hindsight.backends import TARGETS

    return dict(TARGETS)


def add_parser(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the `compile` subcommand and its options."""
    parser = subparsers.add_parser("compile", help="compile a spec and write every emitted file")
    add_root_option(parser)
    parser.add_argument("spec", metavar="SPEC", help="the mission, a .spec file")
    parser.add_argument("-o", "--output", metavar="DIR", help="output directory (default: build/<spec name>)")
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
    if importlib.util.find_spec("hindsight.synth_command") is not None:
        from hindsight.synth_command import add_limit_options

        add_limit_options(parser)  # --timeout, --max-memory for --synth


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


def _vacuity(compilation: Compilation) -> Sequence[Diagnostic]:
    """Return the warnings of goals met by doing nothing and sentences that ask nothing (`vacuous-goal`,
    `asks-nothing`; backends/explain.py), when the solver is installed and the mission is small."""
    if len(compilation.spec.variables) > VACUITY_VARIABLES:
        return ()
    if importlib.util.find_spec("hindsight.synth_command") is None:
        return ()
    from hindsight.backends.explain import vacuity_diagnostics

    # a sentence that needs two regions at once already has its warning (regions-at-once)
    told = {d.span for d in compilation.diagnostics if d.code == "regions-at-once"}
    found = vacuity_diagnostics(compilation.spec, compilation.unit.source)
    return [d for d in found if not (d.code == "asks-nothing" and d.span in told)]


def run(args: argparse.Namespace) -> int:
    """Compile a spec; write its emitted files (and the automaton with --synth) atomically into DIR."""
    source = read_spec(args.spec)
    more = _vacuity if args.dump_after is None else None
    compilation = compile_or_fail(source, stop_after=args.dump_after, more=more)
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
    output = Path(args.output) if args.output is not None else Path("build") / stem
    table = targets()
    if args.synth and importlib.util.find_spec("hindsight.synth_command") is None:
        raise Failure("hindsight: error: --synth needs the solver (hindsight.synth_command), not installed")
    status = OK
    with staging(output) as stage:
        for target in args.emit:
            emit, suffix = table[target]
            (stage / f"{stem}{suffix}").write_text(emit(compilation.spec), encoding="utf-8")
        if args.synth:
            from hindsight.synth_command import LIMIT, limits_of, synthesize_to

            status = synthesize_to(
                compilation.spec, stage, compilation.unit.source.path, limits=limits_of(args)
            )
            if status == LIMIT:  # the solve was stopped: no output at all rather than some of it
                raise Failure("hindsight compile: nothing written", LIMIT)
    return status
