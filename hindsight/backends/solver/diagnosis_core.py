"""A minimal unrealizable core: the fewest user sentences whose guarantees, with everything fixed, still lose.

In: a `gr1.Spec` and its `ConjunctBdds`. Out: a `Core` found by delta debugging (Zeller's ddmin) over the
removable units: a user sentence is one unit (all of its system conjuncts), a conjunct read from a slugsin
or GR(1) file without a sentence is one unit. Kept fixed: environment assumptions, map topology and region
encoding, and under robotics semantics the robot's start (there it only says which starts must be won).
"""

from __future__ import annotations

import re
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from hindsight.backends.solver.diagnosis_game import ConjunctBdds, safety_region, winning_region
from hindsight.backends.solver.encoding import Function
from hindsight.compiler import gr1

FIXED_ORIGINS = frozenset({"topology", "encoding"})
SYSTEM_PARTS: tuple[gr1.Part, ...] = ("sys_init", "sys_safety", "sys_liveness")
TEXT_LIMIT = 100  # a formula shown in place of a sentence is cut here

UnitKey = tuple[str, int] | tuple[str, str, int]  # ("sentence", index) or ("conjunct", part, position)


@dataclass(frozen=True, slots=True)
class Unit:
    """A removable piece of a spec: its sentence (or file line) and the conjuncts it contributes."""

    key: UnitKey
    sentence: int | None
    line: int | None
    text: str
    conjuncts: tuple[tuple[gr1.Part, int], ...]


@dataclass(frozen=True, slots=True)
class Core:
    """Units that lose together, and other such sets found; `minimal` when each was checked 1-minimal.

    `units` is the smallest core found (ties: the earliest sentences); `alternatives` are the other
    minimal cores found, `complete` when no further core exists (every way of breaking all known
    cores was solved and won). `shared` are the units in every core found: editing one of them may
    fix the spec at once.
    """

    units: tuple[Unit, ...]
    alternatives: tuple[tuple[Unit, ...], ...]
    shared: tuple[Unit, ...]
    fixed: tuple[Unit, ...]  # sentences kept throughout (environment assumptions, the robot's start)
    has_map: bool  # map topology and region encoding were kept throughout too
    minimal: bool
    complete: bool
    solver_calls: int
    seconds: float
    stopped: str = ""  # why the search ended before `complete` could be known ("" when it did not)


def removable_units(spec: gr1.Spec) -> tuple[tuple[Unit, ...], tuple[Unit, ...]]:
    """Return (removable units, fixed sentences), each in source order."""
    texts = {sentence.index: sentence for sentence in spec.sentences}
    removable: dict[UnitKey, list[tuple[gr1.Part, int]]] = {}
    fixed: dict[UnitKey, list[tuple[gr1.Part, int]]] = {}
    for part in gr1.PARTS:
        for k, conjunct in enumerate(spec.part(part)):
            provenance = conjunct.provenance
            if provenance.origin in FIXED_ORIGINS:
                continue
            key: UnitKey = (
                ("sentence", provenance.sentence)
                if provenance.sentence is not None
                else ("conjunct", part, k)
            )
            target = removable if _is_removable(part, spec.initial) else fixed
            target.setdefault(key, []).append((part, k))
    fixed = {key: value for key, value in fixed.items() if key not in removable}

    def unit(key: UnitKey, conjuncts: list[tuple[gr1.Part, int]]) -> Unit:
        if key[0] == "sentence":
            index = key[1]
            assert isinstance(index, int)
            if index in texts:
                return Unit(key, index, texts[index].line, texts[index].text, tuple(conjuncts))
        part, k = conjuncts[0]
        conjunct = spec.part(part)[k]
        return Unit(
            key, conjunct.provenance.sentence, _line(conjunct), _text(part, conjunct), tuple(conjuncts)
        )

    def order(units: list[Unit]) -> tuple[Unit, ...]:
        return tuple(sorted(units, key=lambda u: (u.line is None, u.line or 0, u.sentence or 0, str(u.key))))

    return (
        order([unit(key, value) for key, value in removable.items()]),
        order([unit(key, value) for key, value in fixed.items()]),
    )


def _is_removable(part: gr1.Part, semantics: gr1.Initial) -> bool:
    # removing an assumption (or, under robotics semantics, a start condition) only makes winning harder
    return part in SYSTEM_PARTS and not (part == "sys_init" and semantics == "robotics")


def _line(conjunct: gr1.Conjunct) -> int | None:
    found = re.match(r"line (\d+)", conjunct.provenance.note)
    return int(found.group(1)) if found else None


PART_WORDS: dict[gr1.Part, str] = {
    "env_init": "environment init",
    "env_safety": "environment safety",
    "env_liveness": "environment goal",
    "sys_init": "robot init",
    "sys_safety": "robot safety",
    "sys_liveness": "robot goal",
}


def _text(part: gr1.Part, conjunct: gr1.Conjunct) -> str:
    shown = short_formula(conjunct.formula, TEXT_LIMIT)
    return f"{PART_WORDS[part]}: {shown if shown is not None else 'a formula too large to print'}"


PRINT_NODES = 2000  # slugsin formulas are DAGs: printed as trees they can be exponentially large


def short_formula(formula: gr1.Formula, limit: int) -> str | None:
    """Return a formula printed and cut to `limit` characters, or None if its tree is too large to print."""
    budget = PRINT_NODES
    stack = [formula]
    while stack:
        budget -= 1
        if budget < 0:
            return None
        match stack.pop():
            case gr1.Next(arg) | gr1.Not(arg):
                stack.append(arg)
            case gr1.And(args) | gr1.Or(args):
                stack.extend(args)
            case gr1.Implies(left, right) | gr1.Iff(left, right):
                stack.extend((left, right))
            case _:
                pass
    shown = gr1.show(formula)
    return shown if len(shown) <= limit else shown[: limit - 3] + "..."


# ---------------------------------------------------------------- delta debugging


class Budget(Exception):
    """The core search ran out of solver calls or time; the message says which, for the report."""


def find_core(
    spec: gr1.Spec,
    bdds: ConjunctBdds,
    *,
    max_cores: int = 4,
    max_calls: int = 400,
    max_seconds: float = 20.0,
    further_share: float | None = None,
    further_floor: int = 0,
) -> Core:
    """Return the minimal cores of an unrealizable spec (ddmin), the smallest first, within a budget.

    `max_calls` and `max_seconds` (wall clock) bound the whole search; the search for cores after the
    first, which is what most of a large spec's checks go to, may make `further_share` times the checks
    the first core took, at least `further_floor` (None: only the overall bounds): past it the cores
    found so far are reported, each of them minimal, and `complete` is False.
    """
    units, fixed = removable_units(spec)
    always = {part: frozenset(_fixed_positions(spec, part)) for part in gr1.PARTS}
    started = time.perf_counter()
    further: list[int] = []  # the checks the search for further cores may make, once it began
    calls = 0
    seen: dict[frozenset[int], bool] = {}
    won: list[frozenset[int]] = []  # maximal sub-specs known to be realizable
    lost: list[frozenset[int]] = []  # minimal sub-specs known to be unrealizable
    regions: dict[frozenset[int], Function] = {}  # the winning region Z of each realizable one solved
    safe: dict[frozenset[int], Function] = {}  # and the winning region W of its safety game

    def loses(chosen: frozenset[int]) -> bool:
        """Decide a sub-spec; each new one counts as a check, whether solved or implied by earlier ones.

        Removing a robot sentence only helps the robot, so a sub-spec of a realizable one is realizable
        and one that contains an unrealizable one is unrealizable: those need no solving. For the same
        reason the winning region of a realizable sub-spec contains that of every sub-spec containing it,
        so their intersection bounds the fixpoint from above (`ConjunctBdds.encoding(within=)`). The
        safety game is solved first (`safety_region`, bounded the same way by the safety regions W of
        realizable sub-specs below): most sub-specs the search finds unrealizable lose it already, in
        one cpre a step instead of a GR(1) iteration, and the GR(1) fixpoint of one that wins it starts
        below its W.
        """
        nonlocal calls
        if chosen in seen:
            return seen[chosen]
        if calls >= max_calls:
            raise Budget(f"its limit of {max_calls} checks")
        if time.perf_counter() - started > max_seconds:
            raise Budget(f"its time limit of {max_seconds:g} s")
        if further and calls >= further[0]:
            raise Budget(FURTHER_BUDGET)
        calls += 1
        if any(chosen <= other for other in won):
            result = False
        elif any(other <= chosen for other in lost):
            result = True
        else:
            keep = {part: set(always[part]) for part in gr1.PARTS}
            for u in chosen:
                for part, k in units[u].conjuncts:
                    keep[part].add(k)
            selection = {part: frozenset(keep[part]) for part in gr1.PARTS}
            below = [other for other in regions if other <= chosen]
            safe_bound = None
            for other in below:
                safe_bound = safe[other] if safe_bound is None else safe_bound & safe[other]
            w = safety_region(bdds, selection, spec.initial, within=safe_bound)
            region = None
            if w is not None:
                bound = w
                for other in below:
                    bound &= regions[other]
                region = winning_region(bdds.encoding(selection, memo=False, within=bound), spec.initial)
            result = region is None
            if region is None:
                lost[:] = [other for other in lost if not chosen <= other] + [chosen]
            else:
                won[:] = [other for other in won if not other <= chosen] + [chosen]
                regions[chosen] = region
                assert w is not None
                safe[chosen] = w
        seen[chosen] = result
        return result

    everything = list(range(len(units)))
    cores: list[list[int]] = []
    progress = list(everything)
    minimal = complete = False
    stopped = ""
    try:
        cores.append(
            ddmin(everything, loses, on_progress=lambda found: progress.__setitem__(slice(None), found))
        )
        minimal = True
        if further_share is not None:
            further.append(calls + max(further_floor, int(further_share * calls)))
        complete, stopped = _more_cores(everything, cores, loses, max_cores)
    except Budget as budget:
        stopped = str(budget)
        if not cores:
            cores.append(list(progress))
    ranked = sorted(cores, key=lambda core: (len(core), [_position(units[u]) for u in core]))
    shared = set.intersection(*(set(core) for core in cores))
    return Core(
        units=tuple(units[u] for u in sorted(ranked[0])),
        alternatives=tuple(tuple(units[u] for u in sorted(core)) for core in ranked[1:]),
        shared=tuple(units[u] for u in sorted(shared)),
        fixed=fixed,
        has_map=any(
            conjunct.provenance.origin in FIXED_ORIGINS for part in gr1.PARTS for conjunct in spec.part(part)
        ),
        minimal=minimal,
        complete=complete,
        solver_calls=calls,
        seconds=time.perf_counter() - started,
        stopped=stopped,
    )


def _position(unit: Unit) -> tuple[bool, int, int]:
    return (unit.line is None, unit.line or 0, unit.sentence or 0)


def _more_cores(
    everything: list[int],
    cores: list[list[int]],
    loses: Callable[[frozenset[int]], bool],
    max_cores: int,
) -> tuple[bool, str]:
    """Add cores that avoid the known ones; return whether no other core exists, and if that is not
    known, why the search stopped (in words for the report).

    A new minimal core cannot contain a known one, so it misses some unit of each: removing a hitting
    set of the known cores and solving says whether one remains, and ddmin on the rest finds it.
    """
    tried: set[frozenset[int]] = set()
    while True:
        found = False
        ways = hitting_sets(cores)
        if ways is None:
            return False, f"more than {HITTING_SETS} ways to break the cores found"
        for hitting in ways:
            if hitting in tried:
                continue
            tried.add(hitting)
            rest = [u for u in everything if u not in hitting]
            if loses(frozenset(rest)):
                if len(cores) >= max_cores:
                    return False, f"its limit of {max_cores} cores"
                cores.append(ddmin(rest, loses))
                found = True
                break
        if not found:
            return True, ""


HITTING_SETS = 200  # beyond this many ways of breaking the known cores, the search stops (incomplete)
FURTHER_BUDGET = "its budget of checks for further cores"


def hitting_sets(cores: list[list[int]]) -> list[frozenset[int]] | None:
    """Return the minimal sets that share a unit with every core, smallest first; None if too many."""
    sets: set[frozenset[int]] = {frozenset()}
    for core in cores:
        grown = {s if s & set(core) else s | {u} for s in sets for u in core}
        sets = {s for s in grown if not any(other < s for other in grown)}
        if len(sets) > HITTING_SETS:
            return None
    return sorted(sets, key=lambda s: (len(s), sorted(s)))


def core_selection(spec: gr1.Spec, units: Sequence[Unit]) -> dict[gr1.Part, frozenset[int]]:
    """Return the conjuncts of the sub-spec made of some units and everything kept fixed."""
    keep = {part: set(_fixed_positions(spec, part)) for part in gr1.PARTS}
    for unit in units:
        for part, k in unit.conjuncts:
            keep[part].add(k)
    return {part: frozenset(keep[part]) for part in gr1.PARTS}


def _fixed_positions(spec: gr1.Spec, part: gr1.Part) -> list[int]:
    return [
        k
        for k, conjunct in enumerate(spec.part(part))
        if conjunct.provenance.origin in FIXED_ORIGINS or not _is_removable(part, spec.initial)
    ]


def ddmin(
    items: Sequence[int],
    loses: Callable[[frozenset[int]], bool],
    on_progress: Callable[[list[int]], None] = lambda found: None,
) -> list[int]:
    """Return a 1-minimal subset of `items` on which `loses` holds (it must hold on all of them).

    Zeller and Hildebrandt's ddmin: split into n chunks; keep a chunk that still loses, else a
    complement that does, else split finer; stop when n reaches the size (every single removal tried).
    """
    current = list(items)
    if loses(frozenset()):
        return []
    n = 2
    while len(current) >= 2:
        chunks = _split(current, n)
        reduced = False
        for chunk in chunks:
            if loses(frozenset(chunk)):
                current, n, reduced = chunk, 2, True
                break
        if not reduced:
            for chunk in chunks:
                complement = [u for u in current if u not in chunk]
                if loses(frozenset(complement)):
                    current, n, reduced = complement, max(n - 1, 2), True
                    break
        if reduced:
            on_progress(current)
            continue
        if n >= len(current):
            break
        n = min(2 * n, len(current))
    return current


def _split(items: list[int], n: int) -> list[list[int]]:
    """Split a list into n chunks of nearly equal length, in order."""
    size, extra = divmod(len(items), n)
    chunks, start = [], 0
    for k in range(n):
        end = start + size + (1 if k < extra else 0)
        chunks.append(items[start:end])
        start = end
    return [chunk for chunk in chunks if chunk]
