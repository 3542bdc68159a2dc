"""CUDD's dynamic variable reordering as the solver uses it: plain sifting, first run at 20,000 live nodes.

`dd.cudd` turns reordering on as group sifting from CUDD's default first threshold of 4,004 live nodes
and offers no way to change either. Both cost us: on the grid benchmark the early reorderings (made
while a single cpre's intermediate products are alive) pick orders that make the rest of the fixpoint
2-3x slower, and plain sifting beat group sifting on every bench file (docs/solver.md, "Speed"). So
`enable(bdd)` reaches CUDD's C API, which dd's extension module exports, through ctypes:
`Cudd_AutodynEnable(manager, CUDD_REORDER_SIFT)` and `Cudd_SetNextReordering(manager, 20000)`.

The `DdManager *` is the first field of dd's `BDD` object after Cython's vtable pointer. That layout is
private to dd, so it is used only on the dd versions it was checked on and when the object has the
expected size; anywhere else `enable` falls back to dd's own `configure(reordering=True)`, the same
verdicts and strategies at dd's speed. `tuned(bdd)` says which of the two is in effect.
"""

from __future__ import annotations

import ctypes
import functools
from typing import Any

FIRST_REORDERING = 20_000  # live nodes before the first reordering at least (CUDD's default: 4,004)
GROWTH = 2  # ... and at least this many times the nodes alive when reordering is turned on
CUDD_REORDER_SIFT = 4  # Cudd_ReorderingType in cudd.h
_CHECKED_DD_VERSIONS = ("0.6.0",)
_MANAGER_OFFSET = 3 * ctypes.sizeof(ctypes.c_void_p)  # after ob_refcnt, ob_type and Cython's __pyx_vtab
_BDD_BASICSIZE = 7 * ctypes.sizeof(ctypes.c_void_p)  # those, the manager and three object fields


@functools.cache
def _cudd() -> Any | None:
    """Return CUDD's C functions from dd's extension (imported already by `encoding`), or None."""
    import dd
    import dd.cudd

    if dd.__version__ not in _CHECKED_DD_VERSIONS or dd.cudd.BDD.__basicsize__ != _BDD_BASICSIZE:
        return None
    try:
        lib = ctypes.CDLL(dd.cudd.__file__)
        signatures = {
            "Cudd_ReadSize": (ctypes.c_int, [ctypes.c_void_p]),
            "Cudd_AutodynEnable": (None, [ctypes.c_void_p, ctypes.c_int]),
            "Cudd_ReorderingStatus": (ctypes.c_int, [ctypes.c_void_p, ctypes.POINTER(ctypes.c_int)]),
            "Cudd_SetNextReordering": (None, [ctypes.c_void_p, ctypes.c_uint]),
            "Cudd_ReadNextReordering": (ctypes.c_uint, [ctypes.c_void_p]),
        }
        for name, (restype, argtypes) in signatures.items():
            function = getattr(lib, name)
            function.restype, function.argtypes = restype, argtypes
    except (OSError, AttributeError):
        return None
    return lib


def _manager(bdd: Any) -> int | None:
    """Return the `DdManager *` behind a dd.cudd.BDD, or None where its layout is not the checked one."""
    lib = _cudd()
    if lib is None or type(bdd).__module__ != "dd.cudd" or type(bdd).__name__ != "BDD":
        return None
    pointer = ctypes.c_void_p.from_address(id(bdd) + _MANAGER_OFFSET).value
    if not pointer or lib.Cudd_ReadSize(pointer) != len(bdd.vars):
        return None
    return pointer


def enable(bdd: Any) -> None:
    """Turn dynamic reordering on: sifting, first once the live nodes grow past a threshold (else dd's way).

    The threshold is `FIRST_REORDERING` nodes or `GROWTH` times the nodes alive now (the spec's own
    BDDs, when called after the encoding), whichever is larger.
    """
    bdd.configure(reordering=True)
    manager = _manager(bdd)
    if manager is None:
        return
    lib = _cudd()
    lib.Cudd_AutodynEnable(manager, CUDD_REORDER_SIFT)
    first_reordering = max(FIRST_REORDERING, GROWTH * len(bdd))
    if lib.Cudd_ReadNextReordering(manager) < first_reordering:
        lib.Cudd_SetNextReordering(manager, first_reordering)


def disable(bdd: Any) -> None:
    bdd.configure(reordering=False)


def tuned(bdd: Any) -> bool:
    """Return whether `bdd` reorders by plain sifting (this module's setting reached CUDD)."""
    manager = _manager(bdd)
    if manager is None:
        return False
    method = ctypes.c_int()
    enabled = _cudd().Cudd_ReorderingStatus(manager, ctypes.byref(method))
    return bool(enabled) and method.value == CUDD_REORDER_SIFT
