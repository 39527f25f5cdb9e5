"""Section 1: admissible configurations (e:adm-pos) and the dynamics T = A o sigma (e:maps).

``boundary="ring"``: the tuple is one spatial period (sites 0..L-1, period L).
``boundary="line"``: the tuple is the window of Z starting at site 0; every other site
is a hole.  On the line a step returns a tuple extended on the right just enough to
hold every particle, never shorter than its input.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from math import floor

from .errors import ModelError, NotAdmissible
from .notation import HOLE, Config
from .params import RationalLike, positive, to_fraction

BOUNDARIES = ("ring", "line")


def check_boundary(boundary: str) -> str:
    """``boundary`` if it is "ring" or "line" (the two readings of Z of DESIGN.md)."""
    if boundary not in BOUNDARIES:
        raise ModelError(f"boundary must be 'ring' or 'line', got {boundary!r}")
    return boundary


def as_config(x: Sequence[object]) -> Config:
    """Entries as exact Fractions: -1 (a hole) or a velocity >= 0 (Section 1)."""
    config = exact_entries(x)
    for i, xi in enumerate(config):
        if xi < 0 and xi != HOLE:
            raise ModelError(f"site {i}: entry {xi} is neither a hole (-1) nor a velocity >= 0")
    return config


def exact_entries(x: Sequence[object]) -> Config:
    """The entries as exact Fractions, whatever their sign (admissibility judges them)."""
    if isinstance(x, str):
        raise ModelError("a configuration is a sequence of velocities; use parse(text, a) for text")
    return tuple(to_fraction(xi, f"site {i}") for i, xi in enumerate(x))


def particle_sites(x: Config) -> list[int]:
    """The sites i with x_i >= 0, in increasing order."""
    return [i for i, xi in enumerate(x) if xi >= 0]


def next_sites(x: Config, boundary: str) -> dict[int, int | None]:
    """For each particle site i, i_+ (e:adm): the next particle's site, unwrapped on a ring.

    On the line the last particle has none (None); on a ring a lone particle is its own
    successor one period on.
    """
    sites = particle_sites(x)
    succ: dict[int, int | None] = {}
    for k, i in enumerate(sites):
        if k + 1 < len(sites):
            succ[i] = sites[k + 1]
        else:
            succ[i] = sites[0] + len(x) if boundary == "ring" else None
    return succ


def admissibility_violation(x: Config, v: Fraction, boundary: str) -> tuple[int, str] | None:
    """The first site where (e:adm-pos) fails, with the reason, or None."""
    for i, xi in enumerate(x):
        if xi != HOLE and not 0 <= xi <= v:
            return i, f"velocity {xi} is outside [0, v] = [0, {v}]; lower it to at most {v}"
    for i, nxt in next_sites(x, boundary).items():
        if nxt is not None and not i + x[i] < nxt:
            return i, (
                f"velocity {x[i]} but the next particle is at site {nxt % len(x)}; an "
                f"admissible velocity there is < {nxt - i}"
            )
    return None


def is_admissible(x: Sequence[object], v: RationalLike = 1, boundary: str = "ring") -> bool:
    """(e:adm-pos): i_- + x_{i_-} < i_+ for every i, and x_i in [0, v] or -1."""
    check_boundary(boundary)
    return admissibility_violation(exact_entries(x), positive(v, "v"), boundary) is None


def check_admissible(x: Sequence[object], v: RationalLike = 1, boundary: str = "ring") -> Config:
    """(e:adm-pos), raising NotAdmissible that names the first offending site."""
    check_boundary(boundary)
    config = exact_entries(x)
    found = admissibility_violation(config, positive(v, "v"), boundary)
    if found is not None:
        raise NotAdmissible(*found)
    return config


def shift(config: Config, boundary: str) -> Config:
    """sigma on an admissible configuration, unchecked (see ``sigma``)."""
    length = len(config)
    moved = {i + floor(xi): xi for i, xi in enumerate(config) if xi >= 0}
    size = length if boundary == "ring" else max([length, *(j + 1 for j in moved)])
    out = [HOLE] * size
    for j, xj in moved.items():
        out[j % size] = xj
    return tuple(out)


def sigma(x: Sequence[object], boundary: str = "ring") -> Config:
    """(e:maps) The shift map sigma: (sigma x)_i = x_{i_-} if i_- + [x_{i_-}] = i, else -1.

    Defined on admissible configurations (checked with v the largest velocity present),
    where no two particles meet.
    """
    check_boundary(boundary)
    config = as_config(x)
    vmax = max([Fraction(1), *(xi for xi in config if xi >= 0)])
    found = admissibility_violation(config, vmax, boundary)
    if found is not None:
        raise NotAdmissible(*found)
    return shift(config, boundary)


def accelerate_unchecked(config: Config, acc: Fraction, vmax: Fraction, boundary: str) -> Config:
    """The map A on validated input (see ``accelerate``)."""
    out = list(config)
    for i, nxt in next_sites(config, boundary).items():
        room = vmax if nxt is None else Fraction(nxt - i - 1)
        out[i] = min(config[i] + acc, room, vmax)
    return tuple(out)


def accelerate(
    x: Sequence[object], a: RationalLike, v: RationalLike = 1, boundary: str = "ring"
) -> Config:
    """(e:maps) The map A: x_i -> min{x_i + a, i_+ - i - 1, v} at particles, holes stay -1."""
    check_boundary(boundary)
    return accelerate_unchecked(as_config(x), positive(a, "a"), positive(v, "v"), boundary)


def step(
    x: Sequence[object], a: RationalLike, v: RationalLike = 1, boundary: str = "ring"
) -> Config:
    """(e:maps) One application of T = A o sigma to an admissible configuration."""
    acc, vmax = positive(a, "a"), positive(v, "v")
    config = check_admissible(x, vmax, boundary)
    return accelerate_unchecked(shift(config, boundary), acc, vmax, boundary)


def orbit(
    x: Sequence[object],
    a: RationalLike,
    v: RationalLike = 1,
    steps: int = 1,
    boundary: str = "ring",
) -> tuple[Config, ...]:
    """The configurations x, Tx, ..., T^steps x (``steps + 1`` of them)."""
    check_steps(steps)
    acc, vmax = positive(a, "a"), positive(v, "v")
    states = [check_admissible(x, vmax, boundary)]
    for _ in range(steps):
        states.append(accelerate_unchecked(shift(states[-1], boundary), acc, vmax, boundary))
    return tuple(states)


def check_steps(steps: object, name: str = "steps") -> int:
    """A number of applications of T: a whole number >= 0."""
    if isinstance(steps, bool) or not isinstance(steps, int) or steps < 0:
        raise ModelError(f"{name} must be a whole number >= 0, got {steps!r}")
    return steps
