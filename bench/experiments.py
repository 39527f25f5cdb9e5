"""``make bench``, the experiments' section: ratios measured in the same run.

(E1) fd: exact points per second on 50 densities x 4 starts (free, jammed, random,
     perturbed) at L = 10^4, a = 1/2, and the share of the time spent outside the
     engine's kernels (cycle detection and runs);
(E2) one exact V on a random ring of 10^5 sites at rho = 1/3 (a = 1/3, v = 1, at rest):
     the cycle detection up to rotation against the exact-configuration Brent search it
     replaced (kept here as the baseline), and against the bound (transient + period)
     x step cost that any method simulating the orbit pays;
(E3) atlas: rings per second of the batch engine against spec.time_average_velocity on
     the same rings (all rotation classes of 10 sites, a = 1/2, v = 2).
"""

from __future__ import annotations

import time
from fractions import Fraction
from typing import Any

import blank_traffic.impl as impl
import numpy as np


def best(work: Any, repeats: int = 3) -> float:
    """The shortest of ``repeats`` wall-clock times of ``work()`` (a shared machine)."""
    times = []
    for _ in range(repeats):
        began = time.perf_counter()
        work()
        times.append(time.perf_counter() - began)
    return min(times)


def _exact_brent() -> Any:
    """The previous cycle detection (exact configurations, no rotation), compiled."""
    from blank_traffic.impl import _numba
    from numba import njit

    @njit(cache=False)
    def same_ring(pa, va, pb, vb, length):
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

    @njit(cache=False)
    def ring_period(pos, vel, length, p, q, vq, m, k):
        none = np.empty(0, np.int64)
        tp, tv, hp, hv = pos.copy(), vel.copy(), pos.copy(), vel.copy()
        _numba.run(hp, hv, length, True, p, q, vq, m, k, 1, none, none)
        power = lam = 1
        while not same_ring(tp, tv, hp, hv, length):
            if power == lam:
                tp[:] = hp
                tv[:] = hv
                power *= 2
                lam = 0
            _numba.run(hp, hv, length, True, p, q, vq, m, k, 1, none, none)
            lam += 1
        total = 0
        for i in range(pos.shape[0]):
            total += hp[i] - tp[i]
        return lam, total

    return ring_period


def bench_fd() -> list[str]:
    from blank_traffic.experiments import fd

    densities = [Fraction(k, 51) for k in range(1, 51)]
    jobs, skipped = fd.jobs_for(
        Fraction(1, 2),
        Fraction(1),
        10_000,
        densities,
        ["free", "jammed", "random", "perturbed"],
        1,
        0,
    )
    fd.point(jobs[0])  # compile or load the kernels
    inside = [0.0]
    real_cycle, real_run = impl.Ring.to_regime, impl.Ring.run

    def timed(method: Any) -> Any:
        def wrapper(self: Any, *args: Any, **kwargs: Any) -> Any:
            began = time.perf_counter()
            try:
                return method(self, *args, **kwargs)
            finally:
                inside[0] += time.perf_counter() - began

        return wrapper

    impl.Ring.to_regime, impl.Ring.run = timed(real_cycle), timed(real_run)
    try:
        began = time.perf_counter()
        for job in jobs:
            fd.point(job)
        took = time.perf_counter() - began
    finally:
        impl.Ring.to_regime, impl.Ring.run = real_cycle, real_run
    return [
        f"(E1)  fd, L = 10^4, 50 densities x 4 starts: {len(jobs)} exact points "
        f"({len(skipped)} undefined: free/perturbed above gamma_2) in {took:.1f} s, "
        f"{len(jobs) / took:.1f} points/s; outside the kernels {1 - inside[0] / took:.0%}"
    ]


def bench_cycle() -> list[str]:
    length, n = 100_000, 33_333
    rng = np.random.default_rng(3)
    sites = np.sort(rng.choice(length, n, replace=False))
    ring = impl.Ring.from_arrays(sites, np.zeros(n, np.int64), length, "1/3", 1)
    impl.Ring.from_arrays([0, 3], [0, 0], 10, "1/3", 1).cycle()  # compile or load
    speed = ring.time_average_velocity()
    new = best(ring.time_average_velocity)
    cycle = ring.cycle()
    runs = max(1, cycle.transient + cycle.period)
    ring.copy().run(1)  # load the step kernel
    step = best(lambda: ring.copy().run(runs)) / runs
    bound = runs * step
    regime = best(lambda: ring.copy().to_regime())
    u = ring.units
    m, k = u.magic()

    def from_start() -> None:  # the transient searched from x itself, then run to T^t x
        copy = ring.copy()
        ring.time_average_velocity()
        copy.kernels.ring_transient(
            copy.positions,
            copy.velocities,
            length,
            u.p,
            u.q,
            u.vq,
            m,
            k,
            cycle.period,
            runs,
        )
        ring.copy().run(cycle.transient)

    baseline = best(from_start)
    lines = [
        f"(E2)  exact V, L = 10^5, N = {n}, a = 1/3: {speed} in {new:.2f} s; transient "
        f"{cycle.transient}, period {cycle.period} up to rotation (shift {cycle.shift})",
        f"      bound (transient + period) x step = {runs} x {step * 1e6:.1f} us = "
        f"{bound:.2f} s; cycle detection / bound = {new / bound:.1f}",
        f"      to_regime (V, transient, the ring at T^t x) {regime:.2f} s; searching the "
        f"transient from x and running to it {baseline:.2f} s: ratio {baseline / regime:.1f}x",
    ]
    if impl.kernels().name == "numba":
        old_period = _exact_brent()
        u = ring.units
        m, k = u.magic()
        old_period(ring.positions[:2].copy(), ring.velocities[:2].copy(), 10, u.p, u.q, u.vq, m, k)
        began = time.perf_counter()
        lam, total = old_period(ring.positions, ring.velocities, length, u.p, u.q, u.vq, m, k)
        old = time.perf_counter() - began
        assert Fraction(int(total), n * int(lam)) == speed
        lines.append(
            f"      previous exact-configuration Brent: {old:.1f} s (period {lam}); "
            f"ratio {old / new:.1f}x   (target >= 10x)"
        )
    return lines


def bench_atlas() -> list[str]:
    import blank_traffic.spec as spec
    from blank_traffic.experiments import atlas

    a, v = Fraction(1, 2), Fraction(2)
    masks = tuple(atlas.canonical_masks(10))
    atlas.shard(("1/2", "2", 4, tuple(atlas.canonical_masks(4))))  # compile or load
    began = time.perf_counter()
    part = atlas.shard(("1/2", "2", 10, masks))
    took = time.perf_counter() - began
    _, q, vq, _ = atlas.units(a, v)
    sample = []
    for mask in masks[::40]:
        x, _, _ = atlas.canonical_rows(atlas.rings_of_mask(mask, 10, a, v), mask, vq + 2)
        sample.extend(x[:: max(1, len(x) // 8)].tolist())
    configs = [tuple(spec.HOLE if e < 0 else Fraction(e, q) for e in row) for row in sample]
    began = time.perf_counter()
    for config in configs:
        spec.time_average_velocity(config, a, v)
    spec_rate = len(configs) / (time.perf_counter() - began)
    rate = part["rings"] / took
    return [
        f"(E3)  atlas, all {part['rings']} rings of 10 sites (a = 1/2, v = 2): {rate:.3g} "
        f"rings/s; spec {spec_rate:.3g} rings/s on {len(configs)} of them; ratio "
        f"{rate / spec_rate:.0f}x"
    ]


def main() -> list[str]:
    return [*bench_fd(), *bench_cycle(), *bench_atlas()]


if __name__ == "__main__":
    print("\n".join(main()))
