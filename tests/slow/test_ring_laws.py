"""The ring-level claims (search/ring_laws.py, docs/RING-LAWS.md) against the spec: the
set of V of every ring of a size, the rings on their own orbit, the laws on small sizes,
and each law's sensitivity variant refuted (the check can tell the law from a wrong one)."""

from __future__ import annotations

import itertools
from fractions import Fraction as F

import pytest

from blank_traffic import spec

pytest.importorskip("numba")

from blank_traffic.experiments import laws  # noqa: E402
from blank_traffic.search import ring_laws as rl  # noqa: E402
from blank_traffic.search.registry import BY_ID  # noqa: E402


def spec_rings(length: int, a: F, v: F) -> list[tuple[F, ...]]:
    """Every admissible ring of ``length`` sites with velocities k/q in [0, v], one per
    rotation (the lexicographically least), by brute force with the spec."""
    q = a.denominator
    symbols = [spec.HOLE] + [F(k, q) for k in range(int(v * q) + 1)]
    out = []
    for x in itertools.product(symbols, repeat=length):
        if all(x <= x[r:] + x[:r] for r in range(1, length)) and spec.is_admissible(x, v):
            out.append(x)
    return out


def spec_speeds(length: int, a: F, v: F) -> dict[int, set[F]]:
    out: dict[int, set[F]] = {}
    for x in spec_rings(length, a, v):
        m = sum(1 for z in x if z >= 0)
        if m:
            out.setdefault(m, set()).add(spec.time_average_velocity(x, a, v))
    return out


@pytest.mark.parametrize(
    ("length", "a", "v"),
    [(5, F(1, 2), F(1)), (6, F(1, 2), F(1)), (4, F(1, 3), F(1)), (4, F(1, 2), F(2))],
)
def test_speeds_are_the_spec_s(length: int, a: F, v: F) -> None:
    rows = rl.ring_rows(length, a, v)
    assert len(rows) == len(spec_rings(length, a, v))
    assert rl.speeds(length, a, v) == spec_speeds(length, a, v)


def test_on_orbit_is_the_spec_s() -> None:
    a, v, length = F(1, 2), F(1), 5
    rows = rl.ring_rows(length, a, v)
    cyclic, _, _ = rl.on_orbit(rows, a, v)
    for row, flag in zip(rows.tolist(), cyclic.tolist(), strict=True):
        x = tuple(spec.HOLE if e < 0 else F(e, a.denominator) for e in row)
        later = spec.orbit(x, a, v, 40)[1:]
        rotations = {x[r:] + x[:r] for r in range(length)}
        assert flag == any(y in rotations for y in later), row


def test_the_laws_at_known_sizes() -> None:
    half = F(1, 2)
    assert not laws.has_lower(20, 7, half)  # E31: every ring of 20 sites, 7 particles is free
    assert laws.has_lower(19, 7, half)  # N = 12 = w (M - 1)
    assert laws.return_count(200, half) == 67  # not 66 = [gamma_1 L]
    assert laws.return_count(100, half) == 33
    assert laws.return_count(22, F(1, 4)) == 5
    assert laws.fd_ring(7, 3, half) == {F(2, 3), F(1)}
    assert laws.fd_ring(8, 3, half) == {F(1)}
    assert laws.fd_ring(7, 4, half) == {F(3, 8)}
    assert rl.speeds(8, half, F(1))[3] == {F(1)}
    assert rl.speeds(7, half, F(1))[3] == {F(2, 3), F(1)}


@pytest.mark.parametrize("claim_id", ["ring-fd", "ring-return"])
@pytest.mark.parametrize("a", rl.A_LAWS)
def test_laws_hold_on_small_rings(claim_id: str, a: F) -> None:
    claim = BY_ID[claim_id]
    for inst in rl.ring_sizes(a, F(1), 8):
        assert claim.holds(inst), (claim_id, a, len(inst.config))


@pytest.mark.parametrize("claim_id", ["ring-fd", "ring-return"])
def test_sensitivity_variant_is_refuted(claim_id: str) -> None:
    """The perturbed law fails on the quick-tier sizes, for every a (and the first
    failing size is small), so the check tells the law from its variant."""
    variant = BY_ID[claim_id].variant
    assert variant is not None
    for a in rl.A_LAWS:
        failing = [len(i.config) for i in rl.ring_sizes(a, F(1), 8) if not variant.holds(i)]
        assert failing and failing[0] <= 3, (claim_id, a)


@pytest.mark.parametrize(("a", "v"), [(F(1, 2), F(2)), (F(1, 3), F(2)), (F(2, 3), F(3))])
def test_atlas_law_and_its_variant(a: F, v: F) -> None:
    claim = BY_ID["ring-atlas"]
    assert claim.variant is not None
    sizes = rl.atlas_sizes(a, v, 7)
    assert all(claim.holds(i) for i in sizes)
    assert not all(claim.variant.holds(i) for i in sizes)


def test_atlas_families_at_known_rings() -> None:
    half = F(1, 2)
    # a = 1/3, v = 2: rho = 2/5, V = 7/6 (the ring a 1 . . .), family k = 1
    assert F(7, 6) in laws.atlas_ring(5, 2, F(1, 3), 2)
    assert spec.time_average_velocity(spec.parse("a 1 . . .", F(1, 3)), F(1, 3), 2) == F(7, 6)
    # a = 1/2, v = 2: the block 0 0 0 and 6 holes has V = 1 = N/(wM) although N > w(M - 1)
    assert laws.ramp(3, half, 2, 0) == 6
    assert F(1) in laws.atlas_ring(9, 3, half, 2)
    assert laws.atlas_ring(7, 2, half, 2) == {F(2)}
    # v = 1 is ring-fd: D_0(M) = w (M - 1)
    assert all(laws.ramp(m, F(1, 3), 1, 0) == 3 * (m - 1) for m in range(1, 9))


def test_a_wrong_upper_bound_is_refuted() -> None:
    wrong = rl.fd_holds("upper+1")
    assert not wrong(rl.ring_sizes(F(1, 2), F(1), 3)[2])  # 3 sites: 2 particles never free


def test_ring_sizes() -> None:
    assert [len(i.config) for i in rl.ring_sizes(F(1, 2), F(1), 4)] == [1, 2, 3, 4]
    assert [len(i.config) for i in rl.ring_sizes(F(1, 3), F(1), 4)] == [1, 2]
    with pytest.raises(spec.ModelError, match="max_sites"):
        rl.ring_sizes(F(1, 2), F(1), 0)
