"""``make bench``: the engine's speed as ratios to baselines measured in the same run.

(i)   particle-updates/s of ``impl.Ring`` on N = 10^6, L = 3 10^6, a = 1/3, v = 1, 100
      steps, and the ratio to the naive numpy step (``bench/naive.py``);
(ii)  the ratio to ``spec.step`` on a ring of 10^3 sites;
(iii) site-updates/s of ``impl.batch_run`` on B = 10^5 rings of L = 16;
(iv)  the copy bound: ``numpy.copyto`` of the engine's two state arrays, per step, and
      the engine's fraction of it;
(v)   for information: ``Ring.time_average_velocity`` on a random ring of 10^5 sites.

Each figure is the best of a few repeats (the machine is shared and noisy).  Nothing
here asserts a time; the targets are printed beside the measured ratios.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from fractions import Fraction

import blank_traffic.impl as impl
import blank_traffic.spec as spec
import numpy as np
from naive import jammed_ring, naive_run


def best(work: Callable[[], object], repeats: int = 3) -> float:
    """The shortest of ``repeats`` wall-clock times of ``work()``, in seconds."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        work()
        times.append(time.perf_counter() - start)
    return min(times)


def ring_workload(backend: str, steps: int) -> tuple[float, impl.Ring]:
    """Seconds per step of ``Ring.run`` on the workload of (i), and the ring."""
    pos, vel = jammed_ring()
    ring = impl.Ring.from_arrays(pos, vel, 3_000_000, "1/3", 1, backend=backend)
    ring.copy().run(2)  # compile or load the kernel
    return best(lambda: ring.copy().run(steps)) / steps, ring


def bench_ring(steps: int) -> float:
    """(i) and (iv); returns the engine's seconds per step."""
    n = 1_000_000
    pos, vel = jammed_ring()
    naive = best(lambda: naive_run(pos, vel, 3_000_000, 1, 3, 3, steps)) / steps
    engine, ring = ring_workload("auto", steps)
    numpy_path, _ = ring_workload("numpy", steps)
    print(f"(i)   naive numpy step       {n / naive:10.3e} particle-updates/s")
    print(f"      impl.Ring (numpy path) {n / numpy_path:10.3e} particle-updates/s")
    print(f"      impl.Ring ({ring.kernels.name:5} path) {n / engine:10.3e} particle-updates/s")
    print(f"      ratio impl / naive     {naive / engine:10.1f}x   (target >= 2x)")
    dst_pos, dst_vel = np.empty_like(ring.positions), np.empty_like(ring.velocities)

    def copy() -> None:
        for _ in range(steps):
            np.copyto(dst_pos, ring.positions)
            np.copyto(dst_vel, ring.velocities)

    def touch() -> None:
        for _ in range(steps):
            np.add(ring.positions, 0, out=ring.positions)
            np.add(ring.velocities, 0, out=ring.velocities)

    bound = best(copy) / steps
    in_place = best(touch) / steps
    print(f"(iv)  copyto of the state    {bound * 1e3:10.3f} ms/step ({n / bound:.3e} particles/s)")
    print(
        f"      engine                 {engine * 1e3:10.3f} ms/step; "
        f"engine speed / copy speed {bound / engine:.2f}"
    )
    print(
        f"      in place, add 0        {in_place * 1e3:10.3f} ms/step (reads and writes the "
        f"arrays where they are, as the engine does); ratio {in_place / engine:.2f}"
    )
    return engine


def random_ring(length: int, a: Fraction, v: Fraction, warm: int, seed: int) -> spec.Config:
    """A ring at density 1/3, at rest, then ``warm`` steps of the spec (a typical state)."""
    rng = np.random.default_rng(seed)
    sites = set(rng.choice(length, length // 3, replace=False).tolist())
    x = tuple(Fraction(0) if i in sites else spec.HOLE for i in range(length))
    return spec.orbit(x, a, v, warm)[-1]


def bench_spec(spec_steps: int, impl_steps: int) -> None:
    """(ii): spec.step against impl on a ring of 10^3 sites."""
    a, v = Fraction(1, 3), Fraction(1)
    x = random_ring(1000, a, v, 20, seed=1)

    def spec_run() -> None:
        y = x
        for _ in range(spec_steps):
            y = spec.step(y, a, v)

    per_spec = best(spec_run, 2) / spec_steps
    ring = impl.Ring.from_config(x, a, v)
    ring.copy().run(1)
    per_ring = best(lambda: ring.copy().run(impl_steps)) / impl_steps
    per_tuple = best(lambda: impl.step(x, a, v), 5)
    assert impl.run(x, a, v, spec_steps) == spec.orbit(x, a, v, spec_steps)[-1]
    print(f"(ii)  spec.step, 10^3 sites  {per_spec * 1e6:10.1f} us/step")
    print(
        f"      impl.Ring.run          {per_ring * 1e6:10.3f} us/step; "
        f"ratio {per_spec / per_ring:.0f}x   (target >= 1000x)"
    )
    print(
        f"      impl.step (tuples)     {per_tuple * 1e6:10.1f} us/step; "
        f"ratio {per_spec / per_tuple:.1f}x (conversion to and from Fractions included)"
    )


def random_batch(rings: int, length: int, seed: int) -> np.ndarray:
    """``rings`` admissible rings of ``length`` sites, a = 1/3, v = 1 (q = 3): density
    1/2, velocities drawn below the room ahead of each particle."""
    rng = np.random.default_rng(seed)
    occupied = rng.random((rings, length)) < 0.5
    x = np.where(occupied, 0, -1).astype(np.int64)
    # a few steps from rest make the velocities typical and the rows admissible
    return impl.batch_run(x, 1, 3, 3, 5)


def bench_batch(steps: int) -> None:
    """(iii): batch_run on B = 10^5 rings of L = 16."""
    rings, length = 100_000, 16
    x = random_batch(rings, length, seed=2)
    impl.batch_run(x[:10], 1, 3, 3, 1)
    sites = rings * length * steps
    for backend in ("numpy", "auto"):

        def work(backend: str = backend) -> None:
            impl.batch_run(x, 1, 3, 3, steps, check=False, backend=backend)

        t = best(work)
        name = impl.kernels(backend).name
        print(
            f"(iii) batch_run ({name:5} path) {sites / t:10.3e} site-updates/s (B = 10^5, L = 16)"
        )
    print("      target >= 1e8 site-updates/s")


def bench_cycle() -> None:
    """(v): the time average velocity of a random ring of 10^5 sites by cycle detection."""
    length, n = 100_000, 33_333
    rng = np.random.default_rng(3)
    sites = np.sort(rng.choice(length, n, replace=False))
    ring = impl.Ring.from_arrays(sites, np.zeros(n, np.int64), length, "1/3", 1)
    start = time.perf_counter()
    speed = ring.time_average_velocity()
    took = time.perf_counter() - start
    print(f"(v)   time_average_velocity, L = 10^5, N = {n}: {speed} in {took:.1f} s")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer steps, no (v)")
    args = parser.parse_args()
    print(f"backends here: {', '.join(impl.available())}; auto = {impl.kernels().name}")
    bench_ring(20 if args.quick else 100)
    bench_spec(5 if args.quick else 20, 2_000 if args.quick else 20_000)
    bench_batch(2 if args.quick else 10)
    if not args.quick:
        bench_cycle()
        print("\n".join(__import__("experiments").main()))


if __name__ == "__main__":
    main()
