"""The numeric options of the command line, each read one way wherever it appears.

In: the text of `--timeout SECONDS` or `--max-memory MB` (synth, compile --synth, run, studio), or of
`--max-states N` (synth, compile --synth, run). Out: the
number, or argparse.ArgumentTypeError with one sentence (argparse's usage error, exit 2). 0, negatives,
nan, inf and values past the range are refused here, once, so no command passes them on to a timer,
to CUDD's byte count or to a Studio job.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable

MAX_TIMEOUT = 366 * 24 * 3600.0  # seconds: a year; beyond it a timer is no limit
MAX_MEMORY_MB = 1 << 24  # 16 TiB: CUDD's byte count must fit its unsigned long
MAX_STATES = 10**12  # strategy states: far past any automaton that fits in memory


def positive_option(kind: type[float] | type[int], unit: str, most: float) -> Callable[[str], float | int]:
    """argparse's type of a numeric option: a `kind` above 0 and at most `most` (nan and inf refused)."""

    def parse(text: str) -> float | int:
        wanted = f"expected a positive number of {unit}, at most {most:,.0f}, got {text!r}"
        try:
            value = kind(text)
        except (ValueError, OverflowError):
            raise argparse.ArgumentTypeError(wanted) from None
        if not 0 < value <= most:  # false for nan; inf is above `most`
            raise argparse.ArgumentTypeError(wanted)
        return value

    parse.__name__ = kind.__name__
    return parse


timeout_option = positive_option(float, "seconds", MAX_TIMEOUT)
memory_option = positive_option(int, "megabytes", MAX_MEMORY_MB)
states_option = positive_option(int, "states", MAX_STATES)
