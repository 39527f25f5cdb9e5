"""Every kernel of the exhaustive engine against the spec, instance by instance, on every
admissible line window of a few sites (all grid velocities, every jam): the life-time
(spec.lifetime), the basin's first site and weight under each reading of Theorem 2.1
(spec.basin_by_theorem, spec.lifetime_by_theorem), and the registry's claims with their
fast paths (claim.batch, or the path this engine offers for them) against claim.holds.

BLANK_TRAFFIC_FULL=1 runs the larger sizes of the issue (7-8 sites)."""

from __future__ import annotations

import dataclasses
import os
from fractions import Fraction as F

import numpy as np
import pytest
from blank_traffic.paper import claims
from blank_traffic.paper.claims import Instance
from blank_traffic.search import enumerate as en
from blank_traffic.search import exhaustive as ex
from blank_traffic.search import kernels

from blank_traffic import spec

FULL = os.environ.get("BLANK_TRAFFIC_FULL") == "1"
#: (a, v, sites): every line window up to ``sites`` sites, every jam.
SIZES = (
    [(F(1, 2), F(1), 8), (F(1, 3), F(1), 7), (F(1), F(1), 8), (F(1, 2), F(2), 6)]
    if FULL
    else [
        (F(1, 2), F(1), 6),
        (F(1, 3), F(1), 5),
        (F(1), F(1), 6),
        (F(1, 2), F(2), 4),
        (F(2, 3), F(1), 4),
    ]
)


def jam_instances(boundary: str, sites: int, grid: en.Grid):
    lay = en.layer(boundary, sites, grid)
    windows = en.fill(lay, 0, lay.count)
    counts = kernels.jam_counts(windows, boundary == "ring", grid.q)
    starts = np.zeros(len(windows) + 1, np.int64)
    np.cumsum(counts, out=starts[1:])
    rows = np.empty(starts[-1], np.int64)
    ns, ms = np.empty_like(rows), np.empty_like(rows)
    kernels.jam_fill(windows, boundary == "ring", grid.q, starts, rows, ns, ms)
    return windows, rows, ns, ms


@pytest.mark.parametrize(("a", "v", "most"), SIZES)
def test_lifetime_and_basins_are_the_spec(a, v, most):
    q = en.grid_q(a, (v,))
    grid = en.make_grid(a, v, q)
    checked = 0
    for sites in range(1, most + 1):
        windows, rows, ns, ms = jam_instances("line", sites, grid)
        out = {}
        for cond, code in kernels.CONDS.items():
            arrays = [np.empty_like(rows) for _ in range(4)]
            kernels.theorem_2_1(windows, rows, ns, ms, grid.p, q, grid.vq, code, *arrays)
            out[cond] = [arr.tolist() for arr in arrays]
        for j, (r, n, m) in enumerate(zip(rows.tolist(), ns.tolist(), ms.tolist(), strict=True)):
            x = en.as_config(tuple(windows[r].tolist()), q)
            life = spec.lifetime(x, n, m, a, v)
            for cond, (lives, found, first, weight) in out.items():
                assert (None if lives[j] == kernels.NONE else lives[j]) == life, (x, n, m)
                k = spec.basin_by_theorem(x, n, m, a, cond)
                assert (k is None) == (found[j] == 0), (cond, x, n, m)
                if k is not None:
                    assert first[j] == k, (cond, x, n, m)
                assert weight[j] == spec.lifetime_by_theorem(x, n, m, a, cond), (cond, x, n, m)
            checked += 1
    assert checked > 100


def test_long_lives_on_random_windows():
    """Windows of 10-16 sites (seeded), where jams live tens of steps."""
    import random

    rng = random.Random(1234)
    for a in (F(1, 2), F(1, 3), F(1, 4)):
        grid = en.make_grid(a, F(1), a.denominator)
        for sites in (10, 13, 16):
            lay = en.layer("line", sites, grid)
            picks = sorted(rng.randrange(lay.count) for _ in range(12))
            windows = np.array([en.unrank(lay, r) for r in picks], np.int64)
            counts = kernels.jam_counts(windows, False, grid.q)
            starts = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
            rows = np.empty(starts[-1], np.int64)
            ns, ms = np.empty_like(rows), np.empty_like(rows)
            kernels.jam_fill(windows, False, grid.q, starts, rows, ns, ms)
            arrays = [np.empty_like(rows) for _ in range(4)]
            kernels.theorem_2_1(windows, rows, ns, ms, grid.p, grid.q, grid.vq, 2, *arrays)
            for j in range(len(rows)):
                x = en.as_config(tuple(windows[rows[j]].tolist()), grid.q)
                n, m = int(ns[j]), int(ms[j])
                assert arrays[0][j] == spec.lifetime(x, n, m, a, 1)
                assert arrays[3][j] == spec.lifetime_by_theorem(x, n, m, a, "corrected")


def registry():
    try:
        from blank_traffic.search import registry
    except ImportError:  # pragma: no cover - the registry lands on another branch
        pytest.skip("search.registry is not here")
    return {claim.id: claim for claim in registry.CLAIMS}


#: The fast paths this engine offers for registry claims.
OFFERED = {
    "thm-2.1": claims.theorem_2_1_path("printed"),
    "thm-2.1-shifted-cond": claims.theorem_2_1_path("shifted"),
    "thm-2.1-corrected": claims.theorem_2_1_path("corrected"),
    "adm-preservation": claims.ADM_PRESERVATION,
    "order-and-collision": claims.ORDER_KEPT,
}


def holds(claim, inst):
    try:
        return claim.holds(inst)
    except ImportError as err:  # the registry not yet on main's spec (basins moved there)
        pytest.skip(f"{claim.id}: its predicate does not import here ({err})")


def codes_and_predicate(claim, path, boundary, sites, a, v):
    """(fast path codes, claim.holds / instance_ok codes) on every instance of a layer."""
    q = en.grid_q(a, (v,))
    grid = en.make_grid(a, v, q)
    lay = en.layer(boundary, sites, grid)
    windows = en.fill(lay, 0, lay.count)
    if boundary == "ring":
        windows = np.ascontiguousarray(windows[kernels.least_rotations(windows).astype(bool)])
    if claim.domain.jam_claim:
        windows, rows, ns, ms = jam_instances(boundary, sites, grid)
        if boundary == "ring":
            raise AssertionError("no ring jam claims have fast paths")
        jams = np.stack([ns, ms], axis=1)
    else:
        rows, jams = np.arange(len(windows)), None
    got = ex.run_path(path, ex.Batch(windows, rows, jams, boundary, grid.p, q, grid.vq)).tolist()
    want = []
    for j, r in enumerate(rows.tolist()):
        jam = None if jams is None else (int(jams[j, 0]), int(jams[j, 1]))
        inst = Instance(en.as_config(tuple(windows[r].tolist()), q), a, v, boundary, jam)
        want.append(-1 if not claim.domain.instance_ok(inst) else int(holds(claim, inst)))
    return got, want


@pytest.mark.parametrize("claim_id", sorted(OFFERED))
def test_offered_fast_paths_are_the_registry_predicates(claim_id):
    claims = registry()
    claim = claims[claim_id]
    path = claim.batch if claim.batch is not None else OFFERED[claim_id]
    most = 5 if claim.domain.jam_claim else 4
    for boundary in claim.domain.boundaries:
        for a in claim.domain.a_values[:2]:
            for v in claim.domain.v_values:
                for sites in range(1, most + 1):
                    got, want = codes_and_predicate(claim, path, boundary, sites, a, v)
                    assert got == want, (claim_id, boundary, sites, a, v)


def test_registry_fast_paths_are_their_predicates():
    """Every fast path the registry wires in (claim.batch) against claim.holds."""
    for claim in registry().values():
        if claim.batch is None or claim.domain.construction or claim.domain.signed:
            continue
        for boundary in claim.domain.boundaries:
            a, v = claim.domain.a_values[0], claim.domain.v_values[0]
            for sites in range(1, 5):
                got, want = codes_and_predicate(claim, claim.batch, boundary, sites, a, v)
                assert got == want, (claim.id, boundary, sites)


@pytest.mark.parametrize("claim_id", ["thm-2.1", "thm-2.1-shifted-cond", "thm-2.1-corrected"])
def test_registry_theorem_searches_agree_fast_and_slow(claim_id):
    claim = dataclasses.replace(registry()[claim_id], batch=OFFERED[claim_id])
    for a in claim.domain.a_values:
        fast = ex.search(claim, 6, [a], [1])
        try:
            slow = ex.search(dataclasses.replace(claim, batch=None), 6, [a], [1])
        except ImportError as err:  # the registry not yet on main's spec (basins moved there)
            pytest.skip(f"{claim_id}: its predicate does not import here ({err})")
        assert (fast.verdict, fast.counterexample, fast.instances) == (
            slow.verdict,
            slow.counterexample,
            slow.instances,
        )
