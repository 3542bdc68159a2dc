"""The one rendering of diagnostics: location, sentence, carets, hint."""

from hindsight.compiler.diagnostics import Diagnostic, did_you_mean, render
from hindsight.compiler.source import Source, Span


def test_render_points_carets_under_the_span() -> None:
    source = Source("specs/patrol.spec", "map: m.yaml\n---\nGo to kitchn.\n")
    start = source.text.index("kitchn")
    diagnostic = Diagnostic(
        "error",
        "unknown-name",
        "unknown region 'kitchn'",
        source,
        Span(start, start + 6),
        did_you_mean("kitchn", ["kitchen", "hall"]),
    )
    assert render(diagnostic) == (
        "specs/patrol.spec:3:7: error: unknown region 'kitchn' [unknown-name]\n"
        "     3 | Go to kitchn.\n"
        "       |       ^^^^^^\n"
        "  hint: did you mean 'kitchen'?"
    )


def test_did_you_mean_is_silent_when_nothing_is_close() -> None:
    assert did_you_mean("zzz", ["kitchen"]) is None
