"""A campaign's headline figures and its report: the rows in, summary.json and report.html out.

`figures` computes what both show: per scenario the share of runs that met each goal (at least once,
only vacuously, never), when each goal was first met, the re-synthesis latencies, how runs ended,
and the worst runs, each with a scenario file written for it (`missions.replay_text`) and the
`hindsight run` command that replays it alone. report.html is one file: the charts are inline SVG,
with no script and nothing fetched.
"""

from __future__ import annotations

import html
import json
import math
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hindsight.campaign.missions import Mission, replay_name, replay_text
from hindsight.campaign.sampling import RunParams
from hindsight.campaign.worker import Row

WORST = 5  # worst runs listed, each with a replay scenario
REPLAY = "replay"


@dataclass(frozen=True, slots=True)
class Worst:
    row: Row
    why: str
    replay: str  # the command


def badness(row: Row) -> tuple[Any, ...]:
    """Order runs from worst: an error, stuck, violations, a refused re-synthesis, an early end, the
    goals never met (not even vacuously), those met only vacuously, then the latest first times."""
    never = sum(goal["met"] == 0 and goal["vacuous"] == 0 for goal in row["goals"])
    vacuous = sum(goal["met"] == 0 and goal["vacuous"] > 0 for goal in row["goals"])
    late = sum(goal["first_s"] or 0.0 for goal in row["goals"])
    return (
        row["error"] is not None,
        row["stuck"],
        row["violations"],
        row["refused"],
        row["end"] != "duration",
        never,
        vacuous,
        late,
        -row["run"],
    )


def why(row: Row) -> str:
    """Say in a line what went wrong in a run (or what was worst in it)."""
    if row["error"] is not None:
        return "error: " + str(row["error"]).splitlines()[0]
    parts = []
    if row["stuck"]:
        parts.append("stuck")
    if row["violations"]:
        parts.append(f"{row['violations']} environment-assumption violations")
    if row["refused"]:
        parts.append("re-synthesis refused")
    if row["end"] != "duration" and not row["stuck"]:
        parts.append(f"ended by {row['end']}")
    never = [goal["goal"] for goal in row["goals"] if goal["met"] == 0 and goal["vacuous"] == 0]
    if never:
        parts.append("never met: " + "; ".join(never))
    vacuous = [goal["goal"] for goal in row["goals"] if goal["met"] == 0 and goal["vacuous"] > 0]
    if vacuous:
        parts.append("met only vacuously: " + "; ".join(vacuous))
    return ", ".join(parts) or "every goal met; the latest first times"


def params_of(row: Row, replaced: tuple[str, ...]) -> RunParams:
    """Rebuild a run's parameters from its row; `replaced`: the sensors whose events the pulses replace."""
    from hindsight.campaign.sampling import Pulse, Seen

    pulses = tuple(Pulse(sensor, at, hold) for sensor, at, hold in json.loads(row["pulses"]))
    hidden = tuple(
        Seen(name, tuple(seen) if seen else None, opens) for name, seen, opens in json.loads(row["hidden"])
    )
    return RunParams(
        scenario=row["scenario"],
        run=row["run"],
        seed=row["seed"],
        start=row["start"],
        speed=row["speed"],
        noise=row["noise"],
        duration=row["duration"],
        pulses=pulses,
        hidden=hidden,
        replaced=replaced,
    )


def _quantiles(values: Sequence[float]) -> dict[str, float] | None:
    if not values:
        return None
    ordered = sorted(values)

    def at(q: float) -> float:
        return ordered[min(len(ordered) - 1, max(0, math.ceil(q * len(ordered)) - 1))]

    return {
        "min": round(ordered[0], 3),
        "median": round(at(0.5), 3),
        "p95": round(at(0.95), 3),
        "max": round(ordered[-1], 3),
    }


def figures(
    rows: Sequence[Row],
    missions: Sequence[Mission],
    replaced: tuple[str, ...],
    output: Path,
    campaign_path: str,
    *,
    seconds: float,
    threads: int,
    skipped: int,
) -> dict[str, Any]:
    """Return the headline figures, and write the worst runs' replay scenarios into output/replay."""
    scenarios = []
    for mission in missions:
        mine = [row for row in rows if row["scenario"] == mission.name]
        goals: dict[str, dict[str, Any]] = {}
        for row in mine:
            for goal in row["goals"]:
                entry = goals.setdefault(goal["goal"], {"met": 0, "vacuous_only": 0, "never": 0, "first": []})
                if goal["met"]:
                    entry["met"] += 1
                    entry["first"].append(goal["first_s"])
                elif goal["vacuous"]:
                    entry["vacuous_only"] += 1
                else:
                    entry["never"] += 1
        ran = [row for row in mine if row["error"] is None]
        latencies = [s for row in mine for s in row["wall_resynthesis_s"]]
        scenarios.append(
            {
                "name": mission.name,
                "duration": mission.scenario.duration,
                "runs": len(mine),
                "ok": sum(row["ok"] for row in mine),
                "errors": len(mine) - len(ran),
                "with_violations": sum(row["violations"] > 0 for row in mine),
                "stuck": sum(row["stuck"] for row in mine),
                "ends": dict(sorted(Counter(row["end"] for row in mine).items())),
                "goals": [
                    {
                        "goal": text,
                        "met_runs": entry["met"],
                        "vacuous_only_runs": entry["vacuous_only"],
                        "never_runs": entry["never"],
                        "success_rate": round(entry["met"] / len(ran), 4) if ran else 0.0,
                        "first_met_s": _quantiles(entry["first"]),
                        "first": sorted(entry["first"]),
                    }
                    for text, entry in goals.items()
                ],
                "resyntheses": sum(row["resyntheses"] for row in mine),
                "resynthesis_latency_s": _quantiles(latencies),
                "latencies": latencies,
            }
        )
    worst = _worst(rows, missions, replaced, output, campaign_path)
    done_now = len(rows) - skipped
    return {
        "format": "hindsight-campaign-summary",
        "version": 1,
        "campaign": campaign_path,
        "runs": len(rows),
        "ok": sum(row["ok"] for row in rows),
        "failed": sum(not row["ok"] for row in rows),
        "errors": sum(row["error"] is not None for row in rows),
        "scenarios": scenarios,
        "worst": [
            {
                "scenario": w.row["scenario"],
                "run": w.row["run"],
                "seed": w.row["seed"],
                "why": w.why,
                "replay": w.replay,
            }
            for w in worst
        ],
        "wall": {
            "seconds": round(seconds, 3),
            "runs_done": done_now,
            "skipped": skipped,
            "threads": threads,
            "runs_per_second": round(done_now / seconds, 3) if seconds > 0 and done_now else None,
            "mean_run_s": round(sum(r["wall_time_s"] for r in rows) / len(rows), 3) if rows else None,
        },
    }


def _worst(
    rows: Sequence[Row],
    missions: Sequence[Mission],
    replaced: tuple[str, ...],
    output: Path,
    campaign_path: str,
) -> list[Worst]:
    by_name = {m.name: m for m in missions}
    folder = output / REPLAY
    found = []
    for row in sorted(rows, key=badness, reverse=True)[:WORST]:
        mission = by_name[row["scenario"]]
        params = params_of(row, replaced)
        folder.mkdir(parents=True, exist_ok=True)
        path = folder / replay_name(params)
        temporary = path.with_name(f".{path.name}.tmp")
        temporary.write_text(replay_text(mission, params, folder, campaign_path), encoding="utf-8")
        temporary.replace(path)
        found.append(Worst(row, why(row), f"hindsight run {path}"))
    return found


def summary_json(figures: dict[str, Any]) -> str:
    """Return summary.json: the figures without the per-run lists the charts use."""

    def trimmed(value: Any) -> Any:
        if isinstance(value, dict):
            return {k: trimmed(v) for k, v in value.items() if k not in ("first", "latencies")}
        if isinstance(value, list):
            return [trimmed(v) for v in value]
        return value

    return json.dumps(trimmed(figures), indent=2, sort_keys=True) + "\n"


# ---------------------------------------------------------------- report.html

_STYLE = """
body{font:14px/1.45 system-ui,sans-serif;margin:24px auto;max-width:1000px;color:#222;padding:0 16px}
h1{font-size:22px;margin:0 0 4px} h2{font-size:18px;margin:28px 0 8px;border-bottom:1px solid #ddd}
h3{font-size:15px;margin:18px 0 6px} .head{display:flex;gap:14px;flex-wrap:wrap;margin:12px 0}
.card{border:1px solid #ddd;border-radius:6px;padding:8px 14px;min-width:110px}
.card b{display:block;font-size:20px} .bad b{color:#b3261e} .good b{color:#1b7f3b}
table{border-collapse:collapse;margin:6px 0}
td,th{border-bottom:1px solid #eee;padding:3px 10px;text-align:left;vertical-align:top}
code{background:#f5f5f5;padding:1px 4px;border-radius:3px;font-size:12px;word-break:break-all}
svg text{font:11px system-ui,sans-serif;fill:#333} .note{color:#666;font-size:12px}
"""
_GREEN, _GREY, _RED, _BLUE = "#2e9e55", "#b8b8b8", "#d9534f", "#3f7fbf"


def report_html(figures: dict[str, Any]) -> str:
    """Return report.html for the figures."""
    e = html.escape
    wall = figures["wall"]
    rate = f"{wall['runs_per_second']:.2f}" if wall["runs_per_second"] else "-"
    cards = [
        ("runs", figures["runs"], ""),
        ("ok", figures["ok"], "good"),
        ("failed", figures["failed"], "bad" if figures["failed"] else "good"),
        ("errors", figures["errors"], "bad" if figures["errors"] else "good"),
        ("runs / s (this call)", rate, ""),
        ("wall s / run", f"{wall['mean_run_s']:.2f}" if wall["mean_run_s"] is not None else "-", ""),
        ("worker threads", wall["threads"] or "-", ""),
    ]
    parts = [
        "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>",
        f"<title>Campaign {e(figures['campaign'])}</title><style>{_STYLE}</style></head><body>",
        f"<h1>Campaign <code>{e(figures['campaign'])}</code></h1>",
        f"<div class='note'>{figures['runs']} runs; a run is ok when it lasted its duration without an"
        " environment-assumption violation, without getting stuck and without an error."
        f" {wall['runs_done']} done now in {wall['seconds']:.1f} s,"
        f" {wall['skipped']} found done before.</div>",
        "<div class='head'>",
        *(f"<div class='card {c}'><b>{e(str(v))}</b>{e(k)}</div>" for k, v, c in cards),
        "</div>",
    ]
    for scenario in figures["scenarios"]:
        parts += _scenario_section(scenario)
    parts.append(
        "<h2>Worst runs</h2><table><tr><th>run</th><th>seed</th><th>what, and its replay alone</th></tr>"
    )
    for worst in figures["worst"]:
        parts.append(
            f"<tr><td>{e(worst['scenario'])} #{worst['run']}</td><td>{worst['seed']}</td>"
            f"<td>{e(worst['why'])}<br><code>{e(worst['replay'])}</code></td></tr>"
        )
    parts.append("</table></body></html>\n")
    return "\n".join(parts)


def _scenario_section(scenario: dict[str, Any]) -> list[str]:
    e = html.escape
    ends = ", ".join(f"{e(k)}: {v}" for k, v in scenario["ends"].items())
    parts = [
        f"<h2>{e(scenario['name'])}</h2>",
        f"<div class='note'>{scenario['runs']} runs, {scenario['ok']} ok; ended by {ends};"
        f" {scenario['with_violations']} with violations, {scenario['stuck']} stuck,"
        f" {scenario['errors']} errors; {scenario['resyntheses']} re-syntheses.</div>",
        "<h3>Success rate per goal</h3>",
        _success_chart(scenario["goals"]),
        "<h3>Time to each goal (first met, simulated s)</h3>",
        _first_chart(scenario["goals"], scenario["duration"]),
    ]
    if scenario["latencies"]:
        parts += ["<h3>Re-synthesis latency (wall s)</h3>", _histogram(scenario["latencies"])]
    return parts


def _label(text: str, width: int = 58) -> str:
    """Return a goal's text cut to `width`, keeping the quantifier member that tells goals apart, with
    the whole text as its tooltip."""
    return f"<title>{html.escape(text)}</title>{_cut(text, width)}"


def _cut(text: str, width: int) -> str:
    if len(text) <= width:
        return html.escape(text)
    head, member = (
        (text[: text.rindex(" (")], text[text.rindex(" (") :]) if text.endswith(")") else (text, "")
    )
    room = max(12, width - len(member) - 1)
    return html.escape(head[:room] + "…" + member[: width - room - 1])


def _success_chart(goals: list[dict[str, Any]]) -> str:
    left, bar, row = 380, 420, 22
    height = row * len(goals) + 30
    out = [f"<svg width='{left + bar + 60}' height='{height}' role='img'>"]
    for k, goal in enumerate(goals):
        y = 6 + k * row
        total = goal["met_runs"] + goal["vacuous_only_runs"] + goal["never_runs"] or 1
        x = left
        out.append(f"<text x='{left - 6}' y='{y + 13}' text-anchor='end'>{_label(goal['goal'])}</text>")
        for count, colour in (
            (goal["met_runs"], _GREEN),
            (goal["vacuous_only_runs"], _GREY),
            (goal["never_runs"], _RED),
        ):
            width = bar * count / total
            if width > 0:
                out.append(f"<rect x='{x:.1f}' y='{y}' width='{width:.1f}' height='16' fill='{colour}'/>")
            x += width
        out.append(f"<text x='{left + bar + 6}' y='{y + 13}'>{100 * goal['met_runs'] / total:.0f}%</text>")
    y = height - 10
    for k, (name, colour) in enumerate((("met", _GREEN), ("only vacuously", _GREY), ("never", _RED))):
        out.append(f"<rect x='{left + k * 120}' y='{y - 9}' width='10' height='10' fill='{colour}'/>")
        out.append(f"<text x='{left + k * 120 + 14}' y='{y}'>{name}</text>")
    out.append("</svg>")
    return "".join(out)


def _first_chart(goals: list[dict[str, Any]], duration: float) -> str:
    """A box per goal: the first times' range, quartiles and median, over 0 .. the duration."""
    left, axis, row = 380, 420, 22
    height = row * len(goals) + 34
    span = max(duration, max((max(g["first"]) for g in goals if g["first"]), default=1.0))
    out = [f"<svg width='{left + axis + 60}' height='{height}' role='img'>"]

    def x(t: float) -> float:
        return left + axis * t / span

    for k, goal in enumerate(goals):
        y = 6 + k * row
        out.append(f"<text x='{left - 6}' y='{y + 13}' text-anchor='end'>{_label(goal['goal'])}</text>")
        values = goal["first"]
        if not values:
            out.append(f"<text x='{left}' y='{y + 13}' fill='#999'>never met</text>")
            continue
        q = [values[min(len(values) - 1, int(p * (len(values) - 1) + 0.5))] for p in (0, 0.25, 0.5, 0.75, 1)]
        out.append(f"<line x1='{x(q[0]):.1f}' x2='{x(q[4]):.1f}' y1='{y + 8}' y2='{y + 8}' stroke='#555'/>")
        out.append(
            f"<rect x='{x(q[1]):.1f}' y='{y + 2}' width='{max(1.0, x(q[3]) - x(q[1])):.1f}' height='12'"
            f" fill='{_BLUE}' fill-opacity='0.55' stroke='{_BLUE}'/>"
        )
        out.append(
            f"<line x1='{x(q[2]):.1f}' x2='{x(q[2]):.1f}' y1='{y + 1}' y2='{y + 15}'"
            " stroke='#111' stroke-width='2'/>"
        )
    base = height - 22
    out.append(f"<line x1='{left}' x2='{left + axis}' y1='{base}' y2='{base}' stroke='#999'/>")
    for k in range(6):
        t = span * k / 5
        out.append(f"<text x='{x(t):.1f}' y='{base + 14}' text-anchor='middle'>{t:.0f}</text>")
    out.append("</svg>")
    return "".join(out)


def _histogram(values: Sequence[float], bins: int = 24) -> str:
    low, high = 0.0, max(values) * 1.02 or 1.0
    counts = [0] * bins
    for v in values:
        counts[min(bins - 1, int((v - low) / (high - low) * bins))] += 1
    width, height, left = 720, 160, 40
    top = max(counts) or 1
    step = width / bins
    out = [f"<svg width='{left + width + 20}' height='{height + 34}' role='img'>"]
    for k, count in enumerate(counts):
        h = height * count / top
        out.append(
            f"<rect x='{left + k * step + 1:.1f}' y='{height - h + 4:.1f}' width='{step - 2:.1f}'"
            f" height='{h:.1f}' fill='{_BLUE}'><title>{count}</title></rect>"
        )
    out.append(f"<line x1='{left}' x2='{left + width}' y1='{height + 4}' y2='{height + 4}' stroke='#999'/>")
    for k in range(5):
        t = low + (high - low) * k / 4
        out.append(
            f"<text x='{left + width * k / 4:.1f}' y='{height + 18}' text-anchor='middle'>{t:.3f}</text>"
        )
    out.append(f"<text x='4' y='14'>{top}</text><text x='4' y='{height + 4}'>0</text>")
    out.append(
        f"<text x='{left + width}' y='{height + 32}' text-anchor='end'>{len(values)} re-syntheses</text>"
    )
    out.append("</svg>")
    return "".join(out)
