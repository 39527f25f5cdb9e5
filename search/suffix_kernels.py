"""The compiled kernels of ``search.suffix`` (numba): Theorem 2.1 on line jams by a
depth-first walk that extends a jam's prefix to the left, one particle at a time.

A *node* is a string from a particle (its first site) to the jam's leader at m, the leader
a particle with velocity < 1; every node is the prefix x[0, m] of the windows whose first
particle it starts with.  Its children prepend g >= 0 holes and one particle (velocity e,
g >= [e] so that (e:adm-pos) holds).  Per node the walk keeps what the prefixes' answers
need, updated from the parent's in O(1) or O(steps of one particle):

- the life-time (``kernels.lifetime``): a particle's motion depends only on the particles
  to its right, so the orbit of the node's particles is the parent's orbit plus the new
  first particle, simulated against the parent's first particle's trajectory (``traj``)
  until that particle leads the jam and reaches velocity 1 (its *ready* step R).  Then
  J(t) continues iff the new particle stands at the site behind it with velocity < 1
  (``lifetime``: ``pos[lead] == site and vel[lead] < q``); if it does, it leads until
  ready, R' = R + w (it stands right behind a particle, so room 0 has set its velocity
  to 0); if not, J(t) is empty after R + 1 steps whatever lies further left (*closed*).
  A node with no particle left of its first has life-time R + 1 (the loop of
  ``lifetime`` ends at lead < 0).  Two shortcuts, both exact: a trajectory is kept only
  until its particle stands still for good (``STILL``: from there until it leaves it
  stands), and the simulation stops once the new particle stands right behind it; a
  new particle that could not reach that site even driving freely is closed unsimulated.
- the corrected basin (``kernels.basin_corrected``): the largest particle site k <= n
  whose left neighbour q' arrives late, N_h(x[q', m]) + w(x_q') > W(x[k, m]); the test
  of k needs only x[q', m], so it is made when q' is prepended, in decreasing k, and the
  first k that passes is the basin of every descendant (*found*).  Until then the
  candidate is the node's first particle, with no particle before it in the prefix.
- the printed and shifted basins: ``kernels.basin_printed`` on the prefix itself.

A node whose life-time is closed and whose corrected basin is found answers the same for
every descendant (``prune``): when the claim holds there, the walk counts them
(``xcount[d]``, the admissible left extensions of d sites) instead of walking them; when
it fails it walks on, so every failure it reports is a prefix it met.

Instances of a layer of L sites are the prefixes of length L (``visit``); ``search.suffix``
combines them with the right completions of shorter prefixes.  Every answer here is
tested against the spec (tests/fast/test_search_suffix.py).
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from .kernels import NONE, basin_printed, ceil_div

# the fields of a node (a row of ``node``)
U = 0  # distance of the node's first particle from the leader m (the node has U + 1 sites)
E = 1  # the first particle's velocity (units 1/q)
OPEN = 2  # 1: J(t) reaches the first particle as leader; 0: closed
RDY = 3  # OPEN: the step at which the first particle, leading, reaches velocity 1
LIFE = 4  # closed: the life-time
JAM = 5  # 1: the node is the jam itself (contiguous particles of velocity < 1)
NREL = 6  # distance of the jam's first site n from m
BF = 7  # 1: the corrected basin is found (the same for every descendant)
BW = 8  # BF: its weight W(x[k, m])
G = 9  # the walk: the next child's number of holes
EV = 10  # the walk: the next child's velocity
STILL = 11  # OPEN: the first particle stands at traj[STILL] from step STILL until it leaves
FIELDS = 12
#: The fields of ``acc``: instances, failures, trace rows, seeds, particle steps simulated
#: by ``push``, nodes pushed.
ACC = 6


@njit(cache=True)
def new_state(length, p, q):
    """The walk's arrays for prefixes of ``length`` sites: nodes, trajectories (a jam of
    k particles lives at most w k steps), the prefix string, and wt[x] = w(x) =
    ceil((1 - x)/a) for x = 0, 1/q, ..., 1 (wt[0] = w)."""
    w = ceil_div(q, p)
    node = np.zeros((length, FIELDS), np.int64)
    traj = np.zeros((length, w * length + 3), np.int64)
    s = np.full(length, -1, np.int64)
    wt = np.empty(q + 1, np.int64)
    for e in range(q + 1):
        wt[e] = ceil_div(q - e, p)
    return node, traj, s, wt


@njit(cache=True)
def set_root(node, traj, wt, e):
    """Depth 0: the leader alone, velocity e < q; it stands still and leads from step 0."""
    node[0, U] = 0
    node[0, E] = e
    node[0, OPEN] = 1
    ready = wt[e] - 1
    node[0, RDY] = ready
    node[0, LIFE] = 0
    node[0, JAM] = 1
    node[0, NREL] = 0
    node[0, BF] = 0
    node[0, BW] = 0
    node[0, STILL] = 0
    traj[0, 0] = 0


@njit(cache=True)
def spell(node, s, d, length):
    """The string of node d into s[length - 1 - U[d]:] (the sites before it untouched)."""
    for i in range(length - 1 - node[d, U], length):
        s[i] = -1
    for j in range(d + 1):
        s[length - 1 - node[j, U]] = node[j, E]


@njit(cache=True, inline="always")
def push(node, traj, wt, d, g, e, p, q):
    """Node d + 1: node d with g holes and a particle of velocity e prepended; the number
    of steps of the new particle simulated."""
    w = wt[0]
    wm = wt[node[0, E]]
    u = node[d, U] + g + 1
    k = d + 1
    node[k, U] = u
    node[k, E] = e
    jam = node[d, JAM] == 1 and g == 0
    node[k, JAM] = 1 if jam else 0
    node[k, NREL] = u if jam else node[d, NREL]
    # the corrected basin: k = node d's first particle, q' = the new one
    if node[d, BF] == 1:
        node[k, BF] = 1
        node[k, BW] = node[d, BW]
    elif jam:
        node[k, BF] = 0
        node[k, BW] = 0
    else:
        count = d + 1  # N_p(x[k, m])
        weight = w * (count - 1) + wm
        holes = (u + 1) - (count + 1)  # N_h(x[q', m])
        if holes + wt[e] > weight:
            node[k, BF] = 1
            node[k, BW] = weight
        else:
            node[k, BF] = 0
            node[k, BW] = 0
    # the life-time: the new particle against the trajectory of node d's first
    if node[d, OPEN] == 0:
        node[k, OPEN] = 0
        node[k, LIFE] = node[d, LIFE]
        return 0
    ready = node[d, RDY]
    still = node[d, STILL]
    wall = traj[d, still]  # where node d's first particle stands from step ``still`` on
    pos = -u
    # Driving freely (velocity min(e + t a, 1), one site per step from then on) it is at
    # -u + max(0, ready + 1 - ceil((1 - e)/a)) after ready + 1 steps, and never ahead of
    # that; if that is short of the site behind the leader, J(t) ends after ready + 1.
    if pos + max(0, ready + 1 - wt[e]) < wall - 1:
        node[k, OPEN] = 0
        node[k, LIFE] = ready + 1
        return 0
    vel = e
    traj[k, 0] = pos
    for t in range(ready + 1):
        if vel >= q:  # [x] = 1 (x <= v = 1)
            pos += 1
        ahead = traj[d, t + 1] if t + 1 < still else wall
        # A: min(x + a, room, 1), and room >= 1 never binds (x + a is capped at v = 1)
        vel = 0 if ahead - pos <= 1 else min(vel + p, q)
        traj[k, t + 1] = pos
        if t + 1 >= still and pos == wall - 1:
            # right behind a particle that stands until it leaves at ready + 1: the new
            # one stands too (room 0, velocity 0), and then leads until it is ready
            node[k, OPEN] = 1
            node[k, RDY] = ready + wt[0]
            node[k, STILL] = t + 1
            return t + 1
    node[k, OPEN] = 0  # not behind it when it leaves (e:jam-def1 fails at the site)
    node[k, LIFE] = ready + 1
    return ready + 1


@njit(cache=True)
def less(cand, particles, n, best):
    """(particles, cand, n) < best (best[0] = particles, -1 none; best[1] = n; best[2:] the
    string), strings compared lexicographically (hole -1 < 0 < ... < q)."""
    if best[0] < 0 or particles < best[0]:
        return True
    if particles > best[0]:
        return False
    for i in range(cand.shape[0]):
        if cand[i] != best[2 + i]:
            return cand[i] < best[2 + i]
    return n < best[1]


@njit(cache=True, inline="always")
def visit(node, s, wt, d, length, p, q, cond, prune, xcount, acc, best, trace_i, trace_s):
    """Account for node d: 1 to walk its children, 0 when it is answered: a prefix of
    ``length`` sites, or (``prune``) a closed node with its corrected basin found whose
    claim holds, which answers every descendant the same; a closed node whose claim fails
    is walked on, so the least failure is always a prefix met here.  ``acc``: instances,
    failures, trace rows, seeds, and (``walk``) the particle steps simulated and the nodes
    pushed."""
    ell = node[d, U] + 1
    closed = prune and cond == 2 and node[d, OPEN] == 0 and node[d, BF] == 1
    if not closed and ell < length:
        return 1
    w = wt[0]
    life = node[d, RDY] + 1 if node[d, OPEN] == 1 else node[d, LIFE]
    if life > w * length:
        life = NONE
    m = ell - 1
    n = m - node[d, NREL]
    tracing = trace_i.shape[0] > 0
    if tracing or cond != 2:
        spell(node, s, d, length)
    if cond == 2:
        weight = node[d, BW] if node[d, BF] == 1 else w * d + wt[node[0, E]]
    else:
        _, _, weight = basin_printed(s[length - ell :], n, m, p, q, cond == 1)
    ok = life != NONE and life == weight
    if ell < length:  # closed and pruned
        if not ok:
            return 1
        acc[0] += xcount[length - ell]
        return 0
    acc[0] += 1
    if tracing:
        row = acc[2]
        if row < trace_i.shape[0]:
            trace_i[row, 0] = n
            trace_i[row, 1] = life
            trace_i[row, 2] = weight
            trace_i[row, 3] = 1 if ok else 0
            for i in range(length):
                trace_s[row, i] = s[i]
        acc[2] += 1
    if not ok:
        acc[1] += 1
        spell(node, s, d, length)
        if less(s, d + 1, n, best):
            best[0] = d + 1
            best[1] = n
            for i in range(length):
                best[2 + i] = s[i]
    return 0


@njit(cache=True, inline="always")
def next_child(node, d, length, q):
    """The next child (g, e) of node d in the walk's order, or (-1, -1) when none is left;
    velocity 1 forces a hole ahead (e:adm-pos), so (0, q) is skipped."""
    while True:
        g = node[d, G]
        e = node[d, EV]
        if node[d, U] + g + 1 > length - 1:
            return -1, -1
        if e >= q:
            node[d, G] = g + 1
            node[d, EV] = 0
        else:
            node[d, EV] = e + 1
        if g > 0 or e < q:
            return g, e


@njit(cache=True)
def walk(
    node, traj, s, wt, base, stop, length, p, q, cond, prune, xcount, acc, best, trace_i,
    trace_s, emit_u, emit_e,
):  # fmt: skip
    """Every descendant of node ``base`` (set up), depth first; a node of depth ``stop``
    that needs walking is emitted as a seed (its particles' U and E) instead."""
    if visit(node, s, wt, base, length, p, q, cond, prune, xcount, acc, best, trace_i,
             trace_s) == 0:  # fmt: skip
        return
    node[base, G] = 0
    node[base, EV] = 0
    d = base
    while True:
        g, e = next_child(node, d, length, q)
        if g < 0:
            if d == base:
                return
            d -= 1
            continue
        acc[4] += push(node, traj, wt, d, g, e, p, q)
        acc[5] += 1
        k = d + 1
        if visit(node, s, wt, k, length, p, q, cond, prune, xcount, acc, best, trace_i,
                 trace_s) == 0:  # fmt: skip
            continue
        if k == stop:
            row = acc[3]
            if row < emit_u.shape[0]:
                for j in range(k + 1):
                    emit_u[row, j] = node[j, U]
                    emit_e[row, j] = node[j, E]
            acc[3] += 1
            continue
        node[k, G] = 0
        node[k, EV] = 0
        d = k


@njit(cache=True)
def phase_one(length, p, q, cond, prune, stop, xcount, acc, best, trace_i, trace_s, emit_u,
              emit_e):  # fmt: skip
    """Every root (a leader of velocity 0..q-1), walked down to depth ``stop``."""
    node, traj, s, wt = new_state(length, p, q)
    for e in range(q):
        set_root(node, traj, wt, e)
        walk(node, traj, s, wt, 0, stop, length, p, q, cond, prune, xcount, acc, best, trace_i,
             trace_s, emit_u, emit_e)  # fmt: skip


@njit(cache=True)
def replay(node, traj, wt, seed_u, seed_e, p, q):
    """Set up the node of a seed (its particles from the leader leftwards); its depth."""
    set_root(node, traj, wt, seed_e[0])
    depth = seed_u.shape[0]
    for j in range(1, depth):
        push(node, traj, wt, j - 1, seed_u[j] - seed_u[j - 1] - 1, seed_e[j], p, q)
    return depth - 1


@njit(cache=True, parallel=True)
def phase_two(seeds_u, seeds_e, length, p, q, cond, prune, xcount, out_acc, out_best):
    """The seeds' subtrees, block b taking seeds b, b + B, b + 2B, ... (B blocks, so that
    both cores get long and short subtrees alike); per block its instances, failures and
    least failure."""
    blocks = out_acc.shape[0]
    total = seeds_u.shape[0]
    for b in prange(blocks):
        node, traj, s, wt = new_state(length, p, q)
        acc = np.zeros(ACC, np.int64)
        best = np.full(length + 2, -1, np.int64)
        none_i = np.zeros((0, 4), np.int64)
        none_s = np.zeros((0, length), np.int64)
        none_e = np.zeros((0, 1), np.int64)
        for i in range(b, total, blocks):
            base = replay(node, traj, wt, seeds_u[i], seeds_e[i], p, q)
            walk(node, traj, s, wt, base, length + 1, length, p, q, cond, prune, xcount, acc,
                 best, none_i, none_s, none_e, none_e)  # fmt: skip
        out_acc[b, 0] = acc[0]
        out_acc[b, 1] = acc[1]
        for i in range(length + 2):
            out_best[b, i] = best[i]
