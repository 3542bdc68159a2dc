"""Imports deferred to first use: `with deferring(names): import heavy_module`.

In: the names of modules that an import about to run would load but that the program may never use
(dd.cudd loads dd's pure Python BDDs, its JSON, pickle and expression-parser modules at load and calls
them only to copy, dump or parse BDDs; docs/solver.md, "Start-up"). Out: while the block
runs, a listed module that is not loaded yet is put into `sys.modules` as a stand-in whose own code
has not run; the first attribute read on it (`json.dumps`, `from json import dumps`, a submodule's
import) runs that code, once, and from then on it is the real module, the same object. Reading
`__spec__` does not load it (a later `import json` alone does not either: its first use does).

This is `importlib.util.LazyLoader`, with the lock Python 3.12 added to it: on 3.11 a second thread
reading the module while the first one loads it saw a half-built module. Imports that name no listed
module, and modules already loaded, are untouched; the finder is gone when the block ends (it sits on
`sys.meta_path` meanwhile, so another thread's import of a listed module is deferred too).
"""

from __future__ import annotations

import importlib.machinery
import sys
import threading
import types
from collections.abc import Collection, Iterator, Sequence
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any, cast

if TYPE_CHECKING:
    from importlib.abc import Loader  # importlib.abc itself costs 20 ms (importlib.resources)

__all__ = ["deferring", "is_deferred"]


@contextmanager
def deferring(names: Collection[str]) -> Iterator[None]:
    """Defer the modules named `names` that imports inside the block load (see the module docstring)."""
    finder = _DeferringFinder(frozenset(names))
    sys.meta_path.insert(0, finder)
    try:
        yield
    finally:
        sys.meta_path.remove(finder)


def is_deferred(module: types.ModuleType) -> bool:
    """Tell whether a module is a stand-in whose code has not run yet."""
    return type(module) is _DeferredModule


class _DeferringFinder:
    """A meta path finder that finds the listed modules as the other finders do, with a deferring loader."""

    def __init__(self, names: frozenset[str]) -> None:
        self.names = names

    def find_spec(
        self, name: str, path: Sequence[str] | None, target: types.ModuleType | None = None
    ) -> importlib.machinery.ModuleSpec | None:
        if name not in self.names:
            return None
        for finder in sys.meta_path:
            find = getattr(finder, "find_spec", None)
            if isinstance(finder, _DeferringFinder) or find is None:  # nested blocks: wrap once
                continue
            spec: importlib.machinery.ModuleSpec | None = find(name, path, target)
            if spec is not None:
                break
        else:
            return None
        if spec.loader is None or not hasattr(spec.loader, "exec_module"):
            return spec  # a namespace package or an old-style loader: loaded now, as usual
        spec.loader = cast("Loader", _DeferringLoader(spec.loader))
        return spec


class _DeferringLoader:
    """Creates the module as its real loader would, and leaves its code to run on first use."""

    def __init__(self, loader: Any) -> None:
        self.loader = loader

    def create_module(self, spec: importlib.machinery.ModuleSpec) -> types.ModuleType | None:
        created: types.ModuleType | None = self.loader.create_module(spec)
        return created

    def exec_module(self, module: types.ModuleType) -> None:
        spec = module.__spec__
        assert spec is not None
        spec.loader = self.loader
        module.__loader__ = self.loader
        spec.loader_state = {
            "dict": module.__dict__.copy(),  # what the import set, to tell what others set later
            "lock": threading.RLock(),
            "loading": False,
        }
        module.__class__ = _DeferredModule


_UNTOUCHED = frozenset({"__spec__"})


class _DeferredModule(types.ModuleType):
    """A module whose code runs on the first attribute read (then its class is ModuleType again)."""

    def __getattribute__(self, attr: str) -> Any:
        if attr in _UNTOUCHED:
            return types.ModuleType.__getattribute__(self, attr)
        spec = types.ModuleType.__getattribute__(self, "__spec__")
        state = spec.loader_state
        with state["lock"]:
            if type(self) is _DeferredModule:
                if state["loading"]:  # the module's own code (or an import circle) reads it while it runs
                    return types.ModuleType.__getattribute__(self, attr)
                state["loading"] = True
                own = types.ModuleType.__getattribute__(self, "__dict__")
                before = state["dict"]
                # what code set on the module since the import (a package's submodules), kept as in
                # an eager import, where they are set after the module's code ran
                set_since = {
                    key: value for key, value in own.items() if key not in before or before[key] is not value
                }
                try:
                    spec.loader.exec_module(self)
                finally:
                    state["loading"] = False
                own.update(set_since)
                object.__setattr__(self, "__class__", types.ModuleType)
        return getattr(self, attr)

    def __delattr__(self, attr: str) -> None:
        self.__getattribute__(attr)  # load first (and fail as usual on a missing attribute)
        types.ModuleType.__delattr__(self, attr)
