"""Synthesis for immediate actions (LTLMoP's `fastslow` compile option): a GR(1) spec in, the same spec
with the safety of the moment between a transition's actions and its motion out.

With immediate actions the robot's actions switch when a transition is chosen and its motion completes
later (Raman and Kress-Gazit, ICRA 2013). So between the two there is a moment where the sensors and
actions already have their new values while the robot is still in its old region. Every system safety
conjunct that relates a next action to the next region must hold then too: this pass adds its copy
with the region read now instead of next (the region bits unprimed), under the same provenance, so a
core points at the sentence. Conjuncts about motion alone (topology, "always not r", "stay") and about
actions alone are unchanged: the motion still completes, and a copy of them would be the same formula.
A spec with no sentence tying an action to a region (Listing 2) is left exactly as it was.
"""

from __future__ import annotations

from dataclasses import replace

from hindsight.compiler import gr1


def add_intermediate_safety(spec: gr1.Spec) -> gr1.Spec:
    """Return the spec with, after each action-and-region safety conjunct, its copy on the old region."""
    if spec.regions is None:
        return spec
    bits = frozenset(spec.regions.bits)
    actions = frozenset(v.name for v in spec.variables if v.kind == "action")
    safety: list[gr1.Conjunct] = []
    for conjunct in spec.sys_safety:
        safety.append(conjunct)
        primed = {name for name, is_primed in gr1.atoms(conjunct.formula) if is_primed}
        if primed & actions and primed & bits:
            moment = gr1.Conjunct(
                _region_now(conjunct.formula, bits),
                replace(conjunct.provenance, note=_note(conjunct.provenance.note)),
            )
            safety.append(moment)
    return replace(spec, sys_safety=tuple(safety))


def _note(note: str) -> str:
    moment = "fastslow: also while the actions have switched and the robot is still in its old region"
    return f"{note}; {moment}" if note else moment


def _region_now(formula: gr1.Formula, bits: frozenset[str]) -> gr1.Formula:
    """Return the formula with each primed region bit read at the current step."""

    def now(node: gr1.Formula) -> gr1.Formula:
        if isinstance(node, gr1.Next):
            return after(node.arg)
        return gr1.map_children(node, now)

    def after(node: gr1.Formula) -> gr1.Formula:
        if isinstance(node, gr1.Var):
            return node if node.name in bits else gr1.Next(node)
        if isinstance(node, gr1.Next):  # one next step in the fragment
            return after(node.arg)
        return gr1.map_children(node, after)

    return now(formula)
