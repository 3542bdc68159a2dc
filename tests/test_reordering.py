"""CUDD's reordering settings reach CUDD on the dd version they were checked on, and fall back elsewhere."""

from __future__ import annotations

import ctypes

import dd
import dd.autoref  # its BDD is pure Python: the fallback path
import pytest

from backends.solver import reordering
from backends.solver.encoding import BDD, encode_spec
from bench.grid import grid_spec

CHECKED = dd.__version__ in reordering._CHECKED_DD_VERSIONS


@pytest.mark.skipif(not CHECKED, reason=f"dd {dd.__version__} is not a version the layout was checked on")
def test_encoding_reorders_by_sifting_from_the_threshold() -> None:
    encoding = encode_spec(grid_spec(8, 2))
    bdd = encoding.bdd
    assert reordering.tuned(bdd)
    lib = reordering._cudd()
    manager = reordering._manager(bdd)
    assert manager is not None
    assert lib.Cudd_ReadNextReordering(manager) >= reordering.FIRST_REORDERING
    method = ctypes.c_int()
    assert lib.Cudd_ReorderingStatus(manager, ctypes.byref(method)) == 1
    assert method.value == reordering.CUDD_REORDER_SIFT


@pytest.mark.skipif(not CHECKED, reason=f"dd {dd.__version__} is not a version the layout was checked on")
def test_the_manager_pointer_is_checked_against_the_variable_count() -> None:
    bdd = BDD()
    bdd.declare("a", "b", "c")
    manager = reordering._manager(bdd)
    assert manager is not None
    assert reordering._cudd().Cudd_ReadSize(manager) == 3
    bdd.declare("d")
    assert reordering._cudd().Cudd_ReadSize(reordering._manager(bdd)) == 4


def test_reordering_off_stays_off() -> None:
    encoding = encode_spec(grid_spec(8, 2), reorder=False)
    assert encoding.bdd.configure()["reordering"] is False
    assert not reordering.tuned(encoding.bdd)


def test_other_managers_fall_back_to_dds_own_setting() -> None:
    bdd = dd.autoref.BDD()
    bdd.declare("a")
    reordering.enable(bdd)
    assert bdd.configure()["reordering"] is True
    assert not reordering.tuned(bdd)


@pytest.mark.skipif(not CHECKED, reason=f"dd {dd.__version__} is not a version the layout was checked on")
@pytest.mark.filterwarnings("ignore:Changed in `dd` version 0.5.7")  # statistics()["mem"] is in bytes
def test_a_bdd_growing_past_the_threshold_is_reordered() -> None:
    """x_i <-> x_{i+16}, pairs far apart in the declared order, needs 2**17 nodes unless reordered."""
    bdd = BDD()
    names = [f"v{i}" for i in range(32)]
    bdd.declare(*names)
    reordering.enable(bdd)
    u = bdd.true
    for i in range(16):
        u &= bdd.var(names[i]).equiv(bdd.var(names[i + 16]))
    assert bdd.statistics()["n_reorderings"] >= 1
    assert u.dag_size < 2**12
