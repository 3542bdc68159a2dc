"""encode_regions: binary codes, topology, valid encoding, stay there, one-hot, and their meaning."""

from __future__ import annotations

import itertools
from collections.abc import Iterator, Mapping
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hindsight.compiler import gr1, lowered
from hindsight.compiler.diagnostics import Diagnostics
from hindsight.compiler.gr1 import And, Formula, Iff, Implies, Next, Not, Or, Provenance, Var, Variable
from hindsight.compiler.lowered import Conjunct, Spec, Stay
from hindsight.compiler.map_reader import load_map
from hindsight.compiler.maps import Map, Region, build_map
from hindsight.compiler.passes.encode_regions import binary_code, bit_count, encode_regions
from hindsight.compiler.source import Source, Span

MAPS = Path(__file__).resolve().parent.parent / "specs" / "maps"


def strip(n: int, names: tuple[str, ...] = ()) -> Map:
    """Return a map of n unit squares in a row (each adjacent to the next), named names or r0..."""
    names = names or tuple(f"r{i}" for i in range(n))
    square = ((0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0))
    regions = [Region(name, tuple((x + i, y) for x, y in square), Span(0, 0)) for i, name in enumerate(names)]
    return build_map(Source("strip.map.yaml", ""), regions)


def example_map(name: str) -> Map:
    path = MAPS / f"{name}.map.yaml"
    world = load_map(Source(str(path), path.read_text()), Diagnostics())
    assert world is not None
    return world


def user(formula: lowered.Formula, sentence: int = 0) -> Conjunct:
    return Conjunct(formula, Provenance("sentence", sentence, Span(sentence, sentence + 1)))


Part = tuple[Conjunct, ...]


def spec_for(
    world: Map,
    *,
    env_init: Part = (),
    env_safety: Part = (),
    env_liveness: Part = (),
    sys_init: Part = (),
    sys_safety: Part = (),
    sys_liveness: Part = (),
) -> Spec:
    """Return a spec over the map's regions, a sensor `person` and an action `radio`."""
    variables = (
        Variable("person", "sensor"),
        *(Variable(name, "region") for name in world.names),
        Variable("radio", "action"),
    )
    return Spec(variables, env_init, env_safety, env_liveness, sys_init, sys_safety, sys_liveness)


def bits(*values: int, primed: bool = False) -> Formula:
    """The cube of a code given as 0/1 values on bit0, bit1, ..."""
    literals: list[Formula] = []
    for b, value in enumerate(values):
        atom: Formula = Next(Var(f"bit{b}")) if primed else Var(f"bit{b}")
        literals.append(atom if value else Not(atom))
    return literals[0] if len(literals) == 1 else And(tuple(literals))


def formulas(part: tuple[gr1.Conjunct, ...]) -> list[Formula]:
    return [c.formula for c in part]


# ---------------------------------------------------------------- binary codes


def test_bit_count_is_at_least_one_and_ceil_log2() -> None:
    assert [bit_count(n) for n in (1, 2, 3, 4, 5, 6, 7, 8, 9, 1000)] == [1, 1, 2, 2, 3, 3, 3, 3, 4, 10]


def test_binary_codes_are_msb_first_for_five_regions() -> None:
    encoded = encode_regions(spec_for(strip(5)), strip(5))
    assert encoded.regions is not None
    assert encoded.regions.bits == ("bit0", "bit1", "bit2")
    assert encoded.regions.codes == (
        (False, False, False),
        (False, False, True),
        (False, True, False),
        (False, True, True),
        (True, False, False),
    )


def test_binary_codes_are_msb_first_for_six_regions() -> None:
    world = example_map("firefighting")
    encoded = encode_regions(spec_for(world, sys_liveness=(user(Var("bedroom")),)), world)
    assert encoded.regions is not None
    assert encoded.regions.codes[4] == (True, False, False)  # bedroom = 4 = 100
    assert encoded.regions.codes[5] == (True, False, True)  # hallway = 5 = 101
    assert formulas(encoded.sys_liveness) == [bits(1, 0, 0)]
    assert binary_code(5, 3) == (True, False, True)


def test_region_variables_become_bits_appended_after_the_other_outputs() -> None:
    world = strip(3)
    encoded = encode_regions(spec_for(world), world)
    assert encoded.variables == (
        Variable("person", "sensor"),
        Variable("radio", "action"),
        Variable("bit0", "region_bit"),
        Variable("bit1", "region_bit"),
    )
    assert encoded.outputs == ("radio", "bit0", "bit1")


def test_primed_regions_become_primed_cubes() -> None:
    world = strip(3)
    sentence = Implies(Next(Var("person")), Not(Next(Var("r2"))))
    encoded = encode_regions(spec_for(world, sys_safety=(user(sentence),)), world)
    assert formulas(encoded.sys_safety)[0] == Implies(Next(Var("person")), Not(bits(1, 0, primed=True)))


def test_one_region_needs_one_bit_and_excludes_the_other_code() -> None:
    world = strip(1, ("home",))
    encoded = encode_regions(spec_for(world, sys_init=(user(Var("home")),)), world)
    assert encoded.regions is not None and encoded.regions.bits == ("bit0",)
    assert formulas(encoded.sys_init) == [Not(Var("bit0")), Not(Var("bit0"))]
    assert formulas(encoded.sys_safety) == [
        Implies(Not(Var("bit0")), Not(Next(Var("bit0")))),
        Not(Next(Var("bit0"))),
    ]


# ---------------------------------------------------------------- topology and valid encoding


def test_topology_binary_self_first_then_neighbours_in_map_order() -> None:
    world = example_map("example1")  # r0-r2, r1-r2, r2-r3: codes 00 01 10 11
    encoded = encode_regions(spec_for(world), world)
    expected = [
        Implies(bits(0, 0), Or((bits(0, 0, primed=True), bits(1, 0, primed=True)))),
        Implies(bits(0, 1), Or((bits(0, 1, primed=True), bits(1, 0, primed=True)))),
        Implies(
            bits(1, 0),
            Or(
                (
                    bits(1, 0, primed=True),
                    bits(0, 0, primed=True),
                    bits(0, 1, primed=True),
                    bits(1, 1, primed=True),
                )
            ),
        ),
        Implies(bits(1, 1), Or((bits(1, 1, primed=True), bits(1, 0, primed=True)))),
    ]
    assert formulas(encoded.sys_safety) == expected
    assert [c.provenance for c in encoded.sys_safety] == [
        Provenance("topology", note="from r0: stay or move to r2"),
        Provenance("topology", note="from r1: stay or move to r2"),
        Provenance("topology", note="from r2: stay or move to r0, r1, r3"),
        Provenance("topology", note="from r3: stay or move to r2"),
    ]


def test_every_code_used_means_no_valid_encoding_conjunct() -> None:
    world = example_map("example1")
    encoded = encode_regions(spec_for(world), world)
    assert encoded.sys_init == ()
    assert all(c.provenance.origin == "topology" for c in encoded.sys_safety)


def test_valid_encoding_when_codes_are_left_over() -> None:
    world = strip(3)
    encoded = encode_regions(spec_for(world), world)
    valid = Or((bits(0, 0), bits(0, 1), bits(1, 0)))
    valid_next = Or((bits(0, 0, primed=True), bits(0, 1, primed=True), bits(1, 0, primed=True)))
    assert formulas(encoded.sys_init) == [valid]
    assert formulas(encoded.sys_safety)[-1] == valid_next
    assert [c.provenance.origin for c in encoded.sys_init + encoded.sys_safety] == [
        "encoding",
        "topology",
        "topology",
        "topology",
        "encoding",
    ]


def test_an_isolated_region_may_only_stay() -> None:
    square = ((0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0))
    far = tuple((x + 5, y) for x, y in square)
    world = build_map(Source("m", ""), [Region("a", square, Span(0, 0)), Region("b", far, Span(0, 0))])
    encoded = encode_regions(spec_for(world), world)
    assert formulas(encoded.sys_safety) == [
        Implies(Not(Var("bit0")), Not(Next(Var("bit0")))),
        Implies(Var("bit0"), Next(Var("bit0"))),
    ]
    assert encoded.sys_safety[0].provenance.note == "from a: stay (no neighbours)"


# ---------------------------------------------------------------- stay there


def test_stay_binary_keeps_every_bit() -> None:
    world = strip(3)
    encoded = encode_regions(spec_for(world, sys_safety=(user(Implies(Next(Var("person")), Stay())),)), world)
    stay = And((Iff(Next(Var("bit0")), Var("bit0")), Iff(Next(Var("bit1")), Var("bit1"))))
    assert formulas(encoded.sys_safety)[0] == Implies(Next(Var("person")), stay)


def test_stay_one_hot_keeps_every_region() -> None:
    world = strip(3)
    encoded = encode_regions(spec_for(world, sys_safety=(user(Stay()),)), world, "one-hot")
    assert formulas(encoded.sys_safety)[0] == And(
        tuple(Iff(Next(Var(r)), Var(r)) for r in ("r0", "r1", "r2"))
    )


# ---------------------------------------------------------------- one-hot


def test_one_hot_keeps_region_variables_and_adds_exactly_one() -> None:
    world = strip(3)
    encoded = encode_regions(spec_for(world, sys_init=(user(Var("r0")),)), world, "one-hot")
    r0, r1, r2 = Var("r0"), Var("r1"), Var("r2")
    exactly_one = And((Or((r0, r1, r2)), Not(And((r0, r1))), Not(And((r0, r2))), Not(And((r1, r2)))))
    assert encoded.variables == spec_for(world).variables
    assert formulas(encoded.sys_init) == [r0, exactly_one]
    assert formulas(encoded.sys_safety) == [
        Implies(r0, Or((Next(r0), Next(r1)))),
        Implies(r1, Or((Next(r1), Next(r0), Next(r2)))),
        Implies(r2, Or((Next(r2), Next(r1)))),
        gr1.prime(exactly_one),
    ]
    assert [c.provenance.note for c in encoded.sys_init[1:] + encoded.sys_safety[3:]] == [
        "exactly one region",
        "exactly one region next",
    ]
    assert encoded.regions is not None
    assert encoded.regions.kind == "one-hot"
    assert encoded.regions.bits == ("r0", "r1", "r2")
    assert encoded.regions.codes == ((True, False, False), (False, True, False), (False, False, True))


# ---------------------------------------------------------------- every part, provenance, purity


def test_regions_are_substituted_in_environment_parts_too() -> None:
    world = strip(3)
    spec = spec_for(
        world,
        env_init=(user(Or((Var("person"), Var("r1")))),),
        env_safety=(user(Implies(Var("r0"), Not(Next(Var("person"))))),),
        env_liveness=(user(Or((Var("person"), Not(Var("r2"))))),),
    )
    encoded = encode_regions(spec, world)
    assert formulas(encoded.env_init) == [Or((Var("person"), bits(0, 1)))]
    assert formulas(encoded.env_safety) == [Implies(bits(0, 0), Not(Next(Var("person"))))]
    assert formulas(encoded.env_liveness) == [Or((Var("person"), Not(bits(1, 0))))]


def test_user_provenance_and_order_are_kept_and_come_first() -> None:
    world = strip(3)
    spec = spec_for(world, sys_safety=(user(Not(Next(Var("r1"))), 4), user(Next(Var("radio")), 7)))
    encoded = encode_regions(spec, world)
    assert [c.provenance for c in encoded.sys_safety[:2]] == [c.provenance for c in spec.sys_safety]
    assert [c.provenance.origin for c in encoded.sys_safety[2:]] == ["topology"] * 3 + ["encoding"]


def test_the_input_spec_is_not_changed_and_the_output_is_deterministic() -> None:
    world = example_map("restaurant")
    spec = spec_for(
        world,
        sys_init=(user(Var("entrance")),),
        sys_safety=(user(Implies(Var("kitchen"), Stay())),),
        sys_liveness=(user(Var("room3")),),
    )
    before = repr(spec)
    first = encode_regions(spec, world)
    second = encode_regions(spec, world)
    assert repr(spec) == before
    assert repr(first) == repr(second)
    assert [gr1.show(c.formula) for c in first.sys_safety] == [gr1.show(c.formula) for c in second.sys_safety]
    assert first.regions is not None


def test_the_encoding_records_regions_and_adjacency() -> None:
    world = example_map("classroom")
    encoded = encode_regions(spec_for(world), world)
    assert encoded.regions is not None
    assert encoded.regions.kind == "binary"
    assert encoded.regions.regions == world.names
    assert encoded.regions.adjacency == world.adjacency


def test_a_spec_whose_regions_are_not_the_maps_is_refused() -> None:
    with pytest.raises(ValueError, match="region variables"):
        encode_regions(spec_for(strip(3)), strip(2))


def test_a_variable_named_like_a_bit_is_refused() -> None:
    world = strip(2)
    spec = spec_for(world)
    clash = Spec((*spec.variables, Variable("bit0", "sensor")))
    with pytest.raises(ValueError, match="bit0"):
        encode_regions(clash, world)


# ---------------------------------------------------------------- meaning


def assignments(names: tuple[str, ...]) -> Iterator[dict[str, bool]]:
    for values in itertools.product((False, True), repeat=len(names)):
        yield dict(zip(names, values, strict=True))


def one_hot_values(world: Map, region: str) -> dict[str, bool]:
    return {name: name == region for name in world.names}


def bit_values(codes: tuple[tuple[bool, ...], ...], index: int) -> dict[str, bool]:
    return {f"bit{b}": value for b, value in enumerate(codes[index])}


def same_meaning(one_hot: Formula, binary: Formula, world: Map, codes: tuple[tuple[bool, ...], ...]) -> bool:
    """Check both formulas agree on every pair of steps where the robot is in a region (valid codes)."""
    others = ("person", "radio")
    for now_region, next_region in itertools.product(range(len(world.names)), repeat=2):
        for now_rest, next_rest in itertools.product(list(assignments(others)), repeat=2):
            now_hot = {**now_rest, **one_hot_values(world, world.names[now_region])}
            next_hot = {**next_rest, **one_hot_values(world, world.names[next_region])}
            now_bits = {**now_rest, **bit_values(codes, now_region)}
            next_bits = {**next_rest, **bit_values(codes, next_region)}
            if gr1.evaluate(one_hot, now_hot, next_hot) != gr1.evaluate(binary, now_bits, next_bits):
                return False
    return True


SENTENCES: tuple[Formula, ...] = (
    Var("r1"),
    Implies(Next(Var("person")), Stay()),
    Iff(Next(Var("r2")), And((Var("r0"), Next(Var("radio"))))),
    Implies(Or((Var("r0"), Var("r2"))), Not(Next(Var("r1")))),
    Implies(And((Not(Var("r1")), Next(Var("person")))), Or((Stay(), Next(Var("r0"))))),
)


def test_binary_formulas_mean_what_the_one_hot_ones_mean_on_valid_codes() -> None:
    world = strip(3)  # 2 bits, code 11 unused
    spec = spec_for(world, sys_safety=tuple(user(f, i) for i, f in enumerate(SENTENCES)))
    hot = encode_regions(spec, world, "one-hot")
    binary = encode_regions(spec, world, "binary")
    assert binary.regions is not None
    codes = binary.regions.codes
    # user conjuncts and topology, conjunct by conjunct
    pairs = list(zip(hot.sys_safety[:-1], binary.sys_safety[:-1], strict=True))
    assert len(pairs) == len(SENTENCES) + len(world.names)
    for one_hot, bin_ in pairs:
        assert same_meaning(one_hot.formula, bin_.formula, world, codes), gr1.show(bin_.formula)


def test_topology_allows_exactly_the_adjacent_moves() -> None:
    world = example_map("example1")
    for kind, values in (("binary", None), ("one-hot", one_hot_values)):
        encoded = encode_regions(spec_for(world), world, kind)  # type: ignore[arg-type]
        assert encoded.regions is not None
        codes = encoded.regions.codes
        for i, j in itertools.product(range(4), repeat=2):
            now: Mapping[str, bool] = values(world, world.names[i]) if values else bit_values(codes, i)
            after: Mapping[str, bool] = values(world, world.names[j]) if values else bit_values(codes, j)
            allowed = all(gr1.evaluate(c.formula, now, after) for c in encoded.sys_safety)
            assert allowed == (i == j or world.names[j] in world.neighbours(world.names[i])), (kind, i, j)


def test_valid_encoding_and_exactly_one_accept_exactly_the_region_codes() -> None:
    world = strip(3)
    binary = encode_regions(spec_for(world), world)
    hot = encode_regions(spec_for(world), world, "one-hot")
    valid = [v for v in assignments(("bit0", "bit1")) if gr1.evaluate(binary.sys_init[0].formula, v, v)]
    assert valid == [bit_values(binary.regions.codes, i) for i in range(3)]  # type: ignore[union-attr]
    one = [v for v in assignments(world.names) if gr1.evaluate(hot.sys_init[0].formula, v, v)]
    assert one == [one_hot_values(world, r) for r in reversed(world.names)]


def formula_over_regions(depth: int) -> st.SearchStrategy[lowered.Formula]:
    atoms = st.sampled_from(["r0", "r1", "r2", "person", "radio"]).map(Var)
    leaves = st.one_of(atoms, atoms.map(Next), st.just(Stay()))

    def extend(inner: st.SearchStrategy[lowered.Formula]) -> st.SearchStrategy[lowered.Formula]:
        return st.one_of(
            inner.map(Not),
            st.lists(inner, min_size=2, max_size=3).map(lambda xs: And(tuple(xs))),
            st.lists(inner, min_size=2, max_size=3).map(lambda xs: Or(tuple(xs))),
            st.tuples(inner, inner).map(lambda lr: Implies(*lr)),
            st.tuples(inner, inner).map(lambda lr: Iff(*lr)),
        )

    return st.recursive(leaves, extend, max_leaves=depth)


@settings(max_examples=60, deadline=None)
@given(formula_over_regions(8))
def test_random_formulas_mean_the_same_in_both_encodings(formula: lowered.Formula) -> None:
    world = strip(3)
    spec = spec_for(world, sys_safety=(user(formula),), env_safety=(user(formula),))
    hot = encode_regions(spec, world, "one-hot")
    binary = encode_regions(spec, world, "binary")
    assert binary.regions is not None
    for one_hot, bin_ in (
        (hot.sys_safety[0], binary.sys_safety[0]),
        (hot.env_safety[0], binary.env_safety[0]),
    ):
        assert gr1.next_depth(bin_.formula) == gr1.next_depth(one_hot.formula)
        assert same_meaning(one_hot.formula, bin_.formula, world, binary.regions.codes)


def test_a_thousand_regions_encode_quickly() -> None:
    side = 32
    cell = ((0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0))
    regions = [
        Region(f"c{i}_{j}", tuple((x + i, y + j) for x, y in cell), Span(0, 0))
        for i in range(side)
        for j in range(side)
    ]
    world = build_map(Source("grid", ""), regions)
    encoded = encode_regions(spec_for(world, sys_liveness=(user(Var("c3_4")),)), world)
    assert encoded.regions is not None and len(encoded.regions.bits) == 10
    assert len(encoded.sys_safety) == side * side  # 1024 codes: all used, no valid-encoding conjunct


@pytest.mark.parametrize("n", range(1, 10))
def test_binary_constraints_allow_exactly_the_region_codes_and_moves(n: int) -> None:
    world = strip(n)  # r_i next to r_{i-1} and r_{i+1}
    encoded = encode_regions(spec_for(world), world)
    assert encoded.regions is not None
    width = len(encoded.regions.bits)
    codes = [dict(zip(encoded.regions.bits, binary_code(c, width), strict=True)) for c in range(2**width)]
    init = [
        c
        for c, values in enumerate(codes)
        if all(gr1.evaluate(x.formula, values, values) for x in encoded.sys_init)
    ]
    assert init == list(range(n))
    assert (len(encoded.sys_init) == 0) == (2**width == n)
    for i, j in itertools.product(range(2**width), repeat=2):
        allowed = all(gr1.evaluate(x.formula, codes[i], codes[j]) for x in encoded.sys_safety)
        # the next code must name a region; from an unused code (never reached) no topology applies
        expected = j < n and (i >= n or abs(i - j) <= 1)
        assert allowed == expected, (i, j)
