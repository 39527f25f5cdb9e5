"""``make bench`` (bench/run.py calls ``main``), the exhaustive engine (issue 8, section 4;
issue 19, section 3): Theorem 2.1, printed and corrected, over every line jam of at most N
sites at a = 1/2, v = 1, all grid velocities.

(s1) the engine (``search.exhaustive``, both cores) on its shared-suffix path
     (``search.suffix``, the default) and on the fused kernel it replaced (``SUFFIX``
     off), in the same run: instances, wall and CPU seconds for N = 14 (12 with --quick),
     the printed theorem as a census (every failure counted, no stop at the first); the
     ratio of their instance rates (instances per CPU second);
(s2) the same enumeration through the spec alone (``claim.holds`` per instance) on a
     smaller N, instances per CPU second, and the ratios suffix / spec and fused / spec
     (target >= 100x);
(s3) what bounds the engines: particle updates of the fused kernel's life-time loop per
     instance and per second, against the compiled ``impl.Ring`` step on a long line of
     particles; the walk's cost per prefix walked (one new particle simulated against
     its neighbour's trajectory) and per instance, against the fused kernel's cost of
     simulating one particle as many steps (target: within 2x);
(s4) with --full (python bench/exhaustive.py --full): the suffix path at N = 16 and 18,
     a = 1/2 (targets <= 120 CPU seconds and < 10 minutes of wall time), N = 12 at
     a = 1/3, and the fused kernel at N = 16, a = 1/2 (the figure before).

Nothing here asserts a time; the targets are printed beside the measured figures.  The
machine is shared: CPU seconds are printed beside wall seconds, and the ratios use CPU
seconds.
"""

from __future__ import annotations

import dataclasses
import os
import sys
import time
from fractions import Fraction

import numpy as np
from blank_traffic.paper import claims
from blank_traffic.paper.claims import Claim, Domain
from blank_traffic.paper.registry import section2
from blank_traffic.search import enumerate as en
from blank_traffic.search import exhaustive as ex
from blank_traffic.search import kernels
from blank_traffic.search import suffix as sx

#: Theorem 2.1 printed and corrected, by the spec (the registry's predicates)
printed = section2.theorem_2_1("printed")
corrected = section2.theorem_2_1("corrected")

DOMAIN = Domain(("line",), (Fraction(1, 2),), (Fraction(1),), 8, jam_claim=True)
CLAIMS = {
    "printed": Claim(
        "thm-2.1",
        "t:life-time",
        "",
        "",
        DOMAIN,
        printed,
        ("exhaustive",),
        batch=claims.theorem_2_1_path("printed"),
    ),
    "corrected": Claim(
        "thm-2.1-corrected",
        "t:life-time",
        "",
        "",
        DOMAIN,
        corrected,
        ("exhaustive",),
        batch=claims.theorem_2_1_path("corrected"),
    ),
}


def timed(claim: Claim, sites: int, a: str, suffix: bool = True) -> tuple[ex.Result, float, float]:
    """(result, wall seconds, CPU seconds of this process, all threads), on the suffix
    path or (``suffix`` False) the fused kernel."""
    saved = ex.SUFFIX
    ex.SUFFIX = suffix
    try:
        wall, cpu = time.perf_counter(), time.process_time()
        result = ex.search(claim, sites, [a], [1], census=True)
        return result, time.perf_counter() - wall, time.process_time() - cpu
    finally:
        ex.SUFFIX = saved


def bound(sites: int) -> tuple[list[str], float, float]:
    """(s3): the work of the life-time kernel on the largest layer, and the step rate of
    the compiled ring kernel on a long line (the same min/add/shift per particle); also
    the kernel's seconds per particle update and its life-time steps per instance."""
    import blank_traffic.impl as impl

    grid = en.make_grid(Fraction(1, 2), Fraction(1), 2)
    lay = en.layer("line", sites, grid)
    windows = en.fill(lay, 0, min(lay.count, ex.CHUNK))
    counts = kernels.jam_counts(windows, False, 2)
    starts = np.zeros(len(windows) + 1, np.int64)
    np.cumsum(counts, out=starts[1:])
    rows = np.empty(starts[-1], np.int64)
    ns, ms = np.empty_like(rows), np.empty_like(rows)
    kernels.jam_fill(windows, False, 2, starts, rows, ns, ms)
    updates, steps = kernels.lifetime_work(windows, rows, ms, 1, 2)
    life = np.empty_like(rows)
    found, first, weight = np.empty_like(rows), np.empty_like(rows), np.empty_like(rows)
    kernels.theorem_2_1(windows, rows, ns, ms, 1, 2, 2, 2, life, found, first, weight)
    assert steps == life.sum()  # lifetime_work counts the loop of ``lifetime``
    start = time.perf_counter()
    kernels.theorem_2_1(windows, rows, ns, ms, 1, 2, 2, 2, life, found, first, weight)
    took = time.perf_counter() - start
    n = 1_000_000
    ring = impl.Ring.from_arrays(np.arange(0, 3 * n, 3), np.zeros(n, np.int64), 3 * n, "1/2", 1)
    ring.copy().run(2)
    begin = time.perf_counter()
    ring.copy().run(20)
    ring_rate = 20 * n / (time.perf_counter() - begin)
    per = len(rows)
    lines = [
        f"(s3)  {sites} sites: {steps / per:.1f} steps and {updates / per:.1f} particle "
        f"updates per instance; kernel {updates / took:.3e} updates/s "
        f"({per / took:.3e} instances/s, both cores, chunk of {len(windows)} windows)",
        f"      impl.Ring step on 10^6 particles (one core): {ring_rate:.3e} updates/s; "
        f"kernel / ring-step rate {updates / took / ring_rate:.2f}",
    ]
    return lines, took / updates, steps / per


def walk_cost(sites: int, per_update: float) -> list[str]:
    """(s3), the suffix path: the prefixes of ``sites`` sites at a = 1/2 walked on both
    cores without pruning (every node below the roots walked: each prefix of at most
    ``sites`` sites, one new particle each), per node and per instance of the layer,
    against the fused kernel's cost (``per_update`` seconds per particle update, both
    cores) of simulating one particle for as many steps as the walk simulates per node;
    and the walk as the engine runs it (pruned)."""
    grid = en.make_grid(Fraction(1, 2), Fraction(1), 2)
    nodes, steps = sx.walk_work(grid, sites)
    sx.prefix_stats(grid, "corrected", 4)  # load the compiled kernels
    took = {}
    for prune in (False, True):
        start = time.perf_counter()
        sx.prefix_stats(grid, "corrected", sites, prune=prune)
        took[prune] = time.perf_counter() - start
    instances = sum(
        sx.prefixes(grid, ell) * sx.completions(grid, sites - ell) for ell in range(1, sites + 1)
    )
    per_node = took[False] / nodes
    particle = per_update * steps / nodes
    return [
        f"(s3)  suffix walk, prefixes of {sites} sites, unpruned: {nodes} nodes, "
        f"{steps / nodes:.1f} steps of the new particle simulated per node; "
        f"{per_node * 1e9:.1f} ns per node, both cores ({took[True] * 1e9 / nodes:.1f} ns "
        "pruned, as the engine runs)",
        f"      the fused kernel simulating one particle {steps / nodes:.1f} steps: "
        f"{particle * 1e9:.1f} ns; walk per node / kernel per particle "
        f"{per_node / particle:.2f}   (target <= 2)",
        f"      per instance of the {sites}-site layer (prefix x completion, {instances} "
        f"instances; earlier layers' prefixes remembered): {took[True] / instances * 1e9:.2f} "
        f"ns, {took[True] / instances / particle:.3f} x the kernel's one particle",
    ]


class Lines(list):
    """The lines to print; echoed as they come when run as a script (long runs)."""

    echo = False

    def append(self, line: str) -> None:
        super().append(line)
        if self.echo:
            print(line, flush=True)


def main() -> list[str]:
    quick = "--quick" in sys.argv
    full = "--full" in sys.argv
    sites, spec_sites = (12, 6) if quick else (14, 8)
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    lines = Lines()
    lines.append(f"search: numba threads {kernels_threads()}, load average {load} (2 cores)")
    for suffix in (True, False):  # load the compiled kernels of both paths
        timed(CLAIMS["corrected"], 4, "1/2", suffix)
    rates: dict[tuple[str, str], float] = {}
    for name, claim in CLAIMS.items():
        for path in ("suffix", "fused"):
            result, wall, cpu = timed(claim, sites, "1/2", path == "suffix")
            rates[name, path] = result.instances / cpu
            lines.append(
                f"(s1)  Theorem 2.1 {name:9} {path:6} <= {sites} sites, a = 1/2: "
                f"{result.instances} instances in {wall:.1f} s wall ({cpu:.1f} s CPU), "
                f"{rates[name, path]:.3e} instances per CPU s; verdict {result.verdict}"
            )
        lines.append(
            f"      suffix / fused {rates[name, 'suffix'] / rates[name, 'fused']:.1f}x "
            "(instances per CPU second)"
        )
        slow = dataclasses.replace(claim, batch=None)
        result, wall, cpu = timed(slow, spec_sites, "1/2")
        spec_rate = result.instances / cpu
        lines.append(
            f"(s2)  spec path   {name:9} <= {spec_sites} sites: {result.instances} instances "
            f"in {cpu:.1f} s CPU, {spec_rate:.3e} instances per CPU s; suffix / spec "
            f"{rates[name, 'suffix'] / spec_rate:.0f}x, fused / spec "
            f"{rates[name, 'fused'] / spec_rate:.0f}x   (target >= 100x)"
        )
    found, per_update, _ = bound(sites)
    for line in [*found, *walk_cost(sites, per_update)]:
        lines.append(line)
    if full:
        runs = (("1/2", 16, True), ("1/2", 18, True), ("1/3", 12, True), ("1/2", 16, False))
        for a, most, suffix in runs:
            result, wall, cpu = timed(CLAIMS["corrected"], most, a, suffix)
            path = "suffix" if suffix else "fused"
            lines.append(
                f"(s4)  corrected {path:6} <= {most} sites, a = {a}: {result.instances} "
                f"instances in {wall:.1f} s wall ({cpu:.1f} s CPU), verdict {result.verdict}  "
                "(targets: suffix <= 120 s CPU at 16, < 600 s wall at 18)"
            )
    return lines


def kernels_threads() -> int:
    import numba

    return int(numba.get_num_threads())


if __name__ == "__main__":
    Lines.echo = True
    main()
