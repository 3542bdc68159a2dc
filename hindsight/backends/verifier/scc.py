"""The verifier's explicit graphs: strongly connected components and shortest paths, without recursion.

In: nodes and a successor function (or a successor map). Out: the components, each a tuple of nodes,
in the order Tarjan closes them (a component comes before every component that reaches it); a shortest
path between two nodes, for the verifiers' counterexamples.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Iterable, Mapping, Sequence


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


def shortest_path(
    sources: Iterable[int], goal: int, graph: Mapping[int, Sequence[int]], inside: set[int] | None = None
) -> list[int]:
    """Return a shortest path from one of `sources` to `goal` (breadth-first), staying `inside` if given."""
    parent: dict[int, int | None] = {source: None for source in sources}
    queue = deque(parent)
    while queue:
        node = queue.popleft()
        if node == goal:
            path = [node]
            while (previous := parent[path[-1]]) is not None:
                path.append(previous)
            return path[::-1]
        for child in graph.get(node, ()):
            if child not in parent and (inside is None or child in inside):
                parent[child] = node
                queue.append(child)
    raise AssertionError(f"no path to {goal}: the graph is not what the caller promised")
