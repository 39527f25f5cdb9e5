"""impl refuses what the spec refuses, and what would overflow int64, with one-line errors."""

from __future__ import annotations

from collections.abc import Callable
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from blank_traffic import impl, spec
from blank_traffic.strategies import model_inputs

BACKENDS = impl.available()
ENTRIES = [
    Fraction(-1),
    Fraction(0),
    Fraction(1, 2),
    Fraction(1),
    Fraction(2),
    Fraction(5),
    7,
    10**30,
    Fraction(1, 10**100),  # beyond the spec's digit limit, and q would leave int64
    Fraction(1, 2**70),
]


def outcome(f: Callable[..., object], *args: object, **kwargs: object) -> object:
    """The result, or the exception's type and message."""
    try:
        return f(*args, **kwargs)
    except spec.ModelError as err:
        return type(err), str(err)


@settings(max_examples=150, deadline=None, derandomize=True)
@given(
    x=st.lists(st.sampled_from(ENTRIES), max_size=8),
    a=st.sampled_from(["1/2", "2", "0", "-1/3", "x", 0.1]),
    v=st.sampled_from([1, "3/2", 0]),
    boundary=st.sampled_from(["ring", "line", "torus"]),
)
def test_any_input_same_result_or_same_error_as_spec(
    x: list[object], a: object, v: object, boundary: str
) -> None:
    """On arbitrary, mostly inadmissible input: the same configuration or the same error."""
    expected = outcome(spec.step, x, a, v, boundary)
    for backend in BACKENDS:
        got = outcome(impl.step, x, a, v, boundary, backend=backend)
        if got != expected:  # the one allowed difference: impl refuses what leaves int64
            assert isinstance(expected, tuple) and all(isinstance(e, Fraction) for e in expected)
            assert isinstance(got, tuple) and got[0] is spec.ModelError
            assert "exceeds the int64 limit" in got[1]


@settings(max_examples=150, deadline=None, derandomize=True)
@given(
    data=st.data(),
    length=st.integers(1, 8),
    scale=st.sampled_from([1, 2, 3]),
    v=st.sampled_from([1, 2, "3/2"]),
    boundary=st.sampled_from(["ring", "line"]),
)
def test_from_arrays_same_result_or_same_error_as_spec(
    data: st.DataObject, length: int, scale: int, v: object, boundary: str
) -> None:
    """Particle arrays (sites sorted and distinct, any velocities): the configuration the
    spec reads, or the spec's own NotAdmissible (site and message)."""
    positions = sorted(data.draw(st.sets(st.integers(0, length - 1))))
    entry = st.integers(-1, 3 * scale + 1).filter(lambda x: x != -scale)  # -1 would be a hole
    velocities = data.draw(st.lists(entry, min_size=len(positions), max_size=len(positions)))
    config = [spec.HOLE] * length
    for i, x in zip(positions, velocities, strict=True):
        config[i] = Fraction(x, scale)
    expected = outcome(spec.check_admissible, config, v, boundary)
    for backend in BACKENDS:
        kind = impl.Ring if boundary == "ring" else impl.Line
        got = outcome(kind.from_arrays, positions, velocities, length, 1, v, scale, backend=backend)
        if isinstance(expected, tuple) and expected and isinstance(expected[0], type):
            assert got == expected
        else:
            assert isinstance(got, impl.Chain) and got.to_config() == expected


@settings(max_examples=150, deadline=None, derandomize=True)
@given(
    rows=st.integers(1, 4).flatmap(
        lambda length: st.lists(
            st.lists(st.integers(-1, 7), min_size=length, max_size=length), min_size=1, max_size=4
        )
    ),
    q=st.sampled_from([1, 2, 3]),
    vq=st.sampled_from([1, 2, 3, 4, 6]),
)
def test_batch_same_result_or_same_error_as_spec(rows: list[list[int]], q: int, vq: int) -> None:
    """batch_step and batch_run: the spec's step of every row, or the spec's NotAdmissible
    for the first row the spec refuses (its site and message, the row named)."""
    configs = [tuple(spec.HOLE if e == -1 else Fraction(e, q) for e in row) for row in rows]
    a, v = Fraction(1, q), Fraction(vq, q)
    first = next(
        (
            (r, outcome(spec.check_admissible, x, v, "ring"))
            for r, x in enumerate(configs)
            if not spec.is_admissible(x, v, "ring")
        ),
        None,
    )
    for backend in BACKENDS:
        for got in (
            outcome(impl.batch_step, np.array(rows), 1, q, vq, backend=backend),
            outcome(impl.batch_run, np.array(rows), 1, q, vq, np.int64(2), backend=backend),
        ):
            if first is None:
                assert isinstance(got, np.ndarray) and got.shape == np.array(rows).shape
                continue
            r, (kind, message) = first
            assert got == (kind, f"{message} (row {r} of the batch)")
    if first is None:
        once = impl.from_batch(impl.batch_step(np.array(rows), 1, q, vq), q)
        twice = impl.from_batch(impl.batch_run(np.array(rows), 1, q, vq, 2), q)
        assert once == [spec.step(x, a, v) for x in configs]
        assert twice == [spec.orbit(x, a, v, 2)[-1] for x in configs]


def one_line(err: pytest.ExceptionInfo[BaseException]) -> str:
    message = str(err.value)
    assert "\n" not in message and message
    return message


def test_a_huge_common_denominator_is_refused() -> None:
    x = (Fraction(1, 2**62), spec.HOLE, spec.HOLE)
    with pytest.raises(spec.ModelError) as err:
        impl.Ring.from_config(x, "1/3")
    assert "q (the common denominator" in one_line(err)


def test_a_ring_too_long_for_its_denominator_is_refused() -> None:
    with pytest.raises(spec.ModelError) as err:
        impl.Ring.from_arrays([0], [0], 2**60, "1/12")
    assert "length * q" in one_line(err)


def test_positions_that_would_leave_int64_are_refused() -> None:
    ring = impl.Ring.from_arrays([0, 5], [0, 0], 10, 1, 4)
    with pytest.raises(spec.ModelError) as err:
        ring.run(2**62)
    assert one_line(err).startswith("steps:")
    assert ring.time == 0 and ring.positions.tolist() == [0, 5]  # refused before running


def test_a_line_whose_gaps_would_leave_int64_is_refused() -> None:
    line = impl.Line.from_arrays([0, 1], [0, 0], 2, "1/12", 1)
    with pytest.raises(spec.ModelError) as err:
        line.run(2**61)
    assert "line span * q" in one_line(err)


def test_batch_overflow_and_bad_parameters_are_refused() -> None:
    x = np.array([[0, -1]])
    with pytest.raises(spec.ModelError) as err:
        impl.batch_step(x, 2**62, 2**62, 2**62)
    assert "v q + a q" in one_line(err)
    with pytest.raises(spec.ModelError) as err:
        impl.batch_step(x, 0, 3, 3)
    assert one_line(err).startswith("p must be")
    with pytest.raises(spec.ModelError) as err:
        impl.batch_step(np.array([0, -1]), 1, 3, 3)
    assert "(B, L)" in one_line(err)
    with pytest.raises(spec.ModelError) as err:  # 2^64 - 1 must not wrap round to -1, a hole
        impl.batch_step(np.array([[0, 2**64 - 1, 2**64 - 1]], dtype=np.uint64), 1, 2, 2)
    assert "exceeds the int64 limit" in one_line(err)


@pytest.mark.parametrize("backend", BACKENDS)
def test_inadmissible_batch_rows_are_named(backend: str) -> None:
    x = np.array([[0, -1, 0, -1], [3, 0, -1, -1]])  # row 1: velocity 1 runs into site 1
    with pytest.raises(spec.NotAdmissible) as err:
        impl.batch_step(x, 1, 3, 3, backend=backend)
    assert err.value.site == 0 and "row 1" in one_line(err)
    with pytest.raises(spec.NotAdmissible) as err:
        impl.batch_step(np.array([[0, -2]]), 1, 3, 3, backend=backend)
    assert err.value.site == 1 and "row 0" in one_line(err)


@pytest.mark.parametrize(
    ("positions", "velocities", "length", "text"),
    [
        ([0, 0], [0, 0], 4, "positions must increase"),
        ([2, 1], [0, 0], 4, "positions must increase"),
        ([0, 4], [0, 0], 4, "not a site"),
        ([0, 2], [0, 5], 4, "outside [0, v]"),
        ([0, 2], [-1, 0], 4, "outside [0, v]"),
        ([0, 1], [1, 0], 4, "next particle is at site 1"),
        ([0, 3], [0, 1], 4, "next particle is at site 0"),  # site 4 wraps to 0
        ([0.0, 1.0], [0, 0], 4, "1-D array of integers"),
        ([0, 1], [0], 4, "one velocity per particle"),
        ([[0, 1]], [[0, 0]], 4, "1-D array of integers"),
        ([0, 1], [2**64, 0], 4, "1-D array of integers within int64"),
    ],
)
def test_from_arrays_refuses_inadmissible_arrays(
    positions: list[object], velocities: list[object], length: int, text: str
) -> None:
    with pytest.raises(spec.ModelError) as err:
        impl.Ring.from_arrays(positions, velocities, length, "1/2", 1)
    assert text in one_line(err)


def test_from_arrays_refuses_a_scale_beyond_int64() -> None:
    with pytest.raises(spec.ModelError) as err:
        impl.Ring.from_arrays([0], [0], 4, "1/2", 1, scale=2**70)
    assert one_line(err).startswith("scale = ")


def test_from_arrays_on_the_line_lets_the_last_particle_run() -> None:
    line = impl.Line.from_arrays([0, 3], [0, 2], 4, "1/2", 1, scale=2)
    x = (Fraction(0), spec.HOLE, spec.HOLE, Fraction(1))
    assert line.to_config() == x
    assert line.run(3).to_config() == spec.orbit(x, "1/2", 1, 3, "line")[-1]
    assert line.length == 7


@pytest.mark.parametrize("backend", BACKENDS)
def test_division_fallback_for_denominators_too_large_for_the_multiply(backend: str) -> None:
    """a = 1/2^40: q v q leaves int64, so the kernels divide; still equal to the spec."""
    a = Fraction(1, 2**40)
    x = (Fraction(1), spec.HOLE, spec.HOLE, Fraction(1, 3), spec.HOLE, Fraction(0))
    ring = impl.Ring.from_config(x, a, 1, backend=backend)
    assert ring.units.magic() == (0, 0)
    assert ring.run(20).to_config() == spec.orbit(x, a, 1, 20)[-1]


def test_unknown_backend_and_search_limit() -> None:
    with pytest.raises(spec.ModelError) as err:
        impl.step((Fraction(0),), 1, backend="cuda")
    assert "backend must be one of" in one_line(err)
    ring = impl.Ring.from_arrays([0], [0], 1000, "1/7", 1)
    with pytest.raises(spec.ModelError) as err:
        ring.time_average_velocity(max_steps=5)  # 7 steps to reach velocity 1 at a = 1/7
    assert one_line(err).startswith("max_steps:")
    assert ring.time_average_velocity() == 1


@settings(max_examples=30, deadline=None, derandomize=True)
@given(inputs=model_inputs(boundary="ring", min_size=1, max_size=10), steps=st.integers(0, 20))
def test_time_average_after_running_and_copies_are_independent(
    inputs: tuple[spec.Config, Fraction, Fraction], steps: int
) -> None:
    x, a, v = inputs
    ring = impl.Ring.from_config(x, a, v)
    twin = ring.copy().run(steps)
    assert ring.to_config() == spec.check_admissible(x, v) and ring.time == 0
    assert twin.to_config() == spec.orbit(x, a, v, steps)[-1]
    if twin.n_particles:
        assert twin.time_average_velocity() == spec.time_average_velocity(twin.to_config(), a, v)


def test_time_average_velocity_needs_a_positive_step_budget() -> None:
    ring = impl.Ring.from_config(spec.parse("0.", "1/2"), "1/2")
    with pytest.raises(spec.ModelError) as err:
        ring.time_average_velocity(max_steps=0)
    assert "max_steps must be a whole number >= 1" in one_line(err)
    assert ring.time_average_velocity(max_steps=10) == spec.time_average_velocity(
        spec.parse("0.", "1/2"), "1/2"
    )
