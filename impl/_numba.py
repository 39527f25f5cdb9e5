"""The compiled kernels (numba): the twins of ``_numpy``, same names and signatures.

One fused pass per step: particle i's new site needs only particle i+1's new site, so
sigma and A of (e:maps) update ``pos`` and ``vel`` in place, reading each array once.
[x / q] is a multiply and a shift ((m, k) from ``Units.magic``; m = 0 means divide).
Importing this module compiles nothing; the first call of a kernel does (cached on disk).
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, inline="always")
def move(x, q, m, k):
    """[x / q] for a stored velocity x >= 0: the distance sigma moves the particle."""
    if m:
        return (x * m) >> k
    return x // q


@njit(cache=True)
def stats(pos, vel, length, ring, q):
    """(sum of [x_i], number of jams); see ``_numpy.stats``."""
    n = pos.shape[0]
    if n == 0:
        return 0, 0
    moved = 0
    jams = 0
    prev = pos[n - 1] - length if ring else pos[0] - 2
    for i in range(n):
        x = vel[i]
        moved += x // q
        if x < q and pos[i] - prev >= 2:
            jams += 1
        prev = pos[i]
    return moved, jams


@njit(cache=True)
def run(pos, vel, length, ring, p, q, vq, m, k, steps, moved, jams):
    """``steps`` applications of T in place, with optional records; see ``_numpy.run``."""
    n = pos.shape[0]
    record = moved.shape[0] > 0
    if n == 0:
        moved[:] = 0
        jams[:] = 0
        return
    for t in range(steps):
        first = pos[0] + move(vel[0], q, m, k)
        cur = first
        for i in range(n - 1):
            nxt = pos[i + 1] + move(vel[i + 1], q, m, k)
            vel[i] = min(vel[i] + p, (nxt - cur - 1) * q, vq)
            pos[i] = cur
            cur = nxt
        pos[n - 1] = cur
        if ring:
            vel[n - 1] = min(vel[n - 1] + p, (first + length - cur - 1) * q, vq)
        else:
            vel[n - 1] = min(vel[n - 1] + p, vq)
        if record:
            moved[t], jams[t] = stats(pos, vel, length, ring, q)


@njit(cache=True)
def same_ring(pa, va, pb, vb, length):
    """Whether two particle arrays of one ring are the same configuration (early exit)."""
    n = pa.shape[0]
    target = pb[0] + (pa[0] - pb[0]) % length
    j = np.searchsorted(pb, target)
    if j == n or pb[j] != target:
        return False
    shift = pa[0] - pb[j]
    for i in range(n):
        r = i + j
        wrap = 0
        if r >= n:
            r -= n
            wrap = length
        if va[i] != vb[r] or pa[i] - pb[r] - wrap != shift:
            return False
    return True


@njit(cache=True)
def ring_period(pos, vel, length, p, q, vq, m, k, max_steps):
    """Brent's cycle detection; see ``_numpy.ring_period``."""
    none = np.empty(0, np.int64)
    tp = pos.copy()
    tv = vel.copy()
    hp = pos.copy()
    hv = vel.copy()
    run(hp, hv, length, True, p, q, vq, m, k, 1, none, none)
    power = 1
    lam = 1
    done = 1
    while not same_ring(tp, tv, hp, hv, length):
        if done >= max_steps:
            return -1, 0
        if power == lam:
            tp[:] = hp
            tv[:] = hv
            power *= 2
            lam = 0
        run(hp, hv, length, True, p, q, vq, m, k, 1, none, none)
        lam += 1
        done += 1
    total = 0
    for i in range(pos.shape[0]):
        total += hp[i] - tp[i]
    return lam, total


@njit(cache=True)
def batch_run(x, p, q, vq, m, k, steps, out):
    """``steps`` applications of T to every row of ``x``, into ``out``; row by row, each
    row read whole before it is written, so ``out`` may be ``x``.  The particles of a row
    are gathered without branches (every site is written, only particles are counted)."""
    rings, length = x.shape
    sites = np.empty(length + 1, np.int64)
    vels = np.empty(length + 1, np.int64)
    src = x
    for _ in range(steps):
        for r in range(rings):
            count = 0
            for s in range(length):
                e = src[r, s]
                sites[count] = s + move(e, q, m, k)
                vels[count] = e
                count += e >= 0
            for s in range(length):
                out[r, s] = -1
            if count == 0:
                continue
            sites[count] = sites[0] + length  # i_+ of the last particle, one period on
            for c in range(count):
                here = sites[c]
                new = min(vels[c] + p, (sites[c + 1] - here - 1) * q, vq)
                if here >= length:
                    here -= length
                out[r, here] = new
        src = out


@njit(cache=True)
def batch_violation(x, q, vq):
    """The first row that is not an admissible ring and its first violation, as the spec
    orders them; see ``_numpy.batch_violation``."""
    rings, length = x.shape
    for r in range(rings):
        for s in range(length):
            if x[r, s] < -1 or x[r, s] > vq:
                return r, s, 1
        first = -1
        prev = -1
        for s in range(length):
            if x[r, s] >= 0:
                if prev >= 0 and x[r, prev] // q >= s - prev:
                    return r, prev, 2
                if first < 0:
                    first = s
                prev = s
        if prev >= 0 and x[r, prev] // q >= first + length - prev:
            return r, prev, 2
    return -1, -1, 0
