"""What `hindsight synth FILE.slugsin` loads.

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

_PROBE = """
import contextlib, io, sys
from hindsight.cli import main
out, err = io.StringIO(), io.StringIO()
with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
    status = main(sys.argv[1:])
loaded = sorted(name for name, module in sys.modules.items() if module)
import json  # the probe's own report: loaded after the list was taken
print(json.dumps({"status": status, "out": out.getvalue(), "modules": loaded}))
"""


def test_names_agree_with_gr1_text() -> None:
    assert gr1.NAME == gr1_text.NAME
    assert frozenset(gr1_text.KEYWORDS) == gr1.TEXT_WORDS


def _modules_of_a_realizable_synth(path: Path) -> set[str]:
    """Run `synth PATH` in a fresh process and return the modules it loaded (it must say realizable)."""
    done = subprocess.run(
        [sys.executable, "-c", _PROBE, "synth", "--only-realizability", str(path)],
        capture_output=True,
        text=True,
        check=True,
        cwd=ROOT,
    )
    report = json.loads(done.stdout)
    assert (report["status"], report["out"]) == (0, "realizable\n")
    return set(report["modules"])


def test_synth_loads_no_emitter_or_diagnostics() -> None:
    loaded = _modules_of_a_realizable_synth(SMALL)
    assert "hindsight.backends.slugsin" in loaded and "hindsight.backends.solver" in loaded
    assert loaded.isdisjoint(NOT_ON_THE_SYNTH_PATH), sorted(loaded.intersection(NOT_ON_THE_SYNTH_PATH))
    assert "dd.cudd" in loaded
    assert "networkx" not in loaded  # dd loads without it (dd_modules.without_networkx)


def test_verify_of_a_rank_strategy_loads_dd_without_networkx(tmp_path: Path) -> None:
    from hindsight.cli import main

    assert main(["synth", str(SMALL), "-o", str(tmp_path), "--ranks"]) == 0
    done = subprocess.run(
        [sys.executable, "-c", _PROBE, "verify", str(tmp_path / "firefighting.ranks.json"), str(SMALL)],
        capture_output=True,
        text=True,
        check=True,
        cwd=ROOT,
    )
    report = json.loads(done.stdout)
    assert report["status"] == 0 and report["out"].startswith("ok: rank strategy"), report
    assert "dd.cudd" in report["modules"] and "networkx" not in report["modules"]


_THREADED = """
import sys, threading
started, stop = threading.Event(), threading.Event()
thread = threading.Thread(target=lambda: (started.set(), stop.wait()))
thread.start()
started.wait()
from hindsight.backends.solver import engine
stop.set()
thread.join()
import dd._utils
print("networkx" in sys.modules, dd._utils._nx is not None)
"""

_AFTER = """
import sys
from hindsight.backends.solver import engine
import dd._utils
before = "networkx" in sys.modules, dd._utils._nx is None
from hindsight.compiler.ltlmop.topology import synthetic_plan
plan = synthetic_plan(["a", "b", "c"], [("a", "b"), ("b", "c")])
print(before, "networkx" in sys.modules, sorted(plan or ()))
"""


def _run(probe: str) -> str:
    return subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=True, cwd=ROOT
    ).stdout.strip()


def test_dd_loads_networkx_as_usual_beside_another_thread() -> None:
    # a thread could be importing networkx while dd loads: nothing is hidden then
    assert _run(_THREADED) == "True True"


def test_networkx_is_importable_after_dd_loaded_without_it() -> None:
    assert _run(_AFTER) == "(False, True) True ['a', 'b', 'c']"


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


MISSION = ROOT / "specs" / "firefighting.spec"
# Loaded only when needed: LTLMoP's project reader for an LTLMoP .spec, multiprocessing where capi
# cannot reach CUDD, difflib for a misspelt name.
NOT_ON_THE_MISSION_PATH = ("hindsight.compiler.ltlmop.spec_file", "multiprocessing", "difflib")


def test_mission_synth_loads_no_ltlmop_reader() -> None:
    loaded = _modules_of_a_realizable_synth(MISSION)
    assert "hindsight.compiler.ltlmop.detect" in loaded
    assert loaded.isdisjoint(NOT_ON_THE_MISSION_PATH), sorted(loaded.intersection(NOT_ON_THE_MISSION_PATH))
