"""impl equals spec: differential tests on admissible inputs (blank_traffic.strategies)."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from blank_traffic import impl, spec
from blank_traffic.strategies import model_inputs, ring_batches

BACKENDS = impl.available()
FAST = settings(
    max_examples=200,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)


def test_both_backends_are_here() -> None:
    """numba is a dependency: the compiled path must be tested, not silently skipped."""
    assert BACKENDS == ("numba", "numpy")


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("boundary", ["ring", "line"])
@FAST
@given(inputs=st.data())
def test_orbit_travel_jams_and_space_velocity_equal_spec(
    backend: str, boundary: str, inputs: st.DataObject
) -> None:
    x, a, v = inputs.draw(model_inputs(boundary=boundary, max_size=24))
    steps = inputs.draw(st.integers(0, 50))
    orbit = spec.orbit(x, a, v, steps, boundary)
    state = impl.state(x, a, v, boundary, backend).run(steps, record=True)
    assert state.to_config() == orbit[-1]
    assert state.time == steps
    assert state.travel.tolist() == list(spec.travel(x, a, v, steps, boundary))
    assert state.jams_per_step.tolist() == [len(spec.jams(s, boundary)) for s in orbit[1:]]
    assert state.n_jams() == len(spec.jams(orbit[-1], boundary))
    if state.n_particles:
        expected = [spec.space_average_velocity(s) for s in orbit[1:]]
        assert state.space_average_velocity_per_step() == expected
        assert state.space_average_velocity() == spec.space_average_velocity(orbit[-1])
    if steps:
        assert impl.step(x, a, v, boundary, backend=backend) == orbit[1]


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("boundary", ["ring", "line"])
@settings(FAST, max_examples=60)
@given(inputs=st.data())
def test_rational_maximal_velocities_equal_spec(
    backend: str, boundary: str, inputs: st.DataObject
) -> None:
    """Beyond the v in {1, 2, 3, 4} of the paper's numerics: v = 1/2, 3/2, 5/2, 7/3."""
    rational = (Fraction(1, 2), Fraction(3, 2), Fraction(5, 2), Fraction(7, 3))
    x, a, v = inputs.draw(model_inputs(boundary=boundary, v_values=rational))
    steps = inputs.draw(st.integers(0, 50))
    state = impl.state(x, a, v, boundary, backend).run(steps)
    assert state.to_config() == spec.orbit(x, a, v, steps, boundary)[-1]
    assert state.travel.tolist() == list(spec.travel(x, a, v, steps, boundary))


@pytest.mark.parametrize("backend", BACKENDS)
@FAST
@given(inputs=model_inputs(boundary="ring", min_size=1, max_size=12))
def test_time_average_velocity_equals_spec(
    backend: str, inputs: tuple[spec.Config, Fraction, Fraction]
) -> None:
    x, a, v = inputs
    if not any(xi >= 0 for xi in x):
        with pytest.raises(spec.ModelError, match="no particles"):
            impl.time_average_velocity(x, a, v, backend=backend)
        return
    ring = impl.Ring.from_config(x, a, v, backend=backend)
    assert ring.time_average_velocity() == spec.time_average_velocity(x, a, v)
    assert ring.to_config() == spec.check_admissible(x, v)  # the state is left as it was


@pytest.mark.parametrize("backend", BACKENDS)
@FAST
@given(batch=ring_batches(max_rings=6), steps=st.integers(0, 12))
def test_batch_equals_single_and_spec(
    backend: str, batch: tuple[list[spec.Config], Fraction, Fraction], steps: int
) -> None:
    configs, a, v = batch
    array, units = impl.to_batch(configs, a, v)
    out = impl.batch_run(array, units.p, units.q, units.vq, steps, backend=backend)
    expected = [spec.orbit(x, a, v, steps)[-1] for x in configs]
    assert impl.from_batch(out, units.q) == expected
    assert impl.from_batch(array, units.q) == [spec.check_admissible(x, v) for x in configs]
    single = impl.batch_step(array, units.p, units.q, units.vq, backend=backend)
    assert impl.from_batch(single, units.q) == [impl.step(x, a, v) for x in configs]


@FAST
@given(inputs=st.data())
def test_from_arrays_equals_from_config(inputs: st.DataObject) -> None:
    boundary = inputs.draw(st.sampled_from(["ring", "line"]))
    x, a, v = inputs.draw(model_inputs(boundary=boundary, max_size=16))
    scale = inputs.draw(st.sampled_from([1, 2, 6, 12, 27720]))
    sites = [i for i, xi in enumerate(x) if xi >= 0]
    scaled = [x[i] * scale for i in sites]
    kind = impl.Ring if boundary == "ring" else impl.Line
    if any(s.denominator != 1 for s in scaled):
        return
    built = kind.from_arrays(sites, [int(s) for s in scaled], len(x), a, v, scale)
    reference = kind.from_config(x, a, v)
    assert built.units == reference.units
    assert built.run(7).to_config() == reference.run(7).to_config()


@pytest.mark.parametrize("boundary", ["ring", "line"])
def test_numba_equals_numpy_on_large_random_states(boundary: str) -> None:
    """Beyond the spec's reach: the two kernels agree on 3000 particles over 300 steps."""
    if "numba" not in BACKENDS:
        pytest.skip("numba not installed")
    rng = np.random.default_rng(1234)
    length = 9000
    sites = np.sort(rng.choice(length, 3000, replace=False))
    states = [
        impl.Ring.from_arrays(sites, np.zeros(3000, np.int64), length, "2/7", 3, backend=b)
        if boundary == "ring"
        else impl.Line.from_arrays(sites, np.zeros(3000, np.int64), length, "2/7", 3, backend=b)
        for b in ("numba", "numpy")
    ]
    for s in states:
        s.run(300, record=True)
    fast, slow = states
    assert np.array_equal(fast.positions, slow.positions)
    assert np.array_equal(fast.velocities, slow.velocities)
    assert np.array_equal(fast.jams_per_step, slow.jams_per_step)
    assert fast.space_average_velocity_per_step() == slow.space_average_velocity_per_step()
    assert fast.travel.max() > 0


def test_numba_time_average_equals_numpy_on_a_larger_ring() -> None:
    if "numba" not in BACKENDS:
        pytest.skip("numba not installed")
    rng = np.random.default_rng(7)
    length = 600
    sites = np.sort(rng.choice(length, 200, replace=False))
    speeds = [
        impl.Ring.from_arrays(
            sites, np.zeros(200, np.int64), length, "1/3", 2, backend=b
        ).time_average_velocity()
        for b in ("numba", "numpy")
    ]
    assert speeds[0] == speeds[1]
    assert 0 < speeds[0] <= 2


def test_free_flow_on_a_ring_of_a_hundred_thousand_sites() -> None:
    """Every particle at v with room to spare: the limit is v (Section 3, free flow)."""
    length = 100_000
    ring = impl.Ring.from_arrays(np.arange(0, length, 5), np.full(length // 5, 2), length, 1, 2)
    assert ring.time_average_velocity() == 2
    ring = impl.Ring.from_arrays(
        np.arange(0, length, 2), np.zeros(length // 2, np.int64), length, 1, 1
    )
    assert ring.time_average_velocity() == 1


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("q", [1, 3, 7, 12, 2**20 + 7])
@pytest.mark.parametrize("v", [1, 2, 4])
def test_magic_division_and_plain_division_agree(backend: str, q: int, v: int) -> None:
    """The kernels' [x / q] as (x m) >> k against the kernels dividing (m = 0)."""
    units = impl.Units(1, q, v * q)
    m, k = units.magic()
    assert m > 0
    x = np.arange(0, units.vq + 1, max(1, units.vq // 5000), dtype=np.int64)
    assert np.array_equal((x * m) >> k, x // q)
    sites = np.arange(len(x)) * (v + 2)
    none = np.empty(0, np.int64)
    results = []
    for mk in ((m, k), (0, 0)):
        pos, vel = sites.copy(), x.copy()
        impl.kernels(backend).run(
            pos, vel, int(sites[-1]) + v + 2, True, 1, q, units.vq, *mk, 3, none, none
        )
        results.append((pos.tolist(), vel.tolist()))
    assert results[0] == results[1]


@FAST
@given(inputs=st.data())
def test_fast_and_spec_checked_conversions_agree(inputs: st.DataObject) -> None:
    """from_config checks Fraction/int tuples itself and other entries (here strings)
    through spec.check_admissible: both give the same state."""
    boundary = inputs.draw(st.sampled_from(["ring", "line"]))
    x, a, v = inputs.draw(model_inputs(boundary=boundary, max_size=16))
    kind = impl.Ring if boundary == "ring" else impl.Line
    fast = kind.from_config(x, a, v)
    slow = kind.from_config([str(xi) for xi in x], a, v)
    assert fast.units == slow.units and fast.length == slow.length == len(x)
    assert fast.positions.tolist() == slow.positions.tolist()
    assert fast.velocities.tolist() == slow.velocities.tolist()
    assert fast.to_config() == spec.check_admissible(x, v, boundary)
