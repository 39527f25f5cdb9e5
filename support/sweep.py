"""The one sweep function (docs/DESIGN.md, Experiments): a list of jobs in, their exact
results out, in job order.  In-process by default; on a dask.distributed cluster when a
scheduler address is given.  Nothing else in the project imports Dask.

A job function must be a module-level function (so that it pickles) of one job, and
deterministic: the same job gives the same result wherever it runs.  On a cluster a task
whose worker dies is run again by the scheduler (Dask's ``allowed-failures``), and each
result is taken from the one future of its job, so nothing is lost or counted twice.
"""

from __future__ import annotations

import re
import socket
from collections.abc import Callable, Sequence
from typing import Any, TypeVar

from blank_traffic.spec import ModelError
from blank_traffic.support.extras import require
from blank_traffic.support.progress import Progress

J = TypeVar("J")
R = TypeVar("R")


#: Seconds to wait for the scheduler to answer before the sweep is refused.
CONNECT_TIMEOUT = 10
_ADDRESS = re.compile(r"(?P<scheme>[A-Za-z][A-Za-z0-9+.-]*)://(?P<rest>.*)", re.ASCII)
_HOST_PORT = re.compile(
    r"(?P<host>\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9._-]+):(?P<port>[0-9]{1,5})", re.ASCII
)


def parse_scheduler(scheduler: object) -> tuple[str, int] | None:
    """The (host, port) of a scheduler address tcp://HOST:PORT, or None for in-process;
    anything else is refused in one line (the other transports of Dask, tls, ucx,
    inproc, ws, need a security or transport configuration the sweep does not pass)."""
    if scheduler is None:
        return None
    example = "tcp://127.0.0.1:8786"
    if not isinstance(scheduler, str):
        raise ModelError(f"--scheduler: expected an address such as {example}, got {scheduler!r}")
    found = _ADDRESS.fullmatch(scheduler.strip())
    if found is None:
        raise ModelError(f"--scheduler {scheduler[:60]!r}: expected an address such as {example}")
    if found["scheme"] != "tcp":
        raise ModelError(
            f"--scheduler {scheduler[:60]}: the transport {found['scheme']!r} is not "
            f"supported; give the scheduler's tcp address, such as {example}"
        )
    hostport = _HOST_PORT.fullmatch(found["rest"])
    if hostport is None:
        raise ModelError(
            f"--scheduler {scheduler[:60]}: expected tcp://HOST:PORT with a port number, "
            f"such as {example}"
        )
    port = int(hostport["port"])
    if not 1 <= port <= 65535:
        raise ModelError(f"--scheduler {scheduler[:60]}: the port must be 1 to 65535, got {port}")
    return hostport["host"].strip("[]"), port


def check_scheduler(scheduler: object) -> str | None:
    """A scheduler address such as ``tcp://127.0.0.1:8786`` (checked), or None."""
    if parse_scheduler(scheduler) is None:
        return None
    assert isinstance(scheduler, str)
    return scheduler.strip()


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


def _reachable(address: str) -> None:
    """Refuse at once a scheduler nobody listens at (Dask's own client retries for its
    whole timeout and longer)."""
    where = parse_scheduler(address)
    assert where is not None
    try:
        with socket.create_connection(where, timeout=CONNECT_TIMEOUT):
            pass
    except OSError as err:
        raise ModelError(
            f"--scheduler {address}: cannot connect ({err.strerror or err}); start the "
            "scheduler (dask scheduler) or check the address"
        ) from None


def _on_cluster(fn: Callable[[J], R], jobs: list[J], address: str, label: str) -> list[R]:
    _reachable(address)  # before importing distributed, which takes seconds
    distributed: Any = require("distributed", "--scheduler")
    try:
        client = distributed.Client(address, timeout=f"{CONNECT_TIMEOUT}s")
    except (OSError, TimeoutError, ValueError) as err:
        raise ModelError(f"--scheduler {address}: cannot connect ({err})") from None
    try:
        futures = client.map(fn, jobs, pure=False)
        with Progress(len(jobs), label) as bar:
            for _ in distributed.as_completed(futures):
                bar.update()
        return list(client.gather(futures))
    finally:
        client.close()
