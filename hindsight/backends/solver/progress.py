"""A status line on stderr for a long solve: Z iteration, goal, cpre calls, live BDD nodes, elapsed time.

In: the solver's `Progress` snapshots (as `solve(progress=...)` calls it). Out: one line redrawn in
place by tqdm, shown only once the solve has run `DELAY` seconds (short solves print nothing), and
closed by `close()`. tqdm is imported only when the line first appears, so a short run never pays for
it (start-up matters: docs/solver.md).
"""

from __future__ import annotations

import sys
from typing import Any, TextIO

from hindsight.backends.solver.limits import Progress

DELAY = 2.0  # seconds of work before the line appears
REFRESH = 0.2  # at most this often (tqdm's mininterval)


class StatusLine:
    """A progress callback drawing the solve's state on a stream (stderr), after `delay` seconds."""

    def __init__(
        self, stream: TextIO | None = None, *, delay: float = DELAY, refresh: float = REFRESH
    ) -> None:
        self.stream = stream or sys.stderr
        self.delay, self.refresh = delay, refresh
        self.bar: Any = None

    def __call__(self, progress: Progress) -> None:
        if self.bar is None:
            if progress.elapsed < self.delay:
                return
            from tqdm import tqdm  # type: ignore[import-untyped]

            self.bar = tqdm(
                file=self.stream,
                bar_format="{desc}",
                mininterval=self.refresh,
                dynamic_ncols=True,
                leave=False,
            )
        self.bar.set_description_str(f"hindsight synth: {progress.describe()}", refresh=False)
        self.bar.update(0)  # redraws when REFRESH has passed since the last drawing

    def close(self) -> None:
        """Take the line away (the verdict or the limit message follows on its own line)."""
        if self.bar is not None:
            self.bar.close()
            self.bar = None
