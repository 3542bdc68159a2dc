"""The thesis's Listings 3 and 4 compared: their GR(1) after renaming memories, conjunct by conjunct."""

from __future__ import annotations

import itertools
from pathlib import Path

from hindsight.compiler import gr1
from hindsight.compiler.pipeline import compile_file

ROOT = Path(__file__).resolve().parent.parent
RENAME = {
    "m_check_in_desk": "memo_check_in",
    "m_truck": "memo_truck",
    "m_loading_dock": "memo_dock",
    "m_customer_order": "memo_customer",
    "m_order_kitchen": "memo_order",
}


def lowered(name: str) -> gr1.Spec:
    """Compile a thesis spec up to lower_to_gr1 (regions still one variable each)."""
    path = ROOT / "specs" / "thesis" / f"{name}.spec"
    from hindsight.compiler.pipeline import compile_source
    from hindsight.compiler.source import Source

    return compile_source(Source(str(path), path.read_text()), stop_after="lower_to_gr1").lowered


def meaning(formula: gr1.Formula) -> tuple[tuple[tuple[str, bool], ...], tuple[bool, ...]]:
    """Return a canonical form of a formula: its atoms and its truth table over them."""
    atoms = tuple(sorted(set(gr1.atoms(formula))))
    table = []
    for values in itertools.product((False, True), repeat=len(atoms)):
        now = {name: value for (name, primed), value in zip(atoms, values, strict=True) if not primed}
        after = {name: value for (name, primed), value in zip(atoms, values, strict=True) if primed}
        now.update({name: False for name, _ in atoms if name not in now})
        after.update({name: False for name, _ in atoms if name not in after})
        table.append(gr1.evaluate(formula, now, after))
    return atoms, tuple(table)


def conjuncts(spec: gr1.Spec, part: gr1.Part) -> set[tuple[tuple[tuple[str, bool], ...], tuple[bool, ...]]]:
    rename = gr1.map_vars
    return {
        meaning(rename(c.formula, lambda v: gr1.Var(RENAME.get(v.name, v.name)))) for c in spec.part(part)
    }


def test_listing3_and_listing4_differ_only_in_the_dock_memory() -> None:
    listing3, listing4 = lowered("listing3_restaurant"), lowered("listing4_restaurant")
    for part in ("env_init", "env_safety", "env_liveness"):
        assert conjuncts(listing3, part) == conjuncts(listing4, part), part
    # Listing 3's "After the first time ... go to loading_dock" (*5) remembers a dock visit made *after*
    # the truck, in a memory of its own; Listing 4 reuses memo_dock, which any dock visit sets.
    only3 = conjuncts(listing3, "sys_safety") - conjuncts(listing4, "sys_safety")
    assert {atoms for atoms, _ in only3} == {
        (
            ("loading_dock", True),
            ("m_truck_loading_dock", False),
            ("m_truck_loading_dock", True),
            ("memo_truck", True),
        )
    }
    assert conjuncts(listing4, "sys_safety") <= conjuncts(listing3, "sys_safety")
    goals3 = conjuncts(listing3, "sys_liveness") - conjuncts(listing4, "sys_liveness")
    goals4 = conjuncts(listing4, "sys_liveness") - conjuncts(listing3, "sys_liveness")
    assert {atoms for atoms, _ in goals3} == {(("m_truck_loading_dock", False), ("memo_truck", False))}
    assert {atoms for atoms, _ in goals4} == {(("memo_dock", False), ("memo_truck", False))}


def test_example1_gives_the_thesis_formulas() -> None:
    spec = compile_file(ROOT / "specs" / "thesis" / "example1_search_and_rescue.spec").spec
    assert spec is not None
    lowered_spec = lowered("example1_search_and_rescue")
    goals = [gr1.show(c.formula) for c in lowered_spec.sys_liveness]
    assert goals == ["!guide -> r2", "!guide -> r3", "guide -> r0 | r1"]
    assert [(r.sensor, r.group) for r in spec.resynthesis] == [
        ("safe_new_region", "Safe"),
        ("dangerous_new_region", "Dangerous"),
    ]


def run_states(scenario_name: str) -> list[tuple[float, str, tuple[str, ...]]]:
    """Run a thesis scenario; each state entered: time, region, outputs under Listing 4's names."""
    from hindsight.backends.solver import Realizable, solve
    from hindsight.runtime.prepare import open_scenario
    from hindsight.runtime.run import run

    scenario = open_scenario(ROOT / "specs" / "thesis" / f"{scenario_name}.scenario.yaml")
    result = solve(scenario.compilation.spec)
    assert isinstance(result, Realizable) and result.automaton is not None
    trace = run(scenario, result.automaton, scenario.compilation.spec)
    assert trace.end == "duration"
    return [
        (
            event.t,
            str(event.detail["region"]),
            tuple(sorted(RENAME.get(str(o), str(o)) for o in event.detail["outputs"])),  # type: ignore[union-attr]
        )
        for event in trace.events
        if event.kind == "state"
    ]


def test_listing4_runs_the_restaurant_scenario_as_listing3_does() -> None:
    """Same events, same moves and the same memories at the same times; only *5's own dock memory,
    set at the dock after the truck, is Listing 3's alone (this run does not tell the two apart)."""
    listing3, listing4 = run_states("listing3_restaurant"), run_states("listing4_restaurant")
    without = [
        (t, region, tuple(o for o in outputs if o != "m_truck_loading_dock"))
        for t, region, outputs in listing3
    ]
    assert without == listing4
    dock = next(t for t, region, _ in listing4 if region == "loading_dock")
    assert all(("m_truck_loading_dock" in outputs) == (t >= dock) for t, _, outputs in listing3)


def test_a_mission_where_listing3_is_unrealizable_and_listing4_realizable() -> None:
    """The truck pulls in only while the robot is at the dock and then closes it: Listing 4's memo_dock
    is set by the visit before the truck, Listing 3's *5 memory needs one after it, which never comes."""
    from hindsight.backends.solver import Realizable, Unrealizable, solve

    traps = ROOT / "specs" / "traps"
    listing3 = compile_file(traps / "dock_closed_listing3.spec").spec
    listing4 = compile_file(traps / "dock_closed_listing4.spec").spec
    assert isinstance(solve(listing3), Unrealizable)
    assert isinstance(solve(listing4), Realizable)
    # Without *5 (line 2) Listing 3's version is realizable again: that sentence is the difference.
    text = (traps / "dock_closed_listing3.spec").read_text()
    without_star5 = "\n".join(
        line for line in text.splitlines() if not line.startswith("After the first time")
    )
    from hindsight.compiler.pipeline import compile_source
    from hindsight.compiler.source import Source

    spec = compile_source(Source(str(traps / "dock_closed_listing3.spec"), without_star5 + "\n")).spec
    assert isinstance(solve(spec), Realizable)
