"""Work limits, all of them: a call or a command refuses, before it starts, work that would
exhaust the machine.  Every work limit of the package is a constant here (the ground floor:
the standard library only, so that the bare install and every layer can import it), one
name for each unit:

- ``SPEC_MAX_UPDATES``, ``SPEC_QUICK_UPDATES``: spec site updates (one site of one
  configuration through one step of T, 7 to 25 microseconds in the spec).  A spec run of
  known length is refused before it starts when steps x sites exceed it (``check_work``;
  ``spec.travel``), and a spec search whose length is not known in advance stops there
  (``time_average_velocity``, the life-time of a jam); a search whose own estimate already
  exceeds it spends at most ``SPEC_QUICK_UPDATES`` before it is refused.
- ``ENGINE_MAX_WORK``, ``ENGINE_QUICK_WORK``: the engine's (``impl``) particle updates, a
  step costing its particles plus ``impl.state.STEP_COST``.
- ``COMMAND_MAX_SITE_STEPS``: the default of ``--max-work`` of every command (simulate,
  search, fd, hysteresis, atlas), in estimated site-steps (sites x steps; a ring of L
  sites run to its periodic regime as L (L + ceil(v/a))); ``refuse_work`` is the one
  refusal of every command.

``MAX_MEMORY`` bounds the memory one call plans to hold (a quarter of the machine's
physical memory, 4 GiB where that is unknown).  The library functions that can exceed a
limit take ``max_memory=`` / ``max_work=`` / ``max_steps=`` to lift it, the commands
``--max-work`` / ``--max-memory``; the refusal names the estimate and the parameter.
Not a limit in this sense: ``search.sensitivity.ANNOTATE_MAX`` (10^5 instances), the size
up to which a search result's real tests are recounted by the spec; beyond it the result
says they were not, and nothing is refused.
"""

from __future__ import annotations

import os
from fractions import Fraction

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

#: Spec site updates (sites times steps) a spec call may spend unless lifted: seconds (7 s
#: on an idle core, 22 s on a loaded one, measured at L = 4).  Used by ``spec.travel``
#: (``max_work=``), ``spec.time_average_velocity`` (``max_steps=``) and the life-time of
#: a jam (``spec.jams``, ``horizon=``).
SPEC_MAX_UPDATES = 10**6

#: Spec site updates a spec search spends before it is refused when its estimate of the
#: work it needs exceeds ``SPEC_MAX_UPDATES`` (well under a second;
#: ``spec.time_average_velocity``).
SPEC_QUICK_UPDATES = 10**4

#: Engine work: particle updates, with ``impl.state.STEP_COST`` more for each step
#: (``NUMPY_STEP_COST`` in the numpy kernels' period search), about a minute compiled.
#: ``impl.run``, ``Ring.run``, ``Line.run`` and ``impl.batch_run`` refuse more before they
#: start (``max_work=``); ``impl.time_average_velocity`` and ``Ring.cycle`` stop looking
#: for the period there (``max_steps=``).
ENGINE_MAX_WORK = 10**11

#: Engine work a default period search spends before it is refused when the transient it
#: expects (ceil(v/a) steps from rest) is beyond its cap (well under a second).
ENGINE_QUICK_WORK = 5 * 10**7

#: The default of ``--max-work`` of every command (simulate, search, fd, hysteresis,
#: atlas): estimated site-steps, sites x steps (simulate; ``--random N L``: the L sites of
#: the ring or window x steps), a ring of L sites run to its periodic regime counted as
#: L (L + ceil(v/a)) (search, fd, hysteresis, atlas).  Refused by ``refuse_work``.
COMMAND_MAX_SITE_STEPS = 10**10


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
    default: int = SPEC_MAX_UPDATES,
    unit: str = "site updates",
    where: str = "SPEC_MAX_UPDATES",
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


def ring_site_steps(length: int, a: Fraction, v: Fraction) -> int:
    """The site-steps of one ring in every command's estimate: L sites through L + ceil(v/a)
    steps (a lap, and the acceleration of a particle from rest to v)."""
    return length * (length + -(-v // a))


def command_limit(max_work: object, name: str = "max_work") -> int:
    """``max_work`` of a command or a library call behind one, a whole number >= 1 named
    ``name``; None: the default of every command, ``COMMAND_MAX_SITE_STEPS``."""
    return COMMAND_MAX_SITE_STEPS if max_work is None else whole(max_work, name, least=1)


def refuse_work(
    need: int,
    what: str,
    limit: int,
    *,
    option: str = "--max-work",
    hint: str = "ask for less",
    at_least: bool = False,
) -> None:
    """The one refusal of every command: ``what``, estimated at ``need`` site-steps (at
    least ``need`` with ``at_least``), more than ``limit`` (the value of ``option``), is
    refused before it starts, saying how to ask for less (``hint``) or lift the limit."""
    if need > limit:
        raise ModelError(
            f"{what} is estimated at {'over ' if at_least else ''}{count_text(need)} "
            f"site-steps, more than {option} {count_text(limit)}; {hint}, or pass a larger "
            f"{option}"
        )
