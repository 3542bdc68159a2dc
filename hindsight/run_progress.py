"""A status line on stderr for a long `hindsight run`: simulated seconds out of the duration, a bar.

In: the run's progress calls (`runtime.run.run(progress=...)`: the simulated time and the duration).
Out: a tqdm bar redrawn in place, shown only once the run has taken `DELAY` seconds of wall time
(short runs print nothing, so their output stays as it was), and closed by `close()`. The wall
clock is read here, by the command line, never by the run itself (whose trace stays reproducible).
"""

from __future__ import annotations

import sys
import time
from typing import Any, TextIO

DELAY = 2.0  # seconds of wall time before the bar appears
REFRESH = 0.2  # at most this often (tqdm's mininterval)
FORMAT = "{desc}: {percentage:3.0f}%|{bar}| {n:.0f}/{total:.0f} simulated s [{elapsed}<{remaining}]"


class RunStatus:
    """A progress callback drawing how far the simulation is, after `delay` seconds."""

    def __init__(self, stream: TextIO | None = None, *, delay: float = DELAY, name: str = "run") -> None:
        self.stream = stream or sys.stderr
        self.delay = delay
        self.name = name
        self.started = time.monotonic()
        self.bar: Any = None
        self.shown = 0.0

    def __call__(self, t: float, duration: float) -> None:
        if self.bar is None:
            if time.monotonic() - self.started < self.delay:
                return
            from tqdm import tqdm  # type: ignore[import-untyped]

            self.bar = tqdm(
                file=self.stream,
                total=round(duration, 3),
                desc=f"hindsight run {self.name}",
                mininterval=REFRESH,
                dynamic_ncols=True,
                leave=False,
                bar_format=FORMAT,
            )
        self.bar.update(round(t - self.shown, 3))
        self.shown = t

    def close(self) -> None:
        """Take the bar away (the summary follows on stdout)."""
        if self.bar is not None:
            self.bar.close()
            self.bar = None
