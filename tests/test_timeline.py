"""runtime/timeline.py: what was true when, from a trace's events (Fig. 5.2's timeline strip)."""

from __future__ import annotations

from hindsight.compiler import gr1, maps
from hindsight.compiler.source import Source
from hindsight.runtime.run import Event, Trace
from hindsight.runtime.timeline import timeline_of


def _trace(*events: Event) -> Trace:
    return Trace(
        dt=0.1,
        ticks=100,
        poses=((0.0, 0.0, 0.0),),
        events=events,
        known=maps.Map(Source("m", ""), (), (), ()),
    )


def _variables() -> tuple[gr1.Variable, ...]:
    return (gr1.Variable("hazard", "sensor"), gr1.Variable("flag", "action"), gr1.Variable("m_x", "memory"))


def test_an_immediate_action_is_on_from_its_actions_event_until_the_state_turns_it_off() -> None:
    trace = _trace(
        Event(0.0, "state", 0, 0, {"state": 0, "outputs": ()}),
        Event(2.0, "sensor", 1, 0, {"sensor": "hazard", "value": True}),
        Event(2.0, "actions", 1, 0, {"state": 3, "actions": ("flag",)}),
        Event(4.0, "state", 2, 0, {"state": 3, "outputs": ("flag", "m_x")}),
        Event(5.0, "actions", 2, 0, {"state": 4, "actions": ()}),
        Event(7.0, "state", 3, 0, {"state": 4, "outputs": ("m_x",)}),
    )
    timeline = timeline_of(trace, _variables())
    assert timeline.row("flag").intervals == ((2.0, 5.0),)  # on when chosen, off when the next is chosen
    assert timeline.row("m_x").intervals == ((4.0, 10.0),)  # a memory changes with the states only
    assert timeline.row("hazard").intervals == ((2.0, 10.0),)


def test_without_actions_events_actions_follow_the_states() -> None:
    trace = _trace(
        Event(0.0, "state", 0, 0, {"state": 0, "outputs": ()}),
        Event(4.0, "state", 2, 0, {"state": 3, "outputs": ("flag",)}),
        Event(7.0, "state", 3, 0, {"state": 4, "outputs": ()}),
    )
    assert timeline_of(trace, _variables()).row("flag").intervals == ((4.0, 7.0),)
