"""Sweeps on a real dask.distributed cluster (2 worker processes): the same exact results
as in-process, also when a worker is killed in the middle of a sweep."""

from __future__ import annotations

import os
import signal
import sys
import threading
import time
from typing import Any

import pytest

distributed = pytest.importorskip("distributed")
cloudpickle = pytest.importorskip("cloudpickle")

from fractions import Fraction  # noqa: E402

from blank_traffic.experiments.fd import jobs_for, point  # noqa: E402
from blank_traffic.experiments.hysteresis import loop  # noqa: E402
from blank_traffic.support.sweep import sweep  # noqa: E402


def slow_square(job: int) -> int:
    """A job slow enough that a sweep is still running when a worker dies."""
    time.sleep(0.25)
    return job * job


@pytest.fixture(scope="module")
def cluster() -> Any:
    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as local:
        yield local


def test_fd_and_hysteresis_on_the_cluster_equal_in_process(cluster: Any) -> None:
    jobs, _ = jobs_for(
        Fraction(1, 2),
        Fraction(1),
        30,
        [Fraction(k, 10) for k in range(1, 10)],
        ["free", "jammed", "random"],
        3,
        0,
    )
    assert sweep(point, jobs, cluster.scheduler_address) == sweep(point, jobs)
    loops = [("1/3", "1", 16, "random", s) for s in range(4)]
    assert sweep(loop, loops, cluster.scheduler_address) == sweep(loop, loops)


def test_killing_a_worker_mid_sweep_loses_and_duplicates_nothing(cluster: Any) -> None:
    jobs = list(range(40))
    result: dict[str, Any] = {}

    def work() -> None:
        result["value"] = sweep(slow_square, jobs, cluster.scheduler_address)

    with distributed.Client(cluster.scheduler_address) as client:
        pids = client.run(os.getpid)
        thread = threading.Thread(target=work)
        thread.start()
        time.sleep(1.5)  # some tasks done, most not
        assert thread.is_alive()
        victim = sorted(pids.values())[0]
        os.kill(victim, signal.SIGKILL)
        thread.join(timeout=60)
        assert not thread.is_alive()
        assert result["value"] == [j * j for j in jobs]
        # the nanny brought a fresh worker up: the cluster still has two
        client.wait_for_workers(2, timeout=30)
        assert victim not in client.run(os.getpid).values()
