"""Reading a campaign file: a `*.campaign.yaml` text in, its data (`Campaign`) and diagnostics out.

A campaign names its scenarios, how many runs of each and a base seed, and what varies from run to
run: the start region, the speed, the motion noise, random sensor pulses (per sensor a rate or a
count, a duration range and a time window) and where and when hidden regions are seen. Names are
kept with their place in the file, so that `missions.check` can point at a region or sensor the
scenario's mission does not have. Nothing is compiled here. docs/campaigns.md describes the keys.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TypeVar

import yaml

from hindsight.compiler import files
from hindsight.compiler.diagnostics import CompileError, Diagnostics
from hindsight.compiler.errorcodes import CAMPAIGN_NOT_FOUND, CAMPAIGN_SYNTAX
from hindsight.compiler.source import Source, Span
from hindsight.compiler.yaml_reader import (
    YamlReader,
    error_offset,
    is_empty,
    node_span,
    read_boolean,
    read_number,
    scalar,
)
from hindsight.runtime.scenario import MAX_DURATION, Named

T = TypeVar("T")
Range = tuple[float, float]  # (low, high), drawn uniformly; low == high: a fixed value

MAX_RUNS = 1_000_000  # runs of a campaign, all scenarios together: the client holds every row (~3.5 KB)
MAX_PULSES = 1_000  # expected random pulses of one sensor in one run (rate x window)
_KEYS = ("scenario", "scenarios", "runs", "seed", "duration", "vary")
_VARY_KEYS = ("start", "speed", "noise", "sensors", "hidden")
_PULSE_KEYS = ("rate", "count", "for", "within", "keep")
_HIDDEN_KEYS = ("opens_at", "seen_from")


@dataclass(frozen=True, slots=True)
class Pulses:
    """Random pulses of one sensor: how many (a Poisson rate or an exact count), how long, when."""

    sensor: Named
    rate: float | None  # pulses per simulated second, Poisson arrivals
    count: int | None  # exactly this many, at uniform times
    hold: Range  # how long each pulse lasts, seconds
    within: Range | None  # the window the pulses start in; None: the whole run
    keep: bool = False  # keep the scenario's own events of this sensor (by default they make way)


@dataclass(frozen=True, slots=True)
class HiddenVariation:
    """Where and when one hidden region of the scenario is seen."""

    name: Named
    opens_at: Range | None  # its door opens at a time drawn from the range
    seen_from: tuple[tuple[Named, ...], ...] | None  # one of these lists of known regions is drawn


@dataclass(frozen=True, slots=True)
class Campaign:
    """A campaign file's data as written (names with their places); `missions.check` checks the names."""

    source: Source
    scenarios: tuple[Named, ...]  # paths relative to the campaign file
    runs: int  # runs of each scenario
    seed: int
    duration: float | None  # overrides each scenario's duration
    start: tuple[Named, ...]  # one is drawn per run; () keeps the scenario's
    speed: Range | None
    noise: Range | None
    sensors: tuple[Pulses, ...]
    hidden: tuple[HiddenVariation, ...]
    runs_span: Span | None = None

    def scenario_path(self, scenario: Named) -> Path:
        """Return a scenario's path: as written, relative to the campaign file's folder."""
        return Path(self.source.path).parent / scenario.text


def open_campaign(path: str | Path) -> Campaign:
    """Read a campaign file; raise CompileError with every diagnostic of form."""
    diagnostics = Diagnostics()
    campaign = read_campaign_file(path, diagnostics)
    if campaign is None or diagnostics.has_errors:
        raise CompileError(diagnostics.items)
    return campaign


def read_campaign_file(path: str | Path, diagnostics: Diagnostics) -> Campaign | None:
    """Read a campaign file's text and data; report every problem; None when it cannot be used."""
    source = files.read_source(path, diagnostics, "campaign", CAMPAIGN_NOT_FOUND)
    return None if source is None else read_campaign(source, diagnostics)


def read_campaign(source: Source, diagnostics: Diagnostics) -> Campaign | None:
    """Read a campaign text; report every problem of form; None after an error."""
    reader = _Reader(source, diagnostics, "campaign-schema")
    try:
        root = reader.compose()
    except yaml.YAMLError as error:
        offset = error_offset(error)
        problem = getattr(error, "problem", None) or "it cannot be read"
        reader.error(CAMPAIGN_SYNTAX, f"the campaign is not YAML: {problem}", Span(offset, offset + 1))
        return None
    if root is None or not isinstance(root, yaml.MappingNode):
        span = node_span(root) if root is not None else Span(0, 1)
        reader.schema(
            "a campaign is a mapping", span, "write 'scenario: NAME.scenario.yaml', 'runs: N' and 'seed: N'"
        )
        return None
    keys = reader.keys(root, _KEYS, "the campaign")
    scenarios = _read_scenarios(reader, root, keys)
    runs = reader.whole(keys.get("runs"), "runs", 1, MAX_RUNS, required=root)
    seed = reader.whole(keys.get("seed"), "seed", 0, 2**63 - 1, required=root)
    duration = None
    if "duration" in keys:
        duration = reader.number(
            keys["duration"],
            "duration",
            lambda v: 0 < v <= MAX_DURATION,
            f"positive, at most {MAX_DURATION:g}",
        )
    vary = keys.get("vary")
    parts = _read_vary(reader, vary)
    if runs is not None and scenarios and runs * len(scenarios) > MAX_RUNS:
        reader.schema(
            f"{runs:,} runs of {len(scenarios)} scenarios is more than {MAX_RUNS:,} runs",
            node_span(keys["runs"]),
            "split the campaign: its client holds every run's row until the end",
        )
    if reader.errors or runs is None or seed is None or parts is None:
        return None
    start, speed, noise, sensors, hidden = parts
    return Campaign(
        source=source,
        scenarios=scenarios,
        runs=runs,
        seed=seed,
        duration=duration,
        start=start,
        speed=speed,
        noise=noise,
        sensors=sensors,
        hidden=hidden,
        runs_span=node_span(keys["runs"]),
    )


class _Reader(YamlReader):
    """The YAML reader with the campaign's value shapes: names, whole numbers, ranges, name lists."""

    def named(self, node: yaml.Node, what: str) -> Named | None:
        text = scalar(node)
        if text is None or not text or is_empty(node):
            self.schema(f"{what} must be a name", node_span(node))
            return None
        return Named(text, node_span(node))

    def names(self, node: yaml.Node, what: str) -> tuple[Named, ...]:
        if not isinstance(node, yaml.SequenceNode) or not node.value:
            self.schema(f"{what} must be a list of names", node_span(node), "write for example '[r1, r2]'")
            return ()
        found = tuple(
            name for item in node.value if (name := self.named(item, f"each of {what}")) is not None
        )
        return found if len(found) == len(node.value) else ()

    def whole(
        self, node: yaml.Node | None, key: str, low: int, high: int, *, required: yaml.Node | None = None
    ) -> int | None:
        if node is None:
            if required is not None and not self.misspelt(required, key):  # type: ignore[arg-type]
                self.schema(f"the campaign has no '{key}'", node_span(required), f"add '{key}: N'")
            return None
        value = read_number(node)
        if value is None or value != int(value) or not low <= value <= high:
            self.schema(f"'{key}' must be a whole number from {low:,} to {high:,}", node_span(node))
            return None
        return int(value)

    def number(self, node: yaml.Node, key: str, fits: Callable[[float], bool], wanted: str) -> float | None:
        value = read_number(node)
        if value is None or not fits(value):
            self.schema(f"'{key}' must be a number, {wanted}", node_span(node))
            return None
        return value

    def range(self, node: yaml.Node, key: str, fits: Callable[[float], bool], wanted: str) -> Range | None:
        """Read a number (a fixed value) or [LOW, HIGH] (drawn uniformly), each value within `fits`."""
        if isinstance(node, yaml.SequenceNode):
            values = [read_number(item) for item in node.value]
            if len(values) != 2 or any(v is None or not fits(v) for v in values):
                self.schema(
                    f"'{key}' must be a number or [LOW, HIGH], {wanted}",
                    node_span(node),
                    f"write for example '{key}: [1, 2]'",
                )
                return None
            low, high = values
            assert low is not None and high is not None
            if low > high:
                self.schema(f"'{key}': the low end {low:g} is above the high end {high:g}", node_span(node))
                return None
            return (low, high)
        value = self.number(node, key, fits, wanted)
        return (value, value) if value is not None else None


def _read_scenarios(reader: _Reader, root: yaml.MappingNode, keys: dict[str, yaml.Node]) -> tuple[Named, ...]:
    if "scenario" in keys and "scenarios" in keys:
        reader.schema("give 'scenario' or 'scenarios', not both", node_span(keys["scenarios"]))
        return ()
    if "scenario" in keys:
        one = reader.named(keys["scenario"], "'scenario'")
        return (one,) if one is not None else ()
    if "scenarios" in keys:
        return reader.names(keys["scenarios"], "'scenarios'")
    if not reader.misspelt(root, "scenario") and not reader.misspelt(root, "scenarios"):
        reader.schema(
            "the campaign has no 'scenario'",
            node_span(root),
            "add 'scenario: NAME.scenario.yaml', relative to the campaign file",
        )
    return ()


_Vary = tuple[tuple[Named, ...], Range | None, Range | None, tuple[Pulses, ...], tuple[HiddenVariation, ...]]


def _read_vary(reader: _Reader, node: yaml.Node | None) -> _Vary | None:
    """Read 'vary:'; None after an error."""
    if node is None or is_empty(node):
        return ((), None, None, (), ())
    if not isinstance(node, yaml.MappingNode):
        reader.schema("'vary' must be a mapping", node_span(node), f"its keys are {', '.join(_VARY_KEYS)}")
        return None
    keys = reader.keys(node, _VARY_KEYS, "'vary'")
    start = reader.names(keys["start"], "'start'") if "start" in keys else ()
    speed = noise = None
    if "speed" in keys:
        speed = reader.range(keys["speed"], "speed", lambda v: v > 0, "in metres per second, above 0")
    if "noise" in keys:
        noise = reader.range(keys["noise"], "noise", lambda v: v >= 0, "in metres per second, 0 or more")
    sensors = _read_mapping(reader, keys.get("sensors"), "sensors", _read_pulses)
    hidden = _read_mapping(reader, keys.get("hidden"), "hidden", _read_hidden)
    return (start, speed, noise, sensors, hidden)


def _read_mapping(
    reader: _Reader,
    node: yaml.Node | None,
    key: str,
    read: Callable[[_Reader, Named, yaml.Node], T | None],
) -> tuple[T, ...]:
    if node is None or is_empty(node):
        return ()
    if not isinstance(node, yaml.MappingNode):
        reader.schema(f"'{key}' must map names to what varies", node_span(node))
        return ()
    found: list[T] = []
    seen: set[str] = set()
    for key_node, value_node in node.value:
        name = reader.named(key_node, f"a key of '{key}'")
        if name is None:
            continue
        if name.text in seen:
            reader.schema(f"'{name.text}' appears twice in '{key}'", name.span)
            continue
        seen.add(name.text)
        item = read(reader, name, value_node)
        if item is not None:
            found.append(item)
    return tuple(found)


def _read_pulses(reader: _Reader, sensor: Named, node: yaml.Node) -> Pulses | None:
    where = f"the pulses of '{sensor.text}'"
    if not isinstance(node, yaml.MappingNode):
        reader.schema(
            f"{where} must be a mapping", node_span(node), "write for example '{rate: 0.01, for: [1, 3]}'"
        )
        return None
    keys = reader.keys(node, _PULSE_KEYS, where)
    if ("rate" in keys) == ("count" in keys):
        reader.schema(f"{where} need 'rate' or 'count', one of them", node_span(node))
        return None
    rate = count = None
    if "rate" in keys:
        rate = reader.number(keys["rate"], "rate", lambda v: v > 0, "pulses per simulated second, above 0")
    else:
        count = reader.whole(keys["count"], "count", 0, MAX_PULSES)
    if "for" not in keys:
        reader.schema(f"{where} have no 'for'", node_span(node), "add 'for: [LOW, HIGH]', seconds")
        return None
    hold = reader.range(keys["for"], "for", lambda v: v > 0, "in seconds, above 0")
    within = None
    if "within" in keys:
        within = reader.range(keys["within"], "within", lambda v: v >= 0, "in seconds, 0 or more")
    keep = False
    if "keep" in keys and (keep_value := read_boolean(keys["keep"])) is None:
        reader.schema("'keep' must be true or false", node_span(keys["keep"]))
        return None
    elif "keep" in keys:
        keep = bool(keep_value)
    if hold is None or (rate is None and count is None) or ("within" in keys and within is None):
        return None
    if rate is not None and within is not None and rate * (within[1] - within[0]) > MAX_PULSES:
        reader.schema(
            f"{where}: {rate:g} per second over {within[1] - within[0]:g} s is more than {MAX_PULSES:,}",
            node_span(keys["rate"]),
            "lower the rate or narrow 'within'",
        )
        return None
    return Pulses(sensor, rate, count, hold, within, keep)


def _read_hidden(reader: _Reader, name: Named, node: yaml.Node) -> HiddenVariation | None:
    where = f"hidden region '{name.text}'"
    if not isinstance(node, yaml.MappingNode):
        reader.schema(
            f"what varies of {where} must be a mapping",
            node_span(node),
            "write for example '{opens_at: [0, 60], seen_from: [[r2], [r3]]}'",
        )
        return None
    keys = reader.keys(node, _HIDDEN_KEYS, where)
    opens_at = None
    if "opens_at" in keys:
        opens_at = reader.range(keys["opens_at"], "opens_at", lambda v: v >= 0, "in seconds, 0 or more")
    seen_from: tuple[tuple[Named, ...], ...] | None = None
    if "seen_from" in keys:
        options = keys["seen_from"]
        if not isinstance(options, yaml.SequenceNode) or not options.value:
            reader.schema(
                "'seen_from' must be a list of choices, each a list of regions",
                node_span(options),
                "write for example 'seen_from: [[r2], [r3, r4]]'",
            )
            return None
        seen_from = tuple(reader.names(option, "a choice of 'seen_from'") for option in options.value)
        if not all(seen_from):
            return None
    if not keys:
        reader.schema(f"nothing of {where} varies", node_span(node), "give 'opens_at' or 'seen_from'")
        return None
    if "opens_at" in keys and opens_at is None:
        return None
    return HiddenVariation(name, opens_at, seen_from)
