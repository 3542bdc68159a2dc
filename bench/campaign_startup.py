"""Start-up of the embedded LocalCluster: two worker processes ready with the runtime imported, forked
or spawned (docs/decisions/0081-local-cluster-forks.md).

    .venv/bin/python bench/campaign_startup.py fork|spawn

The parent imports the runtime and the solver first, as `hindsight campaign` has by the time it starts
its cluster; each worker then imports them in a task (a no-op for a forked one).
"""

from __future__ import annotations

import importlib
import logging
import sys
import time

import dask
from distributed import Client, LocalCluster

MODULES = ("hindsight.runtime.run", "hindsight.runtime.resynthesizer", "hindsight.backends.synthesis")
for name in MODULES:  # the parent has them, as the command has
    importlib.import_module(name)


def imported(_: int) -> int:
    """Import what a run needs, in the worker (already there in a forked one)."""
    for module in MODULES:
        importlib.import_module(module)
    return 1


if __name__ == "__main__":
    method = sys.argv[1]
    t0 = time.perf_counter()
    with dask.config.set({"distributed.worker.multiprocessing-method": method}):
        c = LocalCluster(
            n_workers=2,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            silence_logs=logging.CRITICAL,
        )
    cl = Client(c)
    ws = list(cl.scheduler_info()["workers"])
    cl.gather([cl.submit(imported, k, workers=[w], pure=False) for k, w in enumerate(ws)])
    print(method, round(time.perf_counter() - t0, 2), "s to two workers ready with the runtime imported")
    cl.close()
    c.close()
