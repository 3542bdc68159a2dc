"""Load dd's BDD modules: CUDD's (`import_cudd`, None when dd was built without it) or the pure Python one.

The solver's engine (solver/engine.py) and the independent checkers (verifier/symbolic.py, ranks.py)
load dd through here, so that both leave networkx out where nothing can notice
(docs/decisions/0107-dd-without-networkx.md): this module holds no BDD logic, only the import.
"""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Iterator
from typing import Any


@contextlib.contextmanager
def without_networkx() -> Iterator[None]:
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


def import_cudd() -> Any | None:
    """Import dd.cudd, or return None when dd was built without CUDD."""
    try:
        with without_networkx():
            import dd.cudd
    except ImportError:
        return None
    return dd.cudd


def import_autoref() -> Any:
    """Import dd.autoref (dd's pure Python BDDs), without networkx where nothing can notice."""
    with without_networkx():
        import dd.autoref
    return dd.autoref
