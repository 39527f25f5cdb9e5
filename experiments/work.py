"""The work limit of the experiments: each run's estimate in site-steps and its refusal,
before it starts, beyond --max-work.  Library code (fd, hysteresis, atlas) and the command
line share it; only the standard library and the spec are imported."""

from __future__ import annotations

from typing import Any

from blank_traffic.spec import ModelError

#: Default of --max-work: estimated site-steps (sites x steps, summed over the rings) an
#: experiment may take before it is refused unstarted (minutes compiled).
MAX_WORK = 10**12


def ring_work(length: int, a: Any, v: Any) -> int:
    """The estimate of one ring: L sites through L + ceil(v/a) steps (a lap, and the
    acceleration of a particle from rest to v)."""
    return length * (length + -(-v // a))


def check_work(need: int, what: str, limit: int, at_least: bool = False) -> None:
    """The refusal of a run estimated at ``need`` (``at_least``: at least ``need``)
    site-steps beyond ``--max-work``."""
    from blank_traffic.spec.limits import count_text

    if need > limit:
        raise ModelError(
            f"{what} is estimated at {'over ' if at_least else ''}{count_text(need)} "
            "site-steps, more than --max-work "
            f"{count_text(limit)}; ask for less, or pass a larger --max-work"
        )


def atlas_work(a: Any, v: Any, max_length: int, limit: int) -> int:
    """The estimate of an atlas, summed until it passes ``limit`` (so it is cheap for any
    --max-length): for each L the admissible rings with a particle at site 0 (at least one
    per rotation class; velocities k / q_a with k <= min(v q_a, gap q_a - 1)), each
    ``ring_work``."""
    qa = a.denominator
    top = v * qa // 1

    def choices(gap: int) -> int:
        return int(min(top, (gap + 1) * qa - 1)) + 1

    rings = [1]  # rings[n]: particle at 0, sites 0..n-1, the next particle at site n
    total = 0
    for length in range(1, max_length + 1):
        rings.append(sum(choices(s - 1) * rings[length - s] for s in range(1, length + 1)))
        total += rings[length] * ring_work(length, a, v)
        if total > limit:
            break
    return total
