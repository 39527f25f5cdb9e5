"""Tests that kill the mutants mutmut found surviving in impl (docs/RELIABILITY.md).

A fast, deterministic differential test of impl against the spec (the oracle) on a fixed
table of small admissible configurations (seeded, no Hypothesis, so every mutant sees
the same inputs), plus the engine's own contracts (units, the cycle, the batch) and its
exact error messages (docs/DESIGN.md, Errors).  Limits and chunk sizes that bind only on
huge inputs (ENGINE_MAX_WORK, ENGINE_QUICK_WORK, CHUNK_WORK) are checked with the module constant
monkeypatched small, and kernel calls are watched through a wrapped ``kernels``; the
period search's checkpoint is checked on orbits worked out by hand.
``make mutation TARGET=impl`` runs this module with tests/fast/test_impl_errors.py: each mutant
reruns it in seconds.
"""

from __future__ import annotations

import random
from fractions import Fraction as F

import numpy as np
import pytest
from blank_traffic.impl.backend import numba_kernels, numpy_kernels
from blank_traffic.impl.units import INT64_MAX, Units, check_int64, make_units
from blank_traffic.spec import HOLE, ModelError, NotAdmissible

from blank_traffic import impl, spec

H = HOLE
BACKENDS = impl.available()
PARAMS = [
    (F(1, 2), F(1)),
    (F(1, 3), F(2)),
    (F(2, 3), F(3, 2)),
    (F(1), F(3)),
    (F(3, 2), F(2)),
    (F(1, 4), F(1, 2)),
    (F(1), F(1)),  # q = 1, v q = 1: the cycle codes gap (v q + 1) + velocity at their smallest
]


def admissible(rng: random.Random, size: int, a: F, v: F, boundary: str) -> spec.Config:
    """A random admissible configuration (e:adm-pos): each particle's velocity is a
    multiple of 1/6 in [0, v] with i + x_i < i_+, checked by the spec."""
    sites = sorted(rng.sample(range(size), rng.randint(0, size)))
    x: list[F] = [H] * size
    for n, i in enumerate(sites):
        if n + 1 < len(sites):
            room = sites[n + 1] - i
        elif boundary == "ring":
            room = sites[0] + size - i
        else:
            room = size  # the last particle on the line has no particle ahead
        top = min(v, F(room) - F(1, 6))
        x[i] = F(rng.randint(0, int(top * 6)), 6)
    config = tuple(x)
    assert spec.is_admissible(config, v, boundary)
    return config


def table(boundary: str, count: int, seed: int) -> list[tuple[spec.Config, F, F, int]]:
    rng = random.Random(seed)
    rows = []
    for n in range(count):
        a, v = PARAMS[n % len(PARAMS)]
        size = 1 + n % 13
        rows.append((admissible(rng, size, a, v, boundary), a, v, rng.randint(0, 14)))
    return rows


RINGS = table("ring", 48, 10)
LINES = table("line", 30, 11)
# By hand: a ring with a jam, a free flow, a single particle and a full ring.
RINGS += [
    (spec.parse("01..1.0.", "1/2"), F(1, 2), F(1), 9),
    (spec.parse("0...0...", "1/3"), F(1, 3), F(1), 12),
    (spec.parse("0.....", "1/2"), F(1, 2), F(2), 10),
    (spec.parse("000", "1/2"), F(1, 2), F(1), 3),
]


def check_against_spec(x: spec.Config, a: F, v: F, steps: int, boundary: str, backend: str):
    orbit = spec.orbit(x, a, v, steps, boundary)
    state = impl.state(x, a, v, boundary, backend).run(steps, record=True)
    assert state.to_config() == orbit[-1]
    assert state.time == steps
    assert state.travel.tolist() == list(spec.travel(x, a, v, steps, boundary))
    assert state.jams_per_step.tolist() == [len(spec.jams(s, boundary)) for s in orbit[1:]]
    assert state.n_jams() == len(spec.jams(orbit[-1], boundary))
    assert state.length == len(orbit[-1])
    if state.n_particles:
        expected = [spec.space_average_velocity(s) for s in orbit[1:]]
        assert state.space_average_velocity_per_step() == expected
        assert state.space_average_velocity() == spec.space_average_velocity(orbit[-1])
    assert impl.run(x, a, v, steps, boundary, backend=backend) == orbit[-1]
    assert impl.step(x, a, v, boundary, backend=backend) == spec.step(x, a, v, boundary)
    # the same state from particle arrays (velocities times 6, all multiples of 1/6)
    sites = [i for i, xi in enumerate(x) if xi != H]
    kind = impl.Ring if boundary == "ring" else impl.Line
    built = kind.from_arrays(
        sites, [int(x[i] * 6) for i in sites], len(x), a, v, 6, backend=backend
    )
    assert built.to_config() == x
    assert built.run(steps).to_config() == orbit[-1]
    return state


@pytest.mark.parametrize("backend", BACKENDS)
def test_rings_equal_spec(backend: str) -> None:
    for x, a, v, steps in RINGS:
        check_against_spec(x, a, v, steps, "ring", backend)


@pytest.mark.parametrize("backend", BACKENDS)
def test_lines_equal_spec(backend: str) -> None:
    for x, a, v, steps in LINES:
        check_against_spec(x, a, v, steps, "line", backend)


def rotated(x: spec.Config, s: int) -> spec.Config:
    """x shifted s sites to the right on its ring: site i goes to site i + s."""
    n = len(x)
    return tuple(x[(i - s) % n] for i in range(n))


def is_rotation(x: spec.Config, y: spec.Config) -> bool:
    return any(rotated(x, s) == y for s in range(len(x)))


@pytest.mark.parametrize("backend", BACKENDS)
def test_time_average_velocity_and_cycle_equal_spec(backend: str) -> None:
    """Lemma 2.2: the limit velocity; the cycle (t, p, s, D) checked on the spec's orbit:
    T^(t+p) x = T^t x shifted s sites, no smaller p at t, no smaller t for p, and D the
    distance all particles cover in those p steps."""
    for x, a, v, _ in RINGS:
        ring = impl.Ring.from_config(x, a, v, backend=backend)
        if not ring.n_particles:
            with pytest.raises(ModelError, match="^the ring has no particles; the time av"):
                impl.time_average_velocity(x, a, v, backend=backend)
            continue
        expected = spec.time_average_velocity(x, a, v)
        assert ring.time_average_velocity() == expected
        assert impl.time_average_velocity(x, a, v, backend=backend) == expected
        cycle = ring.cycle()
        assert ring.to_config() == x and ring.time == 0  # the state is left as it was
        t, p, s, d = cycle.transient, cycle.period, cycle.shift, cycle.distance
        assert cycle.particles == ring.n_particles and cycle.velocity == expected
        assert p >= 1 and 0 <= s < len(x)
        orbit = spec.orbit(x, a, v, t + p)
        assert orbit[t + p] == rotated(orbit[t], s)
        assert not any(is_rotation(orbit[t], orbit[t + k]) for k in range(1, p))
        assert not any(is_rotation(orbit[k], orbit[k + p]) for k in range(t))
        assert sum(spec.travel(orbit[t], a, v, p)) == d
        first = ring.copy()
        assert first.to_regime() == cycle  # the same cycle, the ring left at T^t x
        after = ring.copy().run(t)
        assert first.time == t and first.to_config() == orbit[t]
        assert first.positions.tolist() == after.positions.tolist()
        assert first.velocities.tolist() == after.velocities.tolist()
        assert first.travel.tolist() == after.travel.tolist()


def ring_config(pos: np.ndarray, vel: np.ndarray, ring: impl.Ring) -> spec.Config:
    """The configuration of kernel arrays (positions unwrapped) as the spec writes it."""
    order = np.argsort(pos % ring.length)
    return impl.Ring.from_arrays(
        (pos % ring.length)[order],
        vel[order],
        ring.length,
        ring.units.a,
        ring.units.v,
        ring.units.q,
    ).to_config()


@pytest.mark.parametrize("backend", BACKENDS)
def test_period_search_bounds_the_transient(backend: str) -> None:
    """ring_period's step b lies at or before the transient t and its state is T^b x;
    ring_transient from there finds t - b and leaves the arrays at T^t x."""
    seen = set()
    for x, a, v, _ in RINGS:
        ring = impl.Ring.from_config(x, a, v, backend=backend)
        if not ring.n_particles:
            continue
        u, k = ring.units, ring.kernels
        m, shift = u.magic()
        low_pos, low_vel = np.full_like(ring.positions, -7), np.full_like(ring.positions, -7)
        period, _, _, b = k.ring_period(
            ring.positions,
            ring.velocities,
            len(x),
            u.p,
            u.q,
            u.vq,
            m,
            shift,
            10**6,
            low_pos,
            low_vel,
        )
        t = ring.cycle().transient
        assert 0 <= b <= t
        seen.add((b > 0, bool((low_pos != -7).any())))
        if b:
            assert ring_config(low_pos, low_vel, ring) == spec.orbit(x, a, v, b)[b]
            found = k.ring_transient(
                low_pos, low_vel, len(x), u.p, u.q, u.vq, m, shift, period, 10**6
            )
            assert b + found == t
            assert ring_config(low_pos, low_vel, ring) == spec.orbit(x, a, v, t)[t]
    # b > 0; b = 0 with the array untouched; b = 0 although a checkpoint was written
    # there (the period too long for the window before the last)
    assert seen == {(True, True), (False, False), (False, True)}


def test_cycle_by_hand() -> None:
    # 0...0... at a = 1/3: both particles reach velocity 1 after 3 steps (transient 3)
    # and then move one site a step: the state repeats shifted 1 site after 1 step.
    for backend in BACKENDS:
        ring = impl.Ring.from_config(spec.parse("0...0...", "1/3"), "1/3", backend=backend)
        assert ring.cycle() == (3, 1, 1, 2, 2)
        assert ring.cycle().velocity == 1
        # a single particle on a ring of 3 sites, v = 2 (w = 2, a = 1/2): 0 -> 1/2 -> 1 -> 3/2
        # -> 2 (capped by the gap i_+ - i - 1 = 2) after 4 steps, then 2 sites a step
        one = impl.Ring.from_config((F(0), H, H), "1/2", 2, backend=backend)
        assert one.time_average_velocity() == 2
        assert one.cycle().velocity == 2


@pytest.mark.parametrize("backend", BACKENDS)
def test_search_cap_and_its_message(backend: str) -> None:
    ring = impl.Ring.from_arrays([0], [0], 1000, "1/7", 1, backend=backend)
    cost = 10**5 if ring.kernels.name == "numpy" else 64  # a numpy step's Python overhead
    assert ring.default_steps() == 10**11 // (1 + cost)
    with pytest.raises(ModelError) as err:
        ring.time_average_velocity(max_steps=5)
    assert str(err.value) == (
        "max_steps: the orbit did not repeat within 5 steps (default ENGINE_MAX_WORK // "
        f"(N + {cost}) = {10**11 // (1 + cost)}); pass a larger max_steps"
    )
    # a = 1/7: velocity 1 after 7 steps, then the same state one site on after one step
    assert ring.time_average_velocity(max_steps=8) == 1
    with pytest.raises(ModelError):
        ring.time_average_velocity(max_steps=7)
    assert ring.cycle(max_steps=9) == (7, 1, 1, 1, 1)
    with pytest.raises(ModelError, match="^max_steps: the orbit did not repeat within 5 steps"):
        ring.cycle(max_steps=5)
    # a state that repeats (shifted) after its first step: found with a budget of one step
    moving = impl.Ring.from_config((F(1), H), 1, backend=backend)
    assert moving.time_average_velocity(max_steps=1) == 1
    assert moving.cycle(max_steps=1) == (0, 1, 1, 1, 1)
    with pytest.raises(ModelError, match="^max_steps must be a whole number >= 1"):
        ring.cycle(max_steps=0)
    empty = impl.Ring.from_arrays([], [], 5, "1/2", 1, backend=backend)
    with pytest.raises(ModelError, match="^the ring has no particles; the time average velo"):
        empty.time_average_velocity()
    with pytest.raises(ModelError, match="^the configuration has no particles; V\\^space"):
        empty.space_average_velocity()
    with pytest.raises(ModelError, match="^the configuration has no particles; V\\^space"):
        empty.space_average_velocity_per_step()
    assert empty.run(3).time == 3 and empty.n_jams() == 0


def test_search_cap_keeps_positions_within_int64() -> None:
    # positions near 2^62: the cap (INT64_MAX - reach) // [v] is below the default cap
    length = 2**61
    ring = impl.Ring.from_arrays([length - 1], [1], length, 1, 1)
    reach = length - 1 + length
    assert ring._search_cap(None) == min(ring.default_steps(), INT64_MAX - reach)
    assert ring._search_cap(10) == 10
    # v = 2: [v] = 2 halves the room
    fast = impl.Ring.from_arrays([0, length - 1], [0, 0], length, 1, 2)
    assert fast._search_cap(None) == min(fast.default_steps(), (INT64_MAX - reach) // 2)
    assert fast._search_cap(2**62) == INT64_MAX // (2 * 2)


@pytest.mark.parametrize("backend", BACKENDS)
def test_batches_equal_spec(backend: str) -> None:
    by_length: dict[int, list[tuple[spec.Config, F, F, int]]] = {}
    for row in RINGS:
        by_length.setdefault(len(row[0]), []).append(row)
    for rows in by_length.values():
        for a, v in PARAMS:
            configs = [x for x, a2, v2, _ in rows if spec.is_admissible(x, v)]
            if not configs:
                continue
            array, units = impl.to_batch(configs, a, v)
            assert impl.from_batch(array, units.q) == list(configs)
            for steps in (0, 1, 5):
                expected = [spec.orbit(x, a, v, steps)[-1] for x in configs]
                out = impl.batch_run(array, units.p, units.q, units.vq, steps, backend=backend)
                assert impl.from_batch(out, units.q) == expected
                unchecked = impl.batch_run(
                    array, units.p, units.q, units.vq, steps, check=False, backend=backend
                )
                assert impl.from_batch(unchecked, units.q) == expected
            single = impl.batch_step(array, units.p, units.q, units.vq, backend=backend)
            assert impl.from_batch(single, units.q) == [spec.step(x, a, v) for x in configs]
            assert impl.from_batch(array, units.q) == list(configs)  # input left as it was


def spec_reason(x: spec.Config, v: F) -> str:
    with pytest.raises(NotAdmissible) as err:
        spec.check_admissible(x, v, "ring")
    return str(err.value)


@pytest.mark.parametrize("backend", BACKENDS)
def test_inadmissible_batch_rows_get_the_spec_message(backend: str) -> None:
    # a = 1/3, v = 1 (q = 3): row 0 fine, row 1 the first failing row
    good = [0, -1, 3, -1, -1]
    cases = [
        # velocity 1 at site 0 runs into the particle at site 1
        ([good, [3, 0, -1, -1, -1]], 1, 0, (F(1), F(0), H, H, H)),
        # a velocity above v (entry 4 = 4/3 > 1)
        ([good, [0, -1, 4, -1, -1]], 1, 2, None),
        # the last particle wraps round onto the first: site 4 + 1 >= 0 + 5
        ([good, [0, -1, -1, -1, 3]], 1, 4, (F(0), H, H, H, F(1))),
        # the first row fails, at its last particle
        ([[0, 0, -1, -1, 3], good], 0, 4, (F(0), F(0), H, H, F(1))),
    ]
    for rows, r, site, config in cases:
        with pytest.raises(NotAdmissible) as err:
            impl.batch_step(np.array(rows), 1, 3, 3, backend=backend)
        assert err.value.site == site
        if config is not None:
            expected = spec_reason(config, F(1))
            assert str(err.value) == f"{expected} (row {r} of the batch)"
        assert str(err.value).endswith(f"(row {r} of the batch)")
    with pytest.raises(NotAdmissible) as err:
        impl.batch_step(np.array([good, [0, -2, -1, -1, -1]]), 1, 3, 3, backend=backend)
    assert err.value.site == 1
    assert str(err.value).endswith("entry -2 in row 1 is neither -1 (a hole) nor >= 0")
    # velocity above v: the spec's message (spec.model.velocity_error)
    with pytest.raises(NotAdmissible) as err:
        impl.batch_step(np.array([[0, -1, 4, -1, -1]]), 1, 3, 3, backend=backend)
    with pytest.raises(NotAdmissible) as ref:
        spec.check_admissible((F(0), H, F(4, 3), H, H), 1)
    assert str(err.value) == f"{ref.value} (row 0 of the batch)"


def test_batch_messages() -> None:
    x = np.array([[0, -1]])
    with pytest.raises(ModelError) as err:
        impl.batch_step(np.array([0, -1]), 1, 3, 3)
    assert str(err.value) == (
        "X must be a (B, L) integer array with L >= 1, got shape (2,) of int64"
    )
    with pytest.raises(ModelError) as err:
        impl.batch_step(np.zeros((2, 0), np.int64), 1, 3, 3)
    assert str(err.value).startswith("X must be a (B, L) integer array with L >= 1, got shape")
    with pytest.raises(ModelError) as err:
        impl.batch_step(np.array([[0.0, -1.0]]), 1, 3, 3)
    assert "got shape (1, 2) of float64" in str(err.value)
    with pytest.raises(ModelError) as err:
        impl.batch_step([[0, -1], [0]], 1, 2, 2)
    assert str(err.value).startswith(
        "X must be a (B, L) integer array with rows of one length L >= 1 ("
    )
    with pytest.raises(ModelError) as err:
        impl.batch_step(np.array([[0, 2**64 - 1]], dtype=np.uint64), 1, 2, 2)
    assert str(err.value) == "X: an entry exceeds the int64 limit 2^63 - 1"
    # unsigned entries that fit are read as they are
    # a full ring (no -1 in uint64): velocities 0, 1/2, 1/2 at a = 1/2
    ok = impl.batch_step(np.array([[0, 1, 1]], dtype=np.uint64), 1, 2, 2)
    assert ok.dtype == np.int64
    assert impl.from_batch(ok, 2) == [spec.step((F(0), F(1, 2), F(1, 2)), "1/2")]
    for bad, name in (((0, 3, 3), "p"), ((1, 0, 3), "q"), ((1, 3, 0), "vq")):
        with pytest.raises(ModelError) as err:
            impl.batch_step(x, *bad)
        assert str(err.value).startswith(f"{name} must be a whole number >= 1")
    with pytest.raises(ModelError) as err:
        impl.to_batch([], "1/2")
    assert str(err.value) == "configs must be one or more rings of one length L >= 1"
    with pytest.raises(ModelError) as err:
        impl.to_batch([(F(0), H), (F(0),)], "1/2")
    assert str(err.value) == "configs must be one or more rings of one length L >= 1"
    with pytest.raises(ModelError) as err:
        impl.to_batch([(F(0),)], 0)
    assert str(err.value).startswith("a must be positive")
    with pytest.raises(ModelError) as err:
        impl.to_batch([(F(0),)], 1, 0)
    assert str(err.value).startswith("v must be positive")
    with pytest.raises(ModelError) as err:
        impl.from_batch(x, 0)
    assert str(err.value).startswith("q must be a whole number >= 1")
    assert impl.from_batch(np.array([[3, -1, 0]]), 3) == [(F(1), H, F(0))]
    assert impl.from_batch(np.array([[2, -1]]), 4) == [(F(1, 2), H)]


def test_batch_runs_in_chunks(monkeypatch: pytest.MonkeyPatch) -> None:
    """A run longer than one chunk gives the same result as the spec."""
    from blank_traffic.impl import batch

    monkeypatch.setattr(batch, "CHUNK_STEPS", 3)
    x = spec.parse("0..0.", "1/2")
    array, units = impl.to_batch([x], "1/2")
    for steps in (2, 3, 7):
        out = impl.batch_run(array, units.p, units.q, units.vq, steps)
        assert impl.from_batch(out, units.q) == [spec.orbit(x, "1/2", 1, steps)[-1]]


def test_state_runs_in_chunks(monkeypatch: pytest.MonkeyPatch) -> None:
    import sys

    monkeypatch.setattr(sys.modules["blank_traffic.impl.state"], "CHUNK_STEPS", 3)
    for backend in BACKENDS:
        for x, a, v, _ in RINGS[:6] + [(y, b, w, 0) for y, b, w, _ in LINES[:6]]:
            boundary = "ring" if any(x is r[0] for r in RINGS) else "line"
            steps = 8
            got = impl.state(x, a, v, boundary, backend).run(steps, record=True)
            orbit = spec.orbit(x, a, v, steps, boundary)
            assert got.to_config() == orbit[-1]
            assert got.jams_per_step.tolist() == [len(spec.jams(s, boundary)) for s in orbit[1:]]


def test_units() -> None:
    u = make_units(F(2, 3), F(3, 2), 6)
    assert u == Units(4, 6, 9)
    assert (u.a, u.v, u.dmax) == (F(2, 3), F(3, 2), 1)
    assert Units(1, 2, 4).dmax == 2 and Units(1, 3, 2).dmax == 0
    with pytest.raises(ModelError) as err:
        make_units(F(1, 2), F(1), 3)
    assert str(err.value) == "q = 3 is not a multiple of the denominators of a = 1/2, v = 1"
    with pytest.raises(ModelError) as err:
        make_units(F(1, 3), F(1, 2), 3)
    assert str(err.value) == "q = 3 is not a multiple of the denominators of a = 1/3, v = 1/2"
    with pytest.raises(ModelError) as err:
        make_units(F(1), F(1), 2**63)
    assert str(err.value) == (
        f"q (the common denominator of a, v and the velocities) = {2**63} exceeds the int64 "
        "limit 2^63 - 1; use a, v and velocities with smaller denominators"
    )
    # v q + a q at the limit is accepted, one more refused
    assert make_units(F(1), F(INT64_MAX - 1), 1).vq == INT64_MAX - 1
    with pytest.raises(ModelError) as err:
        make_units(F(2), F(INT64_MAX - 1), 1)
    assert str(err.value) == (
        f"v q + a q (a velocity after acceleration, in units 1/q) = {2**63} exceeds the "
        "int64 limit 2^63 - 1; use a, v and velocities with smaller denominators"
    )
    assert check_int64(INT64_MAX, "w", "f") == INT64_MAX
    with pytest.raises(ModelError):
        check_int64(INT64_MAX + 1, "w", "f")
    assert impl.Ring.from_config((F(1, 5), H, F(1, 3), H), "1/2").units.q == 30


@pytest.mark.parametrize(("q", "vq"), [(1, 1), (2, 2), (3, 3), (6, 9), (7, 21), (12, 40)])
def test_magic_division_is_exact_and_used(q: int, vq: int) -> None:
    """[x / q] = (x m) >> k for 0 <= x <= v q, and the multiply is used when it fits."""
    m, k = Units(1, q, vq).magic()
    assert m > 0 and 0 < k <= 62 and vq * m <= INT64_MAX
    assert all((x * m) >> k == x // q for x in range(vq + 1))


def test_magic_falls_back_to_division() -> None:
    assert Units(1, 3, 2**61).magic() == (0, 0)  # k = 63 > 62
    big = 2**31 + 1  # vq q has 63 bits: k = 63 > 62
    assert Units(1, big, big).magic() == (0, 0)
    assert Units(1, 1, 2**61).magic() == (0, 0)  # k = 62 but m vq = 2^123 leaves int64
    q = 2**30 + 3
    m, k = Units(1, q, q).magic()
    assert k <= 62 and m > 0
    assert all((x * m) >> k == x // q for x in (0, 1, q - 1, q))


def test_check_run_limits() -> None:
    # positions near the top of int64: reach + L + steps [v] must fit
    length = 2**62
    ring = impl.Ring.from_arrays([length - 2], [0], length, 1, 1)
    ring.run(1)  # (2^62 - 2) + 2^62 + 1 = 2^63 - 1 fits; the velocity becomes 1
    ring.run(1)  # the particle moves to 2^62 - 1
    assert ring.positions.tolist() == [length - 1]
    with pytest.raises(ModelError) as err:
        ring.run(1)
    assert str(err.value) == (
        f"steps: a position after 1 more steps = {2**63} exceeds the int64 limit 2^63 - 1; "
        "run fewer steps, or restart from to_config() with positions near 0"
    )
    line = impl.Line.from_arrays([0], [0], 10, 1, 1)
    with pytest.raises(ModelError) as err:
        line.run(INT64_MAX)
    assert str(err.value).startswith("steps: a position after")
    # the line span: reach + 1 + steps [v] times q must fit
    half = impl.Line.from_arrays([0], [0], 2, "1/2", 1)
    with pytest.raises(ModelError) as err:
        half._check_run(2**62)
    assert str(err.value) == (
        f"line span * q (a gap in units 1/q, q = 2) = {(2**62 + 1) * 2} exceeds the int64 "
        "limit 2^63 - 1; use a shorter line span or velocities, a and v with smaller "
        "denominators"
    )
    half._check_run(2**62 - 2)  # (2^62 - 1) * 2 fits


def test_ring_gap_limit() -> None:
    with pytest.raises(ModelError) as err:
        impl.Ring.from_arrays([0], [0], 2**62, "1/2", 1)
    assert str(err.value) == (
        f"length * q (a gap in units 1/q, q = 2) = {2**63} exceeds the int64 limit 2^63 - 1; "
        "use a shorter length or velocities, a and v with smaller denominators"
    )
    impl.Line.from_arrays([0], [0], 2**62, "1/2", 1)  # no ring gap on the line
    with pytest.raises(ModelError) as err:
        impl.Ring.from_arrays([0], [0], 2**62 + 1, 1, 1)
    assert str(err.value) == f"length = {2**62 + 1} exceeds 2^62; use a shorter ring or window"
    assert impl.Ring.from_arrays([0], [0], 2**62, 1, 1).length == 2**62


def test_from_arrays_messages_and_scaling() -> None:
    ring = impl.Ring
    with pytest.raises(ModelError) as err:
        ring.from_arrays([0, 1], [0], 4, "1/2")
    assert str(err.value) == (
        "positions has 2 entries but velocities 1; give one velocity per particle"
    )
    with pytest.raises(ModelError) as err:
        ring.from_arrays([0, 4], [0, 0], 4, "1/2")
    assert str(err.value) == "positions[1] = 4 is not a site 0..3"
    with pytest.raises(ModelError) as err:
        ring.from_arrays([-1, 2], [0, 0], 4, "1/2")
    assert str(err.value) == "positions[0] = -1 is not a site 0..3"
    with pytest.raises(ModelError) as err:
        ring.from_arrays([0, 2, 2], [0, 0, 0], 4, "1/2")
    assert str(err.value) == (
        "positions must increase: positions[2] = 2 follows 2; sort them and drop repeats"
    )
    with pytest.raises(ModelError) as err:
        ring.from_arrays([[0]], [[0]], 4, "1/2")
    assert str(err.value) == (
        "positions must be a 1-D array of integers within int64, got shape (1, 1) of int64"
    )
    with pytest.raises(ModelError) as err:
        ring.from_arrays([0], [0.5], 4, "1/2")
    assert str(err.value).startswith("velocities must be a 1-D array of integers within int64")
    with pytest.raises(ModelError) as err:
        ring.from_arrays([0, [1]], [0, 0], 4, "1/2")
    assert str(err.value).startswith("positions: cannot read as integers (")
    with pytest.raises(ModelError) as err:
        ring.from_arrays(np.array([0, 2**64 - 1], np.uint64), [0, 0], 2**62, "1/2")
    assert str(err.value) == "positions: an entry exceeds the int64 limit 2^63 - 1"
    assert ring.from_arrays(np.array([0, 2], np.uint64), [0, 0], 4, "1/2").sites.tolist() == [0, 2]
    with pytest.raises(ModelError) as err:
        ring.from_arrays([0], [0], 4, "1/2", 1, scale=0)
    assert str(err.value).startswith("scale must be a whole number >= 1")
    with pytest.raises(ModelError) as err:
        ring.from_arrays([0], [0], 4, "1/2", 1, scale=2**63)
    assert str(err.value) == (
        f"scale = {2**63} exceeds the int64 limit 2^63 - 1; use a smaller scale"
    )
    with pytest.raises(ModelError) as err:
        ring.from_arrays([0], [0], -1, "1/2")
    assert str(err.value).startswith("length must be a whole number")
    # velocity above v, in the spec's words; at v exactly it is admissible
    with pytest.raises(NotAdmissible) as err:
        ring.from_arrays([0], [3], 9, "1/2", 1, scale=2)
    with pytest.raises(NotAdmissible) as ref:
        spec.check_admissible((F(3, 2),) + (H,) * 8, 1)
    assert str(err.value) == str(ref.value)
    assert ring.from_arrays([0], [3], 9, "1/2", "3/2", scale=2).to_config()[0] == F(3, 2)
    with pytest.raises(NotAdmissible) as err:
        ring.from_arrays([0, 1], [1, 0], 4, "1/2")
    with pytest.raises(NotAdmissible) as ref:
        spec.check_admissible((F(1), F(0), H, H), 1)
    assert str(err.value) == str(ref.value)
    # a common factor of the scale and the velocities is taken out: q = 2, not 12
    built = ring.from_arrays([0, 3], [6, 0], 6, "1/2", 1, scale=12)
    assert built.units == Units(1, 2, 2)
    assert built.velocities.tolist() == [1, 0]
    assert built.to_config() == (F(1, 2), H, H, F(0), H, H)
    third = ring.from_arrays([0, 3], [4, 0], 6, "1/2", 1, scale=12)
    assert third.units == Units(3, 6, 6) and third.velocities.tolist() == [2, 0]
    assert ring.from_arrays([], [], 3, "1/2").units == Units(1, 2, 2)
    with pytest.raises(ModelError, match="^a must be positive"):
        ring.from_arrays([0], [0], 3, 0)
    with pytest.raises(ModelError, match="^v must be positive"):
        ring.from_arrays([0], [0], 3, 1, 0)


def test_from_config_paths_agree() -> None:
    """The fast check and the spec's own give the same state and the same errors."""
    x = (F(1, 2), H, 1, H, H, F(0))
    fast = impl.Ring.from_config(x, "1/2")
    slow = impl.Ring.from_config(("1/2", -1, "1", -1, -1, "0"), "1/2")
    assert fast.units == slow.units == Units(1, 2, 2)
    assert fast.to_config() == slow.to_config() == spec.check_admissible(x, 1)
    gen = impl.Ring.from_config(iter(x), "1/2")
    assert gen.to_config() == fast.to_config()
    for bad in [(F(2), H, H), (F(1), F(0)), (F(-2), H), (F(1, 2), F(0), H)]:
        for boundary in ("ring", "line"):
            try:
                expected = str(spec.check_admissible(bad, 1, boundary))
            except ModelError as err:
                expected = str(err)
                with pytest.raises(ModelError) as got:
                    impl.state(bad, "1/2", 1, boundary)
                assert str(got.value) == expected
            else:
                assert impl.state(bad, "1/2", 1, boundary).to_config() == tuple(bad)
    # the last particle on the line may run past the window
    assert impl.Line.from_config((F(0), F(1)), "1/2").to_config() == (F(0), F(1))


def test_quick_particles_only_takes_what_it_can_check() -> None:
    from blank_traffic.impl.state import quick_particles

    a, v = F(1, 2), F(1)
    assert quick_particles((F(1, 2), H, 1, H), a, v, "ring") == ([0, 2], [1, 2], Units(1, 2, 2))
    assert quick_particles((F(0), F(1)), a, v, "line") == ([0, 1], [0, 2], Units(1, 2, 2))
    assert quick_particles((F(0), F(1)), a, v, "ring") is None  # not admissible
    assert quick_particles(("0", H), a, v, "ring") is None  # not a Fraction or int
    assert quick_particles((F(-2), H), a, v, "ring") is None
    assert quick_particles((F(2), H, H, H), a, v, "ring") is None  # above v
    assert quick_particles((F(1), H, H), a, v, "ring") == ([0], [2], Units(1, 2, 2))
    assert quick_particles((F(0), H), a, v, "torus") is None
    assert quick_particles(iter([F(0)]), a, v, "ring") is None
    assert quick_particles((H, H), a, v, "ring") == ([], [], Units(1, 2, 2))


def test_copy_is_independent() -> None:
    x = spec.parse("01..1.0.", "1/2")
    ring = impl.Ring.from_config(x, "1/2", backend="numpy").run(2, record=True)
    twin = ring.copy()
    assert twin.time == 2 and twin.travel.tolist() == ring.travel.tolist()
    assert twin.jams_per_step.tolist() == ring.jams_per_step.tolist()
    assert twin.space_average_velocity_per_step() == ring.space_average_velocity_per_step()
    assert twin.backend == ring.backend and twin.units == ring.units
    twin.run(3, record=True)
    assert ring.time == 2 and twin.time == 5
    assert ring.to_config() == spec.orbit(x, "1/2", 1, 2)[-1]
    assert twin.to_config() == spec.orbit(x, "1/2", 1, 5)[-1]
    assert twin.travel.tolist() == list(spec.travel(x, "1/2", 1, 5))
    assert ring.travel.tolist() == list(spec.travel(x, "1/2", 1, 2))
    assert len(ring.jams_per_step) == 2 and len(twin.jams_per_step) == 5


def test_records_accumulate_over_runs() -> None:
    x = spec.parse("0.0...", "1/2")
    ring = impl.Ring.from_config(x, "1/2")
    ring.run(2, record=True).run(3).run(1, record=True)
    orbit = spec.orbit(x, "1/2", 1, 6)
    assert ring.jams_per_step.tolist() == [len(spec.jams(orbit[t], "ring")) for t in (1, 2, 6)]
    assert ring.space_average_velocity_per_step() == [
        spec.space_average_velocity(orbit[t]) for t in (1, 2, 6)
    ]
    with pytest.raises(ModelError) as err:
        ring.run(10, record=True, max_memory=100)
    assert "run(record=True) of 10 steps" in str(err.value)
    ring.run(6, record=True, max_memory=96)  # 16 bytes a step: 96 fits
    assert ring.time == 12
    assert impl.Ring.from_config(x, "1/2").jams_per_step.tolist() == []
    with pytest.raises(ModelError) as err:
        ring.to_config(max_memory=10)
    assert "to_config() of 6 sites" in str(err.value)


def test_backends() -> None:
    assert impl.available() == ("numba", "numpy")
    assert numba_kernels() is not None and numba_kernels().name == "numba"
    assert numpy_kernels().name == "numpy"
    assert impl.kernels("numpy").name == "numpy"
    assert impl.kernels("numba").name == "numba"
    assert impl.kernels("numpy").run.__module__.endswith("_numpy")
    assert impl.kernels("numba").batch_violation is numba_kernels().batch_violation
    k = numpy_kernels()
    from blank_traffic.impl import _numpy

    assert (k.run, k.stats, k.ring_period, k.ring_transient, k.batch_run, k.batch_violation) == (
        _numpy.run,
        _numpy.stats,
        _numpy.ring_period,
        _numpy.ring_transient,
        _numpy.batch_run,
        _numpy.batch_violation,
    )
    ring = impl.Ring.from_config((F(0), H), "1/2", backend="numpy")
    assert ring.backend == "numpy" and ring.kernels.name == "numpy"
    assert impl.Ring.from_config((F(0), H), "1/2").backend == "auto"
    with pytest.raises(ModelError) as err:
        impl.kernels("cuda")
    assert str(err.value) == "backend must be one of auto, numba, numpy, got 'cuda'"


def test_backend_environment(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("BLANK_TRAFFIC_BACKEND", "numpy")
    assert impl.kernels().name == "numpy"
    assert impl.kernels("numba").name == "numba"
    monkeypatch.setenv("BLANK_TRAFFIC_BACKEND", "numba")
    assert impl.kernels().name == "numba"
    monkeypatch.setenv("BLANK_TRAFFIC_BACKEND", "gpu")
    with pytest.raises(ModelError) as err:
        impl.kernels()
    assert str(err.value) == "BLANK_TRAFFIC_BACKEND must be one of auto, numba, numpy, got 'gpu'"
    monkeypatch.delenv("BLANK_TRAFFIC_BACKEND")
    assert impl.kernels().name == "numba"


def test_backend_without_numba(monkeypatch: pytest.MonkeyPatch) -> None:
    from blank_traffic.impl import backend

    monkeypatch.setattr(backend, "numba_kernels", lambda: None)
    monkeypatch.delenv("BLANK_TRAFFIC_BACKEND", raising=False)
    assert backend.available() == ("numpy",)
    assert backend.kernels().name == "numpy"
    with pytest.raises(ModelError) as err:
        backend.kernels("numba")
    assert str(err.value) == "backend 'numba' needs numba; pip install numba or use 'numpy'"


def test_api_checks_in_the_spec_order() -> None:
    x = (F(0), H)
    with pytest.raises(ModelError, match="^a must be positive"):
        impl.state(x, 0, 0)
    with pytest.raises(ModelError, match="^v must be positive"):
        impl.state(x, 1, 0, "torus")
    with pytest.raises(ModelError, match="^boundary must be 'ring' or 'line'"):
        impl.state(x, 1, 1, "torus")
    with pytest.raises(ModelError, match="^steps must be a whole number"):
        impl.run(x, 0, 1, -1)
    assert isinstance(impl.state(x, 1), impl.Ring)
    assert isinstance(impl.state(x, 1, boundary="line"), impl.Line)
    assert impl.run(x, "1/2") == spec.step(x, "1/2")
    assert impl.run(x, "1/2", 2, 0) == x
    assert impl.step((F(0), F(0)), "1/2", 1, "line") == spec.step((F(0), F(0)), "1/2", 1, "line")
    assert impl.time_average_velocity(x, "1/2", max_steps=10) == 1  # 0 -> 1/2 -> 1, then 1
    with pytest.raises(ModelError, match="^max_steps:"):
        impl.time_average_velocity(x, "1/2", max_steps=1)


def test_numpy_kernel_stats_by_hand() -> None:
    from blank_traffic.impl import _numpy

    # ring 0 1 . . 1 . 0 . (a = 1/2, q = 2): [x_i] sum 0 + 0 + 0 + 0 ... velocities 0, 1/2, 1/2, 0
    pos = np.array([0, 1, 4, 6], np.int64)
    vel = np.array([0, 1, 1, 0], np.int64)
    # jams start at particles with x < 1 whose left neighbour site is a hole: sites 0
    # (left of 0 is site 7, a hole), 4, 6; site 1 has site 0 occupied
    assert _numpy.stats(pos, vel, 8, True, 2) == (0, 3)
    assert _numpy.stats(pos, np.array([2, 1, 2, 0], np.int64), 8, True, 2) == (2, 1)
    line = np.array([0, 1], np.int64)
    assert _numpy.stats(line, np.array([0, 0], np.int64), 2, False, 2) == (0, 1)
    wrap = np.array([1, 7], np.int64)  # on the ring, site 0 left of site 1 is a hole
    assert _numpy.stats(wrap, np.array([0, 0], np.int64), 8, True, 1) == (0, 2)
    full = np.array([0, 1], np.int64)  # a full ring of 2: no hole left of anyone
    assert _numpy.stats(full, np.array([0, 0], np.int64), 2, True, 1) == (0, 0)
    empty = np.empty(0, np.int64)
    assert _numpy.stats(empty, empty, 3, True, 1) == (0, 0)


def test_kernels_record_every_function() -> None:
    from blank_traffic.impl import _numpy
    from blank_traffic.impl.backend import Kernels, _kernels

    expected = Kernels(
        "numpy",
        _numpy.run,
        _numpy.stats,
        _numpy.ring_period,
        _numpy.ring_transient,
        _numpy.batch_run,
        _numpy.batch_violation,
    )
    assert _kernels("numpy", _numpy) == expected
    numba_kernels.cache_clear()
    numpy_kernels.cache_clear()
    assert numpy_kernels() == expected
    assert numba_kernels().name == "numba"


def test_batch_array_edges() -> None:
    from blank_traffic.impl.batch import batch_array

    top = batch_array(np.array([[INT64_MAX]], np.uint64))  # fits: read as int64
    assert top.dtype == np.int64 and top.tolist() == [[INT64_MAX]]
    with pytest.raises(ValueError) as numpy_error:
        np.asarray([[0, -1], [0]])
    first = str(numpy_error.value).splitlines()[0]
    with pytest.raises(ModelError) as err:
        batch_array([[0, -1], [0]])
    assert str(err.value) == (
        f"X must be a (B, L) integer array with rows of one length L >= 1 ({first})"
    )
    assert batch_array(np.zeros((0, 3), np.int64)).shape == (0, 3)


def test_batch_run_defaults_and_limits(monkeypatch: pytest.MonkeyPatch) -> None:
    x = spec.parse("0..1.", "1/2")
    array, u = impl.to_batch([x], "1/2")
    assert impl.from_batch(impl.batch_run(array, u.p, u.q, u.vq), u.q) == [spec.step(x, "1/2")]
    empty = impl.batch_run(np.zeros((0, 3), np.int64), 1, 2, 2, 4)  # no rings: nothing to do
    assert empty.shape == (0, 3)
    with pytest.raises(ModelError) as err:  # L q: 2 * 2^62 leaves int64
        impl.batch_run(np.array([[0, -1]]), 1, 2**62, 2**62)
    assert str(err.value) == (
        f"L * q (a gap in units 1/q, q = {2**62}) = {2**63} exceeds the int64 limit 2^63 - 1; "
        "use a shorter L or velocities, a and v with smaller denominators"
    )
    with pytest.raises(ModelError) as err:
        impl.to_batch(5, "1/2")
    assert str(err.value) == message_of(lambda: spec.model.entries(5, "configs"))
    from blank_traffic.spec import limits

    monkeypatch.setattr(limits, "MAX_MEMORY", 3 * limits_entry_bytes() - 1)
    with pytest.raises(ModelError) as err:
        impl.from_batch(np.array([[0, -1, 0]]), 2)
    assert str(err.value).startswith("from_batch: 3 entries would need about ")


def limits_entry_bytes() -> int:
    from blank_traffic.spec.model import ENTRY_BYTES

    return ENTRY_BYTES


def message_of(call) -> str:
    with pytest.raises(ModelError) as err:
        call()
    return str(err.value)


def test_batch_runs_long_batches_in_chunks() -> None:
    """20000 entries: CHUNK_WORK // 20000 = 1000 steps a kernel call; 1001 steps need two
    calls (the second of one step), with the same result as the spec."""
    rows = [spec.parse("0..1.0.0..1..0.0..0.", "1/2")] * 1000
    array, u = impl.to_batch(rows, "1/2")
    out = impl.batch_run(array, u.p, u.q, u.vq, 1001)
    assert impl.from_batch(out[:1], u.q) == [spec.orbit(rows[0], "1/2", 1, 1001)[-1]]
    assert (out == out[0]).all()


def test_holes_stay_minus_one() -> None:
    for backend in BACKENDS:
        array, u = impl.to_batch([spec.parse("0..1.0", "1/2")], "1/2")
        out = impl.batch_run(array, u.p, u.q, u.vq, 3, backend=backend)
        assert sorted(set(out.ravel().tolist()))[0] == -1
        assert (out >= -1).all()


def test_default_v_is_one() -> None:
    x = (F(0), H, H, H, H)
    assert impl.time_average_velocity(x, 1) == 1  # v = 1 (v = 2 would give 2)
    assert impl.time_average_velocity(x, 1, 2) == 2


def test_rotation_of_skips_matches_inside_an_entry() -> None:
    from blank_traffic.impl import _numpy

    # int64 little endian: [256] is bytes 00 01 00 .. 00; in [1, 0, 1] it appears from
    # byte 15, inside an entry, and nowhere at an entry boundary
    assert _numpy.rotation_of(np.array([256]), np.array([1, 0])) == -1
    # [0] matches from byte 1 (inside entry 0) on, then at byte 15, and at entry 2
    assert _numpy.rotation_of(np.array([0]), np.array([1, 1 << 48, 0])) == 2
    assert _numpy.rotation_of(np.array([1, 2]), np.array([2, 1])) == 1
    assert _numpy.rotation_of(np.array([1, 2]), np.array([1, 3])) == -1


def test_check_run_of_an_empty_state() -> None:
    empty = impl.Ring.from_arrays([], [], 2, 1, 1)
    empty._check_run(INT64_MAX - 2)  # 0 + L + steps = 2^63 - 1 fits
    with pytest.raises(ModelError):
        empty._check_run(INT64_MAX - 1)


def test_int64_array_takes_the_largest_int64() -> None:
    from blank_traffic.impl.state import int64_array

    assert int64_array(np.array([INT64_MAX], np.uint64), "x").tolist() == [INT64_MAX]
    assert int64_array([1, 2], "x").dtype == np.int64


def test_unrecorded_runs_allocate_nothing_per_step(monkeypatch: pytest.MonkeyPatch) -> None:
    """Without record=True a run keeps no per-step arrays: 2^40 steps of an empty ring in
    one kernel call are instant (per-step arrays would need 8 TB)."""
    import sys

    module = sys.modules["blank_traffic.impl.state"]
    monkeypatch.setattr(module, "CHUNK_STEPS", 2**62)
    monkeypatch.setattr(module, "CHUNK_WORK", 2**62)
    empty = impl.Ring.from_arrays([], [], 3, 1, 1)
    assert empty.run(2**40, max_work=2**40 * 64).time == 2**40  # 64 a step: STEP_COST


def test_records_are_integers_and_chunks_whole(monkeypatch: pytest.MonkeyPatch) -> None:
    import sys

    x = spec.parse("0.0...", "1/2")
    orbit = spec.orbit(x, "1/2", 1, 7)
    monkeypatch.setattr(sys.modules["blank_traffic.impl.state"], "CHUNK_WORK", 5)
    for backend in BACKENDS:  # 2 particles: 5 // 2 = 2 steps a kernel call
        ring = impl.Ring.from_config(x, "1/2", backend=backend).run(7, record=True)
        assert ring.jams_per_step.dtype == np.int64
        assert ring.jams_per_step.tolist() == [len(spec.jams(s)) for s in orbit[1:]]
        assert ring.to_config() == orbit[-1]
        # to_config's estimate: 8 bytes a site and ENTRY_BYTES a particle, exactly
        from blank_traffic.spec.model import ENTRY_BYTES

        assert ring.to_config(max_memory=8 * 6 + 2 * ENTRY_BYTES) == orbit[-1]
        with pytest.raises(ModelError):
            ring.to_config(max_memory=8 * 6 + 2 * ENTRY_BYTES - 1)


def test_magic_uses_62_bits_and_no_more() -> None:
    # vq q = (2^31 - 1)^2 has 62 bits: k = 62 and m vq fits, so the multiply is used
    q = 2**31 - 1
    m, k = Units(1, q, q).magic()
    assert k == 62 and m > 0
    assert all((x * m) >> k == x // q for x in (0, 1, q - 1, q))
    # vq q = (2^22 + 1) 2^40 has 63 bits: k would be 63 although m vq fits
    assert Units(1, 2**40, 2**22 + 1).magic() == (0, 0)


def test_states_built_directly_and_their_backend() -> None:
    u = Units(1, 2, 2)
    ring = impl.Ring(np.array([0], np.int64), np.array([0], np.int64), 3, u)
    assert ring.backend == "auto"
    assert ring.run(2).to_config() == spec.orbit((F(0), H, H), "1/2", 1, 2)[-1]
    with pytest.raises(ModelError) as err:
        impl.Ring.from_config((F(0), H), "1/2", backend="cuda")
    assert str(err.value) == "backend must be one of auto, numba, numpy, got 'cuda'"
    built = impl.Ring.from_arrays([0], [0], 3, "1/2", backend="numpy")
    assert built.backend == "numpy"
    assert impl.Line.from_config((F(0), H), "1/2", backend="numba").backend == "numba"


def test_from_config_names_a_and_v_and_reads_the_line_as_a_line() -> None:
    for kind in (impl.Ring, impl.Line):
        with pytest.raises(ModelError) as err:
            kind.from_config((F(0), H), 0)
        assert str(err.value) == message_of(lambda: spec.positive(0, "a"))
        with pytest.raises(ModelError) as err:
            kind.from_config((F(0), H), "1/2", 0)
        assert str(err.value) == message_of(lambda: spec.positive(0, "v"))
    # strings take the spec's path: on the line the last particle may run past the window
    line = impl.Line.from_config(("0", "1"), "1/2")
    assert line.to_config() == (F(0), F(1))
    assert line.run(2).to_config() == spec.orbit((F(0), F(1)), "1/2", 1, 2, "line")[-1]


def test_search_cap_near_the_top_of_int64() -> None:
    # reach = (2^62 - 2) + 2^62 = 2^63 - 2: one more step of [v] = 1 is all that fits
    length = 2**62
    ring = impl.Ring.from_arrays([length - 2], [0], length, 1, 1)
    assert ring._search_cap(None) == 1 and type(ring._search_cap(None)) is int
    assert ring._search_cap(5) == 1


def test_huge_denominator_scales_exactly() -> None:
    # q = 2^55 + 1: velocity 1 is stored as q exactly (a float would round it to 2^55)
    a = F(1, 2**55 + 1)
    ring = impl.Ring.from_config((F(1), H, H), a)
    assert ring.velocities.tolist() == [2**55 + 1]
    assert ring.to_config() == (F(1), H, H)
    assert ring.run(1).to_config() == spec.step((F(1), H, H), a)


def test_velocity_above_v_is_refused_as_such_near_2_53() -> None:
    # v = 2^53 + 3/2: 2^53 + 2 is above v (a float comparison would round v up to it)
    with pytest.raises(NotAdmissible) as err:
        impl.Ring.from_arrays([0], [2**53 + 2], 4, 1, F(2**54 + 3, 2))
    assert "outside [0, v]" in str(err.value)


def test_api_default_v_is_one() -> None:
    x = (F(0), H, H, H, H)
    assert impl.run(x, 1, steps=3) == spec.orbit(x, 1, 1, 3)[-1]
    assert impl.step((F(1), H, H, H, H), 1) == (H, F(1), H, H, H)
    assert impl.state(x, 1).units.vq == 1


def test_run_work_limit_messages() -> None:
    """A run costs steps x (N + STEP_COST) particle updates (STEP_COST = 64; B L + 64 a
    step for a batch), refused above max_work (default ENGINE_MAX_WORK = 10^11) before the
    first step, in the words of spec.limits.check_work."""
    x = (F(0), H)
    # one particle: 2 steps cost 2 (1 + 64) = 130 updates
    refused = (
        "run: 2 steps would take about 130 particle updates, more than the limit of 129 "
        "(max_work); ask for less, or pass max_work= to lift the limit"
    )
    assert message_of(lambda: impl.run(x, 1, steps=2, max_work=129)) == refused
    assert impl.run(x, 1, steps=2, max_work=130) == spec.orbit(x, 1, 1, 2)[-1]
    ring = impl.Ring.from_config(x, 1)
    assert message_of(lambda: ring.run(2, max_work=129)) == refused
    assert ring.time == 0
    # the default: 10^10 steps of one particle cost 6.5 10^11 > 10^11
    assert message_of(lambda: ring.run(10**10)) == (
        "run: 1e+10 steps would take about 6.5e+11 particle updates, more than the limit of "
        "1e+11 (ENGINE_MAX_WORK); ask for less, or pass max_work= to lift the limit"
    )
    # a batch of B L = 2 entries: 3 steps cost 3 (2 + 64) = 198
    batch = np.array([[0, -1]])
    assert message_of(lambda: impl.batch_run(batch, 1, 2, 2, 3, max_work=197)) == (
        "batch_run: 3 steps would take about 198 particle updates, more than the limit of 197 "
        "(max_work); ask for less, or pass max_work= to lift the limit"
    )
    out = impl.batch_run(batch, 1, 2, 2, 3, max_work=198)
    assert impl.from_batch(out, 2) == [spec.orbit(x, "1/2", 1, 3)[-1]]


def test_units_check_their_own_parameters() -> None:
    """Units built directly (not through make_units) refuse with the same messages."""
    for args, name in (((0, 1, 1), "p"), ((1, 0, 1), "q"), ((1, 1, 0), "vq")):
        assert message_of(lambda args=args: Units(*args)) == (
            f"{name} must be a whole number >= 1, got 0"
        )
    assert message_of(lambda: Units(1, 2**63, 1)) == (
        f"q (the common denominator of a, v and the velocities) = {2**63} exceeds the int64 "
        "limit 2^63 - 1; use a, v and velocities with smaller denominators"
    )


def test_rest_steps_round_up() -> None:
    # a = 2/3, v = 3/2 (ceil(9/4) = 3, not 9/4): at rest the particle has 2/3, then 4/3,
    # then 3/2 = v (capped) after 3 steps; the spec's orbit says the same
    x = (F(0), H, H, H)
    ring = impl.Ring.from_config(x, "2/3", "3/2")
    assert ring.rest_steps() == 3 and type(ring.rest_steps()) is int
    tops = [max(y) for y in spec.orbit(x, "2/3", "3/2", 3)]
    assert tops == [0, F(2, 3), F(4, 3), F(3, 2)]


def test_search_cap_checks_max_steps_itself() -> None:
    ring = impl.Ring.from_config((F(0), H), 1)
    for bad in (0, -1):
        assert message_of(lambda bad=bad: ring._search_cap(bad)) == (
            f"max_steps must be a whole number >= 1, got {bad}"
        )
    assert ring._search_cap(1) == 1


def test_quick_search_and_its_message() -> None:
    """a = 10^-6 (q = 10^6): ceil(v/a) = 10^6 steps from rest exceed the numpy default cap
    10^11 // (1 + 10^5) = 999990, so the default search stops after ENGINE_QUICK_WORK // (1 + 10^5)
    = 5 10^7 // 100001 = 499 steps and says why (velocities k 10^-6 never repeat that
    soon); a max_steps given is the cap, with no such explanation."""
    ring = impl.Ring.from_arrays([0], [0], 4, F(1, 10**6), 1, backend="numpy")
    assert message_of(ring.time_average_velocity) == (
        "max_steps: the orbit did not repeat within 499 steps (default ENGINE_MAX_WORK // "
        "(N + 100000) = 999990); at a = 1/1000000 a particle needs ceil(v/a) = 1e+06 steps "
        "to reach v from rest, more than the default cap; pass a larger max_steps"
    )
    assert message_of(lambda: ring.cycle(max_steps=5)) == (
        "max_steps: the orbit did not repeat within 5 steps (default ENGINE_MAX_WORK // "
        "(N + 100000) = 999990); pass a larger max_steps"
    )
    assert ring.time == 0 and ring.to_config() == (F(0), H, H, H)


@pytest.mark.parametrize("backend", BACKENDS)
def test_quick_search_starts_beyond_the_default_cap(
    backend: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    """ENGINE_MAX_WORK set to 10 steps of one particle and ENGINE_QUICK_WORK to 3: a = 1/10
    (ceil(v/a) = 10, not beyond the cap) keeps the default cap, a = 1/11 gets the quick
    one.  From rest a particle reaches velocity 1 after 1/a steps (the transient), then
    moves a site a step (period 1, shift 1, D = 1); Brent's search sees that only with its
    hare at step 16 (tortoise 15; the one at step 7 was not periodic), checkpoint b = 7."""
    import sys

    module = sys.modules["blank_traffic.impl.state"]
    cost = 1 + (10**5 if backend == "numpy" else 64)  # a step of one particle
    monkeypatch.setattr(module, "ENGINE_MAX_WORK", 10 * cost)
    monkeypatch.setattr(module, "ENGINE_QUICK_WORK", 3 * cost)
    at_cap = impl.Ring.from_arrays([0], [0], 20, "1/10", backend=backend)
    assert at_cap.default_steps() == 10 and at_cap._search_cap(None) == 10
    assert message_of(at_cap.time_average_velocity) == (
        "max_steps: the orbit did not repeat within 10 steps (default ENGINE_MAX_WORK // "
        f"(N + {cost - 1}) = 10); pass a larger max_steps"
    )
    beyond = impl.Ring.from_arrays([0], [0], 20, "1/11", backend=backend)
    assert beyond._search_cap(None) == 3
    assert message_of(beyond.time_average_velocity) == (
        "max_steps: the orbit did not repeat within 3 steps (default ENGINE_MAX_WORK // "
        f"(N + {cost - 1}) = 10); at a = 1/11 a particle needs ceil(v/a) = 11 steps to "
        "reach v from rest, more than the default cap; pass a larger max_steps"
    )
    # a max_steps beyond the default cap is the cap of the transient's search too: 11 - 7
    # steps from the checkpoint, more than the quick cap 3 less the period
    assert beyond.cycle(max_steps=100) == (11, 1, 1, 1, 1)
    assert beyond.time_average_velocity(max_steps=16) == 1
    # the quick search takes one step at least
    monkeypatch.setattr(module, "ENGINE_QUICK_WORK", 1)
    assert beyond._search_cap(None) == 1


def kernel_period(ring: impl.Ring, max_steps: int) -> tuple[tuple[int, ...], list, list]:
    """The kernel's (p, D, s, b) for ``ring`` and its checkpoint arrays (-7 if unwritten)."""
    u = ring.units
    m, k = u.magic()
    low_pos, low_vel = np.full_like(ring.positions, -7), np.full_like(ring.positions, -7)
    found = ring.kernels.ring_period(
        ring.positions,
        ring.velocities,
        ring.length,
        u.p,
        u.q,
        u.vq,
        m,
        k,
        max_steps,
        low_pos,
        low_vel,
    )
    return tuple(int(c) for c in found), low_pos.tolist(), low_vel.tolist()


@pytest.mark.parametrize("backend", BACKENDS)
def test_ring_period_checkpoint_by_hand(backend: str) -> None:
    """(H, 0, 1/6) at a = 1/2, v = 1 (q = 6) by hand: T x = (H, 0, 2/3), T^2 x = (H, 0, 1),
    T^3 x = (0, 1/2, H), T^4 x = (0, 1, H) = T^2 x shifted 2 sites, one particle moving one
    site over the two steps: transient 2, period 2, D = 1.  Brent's tortoise sits at steps
    0, 1, 3; the hare matches at step 5 (T^5 x = T^3 x shifted 2), lam = 2 in the window of
    power 4.  2 <= 4 / 2 fits the window before, whose tortoise T^1 x was therefore not
    periodic: b = 1, T^1 x (sites 1, 2, velocities 0, 4/6) in the checkpoint.  Within 4
    steps there is no match: (-1, 0, 0, 0)."""
    ring = impl.Ring.from_config((H, F(0), F(1, 6)), "1/2", backend=backend)
    assert kernel_period(ring, 5) == ((2, 1, 2, 1), [1, 2], [0, 4])
    assert kernel_period(ring, 4)[0] == (-1, 0, 0, 0)
    assert ring.cycle() == (2, 2, 2, 1, 2)
    assert ring.positions.tolist() == [1, 2] and ring.velocities.tolist() == [0, 1]


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_period_two_from_the_start(backend: str) -> None:
    """(H, 0, 1/2) at a = 1/2 by hand: T x = (H, 0, 1), T^2 x = (0, 1/2, H) = x shifted 2
    sites, one particle moving one site: transient 0, period 2, D = 1, velocity 1/4.
    Brent's hare matches at step 3 (T^3 x = T^1 x shifted 2; tortoise at step 1): 3 steps
    suffice, 2 do not; p = 2 does not fit the window before (2 > 2 / 2), so b = 0."""
    x = (H, F(0), F(1, 2))
    ring = impl.Ring.from_config(x, "1/2", backend=backend)
    assert spec.time_average_velocity(x, "1/2") == F(1, 4)
    assert ring.cycle() == (0, 2, 2, 1, 2)
    assert ring.time_average_velocity(max_steps=3) == F(1, 4)
    with pytest.raises(ModelError, match="^max_steps: the orbit did not repeat within 2 steps"):
        ring.time_average_velocity(max_steps=2)
    assert kernel_period(ring, 3) == ((2, 1, 2, 0), [-7, -7], [-7, -7])


@pytest.mark.parametrize("backend", BACKENDS)
def test_cycle_and_to_regime_after_a_run(backend: str) -> None:
    # 0...0... at a = 1/3: velocity 1 after 3 steps (test_cycle_by_hand); after one step
    # the transient left is 2
    x = spec.parse("0...0...", "1/3")
    ring = impl.Ring.from_config(x, "1/3", backend=backend).run(1)
    assert ring.cycle() == (2, 1, 1, 2, 2) and ring.time == 1
    assert ring.to_regime() == (2, 1, 1, 2, 2)
    assert ring.time == 3 and ring.to_config() == spec.orbit(x, "1/3", 1, 3)[-1]
    # to_regime keeps its max_steps: at a = 1/7 from rest the hare first matches at step 8
    slow = impl.Ring.from_arrays([0], [0], 1000, "1/7", 1, backend=backend)
    with pytest.raises(ModelError, match="^max_steps: the orbit did not repeat within 5 steps"):
        slow.to_regime(max_steps=5)
    assert slow.time == 0 and slow.velocities.tolist() == [0]
    assert slow.to_regime(max_steps=9) == (7, 1, 1, 1, 1) and slow.time == 7


def test_an_interrupted_run_keeps_the_chunks_done(monkeypatch: pytest.MonkeyPatch) -> None:
    """Ctrl-C in the second kernel call: the state, time and records are those after the
    first chunk, CHUNK_WORK // N steps (at least one; N = 0 counts as 1)."""
    import dataclasses
    import sys

    module = sys.modules["blank_traffic.impl.state"]
    real = module.kernels
    calls: list[int] = []

    def interrupted(backend: str = "auto"):
        chosen = real(backend)

        def run(*args):
            calls.append(args[9])
            if len(calls) == 2:
                raise KeyboardInterrupt
            chosen.run(*args)

        return dataclasses.replace(chosen, run=run)

    monkeypatch.setattr(module, "kernels", interrupted)
    cases = [
        (spec.parse("0.0...", "1/2"), 1, 1),  # 1 // 2 = 0: one step a call
        ((F(0), H, H, H, H, H), 3, 3),  # 3 // 1
        ((H, H, H), 3, 3),  # no particles: 3 // max(1, 0)
    ]
    for backend in BACKENDS:
        for x, work, chunk in cases:
            monkeypatch.setattr(module, "CHUNK_WORK", work)
            calls.clear()
            ring = impl.Ring.from_config(x, "1/2", backend=backend)
            with pytest.raises(KeyboardInterrupt):
                ring.run(10, record=True)
            assert calls == [chunk, chunk] and ring.time == chunk
            orbit = spec.orbit(x, "1/2", 1, chunk)
            assert ring.to_config() == orbit[-1]
            assert ring.jams_per_step.tolist() == [len(spec.jams(y, "ring")) for y in orbit[1:]]


@pytest.mark.parametrize("backend", BACKENDS)
def test_batch_chunks_are_whole_steps(backend: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """batch_run calls its kernel with CHUNK_WORK // (B L) steps (at least one, an int)."""
    import dataclasses

    from blank_traffic.impl import batch

    real = batch.kernels
    calls: list[int] = []

    def counting(backend: str = "auto"):
        chosen = real(backend)

        def run(*args):
            calls.append(args[6])
            chosen.batch_run(*args)

        return dataclasses.replace(chosen, batch_run=run)

    monkeypatch.setattr(batch, "kernels", counting)
    x = spec.parse("1.0.", "1/2")  # B L = 4 entries
    array, u = impl.to_batch([x], "1/2")
    for work, steps, expected in ((1, 3, [1, 1, 1]), (10, 5, [2, 2, 1])):  # 1 // 4, 10 // 4
        monkeypatch.setattr(batch, "CHUNK_WORK", work)
        calls.clear()
        out = impl.batch_run(array, u.p, u.q, u.vq, steps, backend=backend)
        assert calls == expected and all(type(c) is int for c in calls)
        assert impl.from_batch(out, u.q) == [spec.orbit(x, "1/2", 1, steps)[-1]]


def test_run_default_and_empty_window() -> None:
    from blank_traffic.impl.state import Line, Ring

    # run() without steps applies T once, as spec.step does
    x = (HOLE, F(1), HOLE, F(0))
    ring = Ring.from_arrays([1, 3], [1, 0], 4, "1/2")
    assert ring.run().time == 1
    assert ring.to_config() == spec.step(x, "1/2")
    # a window of no sites is a configuration (the spec's ()), a length below 0 is not
    assert Line.from_arrays([], [], 0, "1/2").to_config() == ()
    assert spec.step((), "1/2", boundary="line") == ()
    with pytest.raises(ModelError, match=r"^length must be a whole number >= 0, got -1$"):
        Ring.from_arrays([], [], -1, "1/2")


@pytest.mark.parametrize("backend", ["numpy", "numba"])
def test_same_velocities_other_gaps_are_other_states(backend: str) -> None:
    # . 0 . 1 at a = v = 1: T x = 0 1 . . has the same velocities (0, 1) read from the
    # first particle, with gaps (1, 3) instead of (2, 2); the orbit's regime starts at
    # T^2 x = 1 . 1 ., and T^3 x is it shifted by one site (the spec's orbit, below)
    x = spec.parse(".0.1", 1)
    orbit = spec.orbit(x, 1, 1, steps=3)
    assert orbit[1] == spec.parse("01..", 1)
    assert orbit[1] not in {orbit[0][k:] + orbit[0][:k] for k in range(4)}
    assert orbit[3] == orbit[2][-1:] + orbit[2][:-1]
    assert tuple(impl.Ring.from_config(x, 1, 1, backend=backend).cycle()) == (2, 1, 1, 2, 2)


def test_ring_codes_read_the_ring_from_each_particle() -> None:
    """Ring.codes: (gap ahead) (vq + 1) + velocity in units 1/q, one per particle; a rotated
    ring gives a cyclic shift (the period search's test of equality up to rotation)."""
    half = F(1, 2)
    ring = impl.Ring.from_config(spec.parse("01..1.", half), half, 1)
    # particles at 0, 1, 4 with velocities 0, 1, 1 (2/q with q = 2, vq = 2); gaps 1, 3, 2
    assert ring.codes().tolist() == [1 * 3 + 0, 3 * 3 + 2, 2 * 3 + 2]
    turned = impl.Ring.from_config(spec.parse("1.01..", half), half, 1)
    assert turned.codes().tolist() == [8, 3, 11]


def test_the_lazy_package_loads_each_name_once_and_lists_them() -> None:
    """impl/__init__ (PEP 562): a public name is loaded from its module on first use and
    kept; an unknown one is an AttributeError; dir() lists every public name."""
    import importlib

    assert impl.Ring is importlib.import_module("blank_traffic.impl.state").Ring
    assert impl.batch_run is importlib.import_module("blank_traffic.impl.batch").batch_run
    assert vars(impl)["Ring"] is impl.Ring  # kept after the first use
    with pytest.raises(AttributeError) as err:
        impl.no_such_name  # noqa: B018
    assert str(err.value) == "module 'blank_traffic.impl' has no attribute 'no_such_name'"
    listed = dir(impl)
    assert listed == sorted(listed) and set(impl.__all__) <= set(listed)
    assert "__getattr__" in listed  # the module's own names too
