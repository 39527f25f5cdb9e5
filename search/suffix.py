"""Theorem 2.1's exhaustive search by shared suffixes (issue 19, section 3): the layers of
``search.exhaustive`` for the fast path ``theorem_2_1`` on line windows with v = 1, the
same instances, counts and least counterexample as the fused kernel, from far less work.

Two facts make the work shared (both tested against the spec, tests/fast/test_search_suffix.py):

1. The answer of an instance (window x, jam x[n, m]) depends only on the prefix x[0, m]:
   the life-time moves only the particles up to the jam's leader (``kernels.lifetime``),
   and every basin reads x[k, m] with k <= n and the sites just before k.  A window of L
   sites is a prefix P = x[0, m] (first site a particle, last the jam's leader, velocity
   < 1) followed by a *right completion* R of L - m - 1 sites (empty, or R_0 a hole or a
   particle of velocity >= 1, ending with a particle), and every such pair is an
   admissible window with that jam, once.  So a layer's instances are
   sum over l <= L of prefixes(l) x completions(L - l), and so are its failures; a prefix
   is evaluated once, in the layer of its own length, and remembered (``Progressing.memo``).
2. A particle's motion depends only on the particles ahead of it: prefixes are walked depth
   first from the leader leftwards, the orbit of a suffix shared by all its extensions,
   each new particle simulated once against its right neighbour's trajectory
   (``search.suffix_kernels``; a node whose life-time and corrected basin are settled,
   and where the claim holds, answers its whole subtree, counted without walking it).

The least failing instance of a layer (the engine's order: fewer particles, then the
window lexicographically, then n) is, over the failing prefixes P of each length l, P
followed by the least right completion of L - l sites (``least_completion``): a longer
completion adds particles or a larger string, never a smaller one.  Its rank in the layer
(``rank``) is what ``exhaustive.Found`` carries.

Imported by ``search.exhaustive`` only when a fast path runs (numpy and numba installed).
"""

from __future__ import annotations

from functools import cache
from typing import Any

from blank_traffic.paper.claims import Claim
from blank_traffic.spec import ModelError

from . import enumerate as en

#: The kernels' ``cond`` codes (``kernels.CONDS``).
CONDS = {"printed": 0, "shifted": 1, "corrected": 2}
#: Depth (particles - 1) at which the walk's subtrees are handed to both cores as seeds.
SEED_DEPTH = 5
#: Seeds per call of the parallel kernel (between budget checks).
SEED_CHUNK = 1 << 13
#: Blocks of seeds per call (strided, so both cores get long and short subtrees alike).
BLOCKS = 64


def applies(claim: Claim, lay: en.Layer) -> bool:
    """Whether the layer runs here: the claim's fast path is Theorem 2.1's, on line jams,
    v = 1 (a particle of velocity 1 forces one hole, and a jam's leader is never blocked)."""
    path = claim.batch
    return (
        path is not None
        and path.name == "theorem_2_1"
        and len(path.args) == 1
        and path.args[0] in CONDS
        and lay.boundary == "line"
        and claim.domain.jam_claim
        and lay.grid.vq == lay.grid.q
    )


# --- counting completions and the least of them ------------------------------------------------


def allowed_sites(
    length: int, grid: en.Grid, first: Any, last: Any
) -> tuple[tuple[bool, ...], ...]:
    """``enumerate``'s ``allowed[i][s]`` for strings of ``length`` sites (symbols as there:
    0 a hole, 1 + k velocity k/q) with symbol s allowed first when ``first(s)``, last when
    ``last(s)``."""
    return tuple(
        tuple((i > 0 or first(s)) and (i < length - 1 or last(s)) for s in range(grid.symbols))
        for i in range(length)
    )


def strings(length: int, grid: en.Grid, first: Any, last: Any, end: Any) -> int:
    """The admissible strings of ``length`` sites (``allowed_sites``) ending in a state h
    (holes still forced) with ``end(h)``, from state 0: ``enumerate.completions``' count."""
    ends = tuple(bool(end(h)) for h in range(grid.forced + 1))
    return en.completions(allowed_sites(length, grid, first, last), ends, grid)[0][0]


def least(length: int, grid: en.Grid, first: Any, last: Any, end: Any) -> tuple[int, ...] | None:
    """The least such string in the engine's order (fewest particles, then lexicographic),
    as entries (-1 a hole, else x q); None if there is none."""
    states = grid.forced + 1
    inf = length + 1
    ok = allowed_sites(length, grid, first, last)

    # fewest[i][h]: the fewest particles on sites i..length-1 from state h
    fewest = [[inf] * states for _ in range(length + 1)]
    fewest[length] = [0 if end(h) else inf for h in range(states)]
    for i in range(length - 1, -1, -1):
        for h in range(states):
            for s in range(grid.symbols):
                nh = en.next_state(h, s, grid) if ok[i][s] else None
                if nh is not None:
                    fewest[i][h] = min(fewest[i][h], fewest[i + 1][nh] + (s > 0))
    if fewest[0][0] >= inf:
        return None
    out, h, need = [], 0, fewest[0][0]
    for i in range(length):
        for s in range(grid.symbols):
            nh = en.next_state(h, s, grid) if ok[i][s] else None
            if nh is not None and fewest[i + 1][nh] + (s > 0) == need:
                out.append(s - 1)
                need -= s > 0
                h = nh
                break
    return tuple(out)


def completion_rules(grid: en.Grid) -> tuple[Any, Any, Any]:
    """Right completions: R_0 not a jam site (a hole or velocity >= 1), ending with a
    particle (the window's last site); any final state (past the window every site is a
    hole)."""
    return (lambda s: s == 0 or s - 1 >= grid.q), (lambda s: s > 0), (lambda h: True)


def extension_rules(grid: en.Grid) -> tuple[Any, Any, Any]:
    """Left extensions of a node: a particle first (the window's first site), followed by
    the node's first particle, so no hole may still be forced at the end."""
    return (lambda s: s > 0), (lambda s: True), (lambda h: h == 0)


@cache
def completions(grid: en.Grid, length: int) -> int:
    """C(d): the right completions of ``length`` sites (1 for none)."""
    return 1 if length == 0 else strings(length, grid, *completion_rules(grid))


@cache
def least_completion(grid: en.Grid, length: int) -> tuple[int, ...]:
    """The least right completion of ``length`` sites."""
    found = () if length == 0 else least(length, grid, *completion_rules(grid))
    assert found is not None  # a hole ... then a particle, or one particle of velocity 1
    return found


@cache
def extension_counts(grid: en.Grid, length: int) -> Any:
    """For the kernels: xcount[d], the left extensions of a node by d sites (xcount[0] = 1),
    d = 0..length-1, as int64."""
    import numpy as np

    rules = extension_rules(grid)
    return np.array([1] + [strings(d, grid, *rules) for d in range(1, length)], dtype=np.int64)


@cache
def prefixes(grid: en.Grid, length: int) -> int:
    """The prefixes of ``length`` sites: a particle first, the jam's leader (velocity < 1)
    last."""
    return strings(length, grid, lambda s: s > 0, lambda s: 0 < s <= grid.q, lambda h: True)


def rank(lay: en.Layer, entries: tuple[int, ...]) -> int:
    """The rank of a string in its line layer (``enumerate.unrank`` inverted)."""
    seg = lay.segments[0]
    if len(entries) != lay.sites:
        raise ModelError(f"a string of {len(entries)} sites is not in a layer of {lay.sites}")
    h, out = 0, 0
    for i, entry in enumerate(entries):
        for s in range(lay.grid.symbols):
            nh = en.next_state(h, s, lay.grid) if seg.allowed[i][s] else None
            if nh is None:
                continue
            if s == entry + 1:
                h = nh
                break
            out += seg.table[i + 1][nh]
        else:
            raise ModelError(f"{entries} is not an admissible string of the layer")
    return out


# --- the prefixes of one length ------------------------------------------------------------------

#: (instances, failures, least failure (particles, string, n) or None) of one length.
Stats = tuple[int, int, tuple[int, tuple[int, ...], int] | None]


def merge_best(best: Any, found: Stats) -> Stats:
    """``found`` with the kernels' ``best`` row (particles, n, string...) merged in."""
    count, fails, least_one = found
    particles = int(best[0])
    if particles < 0:
        return found
    cand = (particles, tuple(int(e) for e in best[2:]), int(best[1]))
    if least_one is None or cand < least_one:
        least_one = cand
    return count, fails, least_one


def prefix_stats(
    grid: en.Grid,
    cond: str,
    length: int,
    *,
    prune: bool = True,
    seed_depth: int = SEED_DEPTH,
    out_of_time: Any = None,
) -> tuple[Stats, bool]:
    """The prefixes of ``length`` sites: (instances, failures, least failure), and whether
    all of them were done (``out_of_time()`` is asked between chunks of seeds)."""
    import numpy as np

    from . import suffix_kernels as sk

    p, q, code = grid.p, grid.q, CONDS[cond]
    xcount = extension_counts(grid, length)
    stop = max(1, seed_depth)
    cap = 1 << 12
    none_i = np.zeros((0, 4), np.int64)
    none_s = np.zeros((0, length), np.int64)
    while True:
        acc = np.zeros(sk.ACC, np.int64)
        best = np.full(length + 2, -1, np.int64)
        emit_u = np.zeros((cap, stop + 1), np.int64)
        emit_e = np.zeros((cap, stop + 1), np.int64)
        sk.phase_one(
            length, p, q, code, prune, stop, xcount, acc, best, none_i, none_s, emit_u, emit_e
        )
        if acc[3] <= cap:
            break
        cap = int(acc[3])
    stats = merge_best(best, (int(acc[0]), int(acc[1]), None))
    seeds = int(acc[3])
    for start in range(0, seeds, SEED_CHUNK):
        if out_of_time is not None and out_of_time():
            return stats, False
        stop_at = min(seeds, start + SEED_CHUNK)
        blocks = min(BLOCKS, stop_at - start)
        out_acc = np.zeros((blocks, 2), np.int64)
        out_best = np.full((blocks, length + 2), -1, np.int64)
        sk.phase_two(
            emit_u[start:stop_at], emit_e[start:stop_at], length, p, q, code, prune, xcount,
            out_acc, out_best,
        )  # fmt: skip
        count, fails, least_one = stats
        stats = (count + int(out_acc[:, 0].sum()), fails + int(out_acc[:, 1].sum()), least_one)
        for row in out_best:
            stats = merge_best(row, stats)
    return stats, True


def prefix_answers(grid: en.Grid, cond: str, length: int) -> list[tuple[Any, ...]]:
    """Every prefix of ``length`` sites with the walk's answer, unpruned and in one thread:
    (entries, n, life-time or None, W(BA), holds), for the differential test."""
    import numpy as np

    from . import suffix_kernels as sk

    total = prefixes(grid, length)
    xcount = extension_counts(grid, length)
    acc = np.zeros(sk.ACC, np.int64)
    best = np.full(length + 2, -1, np.int64)
    trace_i = np.zeros((total, 4), np.int64)
    trace_s = np.zeros((total, length), np.int64)
    none_e = np.zeros((0, 1), np.int64)
    sk.phase_one(
        length, grid.p, grid.q, CONDS[cond], False, length, xcount, acc, best, trace_i,
        trace_s, none_e, none_e,
    )  # fmt: skip
    if int(acc[2]) != total or int(acc[0]) != total:
        raise RuntimeError(f"the walk met {int(acc[2])} prefixes of {length} sites, not {total}")
    out = []
    for (n, life, weight, ok), row in zip(trace_i.tolist(), trace_s.tolist(), strict=True):
        out.append((tuple(row), n, None if life == sk.NONE else life, weight, bool(ok)))
    return out


def walk_work(grid: en.Grid, length: int) -> tuple[int, int]:
    """For the bench: the nodes the walk pushes without pruning (every prefix of at most
    ``length`` sites but the roots) and the particle steps ``push`` simulates for them
    (the unit of the kernels' cost), in one thread."""
    import numpy as np

    from . import suffix_kernels as sk

    acc = np.zeros(sk.ACC, np.int64)
    none_i = np.zeros((0, 4), np.int64)
    none_e = np.zeros((0, 1), np.int64)
    sk.phase_one(
        length, grid.p, grid.q, CONDS["corrected"], False, length, extension_counts(grid, length),
        acc, np.full(length + 2, -1, np.int64), none_i, np.zeros((0, length), np.int64),
        none_e, none_e,
    )  # fmt: skip
    return int(acc[5]), int(acc[4])


# --- a layer ---------------------------------------------------------------------------------


def run_layer(claim: Claim, lay: en.Layer, state: Any) -> Any:
    """The layer's Tally (``search.exhaustive``): prefixes of the layer's length walked
    (and remembered in ``state.memo``), shorter ones from the memo, each times its right
    completions; the least failure as the exhaustive engine orders them."""
    from .exhaustive import Found, Tally

    path = claim.batch
    assert path is not None  # applies(claim, lay)
    cond = path.args[0]
    grid, sites = lay.grid, lay.sites
    memo = state.memo.setdefault(("theorem_2_1", cond, grid), {})
    for length in range(1, sites):
        if length not in memo:  # layers come in increasing size; a search of one layer
            memo[length], _ = prefix_stats(grid, cond, length)
    stats, done = prefix_stats(grid, cond, sites, out_of_time=state.out_of_time)
    if done:
        memo[sites] = stats
    instances = failures = 0
    best: tuple[Any, ...] | None = None
    for length in range(1, sites + 1):
        count, fails, least_one = memo[length] if length < sites else stats
        ways = completions(grid, sites - length)
        instances += count * ways
        failures += fails * ways
        if least_one is not None:
            particles, entries, n = least_one
            tail = least_completion(grid, sites - length)
            window = entries + tail
            key = (particles + (1 if tail else 0), window, n, length - 1)
            if best is None or key < best:
                best = key
    state.instances += instances
    found = None
    if best is not None:
        particles, window, n, m = best
        found = Found(particles, rank(lay, window), (n, m))
    return Tally(instances, failures, found)
