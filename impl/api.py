"""``step`` and ``run`` on spec configurations, so spec and impl are interchangeable."""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

from blank_traffic.spec import Config, ModelError, positive
from blank_traffic.spec.model import check_boundary, check_steps
from blank_traffic.spec.params import RationalLike

from .state import Chain, Line, Ring


def state(
    x: Sequence[object],
    a: RationalLike,
    v: RationalLike = 1,
    boundary: str = "ring",
    backend: str = "auto",
) -> Chain:
    """The ``Ring`` or ``Line`` of a spec configuration (checks in the spec's order)."""
    positive(a, "a")
    positive(v, "v")
    kind = Ring if check_boundary(boundary) == "ring" else Line
    return kind.from_config(x, a, v, backend=backend)


def run(
    x: Sequence[object],
    a: RationalLike,
    v: RationalLike = 1,
    steps: int = 1,
    boundary: str = "ring",
    *,
    backend: str = "auto",
    max_work: int | None = None,
) -> Config:
    """T^steps x (e:maps): the final configuration of ``spec.orbit(x, a, v, steps, boundary)``.
    More than ``max_work`` particle updates (default ``spec.limits.ENGINE_MAX_WORK``, see
    ``Chain.run``) is refused before the first step."""
    check_steps(steps)
    return state(x, a, v, boundary, backend).run(steps, max_work=max_work).to_config()


def step(
    x: Sequence[object],
    a: RationalLike,
    v: RationalLike = 1,
    boundary: str = "ring",
    *,
    backend: str = "auto",
) -> Config:
    """(e:maps) One application of T = A o sigma, as ``spec.step``."""
    return run(x, a, v, 1, boundary, backend=backend)


def time_average_velocity(
    x: Sequence[object],
    a: RationalLike,
    v: RationalLike = 1,
    *,
    max_steps: int | None = None,
    backend: str = "auto",
) -> Fraction:
    """lim L(x, i, t)/t on a ring (Lemma 2.2), as ``spec.time_average_velocity``; the
    search for the period is capped as ``Ring.time_average_velocity`` says (by default
    ``spec.limits.ENGINE_MAX_WORK``, and ``ENGINE_QUICK_WORK`` when ceil(v/a) alone exceeds
    that cap)."""
    ring = Ring.from_config(x, a, v, backend=backend)
    if not ring.n_particles:
        raise ModelError("the ring has no particles; the time average velocity needs one")
    return ring.time_average_velocity(max_steps)
