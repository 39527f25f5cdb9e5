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


@njit(cache=True, inline="always")
def mix(z):
    """A 64-bit mixer (splitmix64's finaliser; int64 arithmetic wraps)."""
    z = (z ^ (z >> 31)) * -4658895280553007687
    z = (z ^ (z >> 29)) * -7723592293110705685
    return z ^ (z >> 32)


@njit(cache=True)
def ring_codes(pos, vel, length, vq, codes):
    """codes[i] = (gap ahead of particle i) (vq + 1) + velocity: the configuration read
    from particle i on, up to rotation; returns a fingerprint of the cyclic sequence
    (the sum of a hash of every window of three consecutive codes: the same for every
    rotation of the ring, so equal fingerprints are necessary for a match, not enough)."""
    n = pos.shape[0]
    for i in range(n - 1):
        codes[i] = (pos[i + 1] - pos[i]) * (vq + 1) + vel[i]
    codes[n - 1] = (pos[0] + length - pos[n - 1]) * (vq + 1) + vel[n - 1]
    # one mix per window of three codes (K1, K2 odd 64-bit constants; arithmetic wraps)
    c0 = codes[0]
    c1 = codes[1 % n]
    a = c0
    b = c1
    total = 0
    for i in range(n - 2):
        c = codes[i + 2]
        total += mix(a * -7046029254386353131 + b * -4417276706812531889 + c)
        a = b
        b = c
    # the windows that wrap around: (n-2, n-1, 0) and (n-1, 0, 1)
    if n >= 2:
        total += mix(a * -7046029254386353131 + b * -4417276706812531889 + c0)
        total += mix(b * -7046029254386353131 + c0 * -4417276706812531889 + c1)
    else:
        total += mix(c0 * -7046029254386353131 + c0 * -4417276706812531889 + c0)
    return total


@njit(cache=True)
def prefix_function(codes, fail):
    """Knuth-Morris-Pratt failure function of ``codes``, into ``fail``."""
    n = codes.shape[0]
    fail[0] = 0
    j = 0
    for i in range(1, n):
        while j > 0 and codes[i] != codes[j]:
            j = fail[j - 1]
        if codes[i] == codes[j]:
            j += 1
        fail[i] = j


@njit(cache=True)
def rotation_of(pattern, fail, text):
    """The index r with text[r:] + text[:r] == pattern (both cyclic sequences of one
    length), or -1: pattern searched in text read twice (Knuth-Morris-Pratt)."""
    n = pattern.shape[0]
    j = 0
    for i in range(2 * n - 1):
        c = text[i] if i < n else text[i - n]
        while j > 0 and c != pattern[j]:
            j = fail[j - 1]
        if c == pattern[j]:
            j += 1
        if j == n:
            return i - n + 1
    return -1


@njit(cache=True)
def ring_period(pos, vel, length, p, q, vq, m, k, max_steps, low_pos, low_vel):
    """Brent's cycle detection on configurations up to rotation, and a step at or before
    the transient (its state in ``low_pos``, ``low_vel``); see ``_numpy.ring_period``."""
    none = np.empty(0, np.int64)
    n = pos.shape[0]
    tp = pos.copy()
    tv = vel.copy()
    hp = pos.copy()
    hv = vel.copy()
    tcodes = np.empty(n, np.int64)
    hcodes = np.empty(n, np.int64)
    fail = np.empty(n, np.int64)
    tf = ring_codes(tp, tv, length, vq, tcodes)
    prefix_function(tcodes, fail)
    run(hp, hv, length, True, p, q, vq, m, k, 1, none, none)
    hf = ring_codes(hp, hv, length, vq, hcodes)
    power = 1
    lam = 1
    done = 1
    tortoise = 0
    before = 0
    while True:
        if hf == tf:
            r = rotation_of(tcodes, fail, hcodes)
            if r >= 0:
                break
        if done >= max_steps:
            return -1, 0, 0, 0
        if power == lam:
            if tortoise:
                low_pos[:] = tp
                low_vel[:] = tv
            before = tortoise
            tortoise = done
            tp[:] = hp
            tv[:] = hv
            tcodes[:] = hcodes
            tf = hf
            prefix_function(tcodes, fail)
            power *= 2
            lam = 0
        run(hp, hv, length, True, p, q, vq, m, k, 1, none, none)
        hf = ring_codes(hp, hv, length, vq, hcodes)
        lam += 1
        done += 1
    total = 0
    for i in range(n):
        total += hp[i] - tp[i]
    shift = (hp[r] - tp[0]) % length
    low = before if 2 * lam <= power else 0
    return lam, total, shift, low


@njit(cache=True)
def ring_transient(pos, vel, length, p, q, vq, m, k, period, max_steps):
    """The least t with T^(t + period) x a rotation of T^t x, ``pos``, ``vel`` left at
    T^t x; see ``_numpy.ring_transient``."""
    none = np.empty(0, np.int64)
    n = pos.shape[0]
    tp = pos
    tv = vel
    hp = pos.copy()
    hv = vel.copy()
    run(hp, hv, length, True, p, q, vq, m, k, period, none, none)
    tcodes = np.empty(n, np.int64)
    hcodes = np.empty(n, np.int64)
    fail = np.empty(n, np.int64)
    t = 0
    while True:
        if ring_codes(tp, tv, length, vq, tcodes) == ring_codes(hp, hv, length, vq, hcodes):
            prefix_function(tcodes, fail)
            if rotation_of(tcodes, fail, hcodes) >= 0:
                return t
        if t >= max_steps:
            return -1
        run(tp, tv, length, True, p, q, vq, m, k, 1, none, none)
        run(hp, hv, length, True, p, q, vq, m, k, 1, none, none)
        t += 1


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
