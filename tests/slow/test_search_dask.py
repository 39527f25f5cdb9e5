"""`blank-traffic search --scheduler` on a real dask.distributed LocalCluster (2 worker
processes, started here): a registry claim through the command line gives the verdict,
minimal counterexample and instance count of the in-process search."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from blank_traffic.cli import main

distributed = pytest.importorskip("distributed")


@pytest.fixture(scope="module")
def address():
    with distributed.LocalCluster(
        n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None
    ) as cluster:
        yield cluster.scheduler_address


@pytest.mark.parametrize(
    "argv",
    [
        ["search", "thm-2.1", "--max-sites", "6", "--a", "1/3,1/2"],
        ["search", "thm-2.1-corrected", "--max-sites", "6", "--a", "1/2"],
        ["search", "fd", "--max-sites", "4"],
    ],
)
def test_scheduler_equals_in_process(address: str, tmp_path: Path, argv: list[str]) -> None:
    here, there = tmp_path / "here.json", tmp_path / "there.json"
    code_here = main([*argv, "--json", str(here)])
    code_there = main([*argv, "--scheduler", address, "--json", str(there)])
    assert code_here == code_there
    a, b = (json.loads(p.read_text())["result"] for p in (here, there))
    for key in ("verdict", "counterexample", "instances", "domain"):
        assert a[key] == b[key], key
