"""check_names: every name in a sentence is declared, and its kind fits the phrase that uses it.

In: `syntax.Spec` and the map's region names. Out: the same spec (nothing is rewritten); errors for
unknown, duplicate or misused names, warnings for declarations no sentence uses.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from typing import Literal

from hindsight.compiler import syntax as s
from hindsight.compiler import walk
from hindsight.compiler.diagnostics import Diagnostics, did_you_mean
from hindsight.compiler.errorcodes import DUPLICATE_NAME, UNKNOWN_NAME, UNUSED_NAME, WRONG_KIND
from hindsight.compiler.names import RESYNTHESIZE
from hindsight.compiler.source import Source

Kind = Literal["sensor", "action", "custom", "region", "group"]
KIND_WORDS: dict[Kind, str] = {
    "sensor": "sensor",
    "action": "action",
    "custom": "custom proposition",
    "region": "region",
    "group": "group",
}
# What each phrase may govern; a group stands for its members.
PHRASE_KINDS: dict[s.PhraseKind, frozenset[Kind]] = {
    "region": frozenset({"region", "group"}),
    "sensor": frozenset({"sensor", "group"}),
    "action": frozenset({"action", "custom", "group"}),
}
PERFECT_WORDS = {
    "region": "'you have visited'",
    "sensor": "'you have sensed'",
    "action": "'you have activated'",
}
PHRASE_WORDS = {"region": "'you are in'", "sensor": "'you are sensing'", "action": "'you are activating'"}
_PHRASE_OF: dict[Kind, s.PhraseKind] = {
    "region": "region",
    "sensor": "sensor",
    "action": "action",
    "custom": "action",
}


@dataclass(frozen=True, slots=True)
class NameTable:
    """The declared names of a spec and their kinds."""

    kinds: dict[str, Kind]

    def kind(self, name: str) -> Kind | None:
        return self.kinds.get(name)


def declared_names(spec: s.Spec, regions: tuple[str, ...]) -> NameTable:
    """Return the kind of every name the header, the map and the group sentences declare."""
    kinds: dict[str, Kind] = {RESYNTHESIZE: "action"}
    for name in regions:
        kinds.setdefault(name, "region")
    for declared, kind in _header_names(spec.header):
        kinds.setdefault(declared.name, kind)
    for sentence in spec.sentences:
        if isinstance(sentence.body, s.GroupDef):
            kinds.setdefault(sentence.body.name.name, "group")
    return NameTable(kinds)


def _header_names(header: s.Header) -> Iterator[tuple[s.Declared, Kind]]:
    for declared in header.sensors:
        yield declared, "sensor"
    for declared in header.actions:
        yield declared, "action"
    for declared in header.customs:
        yield declared, "custom"


def check_names(spec: s.Spec, regions: tuple[str, ...], diagnostics: Diagnostics) -> s.Spec:
    """Report unknown, duplicate and misused names, and unused declarations."""
    source = spec.source
    seen: dict[str, Kind] = {name: "region" for name in regions}
    duplicated: set[str] = set()
    for declared, kind in _header_names(spec.header):
        if declared.name in seen:
            duplicated.add(declared.name)
            diagnostics.error(
                DUPLICATE_NAME,
                f"'{declared.name}' is already {_article(KIND_WORDS[seen[declared.name]])}",
                source,
                declared.span,
                "each name is one sensor, action, custom proposition or region",
            )
        else:
            seen[declared.name] = kind
    table = declared_names(spec, regions)
    used: set[str] = set()
    for sentence in spec.sentences:
        _check_sentence(sentence, table, source, diagnostics, used, spec.header.kinds == "lenient")
    for declared, kind in _header_names(spec.header):
        if declared.name not in used and declared.name not in duplicated:
            diagnostics.warning(
                UNUSED_NAME,
                f"{KIND_WORDS[kind]} '{declared.name}' is declared but no sentence uses it",
                source,
                declared.span,
            )
    return spec


def group_named(word: str, groups: Iterable[str]) -> str | None:
    """Return the group a quantifier's word names: the group itself, or its singular or plural.

    LTLMoP defines both numbers of a group's name: `Group Corners is ...` then `any Corner`. The word
    matches a group's name ignoring case, with or without a final 's', when exactly one group matches.
    """
    names = list(groups)
    if word in names:
        return word
    lowered = word.lower()
    found = [
        name
        for name in names
        if lowered in (name.lower(), f"{name.lower()}s")
        or (name.lower().endswith("s") and lowered == name.lower()[:-1])
    ]
    return found[0] if len(found) == 1 else None


def _check_sentence(
    sentence: s.Sentence,
    table: NameTable,
    source: Source,
    diagnostics: Diagnostics,
    used: set[str],
    lenient: bool,
) -> None:
    """Check a sentence's names; `lenient` (kinds: lenient) makes a phrase's kind check a warning."""

    def check(expr: s.Expr, allowed: frozenset[Kind] | None, what: str) -> None:
        for name, phrase_allowed, phrase_what in _names(expr, allowed, what, table):
            _check_name(name, phrase_allowed, phrase_what, table, source, diagnostics, used, lenient)

    body = sentence.body
    match body:
        case s.EnvInit(expr):
            check(expr, frozenset({"sensor", "group"}), "'Environment starts with' takes sensors")
        case s.RobotInit(region, actions):
            if region is not None:
                check(region, frozenset({"region", "group"}), "'Robot starts in' takes regions")
            if actions is not None:
                check(actions, frozenset({"action", "custom", "group"}), "'Robot starts with' takes actions")
        case s.SetReset(target) | s.Toggle(target):
            _check_target(target, table, source, diagnostics, used)
            for expr in walk.body_exprs(body)[1:]:
                check(expr, None, "")
        case s.GroupDef(name, members):
            for member in members:
                if isinstance(member, s.Locative):
                    check(member, None, "")
                    continue
                any_kind = frozenset[Kind]({"region", "sensor", "action", "custom"})
                _check_name(member, any_kind, "", table, source, diagnostics, used)
            if table.kind(name.name) != "group":
                diagnostics.error(
                    DUPLICATE_NAME,
                    f"group '{name.name}' has the name of {_article(KIND_WORDS[table.kinds[name.name]])}",
                    source,
                    name.span,
                )
        case _:  # requirements, conditions and memory sentences: any kind, as the phrases allow
            for expr in walk.body_exprs(body):
                check(expr, None, "")


def _check_target(
    target: s.Name, table: NameTable, source: Source, diagnostics: Diagnostics, used: set[str]
) -> None:
    _check_name(
        target,
        frozenset({"action", "custom"}),
        "only an action or a custom proposition can be set, reset or toggled",
        table,
        source,
        diagnostics,
        used,
    )


def _names(
    expr: s.Expr, allowed: frozenset[Kind] | None, what: str, table: NameTable
) -> Iterator[tuple[s.Name, frozenset[Kind] | None, str]]:
    """Yield each name with the kinds its position allows (None: any kind) and why."""
    match expr:
        case s.Name():
            yield expr, allowed, what
        case s.Edge(_, name):
            yield name, allowed, what
        case s.Quantified(_, group):
            groups = [n for n, k in table.kinds.items() if k == "group"]
            named = group_named(group.name, groups) if table.kind(group.name) != "group" else None
            yield s.Name(named, group.span) if named else group, GROUP_ONLY, "a quantifier takes a group"
        case s.AddTo(group):
            yield group, GROUP_ONLY, "'add to' takes a group"
        case s.GroupEdit(edit, group):
            yield group, GROUP_ONLY, f"'{'add to' if edit == 'add' else 'remove from'}' takes a group"
        case s.Locative(kind, regions):
            for region in regions:
                yield region, frozenset({"region"}), f"'{kind}' takes a region of the map"
        case s.Phrase(kind, _, _, arg):
            words = f"{PHRASE_WORDS[kind]} takes {_article(kind)}"
            yield from _scoped(_names(arg, None, "", table), PHRASE_KINDS[kind], words + LENIENT)
        case s.Perfect(kind, _, arg):
            words = f"{PERFECT_WORDS[kind]} takes {_article(kind)}"
            yield from _scoped(_names(arg, None, "", table), PHRASE_KINDS[kind], words + LENIENT)
        case _:  # connectives pass the position on; true and false name nothing
            for child in walk.children(expr):
                yield from _names(child, allowed, what, table)


GROUP_ONLY = frozenset[Kind]({"group"})
LENIENT = "\0"  # marks the kind checks of phrases, which `kinds: lenient` makes warnings (LTLMoP's)


def _scoped(
    names: Iterator[tuple[s.Name, frozenset[Kind] | None, str]], allowed: frozenset[Kind], what: str
) -> Iterator[tuple[s.Name, frozenset[Kind] | None, str]]:
    """A phrase fixes the kind of the name right after it; later names in its scope only take its tense."""
    for position, (name, inner_allowed, inner_what) in enumerate(names):
        if position == 0 and inner_allowed is None:
            yield name, allowed, what
        else:
            yield name, inner_allowed, inner_what


def _check_name(
    name: s.Name,
    allowed: frozenset[Kind] | None,
    what: str,
    table: NameTable,
    source: Source,
    diagnostics: Diagnostics,
    used: set[str],
    lenient: bool = False,
) -> None:
    phrase = what.endswith(LENIENT)
    what = what.removesuffix(LENIENT)
    kind = table.kind(name.name)
    if kind is None:
        candidates = [n for n, k in table.kinds.items() if allowed is None or k in allowed]
        hint = did_you_mean(name.name, candidates) or did_you_mean(name.name, table.kinds)
        diagnostics.error(
            UNKNOWN_NAME,
            f"unknown name '{name.name}'",
            source,
            name.span,
            hint or "declare it in the header (sensors, actions, customs) or the map",
        )
        return
    used.add(name.name)
    if allowed is not None and kind not in allowed:
        candidates = [n for n, k in table.kinds.items() if k in allowed]
        close = did_you_mean(name.name, candidates)
        if phrase and lenient:  # LTLMoP never checked a phrase's kind; its tense still applies
            diagnostics.warning(
                WRONG_KIND,
                f"'{name.name}' is {_article(KIND_WORDS[kind])}; {what}: read as the {KIND_WORDS[kind]} "
                "it is, in the phrase's tense (kinds: lenient)",
                source,
                name.span,
                f"write the phrase of its kind, {PHRASE_WORDS[_PHRASE_OF[kind]][:-1]} {name.name}'"
                if kind in _PHRASE_OF
                else None,
            )
            return
        diagnostics.error(
            WRONG_KIND,
            f"'{name.name}' is {_article(KIND_WORDS[kind])}; {what}",
            source,
            name.span,
            close,
        )


def _article(word: str) -> str:
    return f"{'an' if word[0] in 'aeiou' else 'a'} {word}"
