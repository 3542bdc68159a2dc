"""The initial BDD variable order: variables that share conjuncts are placed near each other.

In: a `gr1.Spec`. Out: its variable names in the order the encoding declares them (each is followed
by its primed copy, so x and x' are always neighbours). The order comes from the spec's support
hypergraph, one hyperedge per conjunct (the variables it mentions, primed or not), laid out by the
FORCE heuristic (Aloul, Markov and Sakallah, "FORCE: a fast and easy-to-implement variable-ordering
heuristic", GLSVLSI 2003): each round moves every variable to the mean of the centres of gravity of
its hyperedges and ranks them again, until the ranking is stable or `ROUNDS` have run. It starts from
the declared order and breaks ties by the previous rank, so the result is deterministic.

Measured on slugs' bench files (docs/solver.md, "Variable order"): the fixpoint's CPU time fell by
1.2-3x on cinderella, factory_assembly and two_customer_waiter. CUDD's dynamic reordering still runs
afterwards.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence

from hindsight.compiler import gr1

ROUNDS = 30  # FORCE rounds at most (the ranking usually settles within 10)


def conjunct_supports(spec: gr1.Spec) -> list[frozenset[str]]:
    """Return, for each conjunct of the spec, the variables it mentions (primed or not).

    Sub-formulas shared between conjuncts (slugsin's buffers) are walked once.
    """
    memo: dict[tuple[int, bool], frozenset[str]] = {}
    supports = []
    for part in gr1.PARTS:
        for conjunct in spec.part(part):
            formula = conjunct.formula
            for node, primed, operands in gr1.post_order(formula, memo):
                if isinstance(node, gr1.Var):
                    memo[id(node), primed] = frozenset((node.name,))
                else:
                    memo[id(node), primed] = frozenset().union(
                        *(memo[id(child), child_primed] for child, child_primed in operands)
                    )
            supports.append(memo[id(formula), False])
    return supports


def support_order(spec: gr1.Spec, rounds: int = ROUNDS) -> tuple[str, ...]:
    """Return the spec's variable names in FORCE order over its conjuncts' supports."""
    names = [variable.name for variable in spec.variables]
    index = {name: k for k, name in enumerate(names)}
    # one hyperedge per conjunct: conjuncts over the same variables pull them together harder
    edges = [[index[name] for name in support] for support in conjunct_supports(spec) if len(support) > 1]
    rank = force(len(names), edges, rounds)
    return tuple(sorted(names, key=lambda name: rank[index[name]]))


def force(count: int, edges: Sequence[Sequence[int]], rounds: int = ROUNDS) -> list[int]:
    """Return the rank of each of `count` nodes after FORCE over hyperedges of node numbers.

    It starts from the nodes' own numbering and breaks ties by the previous rank.
    """
    rank = list(range(count))
    for _ in range(rounds):
        total = [0.0] * count
        seen = [0] * count
        for edge in edges:
            centre = sum(rank[k] for k in edge) / len(edge)
            for k in edge:
                total[k] += centre
                seen[k] += 1
        place = [total[k] / seen[k] if seen[k] else float(rank[k]) for k in range(count)]
        ranked = sorted(range(count), key=lambda k: (place[k], rank[k]))
        new_rank = [0] * count
        for position, k in enumerate(ranked):
            new_rank[k] = position
        if new_rank == rank:
            break
        rank = new_rank
    return rank


def initial_order(spec: gr1.Spec) -> tuple[str, ...]:
    """Return the encoding's initial order: `vector_order` when the spec has a bit-vector of two or more
    bits (slugsin's integers), else `support_order`."""
    vectors = bit_vectors(tuple(variable.name for variable in spec.variables))
    if any(len(bits) > 1 for bits in vectors.values()):
        return vector_order(spec, vectors)
    return support_order(spec)


_BIT = re.compile(r"(?P<vector>.+)@(?P<bit>[0-9]+)(?:\.-?[0-9]+\.-?[0-9]+)?\Z")


def bit_vectors(names: Sequence[str]) -> dict[str, tuple[str, ...]]:
    """Return the bit-vectors of a spec's names, each by its name, its bits least significant first.

    slugsin writes an integer v as Booleans `v@0.MIN.MAX`, `v@1`, `v@2`, ...; a name of no such complete
    vector is a vector of one bit, named by itself.
    """
    found: dict[str, dict[int, str]] = {}
    for name in names:
        match = _BIT.match(name)
        if match is not None:
            found.setdefault(match["vector"], {})[int(match["bit"])] = name
    vectors: dict[str, tuple[str, ...]] = {}
    for name in names:
        match = _BIT.match(name)
        if match is None or sorted(found[match["vector"]]) != list(range(len(found[match["vector"]]))):
            vectors[name] = (name,)
        elif match["vector"] not in vectors:
            bits = found[match["vector"]]
            vectors[match["vector"]] = tuple(bits[k] for k in range(len(bits)))
    return vectors


def compared_vectors(spec: gr1.Spec, vectors: Mapping[str, tuple[str, ...]]) -> list[list[str]]:
    """Return the classes (two vectors or more, each in the spec's order) of bit-vectors compared bit by bit.

    Two vectors of the same width (two bits or more) are compared when some sub-formula mentions exactly
    bit k of one and bit k of the other (primed or not): an equality, an order or a distance test of the
    two integers, as slugsin writes them. Compared is taken transitively.
    """
    vector_of = {bit: vector for vector, bits in vectors.items() for bit in bits}
    position = {bit: k for bits in vectors.values() for k, bit in enumerate(bits)}
    parent = {vector: vector for vector in vectors}

    def root(vector: str) -> str:
        while parent[vector] != vector:
            vector = parent[vector]
        return vector

    for a, b in _pairs(spec):
        va, vb = vector_of[a], vector_of[b]
        width = len(vectors[va])
        if va != vb and width > 1 and width == len(vectors[vb]) and position[a] == position[b]:
            ra, rb = root(va), root(vb)
            if ra != rb:
                parent[max(ra, rb, key=list(vectors).index)] = min(ra, rb, key=list(vectors).index)
    classes: dict[str, list[str]] = {}
    for vector in vectors:
        classes.setdefault(root(vector), []).append(vector)
    return [members for members in classes.values() if len(members) > 1]


def _pairs(spec: gr1.Spec) -> set[tuple[str, str]]:
    """Return the pairs of variables that some sub-formula mentions exactly (primes ignored)."""
    memo: dict[tuple[int, bool], frozenset[str]] = {}
    pairs: set[tuple[str, str]] = set()
    for part in gr1.PARTS:
        for conjunct in spec.part(part):
            for node, primed, operands in gr1.post_order(conjunct.formula, memo):
                if isinstance(node, gr1.Var):
                    support = frozenset((node.name,))
                else:
                    support = frozenset().union(
                        *(memo[id(child), child_primed] for child, child_primed in operands)
                    )
                memo[id(node), primed] = support
                if len(support) == 2:
                    a, b = sorted(support)
                    pairs.add((a, b))
    return pairs


def part_supports(spec: gr1.Spec) -> list[frozenset[str]]:
    """Return the support of each top-level operand of `&` in each conjunct (a conjunct with none: itself)."""
    memo: dict[tuple[int, bool], frozenset[str]] = {}
    supports = []
    for part in gr1.PARTS:
        for conjunct in spec.part(part):
            stack: list[gr1.Formula] = [conjunct.formula]
            while stack:
                formula = stack.pop()
                if isinstance(formula, gr1.And):
                    stack.extend(reversed(gr1.children(formula)))
                    continue
                for node, primed, operands in gr1.post_order(formula, memo):
                    if isinstance(node, gr1.Var):
                        memo[id(node), primed] = frozenset((node.name,))
                    else:
                        memo[id(node), primed] = frozenset().union(
                            *(memo[id(child), child_primed] for child, child_primed in operands)
                        )
                supports.append(memo[id(formula), False])
    return supports


def vector_order(
    spec: gr1.Spec, vectors: Mapping[str, tuple[str, ...]] | None = None, rounds: int = ROUNDS
) -> tuple[str, ...]:
    """Return the spec's variable names in FORCE order over whole bit-vectors, compared vectors interleaved.

    The nodes are the bit-vectors (`bit_vectors`), each class of `compared_vectors` one node; the
    hyperedges are the supports of the conjuncts' top-level `&` operands (slugsin joins a vector's
    conditions, such as each coordinate's move, in one conjunct). A node's bits follow most significant
    first, a class's vectors bit by bit: obstacle x beside robot x, bit by bit. On moving_obstacle
    32x32_12glitches the fixpoint took 2.2 s CPU from this order with no reordering at all against 54.4
    s from `support_order` (bench/results/variable-order.md, "Bit-vector order").
    """
    if vectors is None:
        vectors = bit_vectors(tuple(variable.name for variable in spec.variables))
    classes = compared_vectors(spec, vectors)
    node_of_vector: dict[str, int] = {}
    members: list[list[str]] = []
    for vector in vectors:
        if vector in node_of_vector:
            continue
        group = next((members for members in classes if vector in members), [vector])
        for member in group:
            node_of_vector[member] = len(members)
        members.append(group)
    node_of = {bit: node_of_vector[vector] for vector, bits in vectors.items() for bit in bits}
    edges = [sorted({node_of[name] for name in support}) for support in part_supports(spec)]
    rank = force(len(members), [edge for edge in edges if len(edge) > 1], rounds)
    order: list[str] = []
    for node in sorted(range(len(members)), key=lambda k: rank[k]):
        group = members[node]
        width = len(vectors[group[0]])
        order.extend(vectors[vector][k] for k in reversed(range(width)) for vector in group)
    return tuple(order)
