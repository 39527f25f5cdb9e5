"""The fundamental diagram by experiment (Fig. 3): for each density, start family and
seed, the exact time-average velocity V of a ring of L sites, by the fast engine's cycle
detection (``impl.Ring.cycle``), beside the value(s) of (e:00).

A requested density rho stands for the ring with N = round(rho L) particles (halves up),
whose exact density N/L is what every point records (beside the requested rho); when
several requested densities round to one N, only the first is run (no ring is counted
twice).  Random
families use the seeds seed0, seed0 + 1, ... (the same seeds at every density); the
deterministic ones have one point per density.  ``free`` and ``perturbed`` are defined up
to gamma_2 only (proof of Theorem 3.1); their points beyond it are listed as skipped.
"""

from __future__ import annotations

from fractions import Fraction
from math import gcd
from typing import Any

from blank_traffic.spec import ModelError, gamma2
from blank_traffic.spec.constructions import FAMILIES, start

from .common import (
    KINDS,
    branch,
    critical,
    fd_values,
    frac,
    parameters,
    ring_count,
    unique,
    wilson,
)

RANDOM_FAMILIES = ("random", "random-velocities")
#: One job: (a, v, L, requested rho, N, family, seed or None), all picklable.
Job = tuple[str, str, int, str, int, str, "int | None"]


def check_starts(text: str, v: Fraction) -> list[str]:
    """The comma list of start families, each known; free/perturbed need a whole v."""
    starts = unique(s.strip() for s in text.split(",") if s.strip())
    if not starts:
        raise ModelError(f"--starts: give one or more of {', '.join(FAMILIES)}")
    for name in starts:
        if name not in FAMILIES:
            raise ModelError(f"--starts: unknown start {name!r}; use one of {', '.join(FAMILIES)}")
        if name in ("free", "perturbed") and v.denominator != 1:
            raise ModelError(
                f"--starts {name} needs a whole --v (a free particle moves [v] < v sites); "
                f"got v = {v}; use v = 1, 2, ... or drop {name}"
            )
    return starts


def exact_period(ring: Any, period: int, shift: int) -> int:
    """The least P with T^P y = y exactly, for y on the cycle: the least multiple k p of
    the period up to rotation with k s = 0 modulo the ring's own rotational symmetry d."""
    import numpy as np

    codes = ring.codes()
    n = len(codes)
    d = ring.length
    for c in range(1, n):
        if n % c == 0 and np.array_equal(codes, np.roll(codes, -c)):
            d = int(ring.positions[c] - ring.positions[0])
            break
    return period * (d // gcd(d, shift % d)) if shift % d else period


def point(job: Job) -> dict[str, Any]:
    """One point of the diagram (a sweep job; module level so that it pickles)."""
    import blank_traffic.impl as impl

    a_text, v_text, length, requested, count, family, seed = job
    a, v = parameters(a_text, v_text)
    rho = Fraction(count, length)
    x = start(family, rho, length, a, v, 0 if seed is None else seed)
    ring = impl.Ring.from_config(x, a, v)
    cycle = ring.to_regime()
    speed = cycle.velocity
    return {
        "family": family,
        "seed": seed,
        "length": length,
        "density_requested": requested,
        "density": frac(rho),
        "particles": count,
        "V": frac(speed),
        "fd": fd_values(rho, a, v),
        "on_fd": frac(speed) in fd_values(rho, a, v),
        "branch": branch(speed, rho, a, v),
        "transient": cycle.transient,
        "period": cycle.period,
        "shift": cycle.shift,
        "exact_period": exact_period(ring, cycle.period, cycle.shift),
    }


def jobs_for(
    a: Fraction,
    v: Fraction,
    length: int,
    densities: list[Fraction],
    starts: list[str],
    seeds: int,
    seed0: int,
) -> tuple[list[Job], list[dict[str, str]]]:
    """The jobs of a diagram, and the (density, family) pairs that are not defined."""
    jobs: list[Job] = []
    skipped: list[dict[str, str]] = []
    counts: set[int] = set()
    for rho in densities:
        count = ring_count(rho, length)
        if count in counts:  # another requested density already stands for this ring
            continue
        counts.add(count)
        for family in starts:
            if family in ("free", "perturbed") and Fraction(count, length) > gamma2(v):
                skipped.append(
                    {
                        "family": family,
                        "density": frac(Fraction(count, length)),
                        "reason": "defined up to gamma_2 only (proof of Theorem 3.1)",
                    }
                )
                continue
            if family in RANDOM_FAMILIES:
                for s in range(seeds):
                    jobs.append((frac(a), frac(v), length, frac(rho), count, family, seed0 + s))
            else:
                jobs.append((frac(a), frac(v), length, frac(rho), count, family, None))
    return jobs, skipped


def random_start_fractions(points: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Per random family and density: the fraction k/n of rings that end on the upper
    branch (V = v), with the 95% Wilson interval (decimals; k and n are exact)."""
    groups: dict[tuple[str, str], list[dict[str, Any]]] = {}
    for p in points:
        if p["family"] in RANDOM_FAMILIES:
            groups.setdefault((p["family"], p["density"]), []).append(p)
    out = []
    for (family, rho), group in groups.items():
        k = sum(1 for p in group if p["branch"] == "upper")
        n = len(group)
        low, high = wilson(k, n)
        out.append(
            {
                "family": family,
                "density": rho,
                "upper": k,
                "rings": n,
                "fraction": frac(Fraction(k, n)),
                "wilson95": [f"{low:.4f}", f"{high:.4f}"],
            }
        )
    return out


def fundamental_diagram_experiment(
    a: object,
    v: object,
    length: int,
    densities: list[Fraction],
    starts: list[str],
    seeds: int = 1,
    seed0: int = 0,
    scheduler: str | None = None,
    *,
    max_work: int | None = None,
) -> dict[str, Any]:
    """The whole diagram as JSON-ready data (every number exact, "p/q").  Refused before
    it starts beyond ``max_work`` estimated site-steps (``spec.limits.ring_site_steps`` a
    ring; default ``spec.limits.COMMAND_MAX_SITE_STEPS``, the default of ``fd --max-work``)."""
    from blank_traffic.spec.params import whole
    from blank_traffic.support.output import provenance
    from blank_traffic.support.sweep import sweep

    from .common import check_length

    acc, vmax = parameters(a, v)
    length = check_length(length, 1)
    seeds, seed0 = whole(seeds, "seeds", 1), whole(seed0, "seed0", 0)
    if isinstance(densities, (str, bytes)) or not isinstance(densities, (list, tuple)):
        raise ModelError(f"densities must be a list of densities in (0, 1), got {densities!r:.40}")
    if not densities:
        raise ModelError("densities: no density given; e.g. [Fraction(1, 3)]")
    if isinstance(starts, str) or not isinstance(starts, (list, tuple)) or not starts:
        raise ModelError(f"starts must be a nonempty list of {', '.join(FAMILIES)}")
    starts = check_starts(",".join(str(s) for s in starts), vmax)
    from blank_traffic.spec.limits import command_limit, refuse_work, ring_site_steps

    limit = command_limit(max_work)
    rings = len(densities) * sum(seeds if s in RANDOM_FAMILIES else 1 for s in starts)
    need = rings * ring_site_steps(length, acc, vmax)
    refuse_work(need, f"fd: {rings} rings", limit, option="max_work")
    jobs, skipped = jobs_for(acc, vmax, length, densities, starts, seeds, seed0)
    points = sweep(point, jobs, scheduler, label="fd")
    return {
        "kind": KINDS["fd"],
        "provenance": provenance(),
        "parameters": {
            "a": frac(acc),
            "v": frac(vmax),
            "length": length,
            "densities": [frac(r) for r in densities],
            "starts": starts,
            "seeds": seeds,
            "seed0": seed0,
        },
        **critical(acc, vmax),
        "points": points,
        "skipped": skipped,
        "random_starts": random_start_fractions(points),
    }
