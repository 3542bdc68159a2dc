"""The few CUDD functions the solver needs that `dd.cudd` does not wrap, called through ctypes.

- **Reordering** (`enable_reordering`): dd turns dynamic reordering on as group sifting, and offers no
  way to choose the method or the first threshold. Plain sifting beat group sifting on the bench files
  (docs/solver.md, "Speed"), so we ask for `CUDD_REORDER_SIFT`. The first threshold is CUDD's 4,004 live
  nodes (`FIRST_REORDERING`, `GROWTH`): from the support order (order.py) the first sifting comes right
  after the encoding, and that was as fast or faster on every family than waiting for 10,000 nodes or
  twice the encoding's (the earlier setting, for the declared order: docs/decisions/0013-plain-sifting.md).
- **Priming** (`primer`): a predicate over current variables read at the next step is a renaming x -> x'.
  dd's `_swap` (Cudd_bddSwapVariables) rebuilds it on every call; `Cudd_SetVarMap` registers the
  renaming once per manager and `Cudd_bddVarMap` then goes through CUDD's computed table, so the
  iterates primed again and again by the fixpoint are cache hits (grid 24: 15% of the fixpoint).

dd's extension module exports CUDD's C symbols; the `DdManager *` is the first field of dd's `BDD`
object after Cython's vtable pointer, and a `Function` converts to and from its `DdNode *` by
`int(u)` / `BDD._add_int` (an offset of 2). dd has no supported way to reach the manager, so that
layout is checked once per process against dd's and CUDD's own answers (`self_test`): the fields
around the manager must be the objects dd exposes, and the manager must count the variables dd
declared and give the nodes dd names. Where the check fails (another dd version), or with
`HINDSIGHT_NO_CAPI=1`, every function here falls back to dd's own calls: the same verdicts and
strategies at dd's speed, a memory bound through dd's `configure(max_memory=...)`, and a timeout that
`limits.py` enforces from outside the solving process. `tuned(bdd)` says which is in effect.
"""

from __future__ import annotations

import ctypes
import functools
import os
import time
from collections.abc import Callable, Mapping
from typing import Any

FIRST_REORDERING = 4_004  # live nodes before the first reordering at least (CUDD's default)
GROWTH = 0  # ... and at least this many times the nodes alive when reordering is turned on
CUDD_REORDER_SIFT = 4  # Cudd_ReorderingType in cudd.h
DISABLE_ENV = "HINDSIGHT_NO_CAPI"  # set to 1: use dd's own calls only
_POINTER = ctypes.sizeof(ctypes.c_void_p)
_MANAGER_OFFSET = 3 * _POINTER  # after ob_refcnt, ob_type and Cython's __pyx_vtab
_BDD_BASICSIZE = 7 * _POINTER  # those, the manager and three object fields
_FIELDS = ("vars", "_index_of_var", "_var_with_index")  # the object fields after the manager, in order
_NODE_OFFSET = 2  # dd's int(u) is the DdNode pointer plus 2 (0 and 1 name the constants in expressions)

_SIGNATURES: dict[str, tuple[Any, list[Any]]] = {
    "Cudd_ReadSize": (ctypes.c_int, [ctypes.c_void_p]),
    "Cudd_AutodynEnable": (None, [ctypes.c_void_p, ctypes.c_int]),
    "Cudd_AutodynDisable": (None, [ctypes.c_void_p]),
    "Cudd_ReduceHeap": (ctypes.c_int, [ctypes.c_void_p, ctypes.c_int, ctypes.c_int]),
    "Cudd_ReorderingStatus": (ctypes.c_int, [ctypes.c_void_p, ctypes.POINTER(ctypes.c_int)]),
    "Cudd_SetNextReordering": (None, [ctypes.c_void_p, ctypes.c_uint]),
    "Cudd_ReadNextReordering": (ctypes.c_uint, [ctypes.c_void_p]),
    "Cudd_ReadReorderings": (ctypes.c_uint, [ctypes.c_void_p]),
    "Cudd_ReadNodeCount": (ctypes.c_long, [ctypes.c_void_p]),
    "Cudd_bddIthVar": (ctypes.c_void_p, [ctypes.c_void_p, ctypes.c_int]),
    "Cudd_SetVarMap": (ctypes.c_int, [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_int]),
    "Cudd_bddVarMap": (ctypes.c_void_p, [ctypes.c_void_p, ctypes.c_void_p]),
    "Cudd_RegisterTerminationCallback": (None, [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p]),
    "Cudd_UnregisterTerminationCallback": (None, [ctypes.c_void_p]),
    "Cudd_ReadErrorCode": (ctypes.c_int, [ctypes.c_void_p]),
    "Cudd_ClearErrorCode": (None, [ctypes.c_void_p]),
    "Cudd_FirstCube": (
        ctypes.c_void_p,
        [ctypes.c_void_p, ctypes.c_void_p, ctypes.POINTER(ctypes.POINTER(ctypes.c_int)), ctypes.c_void_p],
    ),
    "Cudd_NextCube": (
        ctypes.c_int,
        [ctypes.c_void_p, ctypes.POINTER(ctypes.POINTER(ctypes.c_int)), ctypes.c_void_p],
    ),
    "Cudd_IsGenEmpty": (ctypes.c_int, [ctypes.c_void_p]),
    "Cudd_GenFree": (ctypes.c_int, [ctypes.c_void_p]),
}
# Cudd_ErrorType in cudd.h
_MEMORY_ERRORS = (1, 2, 3)  # CUDD_MEMORY_OUT, CUDD_TOO_MANY_NODES, CUDD_MAX_MEM_EXCEEDED
_TIME_ERRORS = (4, 5)  # CUDD_TIMEOUT_EXPIRED, CUDD_TERMINATION (our callback said stop)
_TERMINATION = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p)
_callbacks: dict[int, Any] = {}  # manager pointer -> its termination callback (ctypes must keep it alive)


def _cudd() -> Any:  # the ctypes library, or None
    """Return CUDD's C functions from dd's extension, or None where the layout check fails."""
    return _checked()[0]


def unavailable_reason() -> str | None:
    """Return why CUDD is reached only through dd's own calls (None: the direct calls are in effect)."""
    return _checked()[1]


@functools.cache
def _checked() -> tuple[Any, str | None]:
    """Load CUDD's C functions and run `self_test`: (the library, None) or (None, why not)."""
    if os.environ.get(DISABLE_ENV, "") not in ("", "0"):
        return None, f"{DISABLE_ENV} is set"
    try:
        import dd.cudd
    except ImportError:  # dd built without CUDD: the solver runs on dd.autoref (engine.py)
        return None, "dd was built without CUDD"
    if dd.cudd.BDD.__basicsize__ < _BDD_BASICSIZE:
        return None, f"dd {_dd_version()}'s BDD object is smaller than the layout checked"
    try:
        lib = ctypes.CDLL(dd.cudd.__file__)
        for name, (restype, argtypes) in _SIGNATURES.items():
            function = getattr(lib, name)
            function.restype, function.argtypes = restype, argtypes
    except (OSError, AttributeError) as error:
        return None, f"dd {_dd_version()}'s extension does not export CUDD's functions ({error})"
    problem = self_test(lib, dd.cudd.BDD)
    if problem is not None:
        return None, f"dd {_dd_version()}: {problem}"
    return lib, None


_TEST_MEMORY = 2**22  # bytes: the self-test's manager holds four variables
_TEST_CACHE = 2**8  # its computed table's slots


def self_test(lib: Any, bdd_type: Any) -> str | None:
    """Check the layout on a fresh manager against dd's and CUDD's answers; return what failed, or None.

    Only words inside the object are read before CUDD is called: the type pointer and the three object
    fields around the manager must be the objects dd gives, so the word between them is the manager.
    The manager is a small one: CUDD sizes a default manager's tables from the memory it may use, and
    making and freeing one took 16 ms of CPU (solving firefighting takes about 20), this one 0.02 ms.
    """
    bdd = bdd_type(memory_estimate=_TEST_MEMORY, initial_cache_size=_TEST_CACHE)
    bdd.declare("a", "b", "c")
    word, at = _words(bdd), _MANAGER_OFFSET // _POINTER
    fields = [id(getattr(bdd, field)) for field in _FIELDS]
    if word[1] != id(type(bdd)) or word[at + 1 : at + 1 + len(fields)] != fields:
        return "its BDD object has another layout than the one checked"
    manager = word[at]
    if not manager or lib.Cudd_ReadSize(manager) != 3:
        return "the manager found does not count the variables dd declared"
    bdd.declare("d")
    if lib.Cudd_ReadSize(manager) != 4:
        return "the manager found does not follow dd's declarations"
    for name in ("a", "b", "c", "d"):
        if lib.Cudd_bddIthVar(manager, bdd._index_of_var[name]) != int(bdd.var(name)) - _NODE_OFFSET:
            return "CUDD's variable nodes are not the ones dd names"
    return None


def _words(bdd: Any) -> list[int]:
    """Return the first pointer-sized words of a dd.cudd.BDD object (0 for NULL)."""
    count = _BDD_BASICSIZE // _POINTER
    return [ctypes.c_void_p.from_address(id(bdd) + i * _POINTER).value or 0 for i in range(count)]


def _dd_version() -> str:
    import dd

    return str(getattr(dd, "__version__", "?"))


def _manager(bdd: Any) -> int | None:
    """Return the `DdManager *` behind a dd.cudd.BDD, or None where its layout is not the checked one."""
    if type(bdd).__module__ != "dd.cudd" or type(bdd).__name__ != "BDD":
        return None
    lib = _cudd()
    if lib is None:
        return None
    pointer = ctypes.c_void_p.from_address(id(bdd) + _MANAGER_OFFSET).value
    if not pointer or lib.Cudd_ReadSize(pointer) != len(bdd.vars):
        return None
    return pointer


def live_nodes(bdd: Any) -> int:
    """Return the manager's live nodes: CUDD's running count (`Cudd_ReadNodeCount`), else dd's `len`.

    dd's `len(bdd)` is `Cudd_CheckZeroRef`, which walks the whole unique table, dead nodes included:
    46 ms a call on moving_obstacle 64x64_27glitches, 11 of its 96 CPU seconds under a profiler. The
    two counts agree once any node but a variable is alive (before, CUDD's counts the constant 1 and
    dd's does not), so the fixpoint's reorderings, which read them, are unchanged (tests/test_capi.py).
    """
    manager = _manager(bdd)
    if manager is None:
        return len(bdd)
    return int(_cudd().Cudd_ReadNodeCount(manager))


def enable_reordering(bdd: Any) -> None:
    """Turn dynamic reordering on: sifting, first past a threshold of live nodes (else dd's way)."""
    bdd.configure(reordering=True)
    manager = _manager(bdd)
    if manager is None:
        return
    lib = _cudd()
    lib.Cudd_AutodynEnable(manager, CUDD_REORDER_SIFT)
    first_reordering = max(FIRST_REORDERING, GROWTH * live_nodes(bdd))
    if lib.Cudd_ReadNextReordering(manager) < first_reordering:
        lib.Cudd_SetNextReordering(manager, first_reordering)


def next_reordering(bdd: Any, nodes: int) -> bool:
    """Put the next dynamic reordering at `nodes` live nodes; return whether the sifting is this module's."""
    if not tuned(bdd):
        return False
    _cudd().Cudd_SetNextReordering(_manager(bdd), nodes)
    return True


def reorderings(bdd: Any) -> int:
    """Return how many reorderings the manager has run (dynamic and asked for), or 0 without capi."""
    if not tuned(bdd):
        return 0
    return int(_cudd().Cudd_ReadReorderings(_manager(bdd)))


def sift(bdd: Any) -> None:
    """Sift now (plain sifting, the variable tree's groups as blocks), whatever dynamic reordering says.

    A sifting cut short by the termination callback (a timeout) leaves a valid order; the next
    operation then fails and the limits report it.
    """
    manager = _manager(bdd)
    if manager is None:
        bdd.reorder()
        return
    _cudd().Cudd_ReduceHeap(manager, CUDD_REORDER_SIFT, 1)


def set_max_memory(bdd: Any, limit: int) -> None:
    """Bound CUDD's memory (bytes): past it, an operation gives up (dd raises) instead of growing."""
    if type(bdd).__module__ == "dd.cudd":
        bdd.configure(max_memory=limit)


def set_deadline(bdd: Any, deadline: float | None) -> None:
    """Make CUDD give up any operation (or reordering) still running at `deadline` (time.monotonic()).

    CUDD polls a termination callback while it allocates nodes and while it sifts; ours compares the
    clock with the deadline. None removes it. Without the checked layout, nothing is installed (the
    solver then checks the clock between operations only).
    """
    manager = _manager(bdd)
    if manager is None:
        return
    lib = _cudd()
    if deadline is None:
        lib.Cudd_UnregisterTerminationCallback(manager)
        _callbacks.pop(manager, None)
        return
    clock = time.monotonic

    def expired(_: Any) -> int:
        return 1 if clock() > deadline else 0

    callback = _callbacks[manager] = _TERMINATION(expired)
    lib.Cudd_RegisterTerminationCallback(manager, ctypes.cast(callback, ctypes.c_void_p), None)


def error_cause(bdd: Any) -> str | None:
    """Return why CUDD's last operation gave up: "memory", "timeout", or None (no error, or another)."""
    manager = _manager(bdd)
    if manager is None:
        return None
    lib = _cudd()
    code = lib.Cudd_ReadErrorCode(manager)
    lib.Cudd_ClearErrorCode(manager)
    if code in _MEMORY_ERRORS:
        return "memory"
    if code in _TIME_ERRORS:
        return "timeout"
    return None


def cubes(bdd: Any, u: Any) -> list[list[int]] | None:
    """Return u's cubes (CUDD's generator) as lists indexed by variable index: 0, 1, or 2 (either).

    None where the checked layout is not there (the caller then enumerates through dd). Much faster
    than dd's generator when u has many cubes: no dictionary per cube. No BDD operation may run while
    the generator is open, and none does.
    """
    manager = _manager(bdd)
    if manager is None:
        return None
    lib = _cudd()
    size = lib.Cudd_ReadSize(manager)
    cube = ctypes.POINTER(ctypes.c_int)()
    value = ctypes.c_double()
    generator = lib.Cudd_FirstCube(manager, int(u) - _NODE_OFFSET, ctypes.byref(cube), ctypes.byref(value))
    if not generator:
        raise MemoryError("CUDD could not start its cube generator")
    found: list[list[int]] = []
    try:
        while not lib.Cudd_IsGenEmpty(generator):
            found.append(cube[:size])
            lib.Cudd_NextCube(generator, ctypes.byref(cube), ctypes.byref(value))
    finally:
        lib.Cudd_GenFree(generator)
    return found


def tuned(bdd: Any) -> bool:
    """Return whether `bdd` reorders by plain sifting (this module's setting reached CUDD)."""
    manager = _manager(bdd)
    if manager is None:
        return False
    method = ctypes.c_int()
    enabled = _cudd().Cudd_ReorderingStatus(manager, ctypes.byref(method))
    return bool(enabled) and method.value == CUDD_REORDER_SIFT


def primer(bdd: Any, renaming: Mapping[str, str]) -> Callable[[Any], Any]:
    """Return a function renaming each key of `renaming` to its value in a BDD that mentions only keys.

    The renaming becomes the manager's variable map (one per manager: a later call replaces it).
    """
    manager = _manager(bdd)
    if manager is None:
        if hasattr(bdd, "_swap"):  # dd.cudd on a layout we did not check
            swap = dict(renaming)
            return lambda u: bdd._swap(u, swap)
        both = {
            **{a: bdd.var(b) for a, b in renaming.items()},
            **{b: bdd.var(a) for a, b in renaming.items()},
        }
        return lambda u: bdd.let(both, u)  # dd.autoref: a simultaneous substitution
    lib = _cudd()
    size = len(renaming)
    sources = (ctypes.c_void_p * size)(*(lib.Cudd_bddIthVar(manager, bdd._index_of_var[v]) for v in renaming))
    targets = (ctypes.c_void_p * size)(
        *(lib.Cudd_bddIthVar(manager, bdd._index_of_var[v]) for v in renaming.values())
    )
    if lib.Cudd_SetVarMap(manager, sources, targets, size) != 1:
        raise MemoryError("CUDD could not store the variable map")
    var_map, wrap = lib.Cudd_bddVarMap, bdd._add_int

    def prime(u: Any) -> Any:
        node = var_map(manager, int(u) - _NODE_OFFSET)
        if not node:
            raise MemoryError("CUDD ran out of memory renaming a BDD")
        return wrap(node + _NODE_OFFSET)  # wrap references the node before any other CUDD call

    return prime
