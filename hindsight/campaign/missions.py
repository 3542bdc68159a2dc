"""A campaign's scenarios: loaded and checked against the campaign, a run's scenario built, its replay.

In: the campaign read by `campaign_file`. Out: one `Mission` per scenario (its checked `Scenario`, a
digest of the files it was made from), every name of the campaign checked against the mission (a
start region, a pulsed sensor, a hidden region and where it is seen from) as a located diagnostic,
the `Scenario` of one run (`variant`: the scenario with the run's parameters, through the runtime's
public `Scenario` and `SensorEvent` data), and the same run as a scenario file (`replay_text`), which
`hindsight run` replays alone.
"""

from __future__ import annotations

import dataclasses
import hashlib
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TypeVar

import yaml

from hindsight.campaign.campaign_file import Campaign
from hindsight.campaign.sampling import RunParams
from hindsight.compiler.diagnostics import CompileError, Diagnostics, did_you_mean
from hindsight.compiler.errorcodes import CAMPAIGN_SCHEMA, SCENARIO_NOT_FOUND, UNKNOWN_NAME
from hindsight.runtime.prepare import open_scenario
from hindsight.runtime.scenario import MAX_TICKS, At, Named, Scenario, SensorEvent

T = TypeVar("T")


@dataclass(frozen=True, slots=True)
class Mission:
    """One scenario of a campaign: its name, absolute path, the digest of its files, the scenario."""

    name: str
    path: str
    digest: str
    scenario: Scenario

    @property
    def initial(self) -> dict[str, bool]:
        return dict(self.scenario.sensors)


def scenario_name(path: str | Path) -> str:
    """Return a scenario's name: its file name without `.yaml` and `.scenario`."""
    return Path(path).name.removesuffix(".yaml").removesuffix(".scenario")


def digest_of(scenario: Scenario) -> str:
    """Return a digest of what a scenario's runs depend on: its text, its spec's text and its map."""
    world = scenario.world
    shapes = repr([(r.name, r.points) for r in (*world.regions, *world.obstacles)])
    parts = (scenario.source.text, scenario.compilation.unit.source.text, world.source.text, shapes)
    return hashlib.sha256("\0".join(parts).encode()).hexdigest()


def load(campaign: Campaign, diagnostics: Diagnostics) -> tuple[Mission, ...] | None:
    """Load every scenario of the campaign and check the campaign's names; None after an error."""
    missions: list[Mission] = []
    names: dict[str, Named] = {}
    for written in campaign.scenarios:
        path = campaign.scenario_path(written)
        name = scenario_name(path)
        if name in names:
            diagnostics.error(
                CAMPAIGN_SCHEMA,
                f"two scenarios are named '{name}'",
                campaign.source,
                written.span,
                "a run is named by its scenario's file name: rename one of the files",
            )
            continue
        names[name] = written
        if not path.is_file():  # said here, pointing at the name in the campaign
            diagnostics.error(
                SCENARIO_NOT_FOUND,
                f"cannot read scenario '{written.text}': no such file",
                campaign.source,
                written.span,
                f"a scenario's path is relative to the campaign's folder ({path.parent})",
            )
            continue
        try:
            scenario = open_scenario(path)
        except CompileError as error:
            diagnostics.extend(error.diagnostics)
            continue
        diagnostics.extend(scenario.diagnostics)
        missions.append(Mission(name, str(path.resolve()), digest_of(scenario), scenario))
    if diagnostics.has_errors:
        return None
    for mission in missions:
        _check(campaign, mission, diagnostics)
    return None if diagnostics.has_errors else tuple(missions)


def _check(campaign: Campaign, mission: Mission, diagnostics: Diagnostics) -> None:
    """Check the campaign's names against one mission, each problem pointing into the campaign."""
    scenario = mission.scenario
    regions = scenario.world.names
    driven = {h.sensor for h in scenario.hidden} | {c.sensor for c in scenario.size_classes}
    sensors = [v.name for v in scenario.spec.variables if v.kind == "sensor"]
    hidden = [h.region.name for h in scenario.hidden]

    def unknown(name: Named, kind: str, known: Sequence[str]) -> None:
        if name.text in known:
            return
        listed = f"its {kind}s are {', '.join(known)}" if known else f"it has no {kind}s"
        hint = did_you_mean(name.text, known) or listed
        diagnostics.error(
            UNKNOWN_NAME,
            f"scenario '{mission.name}' has no {kind} '{name.text}'",
            campaign.source,
            name.span,
            hint,
        )

    for start in campaign.start:
        unknown(start, "region", regions)
    for pulses in campaign.sensors:
        unknown(pulses.sensor, "sensor", sensors)
        if pulses.sensor.text in driven:
            diagnostics.error(
                CAMPAIGN_SCHEMA,
                f"'{pulses.sensor.text}' is a new-region sensor of scenario '{mission.name}'",
                campaign.source,
                pulses.sensor.span,
                "the hidden regions drive it: vary where and when they are seen under 'hidden'",
            )
    for variation in campaign.hidden:
        unknown(variation.name, "hidden region", hidden)
        for choice in variation.seen_from or ():
            for region in choice:
                unknown(region, "region", regions)
    if campaign.duration is not None and campaign.duration / scenario.dt > MAX_TICKS:
        diagnostics.error(
            CAMPAIGN_SCHEMA,
            f"'duration' is more than {MAX_TICKS:,} timesteps of scenario '{mission.name}'",
            campaign.source,
            None,
            "shorten the duration",
        )


def variant(scenario: Scenario, params: RunParams) -> Scenario:
    """Return the scenario of one run: the scenario with the run's start, numbers, pulses and regions."""
    kept = tuple(event for event in scenario.events if event.sensor not in params.replaced)
    pulses = tuple(SensorEvent(p.sensor, p.value, At(p.at), p.hold) for p in params.pulses)
    seen = {s.name: s for s in params.hidden}
    hidden = tuple(
        dataclasses.replace(
            region,
            seen_from=seen[name].seen_from or region.seen_from,
            opens_at=_given(seen[name].opens_at, region.opens_at),
        )
        if (name := region.region.name) in seen
        else region
        for region in scenario.hidden
    )
    return dataclasses.replace(
        scenario,
        start=params.start or scenario.start,
        seed=params.seed,
        speed=_given(params.speed, scenario.speed),
        noise=_given(params.noise, scenario.noise),
        duration=_given(params.duration, scenario.duration),
        events=kept + pulses,
        hidden=hidden,
    )


def _given(value: T | None, otherwise: T) -> T:
    return otherwise if value is None else value


def replay_text(mission: Mission, params: RunParams, folder: Path, campaign_path: str) -> str:
    """Return the scenario file of one run, to be written into `folder`: `hindsight run` replays it.

    The scenario's own data with the run's parameters put in, its spec's path made relative to
    `folder`; the events the run replaced are left out, its pulses come after the ones kept, as in
    `variant`."""
    data = yaml.safe_load(mission.scenario.source.text)
    spec = (Path(mission.path).parent / str(data["spec"])).resolve()
    here = folder.resolve()  # relative when both lie in one tree (a checkout), else absolute
    data["spec"] = str(spec) if os.path.commonpath([spec, here]) == "/" else os.path.relpath(spec, here)
    data["seed"] = params.seed
    for key in ("start", "speed", "noise", "duration"):
        value = getattr(params, key)
        if value is not None:
            data[key] = value
    events = [e for e in data.get("events") or () if str(e.get("sensor")) not in params.replaced]
    events += [{"sensor": p.sensor, "value": p.value, "at": p.at, "for": p.hold} for p in params.pulses]
    data["events"] = events
    seen = {s.name: s for s in params.hidden}
    for entry in data.get("hidden") or ():
        found = seen.get(str(entry.get("name")))
        if found is not None and found.seen_from is not None:
            entry["seen_from"] = list(found.seen_from)
        if found is not None and found.opens_at is not None:
            entry["opens_at"] = found.opens_at
    head = (
        f"# Run {params.run} of scenario {mission.name} in campaign {campaign_path}, alone.\n"
        f"# Replay: hindsight run {folder / replay_name(params)}\n"
    )
    return head + yaml.safe_dump(data, sort_keys=False, default_flow_style=None, width=110)


def replay_name(params: RunParams) -> str:
    """Return the file name of a run's replay scenario."""
    return f"{params.scenario}-run{params.run}.scenario.yaml"
