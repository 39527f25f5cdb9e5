"""Exact parameters: the acceleration a, the maximal velocity v, velocities (docs/DESIGN.md),
and the whole numbers the API takes (steps, horizons, sites).

Everything here is checked cheaply before any arithmetic: a string is read only when it is
short, ASCII, and its exponent (``1e5``) is small, so no Fraction with a billion digits is
ever computed.
"""

from __future__ import annotations

import re
from fractions import Fraction
from numbers import Integral, Rational

from .errors import ModelError

RationalLike = int | Fraction | str | float

#: A float is accepted only when it is exactly a fraction with a denominator up to this.
MAX_FLOAT_DENOMINATOR = 1024
#: Numerators and denominators are refused beyond this many digits (they could not be
#: printed in the paper's notation, and no configuration needs them).
MAX_DIGITS = 100

#: A number as a string: an integer, a ratio p/q, or a decimal with an optional exponent
#: (the forms Fraction reads), ASCII digits only.
_NUMBER = re.compile(
    r"[+-]?(?:[0-9]+(?:/[0-9]+)?|(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE](?P<exp>[+-]?[0-9]+))?)"
)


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
    if isinstance(value, (Integral, Rational)):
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
        return _from_text(value, name)
    raise ModelError(f"{name}: expected a number or a string such as '1/3', got {value!r}")


def _from_text(value: str, name: str) -> Fraction:
    """A short ASCII number string, refused before Fraction could compute 10^exponent."""
    if len(value) > 2 * MAX_DIGITS + 2:
        raise ModelError(f"{name}: {value[:20]!r}... is too long to be a parameter")
    text = value.strip()
    found = _NUMBER.fullmatch(text) if text.isascii() else None
    if found is None:
        raise ModelError(
            f"{name}: cannot read {value!r} as a number; write e.g. '1/3', '2' or '0.25' "
            "(ASCII digits)"
        )
    exponent = found.group("exp")
    if exponent is not None and abs(int(exponent)) > MAX_DIGITS:
        raise ModelError(
            f"{name}: the exponent of {value!r} is beyond +-{MAX_DIGITS}; use a smaller number"
        )
    try:
        return Fraction(text)
    except (ValueError, ZeroDivisionError):
        raise ModelError(
            f"{name}: cannot read {value!r} as a number; write e.g. '1/3', '2' or '0.25'"
        ) from None


def positive(value: object, name: str) -> Fraction:
    """A parameter that must be > 0 (a, v), as an exact Fraction."""
    q = to_fraction(value, name)
    if q <= 0:
        raise ModelError(f"{name} must be positive, got {q}; pass e.g. {name}=1 or {name}='1/2'")
    return q


def whole(value: object, name: str, least: int | None = 0) -> int:
    """An integer (int or any numbers.Integral, e.g. numpy.int64; not bool) >= ``least``
    (no lower bound for None), as an int; else a one-line ModelError naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, Integral):
        bound = "" if least is None else f" >= {least}"
        raise ModelError(f"{name} must be a whole number{bound}, got {shown(value)}")
    number = int(value)
    if least is not None and number < least:
        raise ModelError(f"{name} must be a whole number >= {least}, got {shown(number)}")
    return number


def shown(value: object) -> str:
    """``repr(value)`` for a message, at most 40 characters (an int of thousands of digits
    cannot even be printed: str() refuses beyond 4300)."""
    if isinstance(value, int) and value.bit_length() > 128:
        return f"an integer of about {int(value.bit_length() * 0.30103) + 1} digits"
    try:
        text = repr(value)
    except Exception:  # noqa: BLE001 - a broken __repr__ must not replace the message
        text = f"a {type(value).__name__}"
    return text if len(text) <= 40 else text[:37] + "..."
