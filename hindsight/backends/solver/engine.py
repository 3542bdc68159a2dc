"""The BDD engine under the solver: CUDD through `dd.cudd` when it can be had, else dd's pure Python BDDs.

Out: `BDD` and `Function` (the classes), `NAME` ("cudd" or "autoref"), `new_manager(variables)`,
`and_exists(u, v, names)` (exists names. u & v in one pass where the engine has it) and
`pick_iter(bdd, u, care_vars)` (the satisfying assignments over `care_vars`). dd's PyPI wheels carry
CUDD on Linux; elsewhere `pip install dd` may build dd without it, and the solver then runs on
`dd.autoref` (the same results, orders of magnitude slower) after saying so once on stderr.
`HINDSIGHT_BDD=autoref` chooses the fallback on purpose (the tests do, to keep it working).
"""

from __future__ import annotations

import os
import sys
from collections.abc import Collection, Iterable, Sequence
from typing import TYPE_CHECKING, Any, Literal, TypeAlias

from hindsight.backends.dd_modules import import_autoref, import_cudd


def _choose() -> tuple[Literal["cudd", "autoref"], Any]:
    wanted = os.environ.get("HINDSIGHT_BDD", "cudd")
    cudd = import_cudd() if wanted != "autoref" else None
    if cudd is not None:
        return "cudd", cudd
    autoref = import_autoref()

    if wanted != "autoref":
        print(
            "hindsight: warning: dd was installed without CUDD; the solver uses dd's pure Python BDDs "
            "(dd.autoref), which are much slower. Install dd with CUDD for speed: see docs/solver.md.",
            file=sys.stderr,
        )
    return "autoref", autoref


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
