"""The exhaustive engine (issue 8, sections 2, 4, 5): every admissible instance of a claim's
domain up to a number of sites, evaluated on the batch engine when the claim has a fast
path, else through ``claim.holds`` (the spec); the minimal counterexample, replayed
through the spec, or "no-counterexample" within the domain searched, never "proved".

Instances (``search.enumerate``): line windows of 1..N sites whose first and last sites
hold particles (every configuration of Z with finitely many particles, up to
translation), rings of 1..N sites one per rotation (the lexicographically least),
velocities on the grid of multiples of 1/q within [0, v], q the lcm of the denominators of
a and of every v searched; for a jam claim one instance per jam of the configuration.

Order (deterministic, whatever runs where): an instance is smaller when it has fewer
sites, then fewer particles, then its configuration is lexicographically smaller (entries
compared as the spec's: hole -1 < 0 < 1/q < ... < v), then its jam's first site is smaller,
then its boundary comes first in the domain, then a, then v are smaller.  Layers of one
number of sites are searched in increasing order and the search stops after the first
layer with a counterexample, so the counterexample reported is the least of all.

Only the standard library and the spec are imported at module level; numpy and numba
(the ``engine`` extra) when a fast path runs.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from fractions import Fraction
from typing import Any

from blank_traffic.paper.claims import Claim, Domain, FastPath, Instance, Result
from blank_traffic.spec import ModelError, jams, positive
from blank_traffic.support.sweep import check_scheduler, sweep

from . import enumerate as en

ENGINE = "exhaustive"
#: ``Domain.instance_ok`` when a claim sets none.
DEFAULT_INSTANCE_OK = Domain((), (), (), 1).instance_ok
#: Strings of a layer evaluated per call of a fast path (memory: CHUNK x sites x 8 bytes).
CHUNK = 1 << 17
#: Strings per spec-path chunk (between budget checks).
SPEC_CHUNK = 1 << 10
#: Use a fast path's fused kernel (enumeration, jams and claim in one pass) when it has one;
#: the claim's ``instance_ok`` must then be the default (the fused kernels decide no other).
FUSED = True
#: A layer of more strings than this is split into shards by prefix for a scheduler.
SHARD = 1 << 16
#: With ``FUSED``, run Theorem 2.1's line layers (v = 1) in process by shared suffixes
#: (``search.suffix``: each prefix x[0, m] walked once, times its right completions) instead
#: of the fused kernel; the same instances, failures and least counterexample (by test).
SUFFIX = True


# --- the fast-path protocol ------------------------------------------------------------------


@dataclass(frozen=True)
class Batch:
    """Instances handed to a fast path: ``windows`` a (B, L) int64 array of strings
    (velocity x stored as x q, a hole as -1; a = p/q, v = vq/q); instance j is the window
    ``windows[rows[j]]`` with, for jam claims, the jam ``(jams[j, 0], jams[j, 1])``."""

    windows: Any
    rows: Any
    jams: Any | None
    boundary: str
    p: int
    q: int
    vq: int


def run_path(path: FastPath, batch: Batch) -> Any:
    """The codes of the claim's fast path ``path`` (``paper.claims.FastPath``) on ``batch``:
    ``search.kernels.path_<name>(batch, *args)``, one int8 per instance."""
    from . import kernels

    return getattr(kernels, f"path_{path.name}")(batch, *path.args)


# --- shards and their results ----------------------------------------------------------------


@dataclass(frozen=True)
class Shard:
    """Ranks start..stop-1 of the layer (boundary, sites, grid): one job of a sweep."""

    claim: Claim
    boundary: str
    sites: int
    grid: en.Grid
    start: int
    stop: int
    fast: bool


@dataclass(frozen=True)
class Found:
    """The least failing instance of a shard: its key within the layer, and the instance."""

    particles: int
    rank: int
    jam: tuple[int, int] | None

    def key(self) -> tuple[int, int, int]:
        return (self.particles, self.rank, -1 if self.jam is None else self.jam[0])


@dataclass(frozen=True)
class Tally:
    """What a shard (or a layer) found: instances examined, failures, the least failure."""

    instances: int = 0
    failures: int = 0
    least: Found | None = None

    def merge(self, other: Tally) -> Tally:
        least = self.least
        if other.least is not None and (least is None or other.least.key() < least.key()):
            least = other.least
        return Tally(self.instances + other.instances, self.failures + other.failures, least)


def run_shard(shard: Shard) -> Tally:
    """Evaluate every instance of one shard (module level: the sweep function)."""
    tally = Tally()
    step = CHUNK if shard.fast else SPEC_CHUNK
    for start in range(shard.start, shard.stop, step):
        part = replace(shard, start=start, stop=min(shard.stop, start + step))
        tally = tally.merge(fast_chunk(part) if shard.fast else spec_chunk(part))
    return tally


def spec_chunk(shard: Shard) -> Tally:
    """A chunk through ``claim.holds``, one instance at a time (the spec)."""
    lay = en.layer(shard.boundary, shard.sites, shard.grid)
    domain = shard.claim.domain
    tally = Tally()
    for rank in range(shard.start, shard.stop):
        entries = en.unrank(lay, rank)
        if shard.boundary == "ring" and not en.least_rotation(entries):
            continue
        config = en.as_config(entries, shard.grid.q)
        particles = sum(1 for e in entries if e >= 0)
        cases: Sequence[tuple[int, int] | None] = (
            jams(config, shard.boundary) if domain.jam_claim else (None,)
        )
        for jam in cases:
            inst = Instance(config, shard.grid.a, shard.grid.v, shard.boundary, jam)
            if not domain.instance_ok(inst):
                continue
            ok = shard.claim.holds(inst)
            fails = 0 if ok else 1
            found = Found(particles, rank, jam) if fails else None
            tally = tally.merge(Tally(1, fails, found))
    return tally


def fast_chunk(shard: Shard) -> Tally:
    """A chunk on the batch engine: the strings by ``enumerate.fill``, the rotation filter,
    the jams, and the claim's fast path on all of them at once."""
    import numpy as np

    from . import kernels

    lay = en.layer(shard.boundary, shard.sites, shard.grid)
    path = shard.claim.batch
    if path is not None and FUSED:
        fused = getattr(kernels, f"fused_{path.name}", None)
        if fused is not None and shard.boundary == "line" and shard.claim.domain.jam_claim:
            return fused_chunk(fused, lay, shard, path.args)
    windows = en.fill(lay, shard.start, shard.stop)
    ranks = np.arange(shard.start, shard.stop, dtype=np.int64)
    if shard.boundary == "ring":
        keep = kernels.least_rotations(windows).astype(bool)
        windows, ranks = np.ascontiguousarray(windows[keep]), ranks[keep]
    ring = shard.boundary == "ring"
    q = shard.grid.q
    if shard.claim.domain.jam_claim:
        counts = kernels.jam_counts(windows, ring, q)
        starts = np.zeros(len(windows) + 1, np.int64)
        np.cumsum(counts, out=starts[1:])
        total = int(starts[-1])
        rows = np.empty(total, np.int64)
        ns, ms = np.empty(total, np.int64), np.empty(total, np.int64)
        kernels.jam_fill(windows, ring, q, starts, rows, ns, ms)
        jam_array: Any = np.stack([ns, ms], axis=1)
    else:
        rows, jam_array = np.arange(len(windows), dtype=np.int64), None
    batch = Batch(windows, rows, jam_array, shard.boundary, shard.grid.p, q, shard.grid.vq)
    assert path is not None
    codes = np.asarray(run_path(path, batch))
    if codes.shape != rows.shape:
        raise ModelError(f"claim {shard.claim.id}: its fast path returned {codes.shape} codes")
    failing = np.flatnonzero(codes == 0)
    found = None
    if len(failing):
        particles = kernels.particle_counts(windows)[rows[failing]]
        # instances are in (rank, jam) order already: the least is the first of fewest particles
        best = int(failing[int(np.argmin(particles))])
        jam = None if jam_array is None else (int(jam_array[best, 0]), int(jam_array[best, 1]))
        found = Found(int(particles.min()), int(ranks[rows[best]]), jam)
    return Tally(int(np.count_nonzero(codes >= 0)), len(failing), found)


def fused_chunk(fused: Any, lay: en.Layer, shard: Shard, args: tuple[Any, ...]) -> Tally:
    """A chunk through a fused kernel (enumeration, jams and claim in one pass)."""
    count, fails, least = fused(lay, shard.start, shard.stop, *args)
    found = None if least is None else Found(least[0], least[1], least[2])
    return Tally(count, fails, found)


def layer_shards(claim: Claim, lay: en.Layer, fast: bool, split: bool) -> list[Shard]:
    """The layer as shards: one, or (``split``) runs of consecutive prefixes of about
    ``SHARD`` strings each, the prefix length the least that makes them that small."""
    grid = lay.grid
    whole = [Shard(claim, lay.boundary, lay.sites, grid, 0, lay.count, fast)]
    if not split or lay.count <= SHARD:
        return whole
    for length in range(1, lay.sites + 1):
        heads = list(en.prefixes(lay, length))
        if max(count for _, _, count in heads) <= SHARD or length == lay.sites:
            break
    shards: list[Shard] = []
    start = stop = 0
    for _, first, count in heads:
        if stop - start >= SHARD:
            shards.append(Shard(claim, lay.boundary, lay.sites, grid, start, stop, fast))
            start = first
        stop = first + count
    shards.append(Shard(claim, lay.boundary, lay.sites, grid, start, stop, fast))
    return shards


# --- the search ------------------------------------------------------------------------------


def fraction_list(values: Sequence[object], name: str) -> tuple[Fraction, ...]:
    out = tuple(positive(value, name) for value in values)
    if not out:
        raise ModelError(f"{name}: give at least one value, e.g. 1/2")
    return tuple(dict.fromkeys(out))


def check_inputs(
    claim: Claim, max_sites: object, a_values: Sequence[object], v_values: Sequence[object]
) -> tuple[int, tuple[Fraction, ...], tuple[Fraction, ...]]:
    """The search's parameters, refused (ModelError) before any work when outside the
    claim's hypotheses."""
    if claim.domain.signed or claim.domain.construction is not None:
        raise ModelError(
            f"{claim.id}: its instances are listed (a construction or signed particles), not "
            "enumerated; run it through blank_traffic.search.engines"
        )
    if isinstance(max_sites, bool) or not isinstance(max_sites, int) or max_sites < 1:
        raise ModelError(f"--max-sites must be a whole number >= 1, got {max_sites!r}")
    a_s, v_s = fraction_list(a_values, "--a"), fraction_list(v_values, "--v")
    for a in a_s:
        if not claim.domain.a_ok(a):
            raise ModelError(f"--a {a} is outside the hypotheses of {claim.id}; see --list")
    for v in v_s:
        if not claim.domain.v_ok(v):
            raise ModelError(f"--v {v} is outside the hypotheses of {claim.id}; see --list")
    return max_sites, a_s, v_s


@dataclass
class Progressing:
    """The state of a search between layers."""

    instances: int = 0
    deadline: float | None = None
    started: float = field(default_factory=time.perf_counter)
    #: What a layer leaves for the next (``search.suffix``: its prefixes' tallies).
    memo: dict[Any, Any] = field(default_factory=dict)

    def out_of_time(self) -> bool:
        return self.deadline is not None and time.perf_counter() > self.deadline


def domain_text(
    claim: Claim,
    sites: int,
    a_s: tuple[Fraction, ...],
    v_s: tuple[Fraction, ...],
    count: int,
    note: str = "",
) -> str:
    """'<boundary> instances of at most N sites, a in {...}, v in {...}, velocities on the
    1/q grid (<n> instances)'."""
    qs = sorted({en.grid_q(a, v_s) for a in a_s})
    kinds = {
        "line": "windows with particles at the first and last site",
        "ring": "rings one per rotation",
    }
    boundary = " and ".join(claim.domain.boundaries)
    shapes = "; ".join(kinds[b] for b in claim.domain.boundaries)
    per_jam = ", one instance per jam" if claim.domain.jam_claim else ""
    fewer = [f"a = {a}: {k} fewer" for a, k in claim.domain.fewer_sites if a in a_s]
    if fewer:
        per_jam += f", sites per a ({', '.join(fewer)}, as far as the size reached allows)"
    if claim.domain.excluded:
        per_jam += f"; excluded: {claim.domain.excluded}"
    return (
        f"{boundary} instances of at most {sites} sites ({shapes}), "
        f"a in {{{', '.join(map(str, a_s))}}}, v in {{{', '.join(map(str, v_s))}}}, "
        f"velocities on the 1/q grid (q = {', '.join(map(str, qs))}){per_jam}{note} "
        f"({count} instances)"
    )


def instance_of(claim: Claim, lay: en.Layer, found: Found) -> Instance:
    config = en.as_config(en.unrank(lay, found.rank), lay.grid.q)
    return Instance(config, lay.grid.a, lay.grid.v, lay.boundary, found.jam)


def order_key(claim: Claim, inst: Instance, particles: int) -> tuple[Any, ...]:
    jam = -1 if inst.jam is None else inst.jam[0]
    return (
        len(inst.config),
        particles,
        inst.config,
        jam,
        claim.domain.boundaries.index(inst.boundary),
        inst.a,
        inst.v,
    )


def uses_fast_path(claim: Claim) -> bool:
    """Whether the claim runs on its fast path: it has one, no further hypothesis on
    instances (``Domain.instance_ok``) that the fast path would have to decide too, and the
    engine extra (numpy, numba) is installed.  Without it every instance goes through
    ``claim.holds`` (the spec): slower, the same verdict and counterexample (by test)."""
    if claim.batch is None or claim.domain.instance_ok is not DEFAULT_INSTANCE_OK:
        return False
    return engine_installed()


def engine_installed() -> bool:
    """numpy and numba import (the ``[engine]`` extra)."""
    from importlib.util import find_spec

    return all(find_spec(name) is not None for name in ("numpy", "numba"))


def search(
    claim: Claim,
    max_sites: int,
    a_values: Sequence[object],
    v_values: Sequence[object],
    scheduler: str | None = None,
    budget: float | None = None,
    *,
    census: bool = False,
    on_layer: Callable[[int, int, int], None] | None = None,
) -> Result:
    """Search every instance of ``claim``'s domain of at most ``max_sites`` sites (see the
    module docstring) for the minimal counterexample, replayed through ``claim.holds``.

    ``scheduler``: a dask.distributed address; each layer is split into shards by prefix
    and run through ``blank_traffic.support.sweep.sweep``, the least failure merged in the order
    above, so the result is the in-process one.  ``budget``: seconds; when exceeded,
    verdict "unknown" with the instances examined so far (checked between chunks).
    ``census``: do not stop at the first failing layer (count every failure; the
    counterexample reported is still the least).  ``on_layer(sites, instances,
    failures)`` is called after each layer."""
    sites, a_s, v_s = check_inputs(claim, max_sites, a_values, v_values)
    address = check_scheduler(scheduler)
    if budget is not None and not budget > 0:
        raise ModelError(f"--budget must be a number of seconds > 0, got {budget!r}")
    fast = uses_fast_path(claim)
    state = Progressing()
    if budget is not None:
        state.deadline = state.started + float(budget)
    least: tuple[tuple[Any, ...], Instance] | None = None
    failures = 0
    for size in range(1, sites + 1):
        layer_failures = 0
        layer_instances = 0
        for boundary in claim.domain.boundaries:
            for a in a_s:
                if size > claim.domain.sites_for(a, sites):
                    continue  # Domain.fewer_sites: this a stops earlier
                for v in v_s:
                    grid = en.make_grid(a, v, en.grid_q(a, v_s))
                    lay = en.layer(boundary, size, grid)
                    tally = run_layer(claim, lay, fast, address, state)
                    layer_instances += tally.instances
                    layer_failures += tally.failures
                    if tally.least is not None:
                        inst = instance_of(claim, lay, tally.least)
                        key = order_key(claim, inst, tally.least.particles)
                        if least is None or key < least[0]:
                            least = (key, inst)
                    if state.out_of_time():
                        return finish(claim, sites, a_s, v_s, state, least, complete=False)
        failures += layer_failures
        if on_layer is not None:
            on_layer(size, layer_instances, layer_failures)
        if least is not None and not census:
            return finish(claim, size, a_s, v_s, state, least, complete=True)
    return finish(claim, sites, a_s, v_s, state, least, complete=True)


def by_suffix(claim: Claim, lay: en.Layer, fast: bool, address: str | None) -> bool:
    """Whether the layer runs by shared suffixes (``search.suffix``): in process, on the
    fast path, for Theorem 2.1's line layers with v = 1."""
    if address is not None or not (fast and FUSED and SUFFIX):
        return False
    from . import suffix

    return suffix.applies(claim, lay)


def run_layer(
    claim: Claim, lay: en.Layer, fast: bool, address: str | None, state: Progressing
) -> Tally:
    """One layer, in-process chunk by chunk (the budget checked between chunks) or on the
    cluster in shards by prefix."""
    if by_suffix(claim, lay, fast, address):
        from . import suffix

        return suffix.run_layer(claim, lay, state)
    tally = Tally()
    if address is not None:
        results = sweep(run_shard, layer_shards(claim, lay, fast, True), address, "search")
        for part in results:
            tally = tally.merge(part)
        state.instances += tally.instances
        return tally
    step = CHUNK if fast else SPEC_CHUNK
    for start in range(0, lay.count, step):
        shard = Shard(
            claim, lay.boundary, lay.sites, lay.grid, start, min(lay.count, start + step), fast
        )
        part = fast_chunk(shard) if fast else spec_chunk(shard)
        tally = tally.merge(part)
        state.instances += part.instances
        if state.out_of_time():
            break
    return tally


def finish(
    claim: Claim,
    sites: int,
    a_s: tuple[Fraction, ...],
    v_s: tuple[Fraction, ...],
    state: Progressing,
    least: tuple[tuple[Any, ...], Instance] | None,
    complete: bool,
) -> Result:
    """The Result: the least counterexample replayed through the spec, or none found."""
    seconds = time.perf_counter() - state.started
    if least is not None:
        inst = least[1]
        if claim.holds(inst):
            if not uses_fast_path(claim):
                from .engines import undecided

                raise ModelError(undecided(claim, inst))
            raise RuntimeError(
                f"claim {claim.id}: the fast path says {inst} fails but claim.holds accepts "
                "it; the fast path disagrees with the spec (a bug, please report it)"
            )
        note = "" if complete else "; budget exceeded: the least counterexample found so far"
        text = domain_text(claim, sites, a_s, v_s, state.instances, note)
        return Result(claim.id, ENGINE, "counterexample", text, state.instances, seconds, inst)
    if not complete:
        text = domain_text(claim, sites, a_s, v_s, state.instances, "; budget exceeded")
        return Result(claim.id, ENGINE, "unknown", text, state.instances, seconds, None)
    text = domain_text(claim, sites, a_s, v_s, state.instances)
    return Result(claim.id, ENGINE, "no-counterexample", text, state.instances, seconds, None)
