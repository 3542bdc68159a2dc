"""The fuzz campaign: every reader of Hindsight, fed by hypothesis, and a tally of what it tried.

Each `Reader` pairs a hypothesis strategy (mutations of the bundled files, and random text) with a
check that reads one input the way the command line does. A check returns "read" or "refused"; it
raises `Unlocated` when a refusal does not say where (line and column, or for an automaton the line,
the state or the key), and anything else it raises is a traceback a user would have seen. `campaign`
runs one reader for a number of inputs without stopping at the first problem: it counts the inputs
tried and keeps the first few distinct problems with the input that showed them.

The readers: spec sentences, spec headers, maps (all through `compile_source`, as `compile` does),
scenarios (`read_scenario`), slugsin (`read_slugsin`), automata as JSON (`read_automaton_json`) and as
.aut (`read_aut`), LTLMoP .spec and .regions (`import_project`), and the command line
(tests/test_cli_fuzz.py's random command lines). tests/test_fuzz_campaign.py runs a quick slice in
`make test` and the 100,000-input campaign under `make fuzz`.
"""

from __future__ import annotations

import json
import re
import traceback
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

from hindsight.backends.automaton_aut import emit_aut, read_aut
from hindsight.backends.automaton_json import AutomatonFormatError, emit_automaton_json, read_automaton_json
from hindsight.backends.slugsin import SlugsinError, emit_slugsin, read_slugsin
from hindsight.compiler.diagnostics import CompileError, Diagnostic, Diagnostics, render_all
from hindsight.compiler.ltlmop.importer import import_project
from hindsight.compiler.pipeline import compile_source
from hindsight.compiler.source import Source
from hindsight.runtime.scenario import read_scenario
from tests.golden_update import REPO, spec_paths
from tests.test_backend_readers_fuzz import PIECES as SLUGSIN_PIECES
from tests.test_backend_readers_fuzz import mangle
from tests.test_fuzz_compile import header, sentences, world

Outcome = Literal["read", "refused"]
TEXT_TARGETS = ("gr1", "slugsin", "smv", "ltl")


class Unlocated(Exception):
    """A refusal that does not say where in the input the problem is."""


# ---------------------------------------------------------------- the bundled inputs


@dataclass(frozen=True, slots=True)
class Mission:
    path: str
    header: str
    body: str
    map_name: str | None
    map_text: str | None

    def __repr__(self) -> str:  # hypothesis prints inputs: the path says which mission
        return f"Mission({self.path!r})"


def _missions() -> list[Mission]:
    found = []
    for name in spec_paths():
        if "/errors/" in name:
            continue
        path = REPO / name
        top, _, body = path.read_text(encoding="utf-8").partition("\n---\n")
        declared = re.search(r"(?m)^map: *(\S+)", top)
        map_text = None
        if declared is not None:
            map_text = (path.parent / declared[1]).read_text(encoding="utf-8")
        found.append(Mission(name, top, body, declared[1] if declared else None, map_text))
    return found


MISSIONS = _missions()
SCENARIOS = [p.read_text(encoding="utf-8") for p in sorted((REPO / "specs").rglob("*.scenario.yaml"))]
LTLMOP = sorted((REPO / "specs" / "ltlmop").glob("*/*.spec"))
LTLMOP = [p for p in LTLMOP if "errors" not in p.parts and p.with_suffix(".regions").exists()]


def _automaton_texts() -> tuple[list[str], list[tuple[str, tuple[str, ...]]]]:
    """Synthesize two small bundled specs once; return their JSON and .aut texts (with the inputs)."""
    from hindsight.backends.synthesis import synthesize_verified

    jsons, auts = [], []
    for name in ("specs/firefighting.spec", "specs/table-5.1/type2_at_least_once.spec"):
        path = REPO / name
        spec = compile_source(Source(str(path), path.read_text(encoding="utf-8"))).spec
        result = synthesize_verified(spec, strategy=True, explain=False)
        automaton = getattr(result, "automaton", None)
        if automaton is None:
            continue
        jsons.append(emit_automaton_json(automaton, spec))
        auts.append((emit_aut(automaton), automaton.inputs))
    return jsons, auts


# ---------------------------------------------------------------- checks


def _located(diagnostics: tuple[Diagnostic, ...] | list[Diagnostic], what: str) -> None:
    """Every error must point into a file; rendering must work."""
    render_all(diagnostics)
    for item in diagnostics:
        if item.severity == "error" and (item.source is None or item.span is None):
            raise Unlocated(f"{what}: [{item.code}] {item.message}")


def _compile(text: str, files: dict[str, str], path: str) -> Outcome:
    base = (REPO / path).parent

    def read(target: Path) -> str:
        for name, content in files.items():
            if target == base / name:
                return content
        raise FileNotFoundError(2, "No such file or directory", str(target))

    try:
        compilation = compile_source(Source(str(REPO / path), text), read)
    except CompileError as error:
        if not any(item.severity == "error" for item in error.diagnostics):
            raise AssertionError("a CompileError without an error") from None
        _located(error.diagnostics, "compile")
        return "refused"
    _located(compilation.diagnostics, "compile")
    from hindsight.backends import TARGETS

    for target in TEXT_TARGETS:  # the explain targets solve games: that is the solver's fuzzing, not ours
        TARGETS[target][0](compilation.spec)
    read_slugsin(emit_slugsin(compilation.spec), "again.slugsin")  # what we write, we read
    return "read"


def _mission_files(mission: Mission, map_text: str | None = None) -> dict[str, str]:
    if mission.map_name is None or mission.map_text is None:
        return {}
    return {mission.map_name: map_text if map_text is not None else mission.map_text}


def check_sentences(case: tuple[Mission, list[str]]) -> Outcome:
    mission, lines = case
    return _compile(
        f"{mission.header}\n---\n" + "\n".join(lines) + "\n", _mission_files(mission), mission.path
    )


def check_header(case: tuple[Mission, str | None]) -> Outcome:
    mission, top = case
    text = mission.body if top is None else f"{top}\n---\n{mission.body}"
    files = {"world.map.yaml": mission.map_text or "regions: []\n", **_mission_files(mission)}
    return _compile(text, files, mission.path)


def check_map(case: tuple[Mission, str]) -> Outcome:
    mission, map_text = case
    top = re.sub(r"(?m)^map: .*$", "map: world.map.yaml", mission.header)
    if "map:" not in top:
        top = "map: world.map.yaml\n" + top
    return _compile(f"{top}\n---\n{mission.body}", {"world.map.yaml": map_text}, mission.path)


def check_scenario(text: str) -> Outcome:
    diagnostics = Diagnostics()
    data = read_scenario(Source("fuzz/x.scenario.yaml", text), diagnostics)
    _located(diagnostics.items, "scenario")
    return "refused" if data is None or diagnostics.has_errors else "read"


def check_slugsin(text: str) -> Outcome:
    try:
        read_slugsin(text, "fuzz/x.slugsin")
    except SlugsinError as error:
        source = error.source
        if source is None or not 1 <= error.line <= source.line_count or error.column < 1:
            raise Unlocated(f"slugsin: {error.args[0]}") from None
        str(error)  # renders
        return "refused"
    return "read"


_AUTOMATON_WHERE = re.compile(
    r"line \d+|column \d+|state \d+|initial state|not a hindsight|unsupported version|semantics|"
    r"nested more than|not a JSON object|inputs not among|KeyError\('[a-z_]+'\)|'[a-z_]+' (?:is|must)"
)


def _automaton_refusal(error: AutomatonFormatError, what: str) -> Outcome:
    message = str(error)
    if not message or _AUTOMATON_WHERE.search(message) is None:
        raise Unlocated(f"{what}: {message}")
    return "refused"


def check_json(text: str) -> Outcome:
    try:
        read_automaton_json(text)
    except AutomatonFormatError as error:
        return _automaton_refusal(error, "json")
    return "read"


def check_aut(case: tuple[str, tuple[str, ...]]) -> Outcome:
    text, inputs = case
    try:
        read_aut(text, inputs)
    except AutomatonFormatError as error:
        return _automaton_refusal(error, "aut")
    return "read"


def _import(spec_text: str, regions_text: str, project: Path) -> Outcome:
    relative = project.relative_to(REPO)

    def read(path: Path) -> str:
        if path.name.endswith(".regions"):
            return regions_text
        raise FileNotFoundError(2, "No such file or directory", str(path))

    diagnostics = Diagnostics()
    imported = import_project(Source(str(relative), spec_text), read, diagnostics, map_name="x.map.yaml")
    _located(diagnostics.items, "ltlmop")
    return "refused" if imported is None else "read"


def check_ltlmop_spec(case: tuple[Path, str]) -> Outcome:
    project, text = case
    return _import(text, project.with_suffix(".regions").read_text(encoding="utf-8"), project)


def check_ltlmop_regions(case: tuple[Path, str]) -> Outcome:
    project, text = case
    return _import(project.read_text(encoding="utf-8"), text, project)


# ---------------------------------------------------------------- strategies

_JUNK = st.text(st.characters(codec="utf-8", exclude_categories=("Cs",)), max_size=60)
missions = st.sampled_from(MISSIONS)
compiled_missions = st.sampled_from([m for m in MISSIONS if m.map_text is not None])

SCENARIO_PIECES = [
    ":", "- ", "{", "}", "[", "]", ",", "\n", "  ", "#", "spec:", "start:", "duration:", "dt:", "-1", "1e9",
    "nan", "true", "null", "events:", "hidden:", "at:", "for:", "sensor:", "value:", "&a", "*a", "!!python",
    "\t", "'", '"', "porch", "kitchen",
]  # fmt: skip
JSON_PIECES = [
    '"',
    "{",
    "}",
    "[",
    "]",
    ",",
    ":",
    "0",
    "1",
    "-1",
    "true",
    "null",
    '"states"',
    '"id"',
    "1e999",
    "\\u0000",
]
AUT_PIECES = [
    "State ",
    " with rank ",
    "->",
    "<",
    ">",
    ":",
    ",",
    "0",
    "1",
    "2",
    "\n",
    "\t",
    "With successors : ",
    "(",
    ")",
]
LTLMOP_PIECES = [
    "========", " SETTINGS ", " SPECIFICATION ", "Spec:", "RegionFile:", "Sensors:", "Actions:", "Customs:",
    ":", ",", "#", "\n", "\t", " ", "1", "0", "if", "then", "visit", "go to", "always", "and", "not",
    "CompileOptions:", "convexify: True", "parser: slurp", "parser: ltl", "[]<>", "->", "(",
]  # fmt: skip
REGIONS_PIECES = [
    "Regions:", "Transitions:", "Obstacles:", "\t", "\n", "rect", "poly", "0", "-1", "1e308", "nan", "{", "}",
    "[", "]", '"', ",", ":", '"position"', '"points"', '"name"', "boundary", "r1",
]  # fmt: skip


def _slugsin_texts() -> list[str]:
    from tests.test_backend_spec import small_spec

    bench = sorted((REPO / "bench" / "slugs").glob("*.slugsin"))
    small = [p for p in bench if p.stat().st_size < 20_000][:6]
    return [emit_slugsin(small_spec())] + [p.read_text(encoding="utf-8") for p in small]


SLUGSIN_TEXTS = _slugsin_texts()
_tokens = st.sampled_from(
    ["&", "|", "!", "^", "$", "?", "0", "1", "2", "a", "b'", "a'", "c", "[INPUT]", "[OUTPUT]", "[SYS_TRANS]",
     "[ENV_INIT]", "[SYS_LIVENESS]", "#", "\n", "x:0...3", "q@0.0.3", "\u200b"]
)  # fmt: skip


def _lazy(build: Callable[[], st.SearchStrategy[Any]]) -> st.SearchStrategy[Any]:
    return st.deferred(build)


_AUTOMATA: dict[str, Any] = {}


def _automata() -> tuple[list[str], list[tuple[str, tuple[str, ...]]]]:
    if not _AUTOMATA:
        _AUTOMATA["texts"] = _automaton_texts()
    texts: tuple[list[str], list[tuple[str, tuple[str, ...]]]] = _AUTOMATA["texts"]
    return texts


def _json_values() -> st.SearchStrategy[Any]:
    scalars = st.one_of(st.none(), st.booleans(), st.integers(-3, 5), st.floats(), st.text(max_size=8))
    keys = [
        "format",
        "version",
        "states",
        "id",
        "values",
        "goal",
        "successors",
        "initial",
        "inputs",
        "outputs",
    ]
    return st.recursive(scalars, lambda inner: st.lists(inner, max_size=4) | st.dictionaries(
        st.sampled_from([*keys, "semantics", "x"]), inner, max_size=5), max_leaves=20)  # fmt: skip


def _json_strategy() -> st.SearchStrategy[str]:
    texts, _ = _automata()
    return st.one_of(
        st.sampled_from(texts).flatmap(lambda text: mangle(text, JSON_PIECES)),
        _json_values().map(json.dumps),
        _JUNK,
    )


def _aut_strategy() -> st.SearchStrategy[tuple[str, tuple[str, ...]]]:
    _, auts = _automata()
    return st.sampled_from(auts).flatmap(
        lambda pair: st.tuples(st.one_of(mangle(pair[0], AUT_PIECES), _JUNK), st.just(pair[1]))
    )


def _ltlmop_strategy(kind: Literal["spec", "regions"]) -> st.SearchStrategy[tuple[Path, str]]:
    pieces = LTLMOP_PIECES if kind == "spec" else REGIONS_PIECES

    def texts(project: Path) -> st.SearchStrategy[tuple[Path, str]]:
        path = project if kind == "spec" else project.with_suffix(".regions")
        text = path.read_text(encoding="utf-8")
        return st.tuples(st.just(project), st.one_of(mangle(text, pieces), mangle(text, pieces), _JUNK))

    return st.sampled_from(LTLMOP).flatmap(texts)


# ---------------------------------------------------------------- the readers


@dataclass(frozen=True, slots=True)
class Reader:
    name: str
    inputs: st.SearchStrategy[Any]
    check: Callable[[Any], Outcome]


READERS: dict[str, Reader] = {
    reader.name: reader
    for reader in (
        Reader("spec sentences", st.tuples(missions, sentences), check_sentences),
        Reader("spec headers", st.tuples(missions, header()), check_header),
        Reader("maps", st.tuples(compiled_missions, world()), check_map),
        Reader(
            "scenarios",
            st.one_of(st.sampled_from(SCENARIOS).flatmap(lambda t: mangle(t, SCENARIO_PIECES)), _JUNK),
            check_scenario,
        ),
        Reader(
            "slugsin",
            st.one_of(
                st.sampled_from(SLUGSIN_TEXTS).flatmap(lambda t: mangle(t, SLUGSIN_PIECES)),
                st.lists(_tokens, max_size=30).map(" ".join),
                _JUNK,
            ),
            check_slugsin,
        ),
        Reader("automata (JSON)", _lazy(_json_strategy), check_json),
        Reader("automata (.aut)", _lazy(_aut_strategy), check_aut),
        Reader("LTLMoP .spec", _lazy(lambda: _ltlmop_strategy("spec")), check_ltlmop_spec),
        Reader("LTLMoP .regions", _lazy(lambda: _ltlmop_strategy("regions")), check_ltlmop_regions),
    )
}


# ---------------------------------------------------------------- running one reader


@dataclass
class Tally:
    """What one reader's run tried, and the first problems it met (each with its input)."""

    name: str
    tried: int = 0
    refused: int = 0
    problems: dict[str, str] = field(default_factory=dict)  # kind -> first input and what happened

    def note(self, kind: str, value: object, detail: str) -> None:
        if kind not in self.problems and len(self.problems) < 12:
            self.problems[kind] = f"{detail}\n  input: {value!r}"[:3000]


def campaign(
    reader: Reader, examples: int, check: Callable[[Any], Outcome] | None = None, *, derandomize: bool = False
) -> Tally:
    """Feed `examples` hypothesis inputs to a reader; count them; keep going past problems.

    `derandomize`: the same inputs on every run (the quick slice of `make test` must not flicker)."""
    tally = Tally(reader.name)
    run = check or reader.check

    @settings(
        max_examples=examples,
        deadline=None,
        database=None,
        derandomize=derandomize,
        phases=[Phase.generate],  # no shrinking: every input counts, problems are kept with their input
        suppress_health_check=list(HealthCheck),
    )
    @given(reader.inputs)
    def feed(value: Any) -> None:
        tally.tried += 1
        try:
            if run(value) == "refused":
                tally.refused += 1
        except Unlocated as error:
            tally.note(f"unlocated: {str(error)[:80]}", value, f"an error that does not say where: {error}")
        except Exception as error:  # a traceback a user would see: that is the finding
            where = traceback.extract_tb(error.__traceback__)[-1]
            kind = f"{type(error).__name__} at {Path(where.filename).name}:{where.lineno}"
            tally.note(kind, value, f"{type(error).__name__}: {error}\n  at {where.filename}:{where.lineno}")

    feed()
    return tally
