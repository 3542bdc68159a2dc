"""`hindsight synth FILE.slugsin | SPEC.spec`: solve a GR(1) spec and write its controller.

In: a slugsin file (standard initial semantics unless `--sys-init-robotics`), a mission (compiled by
the pipeline; its header's `initial` decides) or, through `synthesize`, a compiled `gr1.Spec`. Out: the
verdict on stdout (`realizable` / `unrealizable`), and for a realizable spec the automaton as .json
(ours; with `--json-slugs` also slugs' layout), .aut, .dot and, when Graphviz's `dot` exists, .svg and
.png; for an unrealizable one the explanation. Exit code 0 realizable, 1 unrealizable, a malformed
file or a mission with errors, 2 usage.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path
from typing import TextIO

from compiler import gr1

REALIZABLE, UNREALIZABLE, USAGE = 0, 1, 2
# Graphviz's layout time grows steeply with edges: 364 edges take 2.6 s, 872 edges over 2 minutes
# (measured on the thesis specs). Above this many transitions only the .dot file is written.
RENDER_LIMIT = 450


def add_parser(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the `synth` subcommand and its options."""
    parser = subparsers.add_parser("synth", help="synthesize a controller (automaton .json .dot .aut)")
    parser.add_argument(
        "file", metavar="FILE", help="a GR(1) spec in slugs' format (.slugsin) or a mission (.spec)"
    )
    parser.add_argument("-o", "--output", metavar="DIR", help="write the automaton files into DIR")
    parser.add_argument(
        "--only-realizability", action="store_true", help="decide realizability only (no automaton)"
    )
    parser.add_argument(
        "--sys-init-robotics",
        action="store_true",
        help="robotics initial semantics: every state allowed by both inits must be winning",
    )
    parser.add_argument("--json-slugs", action="store_true", help="also write slugs' JSON strategy layout")
    parser.add_argument(
        "--no-reorder", action="store_true", help="turn off CUDD's dynamic variable reordering"
    )


def run(args: argparse.Namespace) -> int:
    """Run `hindsight synth` on parsed arguments; return the exit code."""
    from backends.slugsin import SlugsinError, read_slugsin

    path = Path(args.file)
    if path.suffix == ".spec":
        return _synthesize_mission(args, path)
    if path.suffix != ".slugsin":
        print(f"hindsight synth: error: {path}: expected a .slugsin file or a .spec mission", file=sys.stderr)
        return USAGE
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as error:
        print(f"hindsight synth: error: {path}: {error.strerror}", file=sys.stderr)
        return USAGE
    try:
        spec = read_slugsin(text, str(path))
    except SlugsinError as error:
        print(f"{error}", file=sys.stderr)
        return UNREALIZABLE
    spec = dataclasses.replace(
        spec, name=spec.name or path.stem, initial="robotics" if args.sys_init_robotics else "standard"
    )
    return synthesize(
        spec,
        Path(args.output) if args.output else None,
        only_realizability=args.only_realizability,
        json_slugs=args.json_slugs,
        reorder=not args.no_reorder,
    )


def _synthesize_mission(args: argparse.Namespace, path: Path) -> int:
    """Compile a mission (diagnostics as `compile` gives them) and solve it with its own initial semantics."""
    from hindsight.cli import compile_or_fail, read_spec

    if args.sys_init_robotics:
        print(
            "hindsight synth: error: --sys-init-robotics is for .slugsin files; a mission's header says"
            " 'initial: robotics' or 'initial: standard'",
            file=sys.stderr,
        )
        return USAGE
    compilation = compile_or_fail(read_spec(str(path)))
    return synthesize(
        compilation.spec,
        Path(args.output) if args.output else None,
        only_realizability=args.only_realizability,
        json_slugs=args.json_slugs,
        reorder=not args.no_reorder,
        source_path=str(path),
    )


def synthesize(
    spec: gr1.Spec,
    out_dir: Path | None,
    *,
    only_realizability: bool = False,
    json_slugs: bool = False,
    reorder: bool = True,
    stdout: TextIO | None = None,
    source_path: str | None = None,
) -> int:
    """Solve a spec, print the verdict, write the automaton files into `out_dir`; return the exit code."""
    from backends.automaton_aut import emit_aut
    from backends.automaton_dot import emit_automaton_dot, emit_region_dot, render_dot
    from backends.automaton_json import emit_automaton_json, emit_slugs_json
    from backends.solver import Realizable, solve

    out = stdout or sys.stdout
    result = solve(spec, strategy=not only_realizability and out_dir is not None, reorder=reorder)
    if not isinstance(result, Realizable):
        from backends.diagnosis_report import explain_unrealizable

        print("unrealizable", file=out)
        print(f"hindsight synth: {result.reason}", file=sys.stderr)
        text, data = explain_unrealizable(spec, source_path)  # never raises (docs/diagnosis.md)
        sys.stderr.write(text)
        if out_dir is not None:
            out_dir.mkdir(parents=True, exist_ok=True)
            (out_dir / f"{spec.name or 'strategy'}.diagnosis.json").write_text(data, encoding="utf-8")
        return UNREALIZABLE
    print("realizable", file=out)
    if result.automaton is None or out_dir is None:
        return REALIZABLE
    from backends.solver.diagnosis import check_assumptions

    # LTLMoP's "trivial automaton" warning: realizable only because the environment cannot keep its word
    for warning in check_assumptions(spec):
        print(f"hindsight synth: warning: {warning.message} [{warning.kind}]", file=sys.stderr)
    automaton = result.automaton
    out_dir.mkdir(parents=True, exist_ok=True)
    stem = out_dir / (spec.name or "strategy")
    stem.with_suffix(".json").write_text(emit_automaton_json(automaton, spec), encoding="utf-8")
    if json_slugs:
        stem.with_suffix(".slugs.json").write_text(emit_slugs_json(automaton), encoding="utf-8")
    stem.with_suffix(".aut").write_text(emit_aut(automaton), encoding="utf-8")
    dot = emit_automaton_dot(automaton, spec)
    stem.with_suffix(".dot").write_text(dot, encoding="utf-8")
    regions = emit_region_dot(automaton, spec)
    if regions is not None:
        summary = stem.with_name(f"{stem.name}-regions")
        summary.with_suffix(".dot").write_text(regions, encoding="utf-8")
        render_dot(regions, summary)
    transitions = sum(len(state.successors) for state in automaton.states)
    if transitions <= RENDER_LIMIT:
        render_dot(dot, stem)
    else:
        print(
            f"hindsight synth: {len(automaton.states)} states, {transitions} transitions: too many to draw; "
            f"`dot -Tsvg {stem.with_suffix('.dot').name}` draws it (slowly)",
            file=sys.stderr,
        )
    return REALIZABLE


def synthesize_to(spec: gr1.Spec, directory: Path, source_path: str | None = None) -> int:
    """Solve a compiled spec and write its automaton files into `directory` (the `compile --synth` path)."""
    return synthesize(spec, directory, source_path=source_path)
