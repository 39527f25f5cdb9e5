"""The text form of configurations in the vectors and the conformance protocol.

A configuration is one string of space-separated tokens, one per site: ``.`` a hole,
otherwise the velocity as a nonnegative rational in lowest terms (``0``, ``1``, ``3/4``).
Signed particles are ``site:velocity`` tokens (``0:1 6:-1 8:1``), sorted by site.
The empty configuration is the empty string.  These are the paper's notation with the
acceleration written out (no ``a`` token), so that a reader needs no parameter to parse.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

from blank_traffic.spec import HOLE, Config, ModelError, Particles


def rational(q: Fraction) -> str:
    """``q`` as "p" or "p/q" (str(Fraction))."""
    return str(Fraction(q))


def encode_config(x: Sequence[Fraction]) -> str:
    """The token string of a configuration."""
    return " ".join("." if xi == HOLE else rational(xi) for xi in x)


def decode_config(text: str) -> Config:
    """A configuration from its token string; ``-1`` is read as a hole too."""
    out = []
    for site, token in enumerate(text.split()):
        if token in (".", "-1"):
            out.append(HOLE)
            continue
        try:
            value = Fraction(token)
        except (ValueError, ZeroDivisionError):
            raise ModelError(f"site {site}: cannot read token {token!r}") from None
        if value < 0:
            raise ModelError(f"site {site}: negative velocity {token!r}")
        out.append(value)
    return tuple(out)


def encode_particles(particles: Particles) -> str:
    """The ``site:velocity`` string of signed particles (in the order given)."""
    return " ".join(f"{site}:{rational(x)}" for site, x in particles)


def decode_particles(text: str) -> Particles:
    """Signed particles from their ``site:velocity`` string (order kept)."""
    out = []
    for token in text.split():
        site, sep, velocity = token.partition(":")
        try:
            if not sep:
                raise ValueError
            out.append((int(site), Fraction(velocity)))
        except (ValueError, ZeroDivisionError):
            raise ModelError(f"cannot read particle {token!r}; expected site:velocity") from None
    return tuple(out)


def strip_holes(x: Config) -> Config:
    """On the line trailing holes carry no information (every other site is a hole)."""
    end = len(x)
    while end and x[end - 1] == HOLE:
        end -= 1
    return x[:end]
