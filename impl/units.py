"""Exact integer units for the engine: velocities as integers in units of 1/q.

Every velocity the dynamics (e:maps) produces is x_i + k a, an integer gap, or v, so with
q the least common multiple of the denominators of a, v and the initial velocities every
velocity is an integer multiple of 1/q for ever.  The engine stores ``x_i * q`` in numpy
int64; an input whose arithmetic could leave int64 is refused with a one-line ModelError.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from fractions import Fraction
from math import lcm

from blank_traffic.spec import ModelError
from blank_traffic.spec.params import whole

#: The largest value of numpy's int64.
INT64_MAX = 2**63 - 1
#: How to avoid the int64 limits on q and v q + a q.
FIX = "use a, v and velocities with smaller denominators"


def check_int64(value: int, what: str, fix: str) -> int:
    """``value`` if it fits in int64, else a one-line ModelError naming ``what`` and the fix."""
    if value > INT64_MAX:
        raise ModelError(f"{what} = {value} exceeds the int64 limit 2^63 - 1; {fix}")
    return value


@dataclass(frozen=True)
class Units:
    """a = p/q and v = vq/q; a velocity x is stored as the integer x q (exactness).

    p, q and vq are whole numbers >= 1 (an int or any numbers.Integral such as numpy.int64,
    kept as an int; the spec's ``whole`` check, so no float, text or bool), with q and
    vq + p (a velocity after acceleration, in units 1/q) within int64; anything else is a
    one-line ModelError naming the parameter, raised here, before any kernel sees it.
    """

    p: int
    q: int
    vq: int

    def __post_init__(self) -> None:
        for name in ("p", "q", "vq"):
            object.__setattr__(self, name, whole(getattr(self, name), name, least=1))
        check_int64(self.q, "q (the common denominator of a, v and the velocities)", FIX)
        check_int64(
            self.vq + self.p, "v q + a q (a velocity after acceleration, in units 1/q)", FIX
        )

    @property
    def a(self) -> Fraction:
        """The acceleration a = p/q."""
        return Fraction(self.p, self.q)

    @property
    def v(self) -> Fraction:
        """The maximal velocity v = vq/q."""
        return Fraction(self.vq, self.q)

    @property
    def dmax(self) -> int:
        """[v]: the largest distance a particle moves in one step (sigma in (e:maps))."""
        return self.vq // self.q

    def magic(self) -> tuple[int, int]:
        """(m, k) with [x / q] = (x m) >> k for every stored velocity 0 <= x <= vq, or
        (0, 0) when m vq would leave int64 (the kernels then divide).

        m = ceil(2^k / q) with 2^k > vq q: the error x (m q - 2^k) / (q 2^k) < 1/q never
        carries x / q past the next integer.
        """
        k = (self.vq * self.q).bit_length()
        m = -(-(1 << k) // self.q)
        return (m, k) if k <= 62 and self.vq * m <= INT64_MAX else (0, 0)


def denominator_lcm(values: Iterable[Fraction]) -> int:
    """The least common multiple of the denominators of ``values`` (1 for none)."""
    return lcm(1, *{value.denominator for value in values})


def make_units(a: Fraction, v: Fraction, q: int) -> Units:
    """Units for a = p/q, v = vq/q, refusing those whose velocity arithmetic leaves int64
    (checked by ``Units`` itself)."""
    check_int64(q, "q (the common denominator of a, v and the velocities)", FIX)
    p, vq = a * q, v * q
    if p.denominator != 1 or vq.denominator != 1:
        raise ModelError(f"q = {q} is not a multiple of the denominators of a = {a}, v = {v}")
    return Units(int(p), q, int(vq))


def units_for(a: Fraction, v: Fraction, velocities: Iterable[Fraction]) -> Units:
    """Units with q = lcm of the denominators of a, v and ``velocities`` (exactness)."""
    return make_units(a, v, denominator_lcm([a, v, *velocities]))


def check_gaps(span: int, units: Units, name: str = "length") -> None:
    """A gap times q, (i_+ - i - 1) q in the map A (e:maps), must fit in int64."""
    check_int64(
        span * units.q,
        f"{name} * q (a gap in units 1/q, q = {units.q})",
        f"use a shorter {name} or velocities, a and v with smaller denominators",
    )


def check_travel(reach: int, steps: int, units: Units) -> None:
    """Positions after ``steps`` more steps (each moves at most [v], sigma) must fit in int64."""
    check_int64(
        reach + steps * units.dmax,
        f"steps: a position after {steps} more steps",
        "run fewer steps, or restart from to_config() with positions near 0",
    )
