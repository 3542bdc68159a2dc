"""collect_resynthesis: the mission's re-synthesis rules (thesis Section 4.2.1), read off its sentences.

In: `ir.Spec`. Out: the rules, `gr1.Resynthesis(sensor, group)`, each once, in sentence order; nothing
is rewritten. `If you are sensing S then do re-synthesize (and add it to G)` makes S a new-region
sensor: when S fires the runtime re-synthesizes, and the region S found joins G. An `add to` whose
condition names no sensor is an error (which sensor finds the region?). `resynthesizes` tells
lower_to_gr1 which requirements are such rules: their condition reads the next step even when the
sensor is a bare name (formula 4.1, `S' -> resynthesize'`).
"""

from __future__ import annotations

from hindsight.compiler import gr1, ir, walk
from hindsight.compiler import syntax as s
from hindsight.compiler.diagnostics import Diagnostics
from hindsight.compiler.errorcodes import ADD_TO_NEEDS_SENSOR
from hindsight.compiler.names import RESYNTHESIZE


def collect_resynthesis(spec: ir.Spec, diagnostics: Diagnostics) -> tuple[gr1.Resynthesis, ...]:
    """Return the re-synthesis rule of every sentence that re-synthesizes, each distinct rule once."""
    # Environment memories are inputs like sensors, as lower_to_gr1 reads them.
    sensors = {d.name for d in spec.header.sensors} | {m.name for m in spec.memories if m.side == "env"}
    rules: list[gr1.Resynthesis] = []
    for sentence in spec.sentences:
        rule = _rule(sentence.body, sensors, spec, diagnostics)
        if rule is not None:
            rules.append(rule)
    return tuple(dict.fromkeys(rules))


def resynthesizes(req: ir.Req) -> bool:
    """Tell whether a requirement is `do re-synthesize ...` (`do not re-synthesize` is no rule)."""
    target = walk.req_expr(req)
    if target is None or (isinstance(req, s.Safety) and isinstance(req.expr, s.Not)):
        return False
    return any(name.name == RESYNTHESIZE for name in walk.names(target))


def _rule(
    body: ir.Body, sensors: set[str], spec: ir.Spec, diagnostics: Diagnostics
) -> gr1.Resynthesis | None:
    match body:
        case s.Requirement(req):
            cond = None
        case s.IfThen(cond, req) | s.IfAndOnlyIf(req, cond):
            pass
        case _:
            return None
    target = walk.req_expr(req)
    if target is None or not resynthesizes(req):
        return None
    groups = walk.added_groups(target)
    found: list[str] = (
        [name.name for name in walk.names(cond) if name.name in sensors] if cond is not None else []
    )
    if found:
        return gr1.Resynthesis(found[0], groups[0].group.name if groups else None)
    if groups:
        diagnostics.error(
            ADD_TO_NEEDS_SENSOR,
            "'add to' needs a condition naming the sensor that finds the new region",
            spec.source,
            groups[0].span,
            "write 'If you are sensing <new-region sensor> then do re-synthesize and add it to <group>'",
        )
    return None
