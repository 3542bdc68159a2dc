"""Long `and`/`or` chains work at any length; deep nesting is a located too-deep error.

A chain longer than `walk.CHAIN_LIMIT` terms is built as a balanced tree (about log2(n) levels), so
every later pass and emitter stays shallow; shorter chains keep the left-nested shape the goldens pin.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from hindsight import backends
from hindsight.backends.synthesis import Verified, synthesize_verified
from hindsight.compiler import syntax as s
from hindsight.compiler import walk
from hindsight.compiler.diagnostics import CompileError, Diagnostics
from hindsight.compiler.parse import MAX_NESTING, parse
from hindsight.compiler.pipeline import compile_source
from hindsight.compiler.source import Source
from tests.in_process import Ran, hindsight

HEADER = "sensors: [alarm]\nactions: [siren, beep]\n---\n"


def _chain_spec(terms: int) -> str:
    """A safety, a condition and an assumption of `terms` terms each; past 2,000 only the safety."""
    if terms > 2000:
        return HEADER + f"Always {' or '.join(['siren'] * terms)}\nIf you are sensing alarm then do beep\n"
    return (
        HEADER
        + f"Always {' or '.join(['siren'] * terms)}\n"
        + f"If you are sensing {' and '.join(['alarm'] * terms)} then do beep\n"
        + f"Infinitely often {' or '.join(['alarm'] * terms)}\n"
    )


def _hindsight(*words: str) -> Ran:
    environment = {k: v for k, v in os.environ.items() if k != "HINDSIGHT_ROOT"}
    return hindsight(*words, env={**environment, "HINDSIGHT_DOT": "none"})


def _first_expr(text: str) -> s.Expr:
    spec = parse(Source("x.spec", HEADER + text + "\n"), Diagnostics())
    exprs = walk.body_exprs(spec.sentences[0].body)
    return exprs[-1]


def test_a_chain_up_to_the_limit_keeps_the_parsers_left_nested_shape() -> None:
    expr = _first_expr("Always " + " or ".join(f"x{i}" for i in range(walk.CHAIN_LIMIT)))
    assert walk.depth(expr) == walk.CHAIN_LIMIT  # Or(Or(...Or(x0, x1)...), x63): one level a term
    node = expr
    for index in reversed(range(1, walk.CHAIN_LIMIT)):
        assert isinstance(node, s.Or) and node.right == s.Name(f"x{index}")
        node = node.left
    assert node == s.Name("x0")


@pytest.mark.parametrize("terms", [walk.CHAIN_LIMIT + 1, 400, 2000, 20_000])
def test_a_longer_chain_is_balanced_with_its_terms_in_order(terms: int) -> None:
    expr = _first_expr("Always " + " and ".join(f"x{i}" for i in range(terms)))
    assert walk.depth(expr) <= terms.bit_length() + 1
    leaves = [node for node in walk.preorder(expr) if isinstance(node, s.Name)]
    assert [leaf.name for leaf in leaves] == [f"x{i}" for i in range(terms)]
    assert all(isinstance(node, s.And | s.Name) for node in walk.preorder(expr))


def test_do_x_and_do_y_chains_are_balanced_too() -> None:
    expr = _first_expr("Do " + " and do ".join(["siren"] * 500))
    assert walk.depth(expr) <= 10


@pytest.mark.parametrize("terms", [400, 2000, pytest.param(20_000, marks=pytest.mark.slow)])
def test_a_long_chain_compiles_and_goes_through_every_emitter_and_the_solver(terms: int) -> None:
    compilation = compile_source(Source("long.spec", _chain_spec(terms)))
    for name, (emit, _) in backends.TARGETS.items():
        assert emit(compilation.spec), name
    synthesis = synthesize_verified(compilation.spec, explain=False)
    assert isinstance(synthesis, Verified)


@pytest.mark.parametrize("terms", [400, 2000])
def test_compile_synth_on_a_long_chain_writes_every_file(tmp_path: Path, terms: int) -> None:
    spec = tmp_path / "long.spec"
    spec.write_text(_chain_spec(terms), encoding="utf-8")
    result = _hindsight("compile", str(spec), "-o", str(tmp_path / "out"), "--synth")
    assert result.returncode == 0, result.stderr[-2000:]
    written = sorted(p.name for p in (tmp_path / "out").iterdir())
    for suffix in (".gr1", ".slugsin", ".smv", ".ltl", ".explain.txt", ".explain.json", ".json", ".aut"):
        assert f"long{suffix}" in written, written


def test_a_long_chain_survives_the_slugsin_round_trip(tmp_path: Path) -> None:
    spec = tmp_path / "long.spec"
    spec.write_text(_chain_spec(2000), encoding="utf-8")
    result = _hindsight("compile", str(spec), "-o", str(tmp_path / "out"), "--check")
    assert result.returncode == 0, result.stderr[-2000:]
    again = _hindsight("synth", str(tmp_path / "out" / "long.slugsin"), "-o", str(tmp_path / "solved"))
    assert again.returncode == 0, again.stderr[-2000:]


@pytest.mark.parametrize(
    "sentence",
    [
        "Always " + "not " * 1200 + "siren",
        "Always " + "siren and (" * 300 + "siren" + ")" * 300,
        "Always " + "(siren or " * 300 + "siren" + ")" * 300,
    ],
    ids=["1200-nots", "300-right-nested-parentheses", "300-nested-groups"],
)
def test_deep_nesting_is_a_located_too_deep_error(sentence: str) -> None:
    with pytest.raises(CompileError) as raised:
        compile_source(Source("deep.spec", HEADER + sentence + "\n"))
    (error,) = [d for d in raised.value.diagnostics if d.severity == "error"]
    assert error.code == "too-deep" and f"at most {MAX_NESTING}" in error.message
    assert error.span.start == len(HEADER)


def test_nesting_within_the_limit_with_a_long_chain_compiles() -> None:
    nots = "not " * 150
    text = HEADER + f"Always {nots}(siren or " + " or ".join(["beep"] * 5000) + ")\n"
    compile_source(Source("ok.spec", text))
