"""The command line: `hindsight compile | explain | synth | verify | run`, a thin layer over the pipeline.

In: argv. Out: files in the output directory, reports on stdout, diagnostics on stderr, and an exit
code (0 ok, 1 the spec is wrong or unrealizable, 2 usage, 3 a bug in Hindsight). Choices come from
`compiler.pipeline.PASS_NAMES` and `backends.TARGETS`; `synth`, `verify` and `run` come from their own
modules, imported only when that subcommand runs, so a missing or slow solver never breaks `compile`.
"""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import os
import shutil
import signal
import sys
import tempfile
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING, TextIO

import hindsight
from compiler.diagnostics import CompileError, Diagnostic, render_all

if TYPE_CHECKING:  # the pipeline (lark, shapely) is imported only by the commands that compile
    from compiler.pipeline import Compilation
from compiler.source import Source

OK, SPEC_ERROR, USAGE, INTERNAL = 0, 1, 2, 3
REPORT = "please report it, with the spec and this message, to the Hindsight maintainers"


@dataclass(frozen=True, slots=True)
class Plugin:
    """A subcommand that lives in its own module: `add_parser(subparsers)` and `run(args) -> int`."""

    name: str
    module: str
    summary: str


PLUGINS = (
    Plugin("synth", "hindsight.synth_command", "synthesize a controller (automaton .json .dot .aut)"),
    Plugin("verify", "hindsight.verify_command", "check a synthesized automaton against its spec"),
    Plugin("run", "hindsight.run_command", "simulate a mission on its scenario, re-synthesizing on the way"),
)


class Failure(Exception):
    """A run that ends with a message on stderr and an exit code, not a traceback."""

    def __init__(self, message: str, code: int = SPEC_ERROR) -> None:
        super().__init__(message)
        self.code = code


# ---------------------------------------------------------------- parser


def targets() -> dict[str, tuple[Callable[..., str], str]]:
    """Return the backend table: target name -> (emitter, file suffix)."""
    from backends import TARGETS

    return dict(TARGETS)


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """Return the argument parser; the plugin named `command` (if any) is imported to add its own."""
    parser = argparse.ArgumentParser(
        prog="hindsight",
        description="Compile structured-English robot missions to GR(1), synthesize and check controllers.",
    )
    parser.add_argument("--version", action="version", version=f"hindsight {hindsight.__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    names = ", ".join(targets())

    compile_ = commands.add_parser("compile", help="compile a spec and write every emitted file")
    compile_.add_argument("spec", metavar="SPEC", help="the mission, a .spec file")
    compile_.add_argument(
        "-o", "--output", metavar="DIR", help="output directory (default: build/<spec name>)"
    )
    compile_.add_argument(
        "--emit",
        metavar="TARGETS",
        type=_target_list,
        default=tuple(targets()),
        help=f"comma-separated targets to write (default: all of {names})",
    )
    compile_.add_argument(
        "--dump-after",
        metavar="PASS",
        type=_pass_name,
        help="print the program after this pass and write nothing (a pass of compiler/pipeline.py)",
    )
    compile_.add_argument(
        "--check", action="store_true", help="also check every pass and re-read the outputs"
    )
    compile_.add_argument("--synth", action="store_true", help="also synthesize the controller and draw it")
    compile_.set_defaults(run=run_compile)

    explain = commands.add_parser("explain", help="print each sentence beside the GR(1) it became")
    explain.add_argument("spec", metavar="SPEC", help="the mission, a .spec file")
    explain.add_argument("--json", action="store_true", help="print the report as JSON")
    explain.set_defaults(run=run_explain)

    for plugin in PLUGINS:
        if plugin.name == command:
            module = _plugin_module(plugin)
            module.add_parser(commands)
            commands.choices[plugin.name].set_defaults(run=module.run)
        elif plugin_available(plugin):
            # Listed in the help only; its real options are added when it is the command.
            commands.add_parser(plugin.name, help=plugin.summary, add_help=False)
    return parser


def _target_list(text: str) -> tuple[str, ...]:
    table = targets()
    chosen = tuple(dict.fromkeys(word.strip() for word in text.split(",") if word.strip()))
    unknown = [word for word in chosen if word not in table]
    if unknown or not chosen:
        raise argparse.ArgumentTypeError(
            f"unknown target {', '.join(map(repr, unknown)) or repr(text)}; choose from {', '.join(table)}"
        )
    return chosen


def plugin_available(plugin: Plugin) -> bool:
    try:
        return importlib.util.find_spec(plugin.module) is not None
    except ImportError:
        return False


def _plugin_module(plugin: Plugin) -> ModuleType:
    if not plugin_available(plugin):
        raise Failure(f"hindsight: error: '{plugin.name}' is not available in this installation", USAGE)
    return importlib.import_module(plugin.module)


def _command_word(argv: Sequence[str]) -> str | None:
    """Return the subcommand named in argv: its first word that is not an option."""
    return next((word for word in argv if not word.startswith("-")), None)


# ---------------------------------------------------------------- commands


def run_compile(args: argparse.Namespace) -> int:
    """Compile a spec; write its emitted files (and the automaton with --synth) atomically into DIR."""
    source = read_spec(args.spec)
    compilation = compile_or_fail(source, stop_after=args.dump_after)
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
    status = OK
    with staging(output) as stage:
        for target in args.emit:
            emit, suffix = table[target]
            (stage / f"{stem}{suffix}").write_text(emit(compilation.spec), encoding="utf-8")
        if args.synth:
            status = synthesize_into(compilation, stage)
    return status


def run_explain(args: argparse.Namespace) -> int:
    """Print the explanation report of a spec (text, or JSON with --json)."""
    compilation = compile_or_fail(read_spec(args.spec))
    emit, _ = targets()["explain-json" if args.json else "explain"]
    sys.stdout.write(emit(compilation.spec))
    return OK


def synthesize_into(compilation: Compilation, directory: Path) -> int:
    """Run the solver on a compiled spec, writing the automaton files; return the exit status."""
    plugin = next(p for p in PLUGINS if p.name == "synth")
    if not plugin_available(plugin):
        raise Failure("hindsight: error: --synth needs the solver (hindsight.synth_command), not installed")
    module = importlib.import_module(plugin.module)
    status: int = module.synthesize_to(compilation.spec, directory, compilation.unit.source.path)
    return status


# ---------------------------------------------------------------- helpers


def read_spec(path: str) -> Source:
    """Read a spec file, or fail with a one-line message."""
    try:
        return Source(path, Path(path).read_text(encoding="utf-8"))
    except OSError as error:
        raise Failure(f"hindsight: error: cannot read spec '{path}': {error.strerror or error}") from None
    except UnicodeDecodeError as error:
        raise Failure(f"hindsight: error: spec '{path}' is not UTF-8 text: {error.reason}") from None


def _pass_name(text: str) -> str:
    """Accept a pass name of the pipeline (imported here so `synth` and `verify` start fast)."""
    from compiler.pipeline import PASS_NAMES

    if text not in PASS_NAMES:
        raise argparse.ArgumentTypeError(f"invalid choice: '{text}' (choose from {', '.join(PASS_NAMES)})")
    return text


def compile_or_fail(source: Source, stop_after: str | None = None) -> Compilation:
    """Compile a source; render warnings to stderr, or every diagnostic and fail on an error."""
    try:
        from compiler.pipeline import compile_source

        compilation = compile_source(source, stop_after=stop_after)
    except CompileError as error:
        raise Failure(render_all(error.diagnostics).rstrip("\n")) from None
    report(compilation.diagnostics, sys.stderr)
    return compilation


def report(diagnostics: Sequence[Diagnostic], stream: TextIO) -> None:
    """Write rendered diagnostics (warnings of a successful run) to a stream."""
    if diagnostics:
        stream.write(render_all(diagnostics))


@contextmanager
def staging(output: Path) -> Iterator[Path]:
    """Yield a temporary directory next to `output`; its files move into place only if the block succeeds.

    A new output directory is the staging directory renamed (one atomic step). Into an existing one,
    each file moves with os.replace (atomic per file, on one file system) after every file was written;
    files of earlier runs that this run does not write stay, and nothing else in it is touched.
    """
    parent = output.absolute().parent
    parent.mkdir(parents=True, exist_ok=True)
    stage = Path(tempfile.mkdtemp(prefix=f".{output.name}.", suffix=".tmp", dir=parent))
    try:
        yield stage
        if not output.exists():
            umask = os.umask(0)
            os.umask(umask)
            stage.chmod(0o777 & ~umask)  # mkdtemp made it private
            os.replace(stage, output)
            return
        if not output.is_dir():
            raise Failure(f"hindsight: error: cannot write into '{output}': it is not a directory")
        for item in sorted(stage.iterdir()):
            if (output / item.name).is_dir():
                raise Failure(f"hindsight: error: cannot write '{output / item.name}': it is a directory")
        for item in sorted(stage.iterdir()):
            os.replace(item, output / item.name)
    finally:
        shutil.rmtree(stage, ignore_errors=True)


# ---------------------------------------------------------------- entry point


def _interrupt(signum: int, frame: object) -> None:
    """Turn SIGTERM into KeyboardInterrupt, so that staging directories are removed on the way out."""
    raise KeyboardInterrupt


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code."""
    words = list(sys.argv[1:] if argv is None else argv)
    if argv is None:  # a real command line, not a test: let `kill` clean up like Ctrl-C
        signal.signal(signal.SIGTERM, _interrupt)
    try:
        args = build_parser(_command_word(words)).parse_args(words)
        status: int | None = args.run(args)
        return OK if status is None else int(status)
    except Failure as failure:
        print(failure, file=sys.stderr)
        return failure.code
    except KeyboardInterrupt:
        print("hindsight: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # The reader of stdout went away (`hindsight explain x | head`): not our failure.
        sys.stderr.close()
        return OK
    except Exception as error:
        print(
            f"hindsight: internal error: {type(error).__name__}: {error}\nhindsight: {REPORT}",
            file=sys.stderr,
        )
        return INTERNAL
