"""The paper's text notation (Section 1, Fig. 2): `.` a hole, a particle by its velocity.

Tokens: ``.`` hole, ``0`` ``1`` ... integers, ``a`` the acceleration, ``-1`` ``-a`` in
signed figures, other rationals as ``3/4``.  Text is compact (``01..1.``, one character
per site) or space-separated (``0 1 . . a``).
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

from .errors import ModelError
from .limits import check_memory
from .params import RationalLike, positive, to_fraction, whole

#: The entry of a hole (Section 1: holes are set to -1).
HOLE = Fraction(-1)

Config = tuple[Fraction, ...]
Particles = tuple[tuple[int, Fraction], ...]


#: The digits of the notation (ASCII only: "٣" or a full-width "０" is not a velocity).
DIGITS = frozenset("0123456789")


def _text(text: object) -> str:
    if not isinstance(text, str):
        raise ModelError(
            f"text must be a str in the paper's notation such as '01..1.', got "
            f"{type(text).__name__} {text!r:.40}"
        )
    return text


def tokens(text: str) -> list[str]:
    """The sites of a text in the paper's notation, one token each: whitespace-separated
    when the text has inner spaces, else one character per site (a sign with the next)."""
    if any(ch.isspace() for ch in text.strip()):
        return text.split()
    out: list[str] = []
    chars = text.strip()
    i = 0
    while i < len(chars):
        if chars[i] == "-":  # a sign belongs to the next character (a '-' at the end alone)
            out.append(chars[i : i + 2])
            i += 2
        else:
            out.append(chars[i])
            i += 1
    return out


def _velocity(token: str, a: Fraction, site: int) -> Fraction:
    negative = token.startswith("-")
    body = token[1:] if negative else token
    if body == "a":
        return -a if negative else a
    canonical = all(part == "0" or not part.startswith("0") for part in body.split("/"))
    try:
        if body and canonical and all(ch in DIGITS or ch == "/" for ch in body):
            value = to_fraction(body, f"site {site}")
            if not (negative and value == 0):  # '-0' is refused
                return -value if negative else value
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
    for site, token in enumerate(tokens(_text(text))):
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
    start = whole(origin, "origin", least=None)
    return tuple(
        (start + site, _velocity(token, acc, site))
        for site, token in enumerate(tokens(_text(text)))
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
    from .model import as_config  # model imports this module

    acc = positive(a, "a")
    return _join(["." if xi == HOLE else _token(xi, acc) for xi in as_config(x)], _sep(sep))


def _sep(sep: object) -> str | None:
    if sep is not None and not isinstance(sep, str):
        raise ModelError(f"sep must be a str such as ' ' or None, got {sep!r}")
    return sep


def render_signed(
    particles: Sequence[tuple[int, Fraction]],
    a: RationalLike,
    start: int,
    stop: int,
    sep: str | None = None,
) -> str:
    """Sites ``start..stop-1`` of a signed configuration in the paper's notation (Fig. 2)."""
    from .signed import as_particles  # signed imports this module

    acc = positive(a, "a")
    lo, hi = whole(start, "start", least=None), whole(stop, "stop", least=None)
    if hi < lo:
        raise ModelError(f"stop = {hi} is below start = {lo}; render sites start..stop-1")
    check_memory(8 * (hi - lo), f"render_signed: a row of {hi - lo} sites")
    row = ["."] * (hi - lo)
    for site, velocity in as_particles(particles):
        if lo <= site < hi:
            row[site - lo] = _token(velocity, acc)
    return _join(row, _sep(sep))
