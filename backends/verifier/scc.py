"""Strongly connected components of an explicit graph, by an iterative Tarjan (no recursion limit).

In: nodes and a successor function. Out: the components, each a tuple of nodes, in the order Tarjan
closes them (a component comes before every component that reaches it).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence


def strongly_connected_components(
    nodes: Iterable[int], successors: Callable[[int], Sequence[int]]
) -> list[tuple[int, ...]]:
    """Return the strongly connected components of the graph spanned by `nodes`."""
    index: dict[int, int] = {}
    low: dict[int, int] = {}
    on_stack: set[int] = set()
    stack: list[int] = []
    components: list[tuple[int, ...]] = []
    for root in nodes:
        if root in index:
            continue
        # Each frame is (node, its successors, position of the next successor to look at).
        frames: list[tuple[int, Sequence[int], int]] = []
        _open(root, index, low, stack, on_stack)
        frames.append((root, successors(root), 0))
        while frames:
            node, following, position = frames[-1]
            if position < len(following):
                frames[-1] = (node, following, position + 1)
                child = following[position]
                if child not in index:
                    _open(child, index, low, stack, on_stack)
                    frames.append((child, successors(child), 0))
                elif child in on_stack:
                    low[node] = min(low[node], index[child])
                continue
            frames.pop()
            if frames:
                parent = frames[-1][0]
                low[parent] = min(low[parent], low[node])
            if low[node] == index[node]:
                component: list[int] = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    component.append(member)
                    if member == node:
                        break
                components.append(tuple(sorted(component)))
    return components


def _open(
    node: int, index: dict[int, int], low: dict[int, int], stack: list[int], on_stack: set[int]
) -> None:
    index[node] = low[node] = len(index)
    stack.append(node)
    on_stack.add(node)
