"""``make bench`` (bench/run.py calls ``main``), the exhaustive engine (issue 8, section 4):
Theorem 2.1, printed and corrected, over every line jam of at most N sites at a = 1/2,
v = 1, all grid velocities.

(s1) the engine (``search.exhaustive`` on the batch kernels, both cores): instances/s,
     wall and CPU seconds for N = 14 (12 with --quick), the printed theorem as a census
     (every failure counted, no stop at the first);
(s2) the same enumeration through the spec alone (``claim.holds`` per instance) on a
     smaller N, instances/s, and the ratio engine / spec (target >= 100x);
(s3) what bounds the engine: particle updates of the life-time kernel per instance and
     per second, against the compiled ``impl.Ring`` step on a long line of particles;
(s4) with --full (python bench/exhaustive.py --full): N = 16 at a = 1/2 and N = 12 at
     a = 1/3 (target < 10 minutes each).

Nothing here asserts a time; the targets are printed beside the measured figures.  The
machine is shared: CPU seconds are printed beside wall seconds.
"""

from __future__ import annotations

import dataclasses
import os
import sys
import time
from fractions import Fraction

import numpy as np
from blank_traffic.search import enumerate as en
from blank_traffic.search import exhaustive as ex
from blank_traffic.search import kernels, registry
from blank_traffic.search.claims import Claim, Domain

#: Theorem 2.1 printed and corrected, by the spec (the registry's predicates)
printed = registry.theorem_2_1("printed")
corrected = registry.theorem_2_1("corrected")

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
        batch=ex.theorem_2_1_path("printed"),
    ),
    "corrected": Claim(
        "thm-2.1-corrected",
        "t:life-time",
        "",
        "",
        DOMAIN,
        corrected,
        ("exhaustive",),
        batch=ex.theorem_2_1_path("corrected"),
    ),
}


def timed(claim: Claim, sites: int, a: str) -> tuple[ex.Result, float, float]:
    """(result, wall seconds, CPU seconds of this process, all threads)."""
    wall, cpu = time.perf_counter(), time.process_time()
    result = ex.search(claim, sites, [a], [1], census=True)
    return result, time.perf_counter() - wall, time.process_time() - cpu


def bound(sites: int) -> list[str]:
    """(s3): the work of the life-time kernel on the largest layer, and the step rate of
    the compiled ring kernel on a long line (the same min/add/shift per particle)."""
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
    return [
        f"(s3)  {sites} sites: {steps / per:.1f} steps and {updates / per:.1f} particle "
        f"updates per instance; kernel {updates / took:.3e} updates/s "
        f"({per / took:.3e} instances/s, both cores, chunk of {len(windows)} windows)",
        f"      impl.Ring step on 10^6 particles (one core): {ring_rate:.3e} updates/s; "
        f"kernel / ring-step rate {updates / took / ring_rate:.2f}",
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
    ex.search(CLAIMS["corrected"], 4, ["1/2"], [1])  # load the compiled kernels
    rates = {}
    for name, claim in CLAIMS.items():
        result, wall, cpu = timed(claim, sites, "1/2")
        rates[name] = result.instances / wall
        lines.append(
            f"(s1)  Theorem 2.1 {name:9} <= {sites} sites, a = 1/2: {result.instances} "
            f"instances in {wall:.1f} s wall ({cpu:.1f} s CPU), {rates[name]:.3e} "
            f"instances/s; verdict {result.verdict}   (target < 60 s at 14 sites)"
        )
        slow = dataclasses.replace(claim, batch=None)
        result, wall, cpu = timed(slow, spec_sites, "1/2")
        lines.append(
            f"(s2)  spec path   {name:9} <= {spec_sites} sites: {result.instances} instances "
            f"in {wall:.1f} s, {result.instances / wall:.3e} instances/s; engine / spec "
            f"{rates[name] / (result.instances / wall):.0f}x   (target >= 100x)"
        )
    for line in bound(sites):
        lines.append(line)
    if full:
        for a, most in (("1/2", 16), ("1/3", 12)):
            result, wall, cpu = timed(CLAIMS["corrected"], most, a)
            lines.append(
                f"(s4)  corrected <= {most} sites, a = {a}: {result.instances} instances in "
                f"{wall:.1f} s wall ({cpu:.1f} s CPU), verdict {result.verdict}  "
                "(target < 600 s)"
            )
    return lines


def kernels_threads() -> int:
    import numba

    return int(numba.get_num_threads())


if __name__ == "__main__":
    Lines.echo = True
    main()
