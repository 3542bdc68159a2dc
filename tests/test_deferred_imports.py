"""compiler/deferred_imports.py: a module imported under `deferring` runs its code on first use, once.

The modules are real files written for each test; each test removes them from sys.modules after.
"""

from __future__ import annotations

import importlib
import sys
import threading
from collections.abc import Iterator
from pathlib import Path

import pytest

from hindsight.compiler.deferred_imports import deferring, is_deferred


@pytest.fixture
def modules(tmp_path: Path) -> Iterator[Path]:
    """A directory on sys.path for the test's modules, each of which counts its runs in `runs.txt`."""
    sys.path.insert(0, str(tmp_path))
    before = set(sys.modules)
    try:
        yield tmp_path
    finally:
        sys.path.remove(str(tmp_path))
        for name in set(sys.modules) - before:
            del sys.modules[name]
        importlib.invalidate_caches()


def _write(directory: Path, relative: str, body: str = "") -> None:
    path = directory / relative
    path.parent.mkdir(parents=True, exist_ok=True)
    runs = directory / "runs.txt"
    path.write_text(
        f"with open({str(runs)!r}, 'a') as _runs:\n    _runs.write(__name__ + '\\n')\n{body}",
        encoding="utf-8",
    )


def _runs(directory: Path) -> list[str]:
    runs = directory / "runs.txt"
    return runs.read_text(encoding="utf-8").split() if runs.exists() else []


def test_code_runs_on_first_attribute_read_once(modules: Path) -> None:
    _write(modules, "deferred_probe_a.py", "VALUE = 42\ndef twice(x):\n    return 2 * x\n")
    _write(modules, "deferred_probe_user.py", "import deferred_probe_a\nUSER = True\n")
    with deferring(["deferred_probe_a"]):
        import deferred_probe_user  # imports deferred_probe_a, which is deferred
    assert deferred_probe_user.USER and _runs(modules) == ["deferred_probe_user"]
    stand_in = sys.modules["deferred_probe_a"]
    assert is_deferred(stand_in) and stand_in.__spec__ is not None and is_deferred(stand_in)
    import deferred_probe_a  # an import statement alone does not run it either

    assert is_deferred(deferred_probe_a) and _runs(modules) == ["deferred_probe_user"]
    assert deferred_probe_a.VALUE == 42
    from deferred_probe_a import twice

    assert twice(3) == 6 and deferred_probe_a is stand_in is sys.modules["deferred_probe_a"]
    assert not is_deferred(stand_in) and type(stand_in) is type(sys)
    assert _runs(modules) == ["deferred_probe_user", "deferred_probe_a"]


def test_only_named_modules_inside_the_block(modules: Path) -> None:
    _write(modules, "deferred_probe_b.py")
    _write(modules, "deferred_probe_c.py")
    _write(modules, "deferred_probe_d.py")
    with deferring(["deferred_probe_b", "deferred_probe_d"]):
        import deferred_probe_b
        import deferred_probe_c
    import deferred_probe_d  # after the block: an ordinary import

    assert is_deferred(deferred_probe_b)
    assert not is_deferred(deferred_probe_c) and not is_deferred(deferred_probe_d)
    assert sorted(_runs(modules)) == ["deferred_probe_c", "deferred_probe_d"]
    assert not any(type(finder).__name__ == "_DeferringFinder" for finder in sys.meta_path)


def test_a_submodule_loads_its_deferred_package_first(modules: Path) -> None:
    _write(modules, "deferred_probe_pkg/__init__.py", "NAME = 'package'\n")
    _write(modules, "deferred_probe_pkg/sub.py", "from deferred_probe_pkg import NAME\nSUB = NAME + '.sub'\n")
    with deferring(["deferred_probe_pkg"]):
        import deferred_probe_pkg
    assert is_deferred(deferred_probe_pkg) and _runs(modules) == []
    import deferred_probe_pkg.sub

    assert deferred_probe_pkg.sub.SUB == "package.sub" and deferred_probe_pkg.NAME == "package"
    assert _runs(modules) == ["deferred_probe_pkg", "deferred_probe_pkg.sub"]


def test_threads_reading_at_once_see_the_whole_module(modules: Path) -> None:
    # the module's code takes a while: on Python 3.11's LazyLoader, a second reader saw a half-built module
    _write(modules, "deferred_probe_slow.py", "import time\ntime.sleep(0.05)\nLAST = 'done'\n")
    with deferring(["deferred_probe_slow"]):
        import deferred_probe_slow
    seen: list[str] = []
    start = threading.Barrier(8)

    def read() -> None:
        start.wait()
        seen.append(deferred_probe_slow.LAST)

    threads = [threading.Thread(target=read) for _ in range(8)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert seen == ["done"] * 8 and _runs(modules) == ["deferred_probe_slow"]


def test_an_error_in_the_module_surfaces_on_first_use(modules: Path) -> None:
    _write(modules, "deferred_probe_bad.py", "raise ImportError('needs something missing')\n")
    with deferring(["deferred_probe_bad"]):
        import deferred_probe_bad
    with pytest.raises(ImportError, match="needs something missing"):
        _ = deferred_probe_bad.ANYTHING
    assert is_deferred(deferred_probe_bad)  # not half-loaded: the next use tries again


def test_nested_blocks_defer_once(modules: Path) -> None:
    _write(modules, "deferred_probe_nested.py", "VALUE = 'ran'\n")
    _write(modules, "deferred_probe_outer.py", "OUTER = 'ran'\n")
    with deferring(["deferred_probe_nested", "deferred_probe_outer"]), deferring(["deferred_probe_nested"]):
        import deferred_probe_nested
        import deferred_probe_outer
    assert is_deferred(deferred_probe_nested) and is_deferred(deferred_probe_outer) and _runs(modules) == []
    assert deferred_probe_nested.VALUE == "ran" and deferred_probe_outer.OUTER == "ran"
    assert _runs(modules) == ["deferred_probe_nested", "deferred_probe_outer"]
