"""The public strategies generate what they promise (blank_traffic.strategies)."""

from __future__ import annotations

from fractions import Fraction

from hypothesis import find, given, settings

from blank_traffic import spec, strategies
from blank_traffic.strategies import (
    accelerations,
    admissible_configs,
    model_inputs,
    ring_batches,
)

SOME = settings(max_examples=80, deadline=None, derandomize=True)


def test_all_is_explicit_and_complete() -> None:
    public = {
        n for n in dir(strategies) if not n.startswith("_") and callable(getattr(strategies, n))
    }
    assert set(strategies.__all__) <= public
    assert {"model_inputs", "admissible_configs", "accelerations", "ring_batches"} <= set(
        strategies.__all__
    )


def test_the_public_module_is_the_support_floors() -> None:
    """blank_traffic.strategies re-exports blank_traffic.support.strategies (the search's
    random engine takes them from the floor): the same objects, every public name."""
    from blank_traffic.support import strategies as floor

    assert strategies.__all__ == floor.__all__
    assert all(getattr(strategies, n) is getattr(floor, n) for n in floor.__all__)


@SOME
@given(inputs=model_inputs(boundary="ring"))
def test_ring_inputs_are_admissible(inputs: tuple[spec.Config, Fraction, Fraction]) -> None:
    x, a, v = inputs
    assert spec.is_admissible(x, v, "ring")
    assert 0 < a <= 3 and a.denominator <= 12 and v in (1, 2, 3, 4)


@SOME
@given(inputs=model_inputs(boundary="line"))
def test_line_inputs_are_admissible(inputs: tuple[spec.Config, Fraction, Fraction]) -> None:
    x, a, v = inputs
    assert spec.is_admissible(x, v, "line")


@SOME
@given(batch=ring_batches())
def test_batches_are_admissible_rings_of_one_length(
    batch: tuple[list[spec.Config], Fraction, Fraction],
) -> None:
    rings, a, v = batch
    assert len({len(x) for x in rings}) == 1
    assert all(spec.is_admissible(x, v, "ring") for x in rings)


def test_the_strategies_reach_the_edge_cases() -> None:
    """a > 1, a denominator 12, a velocity at the cap, a full ring, a fractional velocity
    that is no multiple of a: each is generated."""
    quiet = settings(database=None, derandomize=True, max_examples=2000)
    assert find(accelerations(), lambda a: a > 1, settings=quiet) > 1
    assert find(accelerations(), lambda a: a.denominator == 12, settings=quiet).denominator == 12
    third, one = Fraction(1, 3), Fraction(1)
    full = find(
        admissible_configs(third, one, min_size=3), lambda x: spec.HOLE not in x, settings=quiet
    )
    assert spec.HOLE not in full
    odd = find(
        admissible_configs(third, one),
        lambda x: any(xi >= 0 and (xi / third).denominator != 1 for xi in x),
        settings=quiet,
    )
    assert any(xi >= 0 and (xi / third).denominator != 1 for xi in odd)
    capped = find(
        admissible_configs(third, Fraction(2), "line"), lambda x: Fraction(2) in x, settings=quiet
    )
    assert Fraction(2) in capped
