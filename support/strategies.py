"""Hypothesis strategies for admissible inputs of the model (Section 1, (e:adm-pos)); public as
``blank_traffic.strategies``.

Public, so that other implementations can be tested against ours::

    from hypothesis import given
    from blank_traffic import spec
    from blank_traffic.strategies import model_inputs

    @given(model_inputs(boundary="ring"))
    def test_mine(inputs):
        x, a, v = inputs
        assert my_step(x, a, v) == spec.step(x, a, v)

Configurations are the spec's: tuples of Fractions, a hole is ``Fraction(-1)``.  The default
maximal velocities are 1, 2, 3, 4; pass ``v_values`` for rational ones (e.g. 3/2).
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from math import floor
from numbers import Integral

from blank_traffic.spec import HOLE, Config, ModelError
from blank_traffic.spec.model import check_boundary
from blank_traffic.spec.params import shown, to_fraction
from hypothesis import strategies as st
from hypothesis.errors import InvalidArgument

__all__ = [
    "InvalidStrategyArgument",
    "accelerations",
    "admissible_configs",
    "max_velocities",
    "model_inputs",
    "rationals",
    "ring_batches",
    "velocities",
]

#: The velocities v of the paper's numerics and of the differential tests.
MAX_VELOCITIES = (1, 2, 3, 4)
#: Largest denominator and configuration size a strategy is asked for (beyond, drawing
#: takes longer than Hypothesis's health checks allow).
MAX_DENOMINATOR = 10**6
MAX_SIZE = 10**4


class InvalidStrategyArgument(InvalidArgument, ModelError):
    """A bad argument of a strategy, refused when the strategy is made: Hypothesis's
    convention (``InvalidArgument``) and the project's (``ModelError``) at once."""


def _whole(value: object, name: str, least: int, most: int | None = None) -> int:
    if isinstance(value, bool) or not isinstance(value, Integral):
        raise InvalidStrategyArgument(
            f"{name} must be a whole number >= {least}, got {shown(value)}"
        )
    number = int(value)
    if number < least or (most is not None and number > most):
        bound = f" >= {least}" if most is None else f" from {least} to {most}"
        raise InvalidStrategyArgument(f"{name} must be a whole number{bound}, got {number}")
    return number


def _rational(value: object, name: str, strict: bool = False) -> Fraction:
    """A rational >= 0 (> 0 when ``strict``) read by the spec's rules."""
    try:
        number = to_fraction(value, name)
    except ModelError as err:
        raise InvalidStrategyArgument(str(err)) from None
    if number < 0 or (strict and number == 0):
        raise InvalidStrategyArgument(
            f"{name} must be a rational {'> 0' if strict else '>= 0'}, got {number}; e.g. 1/2 or 3"
        )
    return number


def _boundary(boundary: object) -> str:
    try:
        return check_boundary(boundary)
    except ModelError as err:
        raise InvalidStrategyArgument(str(err)) from None


def _sizes(min_size: object, max_size: object) -> tuple[int, int]:
    low = _whole(min_size, "min_size", 0, MAX_SIZE)
    high = _whole(max_size, "max_size", 0, MAX_SIZE)
    if low > high:
        raise InvalidStrategyArgument(
            f"min_size {low} > max_size {high}; give min_size <= max_size"
        )
    return low, high


def rationals(
    max_value: Fraction | int, max_denominator: int = 12, positive: bool = False
) -> st.SearchStrategy[Fraction]:
    """Fractions n/d with 1 <= d <= ``max_denominator`` in [0, max_value], or in
    (0, max_value] when ``positive`` (then max_value >= 1/max_denominator is needed).
    Bad arguments: ``InvalidStrategyArgument`` (an ``InvalidArgument``) with the fix."""
    top = _rational(max_value, "max_value")
    max_denominator = _whole(max_denominator, "max_denominator", 1, MAX_DENOMINATOR)
    if not isinstance(positive, bool):
        raise InvalidStrategyArgument(f"positive must be True or False, got {shown(positive)}")
    least = 1 if positive else 0
    if top * max_denominator < least:
        raise InvalidStrategyArgument(
            f"no rational n/d > 0 with d <= {max_denominator} lies in (0, {top}]; give "
            f"max_value >= 1/{max_denominator} or a larger max_denominator"
        )

    @st.composite
    def build(draw: st.DrawFn) -> Fraction:
        d = draw(st.integers(max(1, -(-least // top)) if positive else 1, max_denominator))
        n = draw(st.integers(least, floor(top * d)))
        return Fraction(n, d)

    return build()


def accelerations(max_value: int = 3, max_denominator: int = 12) -> st.SearchStrategy[Fraction]:
    """The acceleration a > 0 (e:maps): rationals up to ``max_value`` (a > 1 included) with
    denominators up to ``max_denominator``, and the paper's favourites 1/2, 1/3, 1."""
    _rational(max_value, "max_value", strict=True)
    return st.one_of(
        st.sampled_from([Fraction(1, 2), Fraction(1, 3), Fraction(1)]),
        rationals(max_value, max_denominator, positive=True),
    )


def max_velocities(
    values: Sequence[int | Fraction] = MAX_VELOCITIES,
) -> st.SearchStrategy[Fraction]:
    """The maximal velocity v, one of ``values`` (default 1, 2, 3, 4), each > 0."""
    if isinstance(values, (str, bytes)) or not isinstance(values, Sequence) or not values:
        raise InvalidStrategyArgument(
            f"values must be a nonempty sequence of velocities v > 0, got {shown(values)}"
        )
    return st.sampled_from([_rational(value, "a value of v", strict=True) for value in values])


def velocities(
    a: Fraction, v: Fraction, room: int | None, max_denominator: int = 12
) -> st.SearchStrategy[Fraction]:
    """An admissible velocity x of a particle whose next particle is ``room`` sites ahead
    (None: no next particle): 0 <= x <= v and x < room (e:adm-pos).  Draws 0, multiples
    of a, the largest value allowed, and other rationals with small denominators."""
    a, v = _rational(a, "a", strict=True), _rational(v, "v", strict=True)
    if room is not None:
        room = _whole(room, "room", 1)
    top = v if room is None else min(v, Fraction(room))
    strict = room is not None and room <= v

    def admissible(x: Fraction) -> Fraction:
        return Fraction(room - 1) if strict and room is not None and x >= room else x

    return st.one_of(
        st.just(Fraction(0)),
        st.integers(0, floor(top / a)).map(lambda k: k * a),
        st.just(top),
        rationals(top, max_denominator),
    ).map(admissible)


def admissible_configs(
    a: Fraction,
    v: Fraction,
    boundary: str = "ring",
    min_size: int = 0,
    max_size: int = 20,
    max_denominator: int = 12,
) -> st.SearchStrategy[Config]:
    """An admissible configuration (e:adm-pos) for ``boundary`` "ring" or "line" of
    ``min_size``..``max_size`` sites; the density varies from empty to full.  A boundary
    other than "ring" or "line" is refused here, when the strategy is made."""
    a, v = _rational(a, "a", strict=True), _rational(v, "v", strict=True)
    boundary = _boundary(boundary)
    min_size, max_size = _sizes(min_size, max_size)
    max_denominator = _whole(max_denominator, "max_denominator", 1, MAX_DENOMINATOR)
    return _admissible_configs(a, v, boundary, min_size, max_size, max_denominator)


@st.composite
def _admissible_configs(
    draw: st.DrawFn,
    a: Fraction,
    v: Fraction,
    boundary: str = "ring",
    min_size: int = 0,
    max_size: int = 20,
    max_denominator: int = 12,
) -> Config:
    """An admissible configuration (e:adm-pos) for ``boundary`` "ring" or "line" of
    ``min_size``..``max_size`` sites; the density varies from empty to full."""
    size = draw(st.integers(min_size, max_size))
    fill = draw(st.integers(0, 10))
    occupied = [draw(st.integers(0, 9)) < fill for _ in range(size)]
    sites = [i for i, here in enumerate(occupied) if here]
    config = [HOLE] * size
    for n, i in enumerate(sites):
        if n + 1 < len(sites):
            room: int | None = sites[n + 1] - i
        else:
            room = sites[0] + size - i if boundary == "ring" else None
        config[i] = draw(velocities(a, v, room, max_denominator))
    return tuple(config)


def model_inputs(
    boundary: str = "ring",
    min_size: int = 0,
    max_size: int = 20,
    max_denominator: int = 12,
    v_values: Sequence[int | Fraction] = MAX_VELOCITIES,
) -> st.SearchStrategy[tuple[Config, Fraction, Fraction]]:
    """(x, a, v): a random acceleration (a > 1 included, denominators up to
    ``max_denominator``), v from ``v_values`` and an admissible x for them.  A boundary
    other than "ring" or "line" is refused here, when the strategy is made."""
    boundary = _boundary(boundary)
    min_size, max_size = _sizes(min_size, max_size)
    max_denominator = _whole(max_denominator, "max_denominator", 1, MAX_DENOMINATOR)
    max_velocities(v_values)  # checks them
    return _model_inputs(boundary, min_size, max_size, max_denominator, v_values)


@st.composite
def _model_inputs(
    draw: st.DrawFn,
    boundary: str = "ring",
    min_size: int = 0,
    max_size: int = 20,
    max_denominator: int = 12,
    v_values: Sequence[int | Fraction] = MAX_VELOCITIES,
) -> tuple[Config, Fraction, Fraction]:
    """(x, a, v): a random acceleration (a > 1 included, denominators up to
    ``max_denominator``), v from ``v_values`` and an admissible x for them."""
    a = draw(accelerations(max_denominator=max_denominator))
    v = draw(max_velocities(v_values))
    x = draw(admissible_configs(a, v, boundary, min_size, max_size, max_denominator))
    return x, a, v


def ring_batches(
    min_rings: int = 1,
    max_rings: int = 8,
    min_size: int = 1,
    max_size: int = 16,
    max_denominator: int = 12,
) -> st.SearchStrategy[tuple[list[Config], Fraction, Fraction]]:
    """(configs, a, v): ``min_rings``..``max_rings`` admissible rings of one length;
    arguments checked when the strategy is made."""
    low = _whole(min_rings, "min_rings", 1, MAX_SIZE)
    high = _whole(max_rings, "max_rings", 1, MAX_SIZE)
    if low > high:
        raise InvalidStrategyArgument(f"min_rings {low} > max_rings {high}; give min <= max")
    sizes = _sizes(min_size, max_size)
    if sizes[0] < 1:
        raise InvalidStrategyArgument("min_size must be >= 1 for a batch of rings, got 0")
    denominator = _whole(max_denominator, "max_denominator", 1, MAX_DENOMINATOR)
    return _ring_batches(low, high, *sizes, denominator)


@st.composite
def _ring_batches(
    draw: st.DrawFn,
    min_rings: int = 1,
    max_rings: int = 8,
    min_size: int = 1,
    max_size: int = 16,
    max_denominator: int = 12,
) -> tuple[list[Config], Fraction, Fraction]:
    """(configs, a, v): ``min_rings``..``max_rings`` admissible rings of one length."""
    a = draw(accelerations(max_denominator=max_denominator))
    v = draw(max_velocities())
    size = draw(st.integers(min_size, max_size))
    count = draw(st.integers(min_rings, max_rings))
    ring = admissible_configs(a, v, "ring", size, size, max_denominator)
    return [draw(ring) for _ in range(count)], a, v
