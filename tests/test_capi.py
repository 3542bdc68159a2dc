"""CUDD's settings reach CUDD where the layout self-test passes; elsewhere dd's own calls stand in."""

from __future__ import annotations

import ctypes
import random

import dd
import dd.autoref  # its BDD is pure Python: the fallback path
import pytest

from bench.grid import grid_spec
from hindsight.backends.solver import capi
from hindsight.backends.solver.encoding import BDD, encode_spec

CHECKED = capi.unavailable_reason() is None


@pytest.mark.skipif(not CHECKED, reason=f"capi is off: {capi.unavailable_reason()}")
def test_encoding_reorders_by_sifting_from_the_threshold() -> None:
    encoding = encode_spec(grid_spec(8, 2))
    bdd = encoding.bdd
    assert capi.tuned(bdd)
    lib = capi._cudd()
    manager = capi._manager(bdd)
    assert manager is not None
    assert lib.Cudd_ReadNextReordering(manager) >= capi.FIRST_REORDERING
    method = ctypes.c_int()
    assert lib.Cudd_ReorderingStatus(manager, ctypes.byref(method)) == 1
    assert method.value == capi.CUDD_REORDER_SIFT


@pytest.mark.skipif(not CHECKED, reason=f"capi is off: {capi.unavailable_reason()}")
def test_the_manager_pointer_is_checked_against_the_variable_count() -> None:
    bdd = BDD()
    bdd.declare("a", "b", "c")
    manager = capi._manager(bdd)
    assert manager is not None
    assert capi._cudd().Cudd_ReadSize(manager) == 3
    bdd.declare("d")
    assert capi._cudd().Cudd_ReadSize(capi._manager(bdd)) == 4


@pytest.mark.skipif(not CHECKED, reason=f"capi is off: {capi.unavailable_reason()}")
def test_the_live_node_count_is_dds_own() -> None:
    # CUDD's running count against dd's walk of the unique table, with dead nodes in it and after a
    # sifting: the fixpoint's reorderings read it, so it must be the same number. (They differ by the
    # constant 1 while nothing but variables is alive, which a solve never sees.)
    rng = random.Random(3)
    bdd = BDD()
    names = [f"v{k}" for k in range(12)]
    bdd.declare(*names)
    kept = [bdd.var("v0") & bdd.var("v1")]
    for step in range(200):
        u = bdd.var(rng.choice(names))
        for _ in range(6):
            v = bdd.var(rng.choice(names))
            u = u & v if rng.random() < 0.5 else u.equiv(~v)
        if rng.random() < 0.3:
            kept.append(u)  # the others die at once
        if step % 50 == 0:
            capi.sift(bdd)
        assert capi.live_nodes(bdd) == len(bdd)
    assert len(bdd) > 12


def test_reordering_off_stays_off() -> None:
    encoding = encode_spec(grid_spec(8, 2), reorder=False)
    assert encoding.bdd.configure()["reordering"] is False
    assert not capi.tuned(encoding.bdd)


def test_other_managers_fall_back_to_dds_own_setting() -> None:
    bdd = dd.autoref.BDD()
    bdd.declare("a")
    capi.enable_reordering(bdd)
    assert bdd.configure()["reordering"] is True
    assert not capi.tuned(bdd)


@pytest.mark.skipif(not CHECKED, reason=f"capi is off: {capi.unavailable_reason()}")
@pytest.mark.filterwarnings("ignore:Changed in `dd` version 0.5.7")  # statistics()["mem"] is in bytes
def test_a_bdd_growing_past_the_threshold_is_reordered() -> None:
    """x_i <-> x_{i+16}, pairs far apart in the declared order, needs 2**17 nodes unless reordered."""
    bdd = BDD()
    names = [f"v{i}" for i in range(32)]
    bdd.declare(*names)
    capi.enable_reordering(bdd)
    u = bdd.true
    for i in range(16):
        u &= bdd.var(names[i]).equiv(bdd.var(names[i + 16]))
    assert bdd.statistics()["n_reorderings"] >= 1
    assert u.dag_size < 2**12


@pytest.mark.parametrize("seed", range(20))
def test_priming_through_the_variable_map_is_dds_swap(seed: int) -> None:
    rng = random.Random(seed)
    bdd = BDD()
    names = [f"v{i}" for i in range(6)]
    for name in names:
        bdd.declare(name, f"{name}'")
    prime = capi.primer(bdd, {name: f"{name}'" for name in names})
    capi.enable_reordering(bdd)
    for _ in range(10):
        u = bdd.false
        for _ in range(rng.randrange(1, 6)):
            u |= bdd.cube({name: rng.random() < 0.5 for name in rng.sample(names, rng.randrange(1, 6))})
        swapped = bdd._swap(u, {name: f"{name}'" for name in names})
        assert prime(u) == swapped
        assert prime(prime(u)) == u
    assert prime(bdd.true) == bdd.true and prime(bdd.false) == bdd.false


def test_without_the_checked_layout_both_fall_back_to_dd(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(capi, "_manager", lambda bdd: None)
    bdd = BDD()
    bdd.declare("a", "a'", "b", "b'")
    prime = capi.primer(bdd, {"a": "a'", "b": "b'"})
    assert prime(bdd.add_expr("a & ~b")) == bdd.add_expr("a' & ~b'")
    capi.enable_reordering(bdd)
    assert bdd.configure()["reordering"] is True
    assert not capi.tuned(bdd)


def test_the_self_test_passes_on_the_locked_dd() -> None:
    """uv.lock pins dd exactly; on that version the direct calls must be in effect."""
    assert dd.__version__ == "0.6.0"
    assert capi.unavailable_reason() is None
    assert capi.self_test(capi._cudd(), BDD) is None


@pytest.mark.parametrize("words", [1, -1])
def test_the_self_test_refuses_a_shifted_layout(monkeypatch: pytest.MonkeyPatch, words: int) -> None:
    """A manager one word later or earlier (another dd's struct) fails before CUDD is called on it."""
    lib = capi._cudd()
    assert lib is not None
    monkeypatch.setattr(capi, "_MANAGER_OFFSET", capi._MANAGER_OFFSET + words * capi._POINTER)
    assert capi.self_test(lib, BDD) == "its BDD object has another layout than the one checked"


@pytest.mark.skipif(not CHECKED, reason=f"capi is off: {capi.unavailable_reason()}")
def test_a_cpre_caught_by_the_dynamic_net_gives_sifting_back_to_cudd() -> None:
    """Between Y steps the fixpoint sifts itself and keeps CUDD's net far off; a reordering it did not
    ask for (the net caught a cpre) hands reordering back to CUDD's usual threshold for good."""
    from hindsight.backends.solver.fixpoint import DYNAMIC_GROWTH, _Sifting

    encoding = encode_spec(grid_spec(8, 2))
    bdd = encoding.bdd
    manager = capi._manager(bdd)
    sifting = _Sifting(bdd)
    sifting.start()
    sifting.step()  # nothing grew: no sifting of its own, the net stays at 16x
    assert sifting.on
    assert capi._cudd().Cudd_ReadNextReordering(manager) == int(DYNAMIC_GROWTH * len(bdd))
    before = capi.reorderings(bdd)
    capi.sift(bdd)  # as CUDD's net would, inside a step
    assert capi.reorderings(bdd) == before + 1
    sifting.step()
    assert not sifting.on
    assert capi._cudd().Cudd_ReadNextReordering(manager) == max(capi.FIRST_REORDERING, 2 * len(bdd))
    sifting.step()  # and it stays CUDD's
    assert capi._cudd().Cudd_ReadNextReordering(manager) == max(capi.FIRST_REORDERING, 2 * len(bdd))
