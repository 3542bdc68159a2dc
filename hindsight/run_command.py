"""`hindsight run SCENARIO [-o DIR]`: simulate a mission, re-synthesizing when the robot finds a region.

In: a scenario (`*.scenario.yaml`, docs/runtime.md) naming its mission. Out, written all at once into
DIR (default `build/<scenario name>`): the trace (`NAME.trace.json`), the picture of the run
(`NAME.png`) and what it shows (`NAME.picture.json`), the automaton it started with (`NAME.json`:
synthesized, or the `--automaton` given, ours or slugs' JSON) and, for each re-synthesis K, the
rewritten mission (`NAME.stepK.gr1`) and its automaton (`NAME.stepK.json`); a summary on stdout.
Every automaton is checked by the independent verifier before the robot runs it. Exit code 0 when
the run lasted its duration, 1 for a wrong scenario or mission, an unrealizable one, an automaton
that does not realize it, or a run that had to
stop; 2 for an unreadable --automaton file.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any, TextIO

from hindsight.common import add_root_option, output_folder, write_text

if TYPE_CHECKING:  # the runtime (pymunk, matplotlib) and the solver load only when a run starts
    from hindsight.backends.automaton import Automaton
    from hindsight.backends.solver.limits import Limits
    from hindsight.runtime.resynthesizer import Resynthesizer
    from hindsight.runtime.scenario import Scenario

OK, STOPPED, USAGE = 0, 1, 2


def add_parser(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the `run` subcommand and its options."""
    parser = subparsers.add_parser(
        "run", help="simulate a mission on its scenario, re-synthesizing on the way"
    )
    add_root_option(parser)
    parser.add_argument("scenario", metavar="SCENARIO", help="the run to simulate, a .scenario.yaml file")
    parser.add_argument("-o", "--output", metavar="DIR", type=output_folder, help="write the files into DIR")
    parser.add_argument("--no-picture", action="store_true", help="do not draw the run")
    parser.add_argument("--html", action="store_true", help="also write NAME.html, a self-contained replay")
    parser.add_argument(
        "--automaton",
        metavar="FILE",
        help="run this automaton (Hindsight's JSON, slugs' JSON or .aut) instead of synthesizing one",
    )
    parser.add_argument(
        "--slugs-json",
        action="store_true",
        help="the --automaton FILE is slugs' --explicitStrategy --jsonOutput",
    )
    from hindsight.synth_command import add_limit_options

    add_limit_options(parser)  # for the first synthesis and every re-synthesis


def run(args: argparse.Namespace) -> int:
    """Run `hindsight run` on parsed arguments; return the exit code."""
    from hindsight.common import default_output, report, staging
    from hindsight.compiler.diagnostics import CompileError
    from hindsight.runtime.prepare import open_scenario
    from hindsight.synth_command import limits_of

    path = Path(args.scenario)
    name = path.name.removesuffix(".yaml").removesuffix(".scenario")
    output = Path(args.output) if args.output is not None else default_output(path, name)

    try:
        scenario = open_scenario(path)
    except CompileError as error:
        report(error.diagnostics, sys.stderr)
        return STOPPED
    report(scenario.diagnostics, sys.stderr)
    automaton = _given(args, scenario) if args.automaton is not None else _synthesized(scenario, name, args)
    if isinstance(automaton, int):
        return automaton
    with staging(output) as stage:
        status = simulate(
            scenario,
            automaton,
            stage,
            name,
            picture=not args.no_picture,
            stdout=sys.stdout,
            html=args.html,
            limits=limits_of(args),
        )
    print(f"wrote {output}/", file=sys.stdout)
    return status


def _given(args: argparse.Namespace, scenario: Scenario) -> Automaton | int:
    """Read the --automaton file and verify it against the mission; an exit code when it cannot run."""
    from hindsight.verify_command import UsageError, load_automaton

    spec = scenario.compilation.spec
    try:
        automaton = load_automaton(Path(args.automaton), spec, slugs=args.slugs_json)
    except UsageError as error:
        print(f"hindsight run: error: {error}", file=sys.stderr)
        return USAGE
    if args.slugs_json:  # slugs' JSON does not say which initial semantics it was built for
        automaton = dataclasses.replace(automaton, semantics=spec.initial)
    return automaton if _realizes(automaton, scenario) else STOPPED


def _synthesized(scenario: Scenario, name: str, args: argparse.Namespace) -> Automaton | int:
    """Solve the mission and verify its automaton; an exit code (and the explanation) when unrealizable."""
    from hindsight.backends.solver import LimitExceeded
    from hindsight.backends.synthesis import Unrealized, synthesize_verified
    from hindsight.synth_command import LIMIT, limits_of

    try:
        result = synthesize_verified(
            scenario.compilation.spec,
            source_path=scenario.compilation.unit.source.path,
            limits=limits_of(args),
        )
    except LimitExceeded as stopped:
        print(f"hindsight run: {stopped}", file=sys.stderr)
        return LIMIT
    if isinstance(result, Unrealized):
        print(f"{name}: the mission is unrealizable, nothing to run", file=sys.stdout)
        sys.stderr.write(result.explanation.text if result.explanation else "")
        return STOPPED
    assert result.automaton is not None, "a strategy was asked for"
    return result.automaton


def simulate(
    scenario: Scenario,
    automaton: Automaton,
    directory: Path,
    name: str,
    *,
    picture: bool,
    stdout: TextIO,
    html: bool = False,
    limits: Limits | None = None,
) -> int:
    """Run a verified automaton on the scenario with re-synthesis, write the files; return the exit code.

    `limits` bound each re-synthesis (one stopped by a limit is refused, as an unrealizable one)."""
    from hindsight.backends.controller_files import write_controller
    from hindsight.backends.gr1_text import emit_gr1
    from hindsight.runtime.resynthesizer import Resynthesizer
    from hindsight.runtime.run import run as run_scenario
    from hindsight.runtime.run import trace_to_json

    compilation = scenario.compilation
    spec = compilation.spec
    hook = Resynthesizer(compilation, scenario.source, limits=limits)
    status = None
    if sys.stderr.isatty():  # a long run shows how far it is (hindsight/run_progress.py)
        from hindsight.run_progress import RunStatus

        status = RunStatus(name=name)
    try:
        trace = run_scenario(scenario, automaton, spec, resynthesize=hook, progress=status)
    finally:
        if status is not None:
            status.close()
    write_text(directory / f"{name}.trace.json", trace_to_json(trace))
    write_controller(automaton, spec, directory / name, json_only=True)
    done = [step for step in hook.steps if step.automaton is not None]
    for k, step in enumerate(done, start=1):
        assert step.compilation is not None and step.automaton is not None
        stem = f"{name}.step{k}"
        write_text(directory / f"{stem}.gr1", emit_gr1(step.compilation.spec))
        write_controller(step.automaton, step.compilation.spec, directory / stem, json_only=True)
    if picture:  # the PNG, and what it shows as data (NAME.picture.json, pinned by the goldens)
        from hindsight.runtime.picture import actions_along, draw_run, picture_to_json  # matplotlib: 0.4 s

        drawn = draw_run(
            scenario.world,
            scenario.hidden,
            trace,
            directory / f"{name}.png",
            variables=spec.variables,
            sensors=scenario.sensors,
            along=actions_along(spec),
        )
        write_text(directory / f"{name}.picture.json", picture_to_json(drawn))
    if html:  # the Studio's replay as one file (studio/export.py)
        from hindsight.studio.export import replay_html

        write_text(directory / f"{name}.html", replay_html(scenario, trace, hook.steps, name, automaton))
    from hindsight.runtime.progress import goal_texts, summary, summary_to_json

    done = [s for s in hook.steps if s.compilation is not None and s.automaton is not None]
    specs = [spec, *(s.compilation.spec for s in done if s.compilation is not None)]
    automata = [automaton, *(s.automaton for s in done if s.automaton is not None)]
    data = summary(trace, specs, goal_texts, automata)  # what Studio shows too (studio/replay.py)
    write_text(directory / f"{name}.summary.json", summary_to_json(data))
    _summarize(name, data, hook, stdout)
    return OK if trace.end == "duration" else STOPPED


def _realizes(automaton: Automaton, scenario: Scenario) -> bool:
    """Verify a given automaton against the scenario's mission; print its problems when it fails."""
    from hindsight.backends.verifier.verify import verify

    verdict = verify(automaton, scenario.compilation.spec)
    if verdict.ok:
        return True
    for problem in verdict.problems[:10]:
        print(problem, file=sys.stderr)
    print(
        f"hindsight run: {len(verdict.problems)} problems: the automaton does not realize the mission"
        f" {scenario.compilation.unit.source.path}; nothing was run",
        file=sys.stderr,
    )
    return False


def _summarize(name: str, data: Mapping[str, Any], hook: Resynthesizer, out: TextIO) -> None:
    """Print what happened: how long, how many moves, each discovery and re-synthesis, how it ended,
    and how often each goal was met (the run's summary data, `runtime.progress.summary`)."""
    from hindsight.runtime.progress import goal_texts

    print(
        f"{name}: {data['seconds']:g} simulated s, {data['states']} automaton states entered,"
        f" ended by {data['end']}",
        file=out,
    )
    for step in hook.steps:
        head = f"  {step.time:g} s: found {step.region} ({step.sensor})"
        if step.automaton is None or step.compilation is None:
            print(f"{head}: re-synthesis failed: {step.failure}", file=out)
            for line in (step.explanation or "").splitlines():  # the core and the play-out, in full
                print(f"    {line}" if line else "", file=out)
            continue
        print(f"{head}: re-synthesized, {len(step.automaton.states)} states; the goals now:", file=out)
        for number, goal in enumerate(goal_texts(step.compilation.spec)):
            print(f"    {number}. {goal}", file=out)
    if data["violations"]:
        print(f"  {data['violations']} environment-assumption violations (see the trace)", file=out)
    print("  goals met (times):", file=out)
    for goal in data["goals"]:
        times = f"    {goal['met']:4d}" if goal["met"] else "   never"
        # an `If C then visit R` met while C was false asked nothing of the robot
        vacuous = f" (and {goal['vacuous']} vacuously: its condition was false)" if goal["vacuous"] else ""
        print(f"{times}  {goal['text']}{vacuous}", file=out)
