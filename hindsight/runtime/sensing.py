"""Which sensors a run latches: a spec in, the sensors its memory sentences track out.

A memory sentence ("After you have sensed delivery, ...", "After each time you have sensed request,
...") asks whether a sensor was ever true, and its memory is set when the sensor is true at a discrete
step. A pulse that begins and ends while the robot drives between two steps would never be seen, so
the run latches such a sensor: a rise seen between two steps is given to the next step
(docs/runtime.md, "Latched and level sensors"). The tracked sensors are those in the set part of a
memory rule, `m' <-> ((set' | m) & !reset')`; a sensor only in a reset part ("until you are sensing
order") is read in the present tense and is not tracked by that rule.
"""

from __future__ import annotations

from hindsight.compiler import gr1


def tracked_sensors(spec: gr1.Spec) -> frozenset[str]:
    """Return the sensors that a memory rule of the spec sets its memory on."""
    sensors = {v.name for v in spec.variables if v.kind == "sensor"}
    tracked: set[str] = set()
    for conjunct in (*spec.sys_safety, *spec.env_safety):
        if conjunct.provenance.origin != "memory":
            continue
        tracked |= {name for name, _ in gr1.atoms(_set_part(conjunct.formula)) if name in sensors}
    return frozenset(tracked)


def _set_part(rule: gr1.Formula) -> gr1.Formula:
    """Return the set part of `m' <-> ((set' | m) & !reset')` (the whole rule if it has another form)."""
    if not (isinstance(rule, gr1.Iff) and isinstance(rule.left, gr1.Next)):
        return rule
    memory = rule.left.arg
    update = rule.right
    candidates = update.args if isinstance(update, gr1.And) else (update,)
    for part in candidates:
        if isinstance(part, gr1.Or) and memory in part.args:
            return gr1.disj(arg for arg in part.args if arg != memory)
    return rule
