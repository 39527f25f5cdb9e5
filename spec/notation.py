"""The paper's text notation (Section 1, Fig. 2): `.` a hole, a particle by its velocity.

Tokens: ``.`` hole, ``0`` ``1`` ... integers, ``a`` the acceleration, ``-1`` ``-a`` in
signed figures, other rationals as ``3/4``.  Text is compact (``01..1.``, one character
per site) or space-separated (``0 1 . . a``).
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

from .errors import ModelError
from .params import RationalLike, positive, to_fraction

#: The entry of a hole (Section 1: holes are set to -1).
HOLE = Fraction(-1)

Config = tuple[Fraction, ...]
Particles = tuple[tuple[int, Fraction], ...]


def _tokens(text: str) -> list[str]:
    if any(ch.isspace() for ch in text.strip()):
        return text.split()
    out: list[str] = []
    chars = text.strip()
    i = 0
    while i < len(chars):
        if chars[i] == "-" and i + 1 < len(chars):
            out.append(chars[i : i + 2])
            i += 2
        else:
            out.append(chars[i])
            i += 1
    return out


def _velocity(token: str, a: Fraction, site: int) -> Fraction:
    sign, body = (-1, token[1:]) if token.startswith("-") else (1, token)
    if body == "a":
        return sign * a
    canonical = all(part == "0" or not part.startswith("0") for part in body.split("/"))
    try:
        if body and canonical and body != "-0" and all(ch.isdigit() or ch == "/" for ch in body):
            value = sign * to_fraction(body, f"site {site}")
            if not (sign < 0 and value == 0):
                return value
    except (ValueError, ZeroDivisionError):
        pass
    raise ModelError(
        f"site {site}: cannot read token {token!r}; "
        "use '.', an integer, 'a', or a rational like '3/4'"
    )


def parse(text: str, a: RationalLike) -> Config:
    """A configuration (Section 1, nonnegative velocities, holes -1) from the paper's notation."""
    acc = positive(a, "a")
    config = []
    for site, token in enumerate(_tokens(text)):
        if token == ".":
            config.append(HOLE)
            continue
        value = _velocity(token, acc, site)
        if value < 0:
            raise ModelError(
                f"site {site}: negative velocity {token!r}; configurations have velocities >= 0 "
                "(use parse_signed for the signed dynamics of Section 1)"
            )
        config.append(value)
    return tuple(config)


def parse_signed(text: str, a: RationalLike, origin: int = 0) -> Particles:
    """Signed particles ``((site, velocity), ...)`` from a row such as Fig. 2's first line."""
    acc = positive(a, "a")
    return tuple(
        (origin + site, _velocity(token, acc, site))
        for site, token in enumerate(_tokens(text))
        if token != "."
    )


def _token(value: Fraction, a: Fraction) -> str:
    if value.denominator == 1:
        return str(value.numerator)
    if value == a:
        return "a"
    if value == -a:
        return "-a"
    return str(value)


def _join(tokens: list[str], sep: str | None) -> str:
    if sep is None:
        sep = "" if all(len(t) == 1 for t in tokens) else " "
    return sep.join(tokens)


def render(x: Sequence[Fraction], a: RationalLike, sep: str | None = None) -> str:
    """The paper's notation for a configuration: compact when every token is one character."""
    acc = positive(a, "a")
    return _join(["." if xi == HOLE else _token(Fraction(xi), acc) for xi in x], sep)


def render_signed(
    particles: Sequence[tuple[int, Fraction]],
    a: RationalLike,
    start: int,
    stop: int,
    sep: str | None = None,
) -> str:
    """Sites ``start..stop-1`` of a signed configuration in the paper's notation (Fig. 2)."""
    acc = positive(a, "a")
    row = ["."] * (stop - start)
    for site, velocity in particles:
        if start <= site < stop:
            row[site - start] = _token(Fraction(velocity), acc)
    return _join(row, sep)
