"""Section 1, signed velocities: admissibility (e:adm) and the rules (e:dyn-adm1)-(e:adm-cor2).

A configuration is a tuple of ``(site, velocity)`` pairs sorted by site, over all of Z.
Two readings of the rules (docs/ERRATA.md, E1-E3):

``"literal"``  the rules exactly as printed: the integer part is the floor the text
               defines, (e:adm-cor1) is applied only to particles i where (e:adm) fails
               at site i, i.e. for the pair (i, i_+),
               and (e:adm-cor2) is x_i -> max{x_i, i - (i-1)_- - 1 - max{0, x_{(i-1)_-}}}.
``"figure"``   the reading under which Fig. 2 is reproduced exactly: the integer part
               truncates towards zero, (e:adm-cor1) is applied to every particle (as the
               map A does), and the bound of (e:adm-cor2) carries a minus sign.

In both, each rule is applied simultaneously to all particles (the footnote), the rules
one after the other in the order printed.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from math import floor, trunc

from .errors import ModelError, NotAdmissible
from .model import entries
from .notation import Particles
from .params import RationalLike, positive, to_fraction, whole


@dataclass(frozen=True)
class Rules:
    """One reading of (e:dyn-adm1)-(e:adm-cor2), as three independent choices."""

    truncate: bool  # [z] rounds towards zero (else the floor of the text)
    correct_always: bool  # (e:adm-cor1) at every particle (else only where (e:adm) fails)
    negate_cor2: bool  # (e:adm-cor2) bounds x_i below by minus the room (else as printed)


RULES = {
    "literal": Rules(truncate=False, correct_always=False, negate_cor2=False),
    "figure": Rules(truncate=True, correct_always=True, negate_cor2=True),
}
READINGS = tuple(RULES)


def as_particles(particles: Sequence[Sequence[object]]) -> Particles:
    """Validate the representation: (int site, rational velocity) pairs."""
    out = []
    for k, pair in enumerate(entries(particles, "particles")):
        if isinstance(pair, (str, bytes)) or not isinstance(pair, Sequence) or len(pair) != 2:
            raise ModelError(f"particle {k}: expected a (site, velocity) pair, got {pair!r}")
        site = whole(pair[0], f"particle {k}: site", least=None)
        out.append((site, to_fraction(pair[1], f"site {site} velocity")))
    return tuple(out)


def rules_of(reading: object) -> Rules:
    """The Rules of ``reading``: a name in READINGS, or Rules for a variant."""
    if isinstance(reading, Rules):
        return reading
    if isinstance(reading, str) and reading in RULES:
        return RULES[reading]
    raise ModelError(f"reading must be 'literal' or 'figure' (or a spec.Rules), got {reading!r}")


def pair_admissible(left: tuple[int, Fraction], right: tuple[int, Fraction]) -> bool:
    """(e:adm) for one pair i_- < i_+ of neighbours: i_+ - i_- > max{0, x_-, -x_+, x_- - x_+}."""
    (i, xl), (j, xr) = left, right
    return j - i > max(Fraction(0), xl, -xr, xl - xr)


def signed_violation(particles: Particles, v: Fraction) -> tuple[int, str] | None:
    """The first (site, reason) where |x_i| <= v or (e:adm) fails, or None."""
    for site, velocity in particles:
        if abs(velocity) > v:
            return site, f"|velocity| = {abs(velocity)} exceeds v = {v}; lower it to at most {v}"
    for left, right in zip(particles, particles[1:], strict=False):
        if right[0] <= left[0]:
            return right[0], f"sites must increase strictly, but site {right[0]} follows {left[0]}"
        if not pair_admissible(left, right):
            return left[0], (
                f"velocity {left[1]} and the next particle at site {right[0]} with velocity "
                f"{right[1]} violate (e:adm); the pair would collide"
            )
    return None


def signed_admissible(particles: Sequence[Sequence[object]], v: RationalLike = 1) -> bool:
    """(e:adm) for every i in Z, and |x_i| <= v."""
    return signed_violation(as_particles(particles), positive(v, "v")) is None


def integer_part(z: Fraction, rules: Rules) -> int:
    """[z]: the floor max{n : n <= z} the text defines, or truncation towards zero."""
    return trunc(z) if rules.truncate else floor(z)


def signed_step(
    particles: Sequence[Sequence[object]],
    a: RationalLike,
    v: RationalLike = 1,
    reading: str | Rules = "figure",
) -> Particles:
    """(e:dyn-adm1)-(e:adm-cor2): one step of the signed dynamics on Z, under ``reading``
    (a name in READINGS, or Rules for a variant).

    The input must be admissible (e:adm).  The result is returned in particle order; under
    the literal reading it may be inadmissible, even with two particles on one site
    (docs/ERRATA.md), and is returned as the rules produce it.
    """
    rules = rules_of(reading)
    acc, vmax = positive(a, "a"), positive(v, "v")
    state = as_particles(particles)
    found = signed_violation(state, vmax)
    if found is not None:
        raise NotAdmissible(*found)
    sites = [i + integer_part(x, rules) for i, x in state]  # (e:dyn-adm1)
    vel = [min(x + acc, vmax) for _, x in state]  # (e:dyn-adm2)
    vel = correct_forward(sites, vel, rules)  # (e:adm-cor1)
    vel = correct_backward(sites, vel, rules)  # (e:adm-cor2)
    return tuple(zip(sites, vel, strict=True))


def correct_forward(sites: list[int], vel: list[Fraction], rules: Rules) -> list[Fraction]:
    """(e:adm-cor1) x_i -> min{x_i, i_+ - i_- - 1}, with i_- = i at a particle."""
    out = list(vel)
    for k in range(len(sites) - 1):
        pair_ok = pair_admissible((sites[k], vel[k]), (sites[k + 1], vel[k + 1]))
        if rules.correct_always or not pair_ok:
            out[k] = min(vel[k], Fraction(sites[k + 1] - sites[k] - 1))
    return out


def correct_backward(sites: list[int], vel: list[Fraction], rules: Rules) -> list[Fraction]:
    """(e:adm-cor2) for negative x_i: the room behind i, i - (i-1)_- - 1 - max{0, x_{(i-1)_-}}."""
    out = list(vel)
    for k in range(1, len(sites)):
        if vel[k] < 0:
            room = sites[k] - sites[k - 1] - 1 - max(Fraction(0), vel[k - 1])
            out[k] = max(vel[k], -room if rules.negate_cor2 else room)
    return out
