"""The estimate of an atlas in site-steps (``atlas_work``); a ring's estimate, the default
limit and the refusal are those of every command (``spec.limits.ring_site_steps``,
``command_limit``, ``refuse_work``).  Library code and the command line share it; only the
standard library and the spec are imported."""

from __future__ import annotations

from typing import Any

from blank_traffic.spec.limits import ring_site_steps


def atlas_work(a: Any, v: Any, max_length: int, limit: int) -> int:
    """The estimate of an atlas, summed until it passes ``limit`` (so it is cheap for any
    --max-length): for each L the admissible rings with a particle at site 0 (at least one
    per rotation class; velocities k / q_a with k <= min(v q_a, gap q_a - 1)), each
    ``ring_site_steps``."""
    qa = a.denominator
    top = v * qa // 1

    def choices(gap: int) -> int:
        return int(min(top, (gap + 1) * qa - 1)) + 1

    rings = [1]  # rings[n]: particle at 0, sites 0..n-1, the next particle at site n
    total = 0
    for length in range(1, max_length + 1):
        rings.append(sum(choices(s - 1) * rings[length - s] for s in range(1, length + 1)))
        total += rings[length] * ring_site_steps(length, a, v)
        if total > limit:
            break
    return total
