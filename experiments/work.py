"""The work estimates of the experiments in site-steps and their refusal, before they start,
beyond --max-work (default ``spec.limits.COMMAND_MAX_SITE_STEPS``, the refusal
``spec.limits.refuse_work``, as for every command).  Library code (fd, hysteresis, atlas)
and the command line share it; only the standard library and the spec are imported."""

from __future__ import annotations

from typing import Any

from blank_traffic.spec.limits import command_limit as work_limit
from blank_traffic.spec.limits import ring_site_steps as ring_work

__all__ = ["atlas_work", "check_work", "ring_work", "work_limit"]


def check_work(
    need: int, what: str, limit: int, at_least: bool = False, option: str = "--max-work"
) -> None:
    """The refusal of a run estimated at ``need`` (``at_least``: at least ``need``)
    site-steps beyond ``limit``, the value of ``option`` (``spec.limits.refuse_work``)."""
    from blank_traffic.spec import limits

    limits.refuse_work(need, what, limit, option=option, at_least=at_least)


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
