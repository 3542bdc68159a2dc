"""`hindsight verify AUTOMATON SPEC`: check a synthesized automaton against its GR(1) spec.

In: an automaton in Hindsight's JSON (slugs' JSON with `--slugs-json`; `.aut` text by its suffix; a
symbolic strategy of `synth --symbolic`, told by its header, is checked by backends/verifier/symbolic.py;
a counter-strategy of `synth --counter-strategy`, told by its header too, by backends/verifier/counter.py) and
the spec it claims to realize, a .slugsin file or a .spec mission (compiled by the pipeline). Out: `ok`
and what was checked, or every problem the verifier found (states, variables, the broken conjunct) on
stdout. Exit code 0 ok, 1 problems, 2 usage (missing or malformed files).
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from collections.abc import Sequence
from pathlib import Path

from hindsight.backends.automaton import Automaton
from hindsight.common import add_root_option
from hindsight.compiler import gr1

OK, PROBLEMS, USAGE = 0, 1, 2


class UsageError(Exception):
    """A file that cannot be read as what it should be: its message on stderr, exit code 2."""


class RenderedError(UsageError):
    """A usage error whose message is a rendered diagnostic (`path:line:col: error: ... [code]`), printed
    as it is, as the other commands print one."""


def add_parser(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the `verify` subcommand and its options."""
    parser = subparsers.add_parser("verify", help="check a synthesized automaton against its spec")
    add_root_option(parser)
    parser.add_argument(
        "automaton", metavar="AUTOMATON", help="the automaton: Hindsight's .json, slugs' JSON, or .aut text"
    )
    parser.add_argument("spec", metavar="SPEC", help="its spec: a .slugsin file or a .spec mission")
    parser.add_argument(
        "--slugs-json", action="store_true", help="AUTOMATON is slugs' --explicitStrategy --jsonOutput"
    )
    parser.add_argument(
        "--semantics",
        choices=("robotics", "standard"),
        help="initial-state semantics (default: the automaton's for .slugsin, the mission's for .spec)",
    )
    parser.add_argument(
        "--max-problems", metavar="N", type=int, default=20, help="print at most N problems (default 20)"
    )


def run(args: argparse.Namespace) -> int:
    """Run `hindsight verify` on parsed arguments; return the exit code."""
    from hindsight.backends.verifier import verify

    try:
        spec = load_spec(Path(args.spec))
        if not args.slugs_json and _is_symbolic(Path(args.automaton)):
            return _verify_symbolic(args, spec)
        if not args.slugs_json and _is_counter(Path(args.automaton)):
            return _verify_counter(args, spec)
        automaton = load_automaton(Path(args.automaton), spec, slugs=args.slugs_json)
    except RenderedError as error:
        print(error, file=sys.stderr)
        return USAGE
    except UsageError as error:
        from hindsight.compiler.text import printable

        print(printable(f"hindsight verify: error: {error}"), file=sys.stderr)
        return USAGE
    semantics = args.semantics or (
        automaton.semantics if Path(args.spec).suffix == ".slugsin" else spec.initial
    )
    spec = dataclasses.replace(spec, initial=semantics)
    if args.slugs_json:  # slugs' JSON does not say which semantics it was built for
        automaton = dataclasses.replace(automaton, semantics=semantics)
    verdict = verify(automaton, spec)
    if verdict.ok:
        print(
            f"ok: {len(automaton.initial)} initial states, {verdict.reachable_states} reachable states and"
            f" {verdict.transitions} transitions satisfy {spec.name or args.spec} ({semantics} semantics)"
        )
        return OK
    return _report_problems(
        verdict.problems, args.max_problems, f"the automaton does not realize {spec.name or args.spec}"
    )


def _is_symbolic(path: Path) -> bool:
    """Whether the file is a symbolic strategy (its header says so; docs/automaton.md)."""
    if path.suffix != ".json":
        return False
    from hindsight.backends.symbolic_json import is_symbolic_json

    return is_symbolic_json(_read(path))


def _verify_symbolic(args: argparse.Namespace, spec: gr1.Spec) -> int:
    """Check a symbolic strategy (`synth --symbolic`) or a rank strategy (`synth --ranks`) with the
    independent checker of its kind."""
    from hindsight.backends.automaton_json import AutomatonFormatError
    from hindsight.backends.symbolic_json import read_symbolic_json
    from hindsight.backends.verifier.ranks import verify_ranks
    from hindsight.backends.verifier.symbolic import verify_symbolic

    path = Path(args.automaton)
    text = _read(path)
    try:
        strategy = read_symbolic_json(text)
    except AutomatonFormatError as error:
        print(f"hindsight verify: error: {error.located(str(path), text)}", file=sys.stderr)
        return USAGE
    semantics = args.semantics or (
        strategy.semantics if Path(args.spec).suffix == ".slugsin" else spec.initial
    )
    spec = dataclasses.replace(spec, initial=semantics)
    if strategy.kind == "ranks":
        verdict = verify_ranks(strategy, spec)
        if verdict.ok:
            ranks = strategy.ranks()
            print(
                f"ok: rank strategy, {verdict.reachable_states} winning states and"
                f" {_count(sum(ranks), 'rank')} over {_count(len(ranks), 'goal')} satisfy"
                f" {spec.name or args.spec} ({semantics} semantics)"
            )
            return OK
        return _report_problems(
            verdict.problems, args.max_problems, f"the ranks do not realize {spec.name or args.spec}"
        )
    verdict = verify_symbolic(strategy, spec)
    if verdict.ok:
        moves = (
            "their transitions (not counted: too many admissible inputs to list as one BDD)"
            if verdict.transitions is None
            else f"{verdict.transitions} transitions from them"
        )
        print(
            f"ok: symbolic strategy, {verdict.reachable_states} invariant states and {moves}"
            f" satisfy {spec.name or args.spec} ({semantics} semantics)"
        )
        return OK
    return _report_problems(
        verdict.problems, args.max_problems, f"the strategy does not realize {spec.name or args.spec}"
    )


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}" if n == 1 else f"{n} {noun}s"


def _is_counter(path: Path) -> bool:
    """Whether the file is a counter-strategy (`"format": "hindsight-counter-strategy"` in its header)."""
    if path.suffix != ".json":
        return False
    import json

    from hindsight.backends.counter_strategy import FORMAT

    try:
        data = json.loads(_read(path))
    except (ValueError, RecursionError):
        return False  # not JSON, or nested past what json reads: the automaton reader says so, located
    return isinstance(data, dict) and data.get("format") == FORMAT


def _verify_counter(args: argparse.Namespace, spec: gr1.Spec) -> int:
    """Check a counter-strategy (`synth --counter-strategy`) with `verify_counter`: every play from its
    starts keeps the environment's assumptions and breaks a robot goal, or leaves the robot no move."""
    from hindsight.backends.counter_strategy import CounterFormatError, read_counter_json
    from hindsight.backends.verifier.counter import verify_counter

    path = Path(args.automaton)
    try:
        strategy = read_counter_json(_read(path))
    except CounterFormatError as error:
        print(f"hindsight verify: error: {path}: not a counter-strategy: {error}", file=sys.stderr)
        return USAGE
    semantics = args.semantics or (
        strategy.semantics if Path(args.spec).suffix == ".slugsin" else spec.initial
    )
    spec = dataclasses.replace(spec, initial=semantics)
    strategy = dataclasses.replace(strategy, semantics=semantics)
    verdict = verify_counter(strategy, spec)
    if verdict.ok:
        print(
            f"ok: counter-strategy, {len(strategy.initial)} initial states, {verdict.reachable_states}"
            f" reachable states and {verdict.transitions} transitions: the environment wins against every"
            f" robot for {spec.name or args.spec} ({semantics} semantics)"
        )
        return OK
    return _report_problems(
        verdict.problems, args.max_problems, f"the counter-strategy does not defeat {spec.name or args.spec}"
    )


def _report_problems(problems: Sequence[object], shown: int, what: str) -> int:
    """Print the first `shown` problems and their count, saying `what` they mean; return PROBLEMS."""
    for problem in problems[:shown]:
        print(problem)
    hidden = len(problems) - shown
    more = f" ({hidden} not shown)" if hidden > 0 else ""
    print(f"{len(problems)} problems{more}: {what}")
    return PROBLEMS


def load_spec(path: Path) -> gr1.Spec:
    """Read a .slugsin file or compile a .spec mission; raise UsageError on anything unreadable."""
    if path.suffix not in (".slugsin", ".spec"):
        raise UsageError(f"{path}: expected a .slugsin or .spec file")
    text = _read(path)
    match path.suffix:
        case ".slugsin":
            from hindsight.backends.slugsin import SlugsinError, read_slugsin

            try:
                return read_slugsin(text, str(path))
            except SlugsinError as error:  # rendered with the file's line, as `synth` prints it
                raise RenderedError(str(error)) from None
        case ".spec":
            from hindsight.compiler.diagnostics import CompileError, render_all
            from hindsight.compiler.pipeline import compile_source
            from hindsight.compiler.source import Source

            try:
                return compile_source(Source(str(path), text)).spec
            except CompileError as error:
                raise UsageError(
                    f"{path} does not compile:\n{render_all(error.diagnostics).rstrip()}"
                ) from None
        case _:
            raise UsageError(f"{path}: expected a .slugsin or .spec file")


def load_automaton(path: Path, spec: gr1.Spec, *, slugs: bool) -> Automaton:
    """Read an automaton in our JSON, slugs' JSON, or JTLV/slugs/LTLMoP `.aut` text (by its suffix).

    slugs' JSON and `.aut` split their variables into the spec's inputs and outputs by name. `.aut`
    marks no initial states; as LTLMoP's executor, every state whose values satisfy both initial
    conditions counts as one.
    """
    from hindsight.backends.automaton_aut import read_aut
    from hindsight.backends.automaton_json import AutomatonFormatError, read_automaton_json, read_slugs_json

    text = _read(path)
    try:
        if path.suffix == ".aut":
            automaton = read_aut(text, spec.inputs)
            if not automaton.states:  # an empty file, or only blank and warning lines
                raise UsageError(
                    f"{path}:1:1: the file holds no automaton: no line 'State N with rank J -> <...>'"
                )
            starts = tuple(s.id for s in automaton.states if _satisfies_init(automaton, s.values, spec))
            return dataclasses.replace(automaton, initial=starts)
        return read_slugs_json(text, spec.inputs) if slugs else read_automaton_json(text)
    except AutomatonFormatError as error:  # located at the offending value when the reader knows it
        raise UsageError(error.located(str(path), text)) from None


def _satisfies_init(automaton: Automaton, values: tuple[bool, ...], spec: gr1.Spec) -> bool:
    now = dict(zip(automaton.variables, values, strict=True))
    if set(spec.inputs + spec.outputs) - set(now):
        return False  # the verifier reports the missing variables
    return all(gr1.evaluate(c.formula, now, now) for c in spec.env_init + spec.sys_init)


def _read(path: Path) -> str:
    from hindsight.compiler import (
        files,  # a device, a FIFO, a huge file or a binary one: refused (FileProblem)
    )

    try:
        return files.read_text(path, files.limits_from_environment())
    except ValueError as error:  # a malformed HINDSIGHT_MAX_FILE_MB
        raise UsageError(str(error)) from None
    except OSError as error:
        raise UsageError(f"cannot read {path}: {error.strerror or error}") from None
    except UnicodeDecodeError as error:
        raise UsageError(f"{path} is not UTF-8 text: {error.reason}") from None
