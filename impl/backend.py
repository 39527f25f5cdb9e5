"""Choosing the kernels: ``"numba"`` (compiled), ``"numpy"`` or ``"auto"``.

``"auto"`` takes numba when it imports and numpy otherwise; the environment variable
``BLANK_TRAFFIC_BACKEND=numpy`` (or ``numba``) overrides it.  Both give the same
integers on every input: each is tested against the spec.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from types import ModuleType
from typing import Any

from blank_traffic.spec import ModelError

BACKENDS = ("auto", "numba", "numpy")


@dataclass(frozen=True)
class Kernels:
    """One backend's kernels (see ``_numpy`` for what each computes)."""

    name: str
    run: Callable[..., Any]
    stats: Callable[..., Any]
    ring_period: Callable[..., Any]
    ring_transient: Callable[..., Any]
    batch_run: Callable[..., Any]
    batch_violation: Callable[..., Any]


def _kernels(name: str, module: ModuleType) -> Kernels:
    return Kernels(
        name,
        module.run,
        module.stats,
        module.ring_period,
        module.ring_transient,
        module.batch_run,
        module.batch_violation,
    )


@cache
def numba_kernels() -> Kernels | None:
    """The compiled kernels, or None when numba cannot be imported here."""
    try:
        from . import _numba
    except Exception:  # numba missing or broken for this numpy: fall back to numpy
        return None
    return _kernels("numba", _numba)


@cache
def numpy_kernels() -> Kernels:
    """The numpy kernels (always available with the engine extra)."""
    from . import _numpy

    return _kernels("numpy", _numpy)


def available() -> tuple[str, ...]:
    """The backends that work here, e.g. ``("numba", "numpy")``."""
    return ("numba", "numpy") if numba_kernels() is not None else ("numpy",)


def kernels(backend: str = "auto") -> Kernels:
    """The kernels for ``backend``; "auto" prefers numba (or $BLANK_TRAFFIC_BACKEND)."""
    if backend not in BACKENDS:
        raise ModelError(f"backend must be one of {', '.join(BACKENDS)}, got {backend!r}")
    if backend == "auto":
        backend = os.environ.get("BLANK_TRAFFIC_BACKEND", "auto")
        if backend not in BACKENDS:
            raise ModelError(
                f"BLANK_TRAFFIC_BACKEND must be one of {', '.join(BACKENDS)}, got {backend!r}"
            )
    if backend == "numpy":
        return numpy_kernels()
    compiled = numba_kernels()
    if compiled is None:
        if backend == "numba":
            raise ModelError("backend 'numba' needs numba; pip install numba or use 'numpy'")
        return numpy_kernels()
    return compiled
