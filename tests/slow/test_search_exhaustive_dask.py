"""The exhaustive engine on a real dask.distributed cluster (two worker processes started
here): the layers split into shards by prefix, run through ``blank_traffic.support.sweep``, give
the verdict, minimal counterexample and instance count of the in-process search."""

from __future__ import annotations

from fractions import Fraction as F

import pytest
from blank_traffic.paper import claims
from blank_traffic.paper.claims import Claim, Domain, Instance
from blank_traffic.paper.registry import section2
from blank_traffic.search import exhaustive as ex

distributed = pytest.importorskip("distributed")


#: Theorem 2.1 printed and corrected, by the spec (the registry's predicates)
printed = section2.theorem_2_1("printed")
corrected = section2.theorem_2_1("corrected")

THEOREM = Domain(("line",), (F(1, 2),), (F(1),), 6, jam_claim=True)
PRINTED = Claim(
    "p",
    "t:life-time",
    "",
    "",
    THEOREM,
    printed,
    ("exhaustive",),
    batch=claims.theorem_2_1_path("printed"),
)
CORRECTED = Claim(
    "c",
    "t:life-time",
    "",
    "",
    THEOREM,
    corrected,
    ("exhaustive",),
    batch=claims.theorem_2_1_path("corrected"),
)
RINGS = Domain(("ring",), (F(1, 2),), (F(2),), 6)


def small_jumps(inst: Instance) -> bool:
    """A false conjecture, decided by the spec path: no velocity reaches 2."""
    return all(e < 2 for e in inst.config)


JUMPS = Claim("j", "", "", "", RINGS, small_jumps, ("exhaustive",))


@pytest.fixture(scope="module")
def address():
    with distributed.LocalCluster(
        n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None
    ) as cluster:
        yield cluster.scheduler_address


def test_cluster_results_equal_in_process(address, monkeypatch):
    monkeypatch.setattr(ex, "SHARD", 4096)  # many shards per layer
    cases = [
        (CORRECTED, 9, ["1/2"]),  # the last layer ~4 10^4 strings: ~10 shards
        (PRINTED, 6, ["1/3", "1/2"]),
        (JUMPS, 4, ["1/2"]),
    ]
    for claim, sites, a_values in cases:
        v_values = ["2"] if claim is JUMPS else [1]
        here = ex.search(claim, sites, a_values, v_values)
        there = ex.search(claim, sites, a_values, v_values, scheduler=address)
        assert (there.verdict, there.counterexample, there.instances, there.domain) == (
            here.verdict,
            here.counterexample,
            here.instances,
            here.domain,
        )
    assert here.verdict == "counterexample"


def test_shards_are_runs_of_prefixes_covering_the_layer(monkeypatch):
    from blank_traffic.search import enumerate as en

    monkeypatch.setattr(ex, "SHARD", 1000)
    lay = en.layer("line", 10, en.make_grid(F(1, 2), F(1), 2))
    shards = ex.layer_shards(CORRECTED, lay, True, True)
    assert len(shards) > 10
    assert shards[0].start == 0 and shards[-1].stop == lay.count
    assert all(s.stop == t.start for s, t in zip(shards, shards[1:], strict=False))
    heads = {first for _, first, _ in en.prefixes(lay, len(en.unrank(lay, 0)))}
    starts = {first for length in range(1, 11) for _, first, _ in en.prefixes(lay, length)}
    assert all(s.start in starts for s in shards) and heads
