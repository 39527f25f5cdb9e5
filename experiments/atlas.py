"""v > 1: the atlas of branches (beyond the paper; Section 1 says dynamic jams add
branches to (e:00) for v > 1 and leaves it there).

Every admissible ring (e:adm-pos) of L = 1..max_length sites with velocities on the grid
of multiples of 1/q within [0, v], q the denominator of a, one representative per
rotation class (the smallest code among its rotations); for each the exact time-average
velocity by the batch engine (``impl.batch_run``) with Brent's cycle detection up to
rotation done for all rings at once; grouped by density, every distinct V, and for each V
(e:00) does not give, the smallest ring that produces it (fewest sites, then smallest
code), written in the paper's notation so that ``spec.time_average_velocity`` replays it.

A ring is coded as sum_i (x_i q' + 1) B^i (a hole is digit 0), q' the batch engine's
common denominator of a and v, B = v q' + 2.  Shards: the canonical site sets of one
length, split into chunks, each a sweep job.
"""

from __future__ import annotations

import time
from fractions import Fraction
from math import lcm
from typing import Any

from blank_traffic.spec import ModelError, fundamental_diagram, render

from .common import KINDS, critical, frac, parameters

#: One job: (a, v, L, site masks).
Job = tuple[str, str, int, tuple[int, ...]]
CHUNK = 256


def units(a: Fraction, v: Fraction) -> tuple[int, int, int, int]:
    """(p, q', vq', step): a = p/q', v = vq'/q', the grid 1/q_a is ``step`` units."""
    q = lcm(a.denominator, v.denominator)
    return int(a * q), q, int(v * q), q // a.denominator


def check_atlas(a: Fraction, v: Fraction, max_length: int) -> None:
    """Refuse an atlas whose codes would leave int64 or that is far too large to run, and
    a --max-length that is not a whole number >= 1 (no ring: an empty atlas)."""
    from .common import check_length

    max_length = check_length(max_length, 1, "--max-length")
    if max_length > 18:  # first: base ** max_length of a huge max_length would never end
        raise ModelError(f"--max-length {max_length} is too large to enumerate; use 18 or less")
    _, _, vq, _ = units(a, v)
    base = vq + 2
    if base**max_length >= 2**62:
        raise ModelError(
            f"--max-length {max_length}: ring codes in base {base} leave int64; "
            f"use --max-length {max(1, 61 // base.bit_length())} or less"
        )
    if max_length > 18:
        raise ModelError(f"--max-length {max_length} is too large to enumerate; use 18 or less")


def canonical_masks(length: int) -> list[int]:
    """Site sets (bit i = site i occupied), nonempty, smallest among their rotations."""
    full = (1 << length) - 1
    out = []
    for mask in range(1, full + 1):
        if all(mask <= (((mask >> r) | (mask << (length - r))) & full) for r in range(1, length)):
            out.append(mask)
    return out


def rings_of_mask(mask: int, length: int, a: Fraction, v: Fraction) -> Any:
    """Every admissible ring on the sites of ``mask`` with velocities on the grid, as a
    (B, L) batch array (velocity x q', hole -1): each particle takes the grid values k/q_a
    with k/q_a <= v and i + k/q_a < i_+ (e:adm-pos), i.e. k <= min(v q_a, gap q_a - 1)."""
    import numpy as np

    qa = a.denominator
    _, _, _, step = units(a, v)
    top = int(v * qa)  # floor(v q_a)
    sites = [i for i in range(length) if mask >> i & 1]
    n = len(sites)
    choices = []
    for k, s in enumerate(sites):
        gap = (sites[k + 1] if k + 1 < n else sites[0] + length) - s
        choices.append(min(top, gap * qa - 1))
    grids = np.indices([c + 1 for c in choices]).reshape(n, -1).T
    out = np.full((grids.shape[0], length), -1, np.int64)
    out[:, sites] = grids * step
    return out


def codes_of(x: Any, base: int) -> Any:
    import numpy as np

    powers = base ** np.arange(x.shape[1], dtype=np.int64)
    return (x + 1) @ powers


def rotation_codes(x: Any, base: int) -> Any:
    """(B, L): the code of every rotation of every row."""
    import numpy as np

    return np.stack([codes_of(np.roll(x, -r, axis=1), base) for r in range(x.shape[1])], axis=1)


def canonical_rows(x: Any, mask: int, base: int) -> tuple[Any, Any, int]:
    """One row per rotation class: the classes of rings on the canonical site set
    ``mask`` meet it once per rotation r that maps the mask to itself, so a row is kept
    when its code is the smallest among those rotations of it."""
    import numpy as np

    length = x.shape[1]
    full = (1 << length) - 1
    own = codes_of(x, base)
    keep = np.ones(x.shape[0], bool)
    for r in range(1, length):
        if ((mask >> r) | (mask << (length - r))) & full == mask:
            keep &= own <= codes_of(np.roll(x, -r, axis=1), base)
    return x[keep], own[keep], int(np.count_nonzero(keep))


def velocities(x: Any, a: Fraction, v: Fraction, max_steps: int = 1_000_000) -> tuple[Any, Any]:
    """(D, N p) per row: the distance all particles cover over the least period p up to
    rotation, and N p; V = D / (N p).  Brent's algorithm for all rows at once (the same
    power-of-two schedule), rows leaving the batch as they are found."""
    import blank_traffic.impl as impl
    import numpy as np

    p, q, vq, _ = units(a, v)
    base = vq + 2
    rows = x.shape[0]
    distance = np.zeros(rows, np.int64)
    periods = np.zeros(rows, np.int64)
    active = np.arange(rows)
    tortoise_rot = rotation_codes(x, base)
    hare = impl.batch_run(x, p, q, vq, 1, check=True)
    moved = np.where(x >= 0, x // q, 0).sum(axis=1)
    power = lam = done = 1
    while active.size:
        code = codes_of(hare, base)
        found = (tortoise_rot == code[:, None]).any(axis=1)
        if found.any():
            distance[active[found]] = moved[found]
            periods[active[found]] = lam
            keep = ~found
            active, hare, moved, tortoise_rot = (
                active[keep],
                hare[keep],
                moved[keep],
                tortoise_rot[keep],
            )
            if not active.size:
                break
        if done >= max_steps:
            raise ModelError(f"atlas: {active.size} rings did not repeat within {max_steps} steps")
        if power == lam:
            tortoise_rot = rotation_codes(hare, base)
            moved = np.zeros(active.size, np.int64)
            power *= 2
            lam = 0
        moved += np.where(hare >= 0, hare // q, 0).sum(axis=1)
        hare = impl.batch_run(hare, p, q, vq, 1, check=False)
        lam += 1
        done += 1
    counts = (x >= 0).sum(axis=1)
    return distance, counts * periods


def shard(job: Job) -> dict[str, Any]:
    """The rings of some site sets of one length: per density, every V with its
    smallest ring (a sweep job; module level so that it pickles)."""
    import numpy as np

    a_text, v_text, length, masks = job
    a, v = parameters(a_text, v_text)
    _, q, vq, _ = units(a, v)
    base = vq + 2
    found: dict[tuple[str, str], tuple[int, list[int]]] = {}
    total = 0
    for mask in masks:
        x = rings_of_mask(mask, length, a, v)
        x, codes, count = canonical_rows(x, mask, base)
        total += int(count)
        d, np_ = velocities(x, a, v)
        n = int((x[0] >= 0).sum())
        rho = frac(Fraction(n, length))
        for value in set(zip(d.tolist(), np_.tolist(), strict=True)):
            speed = frac(Fraction(*value))
            mine = (d == value[0]) & (np_ == value[1])
            best = int(np.argmin(np.where(mine, codes, np.iinfo(np.int64).max)))
            key = (rho, speed)
            if key not in found or int(codes[best]) < found[key][0]:
                found[key] = (int(codes[best]), x[best].tolist())
    return {
        "length": length,
        "rings": total,
        "values": [
            {"density": rho, "V": speed, "code": code, "ring": row}
            for (rho, speed), (code, row) in sorted(found.items())
        ],
    }


def atlas_experiment(
    a: object,
    v: object,
    max_length: int,
    scheduler: str | None = None,
    *,
    max_work: int | None = None,
) -> dict[str, Any]:
    """The atlas as JSON-ready data (every V exact).  Refused before it starts beyond
    ``max_work`` estimated site-steps (``work.atlas_work``; default
    ``spec.limits.COMMAND_MAX_SITE_STEPS``, the default of ``atlas --max-work``)."""
    from blank_traffic.spec.limits import command_limit, refuse_work
    from blank_traffic.support.output import provenance
    from blank_traffic.support.sweep import sweep

    from .work import atlas_work

    acc, vmax = parameters(a, v)
    check_atlas(acc, vmax, max_length)
    max_length = int(max_length)
    limit = command_limit(max_work)
    need = atlas_work(acc, vmax, max_length, limit)
    refuse_work(need, f"atlas up to {max_length} sites", limit, at_least=True, option="max_work")
    _, q, _, _ = units(acc, vmax)
    jobs: list[Job] = []
    for length in range(1, max_length + 1):
        masks = canonical_masks(length)
        for k in range(0, len(masks), CHUNK):
            jobs.append((frac(acc), frac(vmax), length, tuple(masks[k : k + CHUNK])))
    began = time.perf_counter()
    shards = sweep(shard, jobs, scheduler, label="atlas")
    took = time.perf_counter() - began
    best: dict[tuple[str, str], tuple[int, int, list[int]]] = {}
    rings = 0
    for part in shards:
        rings += part["rings"]
        for row in part["values"]:
            key = (row["density"], row["V"])
            mine = (part["length"], row["code"], row["ring"])
            if key not in best or mine[:2] < best[key][:2]:
                best[key] = mine
    by_density: dict[str, list[str]] = {}
    for rho, speed in best:
        by_density.setdefault(rho, []).append(speed)
    densities = []
    beyond = []
    for rho in sorted(by_density, key=Fraction):
        values = sorted(by_density[rho], key=Fraction)
        fd = [frac(x) for x in sorted(fundamental_diagram(Fraction(rho), acc, vmax))]
        densities.append({"density": rho, "V": values, "fd": fd})
        for speed in values:
            if speed not in fd:
                length, _, row = best[(rho, speed)]
                config = tuple(Fraction(-1) if e < 0 else Fraction(e, q) for e in row)
                beyond.append(
                    {
                        "density": rho,
                        "V": speed,
                        "fd": fd,
                        "length": length,
                        "ring": render(config, acc, " "),
                    }
                )
    return {
        "kind": KINDS["atlas"],
        "provenance": provenance(),
        "parameters": {"a": frac(acc), "v": frac(vmax), "max_length": max_length},
        **critical(acc, vmax),
        "rings": rings,
        "rings_per_second": rings / took if took > 0 else 0.0,
        "densities": densities,
        "beyond_fd": beyond,
    }
