"""Work limits: a call refuses, before it starts, work that would exhaust the machine.

``MAX_MEMORY`` bounds the memory one call plans to hold (a quarter of the machine's
physical memory, 4 GiB where that is unknown); ``MAX_WORK`` bounds the site updates of a
search whose length is not known in advance (the spec's ``time_average_velocity``).  The
functions that can exceed them take ``max_memory=`` / ``max_steps=`` to lift them; the
refusal names the estimate and the parameter.
"""

from __future__ import annotations

import os

from .errors import ModelError
from .params import whole


def machine_memory() -> int | None:
    """The machine's physical memory in bytes, or None where the OS does not say."""
    try:
        return int(os.sysconf("SC_PAGE_SIZE")) * int(os.sysconf("SC_PHYS_PAGES"))
    except (AttributeError, OSError, ValueError):
        return None


#: Bytes one call may plan to hold unless lifted with ``max_memory=``.
MAX_MEMORY = (machine_memory() or 16 * 2**30) // 4

#: Site updates (sites times steps) a spec search may spend unless lifted (``max_steps=``).
MAX_WORK = 10**6


def size_text(n_bytes: int) -> str:
    """``n_bytes`` for a message, e.g. '1.5 TiB'."""
    value = float(n_bytes)
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"):
        if value < 1024 or unit == "EiB":
            return f"{value:.3g} {unit}"
        value /= 1024
    raise AssertionError("unreachable")


def check_memory(need: int, what: str, max_memory: object = None) -> None:
    """Refuse when ``what`` would hold ``need`` bytes, more than ``max_memory`` (default
    ``MAX_MEMORY``), with the estimate and how to lift the limit."""
    limit = MAX_MEMORY if max_memory is None else whole(max_memory, "max_memory", least=1)
    if need > limit:
        raise ModelError(
            f"{what} would need about {size_text(need)} of memory, more than the limit of "
            f"{size_text(limit)}; ask for less, or pass max_memory= to lift the limit"
        )
