"""``blank-traffic simulate --random N L [--seed S]``: large random inputs on the engine.

N particles at random distinct sites of L, each with a random admissible velocity
(e:adm-pos) in units of 1/q; ``--steps`` steps of T; a summary: mean velocity, flux and
jams.  The run goes in chunks, so that Ctrl-C is seen within a fraction of a second (also
inside the numba kernels) and no per-step record outgrows memory; a progress bar goes to
stderr when it is a terminal.  Sizes, work and memory are checked before anything is built.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, TextIO

import numpy as np

from blank_traffic.impl.state import Chain, Line, Ring
from blank_traffic.impl.units import denominator_lcm, make_units
from blank_traffic.spec import ModelError, positive
from blank_traffic.spec.model import check_boundary, check_steps

#: The engine's largest ring or window (Chain.from_arrays).
MAX_LENGTH = 2**62
#: Particle-steps per chunk of a run: small enough that a chunk ends well within a second.
CHUNK_WORK = 2_000_000


def memory_estimate(n: int, length: int) -> int:
    """Bytes ``random_state`` and a run need: numpy's choice without replacement permutes
    all L sites unless N is small beside L; the state keeps a few int64 arrays of N."""
    choice = 8 * length if n * 50 > length or length <= 10_000 else 48 * n
    return choice + 8 * 8 * n


def random_state(n: int, length: int, a: Fraction, v: Fraction, boundary: str, seed: int) -> Chain:
    """N particles at random distinct sites of 0..L-1, velocity k/q with k uniform among
    the admissible values: k <= v q and k/q < i_+ - i (e:adm-pos)."""
    if isinstance(length, bool) or not isinstance(length, int) or length < 1:
        raise ModelError(f"--random N L needs L >= 1, got L = {length!r}")
    if isinstance(n, bool) or not isinstance(n, int) or not 0 <= n <= length:
        raise ModelError(f"--random N L needs 0 <= N <= L and L >= 1, got N = {n}, L = {length}")
    if length > MAX_LENGTH:
        raise ModelError(f"--random N L: L = {length} exceeds 2^62, the engine's largest ring")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ModelError(f"--seed must be a whole number >= 0, got {seed!r}")
    q = denominator_lcm([a, v])
    make_units(a, v, q)  # the engine's own int64 check of a and v, before any array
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


@dataclass
class RunStats:
    """What a run leaves for the summary: the jams after each step, aggregated as it goes
    (no per-step array is kept)."""

    steps: int = 0
    jams_total: int = 0
    jams_min: int | None = None
    jams_max: int | None = None
    chunks: list[int] = field(default_factory=list)

    def add(self, jams: np.ndarray) -> None:
        if not len(jams):
            return
        self.steps += len(jams)
        self.jams_total += int(jams.sum())
        low, high = int(jams.min()), int(jams.max())
        self.jams_min = low if self.jams_min is None else min(self.jams_min, low)
        self.jams_max = high if self.jams_max is None else max(self.jams_max, high)
        self.chunks.append(len(jams))


def chunk_size(state: Chain, steps: int) -> int:
    """Steps per chunk: about CHUNK_WORK particle-steps, at least one."""
    return max(1, min(steps, CHUNK_WORK // max(1, state.n_particles)))


def run_chunks(
    state: Chain, steps: int, stream: TextIO | None = None, delay: float = 1.0
) -> RunStats:
    """``state.run(steps, record=True)`` in chunks: the jams after each step are aggregated
    into RunStats chunk by chunk and the chunk's records dropped; a progress bar
    (blank_traffic.support.progress) is drawn on ``stream`` (default stderr) when it is a
    terminal."""
    from blank_traffic.support.progress import Progress

    stats = RunStats()
    state._check_run(steps)  # positions after the whole run fit in int64: refuse now, not late
    part = chunk_size(state, steps)
    with Progress(steps, "simulate --random", stream, delay) as bar:
        done = 0
        while done < steps:
            size = min(part, steps - done)
            state.run(size, record=True)
            stats.add(state.jams_per_step)
            state._jams.clear()  # the records of this chunk are in stats now
            state._moved.clear()
            done += size
            bar.update(size)
    return stats


def number(value: Fraction) -> str:
    """A decimal, followed by the exact fraction when it is short."""
    exact = str(value)
    return f"{float(value):.6f}" + (f"  (exactly {exact})" if len(exact) <= 24 else "")


def summary(state: Chain, stats: RunStats, length: int) -> list[str]:
    """Mean velocity, flux and jams of a finished run, one statistic a line."""
    n, steps = state.n_particles, stats.steps
    total = int(state.travel.sum())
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
            f"jams per step    mean {number(Fraction(stats.jams_total, steps))}, "
            f"min {stats.jams_min}, max {stats.jams_max}"
        )
    return lines


def summary_json(state: Chain, stats: RunStats, length: int, seed: int) -> dict[str, Any]:
    """The summary exactly, Fractions as "p/q" strings."""
    n, steps = state.n_particles, stats.steps
    total = int(state.travel.sum())
    out: dict[str, Any] = {
        "command": "simulate --random",
        "particles": n,
        "length": length,
        "boundary": state.boundary,
        "a": str(state.units.a),
        "v": str(state.units.v),
        "seed": seed,
        "steps": steps,
        "density": str(Fraction(n, length)),
        "total_distance": total,
        "jams_at_end": state.n_jams(),
    }
    if n and steps:
        out["mean_velocity"] = str(Fraction(total, n * steps))
        out["flux"] = str(Fraction(total, length * steps))
    if n:
        out["space_average_velocity_at_end"] = str(state.space_average_velocity())
    if steps:
        out["jams_per_step"] = {
            "mean": str(Fraction(stats.jams_total, steps)),
            "min": stats.jams_min,
            "max": stats.jams_max,
        }
    return out


def simulate_random(args: argparse.Namespace, stream: TextIO | None = None) -> int:
    """The ``simulate --random N L`` command: check sizes, work and memory, run on the
    engine in chunks, print the summary (and write it with --json)."""
    from blank_traffic.cli import check_budget
    from blank_traffic.support.output import provenance, write_json

    n, length = args.random
    a, v = positive(args.a, "a"), positive(args.v, "v")
    boundary = check_boundary(args.boundary or "ring")
    steps = check_steps(args.steps)
    if length < 1 or not 0 <= n <= length:
        raise ModelError(f"--random N L needs 0 <= N <= L and L >= 1, got N = {n}, L = {length}")
    if length > MAX_LENGTH:
        raise ModelError(f"--random N L: L = {length} exceeds 2^62, the engine's largest ring")
    check_budget(
        length * steps,
        memory_estimate(n, length),
        args,
        f"--random {n} {length} with {steps} steps",
        "run fewer steps or a smaller L",
    )
    state = random_state(n, length, a, v, boundary, args.seed)
    stats = run_chunks(state, steps, sys.stderr if stream is None else stream)
    for line in summary(state, stats, length):
        print(line)
    if args.json is not None:
        report = summary_json(state, stats, length, args.seed)
        write_json(args.json, {"provenance": provenance(), **report})
    return 0
