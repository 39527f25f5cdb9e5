"""Every admissible configuration (e:adm-pos) of a given size, generated directly, counted
exactly and ranked in lexicographic order: the instance space of the exhaustive engine.

Velocities lie on the grid of multiples of 1/q within [0, v] and are stored as integers
``e = x q`` (``-1`` a hole), as in ``impl.batch``.  A *layer* is every admissible
configuration of one boundary, one number of sites and one grid:

- ``line``: the windows of L sites whose first and last sites hold particles, i.e. every
  configuration of Z with finitely many (>= 1) particles spanning exactly L sites, up to
  translation, each once (a window with leading or trailing holes is a translate of one
  of these, and every other site of Z is a hole anyway).
- ``ring``: the rings of L sites (including the ring of holes), one representative per
  rotation: the lexicographically least rotation.

Order of symbols: hole < 0 < 1/q < ... < v, the order of the spec's entries (a hole is -1).
Admissibility is generated, not filtered: a particle with velocity x forces the next
[x] sites to be holes (i + x < i_+, e:adm-pos), so the strings are the words of an
automaton whose state is the number of holes still forced; a table of completions per
(site, state) counts the layer exactly and maps each rank to its string (unranking).  A
ring is a string whose forced holes at the end wrap onto its leading holes: the strings
with z leading holes form one *segment* (z = L, L - 1, ..., 0, which is lexicographic
order), and the rotation filter keeps the least rotation (a factor <= L, not 3.3^L).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from fractions import Fraction
from functools import cache
from math import lcm
from typing import Any

from blank_traffic.impl.units import Units
from blank_traffic.spec import HOLE, Config, ModelError

#: Ranks and counts are int64 in the kernels.
INT64_LIMIT = 2**62


@dataclass(frozen=True)
class Grid(Units):
    """Velocities k/q, k = 0..vq, i.e. the multiples of 1/q in [0, v]; a = p/q (the
    engine's ``Units``, with its checks)."""

    @property
    def symbols(self) -> int:
        """Hole plus the vq + 1 velocities."""
        return self.vq + 2

    @property
    def forced(self) -> int:
        """[v]: the most holes a particle forces ahead of it (e:adm-pos)."""
        return self.dmax


def grid_q(a: Fraction, v_values: tuple[Fraction, ...]) -> int:
    """q: the denominator of a, made a multiple of every v's denominator (the lcm)."""
    return lcm(a.denominator, *(v.denominator for v in v_values))


def make_grid(a: Fraction, v: Fraction, q: int) -> Grid:
    """The grid of multiples of 1/q in [0, v], for a = p/q."""
    p, vq = a * q, v * q
    if p.denominator != 1 or vq.denominator != 1:
        raise ModelError(f"q = {q} is not a multiple of the denominators of a = {a}, v = {v}")
    return Grid(int(p), q, int(vq))


@dataclass(frozen=True)
class Segment:
    """Strings of one layer with a fixed constraint pattern, ranks offset..offset+count-1.

    ``allowed[i][s]``: symbol s (0 = hole, 1 + k = velocity k/q) may stand at site i;
    ``end_ok[h]``: a string may end with h holes still forced; ``table[i][h]``: the number
    of admissible completions of sites i..L-1 from state h.
    """

    allowed: tuple[tuple[bool, ...], ...]
    end_ok: tuple[bool, ...]
    table: tuple[tuple[int, ...], ...]
    offset: int

    @property
    def count(self) -> int:
        return self.table[0][0]


@dataclass(frozen=True)
class Layer:
    """Every admissible string of ``sites`` sites of one boundary and grid, in lex order
    (for rings before the rotation filter: ``count`` counts strings, not rings)."""

    boundary: str
    sites: int
    grid: Grid
    segments: tuple[Segment, ...]

    @property
    def count(self) -> int:
        return sum(seg.count for seg in self.segments)


def next_state(h: int, symbol: int, grid: Grid) -> int | None:
    """The automaton: None if ``symbol`` may not follow state ``h``, else the new state."""
    if symbol == 0:
        return max(h - 1, 0)
    if h:
        return None
    return (symbol - 1) // grid.q


def completions(
    allowed: tuple[tuple[bool, ...], ...], end_ok: tuple[bool, ...], grid: Grid
) -> tuple[tuple[int, ...], ...]:
    """table[i][h]: admissible completions of sites i..L-1 from state h (exact ints)."""
    sites, states = len(allowed), grid.forced + 1
    table = [[0] * states for _ in range(sites + 1)]
    table[sites] = [1 if end_ok[h] else 0 for h in range(states)]
    for i in range(sites - 1, -1, -1):
        for h in range(states):
            total = 0
            for s in range(grid.symbols):
                nh = next_state(h, s, grid) if allowed[i][s] else None
                if nh is not None:
                    total += table[i + 1][nh]
            table[i][h] = total
    if table[0][0] >= INT64_LIMIT:
        raise ModelError(
            f"max_sites: {table[0][0]} strings of {sites} sites exceed the engine's int64 "
            "ranks; use fewer sites"
        )
    return tuple(tuple(row) for row in table)


def segment(
    allowed: list[tuple[bool, ...]], end_ok: tuple[bool, ...], grid: Grid, offset: int
) -> Segment:
    cells = tuple(allowed)
    return Segment(cells, end_ok, completions(cells, end_ok, grid), offset)


@cache
def layer(boundary: str, sites: int, grid: Grid) -> Layer:
    """Every admissible string of ``sites`` sites (see the module docstring)."""
    if sites < 1:
        raise ModelError(f"max_sites must be >= 1, got {sites}")
    any_symbol = (True,) * grid.symbols
    particle = (False,) + (True,) * (grid.symbols - 1)
    hole = (True,) + (False,) * (grid.symbols - 1)
    states = grid.forced + 1
    if boundary == "line":
        cells = [particle] + [any_symbol] * (sites - 2) + [particle] if sites > 1 else [particle]
        return Layer(boundary, sites, grid, (segment(cells, (True,) * states, grid, 0),))
    if boundary != "ring":
        raise ModelError(f"boundary must be 'ring' or 'line', got {boundary!r}")
    segments = []
    offset = 0
    for z in range(sites, -1, -1):  # z leading holes: more holes first (lexicographic)
        cells = [hole] * z + ([particle] + [any_symbol] * (sites - z - 1) if z < sites else [])
        end_ok = tuple(h <= z for h in range(states))
        seg = segment(cells, end_ok, grid, offset)
        offset += seg.count
        segments.append(seg)
    return Layer(boundary, sites, grid, tuple(segments))


def unrank(lay: Layer, rank: int) -> tuple[int, ...]:
    """The string of rank ``rank`` in ``lay`` (entries e = x q, -1 a hole); pure Python,
    the reference for the kernel ``fill``."""
    for seg in lay.segments:
        if rank < seg.offset + seg.count:
            return unrank_segment(seg, rank - seg.offset, lay.grid)
    raise ModelError(f"rank {rank} is outside the layer of {lay.count} strings")


def unrank_segment(seg: Segment, rank: int, grid: Grid) -> tuple[int, ...]:
    out = []
    h = 0
    for i in range(len(seg.allowed)):
        for s in range(grid.symbols):
            nh = next_state(h, s, grid) if seg.allowed[i][s] else None
            if nh is None:
                continue
            here = seg.table[i + 1][nh]
            if rank < here:
                out.append(s - 1)
                h = nh
                break
            rank -= here
    return tuple(out)


def least_rotation(entries: tuple[int, ...]) -> bool:
    """Whether a ring is the lexicographically least of its rotations (the representative)."""
    return all(entries <= entries[r:] + entries[:r] for r in range(1, len(entries)))


def as_config(entries: tuple[int, ...], q: int) -> Config:
    """A string of the engine as a spec configuration."""
    return tuple(HOLE if e < 0 else Fraction(e, q) for e in entries)


def prefixes(lay: Layer, length: int) -> Iterator[tuple[tuple[int, ...], int, int]]:
    """(prefix, first rank, count) for every prefix of ``length`` sites that has an
    admissible completion, in lexicographic order: the shards of a layer."""
    grid = lay.grid
    for seg in lay.segments:
        depth = min(length, len(seg.allowed))

        def walk(
            i: int, h: int, rank: int, head: tuple[int, ...], seg: Segment = seg, depth: int = depth
        ) -> Iterator[tuple[tuple[int, ...], int, int]]:
            if seg.table[i][h] == 0:
                return
            if i == depth:
                yield head, rank, seg.table[i][h]
                return
            for s in range(grid.symbols):
                nh = next_state(h, s, grid) if seg.allowed[i][s] else None
                if nh is None:
                    continue
                yield from walk(i + 1, nh, rank, (*head, s - 1))
                rank += seg.table[i + 1][nh]

        yield from walk(0, 0, seg.offset, ())


# --- the kernels (numpy/numba, imported lazily) ----------------------------------------------


def segment_arrays(lay: Layer) -> tuple[Any, Any, Any, Any]:
    """The segments as arrays for ``fill``: allowed (S, L, symbols) uint8, end_ok
    (S, states) uint8, table (S, L + 1, states) int64, offsets (S + 1,) int64."""
    import numpy as np

    allowed = np.array([seg.allowed for seg in lay.segments], dtype=np.uint8)
    end_ok = np.array([seg.end_ok for seg in lay.segments], dtype=np.uint8)
    table = np.array([seg.table for seg in lay.segments], dtype=np.int64)
    offsets = np.array([seg.offset for seg in lay.segments] + [lay.count], dtype=np.int64)
    return allowed, end_ok, table, offsets


def fill(lay: Layer, start: int, stop: int) -> Any:
    """The strings of ranks start..stop-1 as a (stop - start, L) int64 array (parallel)."""
    import numpy as np

    from . import kernels

    allowed, _, table, offsets = segment_arrays(lay)
    out = np.empty((max(stop - start, 0), lay.sites), np.int64)
    if stop > start:
        kernels.compiled().fill(out, start, allowed, table, offsets, lay.grid.q)
    return out
