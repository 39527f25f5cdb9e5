"""Counterexamples in the form the JSON report and the spec read (see proofs/replay.py)."""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from typing import TYPE_CHECKING

from blank_traffic.spec import HOLE, Config, render

if TYPE_CHECKING:  # verdicts imports z3; the type alone is needed here
    from .verdicts import Counterexample


def line_config(particles: Sequence[tuple[int, Fraction]], width: int = 0) -> Config:
    """The line window from site 0 holding ``particles`` (sites >= 0), holes elsewhere."""
    size = max([width, *(i + 1 for i, _ in particles)])
    out = [HOLE] * size
    for i, x in particles:
        out[i] = x
    return tuple(out)


def line_example(
    x: Config, a: Fraction, v: int, jam: tuple[int, int] | None = None, steps: int | None = None
) -> Counterexample:
    """A counterexample on the line: ``x`` in the paper's notation, a, v, and the jam or
    the number of steps the claim is about."""
    cx: Counterexample = {
        "config": render(x, a, sep=" "),
        "a": str(a),
        "v": str(v),
        "boundary": "line",
    }
    if jam is not None:
        cx["jam"] = [jam[0], jam[1]]
    if steps is not None:
        cx["steps"] = steps
    return cx


def signed_example(
    particles: Sequence[tuple[int, Fraction]], a: Fraction, v: int
) -> Counterexample:
    """A counterexample of the signed dynamics: ``[site, velocity]`` pairs, a, v."""
    return {
        "config": [[i, str(x)] for i, x in particles],
        "a": str(a),
        "v": str(v),
        "boundary": "line",
    }
