"""Section 1: admissible configurations (e:adm-pos) and the dynamics T = A o sigma (e:maps).

``boundary="ring"``: the tuple is one spatial period (sites 0..L-1, period L).
``boundary="line"``: the tuple is the window of Z starting at site 0; every other site
is a hole.  On the line a step returns a tuple extended on the right just enough to
hold every particle, never shorter than its input.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from collections.abc import Set as AbstractSet
from fractions import Fraction
from itertools import islice
from math import floor

from .errors import ModelError, NotAdmissible
from .limits import MAX_MEMORY, check_memory
from .notation import HOLE, Config
from .params import RationalLike, positive, shown, to_fraction, whole

BOUNDARIES = ("ring", "line")

#: Bytes an entry of a configuration may take once read (a Fraction and its two ints).
ENTRY_BYTES = 112


def check_boundary(boundary: object) -> str:
    """``boundary`` if it is "ring" or "line" (the two readings of Z of docs/DESIGN.md)."""
    if not isinstance(boundary, str) or boundary not in BOUNDARIES:
        raise ModelError(f"boundary must be 'ring' or 'line', got {boundary!r}")
    return boundary


def entries(x: object, name: str = "x") -> tuple[object, ...]:
    """The entries of a configuration as given: any ordered iterable (tuple, list, numpy
    array, generator), refusing text, bytes, unordered collections (a set's order is
    arbitrary) and non-iterables, and one too large to hold (``limits.MAX_MEMORY``)."""
    if isinstance(x, str):
        raise ModelError(
            f"{name}: a configuration is a sequence of velocities; use parse(text, a) for text"
        )
    if isinstance(x, (bytes, bytearray, memoryview)):
        raise ModelError(f"{name}: a configuration is a sequence of velocities, not bytes")
    if isinstance(x, (AbstractSet, Mapping)):
        raise ModelError(
            f"{name}: a {type(x).__name__} has no order; pass the velocities as a tuple or list "
            "in site order"
        )
    if not isinstance(x, Iterable):
        raise ModelError(
            f"{name}: expected a sequence of velocities (hole -1), got {type(x).__name__} {x!r}"
        )
    most = MAX_MEMORY // ENTRY_BYTES
    try:
        size = len(x)  # type: ignore[arg-type]
    except TypeError:
        size = None
    try:
        if size is not None:
            check_memory(size * ENTRY_BYTES, f"{name}: a configuration of {size} sites")
            return tuple(x)
        out = tuple(islice(x, most + 1))
    except TypeError as err:  # e.g. a 0-d numpy array: iterable in type only
        raise ModelError(
            f"{name}: expected a sequence of velocities, got {x!r:.40} ({err})"
        ) from None
    check_memory(len(out) * ENTRY_BYTES, f"{name}: a configuration of over {most} sites")
    return out


def as_config(x: object) -> Config:
    """Entries as exact Fractions: -1 (a hole) or a velocity >= 0 (Section 1)."""
    config = exact_entries(x)
    for i, xi in enumerate(config):
        if xi < 0 and xi != HOLE:
            raise ModelError(f"site {i}: entry {xi} is neither a hole (-1) nor a velocity >= 0")
    return config


def exact_entries(x: object) -> Config:
    """The entries as exact Fractions, whatever their sign (admissibility judges them)."""
    return tuple(to_fraction(xi, f"site {i}") for i, xi in enumerate(entries(x)))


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


def velocity_error(site: int, velocity: Fraction, v: Fraction) -> NotAdmissible:
    """(e:adm-pos) fails at ``site``: an entry that is neither -1 nor a velocity in [0, v].
    The one wording of this error (impl's arrays and batches use it too)."""
    return NotAdmissible(
        site, f"velocity {velocity} is outside [0, v] = [0, {v}]; lower it to at most {v}"
    )


def gap_error(site: int, velocity: Fraction, nxt: int, length: int) -> NotAdmissible:
    """(e:adm-pos) i + x_i < i_+ fails at ``site``; ``nxt`` is i_+ unwrapped (a ring's first
    particle one period on), named as the site mod ``length`` where it stands.  The one
    wording of this error (impl's arrays and batches use it too)."""
    return NotAdmissible(
        site,
        f"velocity {velocity} but the next particle is at site {nxt % length}; an "
        f"admissible velocity there is < {nxt - site}",
    )


def admissibility_violation(x: Config, v: Fraction, boundary: str) -> NotAdmissible | None:
    """The error at the first site where (e:adm-pos) fails, or None."""
    for i, xi in enumerate(x):
        if xi != HOLE and not 0 <= xi <= v:
            return velocity_error(i, xi, v)
    for i, nxt in next_sites(x, boundary).items():
        if nxt is not None and not i + x[i] < nxt:
            return gap_error(i, x[i], nxt, len(x))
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
        raise found
    return config


def shift(config: Config, boundary: str) -> Config:
    """sigma (e:maps) on a configuration already read, without the admissibility check of
    ``sigma``; still refuses (NotAdmissible) when two particles would meet or pass, where
    sigma is not defined, instead of dropping one."""
    length = len(config)
    sites = particle_sites(config)
    moved = [i + floor(config[i]) for i in sites]
    ends = list(zip(sites, moved, strict=True))
    if boundary == "ring" and len(sites) > 1:
        ends.append((sites[0] + length, moved[0] + length))
    for (i, j), (_, nxt) in zip(ends, ends[1:], strict=False):
        if j >= nxt:
            raise NotAdmissible(
                i,
                f"velocity {config[i]} carries the particle to site {j}, onto or past the next "
                f"particle (there at site {nxt}); sigma needs an admissible configuration",
            )
    size = length if boundary == "ring" else max([length, *(j + 1 for j in moved)])
    out = [HOLE] * size
    for i, j in zip(sites, moved, strict=True):
        out[j % size] = config[i]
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
        raise found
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


def step_unchecked(config: Config, acc: Fraction, vmax: Fraction, boundary: str) -> Config:
    """(e:maps) T = A o sigma on a configuration already checked admissible, with a and v
    already read: the one loop body of every orbit in the spec."""
    return accelerate_unchecked(shift(config, boundary), acc, vmax, boundary)


def step(
    x: Sequence[object], a: RationalLike, v: RationalLike = 1, boundary: str = "ring"
) -> Config:
    """(e:maps) One application of T = A o sigma to an admissible configuration."""
    acc, vmax = positive(a, "a"), positive(v, "v")
    config = check_admissible(x, vmax, boundary)
    return step_unchecked(config, acc, vmax, boundary)


def state_bytes(config: Config) -> int:
    """A generous estimate of the memory one kept configuration takes (its tuple, and a
    new Fraction per particle)."""
    return 64 + 8 * len(config) + ENTRY_BYTES * len(particle_sites(config))


def orbit(
    x: Sequence[object],
    a: RationalLike,
    v: RationalLike = 1,
    steps: int = 1,
    boundary: str = "ring",
    *,
    max_memory: int | None = None,
) -> tuple[Config, ...]:
    """The configurations x, Tx, ..., T^steps x (``steps + 1`` of them).  Refused before
    the first step when keeping them all would need more than ``max_memory`` bytes
    (default ``limits.MAX_MEMORY``)."""
    count = check_steps(steps)
    check_boundary(boundary)
    acc, vmax = positive(a, "a"), positive(v, "v")
    states = [check_admissible(x, vmax, boundary)]
    check_memory(
        (count + 1) * state_bytes(states[0]),
        f"orbit: {shown(count + 1)} configurations",
        max_memory,
    )
    for _ in range(count):
        states.append(step_unchecked(states[-1], acc, vmax, boundary))
    return tuple(states)


def check_steps(steps: object, name: str = "steps") -> int:
    """A number of applications of T: a whole number >= 0 (an int, or any
    numbers.Integral such as numpy.int64), as an int."""
    return whole(steps, name)


def check_site(site: object, name: str) -> int:
    """A site of Z, e.g. an end of a segment x[n, m]: a whole number (any sign)."""
    return whole(site, name, least=None)
