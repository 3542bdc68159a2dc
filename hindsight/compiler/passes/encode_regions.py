"""encode_regions: a lowered spec (one output per map region, `Stay()`) in, a `gr1.Spec` out.

In: `lowered.Spec` and the map (none when the spec names no map). Out: `gr1.Spec`. Binary (LTLMoP's
default): regions become the codes of outputs bit0..bit{K-1}, bit0 the most significant, and every
region variable becomes its cube. One-hot: region variables stay, with "exactly one region" now and
next. Both expand "stay there", add one topology safety per region (stay or move to a neighbour) and
record the encoding in `Spec.regions`. Without a map the formulas pass as they are (lower_to_gr1
reports a "stay there" there).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from itertools import combinations
from typing import Literal, assert_never

from hindsight.compiler import gr1, lowered
from hindsight.compiler.gr1 import Conjunct, Formula, Provenance, RegionEncoding, Variable
from hindsight.compiler.maps import Map

EncodingKind = Literal["binary", "one-hot"]


def encode_regions(spec: lowered.Spec, world: Map | None, kind: EncodingKind = "binary") -> gr1.Spec:
    """Replace regions by their encoding, expand Stay(), and add topology and encoding constraints."""
    if world is None:
        return _final_spec(spec, _without_stay, (), (), None)
    regions = world.names
    _check_region_variables(spec, regions)
    encoding = region_encoding(world, kind)
    _check_bit_names(spec, encoding)
    cubes = region_cubes(encoding)
    stay = stay_formula(encoding)

    def rewrite(formula: lowered.Formula) -> Formula:
        return gr1.map_vars(expand_stay(formula, stay), lambda var: cubes.get(var.name, var))

    init, safety = encoding_conjuncts(encoding)
    return _final_spec(spec, rewrite, init, topology_conjuncts(encoding, cubes) + safety, encoding)


def _final_spec(
    spec: lowered.Spec,
    rewrite: Callable[[lowered.Formula], Formula],
    sys_init: tuple[Conjunct, ...],
    sys_safety: tuple[Conjunct, ...],
    encoding: RegionEncoding | None,
) -> gr1.Spec:
    """Return the gr1.Spec with every conjunct rewritten and the encoding's conjuncts appended."""

    def rewrite_part(part: tuple[lowered.Conjunct, ...]) -> tuple[Conjunct, ...]:
        return tuple(Conjunct(rewrite(c.formula), c.provenance) for c in part)

    return gr1.Spec(
        variables=spec.variables if encoding is None else _encoded_variables(spec.variables, encoding),
        env_init=rewrite_part(spec.env_init),
        env_safety=rewrite_part(spec.env_safety),
        env_liveness=rewrite_part(spec.env_liveness),
        sys_init=rewrite_part(spec.sys_init) + sys_init,
        sys_safety=rewrite_part(spec.sys_safety) + sys_safety,
        sys_liveness=rewrite_part(spec.sys_liveness),
        initial=spec.initial,
        regions=encoding,
        sentences=spec.sentences,
        resynthesis=spec.resynthesis,
        groups=spec.groups,
    )


def _without_stay(formula: lowered.Formula) -> Formula:
    """Return a formula of a spec without a map as it is (the same object: sharing is kept)."""
    if not lowered.is_encoded(formula):
        raise ValueError(f"'stay there' needs a map: {lowered.show(formula)}")
    return formula


# ---------------------------------------------------------------- the encoding


def region_encoding(world: Map, kind: EncodingKind) -> RegionEncoding:
    """Return how the map's regions become variables: binary codes of i, or one variable each."""
    regions = world.names
    if not regions:
        raise ValueError("a map without regions cannot be encoded")
    match kind:
        case "binary":
            width = bit_count(len(regions))
            bits = tuple(f"bit{b}" for b in range(width))
            codes = tuple(binary_code(i, width) for i in range(len(regions)))
        case "one-hot":
            bits = regions
            codes = tuple(tuple(i == j for j in range(len(regions))) for i in range(len(regions)))
        case _:
            assert_never(kind)
    return RegionEncoding(kind, regions, bits, codes, world.adjacency)


def bit_count(regions: int) -> int:
    """Return K = max(1, ceil(log2 N)), the number of bits that number N regions."""
    return max(1, math.ceil(math.log2(regions))) if regions > 1 else 1


def binary_code(index: int, width: int) -> tuple[bool, ...]:
    """Return the `width`-bit code of `index`, most significant bit first."""
    assert 0 <= index < 2**width, "the index fits the width"
    return tuple(bool(index >> (width - 1 - b) & 1) for b in range(width))


def region_cubes(encoding: RegionEncoding) -> dict[str, Formula]:
    """Return, for each region, the formula that holds exactly when the robot is in it."""
    match encoding.kind:
        case "binary":
            return {
                region: gr1.conj(_literal(bit, value) for bit, value in zip(encoding.bits, code, strict=True))
                for region, code in zip(encoding.regions, encoding.codes, strict=True)
            }
        case "one-hot":
            # The mutual exclusion makes the region's own variable enough.
            return {region: gr1.Var(region) for region in encoding.regions}
        case _:
            assert_never(encoding.kind)


def _literal(name: str, value: bool) -> Formula:
    return gr1.Var(name) if value else gr1.Not(gr1.Var(name))


def stay_formula(encoding: RegionEncoding) -> Formula:
    """Return "stay there": every encoding variable keeps its value, `x' <-> x` for each."""
    return gr1.conj(gr1.Iff(gr1.Next(gr1.Var(bit)), gr1.Var(bit)) for bit in encoding.bits)


def expand_stay(formula: lowered.Formula, stay: Formula) -> Formula:
    """Return the formula with each Stay() replaced by `stay` (every other node rebuilt)."""

    def expand(node: lowered.Formula) -> Formula:
        return stay if isinstance(node, lowered.Stay) else gr1.map_children(node, expand)

    return expand(formula)


# ---------------------------------------------------------------- constraints


def topology_conjuncts(encoding: RegionEncoding, cubes: dict[str, Formula]) -> tuple[Conjunct, ...]:
    """Return one safety per region: from it, stay or move to a neighbour (self first, map order)."""
    order = {region: i for i, region in enumerate(encoding.regions)}
    conjuncts = []
    for region, neighbours in zip(encoding.regions, encoding.adjacency, strict=True):
        targets = (region, *sorted(neighbours, key=order.__getitem__))
        formula = gr1.Implies(
            cubes[region],
            gr1.disj(gr1.prime_atoms(cubes[target]) for target in targets),
        )
        moves = f"stay or move to {', '.join(targets[1:])}" if neighbours else "stay (no neighbours)"
        conjuncts.append(Conjunct(formula, Provenance("topology", note=f"from {region}: {moves}")))
    return tuple(conjuncts)


def encoding_conjuncts(encoding: RegionEncoding) -> tuple[tuple[Conjunct, ...], tuple[Conjunct, ...]]:
    """Return the (sys init, sys safety) conjuncts that keep the region variables on valid codes."""
    match encoding.kind:
        case "binary":
            if 2 ** len(encoding.bits) == len(encoding.regions):
                return (), ()  # every code names a region: the disjunction would be a tautology
            valid = gr1.disj(region_cubes(encoding).values())
            count = f"one of the {len(encoding.regions)} region codes"
            return (
                (_encoding_conjunct(valid, f"valid region encoding: {count}"),),
                (_encoding_conjunct(gr1.prime_atoms(valid), f"valid region encoding next: {count}"),),
            )
        case "one-hot":
            one = exactly_one(gr1.Var(region) for region in encoding.regions)
            return (
                (_encoding_conjunct(one, "exactly one region"),),
                (_encoding_conjunct(gr1.prime_atoms(one), "exactly one region next"),),
            )
        case _:
            assert_never(encoding.kind)


def exactly_one(variables: Iterable[gr1.Var]) -> Formula:
    """Return `(a | b | c) & !(a & b) & !(a & c) & !(b & c)`: at least one, no two together."""
    names = tuple(variables)
    at_most_one = (gr1.Not(gr1.And((a, b))) for a, b in combinations(names, 2))
    return gr1.conj((gr1.disj(names), *at_most_one))


def _encoding_conjunct(formula: Formula, note: str) -> Conjunct:
    return Conjunct(formula, Provenance("encoding", note=note))


# ---------------------------------------------------------------- variables


def _encoded_variables(variables: tuple[Variable, ...], encoding: RegionEncoding) -> tuple[Variable, ...]:
    """Return the variables after encoding: binary drops the regions and appends the bits."""
    match encoding.kind:
        case "binary":
            kept = tuple(v for v in variables if v.kind != "region")
            return kept + tuple(Variable(bit, "region_bit") for bit in encoding.bits)
        case "one-hot":
            return variables
        case _:
            assert_never(encoding.kind)


def _check_region_variables(spec: lowered.Spec, regions: tuple[str, ...]) -> None:
    """Check the pass's input: one region output per map region, in map order."""
    declared = tuple(v.name for v in spec.variables if v.kind == "region")
    if declared != regions:
        raise ValueError(f"the spec's region variables {declared} are not the map's regions {regions}")


def _check_bit_names(spec: lowered.Spec, encoding: RegionEncoding) -> None:
    """Check that no other variable already has a bit's name (check_names reserves them)."""
    if encoding.kind != "binary":
        return
    taken = sorted({v.name for v in spec.variables if v.kind != "region"} & set(encoding.bits))
    if taken:
        raise ValueError(f"variables {taken} clash with the region encoding's bits")
