"""Drawing a run's parameters: the campaign, a scenario's name and a run number in, `RunParams` out.

Each run draws from its own generator, seeded by the campaign's seed, the scenario's name and the run
number (`random.Random` of a text: SHA-512 of it, the same on every machine and Python version), so a
run's parameters do not depend on which other runs exist, in which order they run or on which
worker. Values are rounded to milliseconds and millimetres per second, so that the replay scenario
written as YAML holds exactly the numbers the run used.
"""

from __future__ import annotations

import random
from dataclasses import dataclass

from hindsight.campaign.campaign_file import Campaign, Pulses, Range

_PLACES = 3  # decimals kept of every drawn number


@dataclass(frozen=True, slots=True)
class Pulse:
    """One drawn sensor pulse: the sensor takes `value` at `at` for `hold` seconds."""

    sensor: str
    at: float
    hold: float
    value: bool = True


@dataclass(frozen=True, slots=True)
class Seen:
    """Where and when one hidden region is seen in this run (None: as the scenario says)."""

    name: str
    seen_from: tuple[str, ...] | None
    opens_at: float | None


@dataclass(frozen=True, slots=True)
class RunParams:
    """Everything a run changes in its scenario; with the scenario, it determines the run."""

    scenario: str  # the scenario's name (its file name without .scenario.yaml)
    run: int  # the run's number within its scenario, from 0
    seed: int  # the scenario's seed (the motion noise)
    start: str | None
    speed: float | None
    noise: float | None
    duration: float | None
    pulses: tuple[Pulse, ...]
    hidden: tuple[Seen, ...]
    replaced: tuple[str, ...]  # sensors whose scripted events make way for the pulses

    @property
    def key(self) -> str:
        return f"{self.scenario}/{self.run}"


def draw(campaign: Campaign, scenario: str, run: int, duration: float, initial: dict[str, bool]) -> RunParams:
    """Draw run `run` of `scenario` (whose duration and initial sensor values are given)."""
    rng = random.Random(f"hindsight-campaign:{campaign.seed}:{scenario}:{run}")
    seed = rng.randrange(2**31)
    start = campaign.start[rng.randrange(len(campaign.start))].text if campaign.start else None
    speed = _uniform(rng, campaign.speed)
    noise = _uniform(rng, campaign.noise)
    length = campaign.duration if campaign.duration is not None else duration
    hidden = []
    for variation in campaign.hidden:
        seen_from = None
        if variation.seen_from is not None:
            choice = variation.seen_from[rng.randrange(len(variation.seen_from))]
            seen_from = tuple(region.text for region in choice)
        hidden.append(Seen(variation.name.text, seen_from, _uniform(rng, variation.opens_at)))
    pulses: list[Pulse] = []
    for spec in campaign.sensors:
        value = not initial.get(spec.sensor.text, False)
        pulses += _pulses(rng, spec, length, value)
    return RunParams(
        scenario=scenario,
        run=run,
        seed=seed,
        start=start,
        speed=speed,
        noise=noise,
        duration=campaign.duration,
        pulses=tuple(sorted(pulses, key=lambda p: (p.at, p.sensor))),
        hidden=tuple(hidden),
        replaced=tuple(spec.sensor.text for spec in campaign.sensors if not spec.keep),
    )


def _uniform(rng: random.Random, span: Range | None) -> float | None:
    if span is None:
        return None
    low, high = span
    return round(rng.uniform(low, high), _PLACES) if high > low else low


def _pulses(rng: random.Random, spec: Pulses, duration: float, value: bool) -> list[Pulse]:
    """Draw one sensor's pulses: Poisson arrivals at its rate, or its count at uniform times."""
    low, high = spec.within if spec.within is not None else (0.0, duration)
    high = min(high, duration)
    starts: list[float] = []
    if spec.rate is not None:
        t = low + rng.expovariate(spec.rate)
        while t < high:
            starts.append(t)
            t += rng.expovariate(spec.rate)
    else:
        assert spec.count is not None
        starts = sorted(rng.uniform(low, high) for _ in range(spec.count)) if high > low else []
    drawn = []
    for start in starts:
        hold = _uniform(rng, spec.hold)
        assert hold is not None
        drawn.append(Pulse(spec.sensor.text, round(start, _PLACES), max(hold, 10.0**-_PLACES), value))
    return drawn
