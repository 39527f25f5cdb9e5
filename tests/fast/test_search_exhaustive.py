"""The exhaustive engine against brute force with the spec: the enumeration (every admissible
instance, each once, counted exactly, in lexicographic order), the minimal counterexample
(the one a brute-force spec enumeration finds first in the engine's order), the verdict
texts, the budget, bad input, and the ring fast paths against their spec predicates."""

from __future__ import annotations

import dataclasses
import itertools
from fractions import Fraction as F

import numpy as np
import pytest
from blank_traffic.paper import claims
from blank_traffic.paper.claims import Claim, Domain, Instance
from blank_traffic.paper.registry import section2
from blank_traffic.search import enumerate as en
from blank_traffic.search import exhaustive as ex
from blank_traffic.search import kernels

from blank_traffic import spec


def grid_values(a: F, v: F, q: int) -> list[F]:
    return [spec.HOLE] + [F(k, q) for k in range(int(v * q) + 1)]


def rotations_least(config: tuple[F, ...]) -> bool:
    return all(config <= config[r:] + config[:r] for r in range(1, len(config)))


def brute_configs(boundary: str, sites: int, a: F, v: F, q: int) -> list[tuple[F, ...]]:
    """Every configuration of the engine's domain, by filtering all tuples with the spec."""
    out = []
    for x in itertools.product(grid_values(a, v, q), repeat=sites):
        if boundary == "line" and (x[0] < 0 or x[-1] < 0):
            continue
        if not spec.is_admissible(x, v, boundary):
            continue
        if boundary == "ring" and not rotations_least(x):
            continue
        out.append(x)
    return out


#: (a, v, sites): the brute force filters all (vq + 2)^sites tuples, so fewer for finer grids.
CASES = [
    (F(1, 2), F(1), 5),
    (F(1, 3), F(1), 5),
    (F(1), F(1), 5),
    (F(1, 2), F(2), 4),
    (F(2, 3), F(3, 2), 3),
]


@pytest.mark.parametrize("boundary", ["line", "ring"])
@pytest.mark.parametrize(("a", "v", "most"), CASES)
def test_layers_are_every_admissible_configuration_once_in_order(boundary, a, v, most):
    q = en.grid_q(a, (v,))
    grid = en.make_grid(a, v, q)
    for sites in range(1, most + 1):
        lay = en.layer(boundary, sites, grid)
        strings = [en.unrank(lay, r) for r in range(lay.count)]
        assert strings == sorted(set(strings))  # distinct, lexicographic
        assert [tuple(row) for row in en.fill(lay, 0, lay.count).tolist()] == strings
        windows = en.fill(lay, 0, lay.count)
        if boundary == "ring":
            keep = kernels.least_rotations(windows).astype(bool)
            assert keep.tolist() == [en.least_rotation(s) for s in strings]
            strings = [s for s, k in zip(strings, keep, strict=True) if k]
        expected = brute_configs(boundary, sites, a, v, q)
        assert [en.as_config(s, q) for s in strings] == expected
        heads = list(en.prefixes(lay, 2))
        assert sum(count for _, _, count in heads) == lay.count
        for head, first, count in heads:
            assert all(
                s[: len(head)] == head
                for s in map(lambda r: en.unrank(lay, r), range(first, first + count))
            )


def test_line_counts_follow_the_transfer_matrix():
    """At a = 1/2, v = 1 the strings of n sites (any first and last symbol) number
    c(n) = 3 c(n-1) + c(n-2), about 3.3^n (issue 8); with particles at both ends the
    layer is c(n) minus those starting or ending with a hole."""
    grid = en.make_grid(F(1, 2), F(1), 2)
    c = [1, 4]
    for _ in range(2, 15):
        c.append(3 * c[-1] + c[-2])
    for n in range(2, 15):
        # strings of n sites; those with a hole first or last: c(n-1) each, both: c(n-2)
        assert en.layer("line", n, grid).count == c[n] - 2 * c[n - 1] + c[n - 2]


@pytest.mark.parametrize("boundary", ["line", "ring"])
def test_jams_kernel_is_spec_jams(boundary):
    for a, v, most in CASES:
        q = en.grid_q(a, (v,))
        grid = en.make_grid(a, v, q)
        for sites in range(1, most + 2):
            lay = en.layer(boundary, sites, grid)
            windows = en.fill(lay, 0, lay.count)
            counts = kernels.jam_counts(windows, boundary == "ring", q)
            starts = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
            rows = np.empty(starts[-1], np.int64)
            ns, ms = rows.copy(), rows.copy()
            kernels.jam_fill(windows, boundary == "ring", q, starts, rows, ns, ms)
            for b, row in enumerate(windows.tolist()):
                got = tuple(
                    zip(
                        ns[starts[b] : starts[b + 1]].tolist(),
                        ms[starts[b] : starts[b + 1]].tolist(),
                        strict=True,
                    )
                )
                assert got == spec.jams(en.as_config(tuple(row), q), boundary)
                assert (rows[starts[b] : starts[b + 1]] == b).all()


# --- claims for the engine (the registry's own are tested in test_search_exhaustive_registry)


#: Theorem 2.1 printed and corrected, by the spec (the registry's predicates)
printed = section2.theorem_2_1("printed")
corrected = section2.theorem_2_1("corrected")

THEOREM = Domain(
    ("line",),
    (F(1, 2),),
    (F(1),),
    6,
    a_ok=lambda a: 0 < a <= 1,
    v_ok=lambda v: v == 1,
    jam_claim=True,
)
PRINTED = Claim(
    "t-printed",
    "t:life-time",
    "",
    "",
    THEOREM,
    printed,
    ("exhaustive",),
    batch=claims.theorem_2_1_path("printed"),
)
CORRECTED = Claim(
    "t-corrected",
    "t:life-time",
    "",
    "",
    THEOREM,
    corrected,
    ("exhaustive",),
    batch=claims.theorem_2_1_path("corrected"),
)


def brute_minimal(claim: Claim, sites: int, a_values, v_values):
    """(least failing instance or None, instances) by the spec alone: every configuration
    by filtering all tuples, every jam, sorted by the engine's documented order."""
    instances = []
    for size in range(1, sites + 1):
        for boundary in claim.domain.boundaries:
            for a in a_values:
                for v in v_values:
                    q = en.grid_q(a, tuple(v_values))
                    for x in brute_configs(boundary, size, a, v, q):
                        cases = spec.jams(x, boundary) if claim.domain.jam_claim else [None]
                        for jam in cases:
                            inst = Instance(x, a, v, boundary, jam)
                            if claim.domain.instance_ok(inst):
                                key = (
                                    size,
                                    sum(1 for e in x if e >= 0),
                                    x,
                                    -1 if jam is None else jam[0],
                                    claim.domain.boundaries.index(boundary),
                                    a,
                                    v,
                                )
                                instances.append((key, inst))
    instances.sort(key=lambda pair: pair[0])
    for key, inst in instances:
        if not claim.holds(inst):
            done = sum(1 for k, _ in instances if k[0] <= key[0])
            return inst, done
    return None, len(instances)


@pytest.mark.parametrize(
    ("a_values", "sites"), [((F(1, 2),), 6), ((F(1, 3),), 5), ((F(1),), 6), ((F(1, 3), F(1, 2)), 5)]
)
def test_printed_theorem_minimal_counterexample_is_brute_force_minimal(a_values, sites):
    expected, count = brute_minimal(PRINTED, sites, a_values, (F(1),))
    assert expected is not None
    fast = ex.search(PRINTED, sites, a_values, [1])
    slow = ex.search(dataclasses.replace(PRINTED, batch=None), sites, a_values, [1])
    for result in (fast, slow):
        assert result.verdict == "counterexample"
        assert result.counterexample == expected
        assert result.instances == count
        assert not printed(result.counterexample)


def test_printed_theorem_minimal_witness_at_one_half():
    """`0.a`, a = 1/2, jam x[2,2]: life-time 1 (the particle at 0 never joins), but
    (eq:life-cond) rejects k = 2 because x_0 = 0 is not < 1 - 2a = 0 (E7.1, 3 sites)."""
    result = ex.search(PRINTED, 8, ["1/2"], [1])
    x = result.counterexample
    assert x is not None and spec.render(x.config, x.a) == "0.a" and x.jam == (2, 2)
    assert spec.lifetime(x.config, 2, 2, x.a) == 1
    assert spec.lifetime_by_theorem(x.config, 2, 2, x.a) != 1


def test_corrected_theorem_no_counterexample_counts_every_jam():
    expected, count = brute_minimal(CORRECTED, 5, (F(1, 2), F(1, 3)), (F(1),))
    assert expected is None
    result = ex.search(CORRECTED, 5, ["1/2", "1/3"], [1])
    assert result.verdict == "no-counterexample"
    assert result.instances == count
    assert result.domain == (
        "line instances of at most 5 sites (windows with particles at the first and last "
        "site), a in {1/2, 1/3}, v in {1}, velocities on the 1/q grid (q = 2, 3), one "
        f"instance per jam ({count} instances)"
    )
    slow = ex.search(dataclasses.replace(CORRECTED, batch=None), 4, ["1/2", "1/3"], [1])
    fast = ex.search(CORRECTED, 4, ["1/2", "1/3"], [1])
    assert (slow.verdict, slow.instances, slow.domain) == (
        fast.verdict,
        fast.instances,
        fast.domain,
    )


def test_census_counts_every_failure_per_layer():
    layers: list[tuple[int, int, int]] = []
    result = ex.search(
        PRINTED, 5, ["1/2"], [1], census=True, on_layer=lambda *row: layers.append(row)
    )
    assert [row[0] for row in layers] == list(range(1, 6))
    grid = en.make_grid(F(1, 2), F(1), 2)
    for size, instances, failures in layers:
        insts = [
            Instance(x, F(1, 2), F(1), "line", jam)
            for x in brute_configs("line", size, F(1, 2), F(1), 2)
            for jam in spec.jams(x, "line")
        ]
        assert instances == len(insts)
        assert failures == sum(1 for i in insts if not printed(i))
        assert en.layer("line", size, grid).count == len(
            brute_configs("line", size, F(1, 2), F(1), 2)
        )
    assert result.verdict == "counterexample"
    assert result.instances == sum(row[1] for row in layers)


def test_budget_exceeded_is_unknown_with_the_count_done():
    full = ex.search(CORRECTED, 9, ["1/2"], [1])
    result = ex.search(CORRECTED, 9, ["1/2"], [1], budget=1e-9)
    assert result.verdict == "unknown"
    assert 0 < result.instances < full.instances
    assert "budget exceeded" in result.domain
    assert f"({result.instances} instances)" in result.domain


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"max_sites": 0}, "--max-sites"),
        ({"a_values": ["2"]}, "--a 2 is outside"),
        ({"v_values": ["2"]}, "--v 2 is outside"),
        ({"a_values": []}, "--a"),
        ({"budget": 0}, "--budget"),
        ({"scheduler": "nowhere"}, "--scheduler"),
    ],
)
def test_bad_input_is_one_model_error(kwargs, message):
    args = {"max_sites": 4, "a_values": ["1/2"], "v_values": [1], **kwargs}
    budget = args.pop("budget", None)
    scheduler = args.pop("scheduler", None)
    with pytest.raises(spec.ModelError, match=message):
        ex.search(
            CORRECTED,
            args["max_sites"],
            args["a_values"],
            args["v_values"],
            scheduler=scheduler,
            budget=budget,
        )


# --- ring fast paths against their spec predicates ------------------------------------------


def adm_kept(inst: Instance) -> bool:
    return spec.is_admissible(spec.step(inst.config, inst.a, inst.v), inst.v, "ring")


def order_kept(inst: Instance) -> bool:
    x, size = inst.config, len(inst.config)
    sites = [i for i, e in enumerate(x) if e >= 0]
    moved = [i + int(x[i]) for i in sites]
    pairs = list(zip(moved, moved[1:], strict=False))
    if len(sites) > 1:
        pairs.append((moved[-1], moved[0] + size))
    return all(s < t for s, t in pairs)


RING = Domain(("ring",), (F(1, 2),), (F(1),), 6)


@pytest.mark.parametrize(
    ("holds", "path"), [(adm_kept, claims.ADM_PRESERVATION), (order_kept, claims.ORDER_KEPT)]
)
def test_ring_fast_paths_are_their_spec_predicates(holds, path):
    for a, v, most in CASES:
        q = en.grid_q(a, (v,))
        grid = en.make_grid(a, v, q)
        for sites in range(1, most + 1):
            lay = en.layer("ring", sites, grid)
            windows = en.fill(lay, 0, lay.count)
            batch = ex.Batch(windows, np.arange(len(windows)), None, "ring", grid.p, q, grid.vq)
            codes = ex.run_path(path, batch)
            for row, code in zip(windows.tolist(), codes.tolist(), strict=True):
                inst = Instance(en.as_config(tuple(row), q), a, v, "ring")
                assert code == int(holds(inst)), inst


def test_a_ring_claim_that_fails_gives_the_spec_minimal_counterexample():
    """A false conjecture on rings: 'sigma moves no particle by 2 or more sites' (false
    for v >= 2); the fast path and the spec path agree with brute force."""

    def slow(inst: Instance) -> bool:
        return all(e < 2 for e in inst.config)

    claim = Claim(
        "no-jumps", "", "", "", dataclasses.replace(RING, v_values=(F(2),)), slow, ("exhaustive",)
    )
    expected, count = brute_minimal(claim, 4, (F(1, 2),), (F(2),))
    result = ex.search(claim, 4, ["1/2"], ["2"])
    assert result.counterexample == expected and result.instances == count
    assert result.verdict == "counterexample" and max(expected.config) == 2


@pytest.mark.parametrize("claim", [PRINTED, CORRECTED], ids=["printed", "corrected"])
def test_fused_kernel_is_the_batch_path(claim, monkeypatch):
    """The fused Theorem 2.1 kernel (enumeration, jams and claim in one pass) gives the
    batch path's instances, failures per layer and least counterexample."""
    runs = []
    for fused in (True, False):
        monkeypatch.setattr(ex, "FUSED", fused)
        layers: list[tuple[int, int, int]] = []
        result = ex.search(
            claim,
            9,
            ["1/3", "1/2", "1"],
            [1],
            census=True,
            on_layer=lambda *row, layers=layers: layers.append(row),
        )
        runs.append((result.verdict, result.counterexample, result.instances, layers))
    assert runs[0] == runs[1]
    assert sum(row[2] for row in runs[0][3]) > 0 or claim is CORRECTED


def test_listed_claims_are_refused():
    listed = dataclasses.replace(THEOREM, construction=lambda a, v, n: ())
    claim = dataclasses.replace(CORRECTED, domain=listed)
    with pytest.raises(spec.ModelError, match="listed"):
        ex.search(claim, 3, ["1/2"], [1])


def test_ring_jam_claim_on_the_spec_path_counts_every_ring_jam():
    """A jam claim on rings (spec path): one instance per jam of each ring up to rotation."""

    def short_jams(inst: Instance) -> bool:
        assert inst.jam is not None
        return inst.jam[1] - inst.jam[0] < 2

    domain = Domain(("ring",), (F(1, 2),), (F(1),), 5, jam_claim=True)
    claim = Claim("short", "", "", "", domain, short_jams, ("exhaustive",))
    expected, count = brute_minimal(claim, 5, (F(1, 2),), (F(1),))
    result = ex.search(claim, 5, ["1/2"], [1])
    assert result.counterexample == expected and result.instances == count
    assert expected is not None and expected.jam is not None
