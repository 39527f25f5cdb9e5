"""Exact parameters: the acceleration a, the maximal velocity v, velocities (DESIGN.md)."""

from __future__ import annotations

from fractions import Fraction
from numbers import Rational

from .errors import ModelError

RationalLike = int | Fraction | str | float

#: A float is accepted only when it is exactly a fraction with a denominator up to this.
MAX_FLOAT_DENOMINATOR = 1024
#: Numerators and denominators are refused beyond this many digits (they could not be
#: printed in the paper's notation, and no configuration needs them).
MAX_DIGITS = 100


def to_fraction(value: object, name: str) -> Fraction:
    """``value`` as an exact Fraction; a float only when it is exactly p/q with small q."""
    q = _exact(value, name)
    if max(abs(q.numerator), q.denominator) >= 10**MAX_DIGITS:
        raise ModelError(
            f"{name}: numerator or denominator has more than {MAX_DIGITS} digits; "
            "use a smaller number"
        )
    return q


def _exact(value: object, name: str) -> Fraction:
    if isinstance(value, bool):
        raise ModelError(f"{name}: {value!r} is a bool; pass a number such as 1 or '1/2'")
    if isinstance(value, Fraction):
        return value
    if isinstance(value, (int, Rational)):
        return Fraction(int(value.numerator), int(value.denominator))
    if isinstance(value, float):
        if value != value or value in (float("inf"), float("-inf")):
            raise ModelError(f"{name}: {value!r} is not a finite number")
        exact = Fraction(value)
        if exact.denominator > MAX_FLOAT_DENOMINATOR:
            hint = Fraction(value).limit_denominator(1000)
            raise ModelError(
                f"{name}: the float {value!r} is not exactly a fraction with a small "
                f"denominator; pass the string '{hint}' instead"
            )
        return exact
    if isinstance(value, str):
        if len(value) > 2 * MAX_DIGITS + 2:
            raise ModelError(f"{name}: {value[:20]!r}... is too long to be a parameter")
        try:
            return Fraction(value.strip())
        except (ValueError, ZeroDivisionError):
            raise ModelError(
                f"{name}: cannot read {value!r} as a number; write e.g. '1/3', '2' or '0.25'"
            ) from None
    raise ModelError(f"{name}: expected a number or a string such as '1/3', got {value!r}")


def positive(value: object, name: str) -> Fraction:
    """A parameter that must be > 0 (a, v), as an exact Fraction."""
    q = to_fraction(value, name)
    if q <= 0:
        raise ModelError(f"{name} must be positive, got {q}; pass e.g. {name}=1 or {name}='1/2'")
    return q
