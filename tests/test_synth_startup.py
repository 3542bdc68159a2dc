"""Start-up of `hindsight synth FILE.slugsin` (docs/solver.md, "Start-up").

Deciding a small .slugsin loads only what reading and solving need: not the text emitters (GR(1)
text, SMV, explain), not the diagnostics' renderer and error table, which load on an error or for
writing. The slugsin reader checks names against compiler/gr1.py's NAME and TEXT_WORDS, which must be
GR(1) text's own.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from hindsight.backends import gr1_text, slugsin
from hindsight.compiler import gr1

ROOT = Path(__file__).resolve().parent.parent
SMALL = ROOT / "golden" / "firefighting" / "firefighting.slugsin"
NOT_ON_THE_SYNTH_PATH = (
    "hindsight.backends.explain",
    "hindsight.backends.gr1_text",
    "hindsight.backends.smv",
    "hindsight.compiler.diagnostics",
    "hindsight.compiler.errorcodes",
    "hindsight.compiler.source",
    "hindsight.compiler.pipeline",
)

# argparse's default help formatter imports shutil (with bz2 and lzma) for the terminal's width;
# hindsight/cli.py's reads it without
NOT_LOADED_BY_THE_PARSER = ("shutil", "bz2", "lzma")
# dd.cudd's pure Python companions and what they import, and the standard library's modules that
# dataclasses and logging import for work a verdict never does: deferred to first use (engine.py,
# hindsight/cli.py; compiler/deferred_imports.py), so a stand-in may sit in sys.modules but its code
# has not run.
DEFERRED_ON_THE_SYNTH_PATH = (
    "dd._copy",  # json, shelve
    "dd._parser",  # astutils, ply
    "dd.autoref",
    "dd.bdd",
    "astutils",
    "ply",
    "json",
    "shelve",
    "pprint",
    "shlex",
    "textwrap",
    "traceback",
    "copy",
)

_PROBE = """
import contextlib, io, sys
from hindsight.cli import main
from hindsight.compiler.deferred_imports import is_deferred
out, err = io.StringIO(), io.StringIO()
with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
    status = main(["synth", "--only-realizability", sys.argv[1]])
loaded = sorted(name for name, module in sys.modules.items() if module and not is_deferred(module))
import json  # the probe's own report: loaded after the list was taken
print(json.dumps({"status": status, "out": out.getvalue(), "modules": loaded}))
"""


def test_names_agree_with_gr1_text() -> None:
    assert gr1.NAME == gr1_text.NAME
    assert frozenset(gr1_text.KEYWORDS) == gr1.TEXT_WORDS


def test_synth_loads_no_emitter_or_diagnostics() -> None:
    done = subprocess.run(
        [sys.executable, "-c", _PROBE, str(SMALL)], capture_output=True, text=True, check=True, cwd=ROOT
    )
    report = json.loads(done.stdout)
    assert (report["status"], report["out"]) == (0, "realizable\n")
    loaded = set(report["modules"])
    assert "hindsight.backends.slugsin" in loaded and "hindsight.backends.solver" in loaded
    assert loaded.isdisjoint(NOT_ON_THE_SYNTH_PATH), sorted(loaded.intersection(NOT_ON_THE_SYNTH_PATH))
    assert "dd.cudd" in loaded and "logging" in loaded and "dataclasses" in loaded
    assert loaded.isdisjoint(NOT_LOADED_BY_THE_PARSER), sorted(loaded.intersection(NOT_LOADED_BY_THE_PARSER))
    deferred_but_loaded = sorted(loaded.intersection(DEFERRED_ON_THE_SYNTH_PATH))
    assert not deferred_but_loaded, deferred_but_loaded


_AFTER = """
import contextlib, io, sys
from hindsight.cli import main
with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
    main(["synth", "--only-realizability", sys.argv[1]])
import dd.autoref, dd.cudd, pickle, traceback
manager = dd.cudd.BDD()
manager.declare("x", "y")
u = manager.add_expr(r"x /\\ ~ y")  # dd._parser: astutils and ply
other = dd.autoref.BDD()
other.declare("x", "y")
copied = manager.copy(u, other)  # dd._copy
pairs = [(a, b) for a in (False, True) for b in (False, True)]
models = [(a, b) for a, b in pairs if other.let({"x": a, "y": b}, copied) == other.true]
either = other.add_expr(r"x \\/ y")
print(models, other.count(either, nvars=2), manager.to_expr(u) == other.to_expr(copied))
print(pickle.loads(pickle.dumps([1, 2])), "".join(traceback.format_stack(limit=1)).count("File"))
"""


def test_what_synth_defers_works_when_used() -> None:
    """After a verdict, dd's parser, its pure Python BDDs, copying, pickle and traceback all load and work."""
    done = subprocess.run(
        [sys.executable, "-c", _AFTER, str(SMALL)], capture_output=True, text=True, check=True, cwd=ROOT
    )
    assert done.stdout.splitlines() == ["[(True, False)] 3 True", "[1, 2] 1"]


def test_errors_still_render_with_code_and_caret() -> None:
    text = "[INPUT]\nx\n[OUTPUT]\ny\n[SYS_TRANS]\n& x z\n"
    try:
        slugsin.read_slugsin(text, "bad.slugsin")
    except slugsin.SlugsinError as error:
        rendered = str(error)
        assert error.code.code in rendered and "bad.slugsin:6:" in rendered and "^" in rendered
        assert "unknown variable" in rendered
    else:
        raise AssertionError("an unknown variable was accepted")
    try:
        slugsin.read_slugsin("[INPUT]\ntrue\n[OUTPUT]\ny\n", "words.slugsin")
    except slugsin.SlugsinError as error:
        assert "a word of Hindsight's GR(1) text" in str(error)
    else:
        raise AssertionError("a reserved word was accepted as a name")


def test_the_real_command_line_writes_the_same_files(tmp_path: Path) -> None:
    """`hindsight` freezes the garbage collector before the process ends; nothing it writes may change."""
    outputs = []
    for entry in ("sys.exit(main())", "sys.exit(main(sys.argv[1:]))"):  # the real one, and a caller's
        out = tmp_path / str(len(outputs))
        code = f"import sys; from hindsight.cli import main; {entry}"
        done = subprocess.run(
            [sys.executable, "-c", code, "synth", str(SMALL), "-o", str(out), "--json-slugs"],
            capture_output=True,
            text=True,
            cwd=ROOT,
        )
        files = {path.name: path.read_bytes() for path in sorted(out.iterdir())}
        outputs.append((done.returncode, done.stdout, files))
    assert outputs[0] == outputs[1]
    assert outputs[0][0] == 0 and {".json", ".aut", ".dot"} <= {Path(name).suffix for name in outputs[0][2]}
