"""The numpy kernels: T = A o sigma (e:maps) on scaled integer arrays, vectorised.

Particle arrays: ``pos`` (sorted sites, unwrapped on a ring: pos[-1] < pos[0] + length)
and ``vel`` (velocities times q), updated in place.  Batch arrays: (B, L) site arrays of
scaled velocities with -1 for a hole.  Every kernel here has a twin of the same name and
signature in ``_numba`` (the compiled path); both are tested against the spec.
"""

from __future__ import annotations

import numpy as np

IntArray = np.ndarray


def stats(pos: IntArray, vel: IntArray, length: int, ring: bool, q: int) -> tuple[int, int]:
    """(sum of [x_i] over the particles, number of jams (e:jam-def1)-(e:jam-def2)).

    A jam starts at each particle with 0 <= x_i < 1 whose left neighbour site is a hole;
    on the line the site left of the first particle always is.
    """
    if len(pos) == 0:
        return 0, 0
    moved = int(np.floor_divide(vel, q).sum())
    before = np.empty_like(pos)
    before[1:] = pos[:-1]
    before[0] = pos[-1] - length if ring else pos[0] - 2
    jams = int(np.count_nonzero((vel < q) & (pos - before >= 2)))
    return moved, jams


def run(
    pos: IntArray,
    vel: IntArray,
    length: int,
    ring: bool,
    p: int,
    q: int,
    vq: int,
    m: int,
    k: int,
    steps: int,
    moved: IntArray,
    jams: IntArray,
) -> None:
    """``steps`` applications of T in place; when ``moved`` has ``steps`` entries, also
    records ``stats`` of the state after each step into ``moved`` and ``jams``.

    sigma moves each particle by [x_i]; A then sets x_i = min(x_i + a, i_+ - i - 1, v),
    with no i_+ for the last particle on the line.  (m, k) are unused here: numpy's
    floor division by a scalar is already division-free.
    """
    n = len(pos)
    record = len(moved) > 0
    if n == 0:
        moved[:] = 0
        jams[:] = 0
        return
    room = np.empty_like(pos)
    for t in range(steps):
        np.floor_divide(vel, q, out=room)
        pos += room
        np.subtract(pos[1:], pos[:-1], out=room[:-1])
        room[-1] = pos[0] + length - pos[-1]
        room -= 1
        room *= q
        if not ring:
            room[-1] = vq
        vel += p
        np.minimum(vel, room, out=vel)
        np.minimum(vel, vq, out=vel)
        if record:
            moved[t], jams[t] = stats(pos, vel, length, ring, q)


def same_ring(pa: IntArray, va: IntArray, pb: IntArray, vb: IntArray, length: int) -> bool:
    """Whether two particle arrays of one ring are the same configuration: the same sites
    mod ``length`` carry the same velocities (particle labels may be rotated)."""
    n = len(pa)
    target = pb[0] + (pa[0] - pb[0]) % length
    j = int(np.searchsorted(pb, target))
    if j == n or pb[j] != target:
        return False
    rotated = np.concatenate((pb[j:], pb[:j] + length))
    shift = pa[0] - pb[j]
    return bool(np.array_equal(pa - rotated, np.full(n, shift))) and bool(
        np.array_equal(va, np.concatenate((vb[j:], vb[:j])))
    )


def ring_period(
    pos: IntArray,
    vel: IntArray,
    length: int,
    p: int,
    q: int,
    vq: int,
    m: int,
    k: int,
    max_steps: int,
) -> tuple[int, int]:
    """Brent's cycle detection on the orbit of a ring: (p, r L), the least period of the
    eventually periodic orbit and the total distance the particles cover over one period
    on it; (-1, 0) when no repetition shows within ``max_steps`` steps.  Keeps two states.
    """
    none = np.empty(0, np.int64)
    tp, tv = pos.copy(), vel.copy()
    hp, hv = pos.copy(), vel.copy()
    run(hp, hv, length, True, p, q, vq, m, k, 1, none, none)
    power = lam = done = 1
    while not same_ring(tp, tv, hp, hv, length):
        if done >= max_steps:
            return -1, 0
        if power == lam:
            tp[:], tv[:] = hp, hv
            power *= 2
            lam = 0
        run(hp, hv, length, True, p, q, vq, m, k, 1, none, none)
        lam += 1
        done += 1
    return lam, int((hp - tp).sum())


def successors(rows: IntArray, values: IntArray, length: int) -> IntArray:
    """For particles listed row by row (``rows`` sorted, ``values`` increasing within a
    row), the next particle's value in its ring: the row's first value plus L after its
    last (the unwrapped i_+ of (e:adm))."""
    nxt = np.empty_like(values)
    nxt[:-1] = values[1:]
    if len(values):
        starts = np.flatnonzero(np.r_[True, rows[1:] != rows[:-1]])
        ends = np.r_[starts[1:], len(values)] - 1
        nxt[ends] = values[starts] + length
    return nxt


def batch_run(
    x: IntArray, p: int, q: int, vq: int, m: int, k: int, steps: int, out: IntArray
) -> None:
    """``steps`` applications of T to every row of ``x`` (a ring each), into ``out``
    (which may be ``x``); (m, k) are unused, as in ``run``."""
    length = x.shape[1]
    current = x
    for _ in range(steps):
        rows, sites = np.nonzero(current >= 0)
        vel = current[rows, sites]
        moved = sites + vel // q
        room = (successors(rows, moved, length) - moved - 1) * q
        new = np.minimum(np.minimum(vel + p, room), vq)
        out.fill(-1)
        out[rows, moved % length] = new
        current = out


def batch_violation(x: IntArray, q: int, vq: int) -> tuple[int, int, int]:
    """The first row of ``x`` that is not an admissible ring (e:adm-pos), and in it the
    spec's first violation (``spec.model.admissibility_violation``): (row, site, 1) for the
    first entry outside {-1} u [0, vq], else (row, site, 2) for the first particle with
    i + x_i >= i_+; (-1, -1, 0) if every row is admissible."""
    bad = (x < -1) | (x > vq)
    rows, sites = np.nonzero(x >= 0)
    over = x[rows, sites] // q >= successors(rows, sites, x.shape[1]) - sites
    failing = np.asarray(bad.any(axis=1))
    failing[rows[over]] = True
    if not failing.any():
        return -1, -1, 0
    r = int(np.argmax(failing))
    if bad[r].any():
        return r, int(np.argmax(bad[r])), 1
    i = int(np.argmax(over & (rows == r)))
    return r, int(sites[i]), 2
