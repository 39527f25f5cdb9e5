"""The exhaustive engine's compiled kernels (numba), vectorised over instances.

Each kernel is an independent encoding of a spec definition, on the integer strings of
``search.enumerate`` (``e = x q``, -1 a hole; a = p/q, v = vq/q), and each is tested
against the spec on every small instance (tests/slow/test_search_exhaustive_kernels.py):

- ``fill``: the strings of a rank range (the enumeration's unranking);
- ``jam_counts`` / ``jam_fill``: the jams of each string (e:jam-def1)-(e:jam-def2);
- ``line_step``: T = A o sigma (e:maps) on the particles of a line window;
- ``lifetime``: the life-time of a jam as ``spec.lifetime`` counts it (``spec.jam_history``
  tracking, horizon w (m + 1));
- ``basin_printed`` / ``basin_corrected``: the basin's first site by Theorem 2.1's
  algorithm (``spec.basin_by_theorem``; "shifted" as ``proofs.lifetimes.basin_shifted``)
  and by the corrected theorem (``proofs.lifetimes.basin_corrected``, docs/ERRATA.md E7);
- ``theorem_2_1``: per instance (window, jam): life-time, basin and W(BA);
- ``ring_*``: rings (admissibility after T, the rotation filter).

This module imports numba; the engine imports it only when a search runs.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

#: Codes of ``theorem_2_1``'s ``cond``.
CONDS = {"printed": 0, "shifted": 1, "corrected": 2}
#: ``lifetime`` of a jam that outlives the horizon (the spec's None).
NONE = -(2**62)


def compiled():  # the module itself: the kernels, for callers that import lazily
    import sys

    return sys.modules[__name__]


# --- the enumeration ---------------------------------------------------------------------


@njit(cache=True)
def unrank_into(row, rank, allowed, table, offsets, q):
    """``row`` = the string of ``rank`` (see ``enumerate.unrank``, its Python reference)."""
    seg = 0
    while rank >= offsets[seg + 1]:
        seg += 1
    r = rank - offsets[seg]
    h = 0
    symbols = allowed.shape[2]
    for i in range(row.shape[0]):
        for s in range(symbols):
            if allowed[seg, i, s] == 0:
                continue
            if s == 0:
                nh = h - 1 if h > 0 else 0
            elif h != 0:
                continue
            else:
                nh = (s - 1) // q
            here = table[seg, i + 1, nh]
            if r < here:
                row[i] = s - 1
                h = nh
                break
            r -= here


@njit(cache=True, parallel=True)
def fill(out, start, allowed, table, offsets, q):
    """Row b of ``out`` = the string of rank start + b."""
    for b in prange(out.shape[0]):
        unrank_into(out[b], start + b, allowed, table, offsets, q)


@njit(cache=True, parallel=True)
def least_rotations(x):
    """1 where the ring x[b] is the lexicographically least of its rotations, else 0."""
    rows, length = x.shape
    out = np.ones(rows, np.uint8)
    for b in prange(rows):
        for r in range(1, length):
            for i in range(length):
                c = x[b, (i + r) % length]
                if c != x[b, i]:
                    if c < x[b, i]:
                        out[b] = 0
                    break
            if out[b] == 0:
                break
    return out


@njit(cache=True, parallel=True)
def particle_counts(x):
    rows, length = x.shape
    out = np.zeros(rows, np.int64)
    for b in prange(rows):
        c = 0
        for i in range(length):
            if x[b, i] >= 0:
                c += 1
        out[b] = c
    return out


# --- jams (e:jam-def1)-(e:jam-def2) ----------------------------------------------------------


@njit(cache=True, inline="always")
def site_of(row, i, ring):
    """x_i: on a ring modulo its length, on the line a hole outside the window."""
    length = row.shape[0]
    if ring:
        return row[i % length]
    if 0 <= i < length:
        return row[i]
    return -1


@njit(cache=True)
def row_jams(row, ring, q, ns, ms, write):
    """The jams (n, m) of one string in increasing n (as ``spec.jams``); their number."""
    length = row.shape[0]
    found = 0
    for n in range(length):
        e = site_of(row, n, ring)
        if not (0 <= e < q) or site_of(row, n - 1, ring) >= 0:
            continue
        m = n
        while m + 1 < n + length:
            f = site_of(row, m + 1, ring)
            if 0 <= f < q:
                m += 1
            else:
                break
        f = site_of(row, m + 1, ring)
        if f < 0 or f >= q:
            if write:
                ns[found] = n
                ms[found] = m
            found += 1
    return found


@njit(cache=True, parallel=True)
def jam_counts(x, ring, q):
    rows = x.shape[0]
    out = np.zeros(rows, np.int64)
    none = np.empty(0, np.int64)
    for b in prange(rows):
        out[b] = row_jams(x[b], ring, q, none, none, False)
    return out


@njit(cache=True, parallel=True)
def jam_fill(x, ring, q, starts, rows_out, ns, ms):
    """Instance j of row b (starts[b] <= j < starts[b + 1]): rows_out[j] = b, (ns, ms)."""
    for b in prange(x.shape[0]):
        s = starts[b]
        k = row_jams(x[b], ring, q, ns[s:], ms[s:], True)
        for j in range(s, s + k):
            rows_out[j] = b


# --- T on the line, the life-time, the basins (Section 2) --------------------------------


@njit(cache=True, inline="always")
def line_step(pos, vel, count, p, q, vq):
    """(e:maps) T in place on ``count`` particles of the line (sorted sites ``pos``,
    velocities ``vel`` in units 1/q): sigma moves each by [x_i]; A sets
    x_i = min(x_i + a, i_+ - i - 1, v), the last particle having no i_+."""
    if count == 0:
        return
    cur = pos[0] + vel[0] // q
    for i in range(count - 1):
        nxt = pos[i + 1] + vel[i + 1] // q
        vel[i] = min(vel[i] + p, (nxt - cur - 1) * q, vq)
        pos[i] = cur
        cur = nxt
    pos[count - 1] = cur
    vel[count - 1] = min(vel[count - 1] + p, vq)


@njit(cache=True, inline="always")
def ceil_div(num, den):
    return -((-num) // den)


@njit(cache=True)
def lifetime(row, m, p, q, vq, pos, vel):
    """``spec.lifetime`` of the jam led by site m (horizon w (m + 1)), or NONE: the number
    of t = 0, 1, ... with J(t) non-empty, J(t+1) led by m(t) while that particle stays a
    jam site (0 <= x < 1) and otherwise by the particle at m(t) - 1 if it is one.

    Only the particles up to the current leader are moved: the leader stands still
    (velocity < 1) and the particle ahead of it is at least 2 sites on (x_{m+1} is a hole
    or has velocity >= 1, e:jam-def2, and a leader that leaves moves >= 1 site), so its
    room is >= 1 and A gives it min(x + a, v) whatever lies ahead; nothing ahead of the
    leader reaches the particles behind it before it leaves.  Tested against the spec."""
    count = 0
    for i in range(m + 1):
        if row[i] >= 0:
            pos[count] = i
            vel[count] = row[i]
            count += 1
    lead = count - 1  # the particle at m
    limit = ceil_div(q, p) * (m + 1)
    site = m
    alive = 0
    for _ in range(limit + 1):
        alive += 1
        # T on particles 0..lead; the leader moves [x] = 0 and has room >= 1
        cur = pos[0] + vel[0] // q
        for i in range(lead):
            nxt = pos[i + 1] + vel[i + 1] // q
            vel[i] = min(vel[i] + p, (nxt - cur - 1) * q, vq)
            pos[i] = cur
            cur = nxt
        vel[lead] = min(vel[lead] + p, vq)
        if not vel[lead] < q:
            site -= 1
            lead -= 1
            if not (lead >= 0 and pos[lead] == site and vel[lead] < q):
                break
    return alive if alive <= limit else NONE


@njit(cache=True, inline="always")
def value_at(row, i, q):
    """x_i in units 1/q on the line, a hole (-1) as -q."""
    if 0 <= i < row.shape[0] and row[i] >= 0:
        return row[i]
    return -q


@njit(cache=True)
def basin_printed(row, n, m, p, q, shifted):
    """``spec.basin_by_theorem``: the largest k <= n with (eq:life-time-h)
    N_h(x[k, m]) + 1 = W(x[k, m]) and (eq:life-cond) x_{k-1} < 1 - a, x_{k-2} < 1 - 2a
    (``shifted``: < 1), searched down to -(W(x[0, m]) + 1); returns (found, k, W(x[k, m]))
    and, when nothing is found, (0, 0, W(x[0, m])) (the footnote's whole left tail)."""
    w = ceil_div(q, p)
    wm = ceil_div(q - row[m], p)
    before = 0
    for i in range(m):
        if row[i] >= 0:
            before += 1
    whole = w * before + wm
    tail = whole + 1
    np_k = 0  # N_p(x[k, m - 1])
    for i in range(n, m):
        if row[i] >= 0:
            np_k += 1
    second = q if shifted else q - 2 * p
    for k in range(n, min(n, 0) - tail - 1, -1):
        if k < n and 0 <= k < row.shape[0] and row[k] >= 0:
            np_k += 1
        holes = (m - k + 1) - (np_k + 1)
        weight = w * np_k + wm
        if holes + 1 != weight:
            continue
        if value_at(row, k - 1, q) < q - p and value_at(row, k - 2, q) < second:
            return 1, k, weight
    return 0, 0, whole


@njit(cache=True)
def basin_corrected(row, n, m, p, q):
    """``proofs.lifetimes.basin_corrected``: the largest particle site k <= n whose nearest
    particle q' < k, if any, has N_h(x[q', m]) + w(x_q') > W(x[k, m]); returns
    (1, k, W(x[k, m])), or (0, 0, 0) when no particle lies at or before n."""
    w = ceil_div(q, p)
    wm = ceil_div(q - row[m], p)
    top = min(n, row.shape[0] - 1)
    after = 0  # N_p(x[i + 1, m])
    for i in range(top + 1, m + 1):
        if row[i] >= 0:
            after += 1
    for i in range(top, -1, -1):
        if row[i] < 0:
            continue
        here = after + 1  # N_p(x[i, m])
        weight = w * (here - 1) + wm
        left = i - 1
        while left >= 0 and row[left] < 0:
            left -= 1
        if left < 0:
            return 1, i, weight
        holes = (m - left + 1) - (here + 1)
        if holes + ceil_div(q - row[left], p) > weight:
            return 1, i, weight
        after = here
    return 0, 0, 0


@njit(cache=True, parallel=True)
def theorem_2_1(x, rows, ns, ms, p, q, vq, cond, life, found, first, basin_weight):
    """Per instance j (window x[rows[j]], jam (ns[j], ms[j])): the life-time by dynamics
    (``lifetime``), and the basin's first site and weight by ``cond`` (CONDS)."""
    total = rows.shape[0]
    length = x.shape[1]
    blocks = (total + 1023) // 1024
    for blk in prange(blocks):
        pos = np.empty(length, np.int64)
        vel = np.empty(length, np.int64)
        for j in range(blk * 1024, min(total, blk * 1024 + 1024)):
            row = x[rows[j]]
            n, m = ns[j], ms[j]
            life[j] = lifetime(row, m, p, q, vq, pos, vel)
            if cond == 2:
                f, k, wt = basin_corrected(row, n, m, p, q)
            else:
                f, k, wt = basin_printed(row, n, m, p, q, cond == 1)
            found[j] = f
            first[j] = k
            basin_weight[j] = wt


@njit(cache=True, parallel=True)
def theorem_2_1_fused(start, stop, allowed, table, offsets, p, q, vq, cond, out):
    """``theorem_2_1`` fused with the enumeration: for the line strings of ranks
    start..stop-1 (``unrank_into``), every jam (``row_jams``), the claim tau(J) = W(BA(J))
    as ``path_theorem_2_1`` decides it.  ``out`` (blocks, 6): per block of 1024 ranks the
    instances, the failures and the least failure (particles, rank, n, m; rank -1 if none),
    least by fewer particles, then smaller rank, then smaller n."""
    length = allowed.shape[1]
    total = stop - start
    blocks = (total + 1023) // 1024
    for blk in prange(blocks):
        row = np.empty(length, np.int64)
        pos = np.empty(length, np.int64)
        vel = np.empty(length, np.int64)
        ns = np.empty(length, np.int64)
        ms = np.empty(length, np.int64)
        count = 0
        fails = 0
        best_p, best_r, best_n, best_m = 0, -1, 0, 0
        for rank in range(start + blk * 1024, min(stop, start + blk * 1024 + 1024)):
            unrank_into(row, rank, allowed, table, offsets, q)
            k = row_jams(row, False, q, ns, ms, True)
            particles = 0
            for i in range(length):
                if row[i] >= 0:
                    particles += 1
            for j in range(k):
                n, m = ns[j], ms[j]
                life = lifetime(row, m, p, q, vq, pos, vel)
                if cond == 2:
                    f, _, wt = basin_corrected(row, n, m, p, q)
                else:
                    f, _, wt = basin_printed(row, n, m, p, q, cond == 1)
                count += 1
                ok = life != NONE and life == wt and (f == 1 or cond != 2)
                if not ok:
                    fails += 1
                    if best_r < 0 or particles < best_p:
                        best_p, best_r, best_n, best_m = particles, rank, n, m
        out[blk, 0] = count
        out[blk, 1] = fails
        out[blk, 2] = best_p
        out[blk, 3] = best_r
        out[blk, 4] = best_n
        out[blk, 5] = best_m


def fused_theorem_2_1(lay, start, stop, cond):
    """(instances, failures, least failure (particles, rank, (n, m)) or None) of
    ``path_theorem_2_1`` on the line layer ``lay``, ranks start..stop-1, without
    materialising the windows or jams (blocks merged in rank order, so the same least)."""
    from .enumerate import segment_arrays

    allowed, _, table, offsets = segment_arrays(lay)
    blocks = (stop - start + 1023) // 1024
    out = np.zeros((blocks, 6), np.int64)
    if blocks:
        grid = lay.grid
        theorem_2_1_fused(
            start, stop, allowed, table, offsets, grid.p, grid.q, grid.vq, CONDS[cond], out
        )
    least = None
    for particles, rank, n, m in out[:, 2:].tolist():
        if rank >= 0 and (least is None or particles < least[0]):
            least = (particles, rank, (n, m))
    return int(out[:, 0].sum()), int(out[:, 1].sum()), least


# --- rings -----------------------------------------------------------------------------------


@njit(cache=True)
def ring_violation(row, q, vq):
    """Whether the ring ``row`` breaks (e:adm-pos): an entry outside {-1} u [0, vq], or a
    particle whose [x_i] reaches the next particle (cyclically; a lone particle its own
    successor one period on)."""
    length = row.shape[0]
    first = -1
    prev = -1
    for s in range(length):
        e = row[s]
        if e < -1 or e > vq:
            return True
        if e >= 0:
            if prev >= 0 and prev + row[prev] // q >= s:
                return True
            if first < 0:
                first = s
            prev = s
    return prev >= 0 and prev + row[prev] // q >= first + length


@njit(cache=True, parallel=True)
def ring_admissible(x, q, vq):
    """1 where the ring x[b] is admissible (e:adm-pos), else 0."""
    out = np.zeros(x.shape[0], np.uint8)
    for b in prange(x.shape[0]):
        out[b] = 0 if ring_violation(x[b], q, vq) else 1
    return out


# --- fast paths (``paper.claims.FastPath``): one int8 per instance, 1 holds / 0 fails ----------


def path_theorem_2_1(batch, cond):
    """Theorem 2.1 (t:life-time) on line jams: ``spec.lifetime`` (x, n, m, a, v) equals
    W(BA) by ``cond``: "printed" and "shifted" as ``spec.lifetime_by_theorem`` (the whole
    left tail W(x[0, m]) when the algorithm finds no k), "corrected" W(x[k, m]) with k of
    ``basin_corrected``.  A jam that outlives the horizon (v < 1) fails."""
    from blank_traffic.spec import ModelError

    if batch.boundary != "line" or batch.jams is None:
        raise ModelError("the Theorem 2.1 fast path needs line windows with one jam each")
    total = len(batch.rows)
    life = np.empty(total, np.int64)
    found = np.empty(total, np.int64)
    first = np.empty(total, np.int64)
    weight = np.empty(total, np.int64)
    ns = np.ascontiguousarray(batch.jams[:, 0])
    ms = np.ascontiguousarray(batch.jams[:, 1])
    theorem_2_1(
        batch.windows,
        batch.rows,
        ns,
        ms,
        batch.p,
        batch.q,
        batch.vq,
        CONDS[cond],
        life,
        found,
        first,
        weight,
    )
    holds = (life != NONE) & (life == weight)
    if cond == "corrected":
        holds &= found == 1
    return holds.astype(np.int8)


@njit(cache=True, parallel=True)
def ring_order_kept(x, q):
    """1 where sigma keeps the cyclic order of the particles of ring x[b]: consecutive
    particles i < i_+ (unwrapped) land on i + [x_i] < i_+ + [x_{i_+}], else 0."""
    rows, length = x.shape
    out = np.ones(rows, np.uint8)
    for b in prange(rows):
        first = -1
        prev = -1
        for s in range(length):
            if x[b, s] >= 0:
                if prev >= 0 and not prev + x[b, prev] // q < s + x[b, s] // q:
                    out[b] = 0
                if first < 0:
                    first = s
                prev = s
        if prev >= 0 and prev != first:
            if not prev + x[b, prev] // q < first + length + x[b, first] // q:
                out[b] = 0
    return out


@njit(cache=True, parallel=True)
def line_admissible_after_step(x, p, q, vq):
    """1 where T x[b] (``line_step``) is admissible on the line (e:adm-pos), else 0."""
    rows, length = x.shape
    out = np.zeros(rows, np.uint8)
    for b in prange(rows):
        pos = np.empty(length, np.int64)
        vel = np.empty(length, np.int64)
        count = 0
        for i in range(length):
            if x[b, i] >= 0:
                pos[count] = i
                vel[count] = x[b, i]
                count += 1
        line_step(pos, vel, count, p, q, vq)
        ok = 1
        for c in range(count):
            if vel[c] < 0 or vel[c] > vq:
                ok = 0
            if c + 1 < count and not pos[c] + vel[c] // q < pos[c + 1]:
                ok = 0
        out[b] = ok
    return out


@njit(cache=True, parallel=True)
def line_order_kept(x, q):
    """1 where sigma moves the particles of the line window x[b] to distinct sites in the
    same order (i + [x_i] < i_+ + [x_{i_+}] for neighbours), else 0."""
    rows, length = x.shape
    out = np.ones(rows, np.uint8)
    for b in prange(rows):
        prev = -1
        for s in range(length):
            if x[b, s] >= 0:
                if prev >= 0 and not prev + x[b, prev] // q < s + x[b, s] // q:
                    out[b] = 0
                prev = s
    return out


def path_adm_preservation(batch):
    """(e:adm-pos) is kept by T: T x is admissible (rings: ``impl.batch_run``; line
    windows: ``line_step``)."""
    from blank_traffic.spec import ModelError

    if batch.jams is not None:
        raise ModelError("the admissibility fast path takes one instance per configuration")
    if batch.boundary == "line":
        return line_admissible_after_step(batch.windows, batch.p, batch.q, batch.vq)[
            batch.rows
        ].astype(np.int8)
    from blank_traffic.impl import batch_run

    after = batch_run(batch.windows, batch.p, batch.q, batch.vq, 1, check=False)
    return ring_admissible(after, batch.q, batch.vq)[batch.rows].astype(np.int8)


def path_order_kept(batch):
    """sigma (e:maps) moves every particle without collision, keeping their order."""
    from blank_traffic.spec import ModelError

    if batch.jams is not None:
        raise ModelError("the particle-order fast path takes one instance per configuration")
    kept = line_order_kept if batch.boundary == "line" else ring_order_kept
    return kept(batch.windows, batch.q)[batch.rows].astype(np.int8)


@njit(cache=True, parallel=True)
def lifetime_work(x, rows, ms, p, q):
    """The particle updates ``lifetime`` performs on these instances (for the bench: the
    engine's work in the unit its inner loop costs), and the steps it runs."""
    total = rows.shape[0]
    updates = np.zeros(total, np.int64)
    steps = np.zeros(total, np.int64)
    length = x.shape[1]
    for j in prange(total):
        pos = np.empty(length, np.int64)
        vel = np.empty(length, np.int64)
        row = x[rows[j]]
        m = ms[j]
        count = 0
        for i in range(m + 1):
            if row[i] >= 0:
                pos[count] = i
                vel[count] = row[i]
                count += 1
        lead = count - 1
        limit = ceil_div(q, p) * (m + 1)
        site = m
        for _ in range(limit + 1):
            steps[j] += 1
            updates[j] += lead + 1
            cur = pos[0] + vel[0] // q
            for i in range(lead):
                nxt = pos[i + 1] + vel[i + 1] // q
                vel[i] = min(vel[i] + p, (nxt - cur - 1) * q, q)
                pos[i] = cur
                cur = nxt
            vel[lead] = min(vel[lead] + p, q)
            if not vel[lead] < q:
                site -= 1
                lead -= 1
                if not (lead >= 0 and pos[lead] == site and vel[lead] < q):
                    break
    return updates.sum(), steps.sum()
