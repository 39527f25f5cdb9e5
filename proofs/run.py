"""One formal check run: its record, a counterexample replayed by the spec before it is
reported, and the certificate an every-length proof wrote.  Shared by ``prove`` and the
search's symbolic engine and manifest (library code, not the command line)."""

from __future__ import annotations

import time
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .verdicts import Check

Record = dict[str, Any]


#: Each check's solver budget (s) unless told (prove --timeout, tools/manifest.py --timeout);
#: a check out of time is 'unknown'.
TIMEOUT = 300.0


def run_check(check: Check, timeout: float) -> Record:
    """One check's record; a counterexample is replayed by the spec before it is reported."""
    from .replay import REPLAYS, replay
    from .verdicts import REFUTED, Budget

    start = time.monotonic()
    budget = Budget(timeout)
    outcome = check.run(budget)
    seconds = round(time.monotonic() - start, 2)
    if outcome.verdict == REFUTED:
        if outcome.counterexample is None or check.id not in REPLAYS:
            raise AssertionError(f"{check.id}: refuted without a counterexample the spec replays")
        if not replay(check.id, outcome.counterexample):
            raise AssertionError(
                f"{check.id}: the spec does not confirm the counterexample "
                f"{outcome.counterexample}; the encoding disagrees with the spec"
            )
    record = {
        "id": check.id,
        "label": check.label,
        "verdict": outcome.verdict,
        "bound": check.bound,
        "seconds": seconds,
        "queries": budget.queries,
        "counterexample": outcome.counterexample,
    }
    return record | certificate_field(check.id)


def certificate_field(check_id: str) -> Record:
    """{"certificate": PATH} for an every-length proof that wrote or checked one."""
    from .automata import WRITTEN

    return {"certificate": WRITTEN[check_id]} if check_id in WRITTEN else {}
