"""The baseline of ratio (i): T = A o sigma (e:maps) as a straightforward numpy step.

What a careful user writes first: particle arrays of unwrapped sites and velocities in
units of 1/q (a = p/q, v = vq/q), one fresh array per operation, no fusion, no in-place
updates.  It is exact and correct; the engine is measured against it in the same run.
"""

from __future__ import annotations

import numpy as np


def naive_step(
    pos: np.ndarray, vel: np.ndarray, length: int, p: int, q: int, vq: int
) -> tuple[np.ndarray, np.ndarray]:
    """One step on a ring: sigma moves each particle by [x_i], then A caps x_i + a by the
    gap to the next particle (the first one plus L after the last) and by v."""
    moved = pos + vel // q
    ahead = np.concatenate((moved[1:], moved[:1] + length))
    room = (ahead - moved - 1) * q
    return moved, np.minimum(np.minimum(vel + p, room), vq)


def naive_run(
    pos: np.ndarray, vel: np.ndarray, length: int, p: int, q: int, vq: int, steps: int
) -> tuple[np.ndarray, np.ndarray]:
    for _ in range(steps):
        pos, vel = naive_step(pos, vel, length, p, q, vq)
    return pos, vel


def jammed_ring(
    n: int = 1_000_000, length: int = 3_000_000, seed: int = 0
) -> tuple[np.ndarray, np.ndarray]:
    """n particles at random distinct sites of a ring, all at rest (a jammed start)."""
    rng = np.random.default_rng(seed)
    sites = np.sort(rng.choice(length, n, replace=False)).astype(np.int64)
    return sites, np.zeros(n, np.int64)
