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
