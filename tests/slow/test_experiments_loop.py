"""The hysteresis sweep's own encoding of the longest jam (``longest_jam_leader``, used by
the gentle removals) against the spec's jams (e:jam-def1)-(e:jam-def2) on rings."""

from __future__ import annotations

from fractions import Fraction
from math import lcm

import blank_traffic.spec as spec
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from blank_traffic.strategies import admissible_configs

np = pytest.importorskip("numpy")

from blank_traffic.experiments.hysteresis import longest_jam_leader  # noqa: E402


def spec_leader(x: tuple[Fraction, ...]) -> int | None:
    """The gentle protocol's choice read off ``spec.jams``: the longest jam, ties the
    smallest first site; its leader's site."""
    found = spec.jams(x, "ring")
    if not found:
        return None
    n, m = max(found, key=lambda jam: (jam[1] - jam[0], -jam[0]))
    return m % len(x)


def arrays(x: tuple[Fraction, ...]) -> tuple[object, object, int]:
    sites = [i for i, z in enumerate(x) if z >= 0]
    q = lcm(1, *(x[i].denominator for i in sites))
    return np.array(sites, np.int64), np.array([int(x[i] * q) for i in sites], np.int64), q


@settings(max_examples=400, deadline=None)
@given(
    st.sampled_from([Fraction(1, 2), Fraction(1, 3), Fraction(2), Fraction(2, 3)]).flatmap(
        lambda a: admissible_configs(a, Fraction(2), "ring", min_size=1, max_size=18)
    )
)
def test_longest_jam_leader_is_the_spec_s(x: tuple[Fraction, ...]) -> None:
    sites, vel, q = arrays(x)
    assert longest_jam_leader(sites, vel, q, len(x)) == spec_leader(x)


@pytest.mark.parametrize(
    ("text", "leader"),
    [
        ("0 0 . 0 0 .", 1),  # two jams of two: the tie goes to the smaller first site
        ("0 . 0 0 0 .", 4),
        ("0 0 1 . . 0", 1),  # the jam wraps: sites 5, 0, 1; its leader is site 1
        (". 1 0 0 . .", None),  # behind a moving particle: no jam (x_{n-1} >= 0)
        ("1 . 1 . 1 .", None),
        ("0 0 0 0 0 .", 4),  # one hole: the jam is every particle
        ("0 0 0 0 0 0", None),  # no hole: no jam on the full ring
    ],
)
def test_longest_jam_leader_examples(text: str, leader: int | None) -> None:
    x = spec.parse(text, Fraction(1, 2))
    assert spec_leader(x) == leader
    sites, vel, q = arrays(x)
    assert longest_jam_leader(sites, vel, q, len(x)) == leader


# --- the maximal protocol (issue 18, section 4) ----------------------------------------------


@pytest.mark.parametrize(
    ("a", "v", "length"),
    [("1/2", "1", 20), ("1/2", "1", 23), ("1/3", "1", 22), ("1/2", "2", 25), ("1/4", "3", 26)],
)
def test_maximal_follows_the_upper_branch_as_far_as_any_rule_can(a: str, v: str, length: int):
    """Going up, the maximal protocol keeps V = v with transient 0 for every M <= L/(v + 1)
    and leaves at [L/(v + 1)] + 1, the first M at which no ring has V = v (ring-fd,
    ring-atlas); coming down it returns at the largest M with no lower-branch ring."""
    from math import ceil

    from blank_traffic.experiments.hysteresis import loop
    from blank_traffic.experiments.laws import atlas_ring, fd_ring, return_count

    record = loop((a, v, length, "maximal", 0))
    vmax, acc = int(v), Fraction(a)
    top = length // (vmax + 1)
    up = record["up"]
    assert all(Fraction(r["V"]) == vmax and r["transient"] == 0 for r in up[:top])
    assert Fraction(up[top]["V"]) < vmax and up[top]["particles"] == top + 1
    for r in up + record["down"]:  # every V recorded is a value of the finite-L diagram
        m = r["particles"]
        allowed = fd_ring(length, m, acc) if vmax == 1 else atlas_ring(length, m, acc, vmax)
        assert Fraction(r["V"]) in allowed
    if vmax == 1:
        assert record["return_down"] == str(Fraction(return_count(length, acc), length))
        assert return_count(length, acc) == (length + ceil(1 / acc) - 1) // (ceil(1 / acc) + 1)


def test_gentle_downward_transients_follow_the_ring_law() -> None:
    """Coming down, the gentle loop's transient after each removal (v = 1): L - M above the
    return count M_r, w M_r at M_r (0 when L = 1 mod w + 1), 0 below (found on L = 4..79 for
    a = 1/2, 1/3, 1/4, 2/3; here L = 20..25 at a = 1/2 and 1/4)."""
    from math import ceil

    from blank_traffic.experiments.hysteresis import loop
    from blank_traffic.experiments.laws import return_count

    for a in (Fraction(1, 2), Fraction(1, 4)):
        w = ceil(1 / a)
        for length in range(20, 26):
            back = return_count(length, a)
            for r in loop((str(a), "1", length, "gentle", 0))["down"]:
                m = r["particles"]
                want = length - m if m > back else 0
                if m == back:
                    want = 0 if length % (w + 1) == 1 else w * m
                assert r["transient"] == want, (a, length, m)


def test_the_headline_loops_meet_the_ring_laws() -> None:
    """docs/hysteresis/maximal-a1_2-L1000.json (the headline picture's data): each loop
    leaves at [L/(v + 1)] + 1 and, for v = 1, returns at the ring-return count; for v = 2, 3
    at the largest M with N > D_0(M) (no ring of the k = 0 family, ring-atlas); above the
    return every V coming down is (e:00)'s lower branch (1/rho - 1)/w."""
    import json
    from pathlib import Path

    from blank_traffic.experiments.laws import ramp, return_count

    path = Path(__file__).resolve().parents[2] / "docs/hysteresis/maximal-a1_2-L1000.json"
    data = json.loads(path.read_text())
    a, length = Fraction(data["a"]), data["length"]
    for lp in data["loops"]:
        v = int(lp["v"])
        assert lp["leave_up"] == str(Fraction(length // (v + 1) + 1, length))
        back = max(m for m in range(1, length) if length - m > ramp(m, a, v, 0))
        assert lp["return_down"] == str(Fraction(back, length))
        if v == 1:
            assert back == return_count(length, a)
        # coming down it stays on (e:00)'s lower branch (Law 3's k = 0) above the return
        w = -(-1 // a)
        lower = [(m, Fraction(V)) for m, V in lp["down"] if m > back]
        assert lower and all(V == (Fraction(length, m) - 1) / w for m, V in lower)
