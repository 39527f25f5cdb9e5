"""blank_traffic.impl: the fast exact engine, held equal to the spec (docs/DESIGN.md).

- ``step(x, a, v, boundary)``, ``run(x, a, v, steps, boundary)``: spec configurations in
  and out (tuples of Fractions, hole -1), interchangeable with ``spec.step``.
- ``Ring`` and ``Line``: particle-array states for long runs (``from_config``,
  ``from_arrays``, ``run``, ``to_config``, ``travel``, ``space_average_velocity``,
  ``n_jams``, ``Ring.time_average_velocity``).
- ``batch_step(X, p, q, vq)``, ``batch_run``: T on a (B, L) array of B rings at once.

Velocities are integers in units of 1/q (``Units``); inputs whose arithmetic could leave
int64 are refused with a ModelError.  Kernels: compiled (numba) when available, numpy
otherwise (``backend=`` "auto", "numba", "numpy"); both are tested against the spec.

Overflow limits, checked before any arithmetic (``units``): q itself, v q + a q (a
velocity after acceleration), L q (a gap in units 1/q on a ring; on the line the span
the particles can reach), and each position after the requested steps, which grows by at
most [v] per step (positions stay unwrapped so that ``travel`` is a difference).  The
compiled kernels compute [x / q] as (x m) >> k, exact for 0 <= x <= v q; when m v q
would leave int64 they divide instead.

Work limits (``spec.limits.ENGINE_MAX_WORK``, about a minute compiled): ``run`` and
``batch_run`` refuse more particle updates than ``max_work=`` before the first step; the
period search stops at its cap, and early when ceil(v/a) alone exceeds it
(``spec.limits.ENGINE_QUICK_WORK``).

``Ring.time_average_velocity`` uses Brent's cycle detection on the configuration up to
rotation of the ring (two states in memory; a rotation-invariant fingerprint per step,
an exact cyclic match only when it agrees), so rings of 10^5 sites take about their
transient, not a table of every visited state, nor the L steps a free flow needs to
repeat exactly.
"""

from __future__ import annotations

import importlib
import sys
import types
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .api import run, state, step, time_average_velocity
    from .backend import available, kernels
    from .batch import batch_run, batch_step, from_batch, to_batch
    from .state import Chain, Line, Ring
    from .units import Units

#: Where each public name lives.  Loaded on first use (PEP 562), so that importing
#: ``blank_traffic.impl.units`` (the unit type, used by the search's enumeration) or this
#: package loads no numpy: the bare install runs everything that needs only the spec.
_HOME = {
    "run": "api",
    "state": "api",
    "step": "api",
    "time_average_velocity": "api",
    "available": "backend",
    "kernels": "backend",
    "batch_run": "batch",
    "batch_step": "batch",
    "from_batch": "batch",
    "to_batch": "batch",
    "Chain": "state",
    "Line": "state",
    "Ring": "state",
    "Units": "units",
}

__all__ = [
    "Chain",
    "Line",
    "Ring",
    "Units",
    "available",
    "batch_run",
    "batch_step",
    "from_batch",
    "kernels",
    "run",
    "state",
    "step",
    "time_average_velocity",
    "to_batch",
]


def __getattr__(name: str) -> Any:
    home = _HOME.get(name)
    if home is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{home}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_HOME))


class _Package(types.ModuleType):
    """``impl.state`` is the function ``api.state``, as it was when this package imported
    everything at once; the import system, loading the submodule ``impl/state.py``, would
    bind the module to that name, so that one binding is skipped (the module stays in
    ``sys.modules["blank_traffic.impl.state"]``)."""

    def __setattr__(self, name: str, value: Any) -> None:
        if name == "state" and isinstance(value, types.ModuleType):
            return
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package
