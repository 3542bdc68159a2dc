"""LTLMoP structured-English lines rewritten into Hindsight's grammar, each change said in words.

In: one line of an LTLMoP `Spec:` section and a `Context` (the kinds of names, renames, what each
region word becomes after decomposition, plural group names). Out: a `Rewrite`: the sentence text in
our grammar (or a comment), and one note per change. The rewrites are LTLMoP's own preprocessing and
forms our grammar does not have yet: locatives (`near A`, `within D of A`, `between A and B`) become
generated regions, plural or singular group names the group's name, `Add to G` / `remove from G` the
internal outputs `_add_to_G` / `_remove_from_G`, `Always do X and do Y` the sentence `Do X and do Y`,
a phrase of the wrong kind (`activating` a sensor, which LTLMoP never checked) the phrase of the
name's kind, and each region word the disjunction of its pieces.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, field

NEAR_DISTANCE_PIXELS = 50.0  # LTLMoP's 'near A' is 'within 50 of A', in map units (pixels)


@dataclass(frozen=True, slots=True)
class Locative:
    """A region a locative phrase names: `near A`, `within D of A`, `between A and B`."""

    name: str  # the generated region name
    kind: str  # near, within, between
    regions: tuple[str, ...]
    distance: float  # pixels (near, within); 0 for between
    phrase: str


_NEAR = re.compile(r"\bnear\s+([A-Za-z_]\w*)", re.IGNORECASE)
_WITHIN = re.compile(r"\bwithin\s+(\d+(?:\.\d+)?)\s+(?:of|from)\s+([A-Za-z_]\w*)", re.IGNORECASE)
_BETWEEN = re.compile(r"\bbetween\s+([A-Za-z_]\w*)\s+and\s+([A-Za-z_]\w*)", re.IGNORECASE)


def _distance_text(value: float) -> str:
    return str(int(value)) if value == int(value) else str(value).replace(".", "_")


def find_locatives(text: str) -> list[tuple[re.Match[str], Locative]]:
    """Return the locative phrases of a line, each with the region it names."""
    found: list[tuple[re.Match[str], Locative]] = []
    for match in _WITHIN.finditer(text):
        distance = float(match[1])
        name = f"within_{_distance_text(distance)}_of_{match[2]}"
        found.append((match, Locative(name, "within", (match[2],), distance, match[0])))
    for match in _NEAR.finditer(text):
        found.append(
            (match, Locative(f"near_{match[1]}", "near", (match[1],), NEAR_DISTANCE_PIXELS, match[0]))
        )
    for match in _BETWEEN.finditer(text):
        name = f"between_{match[1]}_and_{match[2]}"
        found.append((match, Locative(name, "between", (match[1], match[2]), 0.0, match[0])))
    return sorted(found, key=lambda item: item[0].start())


@dataclass(frozen=True, slots=True)
class Context:
    kinds: dict[str, str]  # name -> sensor, action, custom, region, group, obstacle
    renames: dict[str, str]  # names our language refuses -> the names they get
    region_words: dict[str, str]  # a user or locative region -> its text in sentences ('(a or b)')
    region_pieces: dict[str, tuple[str, ...]]  # the same, as piece names (for Group lists)
    singular: dict[str, str]  # the singular of a plural group name -> the group
    edited_groups: set[str] = field(default_factory=set)  # groups of 'add to' / 'remove from'
    # Our grammar reads these LTLMoP forms itself (docs/language.md), so the importer may leave them as
    # written: `lenient_kinds` keeps a phrase of the wrong kind (the mission then needs `kinds: lenient`,
    # whose compile warns at each), `native_forms` keeps singular/plural group names, `Add to G`,
    # `remove from G` and `Always do X and do Y`. Both off: every such form is rewritten, as before.
    lenient_kinds: bool = False
    native_forms: bool = False
    # An action or custom declared with a sensor's name -> the name it gets; in a sentence the name
    # after an output's phrase (`do`, `activating`, `activated`, `is set on`...) is the output.
    output_renames: dict[str, str] = field(default_factory=dict)


@dataclass(frozen=True, slots=True)
class Rewrite:
    original: str
    text: str  # our sentence, '' for a line that becomes nothing
    comment: str  # an inline comment, kept
    notes: tuple[str, ...]


_PRESENT = re.compile(
    r"\b((?:(?:you|(?:the\s+)?robot|it)\s+)?(?:are|is|were|was)\s+(?:not\s+)?)(in|sensing|activating)(\s+)"
    r"([A-Za-z_]\w*)",
    re.IGNORECASE,
)
_PAST = re.compile(
    r"\b(sensed|activated|did\s+not\s+sense|did\s+not\s+activate)(\s+)([A-Za-z_]\w*)", re.IGNORECASE
)
_ADD = re.compile(r"\b(add\s+to|remove\s+from)\s+(?:group\s+)?([A-Za-z_]\w*)", re.IGNORECASE)
_ALWAYS_DO_AND_DO = re.compile(r"\balways\s+(?:do\s+)?(?=.+?\s+and\s+do\b)", re.IGNORECASE)
_QUANTIFIED = re.compile(r"\b(any|all|each)(\s+)([A-Za-z_]\w*)", re.IGNORECASE)
_GROUP = re.compile(r"^\s*group\s+([A-Za-z_]\w*)\s+(is|are)\s+(.*)$", re.IGNORECASE)
_WORD = re.compile(r"[A-Za-z_]\w*")
_KEYWORDS = frozenset({"in", "sensing", "activating", "not", "any", "all", "each", "group", "is", "are"})
_FAMILY = {"sensor": "sensing", "action": "activating", "custom": "activating", "region": "in"}
_PAST_FAMILY = {
    ("sensor", False): "sensed",
    ("sensor", True): "did not sense",
    ("action", False): "activated",
    ("action", True): "did not activate",
}


def rewrite_line(line: str, context: Context) -> Rewrite:
    """Rewrite one line of an LTLMoP Spec section into a sentence of our grammar, with notes."""
    body, hash_, comment = line.partition("#")
    if not body.strip():
        return Rewrite(line, "", comment.strip() if hash_ else "", ())
    notes: list[str] = []
    text = body.strip()
    text = _locatives(text, notes)
    if not context.native_forms:
        text = _group_edits(text, context, notes)
        always = _ALWAYS_DO_AND_DO.search(text)
        if always is not None:
            do = "Do " if always.start() == 0 else "do "
            text = text[: always.start()] + do + text[always.end() :]
            notes.append("'always do X and do Y' is written 'do X and do Y' (the same safety, one sentence)")
        text = _plurals(text, context, notes)
    if not context.lenient_kinds:
        text = _kinds(text, context, notes)
    text = _outputs(text, context, notes)
    text = _names(text, context, notes)
    return Rewrite(line, text, comment.strip() if hash_ else "", tuple(notes))


_OUTPUT_PHRASE = (
    r"\b((?:do|activating|activated|activate)\s+(?:not\s+)?){name}\b"
    r"|\b{name}(?=\s+is\s+(?:set|toggled)\b)"
)


def _outputs(text: str, context: Context, notes: list[str]) -> str:
    for name, renamed in context.output_renames.items():
        pattern = re.compile(_OUTPUT_PHRASE.format(name=re.escape(name)), re.IGNORECASE)

        def replace(match: re.Match[str], renamed: str = renamed, name: str = name) -> str:
            notes.append(f"{name} here is the output, named {renamed} (a sensor is named {name} too)")
            return f"{match[1] or ''}{renamed}"

        text = pattern.sub(replace, text)
    return text


def _locatives(text: str, notes: list[str]) -> str:
    found = find_locatives(text)
    for match, locative in reversed(found):
        text = text[: match.start()] + locative.name + text[match.end() :]
    for _, locative in found:
        notes.append(f"'{locative.phrase}' is the generated region {locative.name} ({describe(locative)})")
    return text


def describe(locative: Locative) -> str:
    """Say in words which points a locative region holds."""
    if locative.kind == "between":
        a, b = locative.regions
        return f"the convex hull of {a} and {b}, minus both"
    distance = f"{locative.distance:g} pixels"
    default = ", LTLMoP's default for 'near'" if locative.kind == "near" else ""
    return f"the points within {distance} of {locative.regions[0]}{default}, {locative.regions[0]} included"


def _group_edits(text: str, context: Context, notes: list[str]) -> str:
    def replace(match: re.Match[str]) -> str:
        verb = "add_to" if match[1].lower().startswith("add") else "remove_from"
        name = f"_{verb}_{match[2]}"
        context.edited_groups.add(match[2])
        notes.append(
            f"'{match[0]}' is the internal output {name} (LTLMoP's group editing: its rising edge "
            f"asks the executor to change group {match[2]}; Hindsight declares it as a custom)"
        )
        start = text[: match.start()].strip()
        needs_do = not start or start.lower().endswith(("then", ","))
        return f"do {name}" if needs_do else name

    rewritten = _ADD.sub(replace, text)
    if rewritten[:3] == "do ":
        rewritten = "D" + rewritten[1:]
    return rewritten


def _plurals(text: str, context: Context, notes: list[str]) -> str:
    def replace(match: re.Match[str]) -> str:
        group = context.singular.get(match[3])
        if group is None or context.kinds.get(match[3]) == "group":
            return match[0]
        notes.append(f"'{match[0]}' uses the singular of group {group}: written '{match[1]} {group}'")
        return f"{match[1]}{match[2]}{group}"

    return _QUANTIFIED.sub(replace, text)


def _kinds(text: str, context: Context, notes: list[str]) -> str:
    def kind_of(name: str) -> str | None:
        kind = context.kinds.get(context.renames.get(name, name), context.kinds.get(name))
        return "action" if kind == "custom" else ("region" if kind == "obstacle" else kind)

    def present(match: re.Match[str]) -> str:
        kind = kind_of(match[4])
        wanted = _FAMILY.get(kind or "")
        if wanted is None or wanted == match[2].lower():
            return match[0]
        notes.append(
            f"lenient kinds: '{match[2]} {match[4]}' names a {kind}; written '{wanted} {match[4]}' "
            "(LTLMoP never checked the kind after a phrase; the tense is kept)"
        )
        return f"{match[1]}{wanted}{match[3]}{match[4]}"

    def past(match: re.Match[str]) -> str:
        kind = kind_of(match[3])
        negated = match[1].lower().startswith("did")
        if kind == "region":
            wanted = "were not in" if negated else "were in"
        else:
            wanted = _PAST_FAMILY.get((kind or "", negated), "")
        if not wanted or re.sub(r"\s+", " ", match[1].lower()) == wanted:
            return match[0]
        notes.append(
            f"lenient kinds: '{match[1]} {match[3]}' names a {kind}; written '{wanted} {match[3]}' "
            "(LTLMoP never checked the kind after a phrase; the tense is kept)"
        )
        return f"{wanted}{match[2]}{match[3]}"

    return _PAST.sub(past, _PRESENT.sub(present, text))


def _names(text: str, context: Context, notes: list[str]) -> str:
    group = _GROUP.match(text)
    if group is not None:
        members = [m.strip() for m in re.split(r",|\band\b", group[3]) if m.strip()]
        written: list[str] = []
        for member in members:
            renamed = context.renames.get(member, member)
            pieces = context.region_pieces.get(renamed)
            if pieces is not None and pieces != (renamed,):
                notes.append(
                    f"group member {member} is the pieces {', '.join(pieces) or '(none)'}: 'any' means the "
                    "same, but 'all' and 'each' range over the pieces, one copy per piece"
                )
                written.extend(pieces)
            else:
                written.append(renamed)
        name = context.renames.get(group[1], group[1])
        return f"Group {name} {group[2]} {', '.join(written) if written else 'empty'}"
    return _WORD.sub(_word_replacer(context, notes), text)


def _word_replacer(context: Context, notes: list[str]) -> Callable[[re.Match[str]], str]:
    def replace(match: re.Match[str]) -> str:
        word = match[0]
        renamed = context.renames.get(word)
        if renamed is not None:
            notes.append(f"{word} is renamed {renamed} ('{word}' is a keyword of Hindsight's language)")
            word = renamed
        region = context.region_words.get(word)
        if region is not None and region != word:
            if context.kinds.get(word) == "obstacle":
                notes.append(f"{word} is an obstacle, which LTLMoP removes from the map: it is written false")
            elif region == "false":
                notes.append(f"{word} has no area left on the map: it is written false")
            else:
                notes.append(f"region {word} is the pieces {region} of the decomposed map")
            return region
        return word

    return replace
