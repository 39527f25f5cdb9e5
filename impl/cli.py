"""``blank-traffic simulate --random N L [--seed S]``: large random inputs on the engine.

N particles at random distinct sites of L, each with a random admissible velocity
(e:adm-pos) in units of 1/q; ``--steps`` steps of T; a summary: mean velocity, flux and
jams.  A progress bar goes to stderr when it is a terminal.
"""

from __future__ import annotations

import argparse
import sys
from fractions import Fraction
from typing import TextIO

import numpy as np
from blank_traffic.spec import ModelError, positive
from blank_traffic.spec.model import check_boundary, check_steps

from .state import Chain, Line, Ring
from .units import denominator_lcm


def random_state(n: int, length: int, a: Fraction, v: Fraction, boundary: str, seed: int) -> Chain:
    """N particles at random distinct sites of 0..L-1, velocity k/q with k uniform among
    the admissible values: k <= v q and k/q < i_+ - i (e:adm-pos)."""
    if length < 1 or not 0 <= n <= length:
        raise ModelError(f"--random N L needs 0 <= N <= L and L >= 1, got N = {n}, L = {length}")
    q = denominator_lcm([a, v])
    vq = int(v * q)
    rng = np.random.default_rng(seed)
    sites = np.sort(rng.choice(length, n, replace=False)).astype(np.int64)
    room = np.empty_like(sites)
    room[:-1] = sites[1:] - sites[:-1]
    if n:
        room[-1] = sites[0] + length - sites[-1] if boundary == "ring" else vq
    cap = np.minimum(vq, np.minimum(room, 2**62 // q) * q - 1)
    if boundary == "line" and n:
        cap[-1] = vq
    speeds = rng.integers(0, cap + 1)
    kind = Ring if boundary == "ring" else Line
    return kind.from_arrays(sites, speeds, length, a, v, q)


def progress(done: int, total: int, stream: TextIO) -> None:
    """A one-line progress bar, redrawn in place."""
    width = 40
    filled = width * done // total
    stream.write(
        f"\r[{'#' * filled}{'.' * (width - filled)}] {100 * done // total:3d}% step {done}/{total}"
    )
    stream.flush()


def run_with_progress(state: Chain, steps: int, stream: TextIO) -> None:
    """``state.run(steps, record=True)``, in chunks with a progress bar when ``stream`` is
    a terminal and the run is long."""
    show = stream.isatty() and steps * max(1, state.n_particles) >= 10**7
    chunk = max(1, steps // 100) if show else max(1, steps)
    done = 0
    while done < steps:
        part = min(chunk, steps - done)
        state.run(part, record=True)
        done += part
        if show:
            progress(done, steps, stream)
    if show:
        stream.write("\n")


def number(value: Fraction) -> str:
    """A decimal, followed by the exact fraction when it is short."""
    exact = str(value)
    return f"{float(value):.6f}" + (f"  (exactly {exact})" if len(exact) <= 24 else "")


def summary(state: Chain, steps: int, length: int) -> list[str]:
    """Mean velocity, flux and jams of a finished run, one statistic a line."""
    n = state.n_particles
    total = int(state.travel.sum())
    jams = state.jams_per_step
    lines = [
        f"particles  {n} on {length} sites ({state.boundary}), density "
        f"{number(Fraction(n, length))}",
        f"a, v       {state.units.a}, {state.units.v} (velocities in units of 1/{state.units.q})",
        f"steps      {steps}",
    ]
    if n and steps:
        lines += [
            f"mean velocity  {number(Fraction(total, n * steps))}  (distance per particle "
            "per step, averaged over the run)",
            f"flux           {number(Fraction(total, length * steps))}  (distance per site "
            "per step)",
        ]
    if n:
        lines.append(f"space-average velocity at the end  {number(state.space_average_velocity())}")
    lines.append(f"jams at the end  {state.n_jams()}")
    if steps:
        lines.append(
            f"jams per step    mean {number(Fraction(int(jams.sum()), steps))}, "
            f"min {int(jams.min())}, max {int(jams.max())}"
        )
    return lines


def simulate_random(args: argparse.Namespace, stream: TextIO | None = None) -> int:
    """The ``simulate --random N L`` command: run on the engine, print the summary."""
    if args.config is not None:
        raise ModelError("give either CONFIG or --random N L, not both")
    n, length = args.random
    a, v = positive(args.a, "a"), positive(args.v, "v")
    boundary = check_boundary(args.boundary)
    steps = check_steps(args.steps)
    state = random_state(n, length, a, v, boundary, args.seed)
    run_with_progress(state, steps, sys.stderr if stream is None else stream)
    for line in summary(state, steps, length):
        print(line)
    return 0
