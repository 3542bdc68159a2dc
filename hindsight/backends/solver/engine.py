"""The BDD engine under the solver: CUDD through `dd.cudd` when it can be had, else dd's pure Python BDDs.

Out: `BDD` and `Function` (the classes), `NAME` ("cudd" or "autoref"), `new_manager(variables)`,
`and_exists(u, v, names)` (exists names. u & v in one pass where the engine has it) and
`pick_iter(bdd, u, care_vars)` (the satisfying assignments over `care_vars`). dd's PyPI wheels carry
CUDD on Linux; elsewhere `pip install dd` may build dd without it, and the solver then runs on
`dd.autoref` (the same results, orders of magnitude slower) after saying so once on stderr.
`HINDSIGHT_BDD=autoref` chooses the fallback on purpose (the tests do, to keep it working).
"""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Collection, Iterable, Iterator, Sequence
from typing import TYPE_CHECKING, Any, Literal, TypeAlias


@contextlib.contextmanager
def _without_networkx() -> Iterator[None]:
    """Load dd without networkx, which dd imports only for `to_nx` graph exports the solver never makes.

    networkx is most of a small verdict's CPU (0.23 s of 0.39 s on firefighting.slugsin). dd catches
    the ImportError and leaves `to_nx` unusable. Only while dd loads, and only where nothing can
    notice: dd and networkx not loaded yet and no other Python thread running (a thread importing
    networkx meanwhile would fail). networkx stays importable afterwards (LTLMoP's topology maps use it).
    """
    threading = sys.modules.get("threading")
    if (
        "dd" in sys.modules
        or "networkx" in sys.modules
        or (threading is not None and threading.active_count() > 1)
    ):
        yield
        return
    sys.modules["networkx"] = None  # type: ignore[assignment]  # the import system's "not installed"
    try:
        yield
    finally:
        if sys.modules.get("networkx", False) is None:
            del sys.modules["networkx"]


def _import_cudd() -> Any | None:
    """Import dd.cudd, or return None when dd was built without CUDD."""
    try:
        with _without_networkx():
            import dd.cudd
    except ImportError:
        return None
    return dd.cudd


def _choose() -> tuple[Literal["cudd", "autoref"], Any]:
    wanted = os.environ.get("HINDSIGHT_BDD", "cudd")
    cudd = _import_cudd() if wanted != "autoref" else None
    if cudd is not None:
        return "cudd", cudd
    with _without_networkx():
        import dd.autoref

    if wanted != "autoref":
        print(
            "hindsight: warning: dd was installed without CUDD; the solver uses dd's pure Python BDDs "
            "(dd.autoref), which are much slower. Install dd with CUDD for speed: see docs/solver.md.",
            file=sys.stderr,
        )
    return "autoref", dd.autoref


NAME, _MODULE = _choose()
if TYPE_CHECKING:
    # dd ships no type information for its Cython classes: BDDs and their managers are typed through
    # these aliases, so that code which handles them says what it handles
    BDD: TypeAlias = Any
    Function: TypeAlias = Any
else:
    BDD = _MODULE.BDD
    Function = _MODULE.Function

SMALL_SPEC = 100  # variables
SMALL_MEMORY = 2**28  # bytes
SMALL_CACHE = 2**14  # computed-table slots to start with (CUDD grows the table when it pays)


def new_manager(variables: int) -> BDD:
    """Return a fresh manager for a spec with this many variables (primed copies not counted)."""
    if NAME == "cudd" and variables <= SMALL_SPEC:
        # CUDD sizes its first tables from the memory it may use, and its computed table starts at
        # 262,144 slots: the first manager of a process took 12.7 ms, 3.7 ms with 16,384 slots (the
        # table still grows to what the memory bound allows when its hit rate says so).
        return BDD(memory_estimate=SMALL_MEMORY, initial_cache_size=SMALL_CACHE)
    return BDD()


def and_exists(u: Function, v: Function, names: Sequence[str]) -> Function:
    """Return exists names. u & v (CUDD's Cudd_bddAndAbstract, without building u & v, where it exists)."""
    if NAME == "cudd":
        return _MODULE.and_exists(u, v, names)
    conjunction = u & v
    return conjunction.bdd.exist(names, conjunction) if names else conjunction


def pick_iter(bdd: BDD, u: Function, care_vars: Collection[str]) -> Iterable[dict[str, bool]]:
    """Yield u's satisfying assignments over `care_vars` (CUDD's cube generator where it exists)."""
    if NAME == "cudd":
        cubes: Iterable[dict[str, bool]] = bdd._pick_iter(u, care_vars=care_vars)  # dd.cudd's faster one
        return cubes
    every: Iterable[dict[str, bool]] = bdd.pick_iter(u, care_vars=set(care_vars))
    return every
