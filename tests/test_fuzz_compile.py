"""Fuzzing the compiler: mutated sentences, headers and maps either compile or fail with diagnostics.

Inputs are mutations of the bundled specs (words deleted, duplicated, swapped or replaced by keywords,
unicode, very long lines, a missing or garbage header) and of maps (random, overlapping and degenerate
polygons, bad YAML). The only acceptable outcomes of `compile_source` are a compilation whose text
backends all emit, or a `CompileError` whose diagnostics render; any other exception is a bug.
About 200 examples run in `make test`; under `make fuzz` these strategies feed the campaign of
tests/fuzz_readers.py (tests/test_fuzz_campaign.py), which counts what it tries.
"""

from __future__ import annotations

import re
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hindsight.backends import TARGETS
from hindsight.compiler.diagnostics import CompileError, render_all
from hindsight.compiler.names import RESERVED
from hindsight.compiler.pipeline import compile_source
from hindsight.compiler.source import Source
from tests.golden_update import REPO, spec_paths

SPECS = [REPO / spec for spec in spec_paths() if "/errors/" not in spec]
MAPS = {path.name: path.read_text(encoding="utf-8") for path in sorted((REPO / "specs/maps").glob("*.yaml"))}
HEADERS = []
SENTENCES = []
for _path in SPECS:
    _header, _, _body = _path.read_text(encoding="utf-8").partition("\n---\n")
    HEADERS.append(re.sub(r"(?m)^map: .*$", "map: world.map.yaml", _header))
    SENTENCES.extend(
        line for line in _body.splitlines() if line.strip() and not line.lstrip().startswith("#")
    )
KEYWORDS = [*sorted(RESERVED), ",", "(", ")", ".", "!", "&", "|", "->", "<->", "---", "#", ":", "'"]
NAMES = sorted({word for text in SENTENCES for word in re.findall(r"[A-Za-z_]\w*", text)})

QUICK = settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])

# ---------------------------------------------------------------- sentences

words = st.one_of(
    st.sampled_from(KEYWORDS),
    st.sampled_from(NAMES),
    st.text(min_size=1, max_size=12),
    st.sampled_from(["kitchén", "ünïcode", "日本語", "\u200b", "\t", "\x00", "\ufeff", "𝔸"]),
)


@st.composite
def mutated_sentence(draw: st.DrawFn) -> str:
    """Return a bundled sentence with a few words deleted, duplicated, swapped or replaced."""
    tokens = draw(st.sampled_from(SENTENCES)).split()
    for _ in range(draw(st.integers(0, 3))):
        if not tokens:
            break
        where = draw(st.integers(0, len(tokens) - 1))
        match draw(st.sampled_from(["delete", "duplicate", "swap", "replace", "insert"])):
            case "delete":
                del tokens[where]
            case "duplicate":
                tokens.insert(where, tokens[where])
            case "swap":
                other = draw(st.integers(0, len(tokens) - 1))
                tokens[where], tokens[other] = tokens[other], tokens[where]
            case "replace":
                tokens[where] = draw(words)
            case "insert":
                tokens.insert(where, draw(words))
    sentence = " ".join(tokens)
    if draw(st.integers(0, 19)) == 0:  # now and then a very long line
        sentence = " and ".join([sentence] * draw(st.integers(20, 200)))
    return sentence


sentences = st.lists(
    st.one_of(mutated_sentence(), st.text(max_size=40), st.sampled_from(SENTENCES)), min_size=0, max_size=12
)

# ---------------------------------------------------------------- headers


@st.composite
def header(draw: st.DrawFn) -> str | None:
    """Return a bundled header, one with a line dropped or garbled, garbage, or None (no header)."""
    text = draw(st.sampled_from(HEADERS))
    match draw(st.sampled_from(["keep", "keep", "drop-line", "garble", "garbage", "missing"])):
        case "keep":
            return text
        case "drop-line":
            lines = text.splitlines()
            del lines[draw(st.integers(0, len(lines) - 1))]
            return "\n".join(lines)
        case "garble":
            lines = text.splitlines()
            where = draw(st.integers(0, len(lines) - 1))
            lines[where] = draw(st.sampled_from(["{", "[", "- x", "map: [", "sensors: {a: [}", ": :", "\t"]))
            lines[where] += draw(st.text(max_size=10))
            return "\n".join(lines)
        case "garbage":
            return draw(st.text(max_size=80))
        case _:
            return None


# ---------------------------------------------------------------- maps

coordinate = st.one_of(
    st.integers(-3, 12),
    st.floats(allow_nan=True, allow_infinity=True, width=32),
    st.sampled_from(["x", "1e400", "null", "[]"]),
)


@st.composite
def polygon(draw: st.DrawFn) -> list[list[object]]:
    """Return a list of points: a random square on a grid (often overlapping), or any few points."""
    if draw(st.booleans()):
        x, y, size = draw(st.integers(0, 6)), draw(st.integers(0, 6)), draw(st.integers(1, 3))
        return [[x, y], [x + size, y], [x + size, y + size], [x, y + size]]
    return [[draw(coordinate), draw(coordinate)] for _ in range(draw(st.integers(0, 6)))]


region_names = st.one_of(
    st.sampled_from(NAMES), st.sampled_from(["r0", "r1", "not", "living room", "", "1x"])
)


@st.composite
def world(draw: st.DrawFn) -> str:
    """Return map text: a bundled map, random regions, or broken YAML."""
    match draw(st.sampled_from(["bundled", "bundled", "random", "random", "garbage"])):
        case "bundled":
            return draw(st.sampled_from(sorted(MAPS.values())))
        case "random":
            regions = draw(st.lists(st.tuples(region_names, polygon()), max_size=6))
            lines = ["regions:"] + [f"  - name: {name}\n    points: {points}" for name, points in regions]
            if draw(st.booleans()):
                lines += ["obstacles:", f"  - name: block\n    points: {draw(polygon())}"]
            return "\n".join(lines) + "\n"
        case _:
            return draw(st.one_of(st.text(max_size=80), st.just("regions: [[["), st.just("- a\n b: c")))


@st.composite
def spec_text(draw: st.DrawFn) -> str:
    top = draw(header())
    body = "\n".join(draw(sentences)) + "\n"
    return body if top is None else f"{top}\n---\n{body}"


def compile_and_render(text: str, map_text: str) -> None:
    """Compile; a compilation must emit every target, a CompileError must render."""

    def read(path: Path) -> str:
        if path.name == "world.map.yaml":
            return map_text
        raise FileNotFoundError(2, "No such file or directory", str(path))

    try:
        compilation = compile_source(Source("fuzz/mission.spec", text), read)
    except CompileError as error:
        assert error.diagnostics, "a CompileError carries its diagnostics"
        rendered = render_all(error.diagnostics)
        assert "error" in rendered
        return
    render_all(compilation.diagnostics)
    for emit, _ in TARGETS.values():
        emit(compilation.spec)


def test_bundled_sentences_were_found() -> None:
    assert len(SENTENCES) > 20 and HEADERS and MAPS


@QUICK
@given(spec_text(), world())
def test_mutated_specs_compile_or_fail_cleanly(text: str, map_text: str) -> None:
    compile_and_render(text, map_text)
