"""`hindsight synth FILE.slugsin | SPEC.spec`: solve a GR(1) spec and write its controller.

In: a slugsin file (the initial semantics `--semantics` names, else the `# initial:` its header states, as
`compile` writes it, and one line on stderr says which; else slugs' standard), a mission (compiled by
the pipeline; its header's `initial` decides) or, through `synthesize`, a compiled `gr1.Spec`. Out: the
verdict on stdout (`realizable` / `unrealizable`), and for a realizable spec the automaton as .json
(ours; with `--json-slugs` also slugs' layout), .aut, .dot and, when Graphviz's `dot` exists, .svg and
.png; for an unrealizable one the explanation (with `--explain`, the default for a mission unless only
realizability is asked). `--timeout` and `--max-memory` bound the solve, `--max-states` the automaton's
states: past one, a line on stderr says which and how far the solve got, nothing is written, and the
exit code is 4. `--progress` (the
default when stderr is a terminal) shows a status line once the solve takes more than 2 s.
Exit code 0 realizable, 1 unrealizable, a malformed file or a mission with errors, 2 usage, 4 a limit.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path
from typing import TYPE_CHECKING, TextIO

from hindsight.common import add_root_option, closing_status, output_file, output_folder, write_text
from hindsight.compiler import gr1
from hindsight.compiler.options import memory_option, states_option, timeout_option

if TYPE_CHECKING:
    from hindsight.backends.solver.limits import Limits, ProgressCallback

REALIZABLE, UNREALIZABLE, USAGE, LIMIT = 0, 1, 2, 4


def add_parser(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the `synth` subcommand and its options."""
    parser = subparsers.add_parser("synth", help="synthesize a controller (automaton .json .dot .aut)")
    add_root_option(parser)
    parser.add_argument(
        "file", metavar="FILE", help="a GR(1) spec in slugs' format (.slugsin) or a mission (.spec)"
    )
    parser.add_argument(
        "-o", "--output", metavar="DIR", type=output_folder, help="write the automaton files into DIR"
    )
    parser.add_argument(
        "--only-realizability", action="store_true", help="decide realizability only (no automaton)"
    )
    parser.add_argument(
        "--sys-init-robotics",
        action="store_true",
        help="robotics initial semantics: every state allowed by both inits must be winning"
        " (the same as --semantics robotics)",
    )
    parser.add_argument(
        "--semantics",
        choices=("robotics", "standard"),
        help="initial-state semantics of a .slugsin (default: what its '# initial:' header line says,"
        " else standard)",
    )
    parser.add_argument("--json-slugs", action="store_true", help="also write slugs' JSON strategy layout")
    parser.add_argument(
        "--no-reorder", action="store_true", help="turn off CUDD's dynamic variable reordering"
    )
    parser.add_argument(
        "--declared-order",
        action="store_true",
        help="start from the variables' declared order instead of the support order (docs/solver.md)",
    )
    add_limit_options(parser)
    parser.add_argument(
        "--explain",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="explain an unrealizable spec on stderr (default: for a .spec mission, unless"
        " --only-realizability)",
    )
    parser.add_argument(
        "--counter-strategy",
        metavar="FILE",
        type=output_file,
        help="on an unrealizable spec, write the environment's winning strategy to FILE (Hindsight's JSON"
        " for FILE.json, else slugs' --counterStrategy text; docs/automaton.md)",
    )
    parser.add_argument(
        "--symbolic",
        action="store_true",
        help="write a checked symbolic strategy (BDDs, NAME.symbolic.json) instead of the automaton files"
        " (for strategies too large to list; docs/automaton.md)",
    )
    parser.add_argument(
        "--ranks",
        action="store_true",
        help="write a checked rank strategy (the fixpoint's iterates as BDDs, NAME.ranks.json: the moves"
        " are chosen from them at each step) instead of the automaton files (docs/automaton.md)",
    )
    parser.add_argument(
        "--progress",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="show a status line on stderr during a long solve (default: when stderr is a terminal)",
    )


def add_limit_options(parser: argparse.ArgumentParser) -> None:
    """Add `--timeout SECONDS`, `--max-memory MB` and `--max-states N` (also for `compile --synth`, `run`)."""
    parser.add_argument(
        "--timeout",
        type=timeout_option,
        metavar="SECONDS",
        help=f"stop the solve after this many seconds (exit code {LIMIT}, nothing written)",
    )
    parser.add_argument(
        "--max-memory",
        type=memory_option,
        metavar="MB",
        help=f"stop the solve when the process holds this much memory (exit code {LIMIT}, nothing written)",
    )
    parser.add_argument(
        "--max-states",
        type=states_option,
        metavar="N",
        help=f"stop the automaton's extraction past N states (exit code {LIMIT}, nothing written;"
        " default: no budget, the memory bound stops it)",
    )


def limits_of(args: argparse.Namespace) -> Limits | None:
    """Return the solver limits the parsed `--timeout` / `--max-memory` / `--max-states` ask for (None: no
    limit)."""
    from hindsight.backends.solver.limits import Limits

    timeout, max_memory = getattr(args, "timeout", None), getattr(args, "max_memory", None)
    max_states = getattr(args, "max_states", None)
    if timeout is None and max_memory is None and max_states is None:
        return None
    return Limits(timeout=timeout, max_memory=max_memory, max_states=max_states)


def run(args: argparse.Namespace) -> int:
    """Run `hindsight synth` on parsed arguments; return the exit code."""
    from hindsight.backends.slugsin import SlugsinError, read_slugsin

    path = Path(args.file)
    if path.suffix == ".spec":
        return _synthesize_mission(args, path)
    if path.suffix != ".slugsin":
        print(f"hindsight synth: error: {path}: expected a .slugsin file or a .spec mission", file=sys.stderr)
        return USAGE
    from hindsight.compiler import (
        files,  # a device, a FIFO, a huge file or a binary one: refused (FileProblem)
    )

    try:
        text = files.read_text(path, files.limits_from_environment())
    except ValueError as error:  # a malformed HINDSIGHT_MAX_FILE_MB
        print(f"hindsight synth: error: {error}", file=sys.stderr)
        return USAGE
    except OSError as error:
        print(f"hindsight synth: error: cannot read {path}: {error.strerror or error}", file=sys.stderr)
        return USAGE
    except UnicodeDecodeError as error:
        print(f"hindsight synth: error: cannot read {path}: not UTF-8 text ({error.reason})", file=sys.stderr)
        return USAGE
    if not text.strip():  # an empty file is no spec (it would be realizable by every controller)
        print(
            f"hindsight synth: error: {path} is empty: a .slugsin lists [INPUT], [OUTPUT] and formulas",
            file=sys.stderr,
        )
        return UNREALIZABLE
    try:
        spec = read_slugsin(text, str(path))
    except SlugsinError as error:
        print(f"{error}", file=sys.stderr)
        return UNREALIZABLE
    parts = spec.env_init + spec.env_safety + spec.sys_init + spec.sys_safety  # the reader adds `true` goals
    if all(part.formula == gr1.Const(True) for part in parts + spec.env_liveness + spec.sys_liveness):
        print(
            f"hindsight synth: warning: {path} has no formulas: any controller realizes it", file=sys.stderr
        )
    semantics = _slugsin_semantics(args, text, path)
    if semantics is None:
        return USAGE
    spec = dataclasses.replace(spec, name=spec.name or path.stem, initial=semantics)
    return _synthesize_args(args, spec, explain_default=False)


def _slugsin_semantics(args: argparse.Namespace, text: str, path: Path) -> gr1.Initial | None:
    """The flag's semantics, else the header's (said on stderr), else slugs' standard (None: a conflict)."""
    from hindsight.backends.slugsin import declared_semantics

    flag: gr1.Initial | None = args.semantics
    if args.sys_init_robotics:
        if flag == "standard":
            print(
                "hindsight synth: error: --sys-init-robotics contradicts --semantics standard",
                file=sys.stderr,
            )
            return None
        flag = "robotics"
    declared = declared_semantics(text)
    if flag is not None:
        semantics: gr1.Initial = flag
        why = "as asked" + (f"; the header says {declared}" if declared not in (None, flag) else "")
    elif declared is not None:
        semantics, why = declared, "as its header says"
    else:
        return "standard"  # slugs' own default, for a file that states none: nothing to say
    print(f"hindsight synth: {path}: {semantics} initial semantics ({why})", file=sys.stderr)
    return semantics


def _synthesize_args(
    args: argparse.Namespace, spec: gr1.Spec, *, explain_default: bool, source_path: str | None = None
) -> int:
    """Solve with the command line's options, a status line when asked (or stderr is a terminal)."""
    explain = args.explain if args.explain is not None else explain_default and not args.only_realizability
    ranks, symbolic = getattr(args, "ranks", False), getattr(args, "symbolic", False)
    kind = "--ranks" if ranks else "--symbolic" if symbolic else None  # the strategy file asked for
    if ranks and symbolic:
        print(
            "hindsight synth: error: --symbolic and --ranks write different files: give one", file=sys.stderr
        )
        return USAGE
    if kind is not None and (not args.output or args.only_realizability):
        print(
            f"hindsight synth: error: {kind} writes a strategy: it needs -o DIR"
            + (" and no --only-realizability" if args.only_realizability else ""),
            file=sys.stderr,
        )
        return USAGE
    if getattr(args, "max_states", None) is not None:  # it bounds an automaton: refused where none is made
        needs = [
            need
            for need, missing in (
                ("-o DIR", not args.output),
                ("no --only-realizability", args.only_realizability),
                (f"no {kind}", kind is not None),
            )
            if missing
        ]
        if needs:
            print(
                "hindsight synth: error: --max-states bounds the automaton written to -o DIR: it needs "
                + " and ".join(needs),
                file=sys.stderr,
            )
            return USAGE
    show = args.progress if args.progress is not None else sys.stderr.isatty()
    status = None
    if show:
        from hindsight.backends.solver.progress import StatusLine

        status = StatusLine()
    try:
        if kind is not None:
            from hindsight.symbolic_synth import synthesize_symbolic  # None: unrealizable, explained below

            written = synthesize_symbolic(
                spec,
                Path(args.output),
                ranks=kind == "--ranks",
                reorder=not args.no_reorder,
                static_order=not args.declared_order,
                limits=limits_of(args),
                progress=status,
            )
            if written is not None:
                return written
        return synthesize(
            spec,
            Path(args.output) if args.output else None,
            only_realizability=args.only_realizability,
            json_slugs=args.json_slugs,
            reorder=not args.no_reorder,
            static_order=not args.declared_order,
            source_path=source_path,
            explain=explain,
            limits=limits_of(args),
            progress=status,
            counter_strategy=Path(args.counter_strategy) if args.counter_strategy else None,
        )
    finally:
        if status is not None:
            status.close()


def _synthesize_mission(args: argparse.Namespace, path: Path) -> int:
    """Compile a mission (diagnostics as `compile` gives them) and solve it with its own initial semantics."""
    from hindsight.common import compile_or_fail, read_spec

    if args.sys_init_robotics or args.semantics is not None:
        flag = "--sys-init-robotics" if args.sys_init_robotics else "--semantics"
        print(
            f"hindsight synth: error: {flag} is for .slugsin files; a mission's header says"
            " 'initial: robotics' or 'initial: standard'",
            file=sys.stderr,
        )
        return USAGE
    compilation = compile_or_fail(read_spec(str(path)))
    return _synthesize_args(args, compilation.spec, explain_default=True, source_path=str(path))


def synthesize(
    spec: gr1.Spec,
    out_dir: Path | None,
    *,
    only_realizability: bool = False,
    json_slugs: bool = False,
    reorder: bool = True,
    static_order: bool = True,
    stdout: TextIO | None = None,
    source_path: str | None = None,
    explain: bool = True,
    limits: Limits | None = None,
    progress: ProgressCallback | None = None,
    counter_strategy: Path | None = None,
) -> int:
    """Solve a spec, print the verdict, write the automaton files into `out_dir`; return the exit code.

    With `counter_strategy`, an unrealizable spec's counter-strategy is written there.

    Past a limit: one line on stderr (which limit, how far the solve got), nothing on stdout, nothing
    written, exit code `LIMIT`.
    """
    from hindsight.backends.solver.limits import LimitExceeded
    from hindsight.backends.synthesis import Unrealized, synthesize_verified

    out = stdout or sys.stdout
    strategy = not only_realizability and out_dir is not None
    try:
        with closing_status(progress):
            result = synthesize_verified(
                spec,
                strategy=strategy,
                explain=explain,
                reorder=reorder,
                source_path=source_path,
                limits=limits,
                progress=progress,
                static_order=static_order,
            )
    except LimitExceeded as stopped:
        print(f"hindsight synth: {stopped}", file=sys.stderr)
        return LIMIT
    if isinstance(result, Unrealized):
        print("unrealizable", file=out)
        if counter_strategy is not None:
            from hindsight.backends.solver.counterstrategy import write_counter_strategy

            write_counter_strategy(spec, counter_strategy)
        if result.explanation is None:
            return UNREALIZABLE
        print(f"hindsight synth: {result.reason}", file=sys.stderr)
        sys.stderr.write(result.explanation.text)
        if out_dir is not None:
            out_dir.mkdir(parents=True, exist_ok=True)
            diagnosis = out_dir / f"{spec.name or 'strategy'}.diagnosis.json"
            write_text(diagnosis, result.explanation.json)
        return UNREALIZABLE
    print("realizable", file=out)
    if result.automaton is None or out_dir is None:
        return REALIZABLE
    from hindsight.backends.controller_files import write_controller
    from hindsight.backends.solver.diagnosis import check_assumptions

    # LTLMoP's "trivial automaton" warning: realizable only because the environment cannot keep its word
    for warning in check_assumptions(spec):
        print(f"hindsight synth: warning: {warning.message} [{warning.kind}]", file=sys.stderr)
    out_dir.mkdir(parents=True, exist_ok=True)
    undrawn = write_controller(
        result.automaton, spec, out_dir / (spec.name or "strategy"), slugs_json=json_slugs
    )
    if undrawn is not None:
        print(f"hindsight synth: {undrawn}", file=sys.stderr)
    return REALIZABLE


def synthesize_to(
    spec: gr1.Spec, directory: Path, source_path: str | None = None, *, limits: Limits | None = None
) -> int:
    """Solve a compiled spec and write its automaton files into `directory` (the `compile --synth` path)."""
    return synthesize(spec, directory, source_path=source_path, limits=limits)
