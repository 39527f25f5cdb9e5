"""Exact laws of the finite ring (issue 18, section 2; proofs in docs/RING-LAWS.md): claims
about every configuration of a ring size at once, not about one instance.

The paper's (e:00) is a statement on Z; the experiments run on rings of L sites (the
footnote on space-periodic configurations), and a ring of L sites has laws of its own.
A *ring-level claim* is a registry ``Claim`` whose ``Domain`` lists one instance per ring
size L (``Domain.construction``; the instance's configuration is the ring of L holes and
only names L), and whose predicate quantifies over **every** admissible ring of L sites:
the exhaustive engine's own instance space (``search.enumerate.layer("ring", L, grid)``,
one ring per rotation, velocities k/q in [0, v], q the denominator of a), each ring's exact
time-average velocity by Brent's cycle detection up to rotation on the batch engine
(``experiments.atlas.velocities``, tested against ``spec.time_average_velocity``).  "For
all" and "exists" are then finite: the set of values a ring size produces is computed,
not sampled.

Laws (v = 1, 0 < a <= 1, w = ceil(1/a), M particles, N = L - M holes, 1 <= M <= L):

- ``ring-fd``: the set of V(x) over the rings of L sites with M particles is
  {N/(wM) : N <= w(M - 1)} u {1 : 2M <= L}.  So a lower-branch ring (V < 1) exists iff
  N <= w(M - 1), and then V = N/(wM) = (1/rho - 1)/w exactly, the lower branch of (e:00);
  an upper-branch ring (V = 1) exists iff 2M <= L (rho <= gamma_2).
- ``ring-return``: from every state on its own periodic orbit with V < 1 (a state a sweep
  keeps, ``experiments.hysteresis``), removing any one particle gives V < 1 iff the
  smaller ring still has a lower-branch state, L - M + 1 <= w(M - 2).  So every downward
  path, whatever particle it removes, returns to V = 1 exactly at
  M = floor((L + w - 1)/(w + 1)) particles.
- ``ring-atlas`` (v = 2, 3: the atlas of branches, conjecture): the set of V(x) over the
  rings of L sites with M particles is
  {k + (N - kM)/(wM) : k = 0..v-1, kM <= N <= kM + D_k(M)} u {v : N >= vM},
  D_k(M) = sum_{s=1}^{wM-1} [min{s a, v - k}]: family k = 0 is the lower branch of (e:00),
  (1/rho - 1)/w, families k = 1..v-1 are the dynamic-jam branches k + (1/rho - 1 - k)/w
  (a flow at speed k, the N - kM holes beyond k per particle crossed at one per w steps).
  For v = 1 it is ``ring-fd`` (D_0(M) = w(M - 1)).

The size searched: ``max_sites`` for a = 1/2 (and every a with denominator <= 2), two
sites fewer for smaller a, whose grids are finer (``ring_sizes``).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import replace
from fractions import Fraction
from functools import lru_cache
from typing import Any

from blank_traffic.experiments.laws import (
    atlas_ring,
    fd_ring,
    has_lower,
)
from blank_traffic.paper.claims import Claim, Domain, Instance, Variant
from blank_traffic.spec import HOLE, ModelError

from . import enumerate as en

F = Fraction
RING = ("ring",)
#: a searched by the v = 1 laws.
A_LAWS = (F(1, 2), F(1, 3), F(1, 4))
#: Rings of this many sites are the quick tier for a = 1/2 (the full tier adds 2).
QUICK_SITES = 10
#: Rings per call of the batch cycle detection (memory: a few (CHUNK, L) int64 arrays).
CHUNK = 1 << 17
#: The quick tier of ``ring-atlas`` for a = 1/2, v = 2.
ATLAS_SITES = 9
#: A hole in the batch engine's units.
HOLE_CODE = -1


# --- every ring of a size, with its exact V --------------------------------------------------


def ring_chunks(length: int, a: Fraction, v: Fraction) -> Iterator[Any]:
    """Every admissible ring of ``length`` sites, one per rotation (the least), velocities
    k/q in [0, v], as (B, L) int64 arrays in the batch engine's units (x q, a hole -1),
    the layer's ranks ``CHUNK`` at a time."""
    import numpy as np

    from . import kernels

    grid = en.make_grid(a, v, en.grid_q(a, (v,)))
    lay = en.layer("ring", length, grid)
    for start in range(0, lay.count, CHUNK):
        rows = en.fill(lay, start, min(lay.count, start + CHUNK))
        keep = kernels.least_rotations(rows).astype(bool)
        yield np.ascontiguousarray(rows[keep])


def ring_rows(length: int, a: Fraction, v: Fraction) -> Any:
    """Every ring of ``ring_chunks`` in one array."""
    import numpy as np

    return np.concatenate(list(ring_chunks(length, a, v)))


@lru_cache(maxsize=8)
def ring_table(length: int, a: Fraction, v: Fraction) -> tuple[Any, Any, Any, Any]:
    """(rows, M, D, N p) of every ring of ``length`` sites: V = D / (N p) exactly
    (``experiments.atlas.velocities``), M the number of particles."""
    import numpy as np
    from blank_traffic.experiments.atlas import velocities

    chunks = list(ring_chunks(length, a, v))
    parts = [velocities(rows, a, v) for rows in chunks if len(rows)]
    rows = np.concatenate(chunks)
    distance = np.concatenate([d for d, _ in parts])
    np_ = np.concatenate([n for _, n in parts])
    return rows, (rows >= 0).sum(axis=1), distance, np_


def speeds(length: int, a: Fraction, v: Fraction) -> dict[int, set[Fraction]]:
    """M -> the set of V(x) over every ring of ``length`` sites with M >= 1 particles."""
    rows, counts, distance, np_ = ring_table(length, a, v)
    out: dict[int, set[Fraction]] = {}
    for m, d, n in set(zip(counts.tolist(), distance.tolist(), np_.tolist(), strict=True)):
        if m:
            out.setdefault(m, set()).add(F(d, n))
    return out


def on_orbit(rows: Any, a: Fraction, v: Fraction) -> tuple[Any, Any, Any]:
    """(cyclic, D, N p): cyclic[b] when ring b lies on its own periodic orbit, i.e.
    T^p x is a rotation of x for its least period p up to rotation."""
    import blank_traffic.impl as impl
    import numpy as np
    from blank_traffic.experiments.atlas import codes_of, rotation_codes, units, velocities

    p, q, vq, _ = units(a, v)
    base = vq + 2
    distance, np_ = velocities(rows, a, v)
    counts = np.maximum((rows >= 0).sum(axis=1), 1)
    period = np_ // counts
    cyclic = np.zeros(len(rows), bool)
    for steps in set(period.tolist()):
        pick = np.flatnonzero(period == steps)
        after = impl.batch_run(rows[pick], p, q, vq, int(steps), check=False)
        cyclic[pick] = (rotation_codes(rows[pick], base) == codes_of(after, base)[:, None]).any(1)
    return cyclic, distance, np_


def atlas_holds(slack: int = 0) -> Callable[[Instance], bool]:
    """``ring-atlas`` on every ring of the instance's size."""

    def holds(inst: Instance) -> bool:
        length, v = size_of(inst), int(inst.v)
        found = speeds(length, inst.a, inst.v)
        return all(
            found.get(m, set()) == atlas_ring(length, m, inst.a, v, slack)
            for m in range(1, length + 1)
        )

    holds.__name__ = f"ring_atlas{'_slack' if slack else ''}"
    return holds


def atlas_sizes(a: Fraction, v: Fraction, max_sites: int) -> tuple[Instance, ...]:
    """One instance per ring size 1..top, top = max_sites less one site per two grid
    symbols beyond the 6 of a = 1/2, v = 2 (v q + 2 symbols per site)."""
    if max_sites < 1:
        raise ModelError(f"max_sites must be >= 1, got {max_sites}")
    symbols = int(v * en.grid_q(a, (v,))) + 2
    top = max(1, max_sites - max(0, symbols - 6) // 2)
    return tuple(Instance((HOLE,) * n, a, v, "ring") for n in range(1, top + 1))


def size_of(inst: Instance) -> int:
    return len(inst.config)


def fd_holds(variant: str = "") -> Callable[[Instance], bool]:
    """``ring-fd`` on every ring of the instance's size: the set of V at each m is
    ``fd_ring`` (exists: every value is reached; for all: no other value)."""

    def holds(inst: Instance) -> bool:
        length = size_of(inst)
        found = speeds(length, inst.a, inst.v)
        return all(
            found.get(m, set()) == fd_ring(length, m, inst.a, variant) for m in range(1, length + 1)
        )

    holds.__name__ = f"ring_fd{'_' + variant if variant else ''}"
    return holds


def removed_speeds(length: int, a: Fraction, v: Fraction) -> list[tuple[int, bool, bool]]:
    """(m, some removal keeps V < 1, some removal gives V = 1) for every m >= 2, over the
    states on their own orbit with V < 1 and every particle removed from each."""
    import numpy as np
    from blank_traffic.experiments.atlas import velocities

    rows, counts, _, _ = ring_table(length, a, v)
    cyclic, distance, np_ = on_orbit(rows, a, v)
    low = rows[cyclic & (distance < np_) & (counts >= 2)]
    out = []
    for m in sorted(set((low >= 0).sum(axis=1).tolist())):
        states = low[(low >= 0).sum(axis=1) == m]
        sites = np.arange(length)
        children = [
            np.where(sites == s, HOLE_CODE, row) for row in states for s in np.flatnonzero(row >= 0)
        ]
        batch = np.ascontiguousarray(np.stack(children))
        d, n = velocities(batch, a, v)
        out.append((m, bool((d < n).any()), bool((d == n).any())))
    return out


def return_holds(slack: int = 0) -> Callable[[Instance], bool]:
    """``ring-return``: every removal from a lower-branch state on its orbit stays on the
    lower branch iff the smaller ring has one (``slack``: a sensitivity variant)."""

    def holds(inst: Instance) -> bool:
        length = size_of(inst)
        for m, keeps, frees in removed_speeds(length, inst.a, inst.v):
            if has_lower(length, m - 1, inst.a, slack):
                if frees:
                    return False
            elif keeps:
                return False
        return True

    holds.__name__ = f"ring_return{'_slack' if slack else ''}"
    return holds


def ring_sizes(a: Fraction, v: Fraction, max_sites: int) -> tuple[Instance, ...]:
    """One instance per ring size 1..top: top = max_sites when a's denominator is <= 2,
    max_sites - 2 otherwise (a finer velocity grid, many more rings)."""
    if max_sites < 1:
        raise ModelError(f"max_sites must be >= 1, got {max_sites}")
    top = max_sites if a.denominator <= 2 else max(1, max_sites - 2)
    return tuple(Instance((HOLE,) * n, a, v, "ring") for n in range(1, top + 1))


def law_domain(a_values: tuple[Fraction, ...], v: Fraction, sites: int) -> Domain:
    return Domain(
        boundaries=RING,
        a_values=a_values,
        v_values=(v,),
        max_sites=sites,
        a_ok=lambda a: 0 < a <= 1,
        v_ok=lambda x: x == v,
        construction=ring_sizes,
    )


def whole_v(v: Fraction) -> bool:
    return v.denominator == 1 and v >= 2


SIZE_FORM = (
    "ring-level: one instance per ring size L (its configuration the ring of L holes, "
    "naming L only); the predicate runs over every admissible ring of L sites, one per "
    "rotation, velocities k/q in [0, v] (search.enumerate), each V exact (Brent up to "
    "rotation on the batch engine); sizes up to max_sites for a = 1/2, max_sites - 2 for "
    "a = 1/3, 1/4"
)

CLAIMS: tuple[Claim, ...] = (
    Claim(
        "ring-fd",
        "(e:00) on a ring of L sites (docs/RING-LAWS.md, Law 1)",
        "the limit time average velocity for an admissible configuration having a density rho "
        "is described by the multivalued function (e:00); on a ring of L sites with M "
        "particles and N = L - M holes (v = 1, w = ceil(1/a)) the values are exactly "
        "{N/(wM) : N <= w(M - 1)} u {1 : 2M <= L}",
        f"{SIZE_FORM}; for every M in 1..L the set of V(x) over the rings with M particles "
        "equals the set stated (every value reached, no other value)",
        law_domain(A_LAWS, F(1), QUICK_SITES),
        fd_holds(),
        ("exhaustive",),
    ),
    Claim(
        "ring-return",
        "Fig. 3 coming down, on a ring of L sites (docs/RING-LAWS.md, Law 2)",
        "the lower branch is stable: removing one particle from a state on its periodic "
        "orbit with V < 1 keeps V < 1 exactly when the smaller ring has a state with V < 1 "
        "(L - M + 1 <= w(M - 2)); so every downward path returns to V = 1 at "
        "M = floor((L + w - 1)/(w + 1)) particles, whatever particle it removes",
        f"{SIZE_FORM}; every state x of L sites with M >= 2 particles, T^p x a rotation of x "
        "(p its least period up to rotation) and V(x) < 1, and every particle of x removed",
        law_domain(A_LAWS, F(1), QUICK_SITES),
        return_holds(),
        ("exhaustive",),
    ),
)

CLAIMS += (
    Claim(
        "ring-atlas",
        "Section 1, v > 1: additional branches of dynamic jams (docs/RING-LAWS.md, Law 3)",
        "if v > 1 ... additional branches of the fundamental diagram, corresponding to "
        "dynamic jams; on a ring of L sites with M particles and N = L - M holes (whole v, "
        "w = ceil(1/a)) the values are exactly {k + (N - kM)/(wM) : 0 <= k < v, "
        "kM <= N <= kM + D_k(M)} u {v : N >= vM}, D_k(M) = sum_{s=1}^{wM-1} [min{sa, v - k}]",
        f"{SIZE_FORM.replace('max_sites - 2 for a = 1/3, 1/4', 'fewer on finer grids')} "
        "(search.ring_laws.atlas_sizes); for every M in 1..L the set of V(x) over the rings "
        "with M particles equals the set stated",
        Domain(
            boundaries=RING,
            a_values=(F(1, 2), F(1, 3), F(1, 4), F(2, 3)),
            v_values=(F(2), F(3)),
            max_sites=ATLAS_SITES,
            a_ok=lambda a: 0 < a <= 1,
            v_ok=whole_v,
            construction=atlas_sizes,
        ),
        atlas_holds(),
        ("exhaustive",),
    ),
)

#: Each claim's sensitivity variant: an off-by-one in its bound, which the quick-tier
#: sizes refute (tests/slow/test_ring_laws.py shows the first failing size for every a).
VARIANTS: dict[str, Variant] = {
    "ring-fd": Variant(
        "ring-fd:lower+1",
        "an off-by-one in a bound",
        "the lower-branch bound N <= w(M - 1) made N <= w(M - 1) + 1",
        fd_holds("lower+1"),
    ),
    "ring-return": Variant(
        "ring-return:slack+1",
        "an off-by-one in a bound",
        "the bound L - M + 1 <= w(M - 2) made L - M + 1 <= w(M - 2) + 1",
        return_holds(1),
    ),
    "ring-atlas": Variant(
        "ring-atlas:slack+1",
        "an off-by-one in a bound",
        "every bound N <= kM + D_k(M) made N <= kM + D_k(M) + 1",
        atlas_holds(1),
    ),
}


def nontrivial(inst: Instance) -> bool:
    """A ring size where the bounds decide: L >= 3 (on 1 and 2 sites every value is forced
    by the admissibility of so few rings)."""
    return len(inst.config) >= 3


CLAIMS = tuple(replace(c, variant=VARIANTS[c.id], nonvacuous=nontrivial) for c in CLAIMS)
