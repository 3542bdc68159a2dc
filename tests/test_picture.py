"""The picture of a run (runtime/picture.py, layout.py, timeline.py): Fig. 5.2's memory spans and
labelled points, the timeline strip, and labels that never overlap.

Every bundled scenario is run and laid out; no two label boxes intersect, and the text matplotlib
draws stays inside the box the layout reserved for it. The restaurant run (thesis Section 5.4) is
checked point by point: the memories' spans, the labelled sets and resets (A, C, E, F) and the
sensors going off while a memory carries on (B, D).
"""

from __future__ import annotations

import itertools
import json
from pathlib import Path

import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.text import Text
from shapely import Polygon

from hindsight.backends.solver import Realizable, solve
from hindsight.runtime import layout
from hindsight.runtime.picture import Picture, draw_run, picture_of, picture_to_json, render
from hindsight.runtime.prepare import open_scenario
from hindsight.runtime.resynthesizer import Resynthesizer
from hindsight.runtime.run import run

ROOT = Path(__file__).resolve().parent.parent
SCENARIOS = sorted(ROOT.glob("specs/**/*.scenario.yaml"))
RESTAURANT = ROOT / "specs" / "thesis" / "listing3_restaurant.scenario.yaml"


def _picture(path: Path) -> Picture:
    scenario = open_scenario(path)
    result = solve(scenario.spec)
    assert isinstance(result, Realizable) and result.automaton is not None
    hook = Resynthesizer(scenario.compilation, scenario.source)
    trace = run(scenario, result.automaton, scenario.spec, resynthesize=hook)
    return picture_of(
        scenario.world, scenario.hidden, trace, variables=scenario.spec.variables, sensors=scenario.sensors
    )


@pytest.fixture(scope="module")
def restaurant() -> Picture:
    return _picture(RESTAURANT)


# ---------------------------------------------------------------- labels never overlap


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.name.removesuffix(".scenario.yaml"))
def test_no_two_labels_overlap_and_the_drawn_text_stays_in_its_box(path: Path) -> None:
    picture = _picture(path)
    boxes = [label.box for label in picture.labels]
    assert layout.overlaps(boxes) == [], [
        (picture.labels[i].text, picture.labels[j].text) for i, j in layout.overlaps(boxes)
    ]
    x0, x1, y0, y1 = picture.geometry.limits
    assert all(box.inside(layout.Box(x0, y0, x1, y1)) for box in boxes)
    # every region is named, inside the region wherever its name fits there
    names = {label.text.split("\n")[0] for label in picture.labels if label.kind == "region"}
    assert names == {r.name for r in picture.world.regions} | {h.region.name for h in picture.hidden}
    # what matplotlib draws (in pixels) lies inside the reserved boxes, so drawn texts do not overlap
    figure = render(picture)
    renderer = FigureCanvasAgg(figure).get_renderer()
    axes = figure.axes[0]
    texts = [
        t for t in axes.texts if isinstance(t, Text) and t.get_text() in {lb.text for lb in picture.labels}
    ]
    assert len(texts) == len(picture.labels)
    for text, label in zip(texts, picture.labels, strict=True):
        drawn = text.get_window_extent(renderer)
        (px0, py0), (px1, py1) = axes.transData.transform(
            [(label.box.x0, label.box.y0), (label.box.x1, label.box.y1)]
        )
        assert px0 - 0.5 <= drawn.x0 and drawn.x1 <= px1 + 0.5, label.text
        assert py0 - 0.5 <= drawn.y0 and drawn.y1 <= py1 + 0.5, label.text
    for a, b in itertools.combinations(texts, 2):
        assert not a.get_window_extent(renderer).overlaps(b.get_window_extent(renderer)), (a, b)


def test_names_that_collided_are_apart(restaurant: Picture) -> None:
    """The loading_dock and customer labels and the room names collided before the layout."""
    by_text = {label.text: label for label in restaurant.labels}
    dock = by_text["loading_dock"].box
    customers = [label.box for label in restaurant.labels if "customer on" in label.text]
    assert customers and not any(dock.intersects(box) for box in customers)
    assert dock.inside(layout.Box(10, 0, 14, 3))  # inside its region
    for room in ("room1", "room2", "room3", "kitchen", "check_in_desk", "entrance"):
        region = restaurant.world.regions[restaurant.world.index(room)].polygon
        assert region.contains(by_text[room].box.as_polygon()), room


# ---------------------------------------------------------------- Fig. 5.2 on the restaurant run


def test_each_memory_is_drawn_beside_the_path_while_it_is_true(restaurant: Picture) -> None:
    timeline = restaurant.timeline
    assert timeline.memories == (
        "m_check_in_desk",
        "m_truck",
        "m_truck_loading_dock",
        "m_loading_dock",
        "m_customer_order",
        "m_order_kitchen",
    )
    for memory in timeline.memories:
        spans = [(s.t0, s.t1) for s in restaurant.spans if s.memory == memory]
        assert spans == list(timeline.row(memory).intervals), memory
    styles = {s.memory: s.style for s in restaurant.spans}
    assert len(set(styles.values())) == len(styles)  # a style of its own per memory
    truck = timeline.row("truck").intervals
    assert truck == ((6.0, 8.0),)
    (m_truck,) = timeline.row("m_truck").intervals
    assert m_truck[0] == pytest.approx(6.0, abs=0.11) and m_truck[1] == timeline.duration  # B: it carries on
    customer = timeline.row("m_customer_order").intervals
    orders = [t0 for t0, _ in timeline.row("order").intervals]
    assert [round(t1, 1) for _, t1 in customer] == [round(t, 1) for t in orders]  # E: reset by the order


def test_the_points_where_memories_change_are_labelled_with_names_and_times(restaurant: Picture) -> None:
    events = [label.text.replace("\n", " ") for label in restaurant.labels if label.kind == "event"]
    changes = restaurant.changes

    def labelled(name: str, word: str) -> list[str]:
        found = [c for c in changes if c.name == name and (word in ("set", "on")) == c.value]
        assert found, (name, word)
        texts = [e for e in events if f"{name} {word}" in e]
        assert len(texts) == len(found), (name, word, texts)
        for change, text in zip(found, texts, strict=True):
            assert text.startswith(f"{change.t:g} s:"), text
        return texts

    labelled("m_check_in_desk", "set")  # A
    labelled("m_truck", "set")  # A, with the truck
    assert any("truck on" in text and "m_truck set" in text for text in events)
    labelled("truck", "off")  # B: the truck is gone, the memory stays
    labelled("m_loading_dock", "set")  # C
    labelled("customer", "off")  # D
    labelled("m_customer_order", "reset")  # E
    labelled("m_order_kitchen", "reset")  # F, in the kitchen
    # sensors going off with no memory true are not labelled: before check-in nothing is remembered
    assert all(c.value or c.t > 4 for c in changes if c.group == "sensor")


def test_the_timeline_has_a_row_per_sensor_action_and_memory_in_groups(restaurant: Picture) -> None:
    rows = restaurant.timeline.rows
    assert [row.group for row in rows] == ["sensor"] * 3 + ["action"] + ["memory"] * 6
    assert [row.name for row in rows][:4] == ["truck", "customer", "order", "wear_tux"]
    wear = restaurant.timeline.row("wear_tux").intervals
    dock = restaurant.timeline.row("m_loading_dock").intervals
    assert wear == dock  # the tuxedo is on from the dock on (Listing 3, line 6)
    figure = render(restaurant)
    strip = figure.axes[1]
    assert [t.get_text() for t in strip.get_yticklabels()][-1] == "time"


def test_the_picture_data_is_deterministic_json(restaurant: Picture, tmp_path: Path) -> None:
    text = picture_to_json(restaurant)
    assert text == picture_to_json(_picture(RESTAURANT))
    data = json.loads(text)
    assert data["format"] == "hindsight-picture" and data["version"] == 1
    assert {row["name"] for row in data["timeline"]} >= {"truck", "m_truck"}
    assert len(data["labels"]) == len(restaurant.labels) and len(data["spans"]) == len(restaurant.spans)
    drawn = draw_run(
        restaurant.world,
        restaurant.hidden,
        restaurant.trace,
        tmp_path / "run.png",
        variables=open_scenario(RESTAURANT).spec.variables,
        sensors=(("truck", False),),
    )
    assert picture_to_json(drawn) == text
    assert (tmp_path / "run.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_without_the_spec_every_output_is_an_action_and_nothing_is_a_memory(restaurant: Picture) -> None:
    plain = picture_of(restaurant.world, restaurant.hidden, restaurant.trace)
    assert plain.spans == () and plain.timeline.memories == ()
    assert {row.group for row in plain.timeline.rows} == {"sensor", "action"}


# ---------------------------------------------------------------- the layout


def test_crowded_labels_at_one_point_are_spread_without_overlap() -> None:
    labels = [
        layout.Label((5.0, 5.0), 2.0, 0.4, layout.around((5.0, 5.0), 2.0, 0.4, [0.1, 0.5, 1.0, 1.6]))
        for _ in range(12)
    ]
    boxes = layout.place(labels, layout.Box(0, 0, 10, 10))
    assert layout.overlaps(boxes) == []
    assert boxes[0] == layout.centred((5.0 + 0.1 + 1.0, 5.0), 2.0, 0.4)  # the first takes the first place


def test_a_name_goes_inside_its_region_below_another_name_there() -> None:
    room = Polygon([(0, 0), (4, 0), (4, 3), (0, 3)])
    first = layout.Label((2, 1.5), 3.0, 0.5, layout.within(room, 3.0, 0.5, 0.25), room)
    second = layout.Label((2, 1.5), 3.0, 0.5, layout.within(room, 3.0, 0.5, 0.25), room)
    a, b = layout.place([first, second], layout.Box(-1, -1, 5, 4))
    assert not a.intersects(b) and room.contains(a.as_polygon()) and room.contains(b.as_polygon())
    assert a.y1 == pytest.approx(3 - 0.125) and b.y1 <= a.y0  # from the top down
