"""The hysteresis loop (beyond the paper): an adiabatic density sweep on one ring.

Start empty; add one particle at a time, run the ring to its periodic regime, record the
exact V, and continue from the first state of that regime, T^t0 x (t0 the transient up to
rotation, ``impl.Ring.cycle``), up to N = L - 1 particles; then remove one particle at a
time, the same way, down to one particle.

Protocols (the tie-breaking is part of the definition):

- ``gentle``.  Add: the longest run of holes (ties: the run whose first site is the
  smallest site number; on the empty ring the run is the whole ring from site 0), at its
  middle site s + (g - 1) // 2 for a run of g holes from site s, with the largest velocity
  the map A would give there, min{v, i_+ - i - 1} (e:maps) (on the empty ring i_+ = i + L).
  The particle behind keeps its velocity unless the new room forces it lower: x ->
  min{x, i - i_- - 1}, as A would cap it.  Remove: the leader (rightmost site) of the
  longest jam ((e:jam-def1)-(e:jam-def2), ``spec.jams`` on the ring; ties: the jam whose
  first site is the smallest); if there is no jam, the particle at the smallest site.
- ``maximal``.  Add: the longest run of holes (ties as gentle), at the site s + min{k, g - 1}
  of a run of g holes from site s, k = [v]: the particle behind keeps exactly the k holes a
  particle at velocity v needs (e:adm-pos), the new one takes the rest, with the velocity
  min{v, i_+ - i - 1} that A would give; on the empty ring at site 0.  Remove: as gentle.
  From the free flow this keeps every run but one at exactly k holes, so each insertion
  into the long run (g >= 2k + 1) is again a free flow (every particle at v with k holes
  ahead, V = v, transient 0), up to M = [L / (k + 1)] particles; no ring with more than
  L/(v + 1) particles has V = v (docs/RING-LAWS.md, Law 1 and its v > 1 part), so no rule
  of single insertions follows the upper branch further.
- ``random``.  Add: at a hole drawn uniformly (``random.Random(seed).choice`` of the holes
  in increasing order) with velocity 0, capping the particle behind as above.  Remove: a
  particle drawn uniformly (``randrange(N)`` over the particles in increasing site order).

The path leaves the upper branch going up at the first density of the upward path with
V < v (``leave_up``); it returns to it coming down at the first (largest) density of the
downward path with V = v (``return_down``); None when that does not happen.
"""

from __future__ import annotations

import random
from fractions import Fraction
from typing import Any

from blank_traffic.spec import ModelError, render
from blank_traffic.support.progress import Progress

from .common import KINDS, branch, critical, frac, parameters

PROTOCOLS = ("gentle", "maximal", "random")
#: Rings up to this length record each configuration before it is run (``start``).
REPLAY_LENGTH = 64
#: One job: (a, v, L, protocol, seed).
Job = tuple[str, str, int, str, int]


def check_protocol(name: str) -> str:
    if name not in PROTOCOLS:
        raise ModelError(f"--protocol: unknown protocol {name!r}; use gentle, maximal or random")
    return name


def longest_jam_leader(sites: Any, vel: Any, q: int, length: int) -> int | None:
    """The leader (rightmost site) of the longest jam of the ring, (e:jam-def1)-(e:jam-def2)
    (ties: the jam whose first site is the smallest), or None when the ring has no jam.

    An independent encoding of ``spec.jams`` for sorted particle arrays (velocities in
    units 1/q), O(N) in numpy; tested against ``max(jams(x, "ring"), key=(m - n, -n))``:
    on a ring with a hole a jam is a maximal run of particles at consecutive sites, each
    with velocity < 1, the site before the run a hole, and the site after it then
    satisfies |x_{m+1}| >= 1 by maximality."""
    import numpy as np

    n = len(sites)
    if n in (0, length):  # a jam starts after a hole
        return None
    slow = vel < q
    adjacent = (sites - np.roll(sites, 1)) % length == 1
    breaks = ~(slow & adjacent)
    if not breaks.any():
        return None
    order = np.roll(np.arange(n), -int(np.argmax(breaks)))
    firsts = np.flatnonzero(breaks[order])
    sizes = np.diff(np.append(firsts, n))
    candidates = np.flatnonzero(slow[order][firsts])
    if not len(candidates):
        return None
    starts = sites[order][firsts[candidates]]
    best = candidates[np.lexsort((starts, -sizes[candidates]))[0]]
    return int(sites[order][firsts[best] + sizes[best] - 1])


class Sweep:
    """The ring between measurements: sorted sites and velocities in units 1/q, as int64
    arrays, so that every protocol step costs O(N) in numpy rather than in Python."""

    def __init__(self, a: Fraction, v: Fraction, length: int) -> None:
        import numpy as np

        from .common import check_length

        a, v = parameters(a, v)  # checked at the boundary (issue 17, item 9)
        self.a, self.v, self.length = a, v, check_length(length, 1)
        # a bar per settlement (a loop at L = 10^4 runs for hours); ends itself at the total
        self.bar = Progress(2 * self.length - 3, f"hysteresis L = {self.length}", delay=1.0)
        self.q = a.denominator * v.denominator
        self.vq = int(v * self.q)
        self.sites: Any = np.zeros(0, np.int64)
        self.vel: Any = np.zeros(0, np.int64)

    def insert(self, site: int, velocity: int) -> None:
        """A particle at the hole ``site``; the particle behind is capped as A would."""
        import numpy as np

        k = int(np.searchsorted(self.sites, site))
        self.sites = np.insert(self.sites, k, site)
        self.vel = np.insert(self.vel, k, velocity)
        n = len(self.sites)
        if n > 1:
            behind = (k - 1) % n
            room = (site - int(self.sites[behind]) - 1) % self.length
            self.vel[behind] = min(int(self.vel[behind]), room * self.q)

    def remove(self, k: int) -> None:
        import numpy as np

        self.sites, self.vel = np.delete(self.sites, k), np.delete(self.vel, k)

    def check_room(self, adding: bool) -> None:
        """Refuse adding to a full ring or removing from (or settling) an empty one."""
        n = len(self.sites)
        if adding and n >= self.length:
            raise ModelError(f"the ring of {self.length} sites is full; remove a particle first")
        if not adding and n == 0:
            raise ModelError("the ring has no particle; add one first")

    def add_gentle(self) -> None:
        import numpy as np

        self.check_room(adding=True)
        n = len(self.sites)
        if n == 0:
            start, run = 0, self.length
        else:
            gaps = (np.roll(self.sites, -1) - self.sites - 1) % self.length
            firsts = (self.sites + 1) % self.length
            longest = np.flatnonzero(gaps == gaps.max())
            best = int(longest[np.argmin(firsts[longest])])
            start, run = int(firsts[best]), int(gaps[best])
        site = (start + (run - 1) // 2) % self.length
        room = self.length - 1 if n == 0 else run - 1 - (run - 1) // 2
        self.insert(site, min(self.vq, room * self.q))

    def longest_run(self) -> tuple[int, int]:
        """(first site, length) of the longest run of holes (ties: the smallest first site);
        on the empty ring (0, L)."""
        import numpy as np

        if len(self.sites) == 0:
            return 0, self.length
        gaps = (np.roll(self.sites, -1) - self.sites - 1) % self.length
        firsts = (self.sites + 1) % self.length
        longest = np.flatnonzero(gaps == gaps.max())
        best = int(longest[np.argmin(firsts[longest])])
        return int(firsts[best]), int(gaps[best])

    def add_maximal(self) -> None:
        """The maximal protocol's insertion (module docstring): k = [v] holes left to the
        particle behind, the rest to the new particle, velocity as A would give."""
        start, run = self.longest_run()
        if len(self.sites) == 0:
            self.insert(0, min(self.vq, (self.length - 1) * self.q))
            return
        keep = min(self.vq // self.q, run - 1)
        self.insert((start + keep) % self.length, min(self.vq, (run - 1 - keep) * self.q))

    def add_random(self, rng: random.Random) -> None:
        import numpy as np

        self.check_room(adding=True)
        free = np.ones(self.length, bool)
        free[self.sites] = False
        self.insert(int(rng.choice(np.flatnonzero(free))), 0)

    def remove_gentle(self) -> None:
        import numpy as np

        self.check_room(adding=False)
        leader = longest_jam_leader(self.sites, self.vel, self.q, self.length)
        self.remove(0 if leader is None else int(np.searchsorted(self.sites, leader)))

    def remove_random(self, rng: random.Random) -> None:
        self.check_room(adding=False)
        self.remove(rng.randrange(len(self.sites)))

    def config(self) -> tuple[Fraction, ...]:
        out = [Fraction(-1)] * self.length
        for s, x in zip(self.sites.tolist(), self.vel.tolist(), strict=True):
            out[s] = Fraction(x, self.q)
        return tuple(out)

    def settle(self) -> dict[str, Any]:
        """Run to the periodic regime; record V; keep the first state of the regime.
        On rings of at most ``REPLAY_LENGTH`` sites the record also holds the
        configuration before the run (``start``, paper notation), for replaying."""
        import blank_traffic.impl as impl

        self.check_room(adding=False)
        self.bar.update()
        before = render(self.config(), self.a, " ") if self.length <= REPLAY_LENGTH else None

        ring = impl.Ring.from_arrays(self.sites, self.vel, self.length, self.a, self.v, self.q)
        cycle = ring.to_regime()
        sites = ring.positions % self.length
        order = sites.argsort(kind="stable")
        self.sites = sites[order]
        self.vel = ring.velocities[order] * self.q // ring.units.q
        rho = Fraction(len(self.sites), self.length)
        speed = cycle.velocity
        record = {
            "particles": len(self.sites),
            "density": frac(rho),
            "V": frac(speed),
            "branch": branch(speed, rho, self.a, self.v),
            "transient": cycle.transient,
            "period": cycle.period,
        }
        if before is not None:
            record["start"] = before
        return record


def loop(job: Job) -> dict[str, Any]:
    """One adiabatic sweep up and down (a sweep job; module level so that it pickles)."""
    a_text, v_text, length, protocol, seed = job
    a, v = parameters(a_text, v_text)
    state = Sweep(a, v, length)
    rng = random.Random(seed)
    up, down = [], []
    for _ in range(length - 1):
        if protocol == "random":
            state.add_random(rng)
        else:
            state.add_maximal() if protocol == "maximal" else state.add_gentle()
        up.append(state.settle())
    for _ in range(length - 2):
        state.remove_random(rng) if protocol == "random" else state.remove_gentle()
        down.append(state.settle())
    leave = next((r["density"] for r in up if Fraction(r["V"]) < v), None)
    back = next((r["density"] for r in down if Fraction(r["V"]) == v), None)
    return {
        "protocol": protocol,
        "seed": seed if protocol == "random" else None,
        "up": up,
        "down": down,
        "leave_up": leave,
        "return_down": back,
    }


def hysteresis_experiment(
    a: object,
    v: object,
    length: int,
    protocol: str,
    seeds: list[int],
    scheduler: str | None = None,
    *,
    max_work: int | None = None,
) -> dict[str, Any]:
    """The loops as JSON-ready data: one loop per seed (one for gentle).  Refused before
    it starts beyond ``max_work`` estimated site-steps (``spec.limits.ring_site_steps`` for
    each of the 2 L - 3 rings of a loop; default ``spec.limits.COMMAND_MAX_SITE_STEPS``, the
    default of ``hysteresis --max-work``)."""
    from blank_traffic.spec.limits import command_limit, refuse_work, ring_site_steps
    from blank_traffic.support.output import provenance
    from blank_traffic.support.sweep import sweep

    from .common import check_length, check_seeds

    acc, vmax = parameters(a, v)
    check_protocol(protocol)
    length = check_length(length, 3, "--length (at least 3 for a loop up and down)")
    runs = check_seeds(seeds) if protocol == "random" else check_seeds(seeds)[:1]
    limit = command_limit(max_work)
    rings = len(runs) * (2 * length - 3)
    need = rings * ring_site_steps(length, acc, vmax)
    refuse_work(need, f"{len(runs)} loops", limit, option="max_work")
    jobs: list[Job] = [(frac(acc), frac(vmax), length, protocol, s) for s in runs]
    loops = sweep(loop, jobs, scheduler, label="hysteresis")
    return {
        "kind": KINDS["hysteresis"],
        "provenance": provenance(),
        "parameters": {"a": frac(acc), "v": frac(vmax), "length": length, "protocol": protocol},
        **critical(acc, vmax),
        "loops": loops,
    }
