"""Ring.time_average_velocity's cycle detection up to rotation, against the spec."""

from __future__ import annotations

import random
from fractions import Fraction

import blank_traffic.impl as impl
import blank_traffic.spec as spec
import numpy as np
import pytest
from blank_traffic.impl import _numpy
from blank_traffic.spec.constructions import free, jammed, perturbed, random_velocities

BACKENDS = impl.available()
ACCELERATIONS = (Fraction(1, 2), Fraction(1, 3), Fraction(1, 4), Fraction(2, 3), Fraction(1))


def rotation_kernels() -> list:
    out = [_numpy.rotation_of]
    if "numba" in BACKENDS:
        from blank_traffic.impl import _numba

        def compiled(pattern: np.ndarray, text: np.ndarray) -> int:
            fail = np.empty(len(pattern), np.int64)
            _numba.prefix_function(pattern, fail)
            return int(_numba.rotation_of(pattern, fail, text))

        out.append(compiled)
    return out


@pytest.mark.parametrize("rotation_of", rotation_kernels())
def test_rotation_of_against_brute_force(rotation_of) -> None:  # type: ignore[no-untyped-def]
    """Small alphabets (many partial matches) and entries whose bytes could match at a
    position that is not a whole entry (256 = bytes 00 01 ...)."""
    rng = random.Random(5)
    for _ in range(400):
        n = rng.randint(1, 9)
        alphabet = rng.choice([[0, 1], [0, 256, 1], [1, 2, 3]])
        text = np.array([rng.choice(alphabet) for _ in range(n)], np.int64)
        r = rng.randrange(n)
        pattern = np.roll(text, -r) if rng.random() < 0.5 else text.copy()
        if rng.random() < 0.3:
            pattern[rng.randrange(n)] = rng.choice(alphabet)
        brute = [s for s in range(n) if np.array_equal(np.roll(text, -s), pattern)]
        found = rotation_of(pattern, text)
        assert found == (brute[0] if brute else -1), (pattern, text)


def sample_rings(count: int, seed: int) -> list[tuple[spec.Config, Fraction, int]]:
    rng = random.Random(seed)
    rings = []
    for _ in range(count):
        a = rng.choice(ACCELERATIONS)
        v = rng.choice([1, 1, 2, 3])
        length = rng.randint(1, 24)
        n = rng.randint(1, length)
        rings.append(
            (random_velocities(Fraction(n, length), length, rng.randrange(10**6), a, v), a, v)
        )
    return rings


@pytest.mark.parametrize("backend", BACKENDS)
def test_equals_spec_on_random_rings(backend: str) -> None:
    for x, a, v in sample_rings(150, seed=11):
        ring = impl.Ring.from_config(x, a, v, backend=backend)
        assert ring.time_average_velocity() == spec.time_average_velocity(x, a, v), (x, a, v)


@pytest.mark.parametrize("backend", BACKENDS)
def test_equals_spec_on_the_constructions_and_symmetric_rings(backend: str) -> None:
    """Repeated patterns (a ring that is its own rotation), free flows (period 1 up to
    rotation, L exactly), the blocks and the perturbed free ring."""
    half = Fraction(1, 2)
    cases = [
        (free(Fraction(1, 4), 24), half, 1),
        (free(Fraction(1, 3), 18, 2), half, 2),
        (jammed(Fraction(2, 5), 20), half, 1),
        (jammed(Fraction(3, 8), 24), Fraction(1, 3), 1),
        (perturbed(Fraction(9, 20), 20, half), half, 1),
        (spec.parse("01..1." * 4, half), half, 1),
        (spec.parse("0.0..00..." * 3, Fraction(1, 3)), Fraction(1, 3), 1),
    ]
    for x, a, v in cases:
        ring = impl.Ring.from_config(x, a, v, backend=backend)
        assert ring.time_average_velocity() == spec.time_average_velocity(x, a, v), x


@pytest.mark.parametrize("backend", BACKENDS)
def test_backends_agree_on_a_larger_random_ring(backend: str) -> None:
    rng = np.random.default_rng(4)
    length = 3000
    sites = np.sort(rng.choice(length, 1100, replace=False))
    ring = impl.Ring.from_arrays(sites, np.zeros(1100, np.int64), length, "1/2", 1, backend=backend)
    reference = impl.Ring.from_arrays(
        sites, np.zeros(1100, np.int64), length, "1/2", 1, backend="numpy"
    )
    speed = ring.time_average_velocity()
    assert speed == reference.time_average_velocity()
    assert speed in spec.fundamental_diagram(Fraction(1100, length), "1/2")


def rotations(x: spec.Config) -> set[spec.Config]:
    return {x[s:] + x[:s] for s in range(len(x))}


def spec_cycle(x: spec.Config, a: Fraction, v: int) -> tuple[int, int]:
    """(transient, period) up to rotation, from the spec's orbit: the least t, then the
    least p, with T^(t+p) x a rotation of T^t x."""
    states = spec.orbit(x, a, v, 6 * len(x) + 40)
    for t in range(len(states)):
        for p in range(1, len(states) - t):
            if states[t + p] in rotations(states[t]):
                return t, p
    raise AssertionError("no cycle in the horizon")


@pytest.mark.parametrize("backend", BACKENDS)
def test_cycle_transient_and_period_against_the_spec(backend: str) -> None:
    for x, a, v in sample_rings(80, seed=12):
        if len(x) > 14:
            continue
        cycle = impl.Ring.from_config(x, a, v, backend=backend).cycle()
        assert (cycle.transient, cycle.period) == spec_cycle(x, a, v), x
        assert cycle.velocity == spec.time_average_velocity(x, a, v)
        later = spec.orbit(x, a, v, cycle.transient + cycle.period)
        s = cycle.shift
        assert later[-1] == later[cycle.transient][-s:] + later[cycle.transient][:-s]
