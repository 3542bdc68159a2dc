"""The two readers on mangled input: they return a spec or raise their own error, never anything else."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hindsight.backends.gr1_text import ReadError, emit_gr1, parse_formula, read_gr1
from hindsight.backends.slugsin import SlugsinError, emit_slugsin, read_slugsin
from hindsight.compiler import gr1
from tests.test_backend_gr1_text import formulas
from tests.test_backend_spec import ROOT, small_spec

GR1_TEXT = emit_gr1(small_spec())
SLUGSIN_TEXTS = [emit_slugsin(small_spec())] + [
    (ROOT / "bench" / "slugs" / name).read_text()
    for name in ("firefighting.slugsin", "factory_assembly_5x4_1_0errors.slugsin")
]
PIECES = [
    "&",
    "|",
    "!",
    "^",
    "$",
    "?",
    "0",
    "1",
    "2",
    "x'",
    "bit0",
    "fire'",
    "[",
    "]",
    "[SYS_TRANS]",
    "\n",
    " ",
]
GR1_PIECES = ["&", "|", "!", "->", "<->", "(", ")", "'", "next", "#", ":", "[", "]", "\n", " ", "\\", "fire"]


def mangle(text: str, pieces: list[str]) -> st.SearchStrategy[str]:
    """Return texts made from `text` by a few deletions and insertions of meaningful pieces."""
    edit = st.tuples(st.integers(0, len(text)), st.integers(0, 6), st.sampled_from(["", *pieces]))

    def apply(edits: list[tuple[int, int, str]]) -> str:
        result = text
        for position, deleted, inserted in edits:
            position = min(position, len(result))
            result = result[:position] + inserted + result[position + deleted :]
        return result

    return st.lists(edit, min_size=1, max_size=4).map(apply)


def read_or_fail_cleanly_gr1(text: str) -> None:
    try:
        spec = read_gr1(text, "m.gr1")
    except ReadError as error:
        assert str(error).startswith("m.gr1:")
        return
    assert isinstance(spec, gr1.Spec)


def read_or_fail_cleanly_slugsin(text: str) -> None:
    try:
        spec = read_slugsin(text, "m.slugsin")
    except SlugsinError as error:
        assert str(error).startswith("m.slugsin:")
        return
    assert isinstance(spec, gr1.Spec)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mangle(GR1_TEXT, GR1_PIECES))
def test_read_gr1_on_mangled_text(text: str) -> None:
    read_or_fail_cleanly_gr1(text)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(SLUGSIN_TEXTS).flatmap(lambda text: mangle(text, PIECES)))
def test_read_slugsin_on_mangled_text(text: str) -> None:
    read_or_fail_cleanly_slugsin(text)


@pytest.mark.fuzz
@settings(max_examples=5000, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mangle(GR1_TEXT, GR1_PIECES))
def test_fuzz_read_gr1_on_mangled_text(text: str) -> None:
    read_or_fail_cleanly_gr1(text)


@pytest.mark.fuzz
@settings(max_examples=5000, deadline=None)
@given(formulas())
def test_fuzz_show_then_parse_is_the_identity(formula: gr1.Formula) -> None:
    assert parse_formula(gr1.show(formula)) == formula
