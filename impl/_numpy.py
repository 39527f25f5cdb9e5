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


def ring_codes(pos: IntArray, vel: IntArray, length: int, vq: int) -> IntArray:
    """codes[i] = (gap ahead of particle i) (vq + 1) + velocity: the configuration read
    from particle i on; two states are the same configuration up to rotation of the ring
    exactly when their code sequences are cyclic shifts of each other."""
    gaps = np.empty_like(pos)
    gaps[:-1] = pos[1:] - pos[:-1]
    gaps[-1] = pos[0] + length - pos[-1]
    return gaps * (vq + 1) + vel


def fingerprint(codes: IntArray) -> int:
    """The same for every cyclic shift of ``codes`` (a sum over all windows of three
    consecutive codes of a hash of the window): necessary for a rotation, not enough."""
    with np.errstate(over="ignore"):
        h = codes.astype(np.uint64) * np.uint64(0x9E3779B97F4A7C15) + np.uint64(1)
        h ^= h >> np.uint64(29)
        h *= np.uint64(0xBF58476D1CE4E5B9)
        window = h * np.uint64(31) + np.roll(h, -1) * np.uint64(1000003) + np.roll(h, -2)
        window ^= window >> np.uint64(32)
        window *= np.uint64(0x94D049BB133111EB)
        return int(window.sum(dtype=np.uint64))


def rotation_of(pattern: IntArray, text: IntArray) -> int:
    """The index r with text[r:] + text[:r] == pattern, or -1 (a byte search of the
    pattern in the text read twice, at whole entries only)."""
    needle = pattern.tobytes()
    hay = np.concatenate((text, text[:-1])).tobytes()
    at = hay.find(needle)
    while at >= 0 and at % pattern.itemsize:
        at = hay.find(needle, at + 1)
    return at // pattern.itemsize if at >= 0 else -1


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
    low_pos: IntArray,
    low_vel: IntArray,
) -> tuple[int, int, int, int]:
    """Brent's cycle detection on the orbit of a ring, configurations compared up to
    rotation of the ring: (p, D, s, b), the least p with T^(t+p) x = (T^t x shifted s
    sites) on the eventually periodic part, D the total distance the particles cover over
    those p steps and s in 0..L-1 the shift; (-1, 0, 0, 0) when no repetition shows within
    ``max_steps`` steps.  A rotation is first screened by a rotation-invariant fingerprint
    and then checked exactly.  Keeps two states, and a third for the transient's search:

    b is a step known to lie at or before the transient, T^b x written into ``low_pos``,
    ``low_vel`` when b > 0.  The tortoise sits at steps 2^j - 1 and, from there, the hare
    tries the shifts 1..2^j.  The match came in the last window; if p also fits in the
    window before (p <= 2^(j-1)), that window's tortoise was not yet periodic, so the
    transient is later than it: b is that tortoise's step; else b = 0.

    T commutes with rotations, so each later stretch of p steps covers D again and the
    limit velocity (Lemma 2.2: the same for every particle) is D / (N p), exactly.
    """
    none = np.empty(0, np.int64)
    tp, tv = pos.copy(), vel.copy()
    hp, hv = pos.copy(), vel.copy()
    tcodes = ring_codes(tp, tv, length, vq)
    tf = fingerprint(tcodes)
    run(hp, hv, length, True, p, q, vq, m, k, 1, none, none)
    hcodes = ring_codes(hp, hv, length, vq)
    hf = fingerprint(hcodes)
    power = lam = done = 1
    tortoise = before = 0
    while True:
        if hf == tf:
            r = rotation_of(tcodes, hcodes)
            if r >= 0:
                break
        if done >= max_steps:
            return -1, 0, 0, 0
        if power == lam:
            if tortoise:
                low_pos[:], low_vel[:] = tp, tv
            before, tortoise = tortoise, done
            tp[:], tv[:] = hp, hv
            tcodes, tf = hcodes, hf
            power *= 2
            lam = 0
        run(hp, hv, length, True, p, q, vq, m, k, 1, none, none)
        hcodes = ring_codes(hp, hv, length, vq)
        hf = fingerprint(hcodes)
        lam += 1
        done += 1
    low = before if 2 * lam <= power else 0
    return lam, int((hp - tp).sum()), int((hp[r] - tp[0]) % length), low


def ring_transient(
    pos: IntArray,
    vel: IntArray,
    length: int,
    p: int,
    q: int,
    vq: int,
    m: int,
    k: int,
    period: int,
    max_steps: int,
) -> int:
    """The least t with T^(t + period) x equal to T^t x up to rotation of the ring (the
    transient of the orbit, ``period`` from ``ring_period``), or -1 beyond ``max_steps``.
    ``pos``, ``vel`` are left at T^t x, the first state of the periodic regime."""
    none = np.empty(0, np.int64)
    tp, tv = pos, vel
    hp, hv = pos.copy(), vel.copy()
    run(hp, hv, length, True, p, q, vq, m, k, period, none, none)
    t = 0
    while True:
        tcodes, hcodes = ring_codes(tp, tv, length, vq), ring_codes(hp, hv, length, vq)
        if fingerprint(tcodes) == fingerprint(hcodes) and rotation_of(tcodes, hcodes) >= 0:
            return t
        if t >= max_steps:
            return -1
        run(tp, tv, length, True, p, q, vq, m, k, 1, none, none)
        run(hp, hv, length, True, p, q, vq, m, k, 1, none, none)
        t += 1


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
