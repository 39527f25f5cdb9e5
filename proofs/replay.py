"""Counterexamples as the spec reads them, and their replay through the spec.

A counterexample is a JSON object: ``config`` (the paper's notation, tokens separated by
spaces; for the signed dynamics a list of ``[site, velocity]`` pairs, velocities as strings
such as "-1/2"), ``a`` and ``v`` (strings), ``boundary``, and ``jam`` (``[n, m]``) where the
claim is about a jam; ``steps`` where the claim is about the orbit up to a time.
``replay(check_id, counterexample)`` is True when the spec confirms that the claim of the
check fails there.  Nothing here uses z3, nor imports a module that does: the spec alone
decides (tests/fast/test_rules.py replays with z3 blocked).
"""

from __future__ import annotations

from collections.abc import Callable
from fractions import Fraction
from math import floor
from typing import TYPE_CHECKING

from blank_traffic.paper.claims import GRID_A
from blank_traffic.spec import (
    Config,
    basin_by_theorem,
    is_admissible,
    lifetime,
    lifetime_by_theorem,
    n_particles,
    parse,
    signed_admissible,
    signed_step,
    step,
    travel,
    w,
)
from blank_traffic.spec.model import particle_sites

if TYPE_CHECKING:  # verdicts imports z3; the type alone is needed here
    from .verdicts import Counterexample


def params(cx: Counterexample) -> tuple[Fraction, Fraction]:
    """(a, v) of a counterexample."""
    return Fraction(cx["a"]), Fraction(cx["v"])


def signed_particles(cx: Counterexample) -> tuple[tuple[int, Fraction], ...]:
    """The signed particles ``((site, velocity), ...)`` of a counterexample."""
    return tuple((int(i), Fraction(x)) for i, x in cx["config"])


def fails_adm(cx: Counterexample) -> bool:
    """T x is not admissible (e:adm-pos) although x is."""
    a, v = params(cx)
    x = parse(cx["config"], a)
    return is_admissible(x, v, cx["boundary"]) and not is_admissible(
        step(x, a, v, cx["boundary"]), v, cx["boundary"]
    )


def fails_order(cx: Counterexample) -> bool:
    """sigma puts two particles on one site or swaps two (spec.sigma would raise)."""
    a, v = params(cx)
    x = parse(cx["config"], a)
    sites = particle_sites(x)
    moved = [i + floor(x[i]) for i in sites]
    return is_admissible(x, v, "line") and any(
        p >= q for p, q in zip(moved, moved[1:], strict=False)
    )


def fails_signed_adm(reading: str) -> Callable[[Counterexample], bool]:
    """One step of the signed rules leaves (e:adm) or |x_i| <= v."""

    def check(cx: Counterexample) -> bool:
        a, v = params(cx)
        x = signed_particles(cx)
        return signed_admissible(x, v) and not signed_admissible(signed_step(x, a, v, reading), v)

    return check


def fails_signed_collision(reading: str) -> Callable[[Counterexample], bool]:
    """One step of the signed rules puts two particles on one site or swaps two."""

    def check(cx: Counterexample) -> bool:
        a, v = params(cx)
        x = signed_particles(cx)
        sites = [i for i, _ in signed_step(x, a, v, reading)]
        return signed_admissible(x, v) and any(
            p >= q for p, q in zip(sites, sites[1:], strict=False)
        )

    return check


def fails_vel_lim(cx: Counterexample) -> bool:
    """Lemma 2.2: some neighbours i_- < i_+ and t <= steps with the gap at time t outside
    [0, i_+ - i_- + w v]."""
    a, v = params(cx)
    x = parse(cx["config"], a)
    sites = particle_sites(x)
    bound = w(0, a) * v
    for t in range(1, int(cx["steps"]) + 1):
        moved = travel(x, a, v, t, "line")
        for r in range(len(sites) - 1):
            gap = (sites[r + 1] + moved[r + 1]) - (sites[r] + moved[r])
            if not 0 <= gap <= sites[r + 1] - sites[r] + bound:
                return True
    return False


def jam_of(cx: Counterexample) -> tuple[Config, int, int, Fraction]:
    """(x, n, m, a) of a counterexample about the jam x[n, m]."""
    a = Fraction(cx["a"])
    n, m = cx["jam"]
    return parse(cx["config"], a), int(n), int(m), a


def fails_theorem_2_1(cond: str) -> Callable[[Counterexample], bool]:
    """(e:life-time) tau(J) = W(BA(J)) fails, with BA by the reading ``cond`` of
    spec.BASIN_CONDITIONS (for k = -infinity the whole left tail, spec.lifetime_by_theorem)."""

    def check(cx: Counterexample) -> bool:
        x, n, m, a = jam_of(cx)
        return lifetime(x, n, m, a) != lifetime_by_theorem(x, n, m, a, cond)

    return check


def fails_theorem_4_1_count(cx: Counterexample) -> bool:
    """The count of the proof of Theorem 4.1, N = W + [W/w] = w M + M, fails for the basin
    x[k, m] of Theorem 2.1 of a jam led by a particle with velocity 0."""
    x, n, m, a = jam_of(cx)
    k = basin_by_theorem(x, n, m, a)
    if k is None or x[m] != 0:
        return False
    length, count = m - k + 1, n_particles(x, k, m)
    return length != w(0, a) * count + count


REPLAYS: dict[str, Callable[[Counterexample], bool]] = {
    "adm-preservation": fails_adm,
    "order-and-collision": fails_order,
    "signed-adm-preservation:literal": fails_signed_adm("literal"),
    "signed-adm-preservation:figure": fails_signed_adm("figure"),
    "signed-collision:literal": fails_signed_collision("literal"),
    "signed-collision:figure": fails_signed_collision("figure"),
    "vel-lim": fails_vel_lim,
    "thm-2.1": fails_theorem_2_1("printed"),
    "thm-2.1:a<1": fails_theorem_2_1("printed"),
    "thm-2.1:a<1/2": fails_theorem_2_1("printed"),
    "thm-2.1-corrected": fails_theorem_2_1("corrected"),
    "thm-2.1-shifted-cond": fails_theorem_2_1("shifted"),
    "thm-2.1-shifted-cond:a<1/2": fails_theorem_2_1("shifted"),
    "thm-4.1-count": fails_theorem_4_1_count,
}
#: The every-length refutations of the printed Theorem 2.1, one per a (proofs/automata.py).
REPLAYS.update({f"thm-2.1:grid-a={a}": fails_theorem_2_1("printed") for a in GRID_A})


def replay(check_id: str, cx: Counterexample) -> bool:
    """True when the spec confirms the counterexample of ``check_id``."""
    return REPLAYS[check_id](cx)
