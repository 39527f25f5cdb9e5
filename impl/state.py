"""``Ring`` and ``Line``: particle-array states for long runs of T = A o sigma (e:maps).

A state keeps the particles in their initial site order: ``positions`` (int64, sorted,
unwrapped on a ring, so ``positions - initial positions`` is the distance L(x, i, t)
each one covered) and ``velocities`` (int64, in units of 1/q, see ``units``).
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from math import gcd
from typing import NamedTuple, TypeVar

import numpy as np
from blank_traffic.spec import HOLE, ClaimViolation, Config, ModelError, positive
from blank_traffic.spec.limits import (
    ENGINE_MAX_WORK,
    ENGINE_QUICK_WORK,
    check_memory,
    check_work,
    count_text,
)
from blank_traffic.spec.model import (
    ENTRY_BYTES,
    check_admissible,
    check_steps,
    entries,
    gap_error,
    particle_sites,
    velocity_error,
)
from blank_traffic.spec.params import RationalLike, whole

from .backend import Kernels, kernels
from .units import INT64_MAX, Units, check_gaps, check_int64, check_travel, units_for

S = TypeVar("S", bound="Chain")

#: Particle updates, and steps, per kernel call of ``run`` (milliseconds compiled, well
#: under a second with numpy): between calls Python sees Ctrl-C.
CHUNK_WORK = 2 * 10**7
CHUNK_STEPS = 2**16

#: What a step costs beyond its particles, in the particle updates of the engine's work
#: limit (``spec.limits.ENGINE_MAX_WORK``, ``ENGINE_QUICK_WORK``).
STEP_COST = 64
#: What a step of the numpy kernels' period search costs beyond its particles, in the same
#: units (a Python loop step of 50-300 microseconds; the compiled one does 10^9 updates a
#: second), so that the default search takes about as long with either backend.
NUMPY_STEP_COST = 10**5

_NONE = np.empty(0, np.int64)


def int64_array(values: object, name: str) -> np.ndarray:
    """``values`` as a fresh 1-D int64 array, or a ModelError naming ``name``."""
    try:
        array = np.array(values)
    except (OverflowError, ValueError) as err:
        raise ModelError(f"{name}: cannot read as integers ({err}); pass a 1-D int array") from None
    if array.ndim != 1 or (array.size and array.dtype.kind not in "iu"):
        raise ModelError(
            f"{name} must be a 1-D array of integers within int64, got shape {array.shape} "
            f"of {array.dtype}"
        )
    if array.dtype.kind == "u" and array.size and int(array.max()) > INT64_MAX:
        raise ModelError(f"{name}: an entry exceeds the int64 limit 2^63 - 1")
    return array.astype(np.int64)


class Chain:
    """What ``Ring`` and ``Line`` share; build one with ``from_config`` or ``from_arrays``."""

    boundary = "ring"

    def __init__(
        self,
        positions: np.ndarray,
        velocities: np.ndarray,
        length: int,
        units: Units,
        backend: str = "auto",
    ) -> None:
        """Trusted, already validated arrays (use ``from_config`` or ``from_arrays``)."""
        self.positions = positions
        self.velocities = velocities
        self.initial_positions = positions.copy()
        self.length = length
        self.units = units
        self.time = 0
        self.backend = kernels(backend).name if backend != "auto" else backend
        self._moved: list[np.ndarray] = []
        self._jams: list[np.ndarray] = []
        if self.ring:
            check_gaps(length, units)

    @property
    def ring(self) -> bool:
        """Whether the state is a ring (else the line)."""
        return self.boundary == "ring"

    @property
    def kernels(self) -> Kernels:
        """The kernels of this state's backend."""
        return kernels(self.backend)

    @property
    def n_particles(self) -> int:
        """The number of particles (constant under T)."""
        return len(self.positions)

    @classmethod
    def from_config(
        cls: type[S],
        x: Sequence[object],
        a: RationalLike,
        v: RationalLike = 1,
        *,
        backend: str = "auto",
    ) -> S:
        """The state of a spec configuration (tuple of Fractions, hole = -1), checked
        admissible (e:adm-pos): by a fast check when every entry is a Fraction or an
        int, and otherwise, or when that check fails, by the spec itself (its errors)."""
        acc, vmax = positive(a, "a"), positive(v, "v")
        x = x if isinstance(x, (tuple, list)) else entries(x)
        fast = quick_particles(x, acc, vmax, cls.boundary)
        if fast is not None:
            sites, scaled, units = fast
        else:
            config = check_admissible(x, vmax, cls.boundary)
            sites = particle_sites(config)
            units = units_for(acc, vmax, (config[i] for i in sites))
            scaled = [int(config[i] * units.q) for i in sites]
        return cls(np.array(sites, np.int64), np.array(scaled, np.int64), len(x), units, backend)

    @classmethod
    def from_arrays(
        cls: type[S],
        positions: object,
        velocities: object,
        length: int,
        a: RationalLike,
        v: RationalLike = 1,
        scale: int = 1,
        *,
        backend: str = "auto",
    ) -> S:
        """The state with particles at the sorted integer ``positions`` (sites in
        0..length-1), particle i with velocity ``velocities[i] / scale``; checked
        admissible (e:adm-pos), with the spec's messages."""
        acc, vmax = positive(a, "a"), positive(v, "v")
        pos = int64_array(positions, "positions")
        vel = int64_array(velocities, "velocities")
        length = check_whole(length, "length")
        if length > 2**62:
            raise ModelError(f"length = {length} exceeds 2^62; use a shorter ring or window")
        check_int64(check_whole(scale, "scale", least=1), "scale", "use a smaller scale")
        if len(pos) != len(vel):
            raise ModelError(
                f"positions has {len(pos)} entries but velocities {len(vel)}; "
                "give one velocity per particle"
            )
        check_particles(pos, vel, length, scale, vmax, cls.boundary)
        common = gcd(scale, int(np.gcd.reduce(vel))) if len(vel) else scale
        units = units_for(acc, vmax, [Fraction(1, scale // common)])
        vel //= common
        vel *= units.q // (scale // common)
        return cls(pos, vel, length, units, backend)

    def copy(self: S) -> S:
        """An independent copy (same time, travel and records)."""
        other = type(self)(
            self.positions.copy(), self.velocities.copy(), self.length, self.units, self.backend
        )
        other.initial_positions = self.initial_positions.copy()
        other.time = self.time
        other._moved, other._jams = list(self._moved), list(self._jams)
        return other

    def _check_run(self, steps: int) -> None:
        reach = int(self.positions.max()) if self.n_particles else 0
        check_travel(reach + self.length, steps, self.units)
        if not self.ring:
            check_gaps(reach + 1 + steps * self.units.dmax, self.units, "line span")

    def run(
        self: S,
        steps: int = 1,
        *,
        record: bool = False,
        max_memory: int | None = None,
        max_work: int | None = None,
    ) -> S:
        """Apply T ``steps`` times in place and return ``self``.  With ``record``, also
        note the space average velocity and the number of jams of the state after each
        step (``space_average_velocity_per_step``, ``jams_per_step``): 16 bytes a step,
        refused before the first step beyond ``max_memory`` (default spec MAX_MEMORY).
        A run of more than ``max_work`` particle updates, steps x (N + STEP_COST)
        (default ``spec.limits.ENGINE_MAX_WORK``, about a minute compiled), is refused
        before the first step.

        The kernel runs in chunks of about ``CHUNK_WORK`` particle updates, so Ctrl-C
        (KeyboardInterrupt) is raised within a fraction of a second; the state is then
        the one after the steps done so far (``time`` and the records say how many)."""
        count = check_steps(steps)
        if record:
            check_memory(16 * count, f"run(record=True) of {count} steps", max_memory)
        self._check_run(count)  # int64 first: no max_work lifts that
        check_run_work(count, self.n_particles + STEP_COST, "run", max_work)
        u = self.units
        m, k = u.magic()
        moved = np.zeros(count, np.int64) if record else _NONE
        jams = np.zeros(count, np.int64) if record else _NONE
        chunk = max(1, min(CHUNK_STEPS, CHUNK_WORK // max(1, self.n_particles)))
        done = 0
        try:
            while done < count:
                now = min(chunk, count - done)
                self.kernels.run(
                    self.positions,
                    self.velocities,
                    self.length,
                    self.ring,
                    u.p,
                    u.q,
                    u.vq,
                    m,
                    k,
                    now,
                    moved[done : done + now] if record else _NONE,
                    jams[done : done + now] if record else _NONE,
                )
                done += now
        finally:
            if record:
                self._moved.append(moved[:done])
                self._jams.append(jams[:done])
            self.time += done
            self._after_run()
        return self

    def _after_run(self) -> None:
        pass

    @property
    def sites(self) -> np.ndarray:
        """The particles' current sites (mod L on a ring), in particle order."""
        return self.positions % self.length if self.ring else self.positions

    def to_config(self, *, max_memory: int | None = None) -> Config:
        """The current configuration as the spec writes it (tuple of Fractions, hole -1);
        refused when its L entries would need more than ``max_memory`` bytes (default spec
        MAX_MEMORY)."""
        check_memory(
            8 * self.length + ENTRY_BYTES * self.n_particles,
            f"to_config() of {self.length} sites",
            max_memory,
        )
        out = [HOLE] * self.length
        values: dict[int, Fraction] = {}
        for site, x in zip(self.sites.tolist(), self.velocities.tolist(), strict=True):
            if x not in values:
                values[x] = Fraction(x, self.units.q)
            out[site] = values[x]
        return tuple(out)

    @property
    def travel(self) -> np.ndarray:
        """L(x, i, t), t = ``time``: the distance each particle covered, in initial site
        order (as ``spec.travel``)."""
        return self.positions - self.initial_positions

    def _stats(self) -> tuple[int, int]:
        moved, jams = self.kernels.stats(
            self.positions, self.velocities, self.length, self.ring, self.units.q
        )
        return int(moved), int(jams)

    def space_average_velocity(self) -> Fraction:
        """V^space of the current state: the mean of [x_i] over the particles (as spec)."""
        if not self.n_particles:
            raise ModelError("the configuration has no particles; V^space needs at least one")
        return Fraction(self._stats()[0], self.n_particles)

    def n_jams(self) -> int:
        """The number of jams (e:jam-def1)-(e:jam-def2) of the current state."""
        return self._stats()[1]

    @property
    def jams_per_step(self) -> np.ndarray:
        """Jams after each recorded step (``run(..., record=True)``), in order."""
        return np.concatenate([np.empty(0, np.int64), *self._jams])

    def space_average_velocity_per_step(self) -> list[Fraction]:
        """V^space after each recorded step (``run(..., record=True)``), in order."""
        if not self.n_particles:
            raise ModelError("the configuration has no particles; V^space needs at least one")
        moved = np.concatenate([np.empty(0, np.int64), *self._moved])
        return [Fraction(s, self.n_particles) for s in moved.tolist()]


class Ring(Chain):
    """A ring of ``length`` sites (space-periodic, the paper's numerics)."""

    boundary = "ring"

    def codes(self) -> np.ndarray:
        """The ring read from its first particle as one code per particle (its gap ahead and
        its velocity): equal codes up to a cyclic shift are equal rings up to rotation."""
        from ._numpy import ring_codes

        return ring_codes(self.positions, self.velocities, self.length, self.units.vq)

    def time_average_velocity(self, max_steps: int | None = None) -> Fraction:
        """lim L(x, i, t)/t, exactly (Lemma 2.2), as ``spec.time_average_velocity``.

        Brent's cycle detection on configurations up to rotation of the ring (two states
        kept, no table of visited ones): it finds the least p with T^(t+p) x equal to
        T^t x shifted by s sites on the eventually periodic part, and the total distance
        D all particles cover over those p steps.  T commutes with the rotation, so every
        later stretch of p steps covers D again, and the limit is D / (N p).  A free flow
        repeats up to rotation after one step, not after the L / [v] steps it needs to
        repeat exactly.  Each candidate is screened by a rotation-invariant fingerprint,
        then checked exactly (a cyclic string match of gaps and velocities).
        The state itself is left as it was.  ``max_steps`` (>= 1) bounds the search.
        Unlike the spec it does not run further periods to compare the particles one by
        one (Lemma 2.2): the limit follows from the period alone, and the differential
        tests hold it equal to the spec's, which does compare them.  The search is capped
        so that neither a position nor the running total D <= N p [v] leaves int64, and by
        default to ``ENGINE_MAX_WORK`` particle updates (a tiny a makes the transient long; pass
        ``max_steps`` to search further).  When ceil(v/a), the steps a particle at rest
        needs to reach v, alone exceeds that default cap, the default search stops after
        ``ENGINE_QUICK_WORK`` (well under a second) and the refusal says why.
        """
        period, total, _, _ = self._period(max_steps)
        return Fraction(total, self.n_particles * period)

    def _step_cost(self) -> int:
        return self.n_particles + (NUMPY_STEP_COST if self.kernels.name == "numpy" else STEP_COST)

    def default_steps(self) -> int:
        """The search's default cap: ``ENGINE_MAX_WORK`` particle updates, a step costing
        N + ``STEP_COST`` (N + ``NUMPY_STEP_COST`` with the numpy kernels)."""
        return max(1, ENGINE_MAX_WORK // self._step_cost())

    def rest_steps(self) -> int:
        """ceil(v / a): the steps a particle at rest needs to reach v, the order of the
        transient of a ring that starts from rest (the search's cost grows with it)."""
        u = self.units
        return -(-u.vq // u.p)

    def _search_cap(self, max_steps: int | None) -> int:
        u = self.units
        reach = int(self.positions.max()) + self.length
        limit = min(
            (INT64_MAX - reach) // max(1, u.dmax),
            INT64_MAX // (self.n_particles * max(1, u.dmax)),
        )
        if max_steps is None:
            default = self.default_steps()
            if self.rest_steps() > default:  # not expected to repeat within the cap
                default = min(default, max(1, ENGINE_QUICK_WORK // self._step_cost()))
            return min(default, limit)
        return min(check_whole(max_steps, "max_steps", least=1), limit)

    def _period(self, max_steps: int | None) -> tuple[int, int, int, Ring]:
        """(p, D, s) of the cycle detection (see ``time_average_velocity``), checked, and
        T^b x as a ring at time b, for a step b at or before the transient (the kernel's
        ``ring_period`` says why)."""
        if max_steps is not None:
            check_whole(max_steps, "max_steps", least=1)
        if not self.n_particles:
            raise ModelError("the ring has no particles; the time average velocity needs one")
        u = self.units
        cap = self._search_cap(max_steps)
        default = self.default_steps()
        m, k = u.magic()
        low_pos, low_vel = np.empty_like(self.positions), np.empty_like(self.velocities)
        period, total, shift, at = self.kernels.ring_period(
            self.positions,
            self.velocities,
            self.length,
            u.p,
            u.q,
            u.vq,
            m,
            k,
            cap,
            low_pos,
            low_vel,
        )
        low = self.copy()
        if at:
            low.positions, low.velocities, low.time = low_pos, low_vel, self.time + int(at)
        if period < 0:
            rest = self.rest_steps()
            slow = (
                f"; at a = {u.a} a particle needs ceil(v/a) = {count_text(rest)} steps to "
                "reach v from rest, more than the default cap"
                if max_steps is None and rest > default
                else ""
            )
            cost = self._step_cost() - self.n_particles
            raise ModelError(
                f"max_steps: the orbit did not repeat within {cap} steps (default "
                f"ENGINE_MAX_WORK // (N + {cost}) = {default}){slow}; pass a larger max_steps"
            )
        # the sites are the same set shifted by s, so D = N s (mod L)
        if (int(total) - self.n_particles * int(shift)) % self.length:
            raise ClaimViolation(
                f"over a period the particles covered {total}, not N s = "
                f"{self.n_particles} * {shift} modulo L"
            )
        return int(period), int(total), int(shift), low

    def cycle(self, max_steps: int | None = None) -> Cycle:
        """The periodic regime of the orbit up to rotation: ``Cycle(transient, period,
        shift, distance)``, the least t and p with T^(t + p) x = T^t x shifted by s sites,
        and the distance D all particles cover in p steps there; the time average
        velocity is D / (N p) (``Cycle.velocity``).  Runs at most about twice the steps of
        ``time_average_velocity``; the state is left as it was."""
        return self._regime(max_steps)[0]

    def to_regime(self, max_steps: int | None = None) -> Cycle:
        """Run the ring to T^t x, the first state of its periodic regime, and return its
        ``Cycle``: the same as ``cycle()`` then ``run(cycle.transient)``, without running
        the transient again."""
        cycle, first = self._regime(max_steps)
        self.positions, self.velocities, self.time = first.positions, first.velocities, first.time
        return cycle

    def _regime(self, max_steps: int | None) -> tuple[Cycle, Ring]:
        """The ``Cycle`` and its first state T^t x, as a ring at time t.  The transient's
        search (two copies stepped together, ``period`` apart) starts from the step b
        that the period's search knows to lie at or before t."""
        period, total, shift, low = self._period(max_steps)
        u = self.units
        m, k = u.magic()
        cap = max(1, self._search_cap(max_steps) - period)
        t = self.kernels.ring_transient(
            low.positions, low.velocities, self.length, u.p, u.q, u.vq, m, k, period, cap
        )
        if t < 0:  # cannot happen: the period was found within the cap
            raise ClaimViolation("the transient was not found within the period's search")
        low.time += int(t)
        transient = low.time - self.time
        return Cycle(transient, period, shift, total, self.n_particles), low


class Cycle(NamedTuple):
    """The periodic regime of a ring's orbit, up to rotation (``Ring.cycle``)."""

    transient: int
    period: int
    shift: int
    distance: int
    particles: int

    @property
    def velocity(self) -> Fraction:
        """The time average velocity D / (N p) (Lemma 2.2)."""
        return Fraction(self.distance, self.particles * self.period)


class Line(Chain):
    """The line Z, every site outside the window 0..length-1 a hole; the window grows
    on the right to hold every particle, as the spec's ``step`` does."""

    boundary = "line"

    def _after_run(self) -> None:
        if self.n_particles:
            self.length = max(self.length, int(self.positions[-1]) + 1)


def quick_particles(
    x: object, a: Fraction, vmax: Fraction, boundary: str
) -> tuple[list[int], list[int], Units] | None:
    """Sites, velocities times q and units of ``x`` when every entry is a Fraction or an
    int and x is admissible (e:adm-pos); None when it is not, or when anything else
    needs the spec's own checks and messages (``check_admissible``)."""
    if not isinstance(x, (tuple, list)) or boundary not in ("ring", "line"):
        return None
    sites, found = [], []
    for i, xi in enumerate(x):
        kind = type(xi)
        if kind is not Fraction and kind is not int:
            return None
        if xi == -1:
            continue
        if xi < 0:
            return None
        sites.append(i)
        found.append(Fraction(xi))
    try:
        units = units_for(a, vmax, found)
        scaled = [xi.numerator * (units.q // xi.denominator) for xi in found]
        if scaled and max(scaled) > units.vq:
            return None
        check_particles(
            np.array(sites, np.int64),
            np.array(scaled, np.int64),
            len(x),
            units.q,
            vmax,
            boundary,
        )
    except ModelError:
        return None
    return sites, scaled, units


def check_run_work(steps: int, per_step: int, what: str, max_work: object = None) -> None:
    """Refuse ``steps`` steps costing ``per_step`` particle updates each beyond
    ``max_work`` (default ``ENGINE_MAX_WORK``), before the first step (spec.limits.check_work)."""
    check_work(
        steps * per_step,
        f"{what}: {count_text(steps)} steps",
        max_work,
        default=ENGINE_MAX_WORK,
        unit="particle updates",
        where="ENGINE_MAX_WORK",
    )


def check_whole(value: object, name: str, least: int = 0) -> int:
    """A whole number >= ``least`` (int or numpy integer), or a one-line ModelError."""
    return whole(value, name, least)


def check_particles(
    pos: np.ndarray, vel: np.ndarray, length: int, scale: int, vmax: Fraction, boundary: str
) -> None:
    """(e:adm-pos) for particle arrays: sorted distinct sites in 0..length-1, velocities
    in [0, v], and i + x_i < i_+, i.e. [x_i] < i_+ - i (no product can overflow)."""
    if not len(pos):
        return
    outside = (pos < 0) | (pos >= length)
    if outside.any():
        i = int(np.argmax(outside))
        raise ModelError(f"positions[{i}] = {pos[i]} is not a site 0..{length - 1}")
    unsorted = pos[1:] <= pos[:-1]
    if unsorted.any():
        i = int(np.argmax(unsorted))
        raise ModelError(
            f"positions must increase: positions[{i + 1}] = {pos[i + 1]} "
            f"follows {pos[i]}; sort them and drop repeats"
        )
    top = vmax * scale
    wrong = (vel < 0) | (vel > min(INT64_MAX, top.numerator // top.denominator))
    if wrong.any():
        i = int(np.argmax(wrong))
        raise velocity_error(int(pos[i]), Fraction(int(vel[i]), scale), vmax)
    nxt = np.empty_like(pos)
    nxt[:-1] = pos[1:]
    nxt[-1] = pos[0] + length
    blocked = vel // scale >= nxt - pos
    if boundary == "line":
        blocked[-1] = False
    if blocked.any():
        i = int(np.argmax(blocked))
        raise gap_error(int(pos[i]), Fraction(int(vel[i]), scale), int(nxt[i]), length)


__all__ = ["Chain", "Cycle", "Line", "Ring"]
