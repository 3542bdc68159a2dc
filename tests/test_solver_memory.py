"""`--max-memory` bounds the whole solving process's resident memory, with and without capi."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from hindsight.backends.solver.limits import (
    MB,
    LimitExceeded,
    Limits,
    Watch,
    resident_bytes,
    run_watched,
)
from hindsight.backends.solver.supervised import watched
from hindsight.cli import main
from tests.test_solver_cli import exponential_slugsin
from tests.test_supervised_timeout import NO_CAPI, synth_without_capi

LIMIT = 4


def test_memory_held_outside_cudd_is_bounded_at_the_ticks() -> None:
    bound = resident_bytes() // MB + 60
    held: list[bytearray] = []
    at_stop: list[int] = []

    def grow(watch: Watch) -> None:
        watch.process_bound = bound * MB  # as attach sets it, without a BDD manager
        for _ in range(400):  # 400 MB if nothing stopped it
            held.append(bytearray(MB))
            held[-1][::4096] = b"x" * len(held[-1][::4096])  # touch every page: resident, not reserved
            at_stop[:] = [resident_bytes()]
            watch.encoding()

    with pytest.raises(LimitExceeded) as stopped:
        run_watched(Limits(max_memory=bound), None, grow)
    assert stopped.value.limit == "memory"
    assert len(held) < 400
    assert at_stop[0] <= (bound + 2) * MB  # stopped at the first tick past the bound
    held.clear()


def test_a_bound_below_what_the_process_holds_stops_at_once() -> None:
    with pytest.raises(
        LimitExceeded, match=r"the memory limit of 1 MB: the process holds \d+ MB before it solves"
    ):
        watched(Limits(max_memory=1), None, lambda watch: pytest.fail("the body ran"))


def test_synth_reports_a_bound_below_the_start_in_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    spec = tmp_path / "small.slugsin"
    spec.write_text(exponential_slugsin(3))
    assert main(["synth", str(spec), "--max-memory", "1", "-o", str(tmp_path / "out")]) == LIMIT
    (line,) = capsys.readouterr().err.splitlines()
    assert line.startswith("hindsight synth: stopped at the memory limit of 1 MB: the process holds ")
    assert not (tmp_path / "out").exists()


# with 12 MB to spare CUDD's own bound gives up first; with 80 the process's bound stops it (make fuzz:
# 2-10 s each; make test bounds memory without capi in tests/test_supervised_timeout.py's child)
@pytest.mark.parametrize("headroom", [pytest.param(h, marks=pytest.mark.slow) for h in (12, 80)])
def test_without_capi_the_memory_bound_still_stops_the_solve(tmp_path: Path, headroom: int) -> None:
    spec = tmp_path / "big.slugsin"
    spec.write_text(exponential_slugsin(24))  # 2^24 nodes: about 600 MB without a bound
    probe = [sys.executable, "-c", "import hindsight.cli, resource; print(resource.getrusage(0).ru_maxrss)"]
    start = int(subprocess.run(probe, capture_output=True, text=True, env=NO_CAPI, check=True).stdout) // 1024
    bound = start + headroom
    done = synth_without_capi(str(spec), "--only-realizability", "--max-memory", str(bound))
    assert done.returncode == LIMIT, done.stderr
    assert done.stderr.count("hindsight: note: CUDD cannot be interrupted from inside") == 1
    assert f"stopped at the memory limit of {bound} MB" in done.stderr
    assert "Traceback" not in done.stderr
