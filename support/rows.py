"""Rows of a space-time diagram in the paper's notation (``spec.render``): one token a site,
jams in parentheses as in Section 2 (after (e:jam-def2)) and basins of attraction in square
brackets as in Fig. 4.  Pure text: the states, jams and basins come from the caller (the
spec); the diagrams of ``blank_traffic.diagram`` and the worked examples of
``blank_traffic.paper.examples`` both draw their rows with it."""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from functools import lru_cache
from typing import Any

from blank_traffic.spec import HOLE, Config

from blank_traffic import spec


def tokens(x: Sequence[Fraction], a: Fraction, width: int) -> list[str]:
    """The paper's notation (``spec.render``), one token a site, padded with holes to
    ``width`` sites."""
    padded = tuple(x) + (HOLE,) * (width - len(x))
    return [token(value, a) for value in padded]


@lru_cache(maxsize=4096)
def token(value: Fraction, a: Fraction) -> str:
    """One site in the paper's notation (``spec.render``), each value rendered once."""
    return spec.render((value,), a)


def marks(
    x: Config, jams: Sequence[dict[str, Any]], bracket: str | None
) -> tuple[dict[int, str], dict[int, str]]:
    """Opening and closing marks by site: ``(`` ``)`` around each jam ``{"n": n, "m": m}``
    (Section 2) and, when ``bracket`` is not None, ``[`` ``]`` around its basin from site
    ``jam["bracket"]`` (Fig. 4; None is the left tail, from site 0).  On a ring a jam may
    wrap: its ``)`` comes before its ``(`` in the row."""
    size = max(1, len(x))
    opening: dict[int, str] = {}
    closing: dict[int, str] = {}
    for jam in jams:
        n, m = jam["n"], jam["m"]
        if bracket is not None:
            first = max(0, jam["bracket"] or 0)
            opening[first] = opening.get(first, "") + "["
        opening[n % size] = opening.get(n % size, "") + "("
        closing[m % size] = ")" + ("]" if bracket is not None else "") + closing.get(m % size, "")
    return opening, closing


def join(
    row: Sequence[str], compact: bool, opening: dict[int, str], closing: dict[int, str]
) -> str:
    """One row: marks attached to their sites, compact (``01..1.``) or space-separated."""
    cells = [opening.get(i, "") + t + closing.get(i, "") for i, t in enumerate(row)]
    return ("" if compact and all(len(t) == 1 for t in row) else " ").join(cells)
