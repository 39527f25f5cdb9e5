"""The one sweep function (docs/DESIGN.md, Experiments): a list of jobs in, their exact
results out, in job order.  In-process by default; on a dask.distributed cluster when a
scheduler address is given.  Nothing else in the project imports Dask.

A job function must be a module-level function (so that it pickles) of one job, and
deterministic: the same job gives the same result wherever it runs.  On a cluster a task
whose worker dies is run again by the scheduler (Dask's ``allowed-failures``), and each
result is taken from the one future of its job, so nothing is lost or counted twice.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, TypeVar

from blank_traffic.extras import require
from blank_traffic.progress import Progress
from blank_traffic.spec import ModelError

J = TypeVar("J")
R = TypeVar("R")


def check_scheduler(scheduler: object) -> str | None:
    """A scheduler address such as ``tcp://127.0.0.1:8786``, or None for in-process."""
    if scheduler is None:
        return None
    if not isinstance(scheduler, str) or "://" not in scheduler or scheduler.endswith("://"):
        raise ModelError(
            f"--scheduler: expected an address such as tcp://127.0.0.1:8786, got {scheduler!r}"
        )
    return scheduler


def sweep(
    fn: Callable[[J], R],
    jobs: Sequence[J],
    scheduler: str | None = None,
    label: str = "sweep",
) -> list[R]:
    """``[fn(job) for job in jobs]``, with a progress bar on a terminal for long sweeps,
    in-process or on the Dask cluster at ``scheduler``."""
    address = check_scheduler(scheduler)
    jobs = list(jobs)
    if address is None:
        results = []
        with Progress(len(jobs), label) as bar:
            for job in jobs:
                results.append(fn(job))
                bar.update()
        return results
    return _on_cluster(fn, jobs, address, label)


def _on_cluster(fn: Callable[[J], R], jobs: list[J], address: str, label: str) -> list[R]:
    distributed: Any = require("distributed", "--scheduler")
    try:
        client = distributed.Client(address, timeout="10s")
    except (OSError, TimeoutError) as err:
        raise ModelError(f"--scheduler {address}: cannot connect ({err})") from None
    try:
        futures = client.map(fn, jobs, pure=False)
        with Progress(len(jobs), label) as bar:
            for _ in distributed.as_completed(futures):
                bar.update()
        return list(client.gather(futures))
    finally:
        client.close()
