"""Work limits: a call refuses, before it starts, work that would exhaust the machine.

``MAX_MEMORY`` bounds the memory one call plans to hold (a quarter of the machine's
physical memory, 4 GiB where that is unknown); ``MAX_WORK`` bounds the site updates (one
site of one configuration through one step of T, 7 to 25 microseconds in the spec) of a
call: a run of known length is refused before it starts when steps x sites exceed it
(``check_work``; ``spec.travel``), and a search whose length is not known in advance
stops there (``time_average_velocity``, the life-time of a jam).  A search whose own
estimate already exceeds the limit spends at most ``QUICK_WORK`` before it is refused.
The functions that can exceed them take ``max_memory=`` / ``max_work=`` / ``max_steps=``
to lift them; the refusal names the estimate and the parameter.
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

#: Site updates (sites times steps) a spec call may spend unless lifted (``max_work=``,
#: ``max_steps=``): seconds (7 s on an idle core, 22 s on a loaded one, measured at L = 4).
MAX_WORK = 10**6

#: Site updates a search spends before it is refused when its estimate of the work it
#: needs exceeds ``MAX_WORK`` (well under a second; ``time_average_velocity``).
QUICK_WORK = 10**4


def count_text(n: int) -> str:
    """A count for a message: exact up to 10^6, else like '4.61e+18', never an error (an
    int too large for a float, or for str(), is given by its number of digits)."""
    if n < 10**6:
        return str(n)
    if n.bit_length() <= 1000:
        return f"{float(n):.3g}"
    return f"10^{int(n.bit_length() * 0.30103)}"


def size_text(n_bytes: int) -> str:
    """``n_bytes`` for a message, e.g. '1.5 TiB' (also beyond the range of a float)."""
    if n_bytes.bit_length() > 1000:
        return f"{count_text(n_bytes)} B"
    value = float(n_bytes)
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB"):
        if value < 1024:
            return f"{value:.3g} {unit}"
        value /= 1024
    return f"{value:.3g} EiB"


def check_memory(need: int, what: str, max_memory: object = None) -> None:
    """Refuse when ``what`` would hold ``need`` bytes, more than ``max_memory`` (default
    ``MAX_MEMORY``), with the estimate and how to lift the limit."""
    limit = MAX_MEMORY if max_memory is None else whole(max_memory, "max_memory", least=1)
    if need > limit:
        raise ModelError(
            f"{what} would need about {size_text(need)} of memory, more than the limit of "
            f"{size_text(limit)}; ask for less, or pass max_memory= to lift the limit"
        )


def check_work(
    need: int,
    what: str,
    max_work: object = None,
    *,
    default: int = MAX_WORK,
    unit: str = "site updates",
    where: str = "spec.MAX_WORK",
) -> None:
    """Refuse before it starts work that would take ``need`` units (``unit``), more than
    ``max_work`` (default ``default``, named ``where``), with the estimate and how to lift
    the limit."""
    limit = default if max_work is None else whole(max_work, "max_work", least=1)
    if need > limit:
        named = where if max_work is None else "max_work"
        raise ModelError(
            f"{what} would take about {count_text(need)} {unit}, more than the limit of "
            f"{count_text(limit)} ({named}); ask for less, or pass max_work= to lift the limit"
        )
