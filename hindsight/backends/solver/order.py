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
    rank = list(range(len(names)))
    for _ in range(rounds):
        total = [0.0] * len(names)
        count = [0] * len(names)
        for edge in edges:
            centre = sum(rank[k] for k in edge) / len(edge)
            for k in edge:
                total[k] += centre
                count[k] += 1
        place = [total[k] / count[k] if count[k] else float(rank[k]) for k in range(len(names))]
        ranked = sorted(range(len(names)), key=lambda k: (place[k], rank[k]))
        new_rank = [0] * len(names)
        for position, k in enumerate(ranked):
            new_rank[k] = position
        if new_rank == rank:
            break
        rank = new_rank
    return tuple(sorted(names, key=lambda name: rank[index[name]]))
